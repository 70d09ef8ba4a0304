//! Opening the engine: the ontology files (or the embedded copy), the SPARQL files, any data files,
//! loaded into one store with the catalogue read from it.

use crate::catalogue::Catalogue;
use crate::catalogues::{self, CatalogueChoice, DEFAULT_CATALOGUE, Memberships};
use crate::error::Error;
use crate::hands::Hands;
use crate::ontology::check::{self, CheckReport, Readings};
use crate::ontology::load::{self, Document, LoadError};
use crate::ontology::vocab::{GRASPING, GRASPING_ONTOLOGY, OWL, RDF};
use crate::store::queries::{QueriesFolderError, QuerySource, check_queries_folder};
use crate::store::{Graph, KnowledgeStore};
use std::path::{Path, PathBuf};

/// Where the engine's inputs come from.
#[derive(Debug, Clone, Default)]
pub struct SessionOptions {
    /// Ontology files or folders; empty means `ontology/` when it exists, else the embedded copy.
    pub ontology: Vec<PathBuf>,
    /// A folder laid out like queries/ overriding the embedded SPARQL.
    pub queries: Option<PathBuf>,
    /// Knowledge-base files loaded into the learned graph.
    pub data: Vec<PathBuf>,
    /// The catalogues the command visits, one after the other (files among them are loaded beside
    /// the ontology); empty means the lab's.
    pub visit: Vec<CatalogueChoice>,
    /// Open without running `afford check`'s checks (for `check` itself, which reports them).
    pub unchecked: bool,
}

/// A loaded engine: documents, store and catalogue.
pub struct Session {
    /// The ontology documents (the import closure), in load order.
    pub documents: Vec<Document>,
    /// Knowledge-base documents given as data.
    pub data: Vec<Document>,
    /// The store, with the ontology graph and the learned graph filled.
    pub store: KnowledgeStore,
    /// The SPARQL files.
    pub queries: QuerySource,
    /// The objects the command visits: the chosen catalogues one after the other (by default
    /// the lab's, every object of no named catalogue).
    pub catalogue: Catalogue,
    /// Each chosen catalogue's name (or file) and the range of its objects in `catalogue`.
    pub visits: Vec<(String, std::ops::Range<usize>)>,
    /// Every object the ontology describes, whatever its catalogue.
    pub objects: Catalogue,
    /// The named catalogues and their objects.
    pub memberships: Memberships,
    /// The hands the ontology describes.
    pub hands: Hands,
    /// Where the ontology and the SPARQL came from.
    pub sources: Sources,
}

/// Where a session's ontology and SPARQL came from, for a run to say.
#[derive(Debug, Clone, Default)]
pub struct Sources {
    /// The ontology documents' names in load order (`embedded:ontology/objects.ttl` for a
    /// shipped one).
    pub ontology: Vec<String>,
    /// Shipped documents a user's file declaring the same ontology replaced: (the user's file,
    /// the shipped document's name).
    pub replaced: Vec<(String, String)>,
    /// The folder of SPARQL files read (none: the embedded queries alone).
    pub queries: Option<PathBuf>,
    /// A `./ontology/` folder not read, and why.
    pub skipped: Option<String>,
}

/// The project's own ontology folder, read when no ontology is given.
const PROJECT_ONTOLOGY: &str = "ontology";
/// The project's own queries folder, read with its ontology folder.
const PROJECT_QUERIES: &str = "queries";

/// Whether `./ontology/` is afford's: a folder whose files name the grasping ontology (declare
/// or import it). A folder of unrelated files (another project's) is not read: `Err` says why.
fn project_folder() -> Option<Result<PathBuf, String>> {
    let folder = Path::new(PROJECT_ONTOLOGY);
    if !folder.is_dir() {
        return None;
    }
    let files = load::ontology_files_in(folder).unwrap_or_default();
    let related = files.iter().any(|file| {
        std::fs::read(file).is_ok_and(|bytes| {
            bytes
                .windows(GRASPING_ONTOLOGY.len())
                .any(|w| w == GRASPING_ONTOLOGY.as_bytes())
        })
    });
    Some(if related {
        Ok(folder.to_path_buf())
    } else {
        Err(format!(
            "./{PROJECT_ONTOLOGY}/ not read: none of its {} ontology file(s) names {GRASPING_ONTOLOGY} \
             (give it with --ontology to load it beside afford's)",
            files.len()
        ))
    })
}

