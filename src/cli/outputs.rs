//! A command's output files: checked before any work, the knowledge and inferred graphs of a
//! store as files, and writing all of a command's outputs or none (`-` is standard output).

use afford::Error;
use afford::knowledge::knowledge_base_header;
use afford::ontology::load::Document;
use afford::ontology::vocab::{LEARNED_ONTOLOGY, OWL};
use afford::store::Graph;
use oxigraph::io::RdfFormat;
use oxigraph::model::{NamedNode, Triple};
use std::path::{Path, PathBuf};

/// True for `-`, standard output.
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Check, before any work, that every output can be written: at most one is standard output,
/// and each file's folder exists and takes a new file. A long run then never fails at its end
/// for a mistyped folder.
pub fn check_outputs(paths: &[&Path]) -> Result<(), Error> {
    if paths.iter().filter(|p| is_stdout(p)).count() > 1 {
        return Err(afford::error::OutputError::OneStdout.into());
    }
    for path in paths.iter().filter(|p| !is_stdout(p)) {
        if path.is_dir() {
            return Err(cannot_write(path, "it is a folder: expected a file name"));
        }
        let folder = folder_of(path);
        if !folder.is_dir() {
            let why = if folder.exists() {
                format!("{} is not a folder", folder.display())
            } else {
                format!("the folder {} does not exist", folder.display())
            };
            return Err(cannot_write(path, &why));
        }
        probe(folder).map_err(|error| Error::Write {
            path: path.display().to_string(),
            error,
        })?;
    }
    Ok(())
}

/// Check an output folder before any work: it is a folder that takes a new file, or it can be
/// created (its nearest existing ancestor is such a folder).
pub fn check_output_dir(dir: &Path) -> Result<(), Error> {
    let mut existing = dir;
    while !existing.exists() {
        existing = match existing.parent() {
            Some(parent) if !parent.as_os_str().is_empty() => parent,
            _ => Path::new("."),
        };
    }
    if !existing.is_dir() {
        return Err(cannot_write(
            dir,
            &format!("{} is not a folder", existing.display()),
        ));
    }
    probe(existing).map_err(|error| Error::Write {
        path: dir.display().to_string(),
        error,
    })
}

fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    }
}

fn cannot_write(path: &Path, why: &str) -> Error {
    Error::Write {
        path: path.display().to_string(),
        error: std::io::Error::new(std::io::ErrorKind::NotFound, why.to_owned()),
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

/// The file of one approach when a run has several (`kb.ttl` → `kb-voting.ttl`); the path
/// itself for one approach, and for standard output.
pub fn per_approach(path: &Path, approach: &str, several: bool) -> PathBuf {
    if !several || is_stdout(path) {
        return path.to_path_buf();
    }
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = match path.extension() {
        Some(extension) => format!("{stem}-{approach}.{}", extension.to_string_lossy()),
        None => format!("{stem}-{approach}"),
    };
    path.with_file_name(name)
}

/// The format a saved graph is written in, by the path's extension: RDF/XML for .owl, .rdf and
/// .xml, N-Triples for .nt, else Turtle.
fn saved_format(path: &Path) -> RdfFormat {
    match path.extension().and_then(|e| e.to_str()) {
        Some("owl") | Some("rdf") | Some("xml") => RdfFormat::RdfXml,
        Some("nt") => RdfFormat::NTriples,
        _ => RdfFormat::Turtle,
    }
}

/// The inferred graph of a store (what the rules concluded, the graph the policies read).
pub fn inferred_bytes(
    store: &afford::store::KnowledgeStore,
    path: &Path,
) -> Result<Vec<u8>, Error> {
    Ok(store.serialize(&[Graph::Inferred], saved_format(path))?)
}

/// The learned graph of a store as a Turtle (or RDF/XML) file whose header imports every
/// ontology it was learned with (the grasping ontology, the catalogues, a new object's file), so
/// that read again it finds them, or says which is missing.
pub fn knowledge_bytes(
    store: &afford::store::KnowledgeStore,
    path: &Path,
    ontologies: &[Document],
) -> Result<Vec<u8>, Error> {
    let mut header = knowledge_base_header();
    let learned = NamedNode::new_unchecked(LEARNED_ONTOLOGY);
    let imports = NamedNode::new_unchecked(format!("{OWL}imports"));
    for iri in ontologies.iter().filter_map(|d| d.ontology_iri.as_deref()) {
        let triple = Triple::new(
            learned.clone(),
            imports.clone(),
            NamedNode::new_unchecked(iri),
        );
        if !header.contains(&triple) {
            // Beside the grasping ontology's import, so the header lists them together.
            header.insert(2, triple);
        }
    }
    let at = header.len();
    let mut triples = header;
    triples.extend(store.triples(&[Graph::Learned])?);
    afford::store::sort_triples(&mut triples[at..]);
    Ok(afford::store::serialize_triples(
        &triples,
        saved_format(path),
    )?)
}

/// A chart of `series` as the file at `path` asks: PNG for .png (1200 × 750), else SVG.
pub fn chart_bytes(
    path: &Path,
    title: &str,
    axis: &afford::report::XAxis,
    series: &[afford::report::Series],
) -> Result<Vec<u8>, Error> {
    if path.extension().and_then(|e| e.to_str()) == Some("png") {
        return afford::report::plot_png_with(title, axis, series, 1200, 750).map_err(|e| {
            afford::error::EngineError::Chart {
                figure: path.display().to_string(),
                message: e.to_string(),
            }
            .into()
        });
    }
    Ok(afford::report::plot_svg_with(title, axis, series).into_bytes())
}

/// Write a command's output files all or nothing (`-` to standard output once the files are
/// written), then say so.
pub fn write_outputs(files: &[(&Path, Vec<u8>)]) -> Result<(), Error> {
    let borrowed: Vec<(&Path, &[u8])> = files
        .iter()
        .filter(|(p, _)| !is_stdout(p))
        .map(|(p, b)| (*p, b.as_slice()))
        .collect();
    afford::error::write_all_atomically(&borrowed)?;
    for (path, bytes) in files {
        if is_stdout(path) {
            super::print(bytes);
        } else {
            eprintln!("afford: wrote {}", path.display());
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_approach_gets_its_own_file_only_when_there_are_several() {
        let kb = Path::new("out/kb.ttl");
        assert_eq!(
            per_approach(kb, "voting", true),
            Path::new("out/kb-voting.ttl")
        );
        assert_eq!(per_approach(kb, "voting", false), kb);
        assert_eq!(per_approach(Path::new("-"), "voting", true), Path::new("-"));
    }

    #[test]
    fn a_missing_folder_is_named_before_any_work() {
        let error = check_outputs(&[Path::new("/nonexistent/x.csv")]).unwrap_err();
        assert_eq!(
            error.to_string(),
            "/nonexistent/x.csv: cannot write: the folder /nonexistent does not exist"
        );
        assert!(check_outputs(&[Path::new("-"), Path::new("-")]).is_err());
    }
}
