//! The simulation and experiment commands.

use super::args::{DatasetArgs, ExperimentArgs, Inputs, ObjectsArgs, ReportFormat};
use super::outputs::progress_bar;
use super::outputs::{
    chart_bytes, check_graph_output, check_output_dir, check_outputs, inferred_bytes, is_stdout,
    knowledge_bytes, write_outputs,
};
use super::results::{Summary, Transfer, curves_json, summaries_json};
use super::setup::{
    ExperimentFiles, ExperimentWorld, approach_runs, checked_level, episode_config,
    experiment_files, experiment_world, hand_config,
};
use super::{CliError, options, print, report, worlds};
use afford::dataset::Dataset;
use afford::experiment::difficulty::Difficulty;
use afford::experiment::runner::RunnerFactory;
use afford::experiment::{self, ExperimentConfig};
use afford::output::{FileFormat, format_for};
use afford::session::SessionOptions;
use std::path::Path;

/// Print each curve's check, then each drawn file's; fail (exit 1) when one differs or is
/// missing, or no curve was checked.
fn report_check(checked: &afford::figures::Checked) -> Result<(), CliError> {
    use afford::figures::Verdict;
    let mut out = String::new();
    let (mut same, mut differ) = (0, 0);
    for check in &checked.files {
        out += &match &check.verdict {
            Verdict::Same { .. } => {
                format!("same     {}: drawn again from the trials\n", check.stem)
            }
            Verdict::Differs(how) => format!("DIFFERS  {}: {how}\n", check.stem),
            Verdict::Missing(why) => format!("MISSING  {}: {why}\n", check.stem),
        };
    }
    let files_differ = checked.files.iter().filter(|c| !c.verdict.passed()).count();
    for check in &checked.curves {
        out += &match &check.verdict {
            Verdict::Same { trials, rerun } => {
                same += 1;
                format!(
                    "same     {}: its {trials} trials give it; {rerun} run again\n",
                    check.stem
                )
            }
            Verdict::Differs(how) => {
                differ += 1;
                format!("DIFFERS  {}: {how}\n", check.stem)
            }
            Verdict::Missing(why) => {
                differ += 1;
                format!("MISSING  {}: {why}\n", check.stem)
            }
        };
    }
    if !checked.files.is_empty() {
        out += &format!(
            "{} files (charts, report.md, README) drawn again from the trials, {files_differ} differ\n",
            checked.files.len() - files_differ
        );
    }
    out += &format!("{same} curves re-derived, {differ} differ\n");
    print(out.as_bytes());
    differ += files_differ;
    if differ > 0 || same == 0 {
        return Err(CliError::FiguresDiffer { differ, same });
    }
    Ok(())
}

