//! The oxigraph store and its three named graphs (ontology, learned, inferred), with loading that is
//! all-or-nothing and SPARQL run over the union of the graphs.
//!
//! The entry point is [`KnowledgeStore`]; SPARQL texts come from [`queries`].

pub mod clock;
pub mod delta;
pub mod export;
pub mod queries;
pub mod remote;
pub mod results;
mod syntax;

mod error;
pub use error::StoreError;
#[cfg(test)]
mod transaction_tests;

use crate::ontology::load::Document;
use crate::ontology::vocab::{
    self, COUNTS_GRAPH, ENTAILED_GRAPH, INFERRED_GRAPH, LEARNED_GRAPH, ONTOLOGY_GRAPH,
};
use oxigraph::io::{RdfFormat, RdfSerializer};
use oxigraph::model::{GraphName, GraphNameRef, NamedNode, Term, Triple};
use oxigraph::sparql::{
    PreparedSparqlQuery, PreparedSparqlUpdate, QueryResults, QuerySolution, SparqlEvaluator,
    Variable,
};
use oxigraph::store::Store;

/// Which of the store's graphs a triple lives in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Graph {
    /// The ontology and object catalogue as loaded.
    Ontology,
    /// What the knowledge-base writer inserted.
    Learned,
    /// What the rules materialised.
    Inferred,
    /// What the ontology entails, computed once at load by queries/entailment/ (class
    /// memberships through subclass chains, inverse properties both ways).
    Entailed,
    /// How many attempts each learned action stands for (`g:attemptCount`), kept by the rules:
    /// evidence, not OWL.
    Counts,
}

impl Graph {
    /// The graph's IRI.
    pub fn iri(self) -> &'static str {
        match self {
            Graph::Ontology => ONTOLOGY_GRAPH,
            Graph::Learned => LEARNED_GRAPH,
            Graph::Inferred => INFERRED_GRAPH,
            Graph::Entailed => ENTAILED_GRAPH,
            Graph::Counts => COUNTS_GRAPH,
        }
    }

    /// The graph's name as an oxigraph node.
    pub fn node(self) -> NamedNode {
        vocab::graph(self.iri())
    }
}

/// A SPARQL query parsed once, named for the file it came from.
#[derive(Clone)]
pub struct Query {
    /// The file (or name) it came from.
    pub source_name: String,
    /// The text, as a user reads it.
    pub text: String,
    prepared: PreparedSparqlQuery,
}

impl Query {
    /// Parse a query; with no FROM clause it reads the union of the store's graphs.
    pub fn parse(source_name: &str, text: &str) -> Result<Self, StoreError> {
        let mut prepared = SparqlEvaluator::new()
            .parse_query(text)
            .map_err(|e| StoreError::syntax(source_name, text, &e))?;
        if prepared.dataset().is_default_dataset() {
            prepared.dataset_mut().set_default_graph_as_union();
        }
        Ok(Query {
            source_name: source_name.to_owned(),
            text: text.to_owned(),
            prepared,
        })
    }
}

/// A SPARQL update parsed once, named for the file it came from.
#[derive(Clone)]
pub struct Update {
    /// The file (or name) it came from.
    pub source_name: String,
    /// The text, as a user reads it.
    pub text: String,
    prepared: PreparedSparqlUpdate,
}

impl Update {
    /// Parse an update; its WHERE clauses read the union of the store's graphs.
    pub fn parse(source_name: &str, text: &str) -> Result<Self, StoreError> {
        let mut prepared = SparqlEvaluator::new()
            .parse_update(text)
            .map_err(|e| StoreError::syntax(source_name, text, &e))?;
        for dataset in prepared.using_datasets_mut() {
            if dataset.is_default_dataset() {
                dataset.set_default_graph_as_union();
            }
        }
        Ok(Update {
            source_name: source_name.to_owned(),
            text: text.to_owned(),
            prepared,
        })
    }
}

/// The solutions of a SELECT, materialised.
#[derive(Debug, Default)]
pub struct Solutions {
    /// The projected variables, in order.
    pub variables: Vec<Variable>,
    /// One row per solution.
    pub rows: Vec<QuerySolution>,
}

/// What a query gave back.
pub enum Answer {
    /// SELECT.
    Solutions(Solutions),
    /// ASK.
    Boolean(bool),
    /// CONSTRUCT or DESCRIBE.
    Graph(Vec<Triple>),
}

/// The engine's RDF store: oxigraph in memory, optionally linked to a SPARQL server
/// ([`remote::publish::Remote`]) that receives each attempt and, in a fleet, answers the queries.
#[derive(Clone)]
pub struct KnowledgeStore {
    store: Store,
    remote: Option<std::sync::Arc<remote::publish::Remote>>,
}

impl std::fmt::Debug for KnowledgeStore {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("KnowledgeStore")
            .field("linked", &self.remote.is_some())
            .finish_non_exhaustive()
    }
}

