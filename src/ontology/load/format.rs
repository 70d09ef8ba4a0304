//! Which syntax a document is in: told from its content, the file name only breaking a tie.

use horned_owl::io::ResourceType;
use oxigraph::io::RdfFormat;
use std::path::Path;

/// The syntax of an ontology document.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SourceFormat {
    /// Turtle.
    Turtle,
    /// N-Triples.
    NTriples,
    /// RDF/XML, as Protégé saves by default.
    RdfXml,
    /// OWL 2 functional-style syntax.
    OwlFunctional,
    /// OWL 2 XML serialisation.
    OwlXml,
}

impl SourceFormat {
    /// A short name for messages.
    pub fn name(self) -> &'static str {
        match self {
            SourceFormat::Turtle => "Turtle",
            SourceFormat::NTriples => "N-Triples",
            SourceFormat::RdfXml => "RDF/XML",
            SourceFormat::OwlFunctional => "OWL functional",
            SourceFormat::OwlXml => "OWL/XML",
        }
    }

    /// The RDF syntax oxigraph parses, for the RDF formats.
    pub fn rdf_format(self) -> Option<RdfFormat> {
        match self {
            SourceFormat::Turtle => Some(RdfFormat::Turtle),
            SourceFormat::NTriples => Some(RdfFormat::NTriples),
            SourceFormat::RdfXml => Some(RdfFormat::RdfXml),
            SourceFormat::OwlFunctional | SourceFormat::OwlXml => None,
        }
    }
}

/// Tell a document's syntax from its content; the file name only breaks a tie (N-Triples).
pub fn detect_format(path: Option<&Path>, bytes: &[u8]) -> Option<SourceFormat> {
    let extension = path
        .and_then(|p| p.extension())
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let detected = match horned_owl::io::detect_format(bytes) {
        Some((ResourceType::RDF, Some(RdfFormat::RdfXml))) => Some(SourceFormat::RdfXml),
        Some((ResourceType::RDF, Some(RdfFormat::NTriples))) => Some(SourceFormat::NTriples),
        Some((ResourceType::RDF, _)) => Some(SourceFormat::Turtle),
        Some((ResourceType::OFN, _)) => Some(SourceFormat::OwlFunctional),
        Some((ResourceType::OWX, _)) => Some(SourceFormat::OwlXml),
        _ => None,
    };
    match (detected, extension.as_deref()) {
        // N-Triples is a subset of Turtle: the extension says which the author meant.
        (Some(SourceFormat::Turtle), Some("nt")) => Some(SourceFormat::NTriples),
        (Some(format), _) => Some(format),
        // Content with no telltale start (a Turtle file of bare triples, say): trust the name.
        (None, Some("ttl")) => Some(SourceFormat::Turtle),
        (None, Some("nt")) => Some(SourceFormat::NTriples),
        (None, Some("rdf")) => Some(SourceFormat::RdfXml),
        (None, Some("ofn")) => Some(SourceFormat::OwlFunctional),
        (None, Some("owx")) => Some(SourceFormat::OwlXml),
        (None, _) => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ontology::load::EMBEDDED_GRASPING;

    #[test]
    fn formats_are_told_from_content() {
        assert_eq!(
            detect_format(None, EMBEDDED_GRASPING.as_bytes()),
            Some(SourceFormat::Turtle)
        );
        let rdf_xml = br#"<?xml version="1.0"?>
<rdf:RDF xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#"></rdf:RDF>"#;
        assert_eq!(
            detect_format(Some(Path::new("x.ttl")), rdf_xml),
            Some(SourceFormat::RdfXml)
        );
        assert_eq!(
            detect_format(
                None,
                b"Prefix(:=<http://e.org/#>)\nOntology(<http://e.org/o>)"
            ),
            Some(SourceFormat::OwlFunctional)
        );
        assert_eq!(detect_format(None, b"hello world"), None);
    }
}