/// `afford dataset`: simulate the catalogue (or describe a table), then write and print.
pub fn dataset(args: &DatasetArgs) -> Result<(), CliError> {
    let (world, objects, inputs) = (&args.world, &args.objects, &args.inputs);
    let paths: Vec<&Path> = [args.out.as_deref(), args.ttl.as_deref()]
        .into_iter()
        .flatten()
        .collect();
    check_outputs(&paths)?;
    if let Some(path) = args.out.as_deref() {
        format_for(path, "the training set", &[FileFormat::Csv])?;
    }
    if let Some(path) = args.ttl.as_deref() {
        check_graph_output(path, "the training set")?;
    }
    let stdout_taken = paths.iter().any(|p| is_stdout(p));
    let session = super::visit::session_visiting(inputs, objects)?;
    if let Some(path) = args.outcomes.as_deref() {
        let table = worlds::read_table(&session, path)?;
        let difficulty = Difficulty::of(
            &table.table.objects,
            &table.table.outcomes,
            table.p_success.as_deref(),
        );
        let text = if args.format == ReportFormat::Table {
            let mut text = format!("world: outcome table {}\n", table.source_name);
            text += &worlds::probability_grid(&table);
            text += &worlds::difficulty_text(&difficulty);
            text
        } else {
            worlds::difficulty_records(&difficulty).render(args.format)
        };
        report(&text, stdout_taken);
        return Ok(());
    }
    let hand = session.hands.select(world.hand.hand.as_deref())?;
    let config = episode_config(world, &hand);
    let bar = progress_bar(1, "simulating");
    let mut dataset = Dataset::simulate(&session.catalogue, &config)?;
    dataset.measure_quality(&session.catalogue)?;
    bar.finish_and_clear();
    let table = dataset.outcome_table(&session.catalogue);
    let difficulty = Difficulty::of(&table.objects, &table.outcomes, None);
    let text = if args.format == ReportFormat::Table {
        let mut text = format!(
            "world: simulated · hand {} ({})\n",
            hand.id, hand.gripper.name
        );
        text += &afford::dataset::outcome_summary(&table);
        text += &worlds::difficulty_text(&difficulty);
        let quality = afford::quality_report::QualityReport::of(&dataset, &session.catalogue);
        text += "\n";
        text += &quality.to_text(&dataset, &session.catalogue);
        text
    } else {
        worlds::difficulty_records(&difficulty).render(args.format)
    };
    report(&text, stdout_taken);
    let mut outputs: Vec<(&Path, Vec<u8>)> = Vec::new();
    if let Some(path) = args.out.as_deref() {
        outputs.push((path, dataset.to_csv(&session.catalogue)?));
    }
    if let Some(path) = args.ttl.as_deref() {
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
        outputs.push((path, knowledge_bytes(&store, path, &session.documents)?));
    }
    Ok(write_outputs(&outputs)?)
}

/// What a run compares its curve with, printed under it.
enum Comparison {
    /// A transfer's test block after training and alone.
    Transfer(Transfer),
    /// A fleet's lines against one robot alone.
    Fleet(String),
}

