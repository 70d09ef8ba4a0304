//! A run's knowledge on a server: each trial's own named graphs, learned IRIs that carry the run
//! (and, in a fleet, the robot) so that nothing collides, and each attempt sent as one update.
//!
//! The rules run in the local in-memory store as they always do (so an experiment's results do
//! not depend on the server); after each attempt, what the attempt changed, as the writer and
//! the rules noted it ([`Delta`]: its axioms, the rules' conclusions, its count), is sent as ONE
//! request, which the server applies whole or not at all: `INSERT DATA` of the new quads and,
//! when the attempt replaced an action's count, `DELETE DATA` of the stale count before it.
//! Nothing else is ever deleted on the server, and the local graphs are never rescanned (only
//! once, at a trial's start, for what the store already holds).

use super::Endpoint;
use super::index::{self, GRAPH_BASE};
use super::skolem::skolemised;
use crate::ontology::vocab::{ENTAILED_GRAPH, LEARNED, ONTOLOGY_GRAPH};
use crate::store::delta::Delta;
use crate::store::{Graph, StoreError};
use oxigraph::model::{
    BlankNode, GraphName, GraphNameRef, NamedNode, NamedOrBlankNode, Quad, Term, Triple,
};
use oxigraph::store::Store;
use std::collections::HashSet;
use std::fmt::Write as _;
use std::sync::{Arc, Mutex};

/// A run's identifier: letters, digits, `-` and `_` only, as it goes into IRIs.
pub fn check_run_id(run: &str) -> Result<(), StoreError> {
    if run.is_empty()
        || run.len() > 64
        || !run
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
    {
        return Err(StoreError::BadRunId {
            run: run.to_owned(),
        });
    }
    Ok(())
}

/// The named graphs of one run on a server.
#[derive(Debug, Clone)]
pub struct RunGraphs {
    /// The run's identifier.
    pub run: String,
}

impl RunGraphs {
    /// Trial `trial`'s graph of learned knowledge (shared by a fleet's robots).
    pub fn learned(&self, trial: u64) -> NamedNode {
        NamedNode::new_unchecked(format!(
            "{GRAPH_BASE}run/{}/trial/{trial:05}/learned",
            self.run
        ))
    }

    /// Trial `trial`'s graph of what the rules inferred.
    pub fn inferred(&self, trial: u64) -> NamedNode {
        NamedNode::new_unchecked(format!(
            "{GRAPH_BASE}run/{}/trial/{trial:05}/inferred",
            self.run
        ))
    }

    /// What a policy reading the server reads in trial `trial`: the ontology, what it entails,
    /// and the trial's learned and inferred graphs.
    pub fn dataset(&self, trial: u64) -> Vec<NamedNode> {
        vec![
            NamedNode::new_unchecked(ONTOLOGY_GRAPH),
            NamedNode::new_unchecked(ENTAILED_GRAPH),
            self.learned(trial),
            self.inferred(trial),
        ]
    }

    /// The prefix a learned IRI gets on the server: `kb:<run>-t00003-` (and `r2-` in a fleet).
    pub fn prefix(&self, trial: u64, robot: Option<usize>) -> String {
        match robot {
            Some(robot) => format!("{}-t{trial:05}-r{robot}-", self.run),
            None => format!("{}-t{trial:05}-", self.run),
        }
    }
}

/// A local store's link to a server: where its attempts go and whether its queries read there.
pub struct Remote {
    /// The server.
    pub endpoint: Arc<Endpoint>,
    /// The run's graphs.
    pub graphs: RunGraphs,
    /// The robot, in a fleet (its IRIs carry it).
    pub robot: Option<usize>,
    /// Queries read the server (everyone's knowledge) rather than the local store.
    pub reads_server: bool,
    state: Mutex<State>,
}

