//! The crate's error: one variant per stage, each already naming its file, place or IRI.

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
    /// Invalid input of another kind, described.
    #[error("{0}")]
    Invalid(String),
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
            | Error::Invalid(_) => true,
            Error::Write { .. } => true,
            Error::Refuted(_) => false,
            Error::Store(error) => matches!(
                error,
                StoreError::Syntax { .. }
                    | StoreError::RuleRefused { .. }
                    | StoreError::Read { .. }
                    | StoreError::Io { .. }
                    | StoreError::UnexpectedResult { .. }
            ),
        }
    }
}

/// Write a file atomically: to a temporary file beside it, then renamed over it, so a killed run
/// never leaves a truncated file.
pub fn write_atomically(path: &std::path::Path, bytes: &[u8]) -> Result<(), Error> {
    write_all_atomically(&[(path, bytes)])
}

/// Write several files all or nothing: each to a temporary file beside it first, and only once
/// every one is written are they renamed into place. If a rename still fails, the files already
/// renamed are removed again, so a failed run leaves none of its outputs.
pub fn write_all_atomically(files: &[(&std::path::Path, &[u8])]) -> Result<(), Error> {
    use std::io::Write;
    let failed = |path: &std::path::Path, error: std::io::Error| Error::Write {
        path: path.display().to_string(),
        error: without_temporary_path(error),
    };
    let mut written = Vec::with_capacity(files.len());
    for &(path, bytes) in files {
        let folder = match path.parent() {
            Some(parent) if !parent.as_os_str().is_empty() => parent,
            _ => std::path::Path::new("."),
        };
        let mut file = tempfile::NamedTempFile::new_in(folder).map_err(|e| failed(path, e))?;
        file.write_all(bytes).map_err(|e| failed(path, e))?;
        file.as_file().sync_all().map_err(|e| failed(path, e))?;
        written.push((path, file));
    }
    let mut renamed: Vec<&std::path::Path> = Vec::with_capacity(written.len());
    for (path, file) in written {
        if let Err(error) = file.persist(path) {
            for done in renamed {
                let _ = std::fs::remove_file(done);
            }
            return Err(failed(path, error.error));
        }
        renamed.push(path);
    }
    Ok(())
}

/// tempfile's errors end in "at path <the temporary file>", a random name beside the target that
/// the user never gave (and tempfile keeps the operating system's error only as text): report
/// the operating system's error alone.
fn without_temporary_path(error: std::io::Error) -> std::io::Error {
    let text = error.to_string();
    match text.rsplit_once(" at path ") {
        Some((message, _)) if error.get_ref().is_some() => {
            std::io::Error::new(error.kind(), message.to_owned())
        }
        _ => error,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_output_leaves_none_of_a_commands_files() {
        let dir = tempfile::tempdir().unwrap();
        let first = dir.path().join("curve.csv");
        let second = dir.path().join("missing").join("kb.ttl");
        let error = write_all_atomically(&[(&first, b"a"), (&second, b"b")]).unwrap_err();
        assert_eq!(
            error.to_string(),
            format!(
                "{}: cannot write: No such file or directory (os error 2)",
                second.display()
            )
        );
        assert!(error.is_bad_input());
        // Nothing in the folder: neither the first file nor a temporary one.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
        write_all_atomically(&[(&first, b"a")]).unwrap();
        assert_eq!(std::fs::read(&first).unwrap(), b"a");
    }
}
