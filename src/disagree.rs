//! `afford disagree`: where what the knowledge base lets the ontology policy infer and the
//! evidence it holds disagree, each disagreement with the axioms a user changes in Protégé.
//!
//! Three kinds, read by two queries of `queries/disagree/`:
//! - **type**: the type affords a grasp that succeeded (the cascade's first rung would pick it
//!   for the type) and the same grasp also failed on the type; the axioms are
//!   `T SubClassOf affords some A` and `A SubClassOf leadsTo value success` of each success A.
//! - **shape** / **size**: a grasp that succeeded on types of the same shape (actionShape) or the
//!   same size (actionSize), what the policy generalises from, failed on this type; the axioms
//!   are the failing type's definition (which puts it among the types generalised from) and the
//!   successes generalised from.
//!
//! Each is graded as `verify` grades a claim, by the 95 % Wilson interval of the grasp's
//! successes in its attempts on the type: ERROR when the grasp fails there more often than not
//! (the upper bound below one half), WARN when the interval straddles one half, INFO when the
//! failures are a minority the interval sets aside.

use std::collections::BTreeMap;

use oxigraph::model::{NamedNode, NamedOrBlankNode, Term};
use oxigraph::sparql::QuerySolution;

use crate::domain::Grasp;
use crate::error::Error;
use crate::ontology::load::Document;
use crate::ontology::vocab::{GRASPING, OWL, RDFS, local_name};
use crate::policy::evidence::grasp_of;
use crate::store::queries::QuerySource;
use crate::store::{KnowledgeStore, StoreError};
use crate::verify::{Level, verdict_of, wilson_interval};

mod render;

/// The query of claims a type's own evidence contradicts.
pub const TYPE_CLAIMS_QUERY: &str = "disagree/type_claims_contradicted.rq";

/// The query of generalisations (same shape, same size) a type's evidence contradicts.
pub const GENERALISATIONS_QUERY: &str = "disagree/generalisations_contradicted.rq";

/// What kind of inferred claim the evidence contradicts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Kind {
    /// A known successful grasp of the type that also failed on it.
    Type,
    /// A grasp that succeeded on types of the same shape and failed on this size.
    Shape,
    /// A grasp that succeeded on types of the same size and failed on this shape.
    Size,
}

impl Kind {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Type => "type",
            Kind::Shape => "shape",
            Kind::Size => "size",
        }
    }

    /// What the claim is and what contradicts it.
    pub fn description(self) -> &'static str {
        match self {
            Kind::Type => "known successful grasp of the type, which also failed on it",
            Kind::Shape => {
                "actionShape: succeeded on a type of the same shape, failed on this size"
            }
            Kind::Size => "actionSize: succeeded on a type of the same size, failed on this shape",
        }
    }
}

/// Attempts of one grasp on one object type, and the successes among them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Counts {
    /// Attempts recorded.
    pub attempts: u64,
    /// Of them, successes.
    pub successes: u64,
}

impl Counts {
    /// The success rate's 95 % Wilson score interval.
    pub fn interval(self) -> (f64, f64) {
        wilson_interval(self.successes as usize, self.attempts as usize)
    }
}

/// An axiom of the knowledge base as Protégé shows it (Manchester syntax), and where it is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Axiom {
    /// The axiom in Manchester syntax, by local names.
    pub text: String,
    /// The class it is about (the axiom's left-hand side).
    pub subject: NamedNode,
    /// The file that holds it (as given), or the graph when no file loaded does.
    pub location: String,
}

/// A type the generalised grasp succeeded on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Source {
    /// The type.
    pub object_type: NamedNode,
    /// The grasp's attempts and successes on it.
    pub counts: Counts,
}

/// One inferred claim the evidence contradicts.
#[derive(Debug, Clone, PartialEq)]
pub struct Disagreement {
    /// Its kind.
    pub kind: Kind,
    /// The object type the claim is made for.
    pub object_type: NamedNode,
    /// The grasp claimed.
    pub grasp: Grasp,
    /// The grasp's attempts and successes on the type.
    pub counts: Counts,
    /// For a generalisation, the types it succeeded on (none for a type's own claim).
    pub sources: Vec<Source>,
    /// The axioms to change: the one to look at first, then the others involved.
    pub axioms: Vec<Axiom>,
}

impl Disagreement {
    /// "BoxSmall affords above/small".
    pub fn claim(&self) -> String {
        format!(
            "{} affords {}",
            local_name(self.object_type.as_str()),
            self.grasp
        )
    }

    /// The success rate's 95 % Wilson interval on the type.
    pub fn interval(&self) -> (f64, f64) {
        self.counts.interval()
    }

    /// Its level: how firmly the type's evidence contradicts the claim.
    pub fn level(&self) -> Level {
        verdict_of(self.interval()).level()
    }
}

/// Every disagreement of a knowledge base, worst first.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Report {
    /// The disagreements: worst level first, then by kind, type and grasp order.
    pub disagreements: Vec<Disagreement>,
}

