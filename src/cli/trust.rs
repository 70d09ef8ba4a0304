//! `afford verify`: the claims of a knowledge base re-tested in physics (the library's
//! `verify`), and `afford disagree`: where inferred claims and the evidence disagree (the
//! library's `disagree`); each printed or written as TSV or JSON, with ROBOT-style `--fail-on`
//! exit statuses.

use std::path::{Path, PathBuf};
use std::time::Instant;

use afford::Error;
use afford::catalogues::CatalogueChoice;
use afford::session::SessionOptions;
use afford::simulation::EpisodeConfig;
use afford::verify::{self, Level, VerifyOptions};
use clap::{Args, ValueEnum};

use super::args::{HandArgs, Inputs, ObjectsArgs};
use super::error::CliError;
use super::outputs::write_outputs;

/// `afford verify`'s options.
#[derive(Debug, Clone, Args)]
pub struct VerifyArgs {
    /// The knowledge base whose claims are re-tested (as `experiment --save-kb` writes it);
    /// the same as --data KB.
    #[arg(value_name = "KB")]
    pub kb: Option<PathBuf>,
    /// The knowledge base whose claims are re-tested.
    #[arg(long = "data", value_name = "KB", conflicts_with = "kb")]
    pub data: Option<PathBuf>,
    /// Noisy episodes per claim and catalogue object (at --noise 0 the world is deterministic
    /// and one episode is run); the default lets 0 successes in K refute a claim in a report of
    /// up to 204 rows.
    #[arg(long, value_name = "K", default_value_t = verify::DEFAULT_EPISODES)]
    pub episodes: usize,
    /// Noise level 0-3 of the re-test (0: the nominal world).
    #[arg(long, value_name = "L", default_value = "0")]
    pub noise: String,
    /// Seed of the noisy episodes; refused when the knowledge base learned with it (default: a
    /// seed it does not record, from 1000003).
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Write the report to this file, TSV or JSON by its extension (repeatable).
    #[arg(long = "output", short = 'o', value_name = "FILE.tsv|FILE.json")]
    pub output: Vec<PathBuf>,
    /// The report's form on standard output (when no --output is given).
    #[arg(long, value_enum, default_value_t = ReportFormat::Tsv)]
    pub format: ReportFormat,
    /// Exit 1 when a row is at this level or worse: error (a refuted claim), warn (also weak,
    /// undecided, marginal or untested claims) or none.
    #[arg(long = "fail-on", value_enum, default_value_t = FailOn::Error)]
    pub fail_on: FailOn,
    #[command(flatten)]
    pub objects: ObjectsArgs,
    #[command(flatten)]
    pub hand: HandArgs,
    #[command(flatten)]
    pub inputs: Inputs,
}

/// A report's form.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ReportFormat {
    /// Tab-separated values, a header and a row per claim and object.
    Tsv,
    /// One JSON object.
    Json,
}

/// The level that fails the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FailOn {
    /// A row at ERROR: a claim refuted (verify: by physics; disagree: by the evidence).
    Error,
    /// A row at WARN or ERROR (verify: also weak or untested claims; disagree: any the
    /// interval does not set aside).
    Warn,
    /// Never.
    None,
}

/// Run `afford verify`.
pub fn verify(args: &VerifyArgs) -> Result<(), CliError> {
    let started = Instant::now();
    let Some(kb) = args.data.as_ref().or(args.kb.as_ref()) else {
        return Err(CliError::Missing {
            command: "verify",
            what: "a knowledge base: --data KB (or KB as an argument)",
        });
    };
    let noise = afford::world::parse_noise_level(&args.noise)?;
    let formats = args
        .output
        .iter()
        .map(|path| format_of(path).map(|f| (path.as_path(), f)))
        .collect::<Result<Vec<_>, _>>()?;
    let session = super::open(&SessionOptions {
        visit: args
            .objects
            .objects
            .iter()
            .map(|t| CatalogueChoice::parse(t))
            .collect(),
        ..super::options(&args.inputs, std::slice::from_ref(kb))
    })?;
    let hand = session.hands.select(args.hand.hand.as_deref())?;
    let base = EpisodeConfig {
        gripper: hand.gripper.clone(),
        ..EpisodeConfig::default()
    };
    let claims = verify::claims(&session.store, &session.queries)?;
    let provenance = verify::provenance(&session.store, &session.queries)?;
    let seed = verify::choose_seed(args.seed, &provenance, noise)?;
    let report = verify::verify(
        claims,
        &session.catalogue,
        &base,
        VerifyOptions {
            noise,
            episodes: args.episodes,
            seed,
        },
        provenance,
    )?;
    let render = |format: ReportFormat| match format {
        ReportFormat::Tsv => report.to_tsv(),
        ReportFormat::Json => report.to_json(),
    };
    if formats.is_empty() {
        super::print(render(args.format).as_bytes());
    } else {
        let files: Vec<(&Path, Vec<u8>)> = formats
            .iter()
            .map(|(path, format)| (*path, render(*format).into_bytes()))
            .collect();
        write_outputs(&files)?;
    }
    let (errors, warnings, infos) = report.counts();
    eprintln!(
        "afford: verified {} claims of {} on {} objects with hand {}: ERROR {errors}, WARN {warnings}, INFO {infos} (noise {noise}, {} episodes each, seed {seed}, the knowledge base {}; {:.1} s)\nafford: {}",
        report.claims.len(),
        kb.display(),
        session.catalogue.objects.len(),
        hand.id,
        if noise == 0 { 1 } else { args.episodes },
        report.provenance.describe(),
        started.elapsed().as_secs_f64(),
        report.test_statement()
    );
    Ok(gate("verify", args.fail_on, report.worst())?)
}

