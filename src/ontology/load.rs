//! Reading ontology files: Turtle, N-Triples, RDF/XML (Protégé's default), OWL functional syntax and
//! OWL/XML, told apart by content, with `owl:imports` resolved to local files only.

use super::vocab::{OWL, RDF};
use horned_owl::error::{HornedError, Location};
use horned_owl::io::ResourceType;
use horned_owl::model::{AnnotatedComponent, Build, RcStr};
use horned_owl::ontology::component_mapped::ComponentMappedOntology;
use horned_owl::ontology::set::SetOntology;
use oxigraph::io::{RdfFormat, RdfParser};
use oxigraph::model::{NamedOrBlankNode, Term, Triple};
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt;
use std::path::{Path, PathBuf};
use std::rc::Rc;

/// The grasping ontology shipped with afford, used when no ontology folder is given.
pub const EMBEDDED_GRASPING: &str = include_str!("../../ontology/grasping.ttl");
/// The lab's object catalogue shipped with afford.
pub const EMBEDDED_OBJECTS: &str = include_str!("../../ontology/objects.ttl");
/// The catalogue of novel objects from the YCB set shipped with afford.
pub const EMBEDDED_YCB: &str = include_str!("../../ontology/ycb.ttl");
/// The hands shipped with afford.
pub const EMBEDDED_HANDS: &str = include_str!("../../ontology/hands.ttl");

/// File endings read when a folder is given.
pub const ONTOLOGY_EXTENSIONS: [&str; 7] = ["ttl", "owl", "rdf", "nt", "ofn", "owx", "xml"];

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

/// A place in a file, 1-based.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Position {
    /// Line, from 1.
    pub line: u64,
    /// Column, from 1.
    pub column: u64,
}

impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

fn at(position: &Option<Position>) -> String {
    position.map(|p| format!(":{p}")).unwrap_or_default()
}

fn arrows(cycle: &[String]) -> String {
    cycle
        .iter()
        .map(|iri| format!("<{iri}>"))
        .collect::<Vec<_>>()
        .join(" -> ")
}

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
        "{source_name}: owl:imports <{iri}> is declared by several files beside it: {}: expected one (give the one meant with --ontology, or map it in a catalog-v001.xml)",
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
    #[error("{source_name}: owl:imports cycle: {}", arrows(.cycle))]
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

/// The line and column of a byte offset (columns count characters).
fn position_at(bytes: &[u8], offset: u64) -> Position {
    let offset = usize::try_from(offset)
        .unwrap_or(usize::MAX)
        .min(bytes.len());
    let before = &bytes[..offset];
    let line_start = before
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |newline| newline + 1);
    Position {
        line: before.iter().filter(|&&b| b == b'\n').count() as u64 + 1,
        column: String::from_utf8_lossy(&before[line_start..])
            .chars()
            .count() as u64
            + 1,
    }
}

/// Longest parser message kept: some quote the offending text, which can be a whole file.
const MESSAGE_LIMIT: usize = 300;

/// A parser's message as one line: pest draws the line and a caret under it (its summary, after
/// `= `, is kept), RDF/XML quotes text with its newlines, and control characters from the input
/// must not reach a terminal.
fn one_line(message: &str) -> String {
    let summary = message
        .lines()
        .rev()
        .find_map(|line| line.trim().strip_prefix("= "))
        .filter(|_| message.contains('\n'))
        .unwrap_or(message);
    let mut text = String::new();
    for word in summary.split_whitespace() {
        if !text.is_empty() {
            text.push(' ');
        }
        for c in word.chars() {
            if c.is_control() {
                text.extend(c.escape_default());
            } else {
                text.push(c);
            }
        }
    }
    if let Some((cut, _)) = text.char_indices().nth(MESSAGE_LIMIT) {
        text.truncate(cut);
        text.push_str("...");
    }
    text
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

/// Refuse an `owl:imports` cycle among documents loaded together (an ontology and its data, say).
pub fn check_import_cycles(documents: &[&Document]) -> Result<(), LoadError> {
    find_import_cycle(documents, &HashMap::new())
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

/// The first `owl:imports` cycle among the ontologies the documents declare, as an error.
///
/// The graph's nodes are ontology IRIs (a version IRI stands for its ontology), so a merged export
/// declaring an ontology and what it imports is no cycle, while an ontology importing itself is.
fn find_import_cycle(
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
mod tests {
    use super::*;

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

    /// Write small ontologies `name` importing `imports` into a folder.
    fn ontologies(folder: &Path, files: &[(&str, &[&str])]) {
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

    #[test]
    fn parser_messages_become_one_line_without_control_characters() {
        let text = b"<?xml version=\"1.0\"?>
<rdf:RDF xmlns:rdf=\"http://www.w3.org/1999/02/22-rdf-syntax-ns#\">
some
text\x1b[31m
</rdf:RDF>";
        let message = parse_document("t.rdf", None, text).unwrap_err().to_string();
        assert!(!message.contains(['\n', '\x1b']), "{message:?}");
        assert!(message.contains("some text\\u{1b}[31m"), "{message:?}");
        assert_eq!(one_line(&"x".repeat(1000)).len(), MESSAGE_LIMIT + 3);
    }
}