#[derive(Default)]
struct State {
    trial: u64,
    /// What the store changed since the last update sent: the writes the rules noted.
    pending: Delta,
    /// The blank nodes sent: a server gives each update's blank nodes fresh names, so a later
    /// triple that named one of them would lose its link (refused rather than sent wrong).
    blanks: HashSet<BlankNode>,
}

impl Remote {
    /// A link for a fresh local store (nothing of it sent yet).
    pub fn new(
        endpoint: Arc<Endpoint>,
        graphs: RunGraphs,
        robot: Option<usize>,
        reads_server: bool,
    ) -> Self {
        Remote {
            endpoint,
            graphs,
            robot,
            reads_server,
            state: Mutex::new(State::default()),
        }
    }

    /// The trial `store` now holds: what its learned, inferred and counts graphs hold already
    /// (a loaded knowledge base; nothing, in a fresh trial) is read once, the first to send.
    pub fn set_trial(&self, trial: u64, store: &Store) -> Result<(), StoreError> {
        let mut held = Vec::new();
        for graph in [Graph::Learned, Graph::Inferred, Graph::Counts] {
            let node = graph.node();
            for quad in store.quads_for_pattern(
                None,
                None,
                None,
                Some(GraphNameRef::NamedNode(node.as_ref())),
            ) {
                held.push(quad?);
            }
        }
        let mut state = self.state.lock().expect("no thread panics holding it");
        state.trial = trial;
        state.pending = Delta {
            added: held,
            removed: Vec::new(),
        };
        state.blanks.clear();
        Ok(())
    }

    /// What a write changed in the local store, to go with the next update.
    pub fn note(&self, delta: Delta) {
        let mut state = self.state.lock().expect("no thread panics holding it");
        state.pending.then(delta);
    }

    /// The graphs the store's queries read on the server, when they read there.
    pub fn dataset(&self) -> Option<Vec<NamedNode>> {
        let state = self.state.lock().expect("no thread panics holding it");
        self.reads_server.then(|| self.graphs.dataset(state.trial))
    }

    /// Send what was noted since the last call (the attempt's own quads and conclusions, and
    /// the counts it replaced), as one update; the number of triples added. On an error the
    /// delta stays noted and nothing is counted as sent.
    pub fn publish(&self) -> Result<usize, StoreError> {
        let mut state = self.state.lock().expect("no thread panics holding it");
        if state.pending.is_empty() {
            return Ok(0);
        }
        let trial = state.trial;
        let prefix = self.graphs.prefix(trial, self.robot);
        let delta = &state.pending;
        if let Some(quad) = delta
            .added
            .iter()
            .find(|q| blank_nodes(q).any(|b| state.blanks.contains(b)))
        {
            return Err(StoreError::Remote {
                url: self.endpoint.update.clone(),
                message: format!(
                    "cannot send {quad}: it names a blank node sent by an earlier update, which \
                     the server renamed"
                ),
            });
        }
        let (learned, inferred) = (self.graphs.learned(trial), self.graphs.inferred(trial));
        // On the server a count sits in the learned graph, beside its action.
        let inferred_graph = GraphName::NamedNode(Graph::Inferred.node());
        let target = |quad: &Quad| {
            if quad.graph_name == inferred_graph {
                (Graph::Inferred, &inferred)
            } else {
                (Graph::Learned, &learned)
            }
        };
        let mut text = String::new();
        // A replaced count is replaced on the server in the same request: the stale quad
        // deleted, the new one inserted.
        if !delta.removed.is_empty() {
            text.push_str("DELETE DATA {\n");
            for graph in [Graph::Learned, Graph::Inferred] {
                let quads: Vec<&Quad> = delta
                    .removed
                    .iter()
                    .filter(|q| target(q).0 == graph)
                    .collect();
                if let Some(first) = quads.first() {
                    let _ = writeln!(text, "GRAPH {} {{", target(first).1);
                    for quad in quads {
                        let triple = renamed(&Triple::from(quad.clone()), &prefix);
                        let _ = writeln!(text, "{} .", skolemised(&triple));
                    }
                    text.push_str("}\n");
                }
            }
            text.push_str("} ;\n");
        }
        text.push_str("INSERT DATA {\n");
        for graph in [Graph::Learned, Graph::Inferred] {
            let triples: Vec<Triple> = delta
                .added
                .iter()
                .filter(|q| target(q).0 == graph)
                .map(|q| renamed(&Triple::from(q.clone()), &prefix))
                .collect();
            if triples.is_empty() {
                continue;
            }
            let graph_iri = if graph == Graph::Inferred {
                &inferred
            } else {
                &learned
            };
            let _ = writeln!(text, "GRAPH {graph_iri} {{");
            for triple in &triples {
                // Oxigraph's Display of a term is its N-Triples form, valid SPARQL: no text of
                // ours or a user's is pasted unescaped. Blank nodes go as skolem IRIs.
                let _ = writeln!(text, "{} .", skolemised(triple));
            }
            text.push_str("}\n");
            // The graph's index entry travels with its knowledge (the same triples each time:
            // a server keeps one copy), so every graph with knowledge is listed.
            let _ = writeln!(text, "GRAPH {} {{", index::index_graph());
            for entry in index::entry(graph_iri, graph, Some(&self.graphs.run)) {
                let _ = writeln!(text, "{entry} .");
            }
            text.push_str("}\n");
        }
        text.push('}');
        self.endpoint.update(&text)?;
        let delta = std::mem::take(&mut state.pending);
        let blanks: Vec<BlankNode> = delta.added.iter().flat_map(blank_nodes).cloned().collect();
        state.blanks.extend(blanks);
        Ok(delta.added.len())
    }
}

