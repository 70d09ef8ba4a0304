use super::*;
use crate::domain::{Force, Region};
use crate::policy::ontology::OntologyPolicy;
use crate::store::queries::QuerySource;
use crate::store::{Answer, Query};

fn g(local: &str) -> NamedNode {
    iri(GRASPING, local)
}

fn setup() -> (KnowledgeStore, KnowledgeWriter, OntologyPolicy) {
    let (store, writer) = empty_for_tests();
    let policy = OntologyPolicy::new(&QuerySource::embedded(), false).unwrap();
    (store, writer, policy)
}

fn ask(store: &KnowledgeStore, pattern: &str) -> bool {
    let text = format!(
        "PREFIX g: <{GRASPING}> PREFIX kb: <{LEARNED}> PREFIX obj: <https://w3id.org/afford/objects#> \
         PREFIX rdfs: <{RDFS}> ASK {{ GRAPH <https://w3id.org/afford/graph/inferred> {{ {pattern} }} }}"
    );
    match store
        .run(&Query::parse("test", &text).unwrap(), &[])
        .unwrap()
    {
        Answer::Boolean(value) => value,
        _ => unreachable!(),
    }
}

#[test]
fn perceiving_adds_a_type_and_classifies_the_objects() {
    let (store, mut writer, _) = setup();
    let node = writer
        .perceive(&store, &g("cylinder"), &g("small"))
        .unwrap();
    assert_eq!(node.as_str(), format!("{LEARNED}CylinderSmall"));
    assert!(ask(
        &store,
        "kb:CylinderSmall g:typeShape g:cylinder ; g:typeSize g:small"
    ));
    assert!(ask(&store, "obj:coke-small a kb:CylinderSmall"));
    assert!(!ask(&store, "obj:coke-medium a kb:CylinderSmall"));
    // Perceiving again adds nothing.
    let before = store.len(Graph::Learned).unwrap();
    writer
        .perceive(&store, &g("cylinder"), &g("small"))
        .unwrap();
    assert_eq!(store.len(Graph::Learned).unwrap(), before);
}

#[test]
fn an_attempt_is_indexed_by_the_rules() {
    let (store, mut writer, _) = setup();
    let grasp = Grasp::new(Region::Top, Force::Medium);
    let recorded = writer
        .record(&store, &g("cylinder"), &g("small"), grasp, Outcome::Success)
        .unwrap();
    assert_eq!(
        recorded.action.as_str(),
        format!("{LEARNED}CylinderSmall-top-mediumForce-success")
    );
    assert!(ask(
        &store,
        "kb:CylinderSmall-top-mediumForce-success g:actionRegion g:top ; \
         g:actionForce g:mediumForce ; g:actionOutcome g:success ; \
         rdfs:subClassOf g:SuccessfulAction"
    ));
    assert!(ask(
        &store,
        "kb:CylinderSmall g:affordsAction kb:CylinderSmall-top-mediumForce-success"
    ));
    assert!(recorded.saturation.rounds >= 2);
    let failed = writer
        .record(
            &store,
            &g("cylinder"),
            &g("small"),
            Grasp::new(Region::Bottom, Force::Large),
            Outcome::PositionError,
        )
        .unwrap();
    let name = "CylinderSmall-bottom-largeForce-positionError";
    assert_eq!(failed.action.as_str(), format!("{LEARNED}{name}"));
    assert!(ask(
        &store,
        &format!("kb:{name} rdfs:subClassOf g:FailedAction")
    ));
    assert!(!ask(
        &store,
        &format!("kb:{name} rdfs:subClassOf g:SuccessfulAction")
    ));
}

fn count_of(store: &KnowledgeStore, action: &NamedNode) -> Vec<Term> {
    store
        .triples(&[Graph::Counts])
        .unwrap()
        .into_iter()
        .filter(|t| t.subject == NamedOrBlankNode::from(action.clone()))
        .map(|t| t.object)
        .collect()
}

