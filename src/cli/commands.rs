//! The simulation and experiment commands.

use super::args::{ApproachArg, HybridArgs, Inputs, NoiseArgs, ObjectsArgs, VotingArgs, WorldArgs};
use super::outputs::{inferred_bytes, knowledge_bytes, write_outputs};
use super::{options, print, worlds};
use afford::Error;
use afford::approach::{Approach, PolicyOptions, RunnerFactory};
use afford::catalogues::CatalogueChoice;
use afford::dataset::Dataset;
use afford::domain::{Force, Grasp, Region};
use afford::error::write_atomically;
use afford::experiment::difficulty::Difficulty;
use afford::experiment::world;
use afford::experiment::{self, ExperimentConfig, TrialRunner};
use afford::hands::Hand;
use afford::policy::voting::{Terms, Ties};
use afford::session::{Session, SessionOptions};
use afford::simulation::{self, EpisodeConfig, Noise};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rand::SeedableRng;
use rand::rngs::StdRng;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

fn episode_config(world: &WorldArgs, hand: &Hand) -> EpisodeConfig {
    EpisodeConfig {
        noise: Noise {
            position_m: world.position_noise,
            yaw_rad: world.yaw_noise.to_radians(),
            friction_rel: world.friction_noise,
        },
        noise_seed: world.noise_seed,
        ..hand_config(hand)
    }
}

/// The nominal episode configuration with this hand.
fn hand_config(hand: &Hand) -> EpisodeConfig {
    EpisodeConfig {
        gripper: hand.gripper.clone(),
        ..EpisodeConfig::default()
    }
}

/// A progress bar on a terminal's standard error; hidden otherwise.
fn progress_bar(length: usize, what: &str) -> ProgressBar {
    let bar = ProgressBar::new(length as u64);
    if std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({eta})")
                .expect("a valid template")
                .progress_chars("=> "),
        );
        bar.set_message(what.to_owned());
    } else {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar
}

pub fn simulate(
    object: &str,
    region: &str,
    force: &str,
    render: Option<&Path>,
    world: &WorldArgs,
    inputs: &Inputs,
) -> Result<(), Error> {
    let region: Region = region.parse()?;
    let force: Force = force.parse()?;
    let session = Session::open(&options(inputs, &[]))?;
    // Any loaded object, whatever its catalogue.
    let entry = session.objects.find(object)?;
    let model = entry.model()?;
    let hand = session.hands.select(world.hand.hand.as_deref())?;
    let mut config = episode_config(world, &hand);
    config.record_frames = render.is_some();
    let episode = simulation::simulate(&model, Grasp::new(region, force), &config)
        .map_err(|e| Error::Invalid(format!("object <{}>: {e}", entry.iri.as_str())))?;
    let quality = simulation::quality::grasp_quality(
        &episode.squeeze_contacts,
        simulation::quality::characteristic_length(&model),
    )
    .map_err(|e| Error::Invalid(format!("object <{}>: {e}", entry.iri.as_str())))?;
    let out = format!(
        "object         {object}\nhand           {}\ngrasp          {region} / {force}\nforce          {:.2} N per finger\noutcome        {}\ncause          {}\nlift height    {:.4} m\nslip           {:.4} m\npeak force     {:.2} N\nsteps          {}\nquality        epsilon {:.4} · volume {:.6} ({} contacts at the squeeze)\n",
        hand.id,
        episode.force_newtons,
        episode.outcome,
        episode.cause,
        episode.lift_height_m,
        episode.slip_m,
        episode.peak_force_n,
        episode.steps,
        quality.epsilon,
        quality.volume,
        episode.squeeze_contacts.len()
    );
    print(out.as_bytes());
    if let Some(path) = render {
        write_atomically(path, simulation::render_svg(&model, &episode).as_bytes())?;
        eprintln!("afford: wrote {}", path.display());
    }
    Ok(())
}

