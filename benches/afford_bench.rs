//! `cargo bench`: prints the figures the issues set targets for, measured on this machine.
//!
//! - history: a vote, an evidence read and a recorded attempt over 10^2, 10^4, 10^6 attempts;
//! - rules: time to record one attempt (writer + rules to a fixpoint), target ≤ 100 µs;
//! - ontology choice: one evidence query and decision;
//! - plan: each policy query's best time and the part of it oxigraph spends planning;
//! - dataset: the 144 episodes, target ≤ 2 s;
//! - hands: each hand's 144-episode dataset on a 2-thread pool, target ≤ 2 s per hand;
//! - experiment: per approach, trials per second at 10,000 trials (AFFORD_BENCH_TRIALS overrides)
//!   and the time per attempt split into choosing, writing, rules and outcome; then peak RSS.

use afford::approach::{Approach, PolicyOptions};
use afford::dataset::Dataset;
use afford::domain::{Grasp, Outcome};
use afford::experiment::runner::RunnerFactory;
use afford::experiment::{self, ExperimentConfig};
use afford::knowledge::KnowledgeWriter;
use afford::ontology::load::embedded_documents;
use afford::policy::ontology::OntologyPolicy;
use afford::rules::RuleSet;
use afford::session::{Session, SessionOptions};
use afford::simulation::EpisodeConfig;
use afford::store::queries::QuerySource;
use afford::store::{Graph, KnowledgeStore};
use oxigraph::model::Term;
use std::time::Instant;

