//! Parsing one document: RDF syntaxes through oxigraph, OWL functional syntax and OWL/XML through
//! horned-owl (converted to RDF/XML), and the header it declares (ontology, version, imports).

use super::format::{SourceFormat, detect_format};
use super::position::{Position, one_line, position_at};
use super::{Document, LoadError};
use crate::ontology::vocab::{OWL, RDF};
use horned_owl::error::{HornedError, Location};
use horned_owl::model::{AnnotatedComponent, Build, RcStr};
use horned_owl::ontology::component_mapped::ComponentMappedOntology;
use horned_owl::ontology::set::SetOntology;
use oxigraph::io::{RdfFormat, RdfParser};
use oxigraph::model::{NamedOrBlankNode, Term, Triple};
use std::collections::BTreeSet;
use std::path::Path;
use std::rc::Rc;

/// The base IRI relative IRIs of a file resolve against.
fn base_iri(path: Option<&Path>, source_name: &str) -> String {
    match path.and_then(|p| std::path::absolute(p).ok()) {
        Some(absolute) => format!("file://{}", absolute.display()).replace(' ', "%20"),
        None => format!("file:///{}", source_name.replace(' ', "%20")),
    }
}

/// Parse one document from its bytes.
pub fn parse_document(
    source_name: &str,
    path: Option<&Path>,
    bytes: &[u8],
) -> Result<Document, LoadError> {
    let format = detect_format(path, bytes).ok_or_else(|| LoadError::UnknownFormat {
        source_name: source_name.to_owned(),
    })?;
    let triples = match format.rdf_format() {
        Some(rdf_format) => parse_rdf(source_name, path, rdf_format, format, bytes)?,
        None => {
            let rdf_xml = owl_to_rdf_xml(source_name, format, bytes)?;
            parse_rdf(source_name, path, RdfFormat::RdfXml, format, &rdf_xml)?
        }
    };
    let (ontology_iri, version_iri, imports, declared) = header(&triples);
    Ok(Document {
        source_name: source_name.to_owned(),
        path: path.map(Path::to_path_buf),
        format,
        ontology_iri,
        version_iri,
        declared,
        imports,
        triples,
        text: std::sync::Arc::from(bytes),
    })
}

fn parse_rdf(
    source_name: &str,
    path: Option<&Path>,
    rdf_format: RdfFormat,
    format: SourceFormat,
    bytes: &[u8],
) -> Result<Vec<Triple>, LoadError> {
    let parser = RdfParser::from_format(rdf_format)
        .with_base_iri(base_iri(path, source_name))
        .map_err(|error| LoadError::Syntax {
            source_name: source_name.to_owned(),
            format: format.name(),
            position: None,
            message: one_line(&error.to_string()),
        })?
        .without_named_graphs();
    let mut triples = Vec::new();
    for quad in parser.for_slice(bytes) {
        match quad {
            Ok(quad) => triples.push(Triple::from(quad)),
            Err(error) => {
                let position = error.location().map(|range| Position {
                    line: range.start.line + 1,
                    column: range.start.column + 1,
                });
                return Err(LoadError::Syntax {
                    source_name: source_name.to_owned(),
                    format: format.name(),
                    position,
                    message: one_line(&error.to_string()),
                });
            }
        }
    }
    Ok(triples)
}

/// OWL functional syntax and OWL/XML go through horned-owl, which writes RDF/XML that oxigraph reads.
fn owl_to_rdf_xml(
    source_name: &str,
    format: SourceFormat,
    bytes: &[u8],
) -> Result<Vec<u8>, LoadError> {
    let syntax = |error: HornedError| {
        let (message, location) = match &error {
            HornedError::ParserError(inner, location) => (inner.to_string(), Some(location)),
            HornedError::ValidityError(message, location) => (message.clone(), Some(location)),
            other => (other.to_string(), None),
        };
        let offset = match location {
            Some(Location::BytePosition(at)) => Some(*at),
            Some(Location::ByteSpan(span)) => Some(span.start),
            _ => None,
        };
        LoadError::Syntax {
            source_name: source_name.to_owned(),
            format: format.name(),
            position: offset.map(|offset| position_at(bytes, offset)),
            message: one_line(&message),
        }
    };
    let build: Build<RcStr> = Build::new_rc();
    let config = horned_owl::io::ParserConfiguration::new(&build);
    let mut reader = std::io::BufReader::new(bytes);
    let ontology: SetOntology<RcStr> = match format {
        SourceFormat::OwlFunctional => {
            horned_owl::io::ofn::reader::read(&mut reader, config)
                .map_err(syntax)?
                .0
        }
        _ => {
            horned_owl::io::owx::reader::read(&mut reader, config)
                .map_err(syntax)?
                .0
        }
    };
    let mapped: ComponentMappedOntology<RcStr, Rc<AnnotatedComponent<RcStr>>> =
        ontology.into_iter().collect();
    let out = horned_owl::io::rdf::writer::write(Vec::new(), &mapped, None).map_err(|e| {
        LoadError::Syntax {
            source_name: source_name.to_owned(),
            format: format.name(),
            position: None,
            message: one_line(&format!("cannot convert to RDF: {e}")),
        }
    })?;
    Ok(out)
}

