//! `experiment --protocol lifelong`: one knowledge base for the whole run, reported as windows of
//! visits; saved with `--save-kb` and continued with `--data`.

use super::args::ExperimentArgs;
use super::args::ReportFormat;
use super::outputs::progress_bar;
use super::outputs::{chart_bytes, inferred_bytes, knowledge_bytes, write_outputs};
use super::setup::{
    ExperimentFiles, ExperimentWorld, approach_runs, checked_level, experiment_files,
    experiment_world,
};
use super::{CliError, options, report};
use afford::experiment::lifelong::{self, Lifetime, Position, Window};
use afford::experiment::runner::RunnerFactory;
use afford::experiment::{self, TrialRunner};
use afford::session::SessionOptions;
use afford::store::{Graph, KnowledgeStore};
use std::path::{Path, PathBuf};

/// Orders of objects in a window when `--window` is not given.
const ORDERS_PER_WINDOW: usize = 10;

pub fn experiment(args: ExperimentArgs) -> Result<(), CliError> {
    let inputs = &args.inputs;
    let level = checked_level(&args)?;
    let keeps_local =
        args.lifelong.data.is_some() || args.save_kb.is_some() || args.save_inferred.is_some();
    if args.robots.is_some() && keeps_local {
        return Err(CliError::NotWithEndpoint {
            flags: "--robots with --data, --save-kb or --save-inferred",
            reason: "a fleet's lifetime lives on the server (afford export --endpoint reads it)",
        });
    }
    if args.summary.is_some() {
        return Err(CliError::WithoutEffect {
            flag: "--summary with --protocol lifelong".to_owned(),
            reason:
                "expected the paper's protocol: a lifetime's windows are in --out and --format json"
                    .to_owned(),
        });
    }
    let ExperimentFiles {
        kb: kb_files,
        inferred: inferred_files,
        stdout_taken,
        out_format,
    } = experiment_files(&args)?;
    let started = afford::evidence::start_time()?;
    let data: Vec<PathBuf> = args.lifelong.data.iter().cloned().collect();
    let session = super::open(&SessionOptions {
        visit: super::visit::visit_choices(&args.visit),
        ..options(inputs, &data)
    })?;
    // Where the lifetime resumes, and what it had learned (without what saving it added).
    let saved = match &args.lifelong.data {
        None => None,
        Some(path) => {
            let position = lifelong::saved_position(&session.store, &session.queries)?
                .ok_or_else(|| CliError::NoLifetime { path: path.clone() })?;
            if position.seed != args.protocol.seed {
                return Err(CliError::LifetimeSeed {
                    path: path.clone(),
                    saved: position.seed,
                    given: args.protocol.seed,
                });
            }
            Some((
                position,
                session.store.triples(&[Graph::Learned, Graph::Counts])?,
            ))
        }
    };
    let protocol =
        experiment::Protocol::new(session.visits.iter().map(|(_, r)| r.clone()).collect());
    if protocol.blocks.len() > 1 && args.outcomes.is_some() {
        return Err(CliError::OutcomesWithTransfer);
    }
    let remotes = approach_runs(&args, &session)?;
    let ExperimentWorld {
        hand,
        options,
        visits,
        ..
    } = experiment_world(&args, &session, level)?;
    let width = args
        .lifelong
        .window
        .unwrap_or(ORDERS_PER_WINDOW * protocol.positions());
    let world_text = match visits.outcomes {
        experiment::Outcomes::Table(_) => visits.describe(),
        _ => format!("{} · hand {}", visits.describe(), hand.id),
    };
    let mut series: Vec<(String, Vec<Window>)> = Vec::new();
    let mut outputs: Vec<(&Path, Vec<u8>)> = Vec::new();
    let mut start_visits = 0;
    for (index, approach_arg) in args.approaches.iter().enumerate() {
        let factory = RunnerFactory {
            documents: &session.documents,
            queries: &session.queries,
            oracle: &visits.oracle,
            approach: *approach_arg,
            options: options.clone(),
        };
        let remote = remotes.get(index).cloned().flatten();
        let bar = progress_bar(args.protocol.trials, factory.approach.name());
        let progress = || bar.inc(1);
        let clock = std::time::Instant::now();
        let cap = args.protocol.cap;
        let (lifetimes, runner) = match (&remote, args.robots) {
            (Some(remote), Some(robots)) => {
                let lifetimes = experiment::remote::run_fleet_lifetimes(
                    &protocol,
                    &visits.perceived,
                    visits.world(),
                    robots,
                    (args.protocol.seed, args.protocol.trials, cap),
                    |robot| remote.runner(&factory, Some(robot)),
                    &progress,
                )?;
                (lifetimes, None)
            }
            _ => {
                let mut runner: TrialRunner = match &remote {
                    Some(remote) => remote.runner(&factory, None)?,
                    None => factory.runner()?,
                };
                let start = match &saved {
                    Some((position, triples)) => {
                        let rules = runner.writer.rules().clone();
                        runner.writer = lifelong::resume(&runner.store, rules, triples.clone())?
                            .class_per_attempt(args.lifelong.class_per_attempt);
                        *position
                    }
                    None => Position {
                        seed: args.protocol.seed,
                        ..Position::default()
                    },
                };
                let lifetime = lifelong::run_lifetime(
                    &mut runner,
                    &protocol,
                    &visits.perceived,
                    visits.world(),
                    (start, args.protocol.trials, cap),
                    &progress,
                )?;
                (vec![lifetime], Some(runner))
            }
        };
        bar.finish_and_clear();
        let elapsed = clock.elapsed();
        let first = &lifetimes[0];
        start_visits = first.start.visits;
        let all: Vec<&[lifelong::VisitRecord]> =
            lifetimes.iter().map(|l| l.visits.as_slice()).collect();
        let windows = lifelong::windows(&all, first.start.visits, width);
        let name = match args.robots {
            Some(robots) => format!("{}-fleet{robots}", first.policy),
            None => first.policy.clone(),
        };
        if args.format == ReportFormat::Table {
            let store = runner.as_ref().map(|r| &r.store);
            let text = lifetime_text(&args, &lifetimes, &windows, &world_text, store)?;
            report(
                &format!("{text}{:.2} s\n\n", elapsed.as_secs_f64()),
                stdout_taken,
            );
        }
        series.push((name, windows));
        if let Some(runner) = runner {
            if let Some(path) = kb_files.get(index) {
                let run = super::setup::run_record(&args, &hand, level, started);
                super::trust::record_evidence(&runner.store, &session.queries, &run)?;
                runner
                    .store
                    .insert_triples(&lifelong::position_triples(&first.end()), Graph::Learned)
                    .map_err(afford::Error::from)?;
                outputs.push((
                    path,
                    knowledge_bytes(&runner.store, path, &session.documents)?,
                ));
            }
            if let Some(path) = inferred_files.get(index) {
                outputs.push((path, inferred_bytes(&runner.store, path)?));
            }
        }
    }
    match args.format {
        ReportFormat::Table => {}
        ReportFormat::Csv => report(&lifelong::windows_csv(&series), stdout_taken),
        ReportFormat::Json => report(&windows_json(&series), stdout_taken),
    }
    if let Some(path) = &args.out {
        let bytes = match out_format {
            Some(afford::output::FileFormat::Json) => windows_json(&series),
            _ => lifelong::windows_csv(&series),
        };
        outputs.push((path, bytes.into_bytes()));
    }
    if let Some(path) = &args.chart {
        let curves: Vec<afford::report::Series> = series
            .iter()
            .map(|(label, windows)| afford::report::Series {
                label: label.clone(),
                curve: lifelong::windows_curve(windows, args.protocol.cap),
            })
            .collect();
        let axis = afford::report::XAxis {
            label: format!("visit (the last of each window of {width})"),
            first: start_visits + width,
            step: width,
        };
        let title =
            format!("Lifelong learning: mean attempts per visit, windows of {width} visits");
        outputs.push((path, chart_bytes(path, &title, &axis, &curves)?));
    }
    Ok(write_outputs(&outputs)?)
}

