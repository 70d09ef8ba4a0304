//! The index of afford's graphs on a server: one graph, [`INDEX_GRAPH`], saying of each learned
//! or inferred graph which kind it is and which run wrote it, written in the same request as the
//! graph's knowledge.
//!
//! Why: a reader must find the graphs without reading every graph on the server. SPARQL has no
//! bounded way to list named graphs that every server honours (`GRAPH ?g {}` lists them in
//! Oxigraph and answers one unbound row in Virtuoso), and scanning every triple for its graph
//! grows with the history. Reading the index costs its own rows: one run's graphs when `--run`
//! names it (queries/remote/run_graphs.rq), every graph's otherwise (queries/remote/graphs.rq).

use crate::store::Graph;
use oxigraph::model::{NamedNode, Triple};

/// The graph of the index.
pub const INDEX_GRAPH: &str = "https://w3id.org/afford/graph/index";
/// The index's vocabulary.
pub const INDEX: &str = "https://w3id.org/afford/graph#";
/// Where the server's graphs of afford live: `https://w3id.org/afford/graph/…`.
pub const GRAPH_BASE: &str = "https://w3id.org/afford/graph/";

fn term(local: &str) -> NamedNode {
    NamedNode::new_unchecked(format!("{INDEX}{local}"))
}

/// The index graph's name.
pub fn index_graph() -> NamedNode {
    NamedNode::new_unchecked(INDEX_GRAPH)
}

/// A run's IRI in the index: `https://w3id.org/afford/graph/run/<run>`.
pub fn run_iri(run: &str) -> NamedNode {
    NamedNode::new_unchecked(format!("{GRAPH_BASE}run/{run}"))
}

/// The kind an indexed graph holds (`graph:Learned`, `graph:Inferred`), for the graphs that
/// the index lists.
pub fn kind_iri(kind: Graph) -> Option<NamedNode> {
    match kind {
        Graph::Learned => Some(term("Learned")),
        Graph::Inferred => Some(term("Inferred")),
        Graph::Ontology | Graph::Entailed | Graph::Counts => None,
    }
}

/// The kind of graph an index row names.
pub fn kind_of(iri: &NamedNode) -> Option<Graph> {
    [Graph::Learned, Graph::Inferred]
        .into_iter()
        .find(|kind| kind_iri(*kind).as_ref() == Some(iri))
}

/// The index's triples for one graph: its kind and, when a run wrote it, the run.
pub fn entry(graph: &NamedNode, kind: Graph, run: Option<&str>) -> Vec<Triple> {
    let mut triples = Vec::with_capacity(2);
    if let Some(kind) = kind_iri(kind) {
        triples.push(Triple::new(graph.clone(), term("holds"), kind));
    }
    if let Some(run) = run {
        triples.push(Triple::new(graph.clone(), term("ofRun"), run_iri(run)));
    }
    triples
}

/// The index's triple for a run that was opened (so the index is never empty once a run
/// began: the dataset probe, queries/remote/dataset_probe.rq, then has something to miss).
pub fn run_entry(run: &str) -> Triple {
    Triple::new(
        run_iri(run),
        NamedNode::new_unchecked(format!("{}type", crate::ontology::vocab::RDF)),
        term("Run"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_entry_names_the_kind_and_the_run() {
        let graph = NamedNode::new_unchecked(format!("{GRAPH_BASE}run/a/trial/00000/learned"));
        let text: Vec<String> = entry(&graph, Graph::Learned, Some("a"))
            .iter()
            .map(ToString::to_string)
            .collect();
        assert_eq!(
            text,
            [
                format!("{graph} <{INDEX}holds> <{INDEX}Learned>"),
                format!("{graph} <{INDEX}ofRun> <{GRAPH_BASE}run/a>"),
            ]
        );
        assert_eq!(kind_of(&term("Inferred")), Some(Graph::Inferred));
        assert_eq!(kind_of(&term("Run")), None);
    }
}
