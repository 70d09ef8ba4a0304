//! Writing a command's outputs without destroying anything: each output is resolved to what it
//! really names (a symlink's target, a device or FIFO written in place, `-` standard output),
//! checked before any work (its folder takes a new file, no two outputs name one file, its
//! extension names a format it can be written in), and the files are written all or none.

mod staged;

pub use staged::StagedFolder;

use std::path::{Path, PathBuf};

/// Outputs that cannot be written as asked (found before any work where they can be).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// A file could not be written.
    #[error("{path}: cannot write: {error}")]
    Write {
        /// The target.
        path: String,
        /// The cause.
        error: std::io::Error,
    },
    /// Two outputs asked for standard output.
    #[error("-: only one output can go to standard output")]
    OneStdout,
    /// Two outputs that name one file (after links are followed).
    #[error("{first} and {second}: both name {target}: expected a file of its own for each output")]
    SameFile {
        /// The first output, as given (or derived, as kb-voting.ttl).
        first: String,
        /// The second.
        second: String,
        /// The file both name.
        target: String,
    },
    /// An output whose extension names a format it is not written in.
    #[error("{path}: {what} cannot be written as {found}: expected {expected}")]
    Extension {
        /// The file asked for.
        path: String,
        /// What the output is ("the curve").
        what: &'static str,
        /// The format its extension names.
        found: &'static str,
        /// The extensions it can be written with.
        expected: String,
    },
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

/// A format an output file is written in, as its extension names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileFormat {
    /// Comma-separated values (.csv).
    Csv,
    /// JSON (.json).
    Json,
    /// Turtle (.ttl).
    Turtle,
    /// N-Triples (.nt).
    NTriples,
    /// RDF/XML (.owl, .rdf, .xml).
    RdfXml,
    /// OWL functional syntax (.ofn).
    Functional,
    /// SVG (.svg).
    Svg,
}

impl FileFormat {
    const ALL: [FileFormat; 7] = [
        FileFormat::Csv,
        FileFormat::Json,
        FileFormat::Turtle,
        FileFormat::NTriples,
        FileFormat::RdfXml,
        FileFormat::Functional,
        FileFormat::Svg,
    ];

    /// The extensions that name the format.
    pub fn extensions(self) -> &'static [&'static str] {
        match self {
            FileFormat::Csv => &["csv"],
            FileFormat::Json => &["json"],
            FileFormat::Turtle => &["ttl"],
            FileFormat::NTriples => &["nt"],
            FileFormat::RdfXml => &["owl", "rdf", "xml"],
            FileFormat::Functional => &["ofn"],
            FileFormat::Svg => &["svg"],
        }
    }

    /// The format's name in messages.
    pub fn name(self) -> &'static str {
        match self {
            FileFormat::Csv => "CSV",
            FileFormat::Json => "JSON",
            FileFormat::Turtle => "Turtle",
            FileFormat::NTriples => "N-Triples",
            FileFormat::RdfXml => "RDF/XML",
            FileFormat::Functional => "OWL functional syntax",
            FileFormat::Svg => "SVG",
        }
    }

    /// The format an extension names, if any (case does not matter).
    pub fn of_extension(extension: &str) -> Option<FileFormat> {
        let extension = extension.to_ascii_lowercase();
        Self::ALL
            .into_iter()
            .find(|f| f.extensions().contains(&extension.as_str()))
    }
}

/// The format `path` is written in, of the `accepted` ones (the first for `-` and for a name
/// whose extension names no format, as `curve.txt` or `curve`); refused when its extension names
/// another format.
pub fn format_for(
    path: &Path,
    what: &'static str,
    accepted: &[FileFormat],
) -> Result<FileFormat, OutputError> {
    let named = path
        .extension()
        .and_then(|e| e.to_str())
        .filter(|_| !is_stdout(path))
        .and_then(FileFormat::of_extension);
    match named {
        None => Ok(accepted[0]),
        Some(format) if accepted.contains(&format) => Ok(format),
        Some(format) => Err(OutputError::Extension {
            path: path.display().to_string(),
            what,
            found: format.name(),
            expected: accepted
                .iter()
                .map(|f| {
                    let names: Vec<String> =
                        f.extensions().iter().map(|e| format!(".{e}")).collect();
                    format!("{} ({})", names.join(", "), f.name())
                })
                .collect::<Vec<_>>()
                .join(" or "),
        }),
    }
}

/// True for `-`, standard output.
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// What an output really names.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Destination {
    /// Standard output.
    Stdout,
    /// A regular file (existing or new), by its real path: links followed, folder canonical.
    File(PathBuf),
    /// A device, FIFO or socket: opened and written in place, never replaced.
    InPlace(PathBuf),
}

