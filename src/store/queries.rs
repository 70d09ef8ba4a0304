//! The SPARQL texts the engine runs: the files of queries/, embedded at build time and overridable
//! from a folder, so that what a user reads (and edits) is what runs.

use super::{Query, StoreError, Update};
use std::path::{Path, PathBuf};

/// Embeds queries/ files by their path under queries/.
macro_rules! embedded {
    ($($path:literal),* $(,)?) => {
        &[$(($path, include_str!(concat!("../../queries/", $path)))),*]
    };
}

/// Every SPARQL file shipped in queries/, by path under queries/.
pub const EMBEDDED: &[(&str, &str)] = embedded![
    "catalogue/objects.rq",
    "catalogue/parts.rq",
    "catalogue/values.rq",
    "catalogue/catalogues.rq",
    "catalogue/cross_sections.rq",
    "catalogue/hands.rq",
    "objects_with_shapes_and_sizes.rq",
    "grasp_actions.rq",
    "examples/failures_by_kind.rq",
    "examples/learned_object_types.rq",
    "examples/object_types_sharing_a_successful_grasp.rq",
    "examples/success_rate_by_force.rq",
    "examples/success_rate_by_region.rq",
    "examples/successful_grasps_by_object_type.rq",
    "examples/claims_with_evidence.rq",
    "disagree/type_claims_contradicted.rq",
    "disagree/generalisations_contradicted.rq",
    "evidence/claims.rq",
    "evidence/evidence.rq",
    "evidence/lifetime.rq",
    "evidence/provenance.rq",
    "policy/ontology_evidence.rq",
    "policy/diagnosis.rq",
    "voting/votes.rq",
    "thompson/evidence.rq",
    "remote/alive.rq",
    "remote/graphs.rq",
    "remote/attempts.rq",
    "remote/run_exists.rq",
    "remote/run_graphs.rq",
    "remote/dataset_probe.rq",
    "remote/graph_sizes.rq",
    "entailment/10_class_membership.ru",
    "entailment/20_inverse_of.ru",
    "rules/10_object_type_index.ru",
    "rules/20_object_type_membership.ru",
    "rules/30_inverse_properties.ru",
    "rules/40_action_index.ru",
    "rules/50_successful_actions.ru",
    "rules/60_affordances.ru",
    "rules/70_diagnosis.ru",
    "rules/80_attempt_counts.ru",
];

/// Where the engine's SPARQL comes from.
#[derive(Debug, Clone, Default)]
pub struct QuerySource {
    /// A folder laid out like queries/; a file there replaces the embedded one of the same path.
    pub folder: Option<PathBuf>,
}

impl QuerySource {
    /// The embedded queries only.
    pub fn embedded() -> Self {
        QuerySource { folder: None }
    }

    /// Queries from a folder, falling back to the embedded ones.
    pub fn from_folder(folder: impl Into<PathBuf>) -> Self {
        QuerySource {
            folder: Some(folder.into()),
        }
    }

    /// The text of `queries/<path>` and the name to report it by.
    pub fn text(&self, path: &str) -> Result<(String, String), StoreError> {
        if let Some(folder) = &self.folder {
            let file = folder.join(path);
            if file.is_file() {
                let text = read(&file)?;
                return Ok((file.display().to_string(), text));
            }
        }
        EMBEDDED
            .iter()
            .find(|(name, _)| *name == path)
            .map(|(name, text)| (format!("queries/{name}"), (*text).to_owned()))
            .ok_or_else(|| StoreError::Read {
                source_name: format!("queries/{path}"),
                error: std::io::Error::new(std::io::ErrorKind::NotFound, "no such query"),
            })
    }

    /// Parse `queries/<path>` as a query.
    pub fn query(&self, path: &str) -> Result<Query, StoreError> {
        let (name, text) = self.text(path)?;
        Query::parse(&name, &text)
    }

    /// Parse `queries/<path>` as an update.
    pub fn update(&self, path: &str) -> Result<Update, StoreError> {
        let (name, text) = self.text(path)?;
        Update::parse(&name, &text)
    }

