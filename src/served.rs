//! Knowledge on a SPARQL server: a saved knowledge base pushed there (`afford push`), the graphs
//! of afford's it holds (all, or one run's), and reading them back (`query`, `vote`, `explain`
//! and `export` with `--endpoint`), checked against what the server says it holds.
//!
//! Every read is checked, so that a server that answers less than asked is an error, never a
//! smaller answer: the graphs come from the index of afford's graphs (`store::remote::index`),
//! a query's dataset is probed to be the one named (queries/remote/dataset_probe.rq), and a
//! graph read whole is counted by the server too (queries/remote/graph_sizes.rq).

use crate::error::Error;
use crate::ontology::vocab::{INFERRED_GRAPH, LEARNED_GRAPH};
use crate::session::Session;
use crate::store::queries::QuerySource;
use crate::store::remote::Endpoint;
use crate::store::remote::index;
use crate::store::remote::publish::check_run_id;
use crate::store::{Answer, Graph, KnowledgeStore, Query, StoreError};
use oxigraph::model::{NamedNode, Term, Triple};
use std::collections::{BTreeSet, HashMap, HashSet};

/// At most this many runs are named when a run asked for is not on the server.
const RUNS_SHOWN: usize = 10;

/// What a push sent, graph by graph.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Pushed {
    /// (graph, triples) in the order sent.
    pub graphs: Vec<(NamedNode, usize)>,
}

/// Where a push puts the knowledge.
#[derive(Debug, Clone, Default)]
pub struct PushTarget {
    /// The learned graph (default: afford's learned graph, or the run's).
    pub graph: Option<NamedNode>,
    /// The run the graphs belong to in the index (`--run` reads them).
    pub run: Option<String>,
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
/// rules and the entailment drew from it are added to the learned graph and the inferred graph
/// beside it (POST: nothing learned on the server is deleted), then listed in the index. Blank
/// nodes go with canonical labels, so pushing the same knowledge twice adds nothing. The server
/// is checked to answer first.
pub fn push(session: &Session, endpoint: &Endpoint, target: &PushTarget) -> Result<Pushed, Error> {
    endpoint.check(&session.queries.query("remote/alive.rq")?)?;
    if let Some(run) = &target.run {
        check_run_id(run)?;
    }
    let learned = match (&target.graph, &target.run) {
        (Some(graph), _) => graph.clone(),
        (None, Some(run)) => {
            NamedNode::new_unchecked(format!("{}/learned", index::run_iri(run).as_str()))
        }
        (None, None) => NamedNode::new_unchecked(LEARNED_GRAPH),
    };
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
    // The ontology as the template holds it: its blank nodes are those its entailment names.
    let ontology = template.triples(&[Graph::Ontology])?;
    let knowledge = session.store.triples(&[Graph::Learned, Graph::Counts])?;
    let (knowledge, drawn) = canonical_together(knowledge, drawn);
    endpoint.put_graph(&Graph::Ontology.node(), &ontology)?;
    endpoint.put_graph(&Graph::Entailed.node(), &ontology_entailed)?;
    let mut graphs = vec![
        (Graph::Ontology.node(), ontology.len()),
        (Graph::Entailed.node(), ontology_entailed.len()),
    ];
    if !knowledge.is_empty() {
        endpoint.post_graph(&learned, &knowledge)?;
        endpoint.post_graph(&inferred, &drawn)?;
        // Listed once both are whole: a push stopped before this leaves nothing a reader sees.
        let mut entries = index::entry(&learned, Graph::Learned, target.run.as_deref());
        entries.extend(index::entry(
            &inferred,
            Graph::Inferred,
            target.run.as_deref(),
        ));
        entries.extend(target.run.as_deref().map(index::run_entry));
        endpoint.post_graph(&index::index_graph(), &entries)?;
        graphs.push((learned, knowledge.len()));
        graphs.push((inferred, drawn.len()));
    }
    Ok(Pushed { graphs })
}

/// The learned and inferred triples with their blank nodes labelled canonically as one graph
/// (a blank node both name keeps one label): the same knowledge gives the same labels, and so
/// the same skolem IRIs on the server, whatever labels parsing gave.
fn canonical_together(learned: Vec<Triple>, inferred: Vec<Triple>) -> (Vec<Triple>, Vec<Triple>) {
    let split = learned.len();
    let mut all = learned;
    all.extend(inferred);
    crate::store::export::canonical_blank_nodes(&mut all);
    let inferred = all.split_off(split);
    (all, inferred)
}

/// A graph of afford's on a server and the kind of knowledge it holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ServedGraph {
    /// The graph's name.
    pub graph: NamedNode,
    /// Learned or inferred knowledge.
    pub kind: Graph,
}

