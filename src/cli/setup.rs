//! What both protocols of `experiment` check and build before any work: the counts and noise
//! level, the output files, the server's runs and the world.

use super::args::{ExperimentArgs, VotingArgs, WorldArgs};
use super::outputs::{check_graph_output, check_outputs, is_stdout, per_approach};
use super::{CliError, worlds};
use afford::Error;
use afford::approach::PolicyOptions;
use afford::experiment::{self, remote::RemoteRun};
use afford::hands::Hand;
use afford::output::{FileFormat, format_for};
use afford::policy::voting::{Terms, Ties};
use afford::session::Session;
use afford::simulation::{EpisodeConfig, Noise};
use afford::world;
use std::path::{Path, PathBuf};

/// The noise level of an experiment, once its counts are checked to be at least 1.
pub(super) fn checked_level(args: &ExperimentArgs) -> Result<u8, CliError> {
    if args.protocol.trials == 0 || args.protocol.cap == 0 {
        return Err(CliError::Zero {
            command: "experiment",
            flags: "--trials and --cap",
        });
    }
    Ok(world::parse_noise_level(&args.noise.noise)?)
}

/// An experiment's saved graphs, one per approach when there are several, and whether an
/// output is standard output; every output file is checked before any work.
pub(super) struct ExperimentFiles {
    pub kb: Vec<PathBuf>,
    pub inferred: Vec<PathBuf>,
    pub stdout_taken: bool,
    /// The format `--out` names by its extension (CSV or JSON).
    pub out_format: Option<FileFormat>,
}

pub(super) fn experiment_files(args: &ExperimentArgs) -> Result<ExperimentFiles, CliError> {
    let several = args.approaches.len() > 1;
    let graph_files = |path: &Option<PathBuf>| -> Vec<PathBuf> {
        path.iter()
            .flat_map(|p| {
                args.approaches
                    .iter()
                    .map(move |a| per_approach(p, a.name(), several))
            })
            .collect()
    };
    let (kb, inferred) = (graph_files(&args.save_kb), graph_files(&args.save_inferred));
    let mut paths: Vec<&Path> = args
        .out
        .iter()
        .chain(&args.chart)
        .chain(&args.summary)
        .map(PathBuf::as_path)
        .collect();
    paths.extend(kb.iter().chain(&inferred).map(PathBuf::as_path));
    check_outputs(&paths)?;
    if let Some(path) = &args.summary {
        format_for(path, "the summary", &[FileFormat::Json])?;
    }
    let out_format = args
        .out
        .as_deref()
        .map(|p| format_for(p, "the curves", &[FileFormat::Csv, FileFormat::Json]))
        .transpose()?;
    for path in &kb {
        check_graph_output(path, "the knowledge base")?;
    }
    for path in &inferred {
        check_graph_output(path, "the inferred graph")?;
    }
    let stdout_taken = paths.iter().any(|p| is_stdout(p));
    Ok(ExperimentFiles {
        kb,
        inferred,
        stdout_taken,
        out_format,
    })
}

/// The world an experiment runs in, with its hand, the policies' options and the worker pool.
pub(super) struct ExperimentWorld {
    pub hand: Hand,
    pub options: PolicyOptions,
    pub pool: rayon::ThreadPool,
    pub visits: experiment::Visits,
}

pub(super) fn experiment_world(
    args: &ExperimentArgs,
    session: &Session,
    level: u8,
) -> Result<ExperimentWorld, CliError> {
    let hand = session.hands.select(args.hand.hand.as_deref())?;
    let options = PolicyOptions {
        switch: args.hybrid.switch,
        diagnosis: !args.hybrid.no_diagnosis,
        class_per_attempt: args.lifelong.class_per_attempt,
        ..policy_options(args.literal, &args.voting)?
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .map_err(|error| CliError::Threads { error })?;
    let visits = pool.install(|| {
        worlds::visits(
            session,
            args.outcomes.as_deref(),
            &hand_config(&hand),
            level,
            (args.noise.episodes, args.protocol.seed),
            args.verbose,
        )
    })?;
    Ok(ExperimentWorld {
        hand,
        options,
        pool,
        visits,
    })
}

/// Each approach's run on the server (none without `--endpoint`), asked before any work: a
/// server that is down is reported at once, and each approach's run is checked to be new there.
pub(super) fn approach_runs(
    args: &ExperimentArgs,
    session: &Session,
) -> Result<Vec<Option<RemoteRun>>, CliError> {
    let remote = super::server::open_run(&args.server, args.run_id.as_deref(), session)?;
    let names: Vec<&str> = args.approaches.iter().map(|a| a.name()).collect();
    Ok(super::server::runs(remote.as_ref(), &names, session)?)
}

/// What a saved knowledge base records of the run that learned it (its PROV-O activity).
pub(super) fn run_record<'a>(
    args: &'a ExperimentArgs,
    hand: &'a Hand,
    level: u8,
    started: oxsdatatypes::DateTime,
) -> super::trust::RunRecord<'a> {
    super::trust::RunRecord {
        seed: args.protocol.seed,
        hand: &hand.id,
        outcomes: args.outcomes.as_deref(),
        noise: level,
        episodes: args.noise.episodes,
        started,
    }
}

/// The episode configuration `--*-noise` and the hand give.
pub(super) fn episode_config(world: &WorldArgs, hand: &Hand) -> EpisodeConfig {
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
pub(super) fn hand_config(hand: &Hand) -> EpisodeConfig {
    EpisodeConfig {
        gripper: hand.gripper.clone(),
        ..EpisodeConfig::default()
    }
}

/// The policy options the ontology's and voting's flags give.
pub(super) fn policy_options(literal: bool, voting: &VotingArgs) -> Result<PolicyOptions, Error> {
    let terms: Terms = voting.terms.parse()?;
    let ties: Ties = voting.ties.parse()?;
    Ok(PolicyOptions {
        literal,
        terms,
        ties,
        no_repeat: voting.no_repeat,
        ..PolicyOptions::default()
    })
}
