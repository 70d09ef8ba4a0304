//! Grasp selection policies: given the object being grasped and what this visit has tried, pick
//! the next grasp. The ontology, voting, hybrid and Thompson policies ask the store with SPARQL
//! from queries/; the baselines do not read it.
//!
//! Each learning policy is in three parts: its evidence (the rows its query returns, read once
//! through [`evidence`] and decoded into a typed value), its decision (a pure function of the
//! evidence, the grasps tried in the visit and the RNG) and its explanation (the evidence and the
//! decision together, what `explain` returns). `choose` is the explanation's choice, so the two
//! cannot disagree.

pub mod baseline;
pub mod evidence;
pub mod hybrid;
pub mod ontology;
pub mod thompson;
pub mod voting;

#[cfg(test)]
mod explain_tests;
#[cfg(test)]
pub(crate) mod test_kb;

pub use evidence::{force_of, region_of};

use crate::domain::Grasp;
use crate::store::KnowledgeStore;
use oxigraph::model::NamedNode;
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

impl PolicyError {
    /// True when the user's input is at fault: a query file of theirs that cannot be read.
    pub fn is_bad_input(&self) -> bool {
        match self {
            PolicyError::Store(error) => error.is_bad_input(),
            PolicyError::NoFiniteVote { .. } | PolicyError::NothingToChoose { .. } => false,
        }
    }
}

/// A policy's explanation of one decision: the evidence it read and the decision over it, in
/// the policy's own terms (what `afford explain` renders), or the bare choice of a baseline.
#[derive(Debug, Clone)]
pub enum Explained {
    /// Approach II's sets and cascade.
    Ontology(ontology::Explanation),
    /// Approach I's vote table and decision.
    Voting(voting::Explanation),
    /// The hybrid's evidence, diagnosis and branch.
    Hybrid(hybrid::Explanation),
    /// Thompson sampling's posteriors and draws.
    Thompson(thompson::Explanation),
    /// A baseline's choice, which reads no evidence.
    Baseline(Choice),
}

impl Explained {
    /// The choice the explanation ends in.
    pub fn choice(&self) -> Choice {
        match self {
            Explained::Ontology(e) => e.choice(),
            Explained::Voting(e) => e.choice(),
            Explained::Hybrid(e) => e.choice(),
            Explained::Thompson(e) => e.choice(),
            Explained::Baseline(choice) => choice.clone(),
        }
    }
}

/// A grasp selection policy.
pub trait Policy: Send {
    /// The policy's name.
    fn name(&self) -> String;
    /// The evidence for the situation's object and the decision over it.
    fn explain(
        &self,
        situation: &Situation<'_>,
        rng: &mut StdRng,
    ) -> Result<Explained, PolicyError>;
    /// Pick the next grasp: the choice of the policy's own explanation, so `afford explain`
    /// cannot disagree with an experiment.
    fn choose(
        &mut self,
        situation: &Situation<'_>,
        rng: &mut StdRng,
    ) -> Result<Choice, PolicyError> {
        Ok(self.explain(situation, rng)?.choice())
    }
}

/// A failure of a policy's decision: its query (whose fault the store's error tells) or the
/// decision itself (an engine failure, not bad input: exit status 1).
#[derive(Debug, thiserror::Error)]
pub enum PolicyError {
    /// The policy's query could not be read or answered.
    #[error(transparent)]
    Store(#[from] crate::store::StoreError),
    /// Every vote is NaN or infinite, so no grasp has the largest V.
    #[error("{policy}: no grasp has a finite vote")]
    NoFiniteVote {
        /// The policy, as it names itself.
        policy: String,
    },
    /// The evidence held no grasp at all.
    #[error("{policy}: no grasp to choose from")]
    NothingToChoose {
        /// The policy, as it names itself.
        policy: String,
    },
}