/// The learned and inferred graphs of afford's on the server, from its index: one run's
/// (queries/remote/run_graphs.rq) or every one (queries/remote/graphs.rq). The server is checked
/// to answer first; a run it holds nothing of is refused, naming the runs it holds.
pub fn graphs(
    endpoint: &Endpoint,
    queries: &QuerySource,
    run: Option<&str>,
) -> Result<Vec<ServedGraph>, Error> {
    endpoint.check(&queries.query("remote/alive.rq")?)?;
    let Some(run) = run else {
        return Ok(listed(endpoint, &queries.query("remote/graphs.rq")?, &[])?.0);
    };
    check_run_id(run)?;
    let bound: Term = index::run_iri(run).into();
    let (graphs, _) = listed(
        endpoint,
        &queries.query("remote/run_graphs.rq")?,
        &[("run", bound)],
    )?;
    if graphs.is_empty() {
        let (_, runs) = listed(endpoint, &queries.query("remote/graphs.rq")?, &[])?;
        let mut known: Vec<String> = runs.into_iter().take(RUNS_SHOWN).collect();
        if known.len() == RUNS_SHOWN {
            known.push("…".to_owned());
        }
        return Err(StoreError::NoSuchRun {
            run: run.to_owned(),
            known: if known.is_empty() {
                "none".to_owned()
            } else {
                known.join(", ")
            },
        }
        .into());
    }
    Ok(graphs)
}

/// The rows of an index query: its graphs with their kinds, and the runs it names.
fn listed(
    endpoint: &Endpoint,
    query: &Query,
    bindings: &[(&str, Term)],
) -> Result<(Vec<ServedGraph>, BTreeSet<String>), StoreError> {
    let Answer::Solutions(solutions) = endpoint.query(query, bindings, &[])? else {
        return Err(StoreError::UnexpectedResult {
            source_name: query.source_name.clone(),
            message: "expected a SELECT query".to_owned(),
        });
    };
    let prefix = index::run_iri("");
    let mut graphs = Vec::new();
    let mut runs = BTreeSet::new();
    for row in &solutions.rows {
        let (Some(Term::NamedNode(graph)), Some(Term::NamedNode(kind))) =
            (row.get("graph"), row.get("kind"))
        else {
            return Err(StoreError::UnexpectedResult {
                source_name: query.source_name.clone(),
                message: "expected an IRI in ?graph and ?kind on every row".to_owned(),
            });
        };
        let Some(kind) = index::kind_of(kind) else {
            continue;
        };
        if let Some(Term::NamedNode(run)) = row.get("run")
            && let Some(name) = run.as_str().strip_prefix(prefix.as_str())
        {
            runs.insert(name.to_owned());
        }
        graphs.push(ServedGraph {
            graph: graph.clone(),
            kind,
        });
    }
    Ok((graphs, runs))
}

/// `afford query --endpoint`: the query over the ontology, what it entails and the listed
/// graphs (one run's or all), after probing that the server reads exactly those graphs.
pub fn query(
    endpoint: &Endpoint,
    queries: &QuerySource,
    query: &Query,
    run: Option<&str>,
) -> Result<Answer, Error> {
    let mut dataset = vec![Graph::Ontology.node(), Graph::Entailed.node()];
    dataset.extend(graphs(endpoint, queries, run)?.into_iter().map(|g| g.graph));
    endpoint.check_dataset(&queries.query("remote/dataset_probe.rq")?, &dataset)?;
    Ok(endpoint.query(query, &[], &dataset)?)
}