/// The SPARQL files a command runs, decided here alone: a folder given (checked to be laid out
/// as afford reads it), else `./queries/` beside a project's `./ontology/` when no ontology is
/// given, else the embedded ones.
pub fn query_source(
    queries: Option<&Path>,
    ontology: &[PathBuf],
) -> Result<QuerySource, QueriesFolderError> {
    Ok(match queries {
        Some(folder) => {
            check_queries_folder(folder)?;
            QuerySource::from_folder(folder)
        }
        None if ontology.is_empty()
            && Path::new(PROJECT_QUERIES).is_dir()
            && matches!(project_folder(), Some(Ok(_))) =>
        {
            QuerySource::from_folder(PROJECT_QUERIES)
        }
        None => QuerySource::embedded(),
    })
}

/// The ontology documents for these paths: as `Session::open` loads them with no catalogue
/// file (`./ontology/` or the embedded copy when none is given).
pub fn ontology_documents(paths: &[PathBuf]) -> Result<Vec<Document>, LoadError> {
    Ok(documents_with(paths, &[])?.0)
}

/// The embedded ontology with `paths` (files, or folders of them) loaded beside it: a file
/// declaring a shipped ontology's IRI replaces the shipped document; each file's imports must
/// be among the documents.
fn embedded_with(paths: &[PathBuf], sources: &mut Sources) -> Result<Vec<Document>, LoadError> {
    let mut given = Vec::new();
    for path in paths {
        if path.is_dir() {
            for file in load::ontology_files_in(path)? {
                given.push(load::read_file(&file)?);
            }
        } else {
            given.push(load::read_file(path)?);
        }
    }
    let mut documents = load::embedded_documents();
    documents.retain(|shipped| {
        let replacing = shipped.ontology_iri.as_deref().and_then(|iri| {
            given
                .iter()
                .find(|d| d.ontology_iri.as_deref() == Some(iri))
        });
        if let Some(user) = replacing {
            sources
                .replaced
                .push((user.source_name.clone(), shipped.source_name.clone()));
        }
        replacing.is_none()
    });
    documents.extend(given);
    for document in &documents {
        resolve_locally(document, documents.iter())?;
    }
    let all: Vec<&Document> = documents.iter().collect();
    load::check_import_cycles(&all)?;
    Ok(documents)
}

/// Files given by name (not through a folder) replace a document from a folder that declares
/// the same ontology: a copied, edited objects.ttl given beside `ontology/` stands for it.
fn replace_from_folders(
    mut documents: Vec<Document>,
    paths: &[PathBuf],
    sources: &mut Sources,
) -> Vec<Document> {
    let named = |d: &Document| {
        d.path
            .as_deref()
            .is_some_and(|p| paths.iter().any(|given| given == p && !given.is_dir()))
    };
    let replacing: Vec<(String, String)> = documents
        .iter()
        .filter(|d| named(d))
        .filter_map(|d| {
            d.ontology_iri
                .clone()
                .map(|iri| (iri, d.source_name.clone()))
        })
        .collect();
    documents.retain(|d| {
        if named(d) {
            return true;
        }
        let by = d
            .ontology_iri
            .as_deref()
            .and_then(|iri| replacing.iter().find(|(declared, _)| declared == iri));
        if let Some((_, user)) = by {
            sources.replaced.push((user.clone(), d.source_name.clone()));
        }
        by.is_none()
    });
    documents
}