#[test]
fn attempts_of_one_action_are_counted_not_written_again() {
    let (store, mut writer, _) = setup();
    let grasp = Grasp::new(Region::Top, Force::Medium);
    let cylinder = (g("cylinder"), g("small"));
    let first = writer
        .record(&store, &cylinder.0, &cylinder.1, grasp, Outcome::Success)
        .unwrap();
    assert!(first.new_action);
    let (learned, inferred) = (
        store.len(Graph::Learned).unwrap(),
        store.len(Graph::Inferred).unwrap(),
    );
    for _ in 0..4 {
        let again = writer
            .record(&store, &cylinder.0, &cylinder.1, grasp, Outcome::Success)
            .unwrap();
        assert!(!again.new_action);
        assert_eq!(again.action, first.action);
    }
    // The learned and inferred graphs stand still; one count, replaced, says 5.
    assert_eq!(store.len(Graph::Learned).unwrap(), learned);
    assert_eq!(store.len(Graph::Inferred).unwrap(), inferred);
    assert_eq!(
        count_of(&store, &first.action),
        vec![Term::from(Literal::from(5_i64))]
    );
    assert_eq!(writer.attempts(), 5);
    // Nothing is left in the delta: the mark lives there for one round only.
    assert_eq!(
        store
            .oxigraph()
            .quads_for_pattern(
                None,
                None,
                None,
                Some(
                    NamedNode::new_unchecked(crate::rules::DELTA_GRAPH)
                        .as_ref()
                        .into()
                )
            )
            .count(),
        0
    );
    // A compacted store holds the same quads.
    let compacted = store.compacted().unwrap();
    let quads = |s: &KnowledgeStore| {
        let mut all: Vec<String> = s
            .oxigraph()
            .iter()
            .map(|q| q.unwrap().to_string())
            .collect();
        all.sort();
        all
    };
    assert_eq!(quads(&compacted), quads(&store));
}

#[test]
fn the_papers_reading_writes_a_class_per_attempt_counted_once() {
    let (store, writer) = empty_for_tests();
    let mut writer = writer.class_per_attempt(true);
    let grasp = Grasp::new(Region::Top, Force::Medium);
    for number in 1..=2 {
        let recorded = writer
            .record(&store, &g("cylinder"), &g("small"), grasp, Outcome::Success)
            .unwrap();
        assert_eq!(
            recorded.action.as_str(),
            format!("{LEARNED}Attempt{number:05}")
        );
        assert_eq!(
            count_of(&store, &recorded.action),
            vec![Term::from(Literal::from(1_i64))]
        );
    }
}

#[test]
fn evidence_follows_the_papers_sets() {
    let (store, mut writer, policy) = setup();
    let top_medium = Grasp::new(Region::Top, Force::Medium);
    let bottom_large = Grasp::new(Region::Bottom, Force::Large);
    let above_small = Grasp::new(Region::Above, Force::Small);
    writer
        .record(
            &store,
            &g("cylinder"),
            &g("small"),
            top_medium,
            Outcome::Success,
        )
        .unwrap();
    writer
        .record(
            &store,
            &g("cylinder"),
            &g("small"),
            bottom_large,
            Outcome::PositionError,
        )
        .unwrap();
    writer
        .record(
            &store,
            &g("box"),
            &g("medium"),
            above_small,
            Outcome::Success,
        )
        .unwrap();
    let evidence = |shape: &str, size: &str, writer: &mut KnowledgeWriter| {
        writer.perceive(&store, &g(shape), &g(size)).unwrap();
        policy
            .evidence(&store, &g(shape).into(), &g(size).into())
            .unwrap()
    };
    let same = evidence("cylinder", "small", &mut writer);
    assert_eq!(
        same.known.iter().copied().collect::<Vec<_>>(),
        vec![top_medium]
    );
    assert_eq!(
        same.failed.iter().copied().collect::<Vec<_>>(),
        vec![bottom_large]
    );
    // A new cylinder of another size: actionShape only.
    let shape_only = evidence("cylinder", "medium", &mut writer);
    assert!(shape_only.known.is_empty());
    assert_eq!(
        shape_only.shape.iter().copied().collect::<Vec<_>>(),
        vec![top_medium]
    );
    assert!(shape_only.size.contains(&above_small));
    // A small box: actionSize from the small cylinder.
    let size_only = evidence("box", "small", &mut writer);
    assert_eq!(
        size_only.size.iter().copied().collect::<Vec<_>>(),
        vec![top_medium]
    );
    assert!(size_only.shape.contains(&above_small));
}

#[test]
fn resume_continues_numbering_and_types() {
    let (store, mut writer, _) = setup();
    for _ in 0..2 {
        writer
            .record(
                &store,
                &g("box"),
                &g("large"),
                Grasp::new(Region::Middle, Force::Large),
                Outcome::Success,
            )
            .unwrap();
    }
    let resumed = KnowledgeWriter::resume(writer.rules().clone(), &store).unwrap();
    assert_eq!(resumed.attempts(), 2);
    assert_eq!(resumed.actions.len(), 1);
    // Without its count, the knowledge base is refused.
    store.clear(Graph::Counts).unwrap();
    let error = KnowledgeWriter::resume(writer.rules().clone(), &store)
        .err()
        .unwrap()
        .to_string();
    assert!(error.contains("has no g:attemptCount"), "{error}");
    assert_eq!(
        resumed
            .object_type(&g("box"), &g("large"))
            .map(|n| n.as_str().to_owned()),
        Some(format!("{LEARNED}BoxLarge"))
    );
}
