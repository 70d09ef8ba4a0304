//! Opening the engine: the ontology files (or the embedded copy), the SPARQL files, any data files,
//! loaded into one store with the catalogue read from it.

use crate::catalogue::Catalogue;
use crate::catalogues::{self, CatalogueChoice, DEFAULT_CATALOGUE, Memberships};
use crate::error::Error;
use crate::hands::Hands;
use crate::ontology::check::{self, CheckReport, Readings};
use crate::ontology::load::{self, Document, LoadError};
use crate::ontology::vocab::{GRASPING, GRASPING_ONTOLOGY, OWL, RDF};
use crate::store::queries::EMBEDDED;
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
}

/// The ontology documents for these options: `ontology/` when it exists, else the embedded
/// copy; files given replace it when they hold the grasping ontology (or import it from beside
/// them), and are added to it otherwise (a new object's or hand's file).
pub fn ontology_documents(paths: &[PathBuf]) -> Result<Vec<Document>, LoadError> {
    documents_with(paths, &[])
}

/// The default ontology (`ontology/` when it exists, else the embedded copy) with `files`
/// loaded beside it.
fn default_with(files: &[PathBuf]) -> Result<Vec<Document>, LoadError> {
    let default = Path::new("ontology");
    if default.is_dir() {
        let mut all = vec![default.to_path_buf()];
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

/// The ontology documents for these options, with catalogue files loaded beside them; a file
/// already among them (ontology/ycb.ttl with the default folder) is read once.
fn documents_with(paths: &[PathBuf], files: &[PathBuf]) -> Result<Vec<Document>, LoadError> {
    if paths.is_empty() {
        return default_with(files);
    }
    let mut all = paths.to_vec();
    all.extend(files.iter().cloned());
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
    match load::load_with_imports(&all) {
        Ok(documents) if holds_grasping(&documents) => Ok(documents),
        // Files without the grasping ontology mean nothing alone: they extend the default.
        Ok(_) => default_with(&all),
        Err(LoadError::UnresolvedImport { iri, .. })
            if load::embedded_documents()
                .iter()
                .any(|d| load::declares(d, &iri)) =>
        {
            default_with(&all)
        }
        Err(error) => Err(error),
    }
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

/// A folder of SPARQL given to override the embedded files that is not laid out as afford reads
/// it: what was found, and what was expected.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct QueriesFolderError(pub String);

/// A `--queries` folder must exist and be laid out like queries/: a misspelt folder, a subfolder
/// afford does not read (`rule/` for `rules/`) or a file of a fixed name afford never runs
/// would otherwise leave the embedded SPARQL running silently.
pub fn check_queries_folder(folder: &Path) -> Result<(), QueriesFolderError> {
    let shown = folder.display();
    if !folder.is_dir() {
        return Err(QueriesFolderError(format!(
            "{shown}: no such folder: expected a folder of SPARQL laid out like queries/ \
             (rules/, policy/, voting/, ...)"
        )));
    }
    let embedded: Vec<&str> = EMBEDDED.iter().map(|(path, _)| *path).collect();
    let mut known: Vec<&str> = embedded
        .iter()
        .filter_map(|path| path.split_once('/').map(|(dir, _)| dir))
        .collect();
    known.sort();
    known.dedup();
    // Folders whose files are found by listing them: a new file there is read too.
    let listed = ["rules", "entailment", "examples"];
    let entries = |dir: &Path| -> Result<Vec<(String, bool)>, QueriesFolderError> {
        let read = std::fs::read_dir(dir).map_err(|error| {
            QueriesFolderError(format!("{}: cannot read: {error}", dir.display()))
        })?;
        let mut names: Vec<(String, bool)> = read
            .flatten()
            .map(|e| {
                (
                    e.file_name().to_string_lossy().into_owned(),
                    e.path().is_dir(),
                )
            })
            .filter(|(name, _)| !name.starts_with('.'))
            .collect();
        names.sort();
        Ok(names)
    };
    let mut read_any = false;
    for (name, is_dir) in entries(folder)? {
        if !is_dir {
            read_any |= embedded.contains(&name.as_str());
            continue;
        }
        if !known.contains(&name.as_str()) {
            let hint = crate::domain::nearest(&name, &known)
                .map(|n| format!(" (did you mean {n}/?)"))
                .unwrap_or_default();
            return Err(QueriesFolderError(format!(
                "{}: a folder afford does not read: expected {}{hint}",
                folder.join(&name).display(),
                known
                    .iter()
                    .map(|k| format!("{k}/"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        for (file, _) in entries(&folder.join(&name))? {
            let path = format!("{name}/{file}");
            let sparql = file.ends_with(".rq") || file.ends_with(".ru");
            if embedded.contains(&path.as_str()) || (listed.contains(&name.as_str()) && sparql) {
                read_any = true;
            } else if sparql {
                let same_folder: Vec<&str> = embedded
                    .iter()
                    .filter(|p| p.starts_with(&format!("{name}/")))
                    .copied()
                    .collect();
                let hint = crate::domain::nearest(&path, &same_folder)
                    .map(|n| format!(" (did you mean {n}?)"))
                    .unwrap_or_default();
                return Err(QueriesFolderError(format!(
                    "{}: a file afford never runs: expected one of {}{hint}",
                    folder.join(&path).display(),
                    same_folder.join(", ")
                )));
            }
        }
    }
    if !read_any {
        return Err(QueriesFolderError(format!(
            "{shown}: no SPARQL file afford reads: expected files laid out like \
             queries/ (rules/10_object_type_index.ru, voting/votes.rq, ...)"
        )));
    }
    Ok(())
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
        if let Some(folder) = &options.queries {
            check_queries_folder(folder)?;
        }
        let mut documents = documents_with(&options.ontology, &files)?;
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