/// One approach's lifetime as text: the header, a line per window, the timings and what the
/// knowledge base holds at the end.
fn lifetime_text(
    args: &ExperimentArgs,
    lifetimes: &[Lifetime],
    windows: &[Window],
    world: &str,
    store: Option<&KnowledgeStore>,
) -> Result<String, afford::Error> {
    let first = &lifetimes[0];
    let end = first.end();
    let made: usize = lifetimes
        .iter()
        .map(|l| l.end().attempts - l.start.attempts)
        .sum();
    let mut out = format!(
        "approach {} · lifelong · orders {}-{} ({} visits, {made} attempts{}) · seed {} · cap {} · world: {world}\n",
        first.policy,
        first.start.orders + 1,
        end.orders,
        end.visits - first.start.visits,
        match lifetimes.len() {
            1 => String::new(),
            n => format!(", each of {n} robots"),
        },
        args.protocol.seed,
        args.protocol.cap,
    );
    out += "first_visit  last_visit  mean_attempts  ci95_low  ci95_high  cap_hits\n";
    for w in windows {
        out += &format!(
            "{:>11}  {:>10}  {:>13.3}  {:>8.3}  {:>9.3}  {:>8}\n",
            w.first_visit, w.last_visit, w.mean, w.ci95_low, w.ci95_high, w.cap_hits
        );
    }
    let mut timings = afford::experiment::AttemptTimings::default();
    for lifetime in lifetimes {
        timings += lifetime.timings;
    }
    let [choose, write, rules, outcome] = timings.micros_per_attempt();
    out += &format!(
        "µs per attempt (thread time): choose {choose:.1} / write {write:.1} / rules {rules:.1} / outcome {outcome:.2}\n"
    );
    if let Some(store) = store {
        out += &format!(
            "knowledge: {} learned triples, {} learned classes, after {} attempts in its lifetime\n",
            store.len(Graph::Learned)?,
            learned_classes(store)?,
            end.attempts
        );
    }
    Ok(out)
}

/// The OWL classes of the learned namespace in the learned graph (object types and actions).
fn learned_classes(store: &KnowledgeStore) -> Result<usize, afford::Error> {
    use afford::ontology::vocab::{LEARNED, OWL, RDF};
    let (rdf_type, class) = (format!("{RDF}type"), format!("{OWL}Class"));
    Ok(store
        .triples(&[Graph::Learned])?
        .iter()
        .filter(|t| {
            t.predicate.as_str() == rdf_type
                && t.object.to_string() == format!("<{class}>")
                && t.subject.to_string().starts_with(&format!("<{LEARNED}"))
        })
        .count())
}

/// The windows as JSON, per approach.
fn windows_json(series: &[(String, Vec<Window>)]) -> String {
    let approaches: Vec<serde_json::Value> = series
        .iter()
        .map(|(name, windows)| {
            serde_json::json!({
                "approach": name,
                "windows": windows.iter().map(|w| serde_json::json!({
                    "first_visit": w.first_visit,
                    "last_visit": w.last_visit,
                    "mean_attempts": w.mean,
                    "ci95_low": w.ci95_low,
                    "ci95_high": w.ci95_high,
                    "visits": w.visits,
                    "cap_hits": w.cap_hits,
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    super::records::json_text(&serde_json::Value::Array(approaches))
}
