//! `afford init DIR`: the shipped ontology/ and queries/ written out for a user to edit, then run
//! with `--ontology DIR/ontology --queries DIR/queries`.

use super::error::CliError;
use afford::ontology::load;
use afford::store::queries::EMBEDDED;
use std::path::{Path, PathBuf};

/// The shipped files, by their path under DIR.
fn shipped() -> Vec<(PathBuf, &'static str)> {
    let ontology = [
        ("grasping.ttl", load::EMBEDDED_GRASPING),
        ("objects.ttl", load::EMBEDDED_OBJECTS),
        ("ycb.ttl", load::EMBEDDED_YCB),
        ("hands.ttl", load::EMBEDDED_HANDS),
    ];
    ontology
        .into_iter()
        .map(|(name, text)| (Path::new("ontology").join(name), text))
        .chain(
            EMBEDDED
                .iter()
                .map(|(path, text)| (Path::new("queries").join(path), *text)),
        )
        .collect()
}

/// Write the shipped files into `dir`, refusing (before writing anything) when any exists.
pub fn init(dir: &Path) -> Result<(), CliError> {
    let files: Vec<(PathBuf, &str)> = shipped()
        .into_iter()
        .map(|(path, text)| (dir.join(path), text))
        .collect();
    let existing: Vec<PathBuf> = files
        .iter()
        .filter(|(path, _)| path.symlink_metadata().is_ok())
        .map(|(path, _)| path.clone())
        .collect();
    if !existing.is_empty() {
        return Err(CliError::InitExists { paths: existing });
    }
    super::outputs::check_output_dir(dir)?;
    let mut folders: Vec<&Path> = files.iter().filter_map(|(p, _)| p.parent()).collect();
    folders.sort();
    folders.dedup();
    // The folders made here, removed again if a file cannot be written.
    let mut made: Vec<PathBuf> = Vec::new();
    for folder in &folders {
        let mut missing: Vec<&Path> = folder.ancestors().take_while(|a| !a.exists()).collect();
        missing.reverse();
        std::fs::create_dir_all(folder).map_err(|error| afford::output::OutputError::Write {
            path: folder.display().to_string(),
            error,
        })?;
        made.extend(missing.into_iter().map(Path::to_path_buf));
    }
    let borrowed: Vec<(&Path, &[u8])> = files
        .iter()
        .map(|(path, text)| (path.as_path(), text.as_bytes()))
        .collect();
    if let Err(error) = afford::output::write_all_atomically(&borrowed) {
        for folder in made.iter().rev() {
            let _ = std::fs::remove_dir(folder);
        }
        return Err(error.into());
    }
    let (ontology, queries) = (dir.join("ontology"), dir.join("queries"));
    eprintln!(
        "afford: wrote {} ({} files) and {} ({} files); run with --ontology {} --queries {}",
        ontology.display(),
        files
            .iter()
            .filter(|(p, _)| p.starts_with(&ontology))
            .count(),
        queries.display(),
        files
            .iter()
            .filter(|(p, _)| p.starts_with(&queries))
            .count(),
        ontology.display(),
        queries.display()
    );
    Ok(())
}