/// Resolve an output to what it names, checking that it can be written: a regular file's folder
/// exists and takes a new file; a folder is refused.
pub fn resolve(path: &Path) -> Result<Destination, OutputError> {
    if is_stdout(path) {
        return Ok(Destination::Stdout);
    }
    let cannot = |why: String| OutputError::Write {
        path: path.display().to_string(),
        error: std::io::Error::new(std::io::ErrorKind::InvalidInput, why),
    };
    let real = follow_links(path).map_err(|error| OutputError::Write {
        path: path.display().to_string(),
        error,
    })?;
    match std::fs::metadata(&real) {
        Ok(meta) if meta.is_dir() => Err(cannot("it is a folder: expected a file name".into())),
        Ok(meta) if !meta.is_file() => Ok(Destination::InPlace(real)),
        _ => {
            let folder = folder_of(&real);
            if !folder.is_dir() {
                return Err(cannot(if folder.exists() {
                    format!("{} is not a folder", folder.display())
                } else {
                    format!("the folder {} does not exist", folder.display())
                }));
            }
            let folder = folder.canonicalize().map_err(|error| OutputError::Write {
                path: path.display().to_string(),
                error,
            })?;
            probe(&folder).map_err(|error| OutputError::Write {
                path: path.display().to_string(),
                error,
            })?;
            Ok(Destination::File(
                folder.join(real.file_name().unwrap_or_default()),
            ))
        }
    }
}

/// Follow `path` while it is a symbolic link (a dangling link names the file it would create).
fn follow_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut current = path.to_path_buf();
    // As the kernel does, give up on a loop after 40 links.
    for _ in 0..40 {
        match std::fs::symlink_metadata(&current) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let target = std::fs::read_link(&current)?;
                current = folder_of(&current).join(target);
            }
            _ => return Ok(current),
        }
    }
    Err(std::io::Error::other("too many levels of symbolic links"))
}

/// Check, before any work, every output of a command: each can be written (see [`resolve`]), at
/// most one is standard output, and no two name one file or device.
pub fn check_outputs(paths: &[&Path]) -> Result<Vec<Destination>, OutputError> {
    let mut resolved: Vec<(&Path, Destination)> = Vec::with_capacity(paths.len());
    for &path in paths {
        let destination = resolve(path)?;
        if let Some((first, _)) = resolved.iter().find(|(_, d)| *d == destination) {
            return Err(match destination {
                Destination::Stdout => OutputError::OneStdout,
                Destination::File(target) | Destination::InPlace(target) => OutputError::SameFile {
                    first: first.display().to_string(),
                    second: path.display().to_string(),
                    target: target.display().to_string(),
                },
            });
        }
        resolved.push((path, destination));
    }
    Ok(resolved.into_iter().map(|(_, d)| d).collect())
}

/// Check an output folder before any work: it is a folder that takes a new file, or it can be
/// created (its nearest existing ancestor is such a folder).
pub fn check_output_dir(dir: &Path) -> Result<(), OutputError> {
    let mut existing = dir;
    while !existing.exists() {
        existing = match existing.parent() {
            Some(parent) if !parent.as_os_str().is_empty() => parent,
            _ => Path::new("."),
        };
    }
    if !existing.is_dir() {
        return Err(OutputError::Write {
            path: dir.display().to_string(),
            error: std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!("{} is not a folder", existing.display()),
            ),
        });
    }
    probe(existing).map_err(|error| OutputError::Write {
        path: dir.display().to_string(),
        error,
    })
}

/// The folder a path is in (`.` for a bare name).
pub fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    }
}

/// Create and remove a file in `folder`: the one test of writability that holds for every
/// cause (permissions, a read-only file system, ACLs).
fn probe(folder: &Path) -> std::io::Result<()> {
    let file = folder.join(format!(".tmp.afford-probe.{}", std::process::id()));
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&file)?;
    std::fs::remove_file(&file)
}

impl OutputError {
    /// Every output problem is the user's input: a path, a format, a folder (exit status 2).
    pub fn is_bad_input(&self) -> bool {
        true
    }
}

