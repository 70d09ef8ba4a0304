//! All or nothing: a store is byte-identical before and after a load, a query or an update that
//! fails part way, compared as the whole store dumped as N-Quads.

use super::{Graph, KnowledgeStore, Query, StoreError, Update};
use crate::domain::{Force, Grasp, Outcome, Region};
use crate::knowledge::{KnowledgeWriter, empty_for_tests};
use crate::ontology::vocab::GRASPING;
use crate::rules::RuleSet;
use crate::store::queries::QuerySource;
use oxigraph::io::RdfFormat;
use oxigraph::model::NamedNode;

/// The whole store (every graph) as N-Quads.
fn dump(store: &KnowledgeStore) -> Vec<u8> {
    store
        .oxigraph()
        .dump_to_writer(RdfFormat::NQuads, Vec::new())
        .unwrap()
}

fn g(local: &str) -> NamedNode {
    NamedNode::new_unchecked(format!("{GRASPING}{local}"))
}

/// A store with the ontology and two recorded attempts, so every graph holds something.
fn store_with_knowledge() -> (KnowledgeStore, KnowledgeWriter) {
    let (store, mut writer) = empty_for_tests();
    for (grasp, outcome) in [
        (Grasp::new(Region::Top, Force::Medium), Outcome::Success),
        (Grasp::new(Region::Bottom, Force::Small), Outcome::LiftError),
    ] {
        writer
            .record(&store, &g("cylinder"), &g("small"), grasp, outcome)
            .unwrap();
    }
    for graph in [Graph::Ontology, Graph::Learned, Graph::Inferred] {
        assert!(store.len(graph).unwrap() > 0, "{graph:?} is empty");
    }
    (store, writer)
}

/// The shipped rules and, last, one whose evaluation fails (a SERVICE the store cannot call) after
/// the others have written their conclusions inside the transaction. A rules folder adds to the
/// embedded rules.
fn rules_that_fail_last() -> RuleSet {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("rules")).unwrap();
    std::fs::write(
        dir.path().join("rules/99_unreachable.ru"),
        "PREFIX afford: <https://w3id.org/afford/graph/>\n\
         INSERT { GRAPH afford:next { ?s ?p ?o } }\n\
         WHERE { GRAPH afford:delta { ?s ?p ?x } SERVICE <urn:afford:nowhere> { ?s ?p ?o } }\n",
    )
    .unwrap();
    let rules = RuleSet::load(&QuerySource::from_folder(dir.path())).unwrap();
    assert_eq!(rules.names().len(), 9, "{:?}", rules.names());
    rules
}

#[test]
fn a_failed_attempt_leaves_the_store_byte_identical() {
    let (store, writer) = store_with_knowledge();
    let before = dump(&store);
    let mut failing = KnowledgeWriter::resume(rules_that_fail_last(), &store).unwrap();
    assert_eq!(failing.attempts(), writer.attempts());
    // A new object type (perceive) and a new attempt on a known type: both refused whole.
    for (shape, size) in [("box", "large"), ("cylinder", "small")] {
        let error = failing
            .record(
                &store,
                &g(shape),
                &g(size),
                Grasp::new(Region::Above, Force::Large),
                Outcome::GraspError,
            )
            .unwrap_err();
        assert!(
            matches!(&error, StoreError::Evaluation { source_name, .. } if source_name.ends_with("99_unreachable.ru")),
            "{error}"
        );
        assert!(dump(&store) == before, "{shape} {size}: the store changed");
    }
    assert_eq!(failing.attempts(), writer.attempts(), "the count moved on");
}

#[test]
fn a_failed_load_of_knowledge_leaves_the_store_byte_identical() {
    // Loading a knowledge base runs the rules over it (as `--data` does): if they fail, the
    // inferred graph gets nothing.
    let (store, _) = store_with_knowledge();
    let before = dump(&store);
    let error = rules_that_fail_last()
        .saturate_graphs(&store, &[Graph::Learned])
        .unwrap_err();
    assert!(error.to_string().contains("99_unreachable.ru"), "{error}");
    assert!(dump(&store) == before, "the store changed");
}

#[test]
fn a_failed_update_leaves_the_store_byte_identical() {
    let (store, _) = store_with_knowledge();
    let before = dump(&store);
    let adds = Update::parse(
        "adds.ru",
        "INSERT DATA { GRAPH <https://w3id.org/afford/graph/learned> { <urn:a> <urn:b> <urn:c> } }",
    )
    .unwrap();
    let fails = Update::parse(
        "fails.ru",
        "INSERT { <urn:a> <urn:b> ?o } WHERE { SERVICE <urn:afford:nowhere> { ?s ?p ?o } }",
    )
    .unwrap();
    let error = store
        .apply_updates(&[adds.clone(), fails.clone()])
        .unwrap_err();
    assert!(error.to_string().starts_with("fails.ru: "), "{error}");
    assert!(
        dump(&store) == before,
        "apply_updates: the first update stayed"
    );
    assert!(store.update(&fails).is_err());
    assert!(dump(&store) == before, "update: the store changed");
    // The same updates without the failing one do change it: the comparison can see a change.
    store.apply_updates(&[adds]).unwrap();
    assert!(dump(&store) != before);
}

#[test]
fn a_failed_query_leaves_the_store_byte_identical() {
    let (store, _) = store_with_knowledge();
    let before = dump(&store);
    let query = Query::parse(
        "fails.rq",
        "SELECT * WHERE { ?s ?p ?o SERVICE <urn:afford:nowhere> { ?s ?p ?x } }",
    )
    .unwrap();
    let error = store.run(&query, &[]).err().expect("the query fails");
    assert!(error.to_string().starts_with("fails.rq: "), "{error}");
    assert!(dump(&store) == before, "the store changed");
}
