//! Knowledge on a SPARQL server: a saved knowledge base pushed there (`afford push`), the graphs
//! of afford's it holds, and reading them back (`query` and `export` with `--endpoint`).

use crate::error::Error;
use crate::ontology::vocab::{INFERRED_GRAPH, LEARNED_GRAPH};
use crate::session::Session;
use crate::store::queries::QuerySource;
use crate::store::remote::Endpoint;
use crate::store::{Answer, Graph, KnowledgeStore, StoreError};
use oxigraph::model::{NamedNode, Term, Triple};
use std::collections::HashSet;

/// What a push sent, graph by graph.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Pushed {
    /// (graph, triples) in the order sent.
    pub graphs: Vec<(NamedNode, usize)>,
}

/// The server's inferred graph beside a learned graph: `…/learned` → `…/inferred`, any other
/// name → `<name>-inferred`.
pub fn inferred_beside(learned: &NamedNode) -> NamedNode {
    match learned.as_str().strip_suffix("/learned") {
        Some(base) => NamedNode::new_unchecked(format!("{base}/inferred")),
        None => NamedNode::new_unchecked(format!("{}-inferred", learned.as_str())),
    }
}

/// Push an opened session (its ontology and the knowledge bases given as data) to a server: the
/// ontology and what it entails replace their graphs (PUT); the learned knowledge and what the
/// rules and the entailment drew from it are added to `learned` and the inferred graph beside it
/// (POST: nothing learned on the server is deleted). The server is checked to answer first.
pub fn push(
    session: &Session,
    endpoint: &Endpoint,
    learned: Option<&NamedNode>,
) -> Result<Pushed, Error> {
    endpoint.check(&session.queries.query("remote/alive.rq")?)?;
    let learned = learned
        .cloned()
        .unwrap_or_else(|| NamedNode::new_unchecked(LEARNED_GRAPH));
    let inferred = if learned.as_str() == LEARNED_GRAPH {
        NamedNode::new_unchecked(INFERRED_GRAPH)
    } else {
        inferred_beside(&learned)
    };
    // What the ontology alone entails: the shared entailed graph, the same an experiment puts.
    let template = KnowledgeStore::new();
    template.load_documents(&session.documents, Graph::Ontology)?;
    crate::rules::entail(&template, &session.queries, &[Graph::Ontology])?;
    let ontology_entailed = template.triples(&[Graph::Entailed])?;
    let shared: HashSet<&Triple> = ontology_entailed.iter().collect();
    // What the knowledge base adds to the entailment goes with its inferred triples.
    let mut drawn = session.store.triples(&[Graph::Inferred])?;
    drawn.extend(
        session
            .store
            .triples(&[Graph::Entailed])?
            .into_iter()
            .filter(|t| !shared.contains(t)),
    );
    let ontology = session.store.triples(&[Graph::Ontology])?;
    let knowledge = session.store.triples(&[Graph::Learned])?;
    endpoint.put_graph(&Graph::Ontology.node(), &ontology)?;
    endpoint.put_graph(&Graph::Entailed.node(), &ontology_entailed)?;
    let mut graphs = vec![
        (Graph::Ontology.node(), ontology.len()),
        (Graph::Entailed.node(), ontology_entailed.len()),
    ];
    if !knowledge.is_empty() {
        endpoint.post_graph(&learned, &knowledge)?;
        endpoint.post_graph(&inferred, &drawn)?;
        graphs.push((learned, knowledge.len()));
        graphs.push((inferred, drawn.len()));
    }
    Ok(Pushed { graphs })
}

/// The named graphs of afford's on the server (queries/remote/graphs.rq), checking first that
/// it answers.
pub fn graphs(endpoint: &Endpoint, queries: &QuerySource) -> Result<Vec<NamedNode>, Error> {
    endpoint.check(&queries.query("remote/alive.rq")?)?;
    let query = queries.query("remote/graphs.rq")?;
    let Answer::Solutions(solutions) = endpoint.query(&query, &[], &[])? else {
        return Err(StoreError::UnexpectedResult {
            source_name: query.source_name,
            message: "expected a SELECT query".to_owned(),
        }
        .into());
    };
    Ok(solutions
        .rows
        .iter()
        .filter_map(|row| match row.get("graph") {
            Some(Term::NamedNode(node)) => Some(node.clone()),
            _ => None,
        })
        .collect())
}

/// Which of a server's graphs hold the given kinds of graph, told by their names' ends
/// (`/ontology`, `/entailed`, `/learned`, `/inferred`).
pub fn graphs_of(all: &[NamedNode], kinds: &[Graph]) -> Vec<NamedNode> {
    let ending = |graph: Graph| match graph {
        Graph::Ontology => "/ontology",
        Graph::Entailed => "/entailed",
        Graph::Learned => "/learned",
        Graph::Inferred => "/inferred",
    };
    all.iter()
        .filter(|node| {
            kinds.iter().any(|kind| {
                node.as_str().ends_with(ending(*kind))
                    || (*kind == Graph::Inferred && node.as_str().ends_with("-inferred"))
            })
        })
        .cloned()
        .collect()
}

/// The triples of the given server graphs (Graph Store Protocol GET), one after the other.
pub fn read_graphs(endpoint: &Endpoint, graphs: &[NamedNode]) -> Result<Vec<Triple>, Error> {
    let mut triples = Vec::new();
    for graph in graphs {
        triples.extend(endpoint.get_graph(graph)?);
    }
    Ok(triples)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn graphs_are_told_by_their_names() {
        let all: Vec<NamedNode> = [
            "https://w3id.org/afford/graph/ontology",
            "https://w3id.org/afford/graph/run/a/trial/00000/learned",
            "https://w3id.org/afford/graph/run/a/trial/00000/inferred",
        ]
        .into_iter()
        .map(NamedNode::new_unchecked)
        .collect();
        assert_eq!(graphs_of(&all, &[Graph::Inferred]), vec![all[2].clone()]);
        assert_eq!(graphs_of(&all, &[Graph::Ontology, Graph::Learned]).len(), 2);
        assert_eq!(
            inferred_beside(&all[1]).as_str(),
            "https://w3id.org/afford/graph/run/a/trial/00000/inferred"
        );
    }
}