    /// The paths under `queries/<folder>/` with the given ending, sorted (a folder override's
    /// files replace and extend the embedded ones).
    pub fn list(&self, folder: &str, ending: &str) -> Result<Vec<String>, StoreError> {
        let prefix = format!("{folder}/");
        let mut paths: Vec<String> = EMBEDDED
            .iter()
            .map(|(name, _)| (*name).to_owned())
            .filter(|name| name.starts_with(&prefix) && name.ends_with(ending))
            .collect();
        if let Some(root) = &self.folder {
            let dir = root.join(folder);
            if dir.is_dir() {
                let entries = std::fs::read_dir(&dir).map_err(|error| StoreError::Read {
                    source_name: dir.display().to_string(),
                    error,
                })?;
                for entry in entries.flatten() {
                    let name = entry.file_name().to_string_lossy().into_owned();
                    if name.ends_with(ending) {
                        let path = format!("{prefix}{name}");
                        if !paths.contains(&path) {
                            paths.push(path);
                        }
                    }
                }
            }
        }
        paths.sort();
        Ok(paths)
    }
}

/// Read a query file.
pub fn read(path: &Path) -> Result<String, StoreError> {
    std::fs::read_to_string(path).map_err(|error| StoreError::Read {
        source_name: path.display().to_string(),
        error,
    })
}

/// A query named on the command line: `-` (standard input), a file, or a query shipped in
/// queries/ by the path `afford query --list` prints (with or without `queries/`), so that the
/// shipped queries run from any folder. Returns the name to report errors with, and the text.
pub fn read_named(arg: &str) -> Result<(String, String), StoreError> {
    if arg == "-" {
        let mut text = String::new();
        std::io::Read::read_to_string(&mut std::io::stdin(), &mut text).map_err(|error| {
            StoreError::Read {
                source_name: "standard input".to_owned(),
                error,
            }
        })?;
        return Ok(("-".to_owned(), text));
    }
    let path = Path::new(arg);
    if path.is_file() {
        return Ok((arg.to_owned(), read(path)?));
    }
    let shipped = arg.strip_prefix("queries/").unwrap_or(arg);
    if let Some((name, text)) = EMBEDDED.iter().find(|(name, _)| *name == shipped) {
        return Ok((format!("queries/{name} (shipped)"), (*text).to_owned()));
    }
    let names: Vec<String> = EMBEDDED
        .iter()
        .filter(|(name, _)| name.ends_with(".rq"))
        .map(|(name, _)| format!("queries/{name}"))
        .collect();
    let hint = crate::domain::nearest(arg, &names.iter().map(String::as_str).collect::<Vec<_>>())
        .map(|n| format!(" (did you mean '{n}'?)"))
        .unwrap_or_default();
    Err(StoreError::Read {
        source_name: arg.to_owned(),
        error: std::io::Error::new(
            std::io::ErrorKind::NotFound,
            format!(
                "no such file, and no shipped query of that name: expected a file, '-' for \
                 standard input, or a name from `afford query --list`{hint}"
            ),
        ),
    })
}

/// The description of a query file: the first sentence of its leading comment, whole (however
/// many lines it spans).
pub fn summary(text: &str) -> String {
    let joined = text
        .lines()
        .map_while(|line| line.strip_prefix('#'))
        .map(str::trim)
        .collect::<Vec<_>>()
        .join(" ");
    match joined.find(". ") {
        Some(end) => joined[..=end].to_owned(),
        None => joined,
    }
}

/// A folder of SPARQL given to override the embedded files that is not laid out as afford reads
/// it: what was found, and what was expected.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct QueriesFolderError(pub String);

