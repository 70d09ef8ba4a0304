//! The command line's errors: the library's, reported with the flag a bad value came from, and
//! what the command line refuses on its own (flags that contradict each other, counts of zero).
//! The library never names a flag; this is where flags are named.

use afford::Error;
use afford::setting::{BadValue, Setting};
use std::fmt;
use std::path::PathBuf;

/// Anything a command can fail with.
#[derive(Debug)]
pub enum CliError {
    /// The library's error.
    Library(Error),
    /// Counts that must be at least 1.
    Zero {
        /// The command.
        command: &'static str,
        /// The flags, as a phrase ("--trials and --cap").
        flags: &'static str,
    },
    /// An outcome table with the transfer protocol.
    OutcomesWithTransfer,
    /// An outcome table with a noise level.
    OutcomesWithNoise {
        /// The table.
        path: PathBuf,
        /// The level given.
        level: u8,
    },
    /// `afford query` with neither a file nor `-e`.
    NoQuery,
    /// `afford query` given an update.
    UpdateAsQuery {
        /// The query's file or `-e`.
        name: String,
    },
    /// `afford export` to a file whose extension names no RDF syntax.
    ExportFormat {
        /// The file.
        path: PathBuf,
    },
    /// `afford check` found problems (each already printed).
    CheckFailed {
        /// How many.
        problems: usize,
    },
    /// `figures --check`: committed curves that their trials or a re-run do not give.
    FiguresDiffer {
        /// Curves that differ.
        differ: usize,
        /// Curves re-derived.
        same: usize,
    },
    /// A command that needs a server given none.
    NoEndpoint {
        /// The command.
        command: &'static str,
    },
    /// `--graph` that is not an IRI.
    BadGraph {
        /// The text given.
        iri: String,
        /// Why.
        message: String,
    },
    /// Flags that cannot go together with `--endpoint` (or `--robots`).
    NotWithEndpoint {
        /// The flags, as a phrase.
        flags: &'static str,
        /// Why.
        reason: &'static str,
    },
    /// A flag that would change nothing in the command given.
    WithoutEffect {
        /// The flag and what makes it idle ("--terms with --approach ontology").
        flag: String,
        /// Why it has no effect.
        reason: String,
    },
    /// An input the command needs and was not given.
    Missing {
        /// The command.
        command: &'static str,
        /// What is missing, by its flag.
        what: &'static str,
    },
    /// `afford init` would write over an existing file.
    InitExists {
        /// The files already there.
        paths: Vec<PathBuf>,
    },
    /// `afford man SUBCOMMAND` naming no subcommand.
    UnknownPage(afford::domain::UnknownName),
    /// A lifelong option given to the paper's protocol, where it has no effect.
    LifelongOnly {
        /// The flag.
        flag: &'static str,
    },
    /// `--data` of `experiment --protocol lifelong` that holds no lifetime.
    NoLifetime {
        /// The knowledge base.
        path: PathBuf,
    },
    /// `--data` of a lifetime learned with another seed than `--seed`.
    LifetimeSeed {
        /// The knowledge base.
        path: PathBuf,
        /// Its lifetime's seed.
        saved: u64,
        /// The seed given.
        given: u64,
    },
    /// The worker threads could not be started: the engine's failure, not the input's.
    Threads {
        /// The thread pool's error.
        error: rayon::ThreadPoolBuildError,
    },
    /// `figures --check` of a folder that is not there.
    NoFigures {
        /// The folder given.
        path: PathBuf,
    },
    /// A learning curve asked of a catalogue too small to have one.
    TooFewObjects {
        /// The objects visited.
        objects: usize,
    },
}

impl CliError {
    /// True when the user's input is at fault (exit status 2), false for a failure of the engine (1).
    pub fn is_bad_input(&self) -> bool {
        match self {
            CliError::Library(error) => error.is_bad_input(),
            CliError::Threads { .. } | CliError::FiguresDiffer { .. } => false,
            _ => true,
        }
    }
}

/// The flag that sets a setting the library checks.
fn flag(setting: Setting) -> &'static str {
    match setting {
        Setting::NoiseLevel => "--noise",
        Setting::Episodes => "--episodes",
        Setting::SourceDateEpoch => "SOURCE_DATE_EPOCH",
        Setting::Seed => "--seed",
    }
}

