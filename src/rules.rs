//! The rules: SPARQL updates from queries/rules/*.ru, applied in file-name order, semi-naively, to a
//! fixpoint. Each round the rules read what is new (graph `delta`) joined with everything, and
//! write only what is not yet known (graph `next`); `next` then becomes the new `delta` and is added
//! to the inferred graph. The work per attempt follows what the attempt added.

use crate::store::delta::Delta;
use crate::store::queries::QuerySource;
use crate::store::{Graph, KnowledgeStore, StoreError, Update};
use oxigraph::model::{GraphName, GraphNameRef, NamedNode, Quad, Triple};
use oxigraph::sparql::{PreparedSparqlUpdate, SparqlEvaluator};
use oxigraph::store::Transaction;
use spargebra::term::GraphNamePattern;
use spargebra::{GraphUpdateOperation, SparqlParser};
use std::collections::HashSet;

/// The graph holding what is new in the current round.
pub const DELTA_GRAPH: &str = "https://w3id.org/afford/graph/delta";
/// The graph the rules write their conclusions to.
pub const NEXT_GRAPH: &str = "https://w3id.org/afford/graph/next";
/// The one graph a rule may delete from: the attempt counts, replaced at each attempt.
pub const COUNTS_GRAPH: &str = crate::ontology::vocab::COUNTS_GRAPH;

/// Graphs a rule must never write to.
const PROTECTED: [&str; 5] = [
    crate::ontology::vocab::ONTOLOGY_GRAPH,
    crate::ontology::vocab::LEARNED_GRAPH,
    crate::ontology::vocab::INFERRED_GRAPH,
    crate::ontology::vocab::ENTAILED_GRAPH,
    DELTA_GRAPH,
];

/// The graphs whose triples are known: a conclusion already in one of them is not new.
const KNOWN: [Graph; 4] = [
    Graph::Ontology,
    Graph::Learned,
    Graph::Inferred,
    Graph::Entailed,
];

/// When an operation of a rule can match something new: read from its algebra.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Trigger {
    /// Every constant predicate of its `GRAPH afford:delta` patterns: all must be in the delta.
    pub predicates: Vec<NamedNode>,
    /// For a delta pattern with a variable predicate `?p` joined elsewhere with `?p c ?o`
    /// (`subject = true`) or `?o c ?p`: some predicate of the delta must stand there.
    pub joins: Vec<(NamedNode, bool)>,
    /// False when a delta pattern sits under UNION, OPTIONAL or MINUS: the operation always runs.
    pub analysed: bool,
}

/// One INSERT … WHERE operation of a rule file, prepared once.
#[derive(Clone)]
struct Step {
    prepared: PreparedSparqlUpdate,
    trigger: Trigger,
}

/// A rule file: its operations in order.
#[derive(Clone)]
struct Rule {
    source_name: String,
    steps: Vec<Step>,
}

/// The loaded rules, in the order they are applied.
#[derive(Clone)]
pub struct RuleSet {
    rules: Vec<Rule>,
    /// Per rule: total time spent and the number of operations run, for `cargo bench`.
    timings: Vec<(std::time::Duration, usize)>,
    /// Total time in `saturate` (rule operations, triggers and delta upkeep), for the time split.
    saturating: std::time::Duration,
    /// Run every operation every round, triggers ignored ([`RuleSet::with_every_trigger`]).
    every_trigger: bool,
    delta: NamedNode,
    next: NamedNode,
    /// Where the conclusions go: the inferred graph for the rules, the entailed graph for the
    /// entailment computed at load.
    conclusions: Graph,
    known: Vec<NamedNode>,
}

/// What one saturation did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Saturation {
    /// Rounds run, the last of which found nothing new.
    pub rounds: usize,
    /// Triples inferred.
    pub inferred: usize,
}

impl RuleSet {
    /// Load queries/rules/*.ru (embedded, or from the override folder), refusing a rule that could
    /// write anywhere but the `next` graph or that deletes.
    pub fn load(queries: &QuerySource) -> Result<Self, StoreError> {
        Self::load_folder(queries, "rules", Graph::Inferred)
    }

    /// Load queries/entailment/*.ru: rules run once over the ontology when it is loaded, whose
    /// conclusions (what the ontology entails) go to the entailed graph, where the per-attempt
    /// rules look them up.
    pub fn load_entailment(queries: &QuerySource) -> Result<Self, StoreError> {
        Self::load_folder(queries, "entailment", Graph::Entailed)
    }

