//! Grasp selection policies: given the object being grasped and what this visit has tried, pick
//! the next grasp. The ontology and voting policies ask the store with SPARQL from queries/; the
//! baselines do not read it.

pub mod baseline;
pub mod hybrid;
pub mod ontology;
pub mod thompson;
pub mod voting;

use crate::domain::{Force, Grasp, Region};
use crate::error::Error;
use crate::store::{KnowledgeStore, StoreError};
use oxigraph::model::{NamedNode, Term};
use oxigraph::sparql::QuerySolution;
use rand::rngs::StdRng;

/// The object as the policy perceives it.
#[derive(Debug, Clone)]
pub struct Perceived {
    /// Catalogue index of the object (baselines that know the world use it).
    pub index: usize,
    /// The object's shape value (g:cylinder).
    pub shape: NamedNode,
    /// The object's size value (g:small).
    pub size: NamedNode,
}

/// What a policy may look at when choosing.
pub struct Situation<'a> {
    /// The store holding the ontology and the learned knowledge.
    pub store: &'a KnowledgeStore,
    /// The object being grasped.
    pub object: &'a Perceived,
    /// Grasps already attempted (and failed) in this visit, in order.
    pub tried: &'a [Grasp],
}

/// A policy's choice and, for people, why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Choice {
    /// The grasp to attempt.
    pub grasp: Grasp,
    /// Which rule of the policy chose it.
    pub reason: String,
}

/// A grasp selection policy.
pub trait Policy: Send {
    /// The policy's name.
    fn name(&self) -> String;
    /// Pick the next grasp.
    fn choose(&mut self, situation: &Situation<'_>, rng: &mut StdRng) -> Result<Choice, Error>;
}

/// The region a grasping-ontology individual stands for.
pub fn region_of(term: &Term) -> Option<Region> {
    let Term::NamedNode(node) = term else {
        return None;
    };
    Region::ALL
        .into_iter()
        .find(|r| crate::ontology::vocab::region_individual(*r) == *node)
}

/// The force a grasping-ontology individual stands for.
pub fn force_of(term: &Term) -> Option<Force> {
    let Term::NamedNode(node) = term else {
        return None;
    };
    Force::ALL
        .into_iter()
        .find(|f| crate::ontology::vocab::force_individual(*f) == *node)
}

/// The rows of a per-grasp query (votes, Thompson evidence), one per grasp, in grasp order. `row`
/// reads a solution's other columns, given its grasp and a way to name the query in an error; an
/// error names the query and what is wrong, so an edited query that lost a grasp, repeated one or
/// lost a column says so.
pub(crate) fn rows_by_grasp<T>(
    source_name: &str,
    solutions: &[QuerySolution],
    mut row: impl FnMut(Grasp, &QuerySolution, &dyn Fn(String) -> StoreError) -> Result<T, StoreError>,
) -> Result<Vec<T>, StoreError> {
    let unexpected = |message: String| StoreError::UnexpectedResult {
        source_name: source_name.to_owned(),
        message,
    };
    let mut rows: Vec<Option<T>> = Grasp::ALL.iter().map(|_| None).collect();
    for solution in solutions {
        let (Some(region), Some(force)) = (
            solution.get("region").and_then(region_of),
            solution.get("force").and_then(force_of),
        ) else {
            return Err(unexpected(format!(
                "expected ?region and ?force to be region and force values, found {:?} and {:?}",
                solution.get("region").map(Term::to_string),
                solution.get("force").map(Term::to_string)
            )));
        };
        let grasp = Grasp::new(region, force);
        let value = row(grasp, solution, &unexpected)?;
        if rows[grasp.index()].replace(value).is_some() {
            return Err(unexpected(format!("grasp {grasp}: more than one row")));
        }
    }
    Grasp::ALL
        .iter()
        .zip(rows)
        .map(|(grasp, row)| row.ok_or_else(|| unexpected(format!("no row for grasp {grasp}"))))
        .collect()
}