fn main() {
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let wanted = |name: &str| filter.as_deref().is_none_or(|f| name.contains(f));
    let queries = QuerySource::embedded();
    let documents = embedded_documents();
    let session = Session::open(&SessionOptions {
        ontology: Vec::new(),
        queries: None,
        data: Vec::new(),
        ..SessionOptions::default()
    })
    .expect("the embedded ontology opens");

    if wanted("rules") {
        let rules = RuleSet::load(&queries).unwrap();
        let mut store = KnowledgeStore::new();
        let mut writer = KnowledgeWriter::new(rules);
        let object = &session.catalogue.objects[0];
        let (shape, size) = (object.shape.clone().unwrap(), object.size.clone().unwrap());
        let rounds = 30;
        let mut total = std::time::Duration::ZERO;
        let repeats = 200;
        for _ in 0..repeats {
            store = KnowledgeStore::new();
            store.load_documents(&documents, Graph::Ontology).unwrap();
            afford::rules::entail(&store, &queries, &[Graph::Ontology]).unwrap();
            writer.reset(&store).unwrap();
            writer.perceive(&store, &shape, &size).unwrap();
            let started = Instant::now();
            for i in 0..rounds {
                let grasp = Grasp::ALL[i % 16];
                writer
                    .record(&store, &shape, &size, grasp, Outcome::GraspError)
                    .unwrap();
            }
            total += started.elapsed();
        }
        let per = total.as_secs_f64() * 1e6 / (repeats * rounds) as f64;
        for (name, time, runs) in writer.rules().timings() {
            println!(
                "  {name}: {:.1} µs per run ({runs} runs)",
                time.as_secs_f64() * 1e6 / runs as f64
            );
        }
        println!(
            "rules: record one attempt (writer + rules to fixpoint), 30-attempt knowledge base: {per:.1} µs"
        );

        let policy = OntologyPolicy::new(&queries, false).unwrap();
        let started = Instant::now();
        let n = 2000;
        for _ in 0..n {
            let evidence = policy
                .evidence(
                    &store,
                    &Term::from(shape.clone()),
                    &Term::from(size.clone()),
                )
                .unwrap();
            std::hint::black_box(evidence);
        }
        let per = started.elapsed().as_secs_f64() * 1e6 / n as f64;
        println!("ontology: one evidence query on a 30-attempt knowledge base: {per:.1} µs");

        let voting = afford::policy::voting::VotingPolicy::new(
            &queries,
            afford::policy::voting::Terms::EQ1,
            afford::policy::voting::Ties::Random,
            false,
        )
        .unwrap();
        let started = Instant::now();
        for _ in 0..n {
            std::hint::black_box(voting.votes(&store, &shape, &size).unwrap());
        }
        let per = started.elapsed().as_secs_f64() * 1e6 / n as f64;
        println!(
            "voting: one vote (16 grasps, 4 terms) on a 30-attempt knowledge base: {per:.1} µs"
        );

        // The fixed cost of one evaluation, whatever the query.
        let empty = oxigraph::sparql::SparqlEvaluator::new()
            .parse_query("ASK {}")
            .unwrap();
        let n = 20_000;
        let started = Instant::now();
        for _ in 0..n {
            std::hint::black_box(empty.clone().on_store(store.oxigraph()).execute().unwrap());
        }
        let per = started.elapsed().as_secs_f64() * 1e6 / n as f64;
        println!("sparql: one empty query (ASK {{}}): {per:.1} µs");

        // Where a query's time goes: oxigraph plans (optimises) every execution again, and its
        // explanation says how long planning took. The best of many runs is the floor on this
        // machine, whatever the load.
        for path in [
            "voting/votes.rq",
            "thompson/evidence.rq",
            "policy/ontology_evidence.rq",
            "policy/diagnosis.rq",
        ] {
            let (best_total, best_planning) = best_of(&store, &queries, path, &shape, &size, 300);
            println!(
                "plan {path}: best of 300 on a 30-attempt knowledge base: {best_total:.1} µs, of which planning {best_planning:.1} µs"
            );
        }
    }

    if wanted("history") {
        history(&session, &documents, &queries);
    }

    if wanted("dataset") {
        let started = Instant::now();
        let runs = 3;
        for _ in 0..runs {
            std::hint::black_box(
                Dataset::simulate(&session.catalogue, &EpisodeConfig::default()).unwrap(),
            );
        }
        let seconds = started.elapsed().as_secs_f64() / runs as f64;
        let episodes = session.catalogue.objects.len() * 16;
        let models: Vec<_> = session
            .catalogue
            .objects
            .iter()
            .map(|o| o.model().unwrap())
            .collect();
        let single = Instant::now();
        std::hint::black_box(afford::simulation::bench_sequential(
            &models,
            &EpisodeConfig::default(),
        ));
        println!(
            "dataset: one thread, {:.2} ms per episode",
            single.elapsed().as_secs_f64() * 1e3 / episodes as f64
        );
        println!(
            "dataset: {episodes} episodes in {seconds:.3} s on {} threads ({:.1} episodes/s, {:.2} ms per episode)",
            rayon::current_num_threads(),
            episodes as f64 / seconds,
            seconds * 1e3 / episodes as f64
        );
    }

    if wanted("hands") {
        // Two worker threads whatever the machine has, as the target states.
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .expect("a 2-thread pool");
        let episodes = session.catalogue.objects.len() * 16;
        for entry in &session.hands.entries {
            let config = EpisodeConfig {
                gripper: entry.gripper().expect("the shipped hands are valid"),
                ..EpisodeConfig::default()
            };
            let runs = 3;
            let mut best = f64::INFINITY;
            let mut total = 0.0;
            let mut successes = 0;
            for _ in 0..runs {
                let started = Instant::now();
                let dataset = pool
                    .install(|| Dataset::simulate(&session.catalogue, &config))
                    .unwrap();
                let seconds = started.elapsed().as_secs_f64();
                best = best.min(seconds);
                total += seconds;
                successes = dataset
                    .instances
                    .iter()
                    .filter(|i| i.episode.outcome.is_success())
                    .count();
            }
            println!(
                "hands {}: {episodes} episodes in {:.3} s mean, {best:.3} s best of {runs} on 2 threads ({successes} successes)",
                entry.id,
                total / runs as f64
            );
        }
    }

    if wanted("experiment") {
        // The world the trials meet: simulated only when an experiment is asked for.
        let world = Dataset::simulate(&session.catalogue, &EpisodeConfig::default())
            .unwrap()
            .outcome_table(&session.catalogue);
        let oracle = world.successes();
        let perceived = experiment::perceive_catalogue(&session.catalogue).unwrap();
        let trials: usize = std::env::var("AFFORD_BENCH_TRIALS")
            .ok()
            .map(|v| v.parse().expect("AFFORD_BENCH_TRIALS: a number of trials"))
            .unwrap_or(10_000);
        // AFFORD_BENCH_APPROACHES=ontology,voting limits the approaches run.
        let only = std::env::var("AFFORD_BENCH_APPROACHES").ok();
        for approach in [
            Approach::Ontology,
            Approach::Voting,
            Approach::Hybrid,
            Approach::Thompson,
            Approach::Random,
            Approach::Oracle,
        ] {
            if only
                .as_deref()
                .is_some_and(|o| !o.split(',').any(|n| n == approach.name()))
            {
                continue;
            }
            let factory = RunnerFactory {
                documents: &documents,
                queries: &queries,
                oracle: &oracle,
                approach,
                options: PolicyOptions::default(),
            };
            let config = ExperimentConfig {
                keep_first_trial: false,
                trials,
                seed: 1,
                cap: 64,
            };
            let started = Instant::now();
            let result = experiment::run_experiment(
                &config,
                &perceived,
                &world,
                || factory.runner(),
                &|| {},
            )
            .unwrap();
            let seconds = started.elapsed().as_secs_f64();
            let attempts: usize = result.trials.iter().flat_map(|t| &t.attempts).sum();
            let [choose, write, rules, outcome] = result.timings.micros_per_attempt();
            println!(
                "experiment {}: {trials} trials in {seconds:.2} s on {} threads ({:.0} trials/s, {attempts} attempts, {:.1} µs wall per attempt)",
                approach.name(),
                rayon::current_num_threads(),
                trials as f64 / seconds,
                seconds * 1e6 / attempts as f64
            );
            println!(
                "  µs per attempt (thread time): choose {choose:.1} / write {write:.1} / rules {rules:.1} / outcome {outcome:.2}; per trial outside attempts {:.0} µs; process peak RSS so far {}",
                result.timings.setup.as_secs_f64() * 1e6 / trials as f64,
                peak_rss()
            );
        }
        println!(
            "experiment: peak RSS of the whole bench process so far (VmHWM): {}",
            peak_rss()
        );
    }
}