    fn load_folder(
        queries: &QuerySource,
        folder: &str,
        conclusions: Graph,
    ) -> Result<Self, StoreError> {
        let mut rules = Vec::new();
        for path in queries.list(folder, ".ru")? {
            // Parsed by the store first, for its file:line:column syntax errors.
            let update = queries.update(&path)?;
            check_rule(&update)?;
            rules.push(Rule {
                source_name: update.source_name.clone(),
                steps: steps(&update)?,
            });
        }
        Ok(RuleSet {
            timings: vec![(std::time::Duration::ZERO, 0); rules.len()],
            saturating: std::time::Duration::ZERO,
            every_trigger: false,
            rules,
            delta: NamedNode::new_unchecked(DELTA_GRAPH),
            next: NamedNode::new_unchecked(NEXT_GRAPH),
            conclusions,
            known: KNOWN.iter().map(|g| g.node()).collect(),
        })
    }

    /// The same rules with every trigger forced on: each operation runs in every round, whatever
    /// the round's new predicates. Slower, and it must reach the same conclusions; the tests
    /// compare the two, so a trigger that skips an operation that could match is caught.
    pub fn with_every_trigger(mut self) -> Self {
        self.every_trigger = true;
        self
    }

    /// The rules' file names, in order.
    pub fn names(&self) -> Vec<&str> {
        self.rules.iter().map(|r| r.source_name.as_str()).collect()
    }

    /// The triggers of a rule's operations, in order (for tests and `afford check`).
    pub fn triggers(&self, rule: usize) -> Vec<&Trigger> {
        self.rules[rule].steps.iter().map(|s| &s.trigger).collect()
    }

    /// Add `triples` to `graph` and saturate, all in one transaction: on error nothing is written.
    pub fn insert_and_saturate(
        &mut self,
        store: &KnowledgeStore,
        triples: &[Triple],
        graph: Graph,
    ) -> Result<Saturation, StoreError> {
        self.insert_marked_and_saturate(store, triples, &[], graph)
    }

    /// As [`RuleSet::insert_and_saturate`], with `marks` put in the first round's delta only:
    /// news for the rules (an attempt's `g:newAttempt`, which the counts rule reads) that no
    /// graph keeps. A store linked to a server is told what the transaction changed
    /// ([`KnowledgeStore::note`]): the triples written, the rules' conclusions, and the counts
    /// of the marked subjects before and after (the counts rule replaces only those).
    pub fn insert_marked_and_saturate(
        &mut self,
        store: &KnowledgeStore,
        triples: &[Triple],
        marks: &[Triple],
        graph: Graph,
    ) -> Result<Saturation, StoreError> {
        let mut transaction = store.oxigraph().start_transaction()?;
        let target = graph.node();
        for triple in triples {
            transaction.insert(triple.as_ref().in_graph(target.as_ref()));
        }
        let linked = store.remote().is_some();
        let counted_before = if linked {
            counts_of(&transaction, marks)?
        } else {
            Vec::new()
        };
        let mut conclusions = linked.then(Vec::new);
        let news: Vec<Triple> = triples.iter().chain(marks).cloned().collect();
        let saturation = self.saturate(&mut transaction, &news, conclusions.as_mut())?;
        let delta = match conclusions {
            Some(conclusions) => {
                let counted_after = counts_of(&transaction, marks)?;
                let in_graph = |graph: Graph, triples: Vec<Triple>| {
                    let name = GraphName::NamedNode(graph.node());
                    triples
                        .into_iter()
                        .map(move |t| t.in_graph(name.clone()))
                        .collect::<Vec<Quad>>()
                };
                let mut added = in_graph(graph, triples.to_vec());
                added.extend(in_graph(self.conclusions, conclusions));
                added.extend(
                    counted_after
                        .iter()
                        .filter(|q| !counted_before.contains(q))
                        .cloned(),
                );
                let removed = counted_before
                    .into_iter()
                    .filter(|q| !counted_after.contains(q))
                    .collect();
                Some(Delta { added, removed })
            }
            None => None,
        };
        transaction.commit()?;
        if let Some(delta) = delta {
            store.note(delta);
        }
        Ok(saturation)
    }

    /// Saturate what is already in `graphs` (loaded knowledge), in one transaction.
    pub fn saturate_graphs(
        &mut self,
        store: &KnowledgeStore,
        graphs: &[Graph],
    ) -> Result<Saturation, StoreError> {
        let triples = store.triples(graphs)?;
        let mut transaction = store.oxigraph().start_transaction()?;
        let saturation = self.saturate(&mut transaction, &triples, None)?;
        transaction.commit()?;
        Ok(saturation)
    }