/// The ontology documents for these options, with catalogue files loaded beside them; a file
/// already among them (ontology/ycb.ttl with the default folder) is read once. Given paths
/// replace the default when they hold the grasping ontology (or import it from beside them),
/// and are loaded beside it otherwise (a new object's or hand's file).
fn documents_with(
    paths: &[PathBuf],
    files: &[PathBuf],
) -> Result<(Vec<Document>, Sources), LoadError> {
    let mut sources = Sources::default();
    let mut all = paths.to_vec();
    if paths.is_empty() {
        match project_folder() {
            Some(Ok(folder)) => all.push(folder),
            Some(Err(reason)) => sources.skipped = Some(reason),
            None => {}
        }
    }
    all.extend(files.iter().cloned());
    if all.is_empty() {
        let documents = embedded_with(&[], &mut sources)?;
        return Ok((documents, sources));
    }
    // The grasping ontology itself, or a file holding its classes (a merged export).
    let object_type = format!("{GRASPING}ObjectType");
    let (rdf_type, owl_class) = (format!("{RDF}type"), format!("{OWL}Class"));
    let holds_grasping = |documents: &[Document]| {
        documents.iter().any(|d| {
            load::declares(d, GRASPING_ONTOLOGY)
                || d.triples.iter().any(|t| {
                    t.subject.to_string() == format!("<{object_type}>")
                        && t.predicate.as_str() == rdf_type
                        && t.object.to_string() == format!("<{owl_class}>")
                })
        })
    };
    let documents = match load::load_with_imports(&all) {
        Ok(documents) if holds_grasping(&documents) => {
            replace_from_folders(documents, &all, &mut sources)
        }
        // Files without the grasping ontology mean nothing alone: they extend the default.
        Ok(_) => embedded_with(&all, &mut sources)?,
        Err(LoadError::UnresolvedImport { iri, .. })
            if load::embedded_documents()
                .iter()
                .any(|d| load::declares(d, &iri)) =>
        {
            embedded_with(&all, &mut sources)?
        }
        Err(error) => return Err(error),
    };
    Ok((documents, sources))
}

/// The ontology files beside a knowledge-base file that declare what it imports and nothing
/// loaded declares (a new object's file kept beside the KB learned with it), with what they
/// import in turn; several files declaring one import is an error naming them.
fn imported_beside(document: &Document, loaded: &[&Document]) -> Result<Vec<Document>, LoadError> {
    let mut found: Vec<Document> = Vec::new();
    let mut wanted: Vec<String> = document.imports.clone();
    let Some(folder) = document.path.as_deref().and_then(Path::parent) else {
        return Ok(found);
    };
    let folder = if folder.as_os_str().is_empty() {
        Path::new(".")
    } else {
        folder
    };
    let mut siblings: Option<Vec<Document>> = None;
    while let Some(iri) = wanted.pop() {
        let declared = |d: &Document| load::declares(d, &iri);
        if loaded.iter().any(|d| declared(d)) || found.iter().any(declared) {
            continue;
        }
        let siblings = match &mut siblings {
            Some(siblings) => siblings,
            None => {
                let mut parsed = Vec::new();
                for file in load::ontology_files_in(folder)? {
                    if Some(file.as_path()) != document.path.as_deref()
                        && let Ok(sibling) = load::read_file(&file)
                    {
                        parsed.push(sibling);
                    }
                }
                siblings.insert(parsed)
            }
        };
        let candidates: Vec<&Document> = siblings.iter().filter(|d| declared(d)).collect();
        match candidates.as_slice() {
            [] => {}
            [one] => {
                wanted.extend(one.imports.iter().cloned());
                found.push((*one).clone());
            }
            several => {
                return Err(LoadError::AmbiguousImport {
                    source_name: document.source_name.clone(),
                    iri,
                    candidates: several.iter().map(|d| d.source_name.clone()).collect(),
                });
            }
        }
    }
    Ok(found)
}

/// Every import of `document` must be declared by one of `loaded`.
fn resolve_locally<'a>(
    document: &Document,
    loaded: impl Iterator<Item = &'a Document> + Clone,
) -> Result<(), LoadError> {
    for iri in &document.imports {
        if !loaded.clone().any(|d| load::declares(d, iri)) {
            return Err(LoadError::UnresolvedImport {
                source_name: document.source_name.clone(),
                iri: iri.clone(),
            });
        }
    }
    Ok(())
}