pub fn dataset(
    out: Option<&Path>,
    ttl: Option<&Path>,
    outcomes: Option<&Path>,
    world: &WorldArgs,
    objects: &ObjectsArgs,
    inputs: &Inputs,
) -> Result<(), Error> {
    let session = super::visit::session_visiting(inputs, objects)?;
    if let Some(path) = outcomes {
        let table = worlds::read_table(&session, path)?;
        let difficulty = Difficulty::of(
            &table.table.objects,
            &table.table.outcomes,
            table.p_success.as_deref(),
        );
        let mut text = format!("world: outcome table {}\n", table.source_name);
        text += &worlds::probability_grid(&table);
        text += &worlds::difficulty_text(&difficulty);
        print(text.as_bytes());
        return Ok(());
    }
    let hand = session.hands.select(world.hand.hand.as_deref())?;
    let config = episode_config(world, &hand);
    let bar = progress_bar(1, "simulating");
    let dataset = Dataset::simulate(&session.catalogue, &config)?;
    bar.finish_and_clear();
    let table = dataset.outcome_table(&session.catalogue);
    let mut text = format!(
        "world: simulated · hand {} ({})\n",
        hand.id, hand.gripper.name
    );
    text += &afford::dataset::outcome_summary(&table);
    text += &worlds::difficulty_text(&Difficulty::of(&table.objects, &table.outcomes, None));
    let quality = afford::quality_report::QualityReport::of(&dataset, &session.catalogue);
    text += "\n";
    text += &quality.to_text(&dataset, &session.catalogue);
    print(text.as_bytes());
    let mut outputs: Vec<(&Path, Vec<u8>)> = Vec::new();
    if let Some(path) = out {
        outputs.push((path, dataset.to_csv(&session.catalogue)?));
    }
    if let Some(path) = ttl {
        let rules = afford::rules::RuleSet::load(&session.queries)?;
        let store = session.store.clone();
        let mut writer = afford::knowledge::KnowledgeWriter::new(rules);
        for instance in &dataset.instances {
            let object = &session.catalogue.objects[instance.object];
            let (Some(shape), Some(size)) = (&object.shape, &object.size) else {
                continue;
            };
            writer.record(
                &store,
                shape,
                size,
                instance.grasp,
                instance.episode.outcome,
            )?;
        }
        outputs.push((path, knowledge_bytes(&store, path)?));
    }
    write_outputs(&outputs)
}

pub struct ExperimentArgs {
    pub approaches: Vec<ApproachArg>,
    pub trials: usize,
    pub seed: u64,
    pub cap: usize,
    pub visit: Vec<CatalogueChoice>,
    pub threads: Option<usize>,
    pub literal: bool,
    pub voting: VotingArgs,
    pub hybrid: HybridArgs,
    pub noise: NoiseArgs,
    pub outcomes: Option<PathBuf>,
    pub hand: Option<String>,
    pub out: Option<PathBuf>,
    pub save_kb: Option<PathBuf>,
    pub save_inferred: Option<PathBuf>,
}

fn approach_of(arg: ApproachArg) -> Approach {
    match arg {
        ApproachArg::Ontology => Approach::Ontology,
        ApproachArg::Voting => Approach::Voting,
        ApproachArg::Random => Approach::Random,
        ApproachArg::Oracle => Approach::Oracle,
        ApproachArg::Thompson => Approach::Thompson,
        ApproachArg::Hybrid => Approach::Hybrid,
    }
}

pub(super) fn policy_options(literal: bool, voting: &VotingArgs) -> Result<PolicyOptions, Error> {
    let terms: Terms = voting
        .terms
        .parse()
        .map_err(|e| Error::Invalid(format!("--terms: {e}")))?;
    let ties: Ties = voting.ties.parse()?;
    Ok(PolicyOptions {
        literal,
        terms,
        ties,
        no_repeat: voting.no_repeat,
        ..PolicyOptions::default()
    })
}

pub fn vote(
    object: &str,
    data: &[PathBuf],
    voting: &VotingArgs,
    seed: u64,
    outcomes: Option<&Path>,
    inputs: &Inputs,
) -> Result<(), Error> {
    use afford::policy::voting::{VotingPolicy, vote_table_text};
    use afford::policy::{Perceived, Policy, Situation};
    let voting_options = policy_options(false, voting)?;
    let session = Session::open(&options(inputs, data))?;
    let perceived: &Perceived = &worlds::perceived_object(&session, outcomes, object)?;
    let mut policy = VotingPolicy::new(
        &session.queries,
        voting_options.terms,
        voting_options.ties,
        voting_options.no_repeat,
    )?;
    let rows = policy.votes(&session.store, &perceived.shape, &perceived.size)?;
    let mut rng = StdRng::seed_from_u64(seed);
    let choice = policy.choose(
        &Situation {
            store: &session.store,
            object: perceived,
            tried: &[],
        },
        &mut rng,
    )?;
    let mut out = format!(
        "object {object} · terms {} · ties {}
",
        voting_options.terms, voting_options.ties
    );
    out += &vote_table_text(&rows, choice.grasp, voting_options.terms);
    out += &format!(
        "chosen: {} ({})
",
        choice.grasp, choice.reason
    );
    print(out.as_bytes());
    Ok(())
}