/// One vote, one ontology evidence read and one recorded attempt over knowledge bases of
/// 10^2, 10^4 and 10^6 attempts (AFFORD_BENCH_HISTORY=10000 stops earlier), each built through
/// the writer and the rules as an experiment builds it: random objects of the catalogue, random
/// grasps, outcomes drawn with a seeded generator, the store compacted when the writer says.
fn history(
    session: &Session,
    documents: &[afford::ontology::load::Document],
    queries: &QuerySource,
) {
    use rand::{RngExt, SeedableRng};
    let largest: usize = std::env::var("AFFORD_BENCH_HISTORY")
        .ok()
        .map(|v| {
            v.parse()
                .expect("AFFORD_BENCH_HISTORY: a number of attempts")
        })
        .unwrap_or(1_000_000);
    let mut store = KnowledgeStore::new();
    store.load_documents(documents, Graph::Ontology).unwrap();
    afford::rules::entail(&store, queries, &[Graph::Ontology]).unwrap();
    let mut writer = KnowledgeWriter::new(RuleSet::load(queries).unwrap());
    let objects: Vec<_> = session
        .catalogue
        .objects
        .iter()
        .map(|o| (o.shape.clone().unwrap(), o.size.clone().unwrap()))
        .collect();
    let outcomes = [
        Outcome::Success,
        Outcome::PositionError,
        Outcome::GraspError,
        Outcome::LiftError,
    ];
    let mut rng = rand::rngs::StdRng::seed_from_u64(1);
    let mut draw = move || {
        let (shape, size) = objects[rng.random_range(0..objects.len())].clone();
        let grasp = Grasp::ALL[rng.random_range(0..16)];
        let outcome = outcomes[rng.random_range(0..outcomes.len())];
        (shape, size, grasp, outcome)
    };
    let policy = OntologyPolicy::new(queries, false).unwrap();
    let voting = afford::policy::voting::VotingPolicy::new(
        queries,
        afford::policy::voting::Terms::EQ1,
        afford::policy::voting::Ties::Random,
        false,
    )
    .unwrap();
    let (shape, size) = (
        session.catalogue.objects[0].shape.clone().unwrap(),
        session.catalogue.objects[0].size.clone().unwrap(),
    );
    let building = Instant::now();
    for target in [100usize, 10_000, 1_000_000] {
        if target > largest {
            break;
        }
        while writer.attempts() < target {
            let (s, z, grasp, outcome) = draw();
            writer.record(&store, &s, &z, grasp, outcome).unwrap();
            if writer.compaction_due() {
                store = store.compacted().unwrap();
            }
        }
        let built = building.elapsed().as_secs_f64();
        // Best and mean of n reads: the best is this machine's floor whatever the load.
        let n = 500;
        let time = |f: &mut dyn FnMut()| {
            let (mut best, mut total) = (f64::MAX, 0.0);
            for _ in 0..n {
                let started = Instant::now();
                f();
                let us = started.elapsed().as_secs_f64() * 1e6;
                best = best.min(us);
                total += us;
            }
            (best, total / n as f64)
        };
        let (vote_best, vote_mean) = time(&mut || {
            std::hint::black_box(voting.votes(&store, &shape, &size).unwrap());
        });
        let (shape_term, size_term) = (Term::from(shape.clone()), Term::from(size.clone()));
        let (evidence_best, evidence_mean) = time(&mut || {
            std::hint::black_box(policy.evidence(&store, &shape_term, &size_term).unwrap());
        });
        // Recording: n more attempts, each timed with its compaction when one falls due.
        let (mut record_best, mut record_total) = (f64::MAX, 0.0);
        for _ in 0..n {
            let (s, z, grasp, outcome) = draw();
            let started = Instant::now();
            writer.record(&store, &s, &z, grasp, outcome).unwrap();
            if writer.compaction_due() {
                store = store.compacted().unwrap();
            }
            let us = started.elapsed().as_secs_f64() * 1e6;
            record_best = record_best.min(us);
            record_total += us;
        }
        println!(
            "history {target} attempts ({} quads, {} learned action classes, built in {built:.1} s so far): \
             vote best {vote_best:.1} µs mean {vote_mean:.1} µs; ontology evidence best {evidence_best:.1} µs \
             mean {evidence_mean:.1} µs; record one attempt best {record_best:.1} µs mean {:.1} µs \
             (each over {n} runs); peak RSS {}",
            store.oxigraph().len().unwrap(),
            store.len(Graph::Counts).unwrap(),
            record_total / n as f64,
            peak_rss()
        );
    }
}