/// The objects of one chosen catalogue.
fn select(
    choice: &CatalogueChoice,
    objects: &Catalogue,
    memberships: &Memberships,
    documents: &[Document],
) -> Result<Catalogue, Error> {
    match choice {
        CatalogueChoice::Name(name) => Ok(memberships.select(objects, name)?),
        CatalogueChoice::File(path) => Ok(catalogues::objects_of_file(objects, documents, path)?),
    }
}

impl Session {
    /// Load everything; on any error nothing is kept.
    pub fn open(options: &SessionOptions) -> Result<Self, Error> {
        let files: Vec<PathBuf> = options
            .visit
            .iter()
            .filter_map(|choice| match choice {
                CatalogueChoice::File(path) => Some(path.clone()),
                CatalogueChoice::Name(_) => None,
            })
            .collect();
        let queries = query_source(options.queries.as_deref(), &options.ontology)?;
        let (mut documents, mut sources) = documents_with(&options.ontology, &files)?;
        let mut data: Vec<Document> = Vec::new();
        for path in &options.data {
            let document = load::read_file(path)?;
            let loaded: Vec<&Document> = documents.iter().chain(data.iter()).collect();
            let beside = imported_beside(&document, &loaded)?;
            documents.extend(beside);
            resolve_locally(&document, documents.iter().chain(data.iter()))?;
            data.push(document);
        }
        // A knowledge base importing itself (or another given one importing it back) is a cycle too.
        if !data.is_empty() {
            let all: Vec<&Document> = documents.iter().chain(data.iter()).collect();
            load::check_import_cycles(&all)?;
        }
        let store = KnowledgeStore::new();
        store.load_documents(&documents, Graph::Ontology)?;
        crate::knowledge::counts::load(&store, &data)?;
        sources.queries = queries.folder.clone();
        sources.ontology = documents.iter().map(|d| d.source_name.clone()).collect();
        crate::rules::entail(&store, &queries, &[Graph::Ontology, Graph::Learned])?;
        if !data.is_empty() {
            // Loaded knowledge is queried with what the rules infer from it (the affordance index).
            let mut rules = crate::rules::RuleSet::load(&queries)?;
            rules.saturate_graphs(&store, &[Graph::Learned])?;
        }
        let objects = Catalogue::read(&store, &queries)?;
        let memberships = Memberships::read(&store, &queries)?;
        let default = [CatalogueChoice::Name(DEFAULT_CATALOGUE.to_owned())];
        let choices = if options.visit.is_empty() {
            &default[..]
        } else {
            &options.visit[..]
        };
        let mut chosen = Vec::new();
        let mut visits = Vec::new();
        let mut start = 0;
        for choice in choices {
            let selected = select(choice, &objects, &memberships, &documents)?;
            let end = start + selected.objects.len();
            visits.push((choice.label(), start..end));
            start = end;
            chosen.push(selected);
        }
        let catalogue = catalogues::concatenate(&chosen);
        let hands = Hands::read(&store, &queries)?;
        let session = Session {
            documents,
            data,
            store,
            queries,
            catalogue,
            visits,
            objects,
            memberships,
            hands,
            sources,
        };
        if !options.unchecked {
            // The checks of `afford check`: a command never runs on an ontology it reports.
            session.check().into_result()?;
        }
        Ok(session)
    }

    /// `afford check`'s report on the ontology loaded: its own checks, with what the catalogue
    /// and the hands read from it.
    pub fn check(&self) -> CheckReport {
        let problems = self
            .objects
            .problems()
            .iter()
            .map(ToString::to_string)
            .chain(self.hands.problems().iter().map(ToString::to_string))
            .collect();
        let readings = Readings {
            objects: self.objects.objects.len(),
            hands: self.hands.entries.len(),
            problems,
        };
        check::check(&self.documents, &readings)
    }
}
