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
            ),
        }
    }
}

/// Outputs that cannot be written as asked (found before any work where they can be).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// Two outputs asked for standard output.
    #[error("-: only one output can go to standard output")]
    OneStdout,
    /// A storyboard asked for in another format than SVG.
    #[error(
        "{path}: the storyboard is drawn as SVG: expected a .svg file, or - for standard output"
    )]
    NotSvg {
        /// The file asked for.
        path: String,
    },
    /// A graph answer asked for as a table.
    #[error(
        "{name}: {format}: a CONSTRUCT or DESCRIBE answer is a graph, not a table: expected table (Turtle) or json (JSON-LD)"
    )]
    GraphAsTable {
        /// The query.
        name: String,
        /// The format asked for.
        format: &'static str,
    },
    /// A report asked for in a format not known by its extension.
    #[error("{path}: unknown report format: expected .tsv or .json")]
    ReportFormat {
        /// The file asked for.
        path: String,
    },
    /// Triples that OWL functional syntax cannot hold.
    #[error("{path}: {message}")]
    FunctionalSyntax {
        /// The file asked for.
        path: String,
        /// What the writer refused.
        message: String,
    },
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

/// Write a file atomically: to a temporary file beside it, then renamed over it, so a killed run
/// never leaves a truncated file.
pub fn write_atomically(path: &std::path::Path, bytes: &[u8]) -> Result<(), Error> {
    write_all_atomically(&[(path, bytes)])
}

/// Write several files all or nothing: each to a temporary file beside it first, and only once
/// every one is written are they renamed into place. If a rename still fails, the files already
/// renamed are removed again, so a failed run leaves none of its outputs. The temporary files
/// are created as any new file is (mode 0666 less the umask), so the outputs get the usual mode.
pub fn write_all_atomically(files: &[(&std::path::Path, &[u8])]) -> Result<(), Error> {
    let failed = |path: &std::path::Path, error: std::io::Error| Error::Write {
        path: path.display().to_string(),
        error,
    };
    let mut written: Vec<(&std::path::Path, std::path::PathBuf)> = Vec::with_capacity(files.len());
    let remove_all = |temporaries: &[(&std::path::Path, std::path::PathBuf)]| {
        for (_, temporary) in temporaries {
            let _ = std::fs::remove_file(temporary);
        }
    };
    for &(path, bytes) in files {
        match write_temporary(path, bytes) {
            Ok(temporary) => written.push((path, temporary)),
            Err(error) => {
                remove_all(&written);
                return Err(failed(path, error));
            }
        }
    }
    let mut renamed: Vec<&std::path::Path> = Vec::with_capacity(written.len());
    for (index, (path, temporary)) in written.iter().enumerate() {
        if let Err(error) = std::fs::rename(temporary, path) {
            for done in renamed {
                let _ = std::fs::remove_file(done);
            }
            remove_all(&written[index..]);
            return Err(failed(path, error));
        }
        renamed.push(path);
    }
    Ok(())
}

/// Write `bytes` to a new file beside `path` (`.NAME.PID-N.tmp`), synced; returns its path.
fn write_temporary(path: &std::path::Path, bytes: &[u8]) -> std::io::Result<std::path::PathBuf> {
    use std::io::Write;
    use std::sync::atomic::{AtomicUsize, Ordering};
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let folder = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => std::path::Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    loop {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let temporary = folder.join(format!(".tmp.{name}.{}-{n}", std::process::id()));
        let mut file = match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temporary)
        {
            Ok(file) => file,
            Err(error) if error.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(error) => return Err(error),
        };
        let result = file.write_all(bytes).and_then(|()| file.sync_all());
        if let Err(error) = result {
            drop(file);
            let _ = std::fs::remove_file(&temporary);
            return Err(error);
        }
        return Ok(temporary);
    }
}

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

    #[cfg(unix)]
    #[test]
    fn outputs_get_the_mode_of_any_new_file() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let plain = dir.path().join("plain");
        std::fs::File::create(&plain).unwrap();
        let written = dir.path().join("written.csv");
        write_all_atomically(&[(&written, b"x")]).unwrap();
        let mode = |p: &std::path::Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&written), mode(&plain));
    }
}
