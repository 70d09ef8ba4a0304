//! Approach II (paper, Section III.A): the ontological policy.
//!
//! Known successful actions of the perceived object type, picked at random; else a guess from the
//! successful actions of object types of the same size and shape: actionSize ∩ actionShape, else
//! actionShape, else actionSize; else an untried grasp at random. A grasp that already failed on
//! this object type is not picked again, unless `literal` is set (the paper as written, which in a
//! deterministic world can repeat a failing grasp until the attempt cap).

use super::{Choice, Policy, Situation, force_of, region_of};
use crate::domain::Grasp;
use crate::error::Error;
use crate::store::queries::QuerySource;
use crate::store::{KnowledgeStore, Query};
use oxigraph::model::Term;
use rand::prelude::*;
use rand::rngs::StdRng;
use std::collections::BTreeSet;

/// The sets the evidence query returns for one object type.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Evidence {
    /// Successful grasps of the object type itself.
    pub known: BTreeSet<Grasp>,
    /// Successful grasps of object types of the same size (actionSize).
    pub size: BTreeSet<Grasp>,
    /// Successful grasps of object types of the same shape (actionShape).
    pub shape: BTreeSet<Grasp>,
    /// Grasps that failed on the object type itself.
    pub failed: BTreeSet<Grasp>,
    /// Recorded attempts on object types sharing the object's shape or size (how thick the
    /// evidence is, for the hybrid policy's switch).
    pub related_attempts: usize,
}

/// The ontology approach.
#[derive(Clone)]
pub struct OntologyPolicy {
    evidence_query: Query,
    /// Read the paper literally: do not exclude grasps that failed on this object type.
    pub literal: bool,
}

impl OntologyPolicy {
    /// The policy with queries/policy/ontology_evidence.rq.
    pub fn new(queries: &QuerySource, literal: bool) -> Result<Self, Error> {
        Ok(OntologyPolicy {
            evidence_query: queries.query("policy/ontology_evidence.rq")?,
            literal,
        })
    }

    /// What the store knows for an object of this shape and size.
    pub fn evidence(
        &self,
        store: &KnowledgeStore,
        shape: &Term,
        size: &Term,
    ) -> Result<Evidence, Error> {
        let solutions = store.select(
            &self.evidence_query,
            &[("shape", shape.clone()), ("size", size.clone())],
        )?;
        let mut evidence = Evidence::default();
        let flag = |row: &oxigraph::sparql::QuerySolution, name: &str| matches!(row.get(name), Some(Term::Literal(l)) if l.value() == "true");
        for row in &solutions.rows {
            let (Some(region), Some(force)) = (
                row.get("region").and_then(region_of),
                row.get("force").and_then(force_of),
            ) else {
                continue;
            };
            let grasp = Grasp::new(region, force);
            let success = flag(row, "success");
            if flag(row, "sameShape") || flag(row, "sameSize") {
                evidence.related_attempts += 1;
            }
            if success && flag(row, "sameType") {
                evidence.known.insert(grasp);
            }
            if success && flag(row, "sameSize") {
                evidence.size.insert(grasp);
            }
            if success && flag(row, "sameShape") {
                evidence.shape.insert(grasp);
            }
            if !success && flag(row, "sameType") {
                evidence.failed.insert(grasp);
            }
        }
        Ok(evidence)
    }
}

/// The paper's decision over the evidence: which set to pick from, and the candidates.
pub fn decide(evidence: &Evidence, literal: bool) -> (&'static str, Vec<Grasp>) {
    let allowed = |g: &Grasp| literal || !evidence.failed.contains(g);
    let pick =
        |set: &BTreeSet<Grasp>| -> Vec<Grasp> { set.iter().copied().filter(allowed).collect() };
    let known = pick(&evidence.known);
    if !known.is_empty() {
        return ("known successful action of this object type", known);
    }
    let both: BTreeSet<Grasp> = evidence
        .size
        .intersection(&evidence.shape)
        .copied()
        .collect();
    let steps: [(&'static str, Vec<Grasp>); 3] = [
        ("actionSize ∩ actionShape", pick(&both)),
        (
            "actionShape: successful on an object of the same shape",
            pick(&evidence.shape),
        ),
        (
            "actionSize: successful on an object of the same size",
            pick(&evidence.size),
        ),
    ];
    for (reason, candidates) in steps {
        if !candidates.is_empty() {
            return (reason, candidates);
        }
    }
    let untried: Vec<Grasp> = Grasp::ALL.into_iter().filter(allowed).collect();
    if untried.is_empty() {
        ("every grasp failed: random", Grasp::ALL.to_vec())
    } else {
        ("no evidence: an untried grasp at random", untried)
    }
}

impl Policy for OntologyPolicy {
    fn name(&self) -> String {
        if self.literal {
            "ontology (literal)".to_owned()
        } else {
            "ontology".to_owned()
        }
    }

    fn choose(&mut self, situation: &Situation<'_>, rng: &mut StdRng) -> Result<Choice, Error> {
        let shape = Term::from(situation.object.shape.clone());
        let size = Term::from(situation.object.size.clone());
        let evidence = self.evidence(situation.store, &shape, &size)?;
        let (reason, candidates) = decide(&evidence, self.literal);
        let grasp = *candidates.choose(rng).expect("never empty");
        Ok(Choice {
            grasp,
            reason: format!("{reason} ({} candidate(s))", candidates.len()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::{Force, Region};

    fn g(region: Region, force: Force) -> Grasp {
        Grasp::new(region, force)
    }

    #[test]
    fn known_success_wins() {
        let mut evidence = Evidence::default();
        evidence.known.insert(g(Region::Top, Force::Large));
        evidence.shape.insert(g(Region::Middle, Force::Small));
        let (reason, candidates) = decide(&evidence, false);
        assert!(reason.starts_with("known"));
        assert_eq!(candidates, vec![g(Region::Top, Force::Large)]);
    }

    #[test]
    fn intersection_before_shape_before_size() {
        let mut evidence = Evidence::default();
        evidence.shape.insert(g(Region::Middle, Force::Small));
        evidence.shape.insert(g(Region::Top, Force::Small));
        evidence.size.insert(g(Region::Top, Force::Small));
        evidence.size.insert(g(Region::Above, Force::Large));
        assert_eq!(
            decide(&evidence, false).1,
            vec![g(Region::Top, Force::Small)]
        );
        evidence.size.remove(&g(Region::Top, Force::Small));
        assert_eq!(
            decide(&evidence, false).1,
            vec![
                g(Region::Middle, Force::Small),
                g(Region::Top, Force::Small)
            ]
        );
        evidence.shape.clear();
        assert_eq!(
            decide(&evidence, false).1,
            vec![g(Region::Above, Force::Large)]
        );
    }

    #[test]
    fn failed_grasps_are_excluded_unless_literal() {
        let mut evidence = Evidence::default();
        evidence.shape.insert(g(Region::Middle, Force::Small));
        evidence.failed.insert(g(Region::Middle, Force::Small));
        let (reason, candidates) = decide(&evidence, false);
        assert!(reason.starts_with("no evidence"));
        assert_eq!(candidates.len(), 15);
        assert_eq!(
            decide(&evidence, true).1,
            vec![g(Region::Middle, Force::Small)]
        );
    }
}