/// `afford disagree`'s options.
#[derive(Debug, Clone, Args)]
pub struct DisagreeArgs {
    /// A knowledge base (as `experiment --save-kb` or `dataset --ttl` writes it; repeatable).
    #[arg(long = "data", value_name = "KB")]
    pub data: Vec<PathBuf>,
    /// Knowledge bases given as arguments: the same as --data.
    #[arg(value_name = "KB")]
    pub kb: Vec<PathBuf>,
    /// The report's form on standard output (when no --output is given): a block per
    /// disagreement, or a row each.
    #[arg(long, value_enum, default_value_t = DisagreeFormat::Table)]
    pub format: DisagreeFormat,
    /// Write the report to this file, TSV or JSON by its extension (repeatable).
    #[arg(long = "output", short = 'o', value_name = "FILE.tsv|FILE.json")]
    pub output: Vec<PathBuf>,
    /// Exit 1 when a disagreement is at this level or worse: error (the grasp fails on the type
    /// more often than not, by the 95 % Wilson interval), warn (any disagreement the interval
    /// does not set aside) or none.
    #[arg(long = "fail-on", value_enum, default_value_t = FailOn::Error)]
    pub fail_on: FailOn,
    #[command(flatten)]
    pub inputs: Inputs,
}

/// A disagreement report's form on standard output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DisagreeFormat {
    /// A block per disagreement: the claim, the evidence, the axioms and their files.
    Table,
    /// Tab-separated values, a header and a row per disagreement.
    Tsv,
    /// One JSON object.
    Json,
}

/// Run `afford disagree`.
pub fn disagree(args: &DisagreeArgs) -> Result<(), CliError> {
    let started = Instant::now();
    let data: Vec<PathBuf> = args.data.iter().chain(&args.kb).cloned().collect();
    if data.is_empty() {
        return Err(CliError::Missing {
            command: "disagree",
            what: "a knowledge base: --data KB (or KB as an argument), as experiment --save-kb \
                   or dataset --ttl writes it",
        });
    }
    let formats = args
        .output
        .iter()
        .map(|path| format_of(path).map(|f| (path.as_path(), f)))
        .collect::<Result<Vec<_>, _>>()?;
    let session = super::open(&super::options(&args.inputs, &data))?;
    let documents: Vec<&afford::ontology::load::Document> =
        session.data.iter().chain(&session.documents).collect();
    let report = afford::disagree::disagreements(&session.store, &session.queries, &documents)?;
    if formats.is_empty() {
        let text = match args.format {
            DisagreeFormat::Table => report.to_table(),
            DisagreeFormat::Tsv => report.to_tsv(),
            DisagreeFormat::Json => report.to_json(),
        };
        super::print(text.as_bytes());
    } else {
        let files: Vec<(&Path, Vec<u8>)> = formats
            .iter()
            .map(|(path, format)| {
                let text = match format {
                    ReportFormat::Tsv => report.to_tsv(),
                    ReportFormat::Json => report.to_json(),
                };
                (*path, text.into_bytes())
            })
            .collect();
        write_outputs(&files)?;
    }
    let (errors, warnings, infos) = report.counts();
    let files: Vec<String> = data.iter().map(|p| p.display().to_string()).collect();
    eprintln!(
        "afford: {} disagreements in {}: ERROR {errors}, WARN {warnings}, INFO {infos} ({:.1} s)",
        report.disagreements.len(),
        files.join(", "),
        started.elapsed().as_secs_f64()
    );
    Ok(gate("disagree", args.fail_on, report.worst())?)
}

/// Exit 1 (a `Refuted` error) when the worst row is at the `--fail-on` level or worse.
fn gate(command: &str, fail_on: FailOn, worst: Option<Level>) -> Result<(), Error> {
    let threshold = match fail_on {
        FailOn::Error => Some(Level::Error),
        FailOn::Warn => Some(Level::Warn),
        FailOn::None => None,
    };
    match (threshold, worst) {
        (Some(threshold), Some(worst)) if worst >= threshold => Err(Error::Refuted(format!(
            "{command}: rows at {} or worse (--fail-on {})",
            threshold.name(),
            threshold.name().to_lowercase()
        ))),
        _ => Ok(()),
    }
}

fn format_of(path: &Path) -> Result<ReportFormat, Error> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("tsv") => Ok(ReportFormat::Tsv),
        Some("json") => Ok(ReportFormat::Json),
        _ => Err(afford::output::OutputError::ReportFormat {
            path: path.display().to_string(),
        }
        .into()),
    }
}

/// What a saved knowledge base's run is recorded as: its world and parameters.
pub struct RunRecord<'a> {
    pub seed: u64,
    pub hand: &'a str,
    pub outcomes: Option<&'a Path>,
    pub noise: u8,
    pub episodes: usize,
    pub started: oxsdatatypes::DateTime,
}

/// Add the evidence of the knowledge in `store` (PROV-O, `queries/evidence/evidence.rq`) to its
/// learned graph before it is saved.
pub fn record_evidence(
    store: &afford::store::KnowledgeStore,
    queries: &afford::store::queries::QuerySource,
    run: &RunRecord,
) -> Result<(), Error> {
    let world = match run.outcomes {
        Some(path) => format!(
            "outcome table {}",
            path.file_name()
                .unwrap_or(path.as_os_str())
                .to_string_lossy()
        ),
        None if run.noise > 0 => format!(
            "simulated, a bank of {} noisy episodes per object and grasp",
            run.episodes
        ),
        None => "simulated".to_owned(),
    };
    let activity = afford::evidence::Activity {
        version: env!("CARGO_PKG_VERSION").to_owned(),
        seed: run.seed,
        hand: run.hand.to_owned(),
        world,
        noise: run.noise,
        started: run.started,
    };
    afford::evidence::record(store, queries, &activity)?;
    Ok(())
}
