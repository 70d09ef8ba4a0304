//! Files, folders and `owl:imports`, resolved locally only: against the documents loaded, a
//! catalog-v001.xml beside the importing file (as Protégé writes), or a file beside it that
//! declares the imported ontology.

use super::cycles::find_import_cycle;
use super::parse::parse_document;
use super::position::one_line;
use super::{Document, LoadError, ONTOLOGY_EXTENSIONS};
use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};

/// Read one file.
pub fn read_file(path: &Path) -> Result<Document, LoadError> {
    let source_name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|error| LoadError::Io {
        source_name: source_name.clone(),
        error,
    })?;
    parse_document(&source_name, Some(path), &bytes)
}

/// The ontology files in a folder, sorted by name (catalogs left out).
pub fn ontology_files_in(folder: &Path) -> Result<Vec<PathBuf>, LoadError> {
    let entries = std::fs::read_dir(folder).map_err(|error| LoadError::Io {
        source_name: folder.display().to_string(),
        error,
    })?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|path| path.is_file() && is_ontology_file(path))
        .collect();
    files.sort();
    Ok(files)
}

fn is_ontology_file(path: &Path) -> bool {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
    if name.starts_with("catalog") && name.ends_with(".xml") {
        return false;
    }
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| ONTOLOGY_EXTENSIONS.contains(&e.to_ascii_lowercase().as_str()))
}

/// Load files and folders with their import closure, resolved locally.
///
/// A folder contributes every ontology file in it. An import is satisfied by a document already
/// loaded that declares the imported IRI (as ontology or version IRI); else by the
/// catalog-v001.xml beside the importing file; else by a file beside it that declares it.
/// Each file is read once; an import cycle is refused.
pub fn load_with_imports(paths: &[PathBuf]) -> Result<Vec<Document>, LoadError> {
    let mut documents: Vec<Document> = Vec::new();
    let mut seen_files: BTreeSet<PathBuf> = BTreeSet::new();
    for path in paths {
        let files = if path.is_dir() {
            let files = ontology_files_in(path)?;
            if files.is_empty() {
                return Err(LoadError::EmptyFolder {
                    source_name: path.display().to_string(),
                });
            }
            files
        } else {
            vec![path.clone()]
        };
        for file in files {
            if seen_files.insert(file_key(&file)) {
                documents.push(read_file(&file)?);
            }
        }
    }
    let aliases = resolve_imports(&mut documents)?;
    let all: Vec<&Document> = documents.iter().collect();
    find_import_cycle(&all, &aliases)?;
    Ok(documents)
}

/// A file's identity: its canonical path when it has one.
fn file_key(path: &Path) -> PathBuf {
    std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
}

/// True when the document declares this ontology (as ontology or version IRI).
pub fn declares(document: &Document, iri: &str) -> bool {
    document.declared.iter().any(|d| d == iri)
}

/// Load what the documents import, transitively. Returns the imports a catalog resolved to a file
/// declaring another IRI: imported IRI to the index of that file's document.
fn resolve_imports(documents: &mut Vec<Document>) -> Result<HashMap<String, usize>, LoadError> {
    // Parsed sibling files, kept so a folder is scanned at most once per import search.
    let mut sibling_cache: HashMap<PathBuf, Option<Document>> = HashMap::new();
    let mut aliases: HashMap<String, usize> = HashMap::new();
    let mut index = 0;
    while index < documents.len() {
        let imports = documents[index].imports.clone();
        for iri in imports {
            if aliases.contains_key(&iri) || documents.iter().any(|d| declares(d, &iri)) {
                continue;
            }
            let importer = &documents[index];
            let found = find_import(importer, &iri, &mut sibling_cache)?;
            let Some(document) = found else {
                return Err(LoadError::UnresolvedImport {
                    source_name: importer.source_name.clone(),
                    iri,
                });
            };
            // A catalog may map the IRI to a file declaring another one, even to a file already
            // loaded: reading that again would load it twice, or forever if it imports the IRI.
            let key = document.path.as_deref().map(file_key);
            let loaded = key.as_ref().and_then(|key| {
                documents
                    .iter()
                    .position(|d| d.path.as_deref().map(file_key).as_ref() == Some(key))
            });
            match loaded {
                Some(existing) => {
                    aliases.insert(iri, existing);
                }
                None => {
                    if !declares(&document, &iri) {
                        aliases.insert(iri, documents.len());
                    }
                    documents.push(document);
                }
            }
        }
        index += 1;
    }
    Ok(aliases)
}

