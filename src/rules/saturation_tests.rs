//! The rules proven equal three ways over random attempt sequences: the inferred graph built
//! attempt by attempt (as an experiment builds it, triggers deciding which operations run) equals
//! the same run with every trigger forced on, and equals the rules run from scratch on the final
//! learned graph. A trigger that skips an operation which could match, or a rule whose
//! conclusion depends on the order attempts came in, makes the graphs differ.

use super::RuleSet;
use crate::domain::{Grasp, Outcome};
use crate::knowledge::KnowledgeWriter;
use crate::ontology::vocab::{GRASPING, OBJECTS, RDF, RDFS};
use crate::store::queries::QuerySource;
use crate::store::{Graph, KnowledgeStore};
use oxigraph::model::{GraphNameRef, NamedNode, Triple};
use rand::SeedableRng;
use rand::prelude::*;
use rand::rngs::StdRng;
use std::collections::BTreeMap;

/// Random sequences; each has 1 to `LONGEST` attempts, on objects of random shape and size.
const SEQUENCES: u64 = 50;
const LONGEST: usize = 20;

fn iri(namespace: &str, local: &str) -> NamedNode {
    NamedNode::new_unchecked(format!("{namespace}{local}"))
}

fn rules() -> RuleSet {
    RuleSet::load(&QuerySource::embedded()).unwrap()
}

/// A store holding the embedded ontology, nothing learned.
fn ontology_store() -> KnowledgeStore {
    let store = KnowledgeStore::new();
    store
        .load_documents(
            &crate::ontology::load::embedded_documents(),
            Graph::Ontology,
        )
        .unwrap();
    super::entail(&store, &QuerySource::embedded(), &[Graph::Ontology]).unwrap();
    store
}

/// A graph's quads as sorted text: the comparison is of sets, whatever the store's order.
fn quads(store: &KnowledgeStore, graph: Graph) -> Vec<String> {
    let node = graph.node();
    let mut quads: Vec<String> = store
        .oxigraph()
        .quads_for_pattern(
            None,
            None,
            None,
            Some(GraphNameRef::NamedNode(node.as_ref())),
        )
        .map(|quad| quad.unwrap().to_string())
        .collect();
    quads.sort();
    quads
}

/// A lab object asserted in the learned graph, as a knowledge base a user wrote may hold one:
/// it exercises the rules that read objects (class membership from a new object, inverses).
fn object_triples(number: usize, class: &str, shape: &NamedNode, size: &NamedNode) -> Vec<Triple> {
    let object = iri(OBJECTS, &format!("extra-{number}"));
    vec![
        Triple::new(object.clone(), iri(RDF, "type"), iri(GRASPING, class)),
        Triple::new(object.clone(), iri(GRASPING, "hasShape"), shape.clone()),
        Triple::new(object, iri(GRASPING, "hasSize"), size.clone()),
    ]
}

