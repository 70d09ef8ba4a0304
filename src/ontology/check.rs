//! `afford check`: what the loaded ontology holds and whether the engine can run on it.

use super::load::Document;
use super::vocab::{
    self, GRASPING, HANDS, OBJECTS, OWL, RDF, RDFS, REQUIRED_CLASSES, REQUIRED_DATA_PROPERTIES,
    REQUIRED_OBJECT_PROPERTIES, XSD,
};
use crate::ontology::vocab::compact_iri;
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

    /// The problems as an error, when there are any: what every command that loads an ontology
    /// refuses to run on.
    pub fn into_result(self) -> Result<(), CheckFailed> {
        if self.problems.is_empty() {
            Ok(())
        } else {
            Err(CheckFailed {
                problems: self.problems,
            })
        }
    }
}

/// The ontology has problems: the first one, and how many more `afford check` lists.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{}", first_and_count(.problems))]
pub struct CheckFailed {
    /// Every problem, one message each.
    pub problems: Vec<String>,
}

fn first_and_count(problems: &[String]) -> String {
    match problems {
        [] => "the ontology has problems".to_owned(),
        [one] => one.clone(),
        [first, rest @ ..] => format!(
            "{first} (and {} more problem(s): `afford check` lists them)",
            rest.len()
        ),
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
    report
        .problems
        .extend(undeclared(documents, &triples, &declared));
    report
        .problems
        .extend(repeated_functional(documents, &triples));
    report.problems.extend(non_numeric(documents, &triples));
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

/// Every IRI of afford's namespaces that is used but never typed: usually a typo, so the nearest
/// declared IRI of the same namespace is suggested, and the first line using it is named.
fn undeclared(documents: &[Document], triples: &[&Triple], declared: &Declarations) -> Vec<String> {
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
    let known: Vec<&str> = declared.0.iter().map(|(iri, _)| iri.as_str()).collect();
    used.into_iter()
        .filter(|iri| [GRASPING, OBJECTS, HANDS].iter().any(|ns| iri.starts_with(ns)))
        .filter(|iri| !declared.is_declared(iri))
        .map(|iri| {
            let (namespace, local) = split_iri(iri);
            let candidates: Vec<&str> = known
                .iter()
                .filter(|k| split_iri(k).0 == namespace)
                .map(|k| split_iri(k).1)
                .collect();
            let hint = crate::domain::nearest(local, &candidates)
                .map(|n| format!(" (did you mean {}?)", compact_iri(&format!("{namespace}{n}"))))
                .unwrap_or_default();
            format!(
                "{}{} is used but not declared: expected an rdf:type such as owl:Class, owl:ObjectProperty or owl:NamedIndividual{hint}",
                place(documents, iri, None),
                compact_iri(iri)
            )
        })
        .collect()
}

/// A property the ontology declares functional given more than one value for a subject
/// (`g:mass 0.54 , 0.6`): the engine would silently read one of them.
fn repeated_functional(documents: &[Document], triples: &[&Triple]) -> Vec<String> {
    let rdf_type = format!("{RDF}type");
    let functional_class = format!("{OWL}FunctionalProperty");
    let functional: BTreeSet<&str> = triples
        .iter()
        .filter(|t| t.predicate.as_str() == rdf_type)
        .filter(|t| matches!(&t.object, Term::NamedNode(o) if o.as_str() == functional_class))
        .filter_map(|t| match &t.subject {
            NamedOrBlankNode::NamedNode(s) => Some(s.as_str()),
            _ => None,
        })
        .collect();
    let mut values: std::collections::BTreeMap<(String, &str), Vec<&Term>> = Default::default();
    for triple in triples {
        if let NamedOrBlankNode::NamedNode(subject) = &triple.subject
            && functional.contains(triple.predicate.as_str())
        {
            let entry = values
                .entry((subject.as_str().to_owned(), triple.predicate.as_str()))
                .or_default();
            // The same number written twice (0.050 and 0.05, from two copies of one file) is
            // one value.
            if !entry.iter().any(|t| same_value(t, &triple.object)) {
                entry.push(&triple.object);
            }
        }
    }
    values
        .into_iter()
        .filter(|(_, v)| v.len() > 1)
        .map(|((subject, predicate), v)| {
            let shown: Vec<String> = v.iter().map(|t| show_value(t)).collect();
            format!(
                "{}{} {} is given {} values ({}): {} is functional: expected one value",
                place(documents, &subject, Some(&shown[1])),
                compact_iri(&subject),
                compact_iri(predicate),
                v.len(),
                shown.join(", "),
                compact_iri(predicate),
            )
        })
        .collect()
}

/// True when two terms are the same value: equal, or literals of the same number.
fn same_value(a: &Term, b: &Term) -> bool {
    match (a, b) {
        (Term::Literal(x), Term::Literal(y)) => {
            x == y
                || matches!(
                    (x.value().trim().parse::<f64>(), y.value().trim().parse::<f64>()),
                    (Ok(p), Ok(q)) if p == q
                )
        }
        _ => a == b,
    }
}

/// A value of a data property whose declared range is numeric (`rdfs:range xsd:decimal`) that is
/// not a number (`g:mass "heavy"`).
fn non_numeric(documents: &[Document], triples: &[&Triple]) -> Vec<String> {
    let range = format!("{RDFS}range");
    let numeric: std::collections::BTreeMap<&str, &str> = triples
        .iter()
        .filter(|t| t.predicate.as_str() == range)
        .filter_map(|t| match (&t.subject, &t.object) {
            (NamedOrBlankNode::NamedNode(s), Term::NamedNode(o))
                if NUMERIC_TYPES
                    .iter()
                    .any(|n| o.as_str() == format!("{XSD}{n}")) =>
            {
                Some((s.as_str(), o.as_str()))
            }
            _ => None,
        })
        .collect();
    let mut problems = Vec::new();
    for triple in triples {
        let Some(expected) = numeric.get(triple.predicate.as_str()) else {
            continue;
        };
        let problem = match &triple.object {
            Term::Literal(literal)
                if literal
                    .value()
                    .trim()
                    .parse::<f64>()
                    .is_ok_and(f64::is_finite) =>
            {
                continue;
            }
            Term::Literal(literal) => format!("\"{}\" is not a number", literal.value()),
            other => format!("{} is not a number", show_value(other)),
        };
        let subject = triple.subject.to_string();
        let subject = subject.trim_start_matches('<').trim_end_matches('>');
        let shown = match &triple.object {
            Term::Literal(literal) => literal.value().to_owned(),
            other => other.to_string(),
        };
        problems.push(format!(
            "{}{} {} {problem}: expected a number ({})",
            place(documents, subject, Some(&shown)),
            compact_iri(subject),
            compact_iri(triple.predicate.as_str()),
            compact_iri(expected),
        ));
    }
    problems
}

/// The XML Schema datatypes whose values are numbers.
const NUMERIC_TYPES: [&str; 13] = [
    "decimal",
    "integer",
    "double",
    "float",
    "int",
    "long",
    "short",
    "nonNegativeInteger",
    "positiveInteger",
    "nonPositiveInteger",
    "negativeInteger",
    "unsignedInt",
    "unsignedLong",
];

/// A term as a user wrote it: a literal's value, an IRI prefixed.
fn show_value(term: &Term) -> String {
    match term {
        Term::Literal(literal) => literal.value().to_owned(),
        Term::NamedNode(node) => compact_iri(node.as_str()),
        Term::BlankNode(node) => format!("_:{}", node.as_str()),
    }
}

/// An IRI's namespace (up to its last `#` or `/`) and local name.
fn split_iri(iri: &str) -> (&str, &str) {
    match iri.rfind(['#', '/']) {
        Some(i) => (&iri[..=i], &iri[i + 1..]),
        None => ("", iri),
    }
}

/// `FILE:LINE: ` of the first line of a loaded document that names `iri` (by its full IRI or
/// its local name after a prefix), or, given `then`, of the first line from there on that also
/// holds that text; empty when no line does (an embedded or generated document).
fn place(documents: &[Document], iri: &str, then: Option<&str>) -> String {
    let (_, local) = split_iri(iri);
    for document in documents {
        let text = String::from_utf8_lossy(&document.text);
        let lines: Vec<&str> = text.lines().collect();
        let Some(first) = lines.iter().position(|line| names(line, iri, local)) else {
            continue;
        };
        let line = match then {
            Some(value) => lines[first..]
                .iter()
                .position(|line| line.contains(value))
                .map_or(first, |offset| first + offset),
            None => first,
        };
        return format!("{}:{}: ", document.source_name, line + 1);
    }
    String::new()
}

/// True when `line` names the IRI: in full, or its local name after `:`, `#` or `/` and
/// followed by no character a name may hold.
pub(crate) fn names(line: &str, iri: &str, local: &str) -> bool {
    if line.contains(iri) {
        return true;
    }
    if local.is_empty() {
        return false;
    }
    let name_char = |c: char| c.is_alphanumeric() || matches!(c, '-' | '_' | '.');
    line.match_indices(local).any(|(at, _)| {
        let before = line[..at].chars().next_back();
        let after = line[at + local.len()..].chars().next();
        matches!(before, Some(':' | '#' | '/'))
            && !after.is_some_and(|c| name_char(c) && c != '.')
            && !(after == Some('.') && line[at + local.len() + 1..].starts_with(name_char))
    })
}

/// An ontology as horned-owl reads it from triples, and what it could not understand.
pub type HornedRead = (
    ConcreteRDFOntology<RcStr, Rc<AnnotatedComponent<RcStr>>>,
    IncompleteParse<RcStr>,
);

/// Read triples with horned-owl (as N-Triples, the way Protégé's OWL API would read them).
pub fn horned_read<'a>(
    triples: impl IntoIterator<Item = &'a Triple>,
) -> Result<HornedRead, String> {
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
    horned_owl::io::rdf::reader::read(&mut reader, config).map_err(|e| e.to_string())
}

/// Parse the closure with horned-owl: the number of components, and what it could not understand.
fn horned_parse(triples: &[&Triple]) -> Result<(usize, Vec<String>), String> {
    let (ontology, incomplete) = horned_read(triples.iter().copied())?;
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