    /// Time spent in each rule so far, with its number of operation runs.
    pub fn timings(&self) -> Vec<(&str, std::time::Duration, usize)> {
        self.rules
            .iter()
            .zip(&self.timings)
            .map(|(rule, (time, runs))| (rule.source_name.as_str(), *time, *runs))
            .collect()
    }

    /// Total time spent saturating so far (every rule round, trigger check and delta upkeep).
    pub fn saturating(&self) -> std::time::Duration {
        self.saturating
    }

    fn saturate(
        &mut self,
        transaction: &mut Transaction<'_>,
        new: &[Triple],
        conclusions: Option<&mut Vec<Triple>>,
    ) -> Result<Saturation, StoreError> {
        let started = std::time::Instant::now();
        let result = self.saturate_rounds(transaction, new, conclusions);
        self.saturating += started.elapsed();
        result
    }

    fn saturate_rounds(
        &mut self,
        transaction: &mut Transaction<'_>,
        new: &[Triple],
        mut conclusions: Option<&mut Vec<Triple>>,
    ) -> Result<Saturation, StoreError> {
        let delta = GraphNameRef::NamedNode(self.delta.as_ref());
        let next = GraphNameRef::NamedNode(self.next.as_ref());
        let inferred_node = self.conclusions.node();
        let inferred = GraphNameRef::NamedNode(inferred_node.as_ref());
        let mut saturation = Saturation::default();
        // The delta is known here, so triggers are checked without reading the store, and the
        // delta is emptied quad by quad (clearing a graph walks every quad it ever held).
        let mut current: Vec<Triple> = new.to_vec();
        for triple in &current {
            transaction.insert(triple.as_ref().in_graph(delta));
        }
        loop {
            saturation.rounds += 1;
            let predicates: HashSet<&NamedNode> = current.iter().map(|t| &t.predicate).collect();
            for (rule, timing) in self.rules.iter().zip(self.timings.iter_mut()) {
                for step in &rule.steps {
                    if !self.every_trigger && !fires(&step.trigger, &predicates, transaction)? {
                        continue;
                    }
                    let started = std::time::Instant::now();
                    step.prepared
                        .clone()
                        .on_transaction(transaction)
                        .execute()
                        .map_err(|e| StoreError::Evaluation {
                            source_name: rule.source_name.clone(),
                            message: e.to_string(),
                        })?;
                    timing.0 += started.elapsed();
                    timing.1 += 1;
                }
            }
            let found: Vec<Quad> = transaction
                .quads_for_pattern(None, None, None, Some(next))
                .collect::<Result<_, _>>()?;
            for triple in &current {
                transaction.remove(triple.as_ref().in_graph(delta));
            }
            for quad in &found {
                transaction.remove(quad.as_ref());
            }
            // Only what is not yet known is new: the rules need no NOT EXISTS of their own, and
            // the rounds end when nothing new is found.
            let mut fresh = Vec::with_capacity(found.len());
            for quad in found {
                let triple = Triple::from(quad);
                if !self.is_known(transaction, &triple)? {
                    fresh.push(triple);
                }
            }
            if fresh.is_empty() {
                break;
            }
            current = fresh;
            for triple in &current {
                transaction.insert(triple.as_ref().in_graph(inferred));
                transaction.insert(triple.as_ref().in_graph(delta));
            }
            saturation.inferred += current.len();
            if let Some(conclusions) = conclusions.as_deref_mut() {
                conclusions.extend(current.iter().cloned());
            }
        }
        Ok(saturation)
    }
}

/// Compute what the ontology (and any knowledge loaded beside it) entails, once, with
/// queries/entailment/: the conclusions go to the entailed graph, in one transaction.
pub fn entail(
    store: &KnowledgeStore,
    queries: &QuerySource,
    graphs: &[Graph],
) -> Result<Saturation, StoreError> {
    RuleSet::load_entailment(queries)?.saturate_graphs(store, graphs)
}

impl RuleSet {
    fn is_known(&self, transaction: &Transaction<'_>, triple: &Triple) -> Result<bool, StoreError> {
        for graph in &self.known {
            if transaction.contains(triple.as_ref().in_graph(graph.as_ref()))? {
                return Ok(true);
            }
        }
        Ok(false)
    }
}