impl Default for KnowledgeStore {
    fn default() -> Self {
        Self::new()
    }
}

impl KnowledgeStore {
    /// An empty in-memory store.
    pub fn new() -> Self {
        KnowledgeStore {
            store: Store::new().expect("an in-memory store always opens"),
            remote: None,
        }
    }

    /// This store linked to a server: its attempts are sent there ([`KnowledgeStore::publish`]),
    /// and its queries read there when the link says so. Rules and updates stay local.
    pub fn with_remote(mut self, remote: remote::publish::Remote) -> Self {
        self.remote = Some(std::sync::Arc::new(remote));
        self
    }

    /// The server this store is linked to, if any.
    pub fn remote(&self) -> Option<&remote::publish::Remote> {
        self.remote.as_deref()
    }

    /// The store now holds trial `trial` (its server graphs are that trial's); what it already
    /// learned (a loaded knowledge base) is the first thing to send.
    pub fn set_trial(&self, trial: u64) -> Result<(), StoreError> {
        match &self.remote {
            Some(remote) => remote.set_trial(trial, &self.store),
            None => Ok(()),
        }
    }

    /// What a write changed, to be sent by the next [`KnowledgeStore::publish`] (nothing
    /// without a link).
    pub fn note(&self, delta: delta::Delta) {
        if let Some(remote) = &self.remote {
            remote.note(delta);
        }
    }

    /// Send what was noted since the last call to the linked server, as one update (nothing
    /// without a link); the number of triples sent.
    pub fn publish(&self) -> Result<usize, StoreError> {
        match &self.remote {
            Some(remote) => remote.publish(),
            None => Ok(0),
        }
    }

    /// The oxigraph store underneath, for read-only use by the modules that need quads.
    pub fn oxigraph(&self) -> &Store {
        &self.store
    }

    /// Insert documents into a graph in one transaction: all of them or, on error, none.
    pub fn load_documents(&self, documents: &[Document], graph: Graph) -> Result<(), StoreError> {
        let graph_name = GraphName::NamedNode(graph.node());
        let mut transaction = self.store.start_transaction()?;
        for document in documents {
            for triple in &document.triples {
                transaction.insert(triple.as_ref().in_graph(graph_name.as_ref()));
            }
        }
        transaction.commit()?;
        Ok(())
    }

    /// Every document's triples, each into the graph `route` gives it, in one transaction.
    pub fn load_routed(
        &self,
        documents: &[Document],
        route: &dyn Fn(&oxigraph::model::Triple) -> Graph,
    ) -> Result<(), StoreError> {
        let mut transaction = self.store.start_transaction()?;
        for document in documents {
            for triple in &document.triples {
                transaction.insert(triple.as_ref().in_graph(route(triple).node().as_ref()));
            }
        }
        transaction.commit()?;
        Ok(())
    }

    /// The same quads in a new store, linked to the same server: oxigraph's in-memory store
    /// keeps every removed quad (and every version of a re-added one) in the lists its lookups
    /// walk, so a store whose counts were replaced many times is rebuilt from its live quads.
    /// The quads go in in their original order, so every query lists its rows as before.
    pub fn compacted(&self) -> Result<Self, StoreError> {
        let mut quads = self
            .store
            .iter()
            .collect::<Result<Vec<oxigraph::model::Quad>, _>>()?;
        // The store lists its newest quad first.
        quads.reverse();
        let compacted = KnowledgeStore {
            store: Store::new()?,
            remote: self.remote.clone(),
        };
        compacted.insert_quads(&quads)?;
        Ok(compacted)
    }

    /// Add quads (a template's, graphs and all) in one transaction.
    pub fn insert_quads(&self, quads: &[oxigraph::model::Quad]) -> Result<(), StoreError> {
        let mut transaction = self.store.start_transaction()?;
        for quad in quads {
            transaction.insert(quad.as_ref());
        }
        transaction.commit()?;
        Ok(())
    }

    /// Insert triples into a graph in one transaction.
    pub fn insert_triples(&self, triples: &[Triple], graph: Graph) -> Result<(), StoreError> {
        let graph_name = GraphName::NamedNode(graph.node());
        let mut transaction = self.store.start_transaction()?;
        for triple in triples {
            transaction.insert(triple.as_ref().in_graph(graph_name.as_ref()));
        }
        transaction.commit()?;
        Ok(())
    }

    /// Empty one graph.
    pub fn clear(&self, graph: Graph) -> Result<(), StoreError> {
        let node = graph.node();
        self.store
            .clear_graph(GraphNameRef::NamedNode(node.as_ref()))?;
        Ok(())
    }

    /// The number of triples in a graph.
    pub fn len(&self, graph: Graph) -> Result<usize, StoreError> {
        let node = graph.node();
        let mut count = 0;
        for quad in self.store.quads_for_pattern(
            None,
            None,
            None,
            Some(GraphNameRef::NamedNode(node.as_ref())),
        ) {
            quad?;
            count += 1;
        }
        Ok(count)
    }

