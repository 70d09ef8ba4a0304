//! The crate's error: one variant per stage, each already naming its file, place or IRI and what
//! was expected. Bad input (a file, a catalogue object, a hand, a table, a name, a setting's value)
//! is told apart from a failure of the engine ([`EngineError`], the store's evaluation), which the
//! command line turns into exit statuses 2 and 1. Messages name settings, never flags.

use crate::catalogue::CatalogueError;
use crate::domain::UnknownName;
use crate::failure::EngineError;
use crate::hands::HandError;
use crate::ontology::load::LoadError;
use crate::output::OutputError;
use crate::setting::BadValue;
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
    /// A setting's value is outside what it may be.
    #[error(transparent)]
    BadValue(#[from] BadValue),
    /// A world cannot be made as asked.
    #[error(transparent)]
    World(#[from] crate::world::WorldError),
    /// The engine failed: not the input's fault.
    #[error(transparent)]
    Engine(#[from] EngineError),
    /// The ontology has problems that `afford check` reports.
    #[error(transparent)]
    Check(#[from] crate::ontology::check::CheckFailed),
    /// A folder of SPARQL overriding the embedded files is not laid out as afford reads it.
    #[error(transparent)]
    QueriesFolder(#[from] crate::store::queries::QueriesFolderError),
    /// Outputs asked for that cannot be written as asked.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A check the user gates on failed (`afford verify --fail-on`): exit 1, not bad input.
    #[error("{0}")]
    Refuted(String),
}

impl From<crate::dataset::DatasetError> for Error {
    fn from(error: crate::dataset::DatasetError) -> Self {
        match error {
            crate::dataset::DatasetError::Catalogue(error) => Error::Catalogue(error),
            crate::dataset::DatasetError::Engine(error) => Error::Engine(error),
        }
    }
}

impl From<crate::hands::SelectError> for Error {
    fn from(error: crate::hands::SelectError) -> Self {
        match error {
            crate::hands::SelectError::Unknown(error) => Error::UnknownName(error),
            crate::hands::SelectError::Hand(error) => Error::Hand(error),
        }
    }
}

impl Error {
    /// The setting whose value was refused, wherever in the error it sits: the command line
    /// names the setting's flag.
    pub fn bad_value(&self) -> Option<&BadValue> {
        match self {
            Error::BadValue(value) | Error::World(crate::world::WorldError::BadValue(value)) => {
                Some(value)
            }
            _ => None,
        }
    }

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
            | Error::BadValue(_)
            | Error::World(_) => true,
            Error::Engine(_) => false,
            Error::Output(_) => true,
            Error::Policy(error) => error.is_bad_input(),
            Error::Refuted(_) => false,
            Error::Store(error) => error.is_bad_input(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setting::Setting;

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
        let value = Error::from(BadValue {
            setting: Setting::Episodes,
            value: "0".to_owned(),
            expected: "at least 1".to_owned(),
        });
        assert!(value.is_bad_input());
        assert_eq!(
            value.to_string(),
            "episodes per grasp 0: expected at least 1"
        );
    }
}