/// Each operation of a rule file as its own prepared update with its trigger.
fn steps(update: &Update) -> Result<Vec<Step>, StoreError> {
    let parsed = SparqlParser::new()
        .parse_update(&update.text)
        .map_err(|e| StoreError::syntax(&update.source_name, &update.text, &e))?;
    let delta = NamedNode::new_unchecked(DELTA_GRAPH);
    Ok(parsed
        .operations
        .into_iter()
        .map(|operation| {
            let trigger = match &operation {
                GraphUpdateOperation::DeleteInsert { pattern, .. } => trigger_of(pattern, &delta),
                _ => Trigger::default(),
            };
            let single = spargebra::Update {
                base_iri: parsed.base_iri.clone(),
                operations: vec![operation],
            };
            let mut prepared = SparqlEvaluator::new().for_update(single);
            for dataset in prepared.using_datasets_mut() {
                if dataset.is_default_dataset() {
                    dataset.set_default_graph_as_union();
                }
            }
            Step { prepared, trigger }
        })
        .collect())
}

/// A rule may only insert into the `next` graph, or replace attempt counts in the `counts` graph
/// (the one graph it may DELETE from: counts are evidence, not entailments): no graph
/// management, no other target.
fn check_rule(update: &Update) -> Result<(), StoreError> {
    let refuse = |message: String| StoreError::RuleRefused {
        source_name: update.source_name.clone(),
        message,
    };
    let parsed = SparqlParser::new()
        .parse_update(&update.text)
        .map_err(|e| StoreError::syntax(&update.source_name, &update.text, &e))?;
    let only_insert = |found: &str| {
        refuse(format!(
            "a rule may only INSERT into GRAPH afford:next (or DELETE and INSERT in GRAPH afford:counts); found {found}"
        ))
    };
    for operation in &parsed.operations {
        let insert = match operation {
            GraphUpdateOperation::DeleteInsert {
                delete,
                insert,
                using,
                ..
            } => {
                if using.is_some() {
                    return Err(only_insert("USING"));
                }
                for quad in delete {
                    let in_counts = matches!(&quad.graph_name,
                        GraphNamePattern::NamedNode(graph) if graph.as_str() == COUNTS_GRAPH);
                    if !in_counts {
                        return Err(refuse(format!(
                            "a rule may DELETE only from GRAPH afford:counts (<{COUNTS_GRAPH}>); found DELETE {}",
                            match &quad.graph_name {
                                GraphNamePattern::NamedNode(graph) =>
                                    format!("in <{}>", graph.as_str()),
                                _ => "outside it".to_owned(),
                            }
                        )));
                    }
                }
                insert
            }
            GraphUpdateOperation::InsertData { .. } => return Err(only_insert("INSERT DATA")),
            GraphUpdateOperation::DeleteData { .. } => return Err(only_insert("DELETE DATA")),
            GraphUpdateOperation::Load { .. } => return Err(only_insert("LOAD")),
            GraphUpdateOperation::Clear { .. } => return Err(only_insert("CLEAR")),
            GraphUpdateOperation::Create { .. } => return Err(only_insert("CREATE")),
            GraphUpdateOperation::Drop { .. } => return Err(only_insert("DROP")),
        };
        for quad in insert {
            match &quad.graph_name {
                GraphNamePattern::NamedNode(graph)
                    if graph.as_str() == NEXT_GRAPH || graph.as_str() == COUNTS_GRAPH => {}
                GraphNamePattern::NamedNode(graph) if PROTECTED.contains(&graph.as_str()) => {
                    return Err(refuse(format!(
                        "a rule may not write into <{}>: expected INSERT {{ GRAPH afford:next {{ ... }} }}",
                        graph.as_str()
                    )));
                }
                _ => {
                    return Err(refuse(
                        "a rule must write into GRAPH afford:next: expected INSERT { GRAPH afford:next { ... } }"
                            .to_owned(),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// The counts (counts graph) of the subjects of `marks`, as the transaction sees them.
fn counts_of(transaction: &Transaction<'_>, marks: &[Triple]) -> Result<Vec<Quad>, StoreError> {
    let counts = Graph::Counts.node();
    let mut found = Vec::new();
    for mark in marks {
        for quad in transaction.quads_for_pattern(
            Some(mark.subject.as_ref()),
            None,
            None,
            Some(GraphNameRef::NamedNode(counts.as_ref())),
        ) {
            found.push(quad?);
        }
    }
    Ok(found)
}

mod trigger;
use trigger::{fires, trigger_of};

#[cfg(test)]
mod saturation_tests;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_rules_load_in_order() {
        let rules = RuleSet::load(&QuerySource::embedded()).unwrap();
        let names = rules.names();
        assert_eq!(names.len(), 8);
        assert!(names[0].ends_with("10_object_type_index.ru"));
        assert!(names[6].ends_with("70_diagnosis.ru"));
        assert!(names[7].ends_with("80_attempt_counts.ru"));
    }

    #[test]
    fn a_rule_that_writes_into_the_ontology_is_refused() {
        let text = "PREFIX afford: <https://w3id.org/afford/graph/>\n\
                    INSERT { GRAPH afford:ontology { ?s ?p ?o } } WHERE { GRAPH afford:delta { ?s ?p ?o } }";
        let update = Update::parse("bad.ru", text).unwrap();
        let error = check_rule(&update).unwrap_err().to_string();
        assert!(error.starts_with("bad.ru:"), "{error}");
        assert!(error.contains("may not write into"), "{error}");
    }

    #[test]
    fn triggers_are_read_from_the_rule_algebra() {
        let rules = RuleSet::load(&QuerySource::embedded()).unwrap();
        let iri = |s: &str| NamedNode::new_unchecked(s);
        let rdfs = |l: &str| iri(&format!("{}{l}", crate::ontology::vocab::RDFS));
        let owl = |l: &str| iri(&format!("{}{l}", crate::ontology::vocab::OWL));
        // 60: the affords restriction of an attempt, all three predicates new together.
        assert_eq!(
            rules.triggers(5),
            vec![&Trigger {
                predicates: vec![rdfs("subClassOf"), owl("onProperty"), owl("someValuesFrom")],
                joins: vec![],
                analysed: true,
            }]
        );
        // 30: a variable predicate, joined with `?property owl:inverseOf ?inverse`.
        let inverse = rules.triggers(2);
        assert_eq!(inverse.len(), 1);
        assert!(inverse[0].predicates.is_empty());
        assert_eq!(inverse[0].joins, vec![(owl("inverseOf"), true)]);
    }

    #[test]
    fn a_delta_pattern_under_optional_makes_no_claim() {
        let text = "PREFIX afford: <https://w3id.org/afford/graph/>\n\
                    INSERT { GRAPH afford:next { ?s <urn:p> ?o } } WHERE { ?s <urn:q> ?o \
                    OPTIONAL { GRAPH afford:delta { ?s <urn:r> ?o } } }";
        let update = Update::parse("optional.ru", text).unwrap();
        let steps = steps(&update).unwrap();
        assert!(!steps[0].trigger.analysed);
    }

    #[test]
    fn a_rule_that_writes_into_any_protected_graph_is_refused() {
        for graph in PROTECTED {
            let text = format!(
                "INSERT {{ GRAPH <{graph}> {{ ?s ?p ?o }} }} WHERE {{ GRAPH <{DELTA_GRAPH}> {{ ?s ?p ?o }} }}"
            );
            let update = Update::parse("bad.ru", &text).unwrap();
            let error = check_rule(&update).unwrap_err();
            assert_eq!(
                error.to_string(),
                format!(
                    "bad.ru: a rule may not write into <{graph}>: expected INSERT {{ GRAPH afford:next {{ ... }} }}"
                )
            );
            assert!(crate::Error::from(error).is_bad_input());
        }
        // The default graph is not `next` either.
        let update = Update::parse("bad.ru", "INSERT { ?s ?p ?o } WHERE { ?s ?p ?o }").unwrap();
        assert!(
            check_rule(&update)
                .unwrap_err()
                .to_string()
                .contains("a rule must write into GRAPH afford:next")
        );
    }

    #[test]
    fn a_rule_that_deletes_is_refused() {
        let text = "DELETE WHERE { ?s ?p ?o }";
        let update = Update::parse("delete.ru", text).unwrap();
        assert_eq!(
            check_rule(&update).unwrap_err().to_string(),
            format!(
                "delete.ru: a rule may DELETE only from GRAPH afford:counts (<{COUNTS_GRAPH}>); found DELETE outside it"
            )
        );
        let text = format!(
            "DELETE {{ GRAPH <{}> {{ ?s ?p ?o }} }} WHERE {{ GRAPH <{DELTA_GRAPH}> {{ ?s ?p ?o }} }}",
            crate::ontology::vocab::INFERRED_GRAPH
        );
        let update = Update::parse("delete.ru", &text).unwrap();
        assert!(
            check_rule(&update)
                .unwrap_err()
                .to_string()
                .contains("found DELETE in <https://w3id.org/afford/graph/inferred>")
        );
    }

    #[test]
    fn a_rule_may_replace_counts() {
        let rules = RuleSet::load(&QuerySource::embedded()).unwrap();
        let counts = rules.triggers(7);
        assert_eq!(counts.len(), 1);
        assert_eq!(
            counts[0].predicates,
            vec![NamedNode::new_unchecked(format!(
                "{}newAttempt",
                crate::ontology::vocab::GRASPING
            ))]
        );
        assert!(counts[0].analysed);
    }
}
