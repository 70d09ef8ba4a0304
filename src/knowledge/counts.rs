//! Attempt counts: how many recorded attempts each learned action class stands for
//! (`A g:attemptCount n`, in the counts graph, kept by queries/rules/80_attempt_counts.ru).
//!
//! A saved knowledge base carries its counts beside its classes; reading one back, every action
//! class must have exactly one count, a positive integer. A missing or malformed count is an
//! error, never zero: the policies would weigh the evidence wrongly without a word.

use crate::ontology::load::Document;
use crate::ontology::vocab::{GRASPING, LEARNED, RDFS, XSD};
use crate::store::{Graph, KnowledgeStore, StoreError};
use oxigraph::model::{Literal, NamedNode, NamedOrBlankNode, Term, Triple};
use std::collections::BTreeMap;

/// `g:attemptCount`.
pub fn attempt_count() -> NamedNode {
    NamedNode::new_unchecked(format!("{GRASPING}attemptCount"))
}

/// `g:newAttempt`: the mark of one attempt, in its first round's delta only.
pub fn new_attempt() -> NamedNode {
    NamedNode::new_unchecked(format!("{GRASPING}newAttempt"))
}

/// The mark the writer puts in the delta for one attempt of `action`.
pub fn mark(action: &NamedNode) -> Triple {
    Triple::new(action.clone(), new_attempt(), Literal::from(true))
}

/// Whether a triple is a count (it belongs in the counts graph).
pub fn is_count(triple: &Triple) -> bool {
    triple.predicate.as_str() == attempt_count().as_str()
}

/// The learned action classes of `triples` (`A rdfs:subClassOf g:Grasp`, A a learned IRI) with
/// their counts, each checked: one count per action, a positive xsd:integer, and no count on
/// anything else. `source_name` names where the triples came from, for the error.
pub fn read(triples: &[Triple], source_name: &str) -> Result<BTreeMap<NamedNode, u64>, StoreError> {
    let sub_class_of = format!("{RDFS}subClassOf");
    let grasp = Term::NamedNode(NamedNode::new_unchecked(format!("{GRASPING}Grasp")));
    let count = attempt_count();
    let refuse = |message: String| StoreError::Knowledge {
        source_name: source_name.to_owned(),
        message,
    };
    let mut actions: BTreeMap<NamedNode, Option<u64>> = BTreeMap::new();
    for triple in triples {
        if let NamedOrBlankNode::NamedNode(subject) = &triple.subject
            && subject.as_str().starts_with(LEARNED)
            && triple.predicate.as_str() == sub_class_of
            && triple.object == grasp
        {
            actions.entry(subject.clone()).or_insert(None);
        }
    }
    for triple in triples.iter().filter(|t| t.predicate == count) {
        let NamedOrBlankNode::NamedNode(subject) = &triple.subject else {
            return Err(refuse(format!(
                "g:attemptCount on a blank node ({}): expected it on a learned action class",
                triple.subject
            )));
        };
        let Some(slot) = actions.get_mut(subject) else {
            return Err(refuse(format!(
                "<{}> has a g:attemptCount but is no learned action class (expected A rdfs:subClassOf g:Grasp)",
                subject.as_str()
            )));
        };
        let value = match &triple.object {
            Term::Literal(literal) if literal.datatype().as_str() == format!("{XSD}integer") => {
                literal.value().parse::<u64>().ok().filter(|n| *n > 0)
            }
            _ => None,
        };
        let Some(value) = value else {
            return Err(refuse(format!(
                "<{}> g:attemptCount {}: expected a positive xsd:integer",
                subject.as_str(),
                triple.object
            )));
        };
        if slot.replace(value).is_some() {
            return Err(refuse(format!(
                "<{}> has more than one g:attemptCount: expected one",
                subject.as_str()
            )));
        }
    }
    actions
        .into_iter()
        .map(|(action, count)| match count {
            Some(count) => Ok((action, count)),
            None => Err(refuse(format!(
                "<{}> has no g:attemptCount: expected how many attempts the action stands for (a positive xsd:integer)",
                action.as_str()
            ))),
        })
        .collect()
}

/// Saved knowledge into `store`: the learned graph, and its attempt counts (`g:attemptCount`)
/// into the counts graph, in one transaction; each document's counts are checked first
/// ([`read`]): a missing or malformed count loads nothing.
pub fn load(store: &KnowledgeStore, documents: &[Document]) -> Result<(), StoreError> {
    for document in documents {
        read(&document.triples, &document.source_name)?;
    }
    store.load_routed(documents, &|triple| {
        if is_count(triple) {
            Graph::Counts
        } else {
            Graph::Learned
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn action(local: &str) -> NamedNode {
        NamedNode::new_unchecked(format!("{LEARNED}{local}"))
    }

    fn class(local: &str) -> Triple {
        Triple::new(
            action(local),
            NamedNode::new_unchecked(format!("{RDFS}subClassOf")),
            NamedNode::new_unchecked(format!("{GRASPING}Grasp")),
        )
    }

    fn counted(local: &str, value: Literal) -> Triple {
        Triple::new(action(local), attempt_count(), value)
    }

    #[test]
    fn counts_are_read_per_action() {
        let triples = vec![
            class("A"),
            counted("A", Literal::from(3_i64)),
            class("B"),
            counted("B", Literal::from(1_i64)),
        ];
        let read = read(&triples, "kb.ttl").unwrap();
        assert_eq!(read.values().copied().collect::<Vec<_>>(), vec![3, 1]);
    }

    #[test]
    fn a_missing_or_malformed_count_is_an_error() {
        let missing = read(&[class("A")], "kb.ttl").unwrap_err().to_string();
        assert_eq!(
            missing,
            format!(
                "kb.ttl: <{LEARNED}A> has no g:attemptCount: expected how many attempts the action stands for (a positive xsd:integer)"
            )
        );
        for bad in [
            Literal::from(0_i64),
            Literal::from(-2_i64),
            Literal::new_simple_literal("3"),
            Literal::from(2.5_f64),
        ] {
            let error = read(&[class("A"), counted("A", bad)], "kb.ttl")
                .unwrap_err()
                .to_string();
            assert!(error.contains("expected a positive xsd:integer"), "{error}");
        }
        let twice = vec![
            class("A"),
            counted("A", Literal::from(1_i64)),
            counted("A", Literal::from(2_i64)),
        ];
        assert!(
            read(&twice, "kb.ttl")
                .unwrap_err()
                .to_string()
                .contains("more than one")
        );
        let stray = read(&[counted("B", Literal::from(1_i64))], "kb.ttl")
            .unwrap_err()
            .to_string();
        assert!(stray.contains("is no learned action class"), "{stray}");
    }
}