    /// The triples of the given graphs, in the store's order.
    pub fn triples(&self, graphs: &[Graph]) -> Result<Vec<Triple>, StoreError> {
        let mut triples = Vec::new();
        for graph in graphs {
            let node = graph.node();
            for quad in self.store.quads_for_pattern(
                None,
                None,
                None,
                Some(GraphNameRef::NamedNode(node.as_ref())),
            ) {
                triples.push(Triple::from(quad?));
            }
        }
        Ok(triples)
    }

    /// Run a query with some variables bound to terms (bound through oxigraph, never pasted).
    pub fn run(&self, query: &Query, bindings: &[(&str, Term)]) -> Result<Answer, StoreError> {
        if let Some((remote, dataset)) = self.remote.as_ref().and_then(|r| Some((r, r.dataset()?)))
        {
            return remote.endpoint.query(query, bindings, &dataset);
        }
        let mut bound = query.prepared.clone().on_store(&self.store);
        for (name, term) in bindings {
            bound = bound.substitute_variable(Variable::new_unchecked(*name), term.clone());
        }
        let results = bound
            .execute()
            .map_err(|e| StoreError::evaluation(&query.source_name, e))?;
        match results {
            QueryResults::Solutions(solutions) => {
                let variables = solutions.variables().to_vec();
                let rows = solutions
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|e| StoreError::evaluation(&query.source_name, e))?;
                Ok(Answer::Solutions(Solutions { variables, rows }))
            }
            QueryResults::Boolean(value) => Ok(Answer::Boolean(value)),
            QueryResults::Graph(triples) => Ok(Answer::Graph(
                triples
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|e| StoreError::evaluation(&query.source_name, e))?,
            )),
        }
    }

    /// Run a SELECT with bindings and return its rows.
    pub fn select(
        &self,
        query: &Query,
        bindings: &[(&str, Term)],
    ) -> Result<Solutions, StoreError> {
        match self.run(query, bindings)? {
            Answer::Solutions(solutions) => Ok(solutions),
            _ => Err(StoreError::UnexpectedResult {
                source_name: query.source_name.clone(),
                message: "expected a SELECT query".to_owned(),
            }),
        }
    }

    /// Run an update in its own transaction: if it fails, the store is as it was.
    pub fn update(&self, update: &Update) -> Result<(), StoreError> {
        let mut transaction = self.store.start_transaction()?;
        update
            .prepared
            .clone()
            .on_transaction(&mut transaction)
            .execute()
            .map_err(|e| StoreError::evaluation(&update.source_name, e))?;
        transaction.commit()?;
        Ok(())
    }

    /// Apply updates in order inside one transaction; the number of triples the store gained.
    pub fn apply_updates(&self, updates: &[Update]) -> Result<usize, StoreError> {
        let before = self.store.len()?;
        let mut transaction = self.store.start_transaction()?;
        for update in updates {
            update
                .prepared
                .clone()
                .on_transaction(&mut transaction)
                .execute()
                .map_err(|e| StoreError::evaluation(&update.source_name, e))?;
        }
        transaction.commit()?;
        Ok(self.store.len()?.saturating_sub(before))
    }

    /// Serialise the given graphs merged into one graph, in Turtle or RDF/XML, with afford's
    /// prefixes. Triples are sorted so that the same knowledge gives the same bytes.
    /// The same store always gives the same bytes; a store merging several ontologies is written
    /// with one `owl:Ontology` header ([`export::one_ontology_header`]).
    pub fn serialize(&self, graphs: &[Graph], format: RdfFormat) -> Result<Vec<u8>, StoreError> {
        let mut triples = export::one_ontology_header(self.triples(graphs)?);
        sort_triples(&mut triples);
        serialize_triples(&triples, format)
    }
}

/// Sort triples into a stable, readable order (by subject, predicate, object text; blank nodes
/// last), their blank nodes first given canonical labels so that the order is the same whatever
/// labels parsing gave them.
pub fn sort_triples(triples: &mut [Triple]) {
    export::canonical_blank_nodes(triples);
    triples.sort_by_cached_key(|t| {
        (
            t.subject.is_blank_node(),
            t.subject.to_string(),
            t.predicate.to_string(),
            t.object.to_string(),
        )
    });
}

/// Serialise triples with afford's prefixes.
pub fn serialize_triples(triples: &[Triple], format: RdfFormat) -> Result<Vec<u8>, StoreError> {
    let io_error = |error| StoreError::Io {
        source_name: format.name().to_owned(),
        error,
    };
    let mut serializer = RdfSerializer::from_format(format);
    for (prefix, iri) in vocab::PREFIXES {
        serializer = serializer
            .with_prefix(prefix, iri)
            .expect("afford's prefixes are valid");
    }
    let mut writer = serializer.for_writer(Vec::new());
    for triple in triples {
        writer.serialize_triple(triple).map_err(io_error)?;
    }
    writer.finish().map_err(io_error)
}