fn blank_nodes(quad: &Quad) -> impl Iterator<Item = &BlankNode> {
    let subject = match &quad.subject {
        NamedOrBlankNode::BlankNode(b) => Some(b),
        NamedOrBlankNode::NamedNode(_) => None,
    };
    let object = match &quad.object {
        Term::BlankNode(b) => Some(b),
        _ => None,
    };
    subject.into_iter().chain(object)
}

/// A learned IRI (and a blank node's label) with the run's prefix, so that attempts and object
/// types of different runs, trials and robots never share a name on the server.
pub fn renamed(triple: &Triple, prefix: &str) -> Triple {
    let node = |n: &NamedNode| match n.as_str().strip_prefix(LEARNED) {
        Some(local) => NamedNode::new_unchecked(format!("{LEARNED}{prefix}{local}")),
        None => n.clone(),
    };
    let blank = |b: &BlankNode| BlankNode::new_unchecked(format!("{prefix}{}", b.as_str()));
    let subject = match &triple.subject {
        NamedOrBlankNode::NamedNode(n) => NamedOrBlankNode::NamedNode(node(n)),
        NamedOrBlankNode::BlankNode(b) => NamedOrBlankNode::BlankNode(blank(b)),
    };
    let object = match &triple.object {
        Term::NamedNode(n) => Term::NamedNode(node(n)),
        Term::BlankNode(b) => Term::BlankNode(blank(b)),
        other => other.clone(),
    };
    Triple::new(subject, node(&triple.predicate), object)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn learned_names_carry_the_run_the_trial_and_the_robot() {
        let graphs = RunGraphs {
            run: "lab-1".to_owned(),
        };
        let triple = Triple::new(
            NamedNode::new_unchecked(format!("{LEARNED}Attempt00001")),
            NamedNode::new_unchecked("http://www.w3.org/2000/01/rdf-schema#subClassOf"),
            BlankNode::new_unchecked("Attempt00001-region"),
        );
        let sent = renamed(&triple, &graphs.prefix(3, Some(2)));
        assert_eq!(
            sent.to_string(),
            format!(
                "<{LEARNED}lab-1-t00003-r2-Attempt00001> \
                 <http://www.w3.org/2000/01/rdf-schema#subClassOf> _:lab-1-t00003-r2-Attempt00001-region"
            )
        );
        assert_eq!(
            graphs.learned(3).as_str(),
            "https://w3id.org/afford/graph/run/lab-1/trial/00003/learned"
        );
    }

    /// The quads of the learned, inferred and counts graphs, as a rescan would find them.
    fn held(store: &Store) -> HashSet<Quad> {
        [Graph::Learned, Graph::Inferred, Graph::Counts]
            .iter()
            .flat_map(|g| {
                let node = g.node();
                store
                    .quads_for_pattern(
                        None,
                        None,
                        None,
                        Some(GraphNameRef::NamedNode(node.as_ref())),
                    )
                    .map(Result::unwrap)
                    .collect::<Vec<_>>()
            })
            .collect()
    }

    #[test]
    fn the_noted_deltas_are_what_a_rescan_would_send() {
        use crate::domain::{Grasp, Outcome};
        let (store, mut writer) = crate::knowledge::empty_for_tests();
        let endpoint = Endpoint::new("http://127.0.0.1:9/sparql", None, None).unwrap();
        let graphs = RunGraphs {
            run: "delta".to_owned(),
        };
        let store = store.with_remote(Remote::new(Arc::new(endpoint), graphs, None, false));
        store.set_trial(0).unwrap();
        let remote = store.remote().unwrap();
        let pending = || remote.state.lock().unwrap().pending.clone();
        assert!(pending().is_empty(), "a fresh trial has nothing to send");
        let (shape, size) = (
            NamedNode::new_unchecked(format!("{}cylinder", crate::ontology::vocab::GRASPING)),
            NamedNode::new_unchecked(format!("{}small", crate::ontology::vocab::GRASPING)),
        );
        let mut sent: HashSet<Quad> = HashSet::new();
        let attempts = [
            (Grasp::ALL[0], Outcome::GraspError),
            (Grasp::ALL[0], Outcome::GraspError),
            (Grasp::ALL[3], Outcome::Success),
            (Grasp::ALL[0], Outcome::GraspError),
        ];
        for (k, (grasp, outcome)) in attempts.into_iter().enumerate() {
            writer
                .record(&store, &shape, &size, grasp, outcome)
                .unwrap();
            let delta = pending();
            // What the server holds after this update: what it held, less the removed, plus
            // the added; it must be exactly the local graphs.
            for quad in &delta.removed {
                assert!(
                    sent.remove(quad),
                    "attempt {k}: {quad} removed but never sent"
                );
            }
            sent.extend(delta.added.iter().cloned());
            assert_eq!(sent, held(store.oxigraph()), "attempt {k}");
            // Taken as sent (no server here).
            remote.state.lock().unwrap().pending = Delta::default();
            if k == 1 {
                // The repeated attempt: its count replaced, nothing else.
                assert_eq!(delta.removed.len(), 1, "{delta:?}");
                assert_eq!(delta.added.len(), 1, "{delta:?}");
            }
        }
        // Two attempts noted before one update: the first count never reaches the server.
        writer
            .record(&store, &shape, &size, Grasp::ALL[0], Outcome::GraspError)
            .unwrap();
        writer
            .record(&store, &shape, &size, Grasp::ALL[0], Outcome::GraspError)
            .unwrap();
        let delta = pending();
        assert_eq!(
            (delta.added.len(), delta.removed.len()),
            (1, 1),
            "{delta:?}"
        );
        assert!(
            delta.added[0].object.to_string().starts_with("\"5\""),
            "{delta:?}"
        );
        assert!(
            delta.removed[0].object.to_string().starts_with("\"3\""),
            "{delta:?}"
        );
    }

    #[test]
    fn run_ids_are_checked() {
        assert!(check_run_id("2026-12-15_a").is_ok());
        for bad in ["", "a b", "a/b", "a>b", "é"] {
            assert!(check_run_id(bad).is_err(), "{bad}");
        }
    }
}