/// The flag whose value a kind of name is, for the kinds that only a flag gives (an object,
/// a region or a force may also come from a file, and say what they are already).
fn flag_of_name(kind: &str) -> Option<&'static str> {
    match kind {
        "terms" => Some("--terms"),
        "ties" => Some("--ties"),
        _ => None,
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Library(error) if error.bad_value().is_some() => {
                let BadValue {
                    setting,
                    value,
                    expected,
                } = error.bad_value().expect("matched");
                write!(f, "{} {value}: expected {expected}", flag(*setting))
            }
            CliError::Library(Error::UnknownName(name)) => match flag_of_name(name.kind) {
                Some(flag) => write!(f, "{flag}: {name}"),
                None => write!(f, "{name}"),
            },
            CliError::Library(error) => write!(f, "{error}"),
            CliError::Zero { command, flags } => write!(f, "{command}: {flags} must be at least 1"),
            CliError::OutcomesWithTransfer => write!(
                f,
                "--outcomes with --train/--test: a table's objects are one catalogue"
            ),
            CliError::OutcomesWithNoise { path, level } => write!(
                f,
                "--outcomes {} with --noise {level}: an outcome table is its own world \
                 (give it a p_success column for uncertain outcomes)",
                path.display()
            ),
            CliError::NoQuery => write!(f, "query: expected a query file or -e TEXT"),
            CliError::UpdateAsQuery { name } => write!(
                f,
                "{name}: this is a SPARQL update; afford query is read-only (expected SELECT, ASK, CONSTRUCT or DESCRIBE)"
            ),
            CliError::ExportFormat { path } => write!(
                f,
                "{}: unknown output format: expected .ttl (Turtle), .nt (N-Triples), .owl or .rdf (RDF/XML), .ofn (OWL functional syntax), or - (Turtle on standard output)",
                path.display()
            ),
            CliError::CheckFailed { problems } => write!(f, "check found {problems} problem(s)"),
            CliError::FiguresDiffer { differ, same } => write!(
                f,
                "figures --check: {differ} committed curve(s) differ from what the code gives ({same} re-derived)"
            ),
            CliError::NoEndpoint { command } => {
                write!(
                    f,
                    "{command}: expected --endpoint URL (a SPARQL 1.1 server's query URL)"
                )
            }
            CliError::BadGraph { iri, message } => {
                write!(f, "--graph {iri}: expected an absolute IRI ({message})")
            }
            CliError::NotWithEndpoint { flags, reason } => write!(f, "{flags}: {reason}"),
            CliError::WithoutEffect { flag, reason } => write!(f, "{flag}: {reason}"),
            CliError::Missing { command, what } => write!(f, "{command}: expected {what}"),
            CliError::InitExists { paths } => write!(
                f,
                "init: {} already exist(s): expected a folder without ontology/ and queries/ files \
                 of the same names (nothing was written)",
                paths
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            CliError::UnknownPage(name) => write!(f, "man: {name}"),
            CliError::LifelongOnly { flag } => write!(
                f,
                "{flag}: expected --protocol lifelong (the paper's protocol empties the knowledge \
                 base at every trial)"
            ),
            CliError::NoLifetime { path } => write!(
                f,
                "--data {}: no lifetime in it: expected a knowledge base saved by experiment \
                 --protocol lifelong --save-kb",
                path.display()
            ),
            CliError::LifetimeSeed { path, saved, given } => write!(
                f,
                "--seed {given}: {} continues a lifetime of seed {saved}: expected --seed {saved}",
                path.display()
            ),
            CliError::Threads { error } => {
                write!(f, "--threads: cannot start the worker threads: {error}")
            }
            CliError::NoFigures { path } => write!(
                f,
                "figures --check {}: no such folder: expected a folder written by afford figures",
                path.display()
            ),
            CliError::TooFewObjects { objects } => write!(
                f,
                "a learning curve needs at least 2 objects (the first visit learns, the mean is \
                 over positions 2 to the last), and the catalogue visited has {objects}"
            ),
        }
    }
}

impl std::error::Error for CliError {}

/// Every library error, and what converts into one, is a command's error (so `?` works on both).
impl<E: Into<Error>> From<E> for CliError {
    fn from(error: E) -> Self {
        CliError::Library(error.into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_setting_is_reported_by_its_flag() {
        let error = Error::from(BadValue {
            setting: Setting::NoiseLevel,
            value: "7".to_owned(),
            expected: "a level from 0 (nominal) to 3".to_owned(),
        });
        assert_eq!(
            error.to_string(),
            "noise level 7: expected a level from 0 (nominal) to 3"
        );
        let reported = CliError::from(error);
        assert_eq!(
            reported.to_string(),
            "--noise 7: expected a level from 0 (nominal) to 3"
        );
        assert!(reported.is_bad_input());
    }
}
