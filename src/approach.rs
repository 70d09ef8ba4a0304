//! The approaches an experiment can run, and building a policy (with its own store) for each.

use crate::domain::Grasp;
use crate::error::Error;
use crate::experiment::TrialRunner;
use crate::knowledge::KnowledgeWriter;
use crate::ontology::load::Document;
use crate::policy::Policy;
use crate::policy::baseline::{OraclePolicy, RandomPolicy};
use crate::policy::hybrid::HybridPolicy;
use crate::policy::ontology::OntologyPolicy;
use crate::policy::thompson::ThompsonPolicy;
use crate::policy::voting::{Terms, Ties, VotingPolicy};
use crate::rules::RuleSet;
use crate::store::queries::QuerySource;
use crate::store::{Graph, KnowledgeStore};

/// A grasp selection approach.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Approach {
    /// Approach II, the ontology (paper, Section III).
    Ontology,
    /// Approach I, the voting function (paper, Section II).
    Voting,
    /// Random without replacement.
    Random,
    /// Always a successful grasp.
    Oracle,
    /// Rules while evidence is thin, votes once it is not, with failure diagnosis (Section IV).
    Hybrid,
    /// Thompson sampling over Beta posteriors pooled across shape and size.
    Thompson,
}

impl Approach {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Approach::Ontology => "ontology",
            Approach::Voting => "voting",
            Approach::Random => "random",
            Approach::Oracle => "oracle",
            Approach::Hybrid => "hybrid",
            Approach::Thompson => "thompson",
        }
    }
}

/// Options that shape a policy.
#[derive(Debug, Clone)]
pub struct PolicyOptions {
    /// Ontology: read the paper literally (repeat failed grasps).
    pub literal: bool,
    /// Voting: which terms of Eq. 1 V multiplies.
    pub terms: Terms,
    /// Voting: how ties are broken.
    pub ties: Ties,
    /// Voting: exclude grasps already tried in the visit.
    pub no_repeat: bool,
    /// Hybrid: related attempts from which votes decide instead of rules.
    pub switch: usize,
    /// Hybrid: use the failure diagnosis.
    pub diagnosis: bool,
    /// The knowledge writer: a class per attempt (the paper's reading) rather than one per
    /// (object type, grasp, outcome) met; decisions are the same.
    pub class_per_attempt: bool,
}

impl Default for PolicyOptions {
    fn default() -> Self {
        PolicyOptions {
            literal: false,
            terms: Terms::EQ1,
            ties: Ties::Random,
            no_repeat: false,
            switch: crate::policy::hybrid::DEFAULT_SWITCH,
            diagnosis: true,
            class_per_attempt: false,
        }
    }
}

/// Everything needed to build runners, shared by the worker threads.
pub struct RunnerFactory<'a> {
    /// The ontology documents each worker's store loads.
    pub documents: &'a [Document],
    /// The SPARQL files.
    pub queries: &'a QuerySource,
    /// For each visited object, the grasps the oracle takes.
    pub oracle: &'a [Vec<Grasp>],
    /// The approach.
    pub approach: Approach,
    /// Its options.
    pub options: PolicyOptions,
}

impl RunnerFactory<'_> {
    /// A policy for this approach.
    pub fn policy(&self) -> Result<Box<dyn Policy>, Error> {
        Ok(match self.approach {
            Approach::Ontology => {
                Box::new(OntologyPolicy::new(self.queries, self.options.literal)?)
            }
            Approach::Voting => Box::new(VotingPolicy::new(
                self.queries,
                self.options.terms,
                self.options.ties,
                self.options.no_repeat,
            )?),
            Approach::Random => Box::new(RandomPolicy),
            Approach::Hybrid => Box::new(HybridPolicy::new(
                self.queries,
                self.options.switch,
                self.options.diagnosis,
            )?),
            Approach::Oracle => Box::new(OraclePolicy {
                successes: self.oracle.to_vec(),
            }),
            Approach::Thompson => Box::new(ThompsonPolicy::new(self.queries)?),
        })
    }

    /// A runner with its own store holding the ontology.
    pub fn runner(&self) -> Result<TrialRunner<'static>, Error> {
        // The template: the ontology and what it entails, computed once per worker; each trial
        // starts from a copy of it (a fresh store: oxigraph's in-memory store keeps every quad
        // it ever held in its lists, which would slow a long run's lookups).
        let template = KnowledgeStore::new();
        template.load_documents(self.documents, Graph::Ontology)?;
        crate::rules::entail(&template, self.queries, &[Graph::Ontology])?;
        let quads: Vec<oxigraph::model::Quad> = template
            .oxigraph()
            .iter()
            .collect::<Result<_, _>>()
            .map_err(crate::store::StoreError::from)?;
        let fresh = move || -> Result<KnowledgeStore, Error> {
            let store = KnowledgeStore::new();
            store.insert_quads(&quads)?;
            Ok(store)
        };
        let rules = RuleSet::load(self.queries)?;
        Ok(TrialRunner {
            store: fresh()?,
            writer: KnowledgeWriter::new(rules).class_per_attempt(self.options.class_per_attempt),
            policy: self.policy()?,
            fresh_store: Some(Box::new(fresh)),
            timings: Default::default(),
        })
    }
}
