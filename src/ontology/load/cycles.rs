//! `owl:imports` cycles among the ontologies loaded together, refused with the path they take.

use super::{Document, LoadError};
use crate::ontology::vocab::{OWL, RDF};
use oxigraph::model::{NamedOrBlankNode, Term, Triple};
use std::collections::{BTreeMap, BTreeSet, HashMap};

/// A cycle as a message: `<a> -> <b> -> <a>`.
pub(super) fn arrows(cycle: &[String]) -> String {
    cycle
        .iter()
        .map(|iri| format!("<{iri}>"))
        .collect::<Vec<_>>()
        .join(" -> ")
}

/// Refuse an `owl:imports` cycle among documents loaded together (an ontology and its data, say).
pub fn check_import_cycles(documents: &[&Document]) -> Result<(), LoadError> {
    find_import_cycle(documents, &HashMap::new())
}

/// The first `owl:imports` cycle among the ontologies the documents declare, as an error.
///
/// The graph's nodes are ontology IRIs (a version IRI stands for its ontology), so a merged export
/// declaring an ontology and what it imports is no cycle, while an ontology importing itself is.
pub(super) fn find_import_cycle(
    documents: &[&Document],
    aliases: &HashMap<String, usize>,
) -> Result<(), LoadError> {
    let rdf_type = format!("{RDF}type");
    let owl_ontology = format!("{OWL}Ontology");
    let owl_imports = format!("{OWL}imports");
    let owl_version = format!("{OWL}versionIRI");
    let named = |triple: &Triple| -> Option<(String, String)> {
        match (&triple.subject, &triple.object) {
            (NamedOrBlankNode::NamedNode(s), Term::NamedNode(o)) => {
                Some((s.as_str().to_owned(), o.as_str().to_owned()))
            }
            _ => None,
        }
    };
    let mut canonical: HashMap<String, String> = HashMap::new();
    let mut stated: Vec<(String, String, &str)> = Vec::new();
    for document in documents {
        for triple in &document.triples {
            let predicate = triple.predicate.as_str();
            let Some((subject, object)) = named(triple) else {
                continue;
            };
            if predicate == rdf_type && object == owl_ontology {
                canonical.entry(subject.clone()).or_insert(subject);
            } else if predicate == owl_version {
                canonical.entry(object).or_insert(subject);
            } else if predicate == owl_imports {
                stated.push((subject, object, document.source_name.as_str()));
            }
        }
    }
    for (iri, &index) in aliases {
        if let Some(target) = documents.get(index).and_then(|d| d.ontology_iri.as_ref()) {
            let target = canonical.get(target).unwrap_or(target).clone();
            canonical.entry(iri.clone()).or_insert(target);
        }
    }
    let canon = |iri: &String| canonical.get(iri).unwrap_or(iri).clone();
    // Importer to imported, with the file stating the import; sorted so the report is stable.
    let mut edges: BTreeMap<String, BTreeMap<String, &str>> = BTreeMap::new();
    let mut roots: Vec<String> = Vec::new();
    for (subject, object, file) in &stated {
        let (from, to) = (canon(subject), canon(object));
        if !canonical.contains_key(object) {
            // Imported from nowhere loaded (a data file's import checked elsewhere): no edge.
            continue;
        }
        roots.push(from.clone());
        edges.entry(from).or_default().entry(to).or_insert(file);
    }
    let mut done: BTreeSet<String> = BTreeSet::new();
    for root in &roots {
        let mut path: Vec<String> = Vec::new();
        if let Some(cycle) = cycle_from(root, &edges, &mut done, &mut path) {
            let source_name = edges[&cycle[0]][&cycle[1]].to_owned();
            return Err(LoadError::ImportCycle { source_name, cycle });
        }
    }
    Ok(())
}

/// Depth-first search from `node`; `path` holds the ontologies being visited.
fn cycle_from(
    node: &String,
    edges: &BTreeMap<String, BTreeMap<String, &str>>,
    done: &mut BTreeSet<String>,
    path: &mut Vec<String>,
) -> Option<Vec<String>> {
    if let Some(start) = path.iter().position(|n| n == node) {
        let mut cycle = path[start..].to_vec();
        cycle.push(node.clone());
        return Some(cycle);
    }
    if done.contains(node) {
        return None;
    }
    path.push(node.clone());
    for next in edges.get(node).into_iter().flat_map(BTreeMap::keys) {
        if let Some(cycle) = cycle_from(next, edges, done, path) {
            return Some(cycle);
        }
    }
    path.pop();
    done.insert(node.clone());
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ontology::load::imports::tests::ontologies;
    use crate::ontology::load::{load_with_imports, parse_document};

    #[test]
    fn cycle_below_the_given_file_is_reported_where_it_starts() {
        let folder = tempfile::tempdir().unwrap();
        ontologies(
            folder.path(),
            &[("a", &["b"]), ("b", &["c"]), ("c", &["b"])],
        );
        let error = load_with_imports(&[folder.path().join("a.ttl")]).unwrap_err();
        let LoadError::ImportCycle { source_name, cycle } = &error else {
            panic!("{error}");
        };
        assert!(source_name.ends_with("b.ttl"), "{error}");
        assert_eq!(
            cycle,
            &["http://e.org/b", "http://e.org/c", "http://e.org/b"]
        );
        assert_eq!(error.to_string().lines().count(), 1);
    }

    #[test]
    fn merged_export_declaring_what_it_imports_is_no_cycle() {
        let text = b"@prefix owl: <http://www.w3.org/2002/07/owl#> .
<http://e.org/x> a owl:Ontology ; owl:imports <http://e.org/y> .
<http://e.org/y> a owl:Ontology .
";
        let document = parse_document("merged.ttl", None, text).unwrap();
        assert!(document.imports.is_empty());
        check_import_cycles(&[&document]).unwrap();
    }
}
