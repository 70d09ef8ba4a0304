//! What makes an export reproducible and readable in Protégé: blank nodes with canonical labels
//! (the same store gives the same bytes, so a learned KB can be diffed under version control), and
//! one `owl:Ontology` header for a file that merges several ontologies.

use crate::ontology::vocab::{OWL, RDF, RDFS};
use oxigraph::model::dataset::CanonicalizationAlgorithm;
use oxigraph::model::{
    BlankNode, Dataset, GraphNameRef, Literal, NamedNode, NamedOrBlankNode, QuadRef, Term, Triple,
};
use std::collections::HashMap;

/// The IRI of the one ontology an export of a merged store declares.
pub const EXPORT_ONTOLOGY: &str = "https://w3id.org/afford/export";

/// Relabel the blank nodes of `triples` canonically (oxrdf's canonicalisation): labels depend
/// on the graph's shape, not on the order or the random labels of parsing.
pub fn canonical_blank_nodes(triples: &mut [Triple]) {
    if !triples.iter().any(has_blank_node) {
        return;
    }
    let mut dataset = Dataset::new();
    for t in triples.iter() {
        dataset.insert(QuadRef::new(
            t.subject.as_ref(),
            t.predicate.as_ref(),
            t.object.as_ref(),
            GraphNameRef::DefaultGraph,
        ));
    }
    let mapping: HashMap<BlankNode, BlankNode> = dataset
        .canonicalize_blank_nodes(CanonicalizationAlgorithm::Unstable)
        .into_iter()
        .map(|(from, to)| (from.into_owned(), to))
        .collect();
    let map = |b: &BlankNode| mapping.get(b).cloned().unwrap_or_else(|| b.clone());
    for t in triples.iter_mut() {
        if let NamedOrBlankNode::BlankNode(b) = &t.subject {
            t.subject = map(b).into();
        }
        if let Term::BlankNode(b) = &t.object {
            t.object = map(b).into();
        }
    }
}

fn has_blank_node(t: &Triple) -> bool {
    t.subject.is_blank_node() || t.object.is_blank_node()
}

/// When `triples` declare more than one `owl:Ontology`, replace their headers by one: the
/// export's, importing what the merged ontologies import from outside the file, and saying in a
/// comment which ontologies (and versions) it merges. One header is what Protégé and the OWL API
/// expect of a file.
pub fn one_ontology_header(triples: Vec<Triple>) -> Vec<Triple> {
    let rdf_type = NamedNode::new_unchecked(format!("{RDF}type"));
    let ontology_class: Term = NamedNode::new_unchecked(format!("{OWL}Ontology")).into();
    let headers: Vec<NamedOrBlankNode> = sorted_unique(
        triples
            .iter()
            .filter(|t| t.predicate == rdf_type && t.object == ontology_class)
            .map(|t| t.subject.clone()),
    );
    if headers.len() < 2 {
        return triples;
    }
    let imports = NamedNode::new_unchecked(format!("{OWL}imports"));
    let version = NamedNode::new_unchecked(format!("{OWL}versionIRI"));
    let merged: Vec<String> = headers
        .iter()
        .map(|h| {
            let version = triples
                .iter()
                .find(|t| t.subject == *h && t.predicate == version)
                .map(|t| format!(" ({})", t.object))
                .unwrap_or_default();
            format!("{h}{version}")
        })
        .collect();
    let outside: Vec<Term> = sorted_unique(
        triples
            .iter()
            .filter(|t| headers.contains(&t.subject) && t.predicate == imports)
            .map(|t| t.object.clone())
            .filter(|o| !headers.iter().any(|h| Term::from(h.clone()) == *o)),
    );
    let export = NamedNode::new_unchecked(EXPORT_ONTOLOGY);
    let mut out = vec![
        Triple::new(export.clone(), rdf_type.clone(), ontology_class.clone()),
        Triple::new(
            export.clone(),
            NamedNode::new_unchecked(format!("{RDFS}comment")),
            Literal::new_language_tagged_literal_unchecked(
                format!("Exported by afford, merging {}.", merged.join(", ")),
                "en",
            ),
        ),
    ];
    out.extend(
        outside
            .into_iter()
            .map(|o| Triple::new(export.clone(), imports.clone(), o)),
    );
    // The merged headers stay annotated (a catalogue's name, labels), but are no longer
    // ontologies of their own.
    out.extend(triples.into_iter().filter(|t| {
        !(headers.contains(&t.subject)
            && (t.predicate == imports
                || t.predicate == version
                || (t.predicate == rdf_type && t.object == ontology_class)))
    }));
    out
}

/// Items in the order of their text, each once.
fn sorted_unique<T: ToString + PartialEq>(items: impl Iterator<Item = T>) -> Vec<T> {
    let mut items: Vec<T> = items.collect();
    items.sort_by_cached_key(ToString::to_string);
    items.dedup();
    items
}

/// Triples that horned-owl could not read as OWL 2 when writing functional syntax.
#[derive(Debug, Clone, thiserror::Error)]
#[error(
    "cannot be written as OWL functional syntax: {unread} triple(s) are not OWL 2 that horned-owl can read{}",
    if .examples.is_empty() { String::new() } else { format!(" (such as {})", .examples.join("; ")) }
)]
pub struct FunctionalSyntaxError {
    /// How many triples (and blank-node groups) were left unread.
    pub unread: usize,
    /// A few of them, as horned-owl shows them.
    pub examples: Vec<String>,
}

/// Triples (one ontology, already sorted and with one header) as OWL functional syntax, written
/// by horned-owl with afford's prefixes. Components are written in horned-owl's order (by kind,
/// then by value), so the same triples give the same bytes. Refused when any triple is not OWL 2
/// horned-owl reads, rather than leaving it out silently.
pub fn functional_syntax(triples: &[Triple]) -> Result<Vec<u8>, FunctionalSyntaxError> {
    use horned_owl::model::{AnnotatedComponent, RcStr};
    use horned_owl::ontology::component_mapped::ComponentMappedOntology;
    use horned_owl::ontology::set::SetOntology;
    use std::rc::Rc;
    let failed = |message: String| FunctionalSyntaxError {
        unread: 0,
        examples: vec![message],
    };
    let (ontology, incomplete) = crate::ontology::check::horned_read(triples).map_err(failed)?;
    if !incomplete.is_complete() {
        let mut examples: Vec<String> = incomplete
            .simple
            .iter()
            .take(3)
            .map(|t| format!("{:?}", t.triple()))
            .collect();
        examples.extend(
            incomplete
                .bnode
                .iter()
                .take(2)
                .map(|g| format!("{:?}", g.vec_triple())),
        );
        return Err(FunctionalSyntaxError {
            unread: incomplete.simple.len() + incomplete.bnode.len(),
            examples,
        });
    }
    let set: SetOntology<RcStr> = ontology.into();
    let mapped: ComponentMappedOntology<RcStr, Rc<AnnotatedComponent<RcStr>>> = set.into();
    let mut mapping = curie::PrefixMapping::default();
    for (prefix, namespace) in crate::ontology::vocab::PREFIXES {
        mapping
            .add_prefix(prefix, namespace)
            .expect("afford's prefixes are valid");
    }
    horned_owl::io::ofn::writer::write(Vec::new(), &mapped, Some(&mapping))
        .map_err(|e| failed(e.to_string()))
}