/// The triples of the server's graphs of the given kinds (the ontology and its entailment from
/// their graphs, learned and inferred knowledge from the listed ones), kind by kind, each graph
/// counted by the server as well: a graph read short is an error. The counts held in the
/// learned graphs come back as [`Graph::Counts`], whether or not that kind was asked for.
pub fn read(
    endpoint: &Endpoint,
    queries: &QuerySource,
    run: Option<&str>,
    kinds: &[Graph],
) -> Result<Vec<(Graph, Vec<Triple>)>, Error> {
    let listed = if kinds.iter().any(|k| index::kind_iri(*k).is_some()) {
        graphs(endpoint, queries, run)?
    } else {
        endpoint.check(&queries.query("remote/alive.rq")?)?;
        Vec::new()
    };
    let mut read = Vec::new();
    let mut sizes = HashMap::new();
    // On a server the counts sit in the learned graphs beside their actions (no graph of their
    // own there): they are read with the learned knowledge and returned as counts.
    let mut counts = Vec::new();
    for kind in kinds {
        if *kind == Graph::Counts {
            continue;
        }
        let names: Vec<NamedNode> = match index::kind_iri(*kind) {
            None => vec![kind.node()],
            Some(_) => listed
                .iter()
                .filter(|g| g.kind == *kind)
                .map(|g| g.graph.clone())
                .collect(),
        };
        let mut triples = Vec::new();
        for name in names {
            let got = endpoint.get_graph(&name)?;
            sizes.insert(name, got.len());
            triples.extend(got);
        }
        if *kind == Graph::Learned {
            let (found, rest): (Vec<Triple>, Vec<Triple>) = triples
                .into_iter()
                .partition(crate::knowledge::counts::is_count);
            counts.extend(found);
            triples = rest;
        }
        read.push((*kind, triples));
    }
    if !counts.is_empty() {
        read.push((Graph::Counts, counts));
    }
    check_sizes(endpoint, &queries.query("remote/graph_sizes.rq")?, &sizes)?;
    Ok(read)
}

/// Each graph's triples as read against the server's own count of them.
fn check_sizes(
    endpoint: &Endpoint,
    query: &Query,
    sizes: &HashMap<NamedNode, usize>,
) -> Result<(), StoreError> {
    if sizes.is_empty() {
        return Ok(());
    }
    let dataset: Vec<NamedNode> = sizes.keys().cloned().collect();
    let Answer::Solutions(solutions) = endpoint.query(query, &[], &dataset)? else {
        return Err(StoreError::UnexpectedResult {
            source_name: query.source_name.clone(),
            message: "expected a SELECT query".to_owned(),
        });
    };
    let mut counted: HashMap<NamedNode, usize> = HashMap::new();
    for row in &solutions.rows {
        if let (Some(Term::NamedNode(graph)), Some(Term::Literal(n))) =
            (row.get("graph"), row.get("triples"))
        {
            counted.insert(graph.clone(), n.value().parse().unwrap_or(usize::MAX));
        }
    }
    for (graph, read) in sizes {
        let held = counted.get(graph).copied().unwrap_or(0);
        if held != *read {
            return Err(StoreError::Remote {
                url: endpoint.store.clone(),
                message: format!(
                    "{graph}: read {read} triples of the {held} the server counts (a Graph Store \
                     that cuts its answers, as Virtuoso's does at ResultSetMaxRows: raise that \
                     limit in virtuoso.ini)"
                ),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use oxigraph::model::{BlankNode, NamedOrBlankNode};

    fn blank_nodes(triples: &[Triple]) -> HashSet<BlankNode> {
        let mut found = HashSet::new();
        for t in triples {
            if let NamedOrBlankNode::BlankNode(b) = &t.subject {
                found.insert(b.clone());
            }
            if let Term::BlankNode(b) = &t.object {
                found.insert(b.clone());
            }
        }
        found
    }

    #[test]
    fn inferred_graphs_are_named_beside_learned_ones() {
        let learned =
            NamedNode::new_unchecked("https://w3id.org/afford/graph/run/a/trial/00000/learned");
        assert_eq!(
            inferred_beside(&learned).as_str(),
            "https://w3id.org/afford/graph/run/a/trial/00000/inferred"
        );
        let other = NamedNode::new_unchecked("http://lab/kb");
        assert_eq!(inferred_beside(&other).as_str(), "http://lab/kb-inferred");
    }

    #[test]
    fn the_same_knowledge_gets_the_same_labels() {
        let p = NamedNode::new_unchecked("http://e/p");
        let make = |label: &str| {
            let b = BlankNode::new_unchecked(label);
            (
                vec![Triple::new(p.clone(), p.clone(), b.clone())],
                vec![Triple::new(b, p.clone(), p.clone())],
            )
        };
        let (l1, i1) = make("first");
        let (l2, i2) = make("second");
        let one = canonical_together(l1, i1);
        let two = canonical_together(l2, i2);
        assert_eq!(one, two);
        // The blank node both graphs name keeps one label.
        assert_eq!(blank_nodes(&one.0), blank_nodes(&one.1));
    }
}