impl Report {
    /// The worst level of any row (`None` for an empty report).
    pub fn worst(&self) -> Option<Level> {
        self.disagreements.iter().map(Disagreement::level).max()
    }

    /// Rows at each level: (ERROR, WARN, INFO).
    pub fn counts(&self) -> (usize, usize, usize) {
        let count = |level| {
            self.disagreements
                .iter()
                .filter(|d| d.level() == level)
                .count()
        };
        (count(Level::Error), count(Level::Warn), count(Level::Info))
    }
}

/// The disagreements of the knowledge in `store` (learned graph and the rules' inferences); each
/// axiom is looked up in `documents` (the files loaded) to say which one holds it.
pub fn disagreements(
    store: &KnowledgeStore,
    queries: &QuerySource,
    documents: &[&Document],
) -> Result<Report, Error> {
    let locator = Locator { documents };
    let mut found = type_claims(store, queries, &locator)?;
    found.extend(generalisations(store, queries, &locator)?);
    found.sort_by(|a, b| {
        (
            std::cmp::Reverse(a.level()),
            a.kind,
            a.object_type.as_str(),
            a.grasp,
        )
            .cmp(&(
                std::cmp::Reverse(b.level()),
                b.kind,
                b.object_type.as_str(),
                b.grasp,
            ))
    });
    Ok(Report {
        disagreements: found,
    })
}

/// A row of one of the queries while it is decoded, for errors that name the query.
struct Row<'a> {
    solution: &'a QuerySolution,
    source_name: &'a str,
}

impl Row<'_> {
    fn bad(&self, what: &str) -> Error {
        StoreError::UnexpectedResult {
            source_name: self.source_name.to_owned(),
            message: format!("expected {what} in every row"),
        }
        .into()
    }

    fn node(&self, name: &str) -> Result<NamedNode, Error> {
        match self.solution.get(name) {
            Some(Term::NamedNode(node)) => Ok(node.clone()),
            _ => Err(self.bad(&format!("an IRI for ?{name}"))),
        }
    }

    fn count(&self, name: &str) -> Result<u64, Error> {
        match self.solution.get(name) {
            Some(Term::Literal(literal)) => literal.value().parse::<u64>().ok(),
            _ => None,
        }
        .ok_or_else(|| self.bad(&format!("a count for ?{name}")))
    }

    fn counts(&self, attempts: &str, successes: &str) -> Result<Counts, Error> {
        Ok(Counts {
            attempts: self.count(attempts)?,
            successes: self.count(successes)?,
        })
    }

    fn grasp(&self) -> Result<Grasp, Error> {
        grasp_of(self.solution).ok_or_else(|| self.bad("one of the 16 grasps in ?region, ?force"))
    }

    fn text(&self, name: &str) -> Result<String, Error> {
        match self.solution.get(name) {
            Some(Term::Literal(literal)) => Ok(literal.value().to_owned()),
            _ => Err(self.bad(&format!("a string for ?{name}"))),
        }
    }
}

fn rows(
    store: &KnowledgeStore,
    queries: &QuerySource,
    path: &str,
    mut each: impl FnMut(Row) -> Result<(), Error>,
) -> Result<(), Error> {
    let query = queries.query(path)?;
    let solutions = store.select(&query, &[])?;
    for solution in &solutions.rows {
        each(Row {
            solution,
            source_name: &query.source_name,
        })?;
    }
    Ok(())
}

/// Kind "type": rows of `queries/disagree/type_claims_contradicted.rq`, one per success.
fn type_claims(
    store: &KnowledgeStore,
    queries: &QuerySource,
    locator: &Locator,
) -> Result<Vec<Disagreement>, Error> {
    let mut found: BTreeMap<(String, Grasp), Disagreement> = BTreeMap::new();
    rows(store, queries, TYPE_CLAIMS_QUERY, |row| {
        let (object_type, grasp) = (row.node("type")?, row.grasp()?);
        let held = row.node("held")?;
        let counts = row.counts("attempts", "successes")?;
        let entry = found
            .entry((object_type.as_str().to_owned(), grasp))
            .or_insert_with(|| Disagreement {
                kind: Kind::Type,
                object_type: object_type.clone(),
                grasp,
                counts,
                sources: Vec::new(),
                axioms: Vec::new(),
            });
        entry
            .axioms
            .extend(locator.success_axioms(&object_type, &held));
        Ok(())
    })?;
    Ok(found.into_values().collect())
}