/// What `figures` does: write the figures into a folder, or check those committed in one.
pub enum FiguresTarget<'a> {
    /// Run every curve and write the figures there.
    Write(&'a Path),
    /// Check the figures committed there, running the first trials of each curve again.
    Check(&'a Path, afford::figures::Rerun),
}

pub fn figures(
    target: FiguresTarget<'_>,
    protocol: &super::args::ProtocolArgs,
    episodes: usize,
    outcomes: Option<&Path>,
    objects: &ObjectsArgs,
    hand: Option<&str>,
    inputs: &Inputs,
) -> Result<(), CliError> {
    use afford::figures::WorldKey;
    let (trials, seed, cap) = (protocol.trials, protocol.seed, protocol.cap);
    if trials == 0 || cap == 0 || episodes == 0 {
        return Err(CliError::Zero {
            command: "figures",
            flags: "--trials, --cap and --episodes",
        });
    }
    match target {
        FiguresTarget::Write(dir) => check_output_dir(dir)?,
        FiguresTarget::Check(dir, _) if !dir.is_dir() => {
            return Err(CliError::NoFigures {
                path: dir.to_path_buf(),
            });
        }
        FiguresTarget::Check(..) => {}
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
    let nominal = worlds::visits(
        &session,
        None,
        &hand_config(&hand),
        0,
        (episodes, seed),
        false,
    )?;
    given.insert(WorldKey::NOMINAL, nominal);
    let hand_ids: Vec<String> = session.hands.entries.iter().map(|h| h.id.clone()).collect();
    // The transfer figure when the YCB catalogue is loaded beside the lab's.
    let transfer = session
        .memberships
        .names()
        .contains(&"ycb")
        .then_some(("lab", "ycb"));
    let plan = afford::figures::plan(trials, outcomes.is_some(), &hand_ids, transfer);
    let settings = afford::figures::Settings {
        seed,
        cap,
        episodes,
        hand,
    };
    let out_dir = match target {
        FiguresTarget::Write(dir) => dir,
        FiguresTarget::Check(dir, rerun) => {
            let checks = afford::figures::check(&session, given, &plan, &settings, dir, rerun)?;
            return report_check(&checks);
        }
    };
    // Written into a folder beside the target and renamed into place whole: a failed or
    // interrupted run leaves nothing.
    let interrupt = super::outputs::on_interrupt();
    let staged = afford::output::StagedFolder::new(out_dir)?;
    interrupt.remove(staged.path());
    let trials_dir = staged.path().join("trials");
    std::fs::create_dir_all(&trials_dir).map_err(|error| afford::output::OutputError::Write {
        path: trials_dir.display().to_string(),
        error,
    })?;
    let total = afford::figures::total_trials(&plan);
    let bar = progress_bar(total, "figures");
    let report = afford::figures::run(&session, given, &plan, &settings, staged.path(), &|n| {
        bar.inc(n as u64)
    })?;
    bar.finish_and_clear();
    staged.commit()?;
    print(super::results::figures_summary(&report, out_dir).as_bytes());
    eprintln!("afford: wrote {}", out_dir.join("report.md").display());
    Ok(())
}

pub fn experiment(args: ExperimentArgs) -> Result<(), CliError> {
    let inputs = &args.inputs;
    if args.lifelong.protocol == super::args::ProtocolArg::Lifelong {
        return super::lifelong::experiment(args);
    }
    if args.lifelong.window.is_some() {
        return Err(CliError::LifelongOnly { flag: "--window" });
    }
    if args.lifelong.data.is_some() {
        return Err(CliError::LifelongOnly { flag: "--data" });
    }
    let level = checked_level(&args)?;
    let ExperimentFiles {
        kb: kb_files,
        inferred: inferred_files,
        stdout_taken,
        out_format,
    } = experiment_files(&args)?;
    let started = afford::evidence::start_time()?;
    let session = super::open(&SessionOptions {
        visit: super::visit::visit_choices(&args.visit),
        ..options(inputs, &[])
    })?;
    // One block per chosen catalogue: the lab's alone by default, train then test for a transfer.
    let protocol =
        experiment::Protocol::new(session.visits.iter().map(|(_, r)| r.clone()).collect());
    let transfer = protocol.blocks.len() > 1;
    let objects: usize = protocol.blocks.iter().map(|b| b.len()).sum();
    if objects < 2 {
        return Err(CliError::TooFewObjects { objects });
    }
    if transfer && args.outcomes.is_some() {
        return Err(CliError::OutcomesWithTransfer);
    }
    if transfer && args.robots.is_some() {
        return Err(CliError::NotWithEndpoint {
            flags: "--robots with --train/--test",
            reason: "a fleet runs the paper's one block",
        });
    }
    let remotes = approach_runs(&args, &session)?;
    let ExperimentWorld {
        hand,
        options,
        pool,
        visits,
    } = experiment_world(&args, &session, level)?;
    let config = ExperimentConfig {
        keep_first_trial: args.save_kb.is_some() || args.save_inferred.is_some(),
        trials: args.protocol.trials,
        seed: args.protocol.seed,
        cap: args.protocol.cap,
    };
    let factory = |approach| RunnerFactory {
        documents: &session.documents,
        queries: &session.queries,
        oracle: &visits.oracle,
        approach,
        options: options.clone(),
    };
    let mut curves = Vec::new();
    let mut summaries = Vec::new();
    let mut first_trials = Vec::new();
    for (index, &approach) in args.approaches.iter().enumerate() {
        let factory = factory(approach);
        let remote = remotes.get(index).cloned().flatten();
        let make_runner = || match &remote {
            Some(remote) => remote.runner(&factory, None),
            None => factory.runner(),
        };
        // A transfer also runs its test block alone, so twice the trials.
        let runs = if transfer || args.robots.is_some() {
            2
        } else {
            1
        };
        let mut lone = None;
        let bar = progress_bar(args.protocol.trials * runs, approach.name());
        let started = std::time::Instant::now();
        let (result, comparison) = pool.install(|| {
            let progress = || bar.inc(1);
            if transfer {
                experiment::protocol::run_transfer(
                    &config,
                    &protocol,
                    &visits.perceived,
                    visits.world(),
                    make_runner,
                    &progress,
                )
                .map(|t| {
                    let comparison = Transfer::of(&session.visits, &t);
                    (t.transfer, Some(Comparison::Transfer(comparison)))
                })
            } else if let (Some(remote), Some(robots)) = (&remote, args.robots) {
                super::server::fleet(remote, &factory, robots, &config, &visits, &progress).map(
                    |(fleet, lines, curve)| {
                        lone = Some(curve);
                        (fleet, Some(Comparison::Fleet(lines)))
                    },
                )
            } else {
                experiment::run_experiment(
                    &config,
                    &visits.perceived,
                    visits.world(),
                    make_runner,
                    &progress,
                )
                .map(|r| (r, None))
            }
        })?;
        bar.finish_and_clear();
        let elapsed = started.elapsed();
        let mut result = result;
        first_trials.push(result.first_trial.take());
        if args.format == ReportFormat::Table {
            let world = match visits.outcomes {
                experiment::Outcomes::Table(_) => visits.describe(),
                _ => format!("{} · hand {}", visits.describe(), hand.id),
            };
            let mut out = super::results::curve_text(&args, &result, &world, elapsed);
            match &comparison {
                Some(Comparison::Transfer(transfer)) => out += &transfer.text(),
                Some(Comparison::Fleet(lines)) => out += lines,
                None => {}
            }
            out += &super::results::capped_visits_line(&result.trials, &visits.ids);
            report(&out, stdout_taken);
        }
        let summary = |approach: &str, transfer| Summary {
            approach: approach.to_owned(),
            trials: args.protocol.trials,
            seed: args.protocol.seed,
            cap: args.protocol.cap,
            seconds: elapsed.as_secs_f64(),
            transfer,
        };
        let transfer = match comparison {
            Some(Comparison::Transfer(transfer)) => Some(transfer),
            _ => None,
        };
        summaries.push(summary(&result.policy, transfer));
        curves.push((result.policy, result.curve));
        if let Some(curve) = lone {
            // The lone robot's curve beside the fleet's.
            summaries.push(summary(&curve.0, None));
            curves.push(curve);
        }
    }
    let results: Vec<(Summary, &afford::experiment::curve::Curve)> = summaries
        .into_iter()
        .zip(curves.iter().map(|(_, c)| c))
        .collect();
    match args.format {
        ReportFormat::Table => {}
        ReportFormat::Csv => report(
            &afford::experiment::curve::curves_csv(&curves),
            stdout_taken,
        ),
        ReportFormat::Json => report(&curves_json(&results), stdout_taken),
    }
    // Every output is computed before any is written: a failure leaves none of them.
    let mut outputs: Vec<(&Path, Vec<u8>)> = Vec::new();
    if let Some(path) = &args.out {
        let bytes = match out_format {
            Some(FileFormat::Json) => curves_json(&results),
            _ => afford::experiment::curve::curves_csv(&curves),
        };
        outputs.push((path, bytes.into_bytes()));
    }
    if let Some(path) = &args.summary {
        outputs.push((path, summaries_json(&results).into_bytes()));
    }
    if let Some(path) = &args.chart {
        let series: Vec<afford::report::Series> = curves
            .iter()
            .map(|(label, curve)| afford::report::Series {
                label: label.clone(),
                curve: curve.clone(),
            })
            .collect();
        let title = format!(
            "Mean attempts per object position, {} trials",
            args.protocol.trials
        );
        let axis = afford::report::XAxis::positions();
        outputs.push((path, chart_bytes(path, &title, &axis, &series)?));
    }
    // Each approach's first trial, kept as it ended: one whole trial, not learned again.
    for (index, store) in first_trials.into_iter().enumerate() {
        let Some(store) = store else { continue };
        if let Some(path) = kb_files.get(index) {
            let run = super::setup::run_record(&args, &hand, level, started);
            super::trust::record_evidence(&store, &session.queries, &run)?;
            outputs.push((path, knowledge_bytes(&store, path, &session.documents)?));
        }
        if let Some(path) = inferred_files.get(index) {
            outputs.push((path, inferred_bytes(&store, path)?));
        }
    }
    Ok(write_outputs(&outputs)?)
}
