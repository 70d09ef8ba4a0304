//! Opening the engine: the ontology files (or the embedded copy), the SPARQL files, any data files,
//! loaded into one store with the catalogue read from it.

use crate::catalogue::Catalogue;
use crate::catalogues::{self, CatalogueChoice, DEFAULT_CATALOGUE, Memberships};
use crate::error::Error;
use crate::hands::Hands;
use crate::ontology::check::{self, CheckReport, Readings};
use crate::ontology::load::{self, Document, LoadError};
use crate::store::queries::QuerySource;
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
}

/// The ontology documents for these options.
pub fn ontology_documents(paths: &[PathBuf]) -> Result<Vec<Document>, LoadError> {
    if paths.is_empty() {
        let default = Path::new("ontology");
        if default.is_dir() {
            return load::load_with_imports(&[default.to_path_buf()]);
        }
        return Ok(load::embedded_documents());
    }
    load::load_with_imports(paths)
}

/// The ontology documents for these options, with catalogue files loaded beside them; a file
/// already among them (ontology/ycb.ttl with the default folder) is read once.
fn documents_with(paths: &[PathBuf], files: &[PathBuf]) -> Result<Vec<Document>, LoadError> {
    if files.is_empty() {
        return ontology_documents(paths);
    }
    let default = Path::new("ontology");
    if !paths.is_empty() || default.is_dir() {
        let mut all: Vec<PathBuf> = if paths.is_empty() {
            vec![default.to_path_buf()]
        } else {
            paths.to_vec()
        };
        all.extend(files.iter().cloned());
        return load::load_with_imports(&all);
    }
    // Outside the project: the embedded ontology, and each file's imports must be among it.
    let mut documents = load::embedded_documents();
    for path in files {
        let document = load::read_file(path)?;
        resolve_locally(&document, documents.iter())?;
        documents.push(document);
    }
    let all: Vec<&Document> = documents.iter().collect();
    load::check_import_cycles(&all)?;
    Ok(documents)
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
        CatalogueChoice::File(path) => catalogues::objects_of_file(objects, documents, path),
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
        let documents = documents_with(&options.ontology, &files)?;
        let mut data = Vec::new();
        for path in &options.data {
            let document = load::read_file(path)?;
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
        store.load_documents(&data, Graph::Learned)?;
        let queries = match &options.queries {
            Some(folder) => QuerySource::from_folder(folder),
            None if Path::new("queries").is_dir() && options.ontology.is_empty() => {
                QuerySource::from_folder("queries")
            }
            None => QuerySource::embedded(),
        };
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
        Ok(Session {
            documents,
            data,
            store,
            queries,
            catalogue,
            visits,
            objects,
            memberships,
            hands,
        })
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
