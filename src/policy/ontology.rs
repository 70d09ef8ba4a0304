//! Approach II (paper, Section III.A): the ontological policy.
//!
//! Known successful actions of the perceived object type, picked at random; else a guess from the
//! successful actions of object types of the same size and shape: actionSize ∩ actionShape, else
//! actionShape, else actionSize; else an untried grasp at random. A grasp that already failed on
//! this object type is not picked again, unless `literal` is set (the paper as written, which in a
//! deterministic world can repeat a failing grasp until the attempt cap).
//!
//! The cascade is [`cascade`]; the hybrid policy runs the same one over its own allowed grasps.

use super::evidence::{grasp_of, rows_about};
use super::{Choice, Explained, Policy, Situation};
use crate::domain::Grasp;
use crate::policy::PolicyError;
use crate::store::queries::QuerySource;
use crate::store::{KnowledgeStore, Query, StoreError};
use oxigraph::model::{NamedNode, Term};
use oxigraph::sparql::QuerySolution;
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

impl Evidence {
    /// actionSize ∩ actionShape.
    pub fn size_and_shape(&self) -> BTreeSet<Grasp> {
        self.size.intersection(&self.shape).copied().collect()
    }

    /// The sets from the rows of queries/policy/ontology_evidence.rq (rows without a grasp value
    /// are skipped); each row's ?attempts (its action's count) adds to the related attempts.
    fn from_rows(rows: &[QuerySolution], source_name: &str) -> Result<Evidence, StoreError> {
        let flag = |row: &QuerySolution, name: &str| matches!(row.get(name), Some(Term::Literal(l)) if l.value() == "true");
        let mut evidence = Evidence::default();
        for row in rows {
            let Some(grasp) = grasp_of(row) else {
                continue;
            };
            let success = flag(row, "success");
            let same_type = flag(row, "sameType");
            if flag(row, "sameShape") || flag(row, "sameSize") {
                let count = match row.get("attempts") {
                    Some(Term::Literal(literal)) => literal.value().parse::<usize>().ok(),
                    _ => None,
                };
                let Some(count) = count else {
                    return Err(StoreError::UnexpectedResult {
                        source_name: source_name.to_owned(),
                        message: format!(
                            "grasp {grasp}: expected a count in ?attempts, found {}",
                            row.get("attempts")
                                .map_or("nothing".to_owned(), Term::to_string)
                        ),
                    });
                };
                evidence.related_attempts += count;
            }
            let sets = [
                (success && same_type, &mut evidence.known),
                (success && flag(row, "sameSize"), &mut evidence.size),
                (success && flag(row, "sameShape"), &mut evidence.shape),
                (!success && same_type, &mut evidence.failed),
            ];
            for (holds, set) in sets {
                if holds {
                    set.insert(grasp);
                }
            }
        }
        Ok(evidence)
    }
}

/// Reads the ontology's evidence: queries/policy/ontology_evidence.rq with the object's shape and
/// size bound (the ontology and the hybrid policies both read it).
#[derive(Clone)]
pub struct EvidenceQuery {
    query: Query,
}

impl EvidenceQuery {
    /// The reader with queries/policy/ontology_evidence.rq.
    pub fn new(queries: &QuerySource) -> Result<Self, PolicyError> {
        Ok(EvidenceQuery {
            query: queries.query("policy/ontology_evidence.rq")?,
        })
    }

    /// What the store knows for an object of this shape and size.
    pub fn read(
        &self,
        store: &KnowledgeStore,
        shape: &NamedNode,
        size: &NamedNode,
    ) -> Result<Evidence, PolicyError> {
        let rows = rows_about(store, &self.query, shape, size, &[])?;
        Ok(Evidence::from_rows(&rows, &self.query.source_name)?)
    }
}

/// A step of the cascade: which set the candidates came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rung {
    /// Known successful grasps of the object type.
    Known,
    /// actionSize ∩ actionShape.
    SizeAndShape,
    /// actionShape: successful on an object type of the same shape.
    Shape,
    /// actionSize: successful on an object type of the same size.
    Size,
}

