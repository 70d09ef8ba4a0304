//! Which objects a command visits. Every loaded object is in the store; the visited ones are a
//! catalogue: a named one (an ontology whose header says `g:catalogueName "ycb"`, holding the
//! objects that say `rdfs:isDefinedBy` it), the lab's (every object of no named catalogue, visited
//! by default), or the objects of one ontology file. Read with queries/catalogue/catalogues.rq.

use crate::catalogue::{Catalogue, CatalogueObject};
use crate::domain::UnknownName;
use crate::ontology::load::{Document, ONTOLOGY_EXTENSIONS};
use crate::store::queries::QuerySource;
use crate::store::{KnowledgeStore, StoreError};
use oxigraph::model::{NamedOrBlankNode, Term};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The catalogue of every object no named catalogue holds: the lab's, visited by default.
pub const DEFAULT_CATALOGUE: &str = "lab";

/// A catalogue to visit, as a user names it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CatalogueChoice {
    /// A named catalogue (`lab`, `ycb`).
    Name(String),
    /// The objects of an ontology file, loaded beside the ontology.
    File(PathBuf),
}

impl CatalogueChoice {
    /// A name, or a file when the text is an existing file, has a path separator or ends in an
    /// ontology file's extension (so a mistyped file is reported missing, not as a name).
    pub fn parse(text: &str) -> Self {
        let path = Path::new(text);
        let has_extension = path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| ONTOLOGY_EXTENSIONS.contains(&e.to_ascii_lowercase().as_str()));
        if path.is_file() || has_extension || text.contains(std::path::MAIN_SEPARATOR) {
            CatalogueChoice::File(path.to_path_buf())
        } else {
            CatalogueChoice::Name(text.to_owned())
        }
    }

    /// How reports name it: the catalogue's name, or the file as given.
    pub fn label(&self) -> String {
        match self {
            CatalogueChoice::Name(name) => name.clone(),
            CatalogueChoice::File(path) => path.display().to_string(),
        }
    }
}

/// The named catalogues and which objects each holds.
#[derive(Debug, Clone, Default)]
pub struct Memberships {
    /// Catalogue name → object IRIs (a named catalogue may hold none yet).
    named: BTreeMap<String, BTreeSet<String>>,
}

impl Memberships {
    /// Read the named catalogues from the store's ontology graph.
    pub fn read(store: &KnowledgeStore, queries: &QuerySource) -> Result<Self, StoreError> {
        let query = queries.query("catalogue/catalogues.rq")?;
        let mut named: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for row in store.select(&query, &[])?.rows {
            let Some(Term::Literal(name)) = row.get("catalogue") else {
                continue;
            };
            let objects = named.entry(name.value().to_owned()).or_default();
            if let Some(Term::NamedNode(object)) = row.get("object") {
                objects.insert(object.as_str().to_owned());
            }
        }
        Ok(Memberships { named })
    }

    /// Every catalogue name: the lab's first, then the named ones in order.
    pub fn names(&self) -> Vec<&str> {
        let mut names = vec![DEFAULT_CATALOGUE];
        names.extend(
            self.named
                .keys()
                .map(String::as_str)
                .filter(|n| *n != DEFAULT_CATALOGUE),
        );
        names
    }

    /// The names of the catalogues an object is in (the lab's when no named one holds it).
    pub fn of(&self, object: &CatalogueObject) -> Vec<&str> {
        let iri = object.iri.as_str();
        let named: Vec<&str> = self
            .named
            .iter()
            .filter(|(_, objects)| objects.contains(iri))
            .map(|(name, _)| name.as_str())
            .collect();
        if named.is_empty() {
            vec![DEFAULT_CATALOGUE]
        } else {
            named
        }
    }

    /// The objects of the catalogue `name`, in the order of `all`; an unknown name is refused
    /// with the known ones and the nearest.
    pub fn select(&self, all: &Catalogue, name: &str) -> Result<Catalogue, UnknownName> {
        if !self.names().contains(&name) {
            return Err(UnknownName::new("catalogue", name, self.names()));
        }
        Ok(Catalogue {
            objects: all
                .objects
                .iter()
                .filter(|o| self.of(o).contains(&name))
                .cloned()
                .collect(),
        })
    }
}

