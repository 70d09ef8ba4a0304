//! Building a trial runner for an approach: a store of its own holding the ontology, the rules,
//! and the approach's policy. Each worker thread builds one.

use super::TrialRunner;
use crate::approach::{Approach, PolicyOptions};
use crate::domain::Grasp;
use crate::error::Error;
use crate::knowledge::KnowledgeWriter;
use crate::ontology::load::Document;
use crate::policy::{Policy, PolicyError};
use crate::rules::RuleSet;
use crate::store::queries::QuerySource;
use crate::store::{Graph, KnowledgeStore};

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
    pub fn policy(&self) -> Result<Box<dyn Policy>, PolicyError> {
        self.approach
            .policy(&self.options, self.queries, self.oracle)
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