pub fn figures(
    out_dir: &Path,
    protocol: &super::args::ProtocolArgs,
    episodes: usize,
    outcomes: Option<&Path>,
    objects: &ObjectsArgs,
    hand: Option<&str>,
    inputs: &Inputs,
) -> Result<(), Error> {
    use afford::figures::WorldKey;
    let (trials, seed, cap) = (protocol.trials, protocol.seed, protocol.cap);
    if trials == 0 || cap == 0 || episodes == 0 {
        return Err(Error::Invalid(
            "figures: --trials, --cap and --episodes must be at least 1".to_owned(),
        ));
    }
    let session = super::visit::session_visiting(inputs, objects)?;
    let mut given = std::collections::HashMap::new();
    if let Some(path) = outcomes {
        given.insert(
            WorldKey::Table,
            experiment::Visits::table(worlds::read_table(&session, path)?),
        );
    }
    let hand = session.hands.select(hand)?;
    let nominal = worlds::visits(&session, None, &hand_config(&hand), 0, episodes, seed)?;
    given.insert(WorldKey::NOMINAL, nominal);
    std::fs::create_dir_all(out_dir).map_err(|error| Error::Write {
        path: out_dir.display().to_string(),
        error,
    })?;
    let hand_ids: Vec<String> = session.hands.entries.iter().map(|h| h.id.clone()).collect();
    // The transfer figure when the YCB catalogue is loaded beside the lab's.
    let transfer = session
        .memberships
        .names()
        .contains(&"ycb")
        .then_some(("lab", "ycb"));
    let plan = afford::figures::plan(trials, outcomes.is_some(), &hand_ids, transfer);
    let total = afford::figures::total_trials(&plan);
    let bar = progress_bar(total, "figures");
    let settings = afford::figures::Settings {
        seed,
        cap,
        episodes,
        hand,
    };
    let report = afford::figures::run(&session, given, &plan, &settings, out_dir, &|n| {
        bar.inc(n as u64)
    })?;
    bar.finish_and_clear();
    print(report.as_bytes());
    eprintln!("afford: wrote {}", out_dir.join("report.md").display());
    Ok(())
}