impl Rung {
    /// The set's short name (the paper's).
    pub fn name(self) -> &'static str {
        match self {
            Rung::Known => "known successful action of this object type",
            Rung::SizeAndShape => "actionSize ∩ actionShape",
            Rung::Shape => "actionShape",
            Rung::Size => "actionSize",
        }
    }

    /// The set's name and what it holds.
    pub fn description(self) -> &'static str {
        match self {
            Rung::Known => "known successful action of this object type",
            Rung::SizeAndShape => "actionSize ∩ actionShape",
            Rung::Shape => "actionShape: successful on an object of the same shape",
            Rung::Size => "actionSize: successful on an object of the same size",
        }
    }
}

/// The cascade over the evidence: the first rung with a grasp `allowed` lets through, and those
/// grasps in grasp order. With `guesses` false only known successes count (the hybrid's rule
/// once its evidence is thick).
pub fn cascade(
    evidence: &Evidence,
    allowed: impl Fn(&Grasp) -> bool,
    guesses: bool,
) -> Option<(Rung, Vec<Grasp>)> {
    let pick = |set: &BTreeSet<Grasp>| -> Vec<Grasp> {
        set.iter().copied().filter(|g| allowed(g)).collect()
    };
    let known = pick(&evidence.known);
    if !known.is_empty() {
        return Some((Rung::Known, known));
    }
    if !guesses {
        return None;
    }
    [
        (Rung::SizeAndShape, &evidence.size_and_shape()),
        (Rung::Shape, &evidence.shape),
        (Rung::Size, &evidence.size),
    ]
    .into_iter()
    .map(|(rung, set)| (rung, pick(set)))
    .find(|(_, candidates)| !candidates.is_empty())
}

/// Which rule of the ontology approach gave the candidates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Step {
    /// A rung of the cascade.
    Cascade(Rung),
    /// No evidence allows a grasp: an untried grasp at random.
    Untried,
    /// Every grasp failed on the object type: any grasp at random.
    EveryGraspFailed,
}

impl Step {
    /// Why, for people.
    pub fn description(self) -> &'static str {
        match self {
            Step::Cascade(rung) => rung.description(),
            Step::Untried => "no evidence: an untried grasp at random",
            Step::EveryGraspFailed => "every grasp failed: random",
        }
    }
}

/// The ontology approach's decision before the draw: the step and its candidates (never empty).
pub fn plan(evidence: &Evidence, literal: bool) -> (Step, Vec<Grasp>) {
    let allowed = |g: &Grasp| literal || !evidence.failed.contains(g);
    if let Some((rung, candidates)) = cascade(evidence, allowed, true) {
        return (Step::Cascade(rung), candidates);
    }
    let untried: Vec<Grasp> = Grasp::ALL.into_iter().filter(allowed).collect();
    if untried.is_empty() {
        (Step::EveryGraspFailed, Grasp::ALL.to_vec())
    } else {
        (Step::Untried, untried)
    }
}

/// The ontology approach's decision.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Decision {
    /// The rule that gave the candidates.
    pub step: Step,
    /// The grasps it allows, in grasp order.
    pub candidates: Vec<Grasp>,
    /// The one drawn.
    pub grasp: Grasp,
}

/// The decision over the evidence: [`plan`], then one grasp drawn uniformly from its candidates
/// (one draw from `rng`).
pub fn decide(evidence: &Evidence, literal: bool, rng: &mut StdRng) -> Decision {
    let (step, candidates) = plan(evidence, literal);
    let grasp = *candidates
        .choose(rng)
        .expect("plan never gives no candidate");
    Decision {
        step,
        candidates,
        grasp,
    }
}

/// What the ontology policy read and decided for one choice.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Explanation {
    /// The sets read from the store.
    pub evidence: Evidence,
    /// The decision over them.
    pub decision: Decision,
}

impl Explanation {
    /// The choice the policy makes.
    pub fn choice(&self) -> Choice {
        Choice {
            grasp: self.decision.grasp,
            reason: format!(
                "{} ({} candidate(s))",
                self.decision.step.description(),
                self.decision.candidates.len()
            ),
        }
    }
}

/// The ontology approach.
#[derive(Clone)]
pub struct OntologyPolicy {
    evidence_query: EvidenceQuery,
    /// Read the paper literally: do not exclude grasps that failed on this object type.
    pub literal: bool,
}

impl OntologyPolicy {
    /// The policy with queries/policy/ontology_evidence.rq.
    pub fn new(queries: &QuerySource, literal: bool) -> Result<Self, PolicyError> {
        Ok(OntologyPolicy {
            evidence_query: EvidenceQuery::new(queries)?,
            literal,
        })
    }