/// The ontology IRI, version IRI and imports declared in a document.
type Header = (Option<String>, Option<String>, Vec<String>, Vec<String>);

fn header(triples: &[Triple]) -> Header {
    let rdf_type = format!("{RDF}type");
    let owl_ontology = format!("{OWL}Ontology");
    let owl_imports = format!("{OWL}imports");
    let owl_version = format!("{OWL}versionIRI");
    let mut ontology_iri = None;
    let mut version_iri = None;
    let mut imports = BTreeSet::new();
    let mut declared = BTreeSet::new();
    for triple in triples {
        let NamedOrBlankNode::NamedNode(subject) = &triple.subject else {
            continue;
        };
        let Term::NamedNode(object) = &triple.object else {
            continue;
        };
        let predicate = triple.predicate.as_str();
        if predicate == rdf_type && object.as_str() == owl_ontology {
            declared.insert(subject.as_str().to_owned());
            ontology_iri.get_or_insert_with(|| subject.as_str().to_owned());
        } else if predicate == owl_imports {
            imports.insert(object.as_str().to_owned());
        } else if predicate == owl_version {
            declared.insert(object.as_str().to_owned());
            version_iri.get_or_insert_with(|| object.as_str().to_owned());
        }
    }
    // An import the document satisfies itself (a merged export) is no import.
    imports.retain(|iri| !declared.contains(iri));
    (
        ontology_iri,
        version_iri,
        imports.into_iter().collect(),
        declared.into_iter().collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ontology::load::{EMBEDDED_GRASPING, embedded_documents};

    #[test]
    fn embedded_ontology_parses_with_header() {
        let documents = embedded_documents();
        assert_eq!(
            documents[0].ontology_iri.as_deref(),
            Some("https://w3id.org/afford/grasping")
        );
        assert_eq!(
            documents[1].imports,
            vec!["https://w3id.org/afford/grasping".to_owned()]
        );
    }

    #[test]
    fn syntax_error_has_position() {
        let error =
            parse_document("bad.ttl", None, b"@prefix : <http://e.org/> .\n:a :b .\n").unwrap_err();
        let text = error.to_string();
        assert!(text.starts_with("bad.ttl:2:"), "{text}");
    }

    #[test]
    fn rdf_xml_as_protege_saves_gives_the_same_triples() {
        use oxigraph::io::RdfSerializer;
        let turtle = parse_document("grasping.ttl", None, EMBEDDED_GRASPING.as_bytes()).unwrap();
        let mut writer = RdfSerializer::from_format(RdfFormat::RdfXml).for_writer(Vec::new());
        for triple in &turtle.triples {
            writer.serialize_triple(triple).unwrap();
        }
        let rdf_xml = writer.finish().unwrap();
        let reread =
            parse_document("grasping.owl", Some(Path::new("grasping.owl")), &rdf_xml).unwrap();
        assert_eq!(reread.format, SourceFormat::RdfXml);
        assert_eq!(reread.triples.len(), turtle.triples.len());
        // Blank nodes are renamed by a round trip; every other triple is the same.
        let ground = |triples: &[Triple]| -> BTreeSet<String> {
            triples
                .iter()
                .filter(|t| !t.subject.is_blank_node() && !t.object.is_blank_node())
                .map(|t| t.to_string())
                .collect()
        };
        assert_eq!(ground(&reread.triples), ground(&turtle.triples));
        assert_eq!(reread.ontology_iri, turtle.ontology_iri);
    }

    #[test]
    fn owl_xml_converts_to_triples() {
        let text = br#"<?xml version="1.0"?>
<Ontology xmlns="http://www.w3.org/2002/07/owl#" ontologyIRI="http://e.org/o">
    <Declaration><Class IRI="http://e.org/o#A"/></Declaration>
    <Declaration><Class IRI="http://e.org/o#B"/></Declaration>
    <SubClassOf><Class IRI="http://e.org/o#A"/><Class IRI="http://e.org/o#B"/></SubClassOf>
</Ontology>"#;
        let document = parse_document("o.owx", None, text).unwrap();
        assert_eq!(document.format, SourceFormat::OwlXml);
        assert_eq!(document.ontology_iri.as_deref(), Some("http://e.org/o"));
        assert!(
            document
                .triples
                .iter()
                .any(|t| t.predicate.as_str().ends_with("subClassOf"))
        );
    }

    #[test]
    fn functional_syntax_converts_to_triples() {
        let text = b"Prefix(:=<http://e.org/o#>)\nOntology(<http://e.org/o>\nDeclaration(Class(:A))\nSubClassOf(:A :B)\n)";
        let document = parse_document("o.ofn", None, text).unwrap();
        assert_eq!(document.format, SourceFormat::OwlFunctional);
        assert_eq!(document.ontology_iri.as_deref(), Some("http://e.org/o"));
        assert!(
            document
                .triples
                .iter()
                .any(|t| t.predicate.as_str().ends_with("subClassOf"))
        );
    }
}