/// The objects described in one loaded document (those that are subjects of its triples), in
/// the order of `all`.
pub fn objects_of_document(all: &Catalogue, document: &Document) -> Catalogue {
    let subjects: BTreeSet<&str> = document
        .triples
        .iter()
        .filter_map(|t| match &t.subject {
            NamedOrBlankNode::NamedNode(node) => Some(node.as_str()),
            _ => None,
        })
        .collect();
    Catalogue {
        objects: all
            .objects
            .iter()
            .filter(|o| subjects.contains(o.iri.as_str()))
            .cloned()
            .collect(),
    }
}

/// Why a file given as a catalogue of objects cannot be visited.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VisitError {
    /// The file is not one of the ontology files loaded.
    #[error("{path}: not among the loaded ontology files")]
    NotLoaded {
        /// The file.
        path: String,
    },
    /// The file describes no object.
    #[error("{path}: no object: expected individuals of a subclass of g:ObjectType to visit")]
    NoObject {
        /// The file.
        path: String,
    },
}

/// The objects of the catalogue file `path` among the loaded documents (the file must be one of
/// them and describe at least one object).
pub fn objects_of_file(
    all: &Catalogue,
    documents: &[Document],
    path: &Path,
) -> Result<Catalogue, VisitError> {
    let key = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    let wanted = key(path);
    let document = documents
        .iter()
        .find(|d| d.path.as_deref().is_some_and(|p| key(p) == wanted))
        .ok_or_else(|| VisitError::NotLoaded {
            path: path.display().to_string(),
        })?;
    let objects = objects_of_document(all, document);
    if objects.objects.is_empty() {
        return Err(VisitError::NoObject {
            path: path.display().to_string(),
        });
    }
    Ok(objects)
}

/// Several catalogues one after the other (objects may repeat: each visit is its own position).
pub fn concatenate(catalogues: &[Catalogue]) -> Catalogue {
    Catalogue {
        objects: catalogues
            .iter()
            .flat_map(|c| c.objects.iter().cloned())
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::{Session, SessionOptions};

    fn shipped() -> Session {
        Session::open(&SessionOptions::default()).expect("the shipped ontology opens")
    }

    #[test]
    fn shipped_catalogues_are_the_lab_and_ycb() {
        let session = shipped();
        assert_eq!(session.memberships.names(), vec!["lab", "ycb"]);
        let lab = session.memberships.select(&session.objects, "lab").unwrap();
        assert_eq!(lab.objects.len(), 9);
        assert!(
            lab.objects
                .iter()
                .all(|o| o.iri.as_str().contains("/objects#"))
        );
        let ycb = session.memberships.select(&session.objects, "ycb").unwrap();
        assert!(ycb.objects.len() >= 10, "{}", ycb.objects.len());
        assert!(ycb.objects.iter().all(|o| o.iri.as_str().contains("/ycb#")));
        assert_eq!(session.catalogue.objects, lab.objects);
    }

    #[test]
    fn an_unknown_name_lists_the_known_ones_and_the_nearest() {
        let session = shipped();
        let error = session
            .memberships
            .select(&session.objects, "ycbb")
            .unwrap_err();
        assert_eq!(
            error.to_string(),
            "unknown catalogue 'ycbb': expected one of lab, ycb (did you mean 'ycb'?)"
        );
    }

    #[test]
    fn a_choice_is_a_file_when_it_looks_like_one() {
        assert_eq!(
            CatalogueChoice::parse("ycb"),
            CatalogueChoice::Name("ycb".to_owned())
        );
        assert_eq!(
            CatalogueChoice::parse("mine.ttl"),
            CatalogueChoice::File(PathBuf::from("mine.ttl"))
        );
        assert_eq!(
            CatalogueChoice::parse("ontology/ycb.ttl"),
            CatalogueChoice::File(PathBuf::from("ontology/ycb.ttl"))
        );
    }
}