/// Kinds "shape" and "size": rows of `queries/disagree/generalisations_contradicted.rq`, one
/// per failing type, grasp and success generalised from.
fn generalisations(
    store: &KnowledgeStore,
    queries: &QuerySource,
    locator: &Locator,
) -> Result<Vec<Disagreement>, Error> {
    let mut found: BTreeMap<(Kind, String, Grasp), Disagreement> = BTreeMap::new();
    rows(store, queries, GENERALISATIONS_QUERY, |row| {
        let kind = match row.text("via")?.as_str() {
            "same shape" => Kind::Shape,
            "same size" => Kind::Size,
            _ => return Err(row.bad("\"same shape\" or \"same size\" for ?via")),
        };
        let (object_type, grasp) = (row.node("type")?, row.grasp()?);
        let (shape, size) = (row.node("shape")?, row.node("size")?);
        let source = Source {
            object_type: row.node("succeededOn")?,
            counts: row.counts("sourceAttempts", "sourceSuccesses")?,
        };
        let held = row.node("held")?;
        let counts = row.counts("attempts", "successes")?;
        let entry = found
            .entry((kind, object_type.as_str().to_owned(), grasp))
            .or_insert_with(|| Disagreement {
                kind,
                object_type: object_type.clone(),
                grasp,
                counts,
                sources: Vec::new(),
                axioms: vec![locator.definition(&object_type, &shape, &size)],
            });
        if !entry.sources.contains(&source) {
            entry.sources.push(source.clone());
        }
        entry
            .axioms
            .extend(locator.success_axioms(&source.object_type, &held));
        Ok(())
    })?;
    Ok(found.into_values().collect())
}

/// Finds the file that holds an axiom among the documents loaded.
struct Locator<'a> {
    documents: &'a [&'a Document],
}

impl Locator<'_> {
    /// `T SubClassOf affords some A` and `A SubClassOf leadsTo value success`.
    fn success_axioms(&self, object_type: &NamedNode, held: &NamedNode) -> [Axiom; 2] {
        let g = |local: &str| NamedNode::new_unchecked(format!("{GRASPING}{local}"));
        let sub_class_of = NamedNode::new_unchecked(format!("{RDFS}subClassOf"));
        let some = NamedNode::new_unchecked(format!("{OWL}someValuesFrom"));
        let value = NamedNode::new_unchecked(format!("{OWL}hasValue"));
        let affords = Axiom {
            text: format!(
                "{} SubClassOf affords some {}",
                local_name(object_type.as_str()),
                local_name(held.as_str())
            ),
            subject: object_type.clone(),
            location: self.restriction(
                object_type,
                &sub_class_of,
                &g("affords"),
                &some,
                &held.clone().into(),
            ),
        };
        let leads_to = Axiom {
            text: format!(
                "{} SubClassOf leadsTo value success",
                local_name(held.as_str())
            ),
            subject: held.clone(),
            location: self.restriction(
                held,
                &sub_class_of,
                &g("leadsTo"),
                &value,
                &g("success").into(),
            ),
        };
        [affords, leads_to]
    }

    /// `T EquivalentTo ObjectType and (hasShape value s) and (hasSize value z)`, as the
    /// knowledge writer defines a learned type.
    fn definition(&self, object_type: &NamedNode, shape: &NamedNode, size: &NamedNode) -> Axiom {
        let equivalent = NamedNode::new_unchecked(format!("{OWL}equivalentClass"));
        let subject: NamedOrBlankNode = object_type.clone().into();
        let location = self
            .documents
            .iter()
            .find(|d| {
                d.triples
                    .iter()
                    .any(|t| t.subject == subject && t.predicate == equivalent)
            })
            .map(|d| d.source_name.clone());
        Axiom {
            text: format!(
                "{} EquivalentTo ObjectType and (hasShape value {}) and (hasSize value {})",
                local_name(object_type.as_str()),
                local_name(shape.as_str()),
                local_name(size.as_str())
            ),
            subject: object_type.clone(),
            location: location.unwrap_or_else(|| LEARNED_GRAPH.to_owned()),
        }
    }

    /// The first document with `subject via [ owl:onProperty property ; kind filler ]`.
    fn restriction(
        &self,
        subject: &NamedNode,
        via: &NamedNode,
        property: &NamedNode,
        kind: &NamedNode,
        filler: &Term,
    ) -> String {
        let on_property = NamedNode::new_unchecked(format!("{OWL}onProperty"));
        let subject: NamedOrBlankNode = subject.clone().into();
        let property: Term = property.clone().into();
        let holds = |document: &Document| {
            let triples = &document.triples;
            triples.iter().any(|t| {
                t.subject == subject
                    && t.predicate == *via
                    && triples.iter().any(|r| {
                        Term::from(r.subject.clone()) == t.object
                            && r.predicate == *kind
                            && r.object == *filler
                    })
                    && triples.iter().any(|r| {
                        Term::from(r.subject.clone()) == t.object
                            && r.predicate == on_property
                            && r.object == property
                    })
            })
        };
        self.documents
            .iter()
            .find(|d| holds(d))
            .map(|d| d.source_name.clone())
            .unwrap_or_else(|| LEARNED_GRAPH.to_owned())
    }
}

/// Where an axiom no file loaded holds is said to be.
pub const LEARNED_GRAPH: &str = "the learned graph";

#[cfg(test)]
mod tests;
