//! The crate's error: one variant per stage, each already naming its file, place or IRI and what
//! was expected. Bad input (a file, a catalogue object, a hand, a table, a name, a setting's value)
//! is told apart from a failure of the engine ([`EngineError`], the store's evaluation), which the
//! command line turns into exit statuses 2 and 1. Messages name settings, never flags.

use crate::catalogue::CatalogueError;
use crate::domain::UnknownName;
use crate::hands::HandError;
use crate::ontology::load::LoadError;
use crate::store::StoreError;

/// Anything that can go wrong in afford.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An ontology or data file could not be loaded.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// A query, an update or the store failed.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// A catalogue entry cannot be used.
    #[error(transparent)]
    Catalogue(#[from] CatalogueError),
    /// An outcome table cannot be used.
    #[error(transparent)]
    Table(#[from] crate::outcomes::TableError),
    /// A hand's figures cannot be used.
    #[error(transparent)]
    Hand(#[from] HandError),
    /// A name (object, region, force, hand) is not known.
    #[error(transparent)]
    UnknownName(#[from] UnknownName),
    /// A policy could not decide (an engine failure).
    #[error(transparent)]
    Policy(#[from] crate::policy::PolicyError),
    /// A file given as a catalogue of objects cannot be visited.
    #[error(transparent)]
    Visit(#[from] crate::catalogues::VisitError),
    /// A setting's value is outside what it may be. The message names the setting as the library
    /// knows it ("noise level"); the command line names its flag instead.
    #[error("{} {value}: expected {expected}", setting.name())]
    BadValue {
        /// Which setting.
        setting: Setting,
        /// The value given, as given.
        value: String,
        /// What it may be.
        expected: String,
    },
    /// The engine failed: not the input's fault.
    #[error(transparent)]
    Engine(#[from] EngineError),
    /// The ontology has problems that `afford check` reports.
    #[error(transparent)]
    Check(#[from] crate::ontology::check::CheckFailed),
    /// A folder of SPARQL overriding the embedded files is not laid out as afford reads it.
    #[error(transparent)]
    QueriesFolder(#[from] crate::session::QueriesFolderError),
    /// Outputs asked for that cannot be written as asked.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A check the user gates on failed (`afford verify --fail-on`): exit 1, not bad input.
    #[error("{0}")]
    Refuted(String),
    /// A file could not be written.
    #[error("{path}: cannot write: {error}")]
    Write {
        /// The target.
        path: String,
        /// The cause.
        error: std::io::Error,
    },
}

impl Error {
    /// True when the user's input is at fault (exit status 2), false for a failure of the engine (1).
    pub fn is_bad_input(&self) -> bool {
        match self {
            Error::Load(_)
            | Error::Catalogue(_)
            | Error::Table(_)
            | Error::Hand(_)
            | Error::UnknownName(_)
            | Error::Visit(_)
            | Error::Check(_)
            | Error::QueriesFolder(_)
            | Error::BadValue { .. } => true,
            Error::Engine(_) => false,
            Error::Write { .. } | Error::Output(_) => true,
            Error::Policy(_) => false,
            Error::Refuted(_) => false,
            Error::Store(error) => matches!(
                error,
                StoreError::Syntax { .. }
                    | StoreError::RuleRefused { .. }
                    | StoreError::Read { .. }
                    | StoreError::Io { .. }
                    | StoreError::UnexpectedResult { .. }
                    | StoreError::BadEndpoint { .. }
                    | StoreError::BadRunId { .. }
                    | StoreError::RunExists { .. }
                    | StoreError::NoSuchRun { .. }
                    | StoreError::Knowledge { .. }
            ),
        }
    }
}

/// A setting of a run that the library checks, as it names it in messages. The command line
/// maps each to the flag that sets it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Setting {
    /// The noise level of the world (0 to 3).
    NoiseLevel,
    /// Noisy episodes simulated per object and grasp.
    Episodes,
    /// The start time of a run, from the environment (reproducible builds' convention).
    SourceDateEpoch,
    /// The seed of a run's random draws.
    Seed,
}

impl Setting {
    /// The setting's name in the library's messages.
    pub fn name(self) -> &'static str {
        match self {
            Setting::NoiseLevel => "noise level",
            Setting::Episodes => "episodes per grasp",
            Setting::SourceDateEpoch => "SOURCE_DATE_EPOCH",
            Setting::Seed => "seed",
        }
    }
}

/// A failure of the engine itself (exit status 1): a worker, a chart or an encoder failing, or a
/// state the engine's own callers should never reach.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EngineError {
    /// A worker thread could not build its runner, after the same build had succeeded once.
    #[error("a worker failed to start: {message}")]
    Worker {
        /// The worker's error.
        message: String,
    },
    /// A protocol's block reaches past the objects perceived.
    #[error("protocol block {start}..{end} is beyond the {perceived} objects perceived")]
    BlockBeyondObjects {
        /// The block's first position.
        start: usize,
        /// One past its last position.
        end: usize,
        /// How many objects were perceived.
        perceived: usize,
    },
    /// A transfer was asked of a protocol with no blocks.
    #[error("a transfer needs at least one block of objects")]
    EmptyProtocol,
    /// A figure's curve runs on an outcome table, and none was given.
    #[error("figure curve '{curve}' needs an outcome table, and none was given")]
    NoTable {
        /// The curve's label.
        curve: String,
    },
    /// A grasp's quality could not be computed from its contacts.
    #[error("object <{iri}>, grasp {grasp}: grasp quality: {message}")]
    Quality {
        /// The object.
        iri: String,
        /// The grasp.
        grasp: String,
        /// The hull's error.
        message: String,
    },
    /// A chart could not be drawn.
    #[error("{figure}: cannot draw the chart: {message}")]
    Chart {
        /// The figure's name.
        figure: String,
        /// The drawing backend's error.
        message: String,
    },
    /// A CSV could not be encoded.
    #[error("{what} CSV: {message}")]
    Csv {
        /// Which CSV.
        what: &'static str,
        /// The encoder's error.
        message: String,
    },
}

pub use crate::output::{OutputError, write_all_atomically, write_atomically};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn engine_failures_are_not_bad_input_and_name_no_flag() {
        let engine = Error::from(EngineError::NoTable {
            curve: "table".to_owned(),
        });
        assert!(!engine.is_bad_input());
        assert_eq!(
            engine.to_string(),
            "figure curve 'table' needs an outcome table, and none was given"
        );
        let value = Error::BadValue {
            setting: Setting::Episodes,
            value: "0".to_owned(),
            expected: "at least 1".to_owned(),
        };
        assert!(value.is_bad_input());
        assert_eq!(
            value.to_string(),
            "episodes per grasp 0: expected at least 1"
        );
    }
}