/// A `--queries` folder must exist and be laid out like queries/: a misspelt folder, a subfolder
/// afford does not read (`rule/` for `rules/`) or a file of a fixed name afford never runs
/// would otherwise leave the embedded SPARQL running silently.
pub fn check_queries_folder(folder: &Path) -> Result<(), QueriesFolderError> {
    let shown = folder.display();
    if !folder.is_dir() {
        return Err(QueriesFolderError(format!(
            "{shown}: no such folder: expected a folder of SPARQL laid out like queries/ \
             (rules/, policy/, voting/, ...)"
        )));
    }
    let embedded: Vec<&str> = EMBEDDED.iter().map(|(path, _)| *path).collect();
    let mut known: Vec<&str> = embedded
        .iter()
        .filter_map(|path| path.split_once('/').map(|(dir, _)| dir))
        .collect();
    known.sort();
    known.dedup();
    // Folders whose files are found by listing them: a new file there is read too.
    let listed = ["rules", "entailment", "examples"];
    let entries = |dir: &Path| -> Result<Vec<(String, bool)>, QueriesFolderError> {
        let read = std::fs::read_dir(dir).map_err(|error| {
            QueriesFolderError(format!("{}: cannot read: {error}", dir.display()))
        })?;
        let mut names: Vec<(String, bool)> = read
            .flatten()
            .map(|e| {
                (
                    e.file_name().to_string_lossy().into_owned(),
                    e.path().is_dir(),
                )
            })
            .filter(|(name, _)| !name.starts_with('.'))
            .collect();
        names.sort();
        Ok(names)
    };
    let mut read_any = false;
    for (name, is_dir) in entries(folder)? {
        if !is_dir {
            read_any |= embedded.contains(&name.as_str());
            continue;
        }
        if !known.contains(&name.as_str()) {
            let hint = crate::domain::nearest(&name, &known)
                .map(|n| format!(" (did you mean {n}/?)"))
                .unwrap_or_default();
            return Err(QueriesFolderError(format!(
                "{}: a folder afford does not read: expected {}{hint}",
                folder.join(&name).display(),
                known
                    .iter()
                    .map(|k| format!("{k}/"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        for (file, _) in entries(&folder.join(&name))? {
            let path = format!("{name}/{file}");
            let sparql = file.ends_with(".rq") || file.ends_with(".ru");
            if embedded.contains(&path.as_str()) || (listed.contains(&name.as_str()) && sparql) {
                read_any = true;
            } else if sparql {
                let same_folder: Vec<&str> = embedded
                    .iter()
                    .filter(|p| p.starts_with(&format!("{name}/")))
                    .copied()
                    .collect();
                let hint = crate::domain::nearest(&path, &same_folder)
                    .map(|n| format!(" (did you mean {n}?)"))
                    .unwrap_or_default();
                return Err(QueriesFolderError(format!(
                    "{}: a file afford never runs: expected one of {}{hint}",
                    folder.join(&path).display(),
                    same_folder.join(", ")
                )));
            }
        }
    }
    if !read_any {
        return Err(QueriesFolderError(format!(
            "{shown}: no SPARQL file afford reads: expected files laid out like \
             queries/ (rules/10_object_type_index.ru, voting/votes.rq, ...)"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summaries_are_whole_first_sentences() {
        assert_eq!(
            summary("# One question over\n# two lines. And more.\nSELECT"),
            "One question over two lines."
        );
        assert_eq!(summary("# No full stop\nSELECT"), "No full stop");
    }

    #[test]
    fn shipped_queries_are_found_by_their_listed_name() {
        // From the project root the first is the file itself; the second is only shipped.
        assert!(read_named("queries/examples/failures_by_kind.rq").is_ok());
        let (name, text) = read_named("examples/failures_by_kind.rq").unwrap();
        assert!(
            name.contains("(shipped)") && text.contains("SELECT"),
            "{name}"
        );
        let error = read_named("queries/examples/failure_by_kind.rq")
            .unwrap_err()
            .to_string();
        assert!(
            error.contains("did you mean 'queries/examples/failures_by_kind.rq'"),
            "{error}"
        );
    }

    /// The SPARQL files under `dir`, by path relative to `root`.
    fn files_under(root: &Path, dir: &Path, found: &mut Vec<String>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                files_under(root, &path, found);
            } else if path.extension().is_some_and(|e| e == "rq" || e == "ru") {
                let relative = path.strip_prefix(root).unwrap();
                found.push(relative.to_string_lossy().replace('\\', "/"));
            }
        }
    }

    #[test]
    fn every_file_of_queries_is_embedded_and_nothing_else() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("queries");
        let mut on_disk = Vec::new();
        files_under(&root, &root, &mut on_disk);
        on_disk.sort();
        let mut embedded: Vec<String> = EMBEDDED.iter().map(|(p, _)| (*p).to_owned()).collect();
        embedded.sort();
        assert_eq!(
            on_disk, embedded,
            "queries/ and EMBEDDED (src/store/queries.rs) must list the same files"
        );
    }

    #[test]
    fn every_embedded_file_parses() {
        for (path, text) in EMBEDDED {
            if path.ends_with(".ru") {
                Update::parse(path, text).unwrap_or_else(|e| panic!("{e}"));
            } else {
                Query::parse(path, text).unwrap_or_else(|e| panic!("{e}"));
            }
        }
    }

    #[test]
    fn syntax_error_names_file_and_position() {
        let Err(error) = Query::parse("bad.rq", "SELECT ?x WHERE {\n  ?x ?y \n}") else {
            panic!("a query missing its object parses")
        };
        let text = error.to_string();
        assert!(text.starts_with("bad.rq:"), "{text}");
        assert!(text.contains("SPARQL syntax error"), "{text}");
    }
}
