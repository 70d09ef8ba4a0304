//! `afford check`: what the loaded ontology holds and whether the engine can run on it.

use super::load::Document;
use super::vocab::{
    self, GRASPING, HANDS, OBJECTS, OWL, RDF, REQUIRED_CLASSES, REQUIRED_DATA_PROPERTIES,
    REQUIRED_OBJECT_PROPERTIES,
};
use horned_owl::io::rdf::reader::{ConcreteRDFOntology, IncompleteParse};
use horned_owl::model::{AnnotatedComponent, Build, RcStr};
use horned_owl::ontology::set::SetOntology;
use oxigraph::model::{NamedOrBlankNode, Term, Triple};
use std::collections::BTreeSet;
use std::rc::Rc;

/// Counts over the whole import closure.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Counts {
    /// Declared owl:Class IRIs.
    pub classes: usize,
    /// Declared object properties.
    pub object_properties: usize,
    /// Declared datatype properties.
    pub data_properties: usize,
    /// Declared annotation properties.
    pub annotation_properties: usize,
    /// Declared named individuals.
    pub individuals: usize,
    /// OWL components (axioms, declarations, annotations) horned-owl read.
    pub axioms: usize,
    /// Triples.
    pub triples: usize,
    /// Catalogue objects.
    pub objects: usize,
    /// Hands.
    pub hands: usize,
}

/// What `check` found.
#[derive(Debug, Clone, Default)]
pub struct CheckReport {
    /// One line per file: name, format, triples.
    pub files: Vec<(String, &'static str, usize)>,
    /// Counts over all files.
    pub counts: Counts,
    /// Problems, one message each; empty when the ontology is fine.
    pub problems: Vec<String>,
}

impl CheckReport {
    /// True when nothing is wrong.
    pub fn is_clean(&self) -> bool {
        self.problems.is_empty()
    }
}

/// What the modules that read the ontology (the catalogue of objects, the hands) found in it,
/// handed to [`check`] as plain data: the ontology depends on none of its readers.
#[derive(Debug, Clone, Default)]
pub struct Readings {
    /// Objects the catalogue read.
    pub objects: usize,
    /// Hands read.
    pub hands: usize,
    /// The readers' problems, one message each (the objects' first, then the hands').
    pub problems: Vec<String>,
}

/// Check documents (an import closure), with what the catalogue and hands read from them.
pub fn check(documents: &[Document], readings: &Readings) -> CheckReport {
    let mut report = CheckReport::default();
    let triples: Vec<&Triple> = documents.iter().flat_map(|d| d.triples.iter()).collect();
    for document in documents {
        report.files.push((
            document.source_name.clone(),
            document.format.name(),
            document.triples.len(),
        ));
    }
    let declared = declarations(&triples);
    report.counts = Counts {
        classes: declared.of(&format!("{OWL}Class")).len(),
        object_properties: declared.of(&format!("{OWL}ObjectProperty")).len(),
        data_properties: declared.of(&format!("{OWL}DatatypeProperty")).len(),
        annotation_properties: declared.of(&format!("{OWL}AnnotationProperty")).len(),
        individuals: declared.of(&format!("{OWL}NamedIndividual")).len(),
        axioms: 0,
        triples: triples.len(),
        objects: readings.objects,
        hands: readings.hands,
    };

    for (kind, names) in [
        ("Class", &REQUIRED_CLASSES[..]),
        ("ObjectProperty", &REQUIRED_OBJECT_PROPERTIES[..]),
        ("DatatypeProperty", &REQUIRED_DATA_PROPERTIES[..]),
    ] {
        let present = declared.of(&format!("{OWL}{kind}"));
        for name in names {
            let iri = format!("{GRASPING}{name}");
            if !present.contains(&iri) {
                report.problems.push(format!(
                    "<{iri}>: required owl:{kind} g:{name} is not declared"
                ));
            }
        }
    }
    let individuals = declared.of(&format!("{OWL}NamedIndividual"));
    for name in vocab::required_individuals() {
        let iri = format!("{GRASPING}{name}");
        if !individuals.contains(&iri) {
            report.problems.push(format!(
                "<{iri}>: required individual g:{name} is not declared"
            ));
        }
    }
    report.problems.extend(undeclared(&triples, &declared));
    report.problems.extend(readings.problems.iter().cloned());
    if readings.objects == 0 {
        report.problems.push(
            "no object in the catalogue: expected individuals of a subclass of g:ObjectType"
                .to_owned(),
        );
    }

    match horned_parse(&triples) {
        Ok((components, incomplete)) => {
            report.counts.axioms = components;
            report.problems.extend(incomplete);
        }
        Err(message) => report.problems.push(format!("horned-owl: {message}")),
    }
    report
}

/// IRIs declared with each rdf:type.
struct Declarations(Vec<(String, String)>);

impl Declarations {
    fn of(&self, kind: &str) -> BTreeSet<String> {
        self.0
            .iter()
            .filter(|(_, k)| k == kind)
            .map(|(iri, _)| iri.clone())
            .collect()
    }