fn find_import(
    importer: &Document,
    iri: &str,
    sibling_cache: &mut HashMap<PathBuf, Option<Document>>,
) -> Result<Option<Document>, LoadError> {
    let Some(folder) = importer.path.as_ref().and_then(|p| p.parent()) else {
        return Ok(None);
    };
    let folder = if folder.as_os_str().is_empty() {
        Path::new(".")
    } else {
        folder
    };
    let catalog_path = folder.join("catalog-v001.xml");
    if catalog_path.is_file() {
        let catalog =
            horned_catalog::Catalog::from_path(&catalog_path).map_err(|e| LoadError::Syntax {
                source_name: catalog_path.display().to_string(),
                format: "XML catalog",
                position: None,
                message: one_line(&e.to_string()),
            })?;
        if let Some(target) = catalog.resolve(iri) {
            return read_file(&target).map(Some);
        }
    }
    let mut candidates: Vec<Document> = Vec::new();
    for file in ontology_files_in(folder)? {
        let key = std::fs::canonicalize(&file).unwrap_or(file.clone());
        let entry = sibling_cache
            .entry(key)
            .or_insert_with(|| read_file(&file).ok());
        if let Some(document) = entry
            && declares(document, iri)
        {
            candidates.push(document.clone());
        }
    }
    // Taking the first of several by name would silently pick one the user may not mean.
    if candidates.len() > 1 {
        return Err(LoadError::AmbiguousImport {
            source_name: importer.source_name.clone(),
            iri: iri.to_owned(),
            candidates: candidates.iter().map(|d| d.source_name.clone()).collect(),
        });
    }
    Ok(candidates.pop())
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    /// Write small ontologies `name` importing `imports` into a folder.
    pub(in crate::ontology::load) fn ontologies(folder: &Path, files: &[(&str, &[&str])]) {
        for (name, imports) in files {
            let mut text = format!(
                "@prefix owl: <http://www.w3.org/2002/07/owl#> .\n<http://e.org/{name}> a owl:Ontology"
            );
            for import in *imports {
                text.push_str(&format!(" ;\n    owl:imports <http://e.org/{import}>"));
            }
            text.push_str(" .\n");
            std::fs::write(folder.join(format!("{name}.ttl")), text).unwrap();
        }
    }

    #[test]
    fn diamond_imports_are_no_cycle_and_load_each_file_once() {
        let folder = tempfile::tempdir().unwrap();
        ontologies(
            folder.path(),
            &[("a", &["b", "c"]), ("b", &["d"]), ("c", &["d"]), ("d", &[])],
        );
        let documents = load_with_imports(&[folder.path().join("a.ttl")]).unwrap();
        let mut names: Vec<&str> = documents
            .iter()
            .map(|d| d.ontology_iri.as_deref().unwrap())
            .collect();
        names.sort();
        assert_eq!(
            names,
            [
                "http://e.org/a",
                "http://e.org/b",
                "http://e.org/c",
                "http://e.org/d"
            ]
        );
    }

    #[test]
    fn catalog_mapping_two_imports_to_one_file_reads_it_once() {
        let folder = tempfile::tempdir().unwrap();
        ontologies(folder.path(), &[("a", &["x", "y"]), ("b", &[])]);
        std::fs::write(
            folder.path().join("catalog-v001.xml"),
            r#"<?xml version="1.0"?>
<catalog xmlns="urn:oasis:names:tc:entity:xmlns:xml:catalog">
    <uri name="http://e.org/x" uri="b.ttl"/>
    <uri name="http://e.org/y" uri="b.ttl"/>
</catalog>"#,
        )
        .unwrap();
        let documents = load_with_imports(&[folder.path().join("a.ttl")]).unwrap();
        assert_eq!(documents.len(), 2);
    }
}