/// Write a command's outputs other than standard output: the files all or none (each beside its
/// real target, then renamed over it), then each device or FIFO in place, once every file is in
/// place. Returns the bytes meant for standard output, for the caller to print last.
pub fn write_outputs<'a>(files: &[(&Path, &'a [u8])]) -> Result<Option<&'a [u8]>, OutputError> {
    let mut regular: Vec<(PathBuf, &[u8], &Path)> = Vec::new();
    let mut in_place: Vec<(PathBuf, &[u8], &Path)> = Vec::new();
    let mut stdout = None;
    let paths: Vec<&Path> = files.iter().map(|(p, _)| *p).collect();
    for (destination, &(path, bytes)) in check_outputs(&paths)?.into_iter().zip(files) {
        match destination {
            Destination::Stdout => stdout = Some(bytes),
            Destination::File(target) => regular.push((target, bytes, path)),
            Destination::InPlace(target) => in_place.push((target, bytes, path)),
        }
    }
    let targets: Vec<(&Path, &[u8])> = regular.iter().map(|(t, b, _)| (t.as_path(), *b)).collect();
    write_all_atomically(&targets).map_err(|error| match error {
        // The message names the output as given, not the link's target.
        OutputError::Write { path, error } => OutputError::Write {
            path: regular
                .iter()
                .find(|(t, _, _)| t.display().to_string() == path)
                .map(|(_, _, given)| given.display().to_string())
                .unwrap_or(path),
            error,
        },
        other => other,
    })?;
    for (target, bytes, given) in in_place {
        use std::io::Write;
        std::fs::OpenOptions::new()
            .write(true)
            .open(&target)
            .and_then(|mut f| f.write_all(bytes).and_then(|()| f.flush()))
            .map_err(|error| OutputError::Write {
                path: given.display().to_string(),
                error,
            })?;
    }
    Ok(stdout)
}

/// Write a file atomically: to a temporary file beside it, then renamed over it, so a killed run
/// never leaves a truncated file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    write_all_atomically(&[(path, bytes)])
}

/// Write several regular files all or nothing: each to a temporary file beside it first, and
/// only once every one is written are they renamed into place. If a rename still fails, the files
/// already renamed are removed again, so a failed run leaves none of its outputs. A new file gets
/// the mode of any new file (0666 less the umask); a file written over keeps its mode.
pub fn write_all_atomically(files: &[(&Path, &[u8])]) -> Result<(), OutputError> {
    let failed = |path: &Path, error: std::io::Error| OutputError::Write {
        path: path.display().to_string(),
        error,
    };
    let mut written: Vec<(&Path, PathBuf)> = Vec::with_capacity(files.len());
    let remove_all = |temporaries: &[(&Path, PathBuf)]| {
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
    let mut renamed: Vec<&Path> = Vec::with_capacity(written.len());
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

/// Write `bytes` to a new file beside `path` (`.tmp.NAME.PID-N`), synced; returns its path.
fn write_temporary(path: &Path, bytes: &[u8]) -> std::io::Result<PathBuf> {
    use std::io::Write;
    use std::sync::atomic::{AtomicUsize, Ordering};
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    loop {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let temporary = folder_of(path).join(format!(".tmp.{name}.{}-{n}", std::process::id()));
        let mut file = match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temporary)
        {
            Ok(file) => file,
            Err(error) if error.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(error) => return Err(error),
        };
        let mut result = file.write_all(bytes).and_then(|()| file.sync_all());
        if let (Ok(()), Ok(existing)) = (&result, std::fs::metadata(path)) {
            // A file written over keeps its mode, as writing into it would.
            result = file.set_permissions(existing.permissions());
        }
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
    fn a_missing_folder_is_named_before_any_work() {
        let error = check_outputs(&[Path::new("/nonexistent/x.csv")]).unwrap_err();
        assert_eq!(
            error.to_string(),
            "/nonexistent/x.csv: cannot write: the folder /nonexistent does not exist"
        );
        assert!(check_outputs(&[Path::new("-"), Path::new("-")]).is_err());
    }

    #[test]
    fn an_extension_names_the_format_or_is_refused() {
        let graph = [FileFormat::Turtle, FileFormat::NTriples, FileFormat::RdfXml];
        let format = |p: &str| format_for(Path::new(p), "the knowledge base", &graph);
        assert_eq!(format("kb.nt").unwrap(), FileFormat::NTriples);
        assert_eq!(format("kb.OWL").unwrap(), FileFormat::RdfXml);
        assert_eq!(format("kb").unwrap(), FileFormat::Turtle);
        assert_eq!(format("-").unwrap(), FileFormat::Turtle);
        assert_eq!(
            format("kb.json").unwrap_err().to_string(),
            "kb.json: the knowledge base cannot be written as JSON: expected .ttl (Turtle) or \
             .nt (N-Triples) or .owl, .rdf, .xml (RDF/XML)"
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_link_is_written_through_and_two_names_of_one_file_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("target.csv");
        std::fs::write(&target, "old").unwrap();
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink("target.csv", &link).unwrap();
        let error = check_outputs(&[&target, &link]).unwrap_err();
        assert!(error.to_string().contains("both name"), "{error}");
        write_outputs(&[(&link, b"new")]).unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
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
    fn outputs_get_the_mode_of_any_new_file_and_keep_their_own() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let plain = dir.path().join("plain");
        std::fs::File::create(&plain).unwrap();
        let written = dir.path().join("written.csv");
        write_all_atomically(&[(&written, b"x")]).unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&written), mode(&plain));
        std::fs::set_permissions(&written, std::fs::Permissions::from_mode(0o600)).unwrap();
        write_all_atomically(&[(&written, b"y")]).unwrap();
        assert_eq!(mode(&written), 0o600);
    }
}