    fn is_declared(&self, iri: &str) -> bool {
        self.0.iter().any(|(i, _)| i == iri)
    }
}

fn declarations(triples: &[&Triple]) -> Declarations {
    let rdf_type = format!("{RDF}type");
    Declarations(
        triples
            .iter()
            .filter(|t| t.predicate.as_str() == rdf_type)
            .filter_map(|t| match (&t.subject, &t.object) {
                (NamedOrBlankNode::NamedNode(s), Term::NamedNode(o)) => {
                    Some((s.as_str().to_owned(), o.as_str().to_owned()))
                }
                _ => None,
            })
            .collect(),
    )
}

/// Every IRI of afford's namespaces that is used but never typed: usually a typo.
fn undeclared(triples: &[&Triple], declared: &Declarations) -> Vec<String> {
    let mut used = BTreeSet::new();
    for triple in triples {
        if let NamedOrBlankNode::NamedNode(s) = &triple.subject {
            used.insert(s.as_str());
        }
        used.insert(triple.predicate.as_str());
        if let Term::NamedNode(o) = &triple.object {
            used.insert(o.as_str());
        }
    }
    used.into_iter()
        .filter(|iri| [GRASPING, OBJECTS, HANDS].iter().any(|ns| iri.starts_with(ns)))
        .filter(|iri| !declared.is_declared(iri))
        .map(|iri| format!("<{iri}>: used but not declared (expected an rdf:type such as owl:Class, owl:ObjectProperty or owl:NamedIndividual)"))
        .collect()
}

/// Parse the closure with horned-owl: the number of components, and what it could not understand.
fn horned_parse(triples: &[&Triple]) -> Result<(usize, Vec<String>), String> {
    let mut ntriples = String::new();
    for triple in triples {
        ntriples.push_str(&triple.to_string());
        ntriples.push_str(" .\n");
    }
    let build: Build<RcStr> = Build::new_rc();
    let config = horned_owl::io::RDFParserConfiguration {
        common: horned_owl::io::ParserConfiguration::new(&build),
        format: Some(oxigraph::io::RdfFormat::NTriples),
    };
    let mut reader = std::io::BufReader::new(ntriples.as_bytes());
    let (ontology, incomplete): (
        ConcreteRDFOntology<RcStr, Rc<AnnotatedComponent<RcStr>>>,
        IncompleteParse<RcStr>,
    ) = horned_owl::io::rdf::reader::read(&mut reader, config).map_err(|e| e.to_string())?;
    let set: SetOntology<RcStr> = ontology.into();
    let mut problems = Vec::new();
    if !incomplete.is_complete() {
        let mut described = Vec::new();
        for triple in incomplete.simple.iter().take(5) {
            described.push(format!("{:?}", triple.triple()));
        }
        for group in incomplete.bnode.iter().take(3) {
            described.push(format!("{:?}", group.vec_triple()));
        }
        problems.push(format!(
            "horned-owl could not read {} triple(s), {} blank-node group(s), {} class expression(s) as OWL 2{}{}",
            incomplete.simple.len(),
            incomplete.bnode.len(),
            incomplete.class_expression.len(),
            if described.is_empty() { "" } else { ": " },
            described.join("; ")
        ));
    }
    Ok((set.iter().count(), problems))
}