    /// What the store knows for an object of this shape and size (terms that are not IRIs know
    /// nothing).
    pub fn evidence(
        &self,
        store: &KnowledgeStore,
        shape: &Term,
        size: &Term,
    ) -> Result<Evidence, PolicyError> {
        match (shape, size) {
            (Term::NamedNode(shape), Term::NamedNode(size)) => {
                self.evidence_query.read(store, shape, size)
            }
            _ => Ok(Evidence::default()),
        }
    }

    /// The evidence for the situation's object and the decision over it: what `choose` returns
    /// the choice of.
    pub fn explanation(
        &self,
        situation: &Situation<'_>,
        rng: &mut StdRng,
    ) -> Result<Explanation, PolicyError> {
        let object = situation.object;
        let evidence = self
            .evidence_query
            .read(situation.store, &object.shape, &object.size)?;
        let decision = decide(&evidence, self.literal, rng);
        Ok(Explanation { evidence, decision })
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

    fn explain(
        &self,
        situation: &Situation<'_>,
        rng: &mut StdRng,
    ) -> Result<Explained, PolicyError> {
        Ok(Explained::Ontology(self.explanation(situation, rng)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::{Force, Region};
    use rand::SeedableRng;

    fn g(region: Region, force: Force) -> Grasp {
        Grasp::new(region, force)
    }

    #[test]
    fn known_success_wins() {
        let mut evidence = Evidence::default();
        evidence.known.insert(g(Region::Top, Force::Large));
        evidence.shape.insert(g(Region::Middle, Force::Small));
        let (step, candidates) = plan(&evidence, false);
        assert_eq!(step, Step::Cascade(Rung::Known));
        assert_eq!(candidates, vec![g(Region::Top, Force::Large)]);
    }

    #[test]
    fn intersection_before_shape_before_size() {
        let mut evidence = Evidence::default();
        evidence.shape.insert(g(Region::Middle, Force::Small));
        evidence.shape.insert(g(Region::Top, Force::Small));
        evidence.size.insert(g(Region::Top, Force::Small));
        evidence.size.insert(g(Region::Above, Force::Large));
        assert_eq!(plan(&evidence, false).1, vec![g(Region::Top, Force::Small)]);
        evidence.size.remove(&g(Region::Top, Force::Small));
        assert_eq!(
            plan(&evidence, false).1,
            vec![
                g(Region::Middle, Force::Small),
                g(Region::Top, Force::Small)
            ]
        );
        evidence.shape.clear();
        assert_eq!(
            plan(&evidence, false).1,
            vec![g(Region::Above, Force::Large)]
        );
    }

    #[test]
    fn failed_grasps_are_excluded_unless_literal() {
        let mut evidence = Evidence::default();
        evidence.shape.insert(g(Region::Middle, Force::Small));
        evidence.failed.insert(g(Region::Middle, Force::Small));
        let (step, candidates) = plan(&evidence, false);
        assert_eq!(step, Step::Untried);
        assert_eq!(candidates.len(), 15);
        assert_eq!(
            plan(&evidence, true).1,
            vec![g(Region::Middle, Force::Small)]
        );
    }

    #[test]
    fn every_failed_grasp_allows_any_and_the_choice_says_why() {
        let evidence = Evidence {
            failed: Grasp::ALL.into_iter().collect(),
            ..Evidence::default()
        };
        assert_eq!(
            plan(&evidence, false),
            (Step::EveryGraspFailed, Grasp::ALL.to_vec())
        );
        let mut rng = StdRng::seed_from_u64(2);
        let decision = decide(&evidence, false, &mut rng);
        let explanation = Explanation { evidence, decision };
        assert_eq!(
            explanation.choice().reason,
            "every grasp failed: random (16 candidate(s))"
        );
    }

    #[test]
    fn the_hybrid_rule_without_guesses_takes_only_known_successes() {
        let mut evidence = Evidence::default();
        evidence.shape.insert(g(Region::Middle, Force::Small));
        assert_eq!(cascade(&evidence, |_| true, false), None);
        assert_eq!(
            cascade(&evidence, |_| true, true),
            Some((Rung::Shape, vec![g(Region::Middle, Force::Small)]))
        );
        evidence.known.insert(g(Region::Top, Force::Large));
        assert_eq!(cascade(&evidence, |g| g.force != Force::Large, false), None);
    }
}
