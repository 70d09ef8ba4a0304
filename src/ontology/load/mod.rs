//! Reading ontology files: Turtle, N-Triples, RDF/XML (Protégé's default), OWL functional syntax and
//! OWL/XML, told apart by content (`format`), parsed (`parse`), with `owl:imports` resolved to
//! local files only (`imports`), cycles among them refused (`cycles`) and parser errors placed
//! at a line and column (`position`).

mod cycles;
mod format;
mod imports;
mod parse;
mod position;

pub use cycles::check_import_cycles;
pub use format::{SourceFormat, detect_format};
pub use imports::{declares, load_with_imports, ontology_files_in, read_file};
pub use parse::parse_document;
pub use position::Position;

use oxigraph::model::Triple;
use position::at;
use std::path::PathBuf;

/// The grasping ontology shipped with afford, used when no ontology folder is given.
pub const EMBEDDED_GRASPING: &str = include_str!("../../../ontology/grasping.ttl");
/// The lab's object catalogue shipped with afford.
pub const EMBEDDED_OBJECTS: &str = include_str!("../../../ontology/objects.ttl");
/// The catalogue of novel objects from the YCB set shipped with afford.
pub const EMBEDDED_YCB: &str = include_str!("../../../ontology/ycb.ttl");
/// The hands shipped with afford.
pub const EMBEDDED_HANDS: &str = include_str!("../../../ontology/hands.ttl");

/// File endings read when a folder is given.
pub const ONTOLOGY_EXTENSIONS: [&str; 7] = ["ttl", "owl", "rdf", "nt", "ofn", "owx", "xml"];

/// Why an ontology could not be loaded. Every variant names the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LoadError {
    /// The file could not be read.
    #[error("{source_name}: cannot read: {error}")]
    Io {
        /// The file.
        source_name: String,
        /// The cause.
        error: std::io::Error,
    },
    /// The content is in no syntax afford reads.
    #[error(
        "{source_name}: unknown format: expected Turtle, N-Triples, RDF/XML, OWL functional syntax or OWL/XML"
    )]
    UnknownFormat {
        /// The file.
        source_name: String,
    },
    /// The content is not valid in its syntax.
    #[error("{source_name}{}: {format} syntax error: {message}", at(.position))]
    Syntax {
        /// The file.
        source_name: String,
        /// The syntax it was read as.
        format: &'static str,
        /// Where, when the parser says.
        position: Option<Position>,
        /// What was wrong.
        message: String,
    },
    /// An `owl:imports` names an ontology found in no local file.
    #[error(
        "{source_name}: owl:imports <{iri}> cannot be resolved locally: expected a file declaring that ontology beside it, in the files given, or in a catalog-v001.xml"
    )]
    UnresolvedImport {
        /// The importing file.
        source_name: String,
        /// The imported ontology.
        iri: String,
    },
    /// Several files beside the importing one declare the imported ontology.
    #[error(
        "{source_name}: owl:imports <{iri}> is declared by several files beside it: {}: expected one (give the one meant as an ontology file, or map it in a catalog-v001.xml)",
        .candidates.join(", ")
    )]
    AmbiguousImport {
        /// The importing file.
        source_name: String,
        /// The imported ontology.
        iri: String,
        /// The files declaring it.
        candidates: Vec<String>,
    },
    /// Ontologies import each other, or one imports itself.
    #[error("{source_name}: owl:imports cycle: {}", cycles::arrows(.cycle))]
    ImportCycle {
        /// The file stating the first import of the cycle.
        source_name: String,
        /// The ontology IRIs along the cycle, the first repeated at the end.
        cycle: Vec<String>,
    },
    /// A folder held no ontology file.
    #[error("{source_name}: no ontology file (expected .ttl, .owl, .rdf, .nt, .ofn or .owx)")]
    EmptyFolder {
        /// The folder.
        source_name: String,
    },
}

/// One parsed ontology document.
#[derive(Debug, Clone)]
pub struct Document {
    /// The file's path as given, or a name for an embedded document.
    pub source_name: String,
    /// The file, for documents read from disk.
    pub path: Option<PathBuf>,
    /// Its syntax.
    pub format: SourceFormat,
    /// The IRI of its `owl:Ontology`, if it declares one.
    pub ontology_iri: Option<String>,
    /// Its `owl:versionIRI`, if any.
    pub version_iri: Option<String>,
    /// Every ontology and version IRI it declares (a merged export declares several).
    pub declared: Vec<String>,
    /// The ontologies it imports.
    pub imports: Vec<String>,
    /// Its content as RDF.
    pub triples: Vec<Triple>,
    /// The raw text, kept so that `check` can give it to horned-owl.
    pub text: std::sync::Arc<[u8]>,
}

/// The embedded documents: the grasping ontology, the lab's objects, the YCB catalogue and the
/// hands.
pub fn embedded_documents() -> Vec<Document> {
    [
        ("embedded:ontology/grasping.ttl", EMBEDDED_GRASPING),
        ("embedded:ontology/objects.ttl", EMBEDDED_OBJECTS),
        ("embedded:ontology/ycb.ttl", EMBEDDED_YCB),
        ("embedded:ontology/hands.ttl", EMBEDDED_HANDS),
    ]
    .into_iter()
    .map(|(name, text)| {
        parse_document(name, None, text.as_bytes()).expect("the embedded ontology parses")
    })
    .collect()
}