/// One random sequence, recorded attempt by attempt twice (triggers as shipped, and forced on)
/// and saturated from scratch twice; returns the inferred graph after asserting all four agree.
fn run_sequence(seed: u64) -> Vec<String> {
    let mut rng = StdRng::seed_from_u64(seed);
    let shapes = ["cylinder", "box", "complex"].map(|s| iri(GRASPING, s));
    let sizes = ["small", "medium", "large"].map(|s| iri(GRASPING, s));
    let classes = ["Coke", "SaltBox", "Homer"];
    let stores = [ontology_store(), ontology_store()];
    let mut writers = [
        KnowledgeWriter::new(rules()),
        KnowledgeWriter::new(rules().with_every_trigger()),
    ];
    let mut object_rules = [rules(), rules().with_every_trigger()];
    let attempts = rng.random_range(1..=LONGEST);
    for number in 0..attempts {
        let shape = shapes.choose(&mut rng).unwrap();
        let size = sizes.choose(&mut rng).unwrap();
        // One step in six asserts an object instead of recording an attempt.
        if rng.random_range(0..6) == 0 {
            let triples = object_triples(number, classes.choose(&mut rng).unwrap(), shape, size);
            for (store, rules) in stores.iter().zip(object_rules.iter_mut()) {
                // As knowledge loaded beside the ontology: what it entails first, then the rules.
                RuleSet::load_entailment(&QuerySource::embedded())
                    .unwrap()
                    .insert_and_saturate(store, &triples, Graph::Learned)
                    .unwrap();
                rules
                    .insert_and_saturate(store, &triples, Graph::Learned)
                    .unwrap();
            }
            continue;
        }
        let grasp = *Grasp::ALL.choose(&mut rng).unwrap();
        let outcome = *Outcome::ALL.choose(&mut rng).unwrap();
        for (store, writer) in stores.iter().zip(writers.iter_mut()) {
            writer.record(store, shape, size, grasp, outcome).unwrap();
        }
    }
    let learned = quads(&stores[0], Graph::Learned);
    assert_eq!(
        learned,
        quads(&stores[1], Graph::Learned),
        "sequence {seed}"
    );
    assert!(!learned.is_empty(), "sequence {seed}: nothing learned");
    let incremental = quads(&stores[0], Graph::Inferred);
    assert!(!incremental.is_empty(), "sequence {seed}: nothing inferred");
    assert_same(
        seed,
        "every trigger forced on",
        &incremental,
        &quads(&stores[1], Graph::Inferred),
    );
    for (name, mut rules) in [
        ("from scratch", rules()),
        (
            "from scratch, every trigger on",
            rules().with_every_trigger(),
        ),
    ] {
        let scratch = ontology_store();
        scratch
            .insert_triples(
                &stores[0].triples(&[Graph::Learned]).unwrap(),
                Graph::Learned,
            )
            .unwrap();
        super::entail(&scratch, &QuerySource::embedded(), &[Graph::Learned]).unwrap();
        rules.saturate_graphs(&scratch, &[Graph::Learned]).unwrap();
        assert_same(seed, name, &incremental, &quads(&scratch, Graph::Inferred));
    }
    incremental
}

fn assert_same(seed: u64, other: &str, incremental: &[String], found: &[String]) {
    let only = |a: &[String], b: &[String]| -> Vec<String> {
        a.iter().filter(|q| !b.contains(q)).cloned().collect()
    };
    assert!(
        incremental == found,
        "sequence {seed}: attempt by attempt and {other} differ\nonly attempt by attempt: {:#?}\n\
         only {other}: {:#?}",
        only(incremental, found),
        only(found, incremental)
    );
}

/// The family of an inferred quad: its predicate, or the class for memberships and subclasses.
fn family(quad: &str) -> String {
    let parts: Vec<&str> = quad.split(' ').collect();
    let predicate = parts[1];
    if predicate == format!("<{RDFS}subClassOf>") {
        format!("subClassOf {}", parts[2])
    } else if predicate == format!("<{RDF}type>") {
        "membership".to_owned()
    } else if let Some(local) = predicate.strip_prefix(&format!("<{GRASPING}")) {
        local.trim_end_matches('>').to_owned()
    } else {
        predicate.to_owned()
    }
}

#[test]
fn attempt_by_attempt_equals_every_trigger_on_and_from_scratch() {
    let mut families: BTreeMap<String, usize> = BTreeMap::new();
    for seed in 0..SEQUENCES {
        for quad in run_sequence(seed) {
            *families.entry(family(&quad)).or_default() += 1;
        }
    }
    // Every rule family concluded something somewhere, so no comparison was of empty sets.
    let expected = [
        "typeShape",
        "typeSize",
        "membership",
        "isShapeOf",
        "isSizeOf",
        "actionRegion",
        "actionForce",
        "actionOutcome",
        &format!("subClassOf <{GRASPING}SuccessfulAction>"),
        &format!("subClassOf <{GRASPING}FailedAction>"),
        "affordsAction",
        "remedy",
    ];
    for name in expected {
        assert!(
            families.get(name).copied().unwrap_or(0) > 0,
            "no {name} inferred in {SEQUENCES} sequences: {families:?}"
        );
    }
    assert_eq!(
        families.len(),
        expected.len(),
        "an inferred family the test does not know: {families:?}"
    );
}
