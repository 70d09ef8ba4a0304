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

use super::args::{DisagreeArgs, DisagreeFormat, FailOn, VerifyArgs, VerifyFormat};
use super::error::CliError;
use super::outputs::write_outputs;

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
    let render = |format: VerifyFormat| match format {
        VerifyFormat::Tsv => report.to_tsv(),
        VerifyFormat::Json => report.to_json(),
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
                    VerifyFormat::Tsv => report.to_tsv(),
                    VerifyFormat::Json => report.to_json(),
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

fn format_of(path: &Path) -> Result<VerifyFormat, Error> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("tsv") => Ok(VerifyFormat::Tsv),
        Some("json") => Ok(VerifyFormat::Json),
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