pub fn experiment(args: ExperimentArgs, inputs: &Inputs) -> Result<(), Error> {
    if args.trials == 0 || args.cap == 0 {
        return Err(Error::Invalid(
            "experiment: --trials and --cap must be at least 1".to_owned(),
        ));
    }
    let level = world::parse_noise_level(&args.noise.noise)?;
    let started = afford::evidence::start_time()?;
    let session = Session::open(&SessionOptions {
        visit: args.visit.clone(),
        ..options(inputs, &[])
    })?;
    // One block per chosen catalogue: the lab's alone by default, train then test for a transfer.
    let protocol =
        experiment::Protocol::new(session.visits.iter().map(|(_, r)| r.clone()).collect());
    let transfer = protocol.blocks.len() > 1;
    if transfer && args.outcomes.is_some() {
        return Err(Error::Invalid(
            "--outcomes with --train/--test: a table's objects are one catalogue".to_owned(),
        ));
    }
    let hand = session.hands.select(args.hand.as_deref())?;
    let options = PolicyOptions {
        switch: args.hybrid.switch,
        diagnosis: !args.hybrid.no_diagnosis,
        ..policy_options(args.literal, &args.voting)?
    };
    let config = ExperimentConfig {
        trials: args.trials,
        seed: args.seed,
        cap: args.cap,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .map_err(|e| Error::Invalid(format!("--threads: {e}")))?;
    let visits = pool.install(|| {
        worlds::visits(
            &session,
            args.outcomes.as_deref(),
            &hand_config(&hand),
            level,
            args.noise.episodes,
            args.seed,
        )
    })?;
    let factory = |approach| RunnerFactory {
        documents: &session.documents,
        queries: &session.queries,
        oracle: &visits.oracle,
        approach,
        options: options.clone(),
    };
    let mut curves = Vec::new();
    for approach_arg in &args.approaches {
        let approach = approach_of(*approach_arg);
        let factory = factory(approach);
        // A transfer also runs its test block alone, so twice the trials.
        let runs = if transfer { 2 } else { 1 };
        let bar = progress_bar(args.trials * runs, approach.name());
        let started = std::time::Instant::now();
        let (result, comparison) = pool.install(|| {
            let progress = || bar.inc(1);
            if transfer {
                experiment::protocol::run_transfer(
                    &config,
                    &protocol,
                    &visits.perceived,
                    visits.world(),
                    || factory.runner(),
                    &progress,
                )
                .map(|t| {
                    let lines = super::visit::transfer_lines(&session.visits, &t);
                    (t.transfer, Some(lines))
                })
            } else {
                experiment::run_experiment(
                    &config,
                    &visits.perceived,
                    visits.world(),
                    || factory.runner(),
                    &progress,
                )
                .map(|r| (r, None))
            }
        })?;
        bar.finish_and_clear();
        let elapsed = started.elapsed();
        let mut out = format!(
            "approach {} · {} trials · seed {} · cap {} · world: {}\n",
            result.policy,
            args.trials,
            args.seed,
            args.cap,
            match visits.outcomes {
                experiment::Outcomes::Table(_) => visits.describe(),
                _ => format!("{} · hand {}", visits.describe(), hand.id),
            }
        );
        out += "position  mean_attempts  ci95_low  ci95_high  cap_hits\n";
        for p in &result.curve.points {
            out += &format!(
                "{:>8}  {:>13.3}  {:>8.3}  {:>9.3}  {:>8}\n",
                p.position, p.mean, p.ci95_low, p.ci95_high, p.cap_hits
            );
        }
        let [choose, write, rules, outcome] = result.timings.micros_per_attempt();
        let last = result.curve.points.len();
        out += &format!(
            "µs per attempt (thread time): choose {choose:.1} / write {write:.1} / rules {rules:.1} / outcome {outcome:.2}\n"
        );
        out += &format!(
            "mean over positions 2-{last}: {:.3} · cap_hits {} · {:.2} s\n\n",
            result.curve.mean_over(2, last),
            result.curve.cap_hits(),
            elapsed.as_secs_f64()
        );
        if let Some(lines) = comparison {
            out += &lines;
        }
        out += &capped_visits_line(&result.trials, &visits.ids);
        print(out.as_bytes());
        curves.push((result.policy, result.curve));
    }
    // Every output is computed before any is written: a failure leaves none of them.
    let mut outputs: Vec<(&Path, Vec<u8>)> = Vec::new();
    if let Some(path) = &args.out {
        outputs.push((
            path,
            afford::experiment::curve::curves_csv(&curves).into_bytes(),
        ));
    }
    if args.save_kb.is_some() || args.save_inferred.is_some() {
        // Replay the first trial of the first approach into a fresh store: one whole trial.
        let approach = approach_of(
            args.approaches
                .first()
                .copied()
                .unwrap_or(ApproachArg::Ontology),
        );
        let mut runner: TrialRunner = factory(approach).runner()?;
        let mut rng = StdRng::seed_from_u64(experiment::trial_seed(args.seed, 0));
        let order = if transfer {
            protocol.orders(1, args.seed).remove(0)
        } else {
            experiment::orders(visits.perceived.len(), 1, args.seed).remove(0)
        };
        runner.run(
            &visits.perceived,
            visits.world(),
            &order,
            args.cap,
            &mut rng,
        )?;
        if let Some(path) = &args.save_kb {
            let run = super::trust::RunRecord {
                seed: args.seed,
                hand: &hand.id,
                outcomes: args.outcomes.as_deref(),
                noise: level,
                episodes: args.noise.episodes,
                started,
            };
            super::trust::record_evidence(&runner.store, &session.queries, &run)?;
            outputs.push((path, knowledge_bytes(&runner.store, path)?));
        }
        if let Some(path) = &args.save_inferred {
            outputs.push((path, inferred_bytes(&runner.store, path)?));
        }
    }
    write_outputs(&outputs)
}

/// Which objects' visits ended at the cap without a success, so a user sees an unliftable object.
fn capped_visits_line(trials: &[afford::experiment::TrialRecord], ids: &[String]) -> String {
    let mut counts = vec![0usize; ids.len()];
    for trial in trials {
        for (&object, &capped) in trial.order.iter().zip(&trial.capped) {
            counts[object] += usize::from(capped);
        }
    }
    let named: Vec<String> = counts
        .iter()
        .enumerate()
        .filter(|(_, n)| **n > 0)
        .map(|(i, n)| format!("{} ({n})", ids[i]))
        .collect();
    if named.is_empty() {
        String::new()
    } else {
        format!(
            "visits ended at the cap without a success: {}\n\n",
            named.join(", ")
        )
    }
}