/// Best total and best planning time (µs) of `runs` executions of a query file, the object's
/// shape and size bound, with planning as oxigraph's explanation reports it.
fn best_of(
    store: &KnowledgeStore,
    queries: &QuerySource,
    path: &str,
    shape: &oxigraph::model::NamedNode,
    size: &oxigraph::model::NamedNode,
    runs: usize,
) -> (f64, f64) {
    let (_, text) = queries.text(path).unwrap();
    let mut prepared = oxigraph::sparql::SparqlEvaluator::new()
        .parse_query(&text)
        .unwrap();
    prepared.dataset_mut().set_default_graph_as_union();
    let (mut best_total, mut best_planning) = (f64::MAX, f64::MAX);
    for _ in 0..runs {
        let bound = prepared
            .clone()
            .substitute_variable(
                oxigraph::sparql::Variable::new_unchecked("shape"),
                shape.clone(),
            )
            .substitute_variable(
                oxigraph::sparql::Variable::new_unchecked("size"),
                size.clone(),
            );
        let started = Instant::now();
        let (results, explanation) = bound.on_store(store.oxigraph()).explain();
        if let Ok(oxigraph::sparql::QueryResults::Solutions(solutions)) = results {
            for solution in solutions {
                std::hint::black_box(solution.unwrap());
            }
        }
        best_total = best_total.min(started.elapsed().as_secs_f64() * 1e6);
        let mut json = Vec::new();
        explanation.write_in_json(&mut json).unwrap();
        let json: serde_json::Value = serde_json::from_slice(&json).unwrap();
        let planning = json["planning duration in seconds"].as_f64().unwrap() * 1e6;
        best_planning = best_planning.min(planning);
    }
    (best_total, best_planning)
}

/// The process's peak resident set size, from /proc/self/status (Linux; "unknown" elsewhere).
fn peak_rss() -> String {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .map(|l| l["VmHWM:".len()..].trim().to_owned())
        })
        .unwrap_or_else(|| "unknown".to_owned())
}
