//! Beyond the paper (Section IV): a hybrid of the ontology's rules and the voting function, with
//! failure diagnosis.
//!
//! - A known successful grasp of the object's own type is taken, as the ontology approach does.
//! - Grasps the diagnosis rules out for this object type are excluded (queries/policy/diagnosis.rq
//!   reads the remedies rule 70_diagnosis gave each failed action): `anotherRegion` rules out the
//!   region at every force, `moreForce` the region at that force and below; failed and tried grasps
//!   are not repeated.
//! - While the evidence is thin (fewer than `switch` recorded attempts on object types sharing the
//!   object's shape or size) the ontology's cascade chooses (actionSize ∩ actionShape, actionShape,
//!   actionSize); once it is not, or when the cascade has nothing left, the largest V of Eq. 1 over
//!   the grasps left (queries/voting/votes.rq).
//! - `graspFromAbove` makes grasps of the region above preferred among the candidates.
//!
//! It composes evidence, not policies: the ontology's sets ([`EvidenceQuery`]), the diagnosis
//! rows and the vote table ([`VoteQuery`]), with the ontology's [`cascade`] written once.

use super::evidence::{grasp_of, rows_about};
use super::ontology::{Evidence, EvidenceQuery, Rung, cascade};
use super::voting::{self, Terms, Ties, VoteQuery, VoteRow};
use super::{Choice, Explained, Policy, Situation};
use crate::domain::{Grasp, Region};
use crate::ontology::vocab::grasping;
use crate::policy::PolicyError;
use crate::store::queries::QuerySource;
use crate::store::{KnowledgeStore, Query};
use oxigraph::model::{NamedNode, Term};
use oxigraph::sparql::QuerySolution;
use rand::prelude::*;
use rand::rngs::StdRng;
use std::collections::BTreeSet;

/// Attempts on related object types from which the hybrid trusts V over the rules, by default.
/// Measured on the nominal lab (300 trials, seed 1, mean attempts over positions 2-9): switch 0
/// 1.057, 2 1.058, 4 1.063, 8 1.087, never 1.087; `afford figures` repeats the sweep. In this
/// world V generalises better than the cascade, so the rules only decide the very first guesses.
pub const DEFAULT_SWITCH: usize = 2;

/// What the diagnosis says about an object type.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Diagnosis {
    /// Grasps ruled out.
    pub ruled_out: BTreeSet<Grasp>,
    /// Whether a failure suggested a grasp from above.
    pub prefer_above: bool,
}

/// The hybrid policy: it reads the ontology's evidence, the diagnosis and, when the votes decide,
/// the vote table; it calls no other policy.
#[derive(Clone)]
pub struct HybridPolicy {
    rules: EvidenceQuery,
    votes: VoteQuery,
    diagnosis_query: Query,
    /// Related attempts from which V decides instead of the rules.
    pub switch: usize,
    /// Whether the diagnosis rules' remedies are used.
    pub diagnosis: bool,
    /// How often each branch decided, for reports: (known, rules, votes).
    pub branches: [usize; 3],
}

impl HybridPolicy {
    /// The policy with the shipped (or overridden) queries.
    pub fn new(queries: &QuerySource, switch: usize, diagnosis: bool) -> Result<Self, PolicyError> {
        Ok(HybridPolicy {
            rules: EvidenceQuery::new(queries)?,
            votes: VoteQuery::new(queries, Terms::EQ1)?,
            diagnosis_query: queries.query("policy/diagnosis.rq")?,
            switch,
            diagnosis,
            branches: [0; 3],
        })
    }

    /// The diagnosis of the object type with this shape and size.
    pub fn diagnose(
        &self,
        store: &KnowledgeStore,
        shape: &NamedNode,
        size: &NamedNode,
    ) -> Result<Diagnosis, PolicyError> {
        let rows = rows_about(store, &self.diagnosis_query, shape, size, &[])?;
        Ok(Diagnosis::from_rows(&rows))
    }

    /// The evidence for the situation's object and the decision over it: what `choose` returns
    /// the choice of. The vote table is read only when the votes decide.
    pub fn explanation(
        &self,
        situation: &Situation<'_>,
        rng: &mut StdRng,
    ) -> Result<Explanation, PolicyError> {
        let (store, object) = (situation.store, situation.object);
        let evidence = self.rules.read(store, &object.shape, &object.size)?;
        let diagnosis = if self.diagnosis {
            self.diagnose(store, &object.shape, &object.size)?
        } else {
            Diagnosis::default()
        };
        let decision = match plan(&evidence, &diagnosis, situation.tried, self.switch) {
            Step::Known(candidates) => Decision::Known {
                grasp: draw(&candidates, rng),
                candidates,
            },
            Step::Rules(rung, candidates) => Decision::Rules {
                rung,
                grasp: draw(&candidates, rng),
                candidates,
            },
            Step::Votes(candidates) => {
                let votes = self.votes.read(store, &object.shape, &object.size)?;
                let vote = vote_among(&votes, &candidates, situation.tried, rng)?;
                Decision::Votes {
                    candidates,
                    votes,
                    vote,
                }
            }
        };
        Ok(Explanation {
            evidence,
            diagnosis,
            switch: self.switch,
            decision,
        })
    }
}

impl Diagnosis {
    /// The grasps ruled out and the preference, from the rows of queries/policy/diagnosis.rq
    /// (rows without a grasp or a remedy are skipped).
    fn from_rows(rows: &[QuerySolution]) -> Diagnosis {
        let more_force = Term::from(grasping("moreForce"));
        let another_region = Term::from(grasping("anotherRegion"));
        let from_above = Term::from(grasping("graspFromAbove"));
        let mut diagnosis = Diagnosis::default();
        for row in rows {
            let (Some(grasp), Some(remedy)) = (grasp_of(row), row.get("remedy")) else {
                continue;
            };
            if *remedy == another_region {
                diagnosis
                    .ruled_out
                    .extend(Grasp::ALL.into_iter().filter(|g| g.region == grasp.region));
            } else if *remedy == more_force {
                diagnosis.ruled_out.extend(
                    Grasp::ALL
                        .into_iter()
                        .filter(|g| g.region == grasp.region && g.force <= grasp.force),
                );
            } else if *remedy == from_above {
                diagnosis.prefer_above = true;
            }
        }
        diagnosis
    }
}

/// The branch the hybrid takes, and its candidates, before votes are read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Step {
    /// Known successful grasps of the object type.
    Known(Vec<Grasp>),
    /// The ontology's cascade while evidence is thin: its rung and candidates.
    Rules(Rung, Vec<Grasp>),
    /// V decides among these grasps.
    Votes(Vec<Grasp>),
}

/// The hybrid's decision before votes: which grasps are allowed, and which branch chooses.
pub fn plan(evidence: &Evidence, diagnosis: &Diagnosis, tried: &[Grasp], switch: usize) -> Step {
    let open = |g: &Grasp| !evidence.failed.contains(g) && !tried.contains(g);
    let mut allowed: Vec<Grasp> = Grasp::ALL
        .into_iter()
        .filter(|g| open(g) && !diagnosis.ruled_out.contains(g))
        .collect();
    if allowed.is_empty() {
        // The diagnosis ruled out everything left: trust the grasps not yet failed instead.
        allowed = Grasp::ALL.into_iter().filter(open).collect();
    }
    if allowed.is_empty() {
        allowed = Grasp::ALL.to_vec();
    }
    let prefer = |candidates: Vec<Grasp>| -> Vec<Grasp> {
        if diagnosis.prefer_above {
            let above: Vec<Grasp> = candidates
                .iter()
                .copied()
                .filter(|g| g.region == Region::Above)
                .collect();
            if !above.is_empty() {
                return above;
            }
        }
        candidates
    };
    let thin = evidence.related_attempts < switch;
    match cascade(evidence, |g| allowed.contains(g), thin) {
        Some((Rung::Known, candidates)) => Step::Known(candidates),
        Some((rung, candidates)) => Step::Rules(rung, prefer(candidates)),
        None => Step::Votes(prefer(allowed)),
    }
}

/// One grasp drawn uniformly from a branch's candidates (one draw from `rng`).
fn draw(candidates: &[Grasp], rng: &mut StdRng) -> Grasp {
    *candidates
        .choose(rng)
        .expect("plan never gives no candidate")
}

/// The largest V of Eq. 1 among the candidates, ties at random.
fn vote_among(
    votes: &[VoteRow],
    candidates: &[Grasp],
    tried: &[Grasp],
    rng: &mut StdRng,
) -> Result<voting::Decision, PolicyError> {
    let pool: Vec<VoteRow> = votes
        .iter()
        .filter(|row| candidates.contains(&row.grasp))
        .copied()
        .collect();
    voting::decide(&pool, Terms::EQ1, Ties::Random, false, tried, rng)
}

/// The hybrid's decision: the branch, its candidates and the grasp taken.
#[derive(Debug, Clone, PartialEq)]
pub enum Decision {
    /// A known successful grasp of the object type, drawn at random.
    Known {
        /// The known successes allowed.
        candidates: Vec<Grasp>,
        /// The one drawn.
        grasp: Grasp,
    },
    /// The ontology's cascade, evidence being thin.
    Rules {
        /// The rung that gave the candidates.
        rung: Rung,
        /// Its grasps allowed (those from above, when preferred and any is there).
        candidates: Vec<Grasp>,
        /// The one drawn.
        grasp: Grasp,
    },
    /// The largest V among the grasps allowed.
    Votes {
        /// The grasps allowed.
        candidates: Vec<Grasp>,
        /// The vote table read for the object, every grasp.
        votes: Vec<VoteRow>,
        /// The voting decision among the candidates.
        vote: voting::Decision,
    },
}

impl Decision {
    /// The grasp taken.
    pub fn grasp(&self) -> Grasp {
        match self {
            Decision::Known { grasp, .. } | Decision::Rules { grasp, .. } => *grasp,
            Decision::Votes { vote, .. } => vote.grasp,
        }
    }

    /// The grasps the branch chose among.
    pub fn candidates(&self) -> &[Grasp] {
        match self {
            Decision::Known { candidates, .. }
            | Decision::Rules { candidates, .. }
            | Decision::Votes { candidates, .. } => candidates,
        }
    }

    /// The branch taken, in words (what `afford explain` prints).
    pub fn description(&self) -> String {
        match self {
            Decision::Known { .. } => "known successful action of its object type".to_owned(),
            Decision::Rules { rung, .. } => format!("rules (evidence thin): {}", rung.name()),
            Decision::Votes { .. } => {
                "votes: the largest V of Eq. 1 among the candidates".to_owned()
            }
        }
    }

    /// The branch's index in [`HybridPolicy::branches`].
    fn branch(&self) -> usize {
        match self {
            Decision::Known { .. } => 0,
            Decision::Rules { .. } => 1,
            Decision::Votes { .. } => 2,
        }
    }
}

/// What the hybrid policy read and decided for one choice.
#[derive(Debug, Clone, PartialEq)]
pub struct Explanation {
    /// The ontology's sets for the object.
    pub evidence: Evidence,
    /// The diagnosis of its object type (empty when the diagnosis is off).
    pub diagnosis: Diagnosis,
    /// Related attempts from which V decides.
    pub switch: usize,
    /// The decision.
    pub decision: Decision,
}

impl Explanation {
    /// The choice the policy makes.
    pub fn choice(&self) -> Choice {
        let reason = match &self.decision {
            Decision::Known { .. } => "known successful action of this object type".to_owned(),
            Decision::Rules { rung, .. } => format!(
                "rules ({} related attempts < {}): {}",
                self.evidence.related_attempts,
                self.switch,
                rung.name()
            ),
            Decision::Votes { vote, .. } => vote.reason(),
        };
        Choice {
            grasp: self.decision.grasp(),
            reason: format!(
                "hybrid: {reason}; diagnosis rules out {} grasp(s)",
                self.diagnosis.ruled_out.len()
            ),
        }
    }
}

impl Policy for HybridPolicy {
    fn name(&self) -> String {
        let mut name = format!("hybrid (switch {})", self.switch);
        if !self.diagnosis {
            name.push_str(" without diagnosis");
        }
        name
    }

    fn explain(
        &self,
        situation: &Situation<'_>,
        rng: &mut StdRng,
    ) -> Result<Explained, PolicyError> {
        Ok(Explained::Hybrid(self.explanation(situation, rng)?))
    }

    // The experiment's choice also counts the branch it took.
    fn choose(
        &mut self,
        situation: &Situation<'_>,
        rng: &mut StdRng,
    ) -> Result<Choice, PolicyError> {
        let explanation = self.explanation(situation, rng)?;
        self.branches[explanation.decision.branch()] += 1;
        Ok(explanation.choice())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::{Force, Outcome};
    use crate::policy::Perceived;
    use rand::SeedableRng;

    fn g(region: Region, force: Force) -> Grasp {
        Grasp::new(region, force)
    }

    fn kb(attempts: &[(&str, &str, Grasp, Outcome)]) -> KnowledgeStore {
        crate::policy::test_kb::Kb::with(attempts).store
    }

    fn policy() -> HybridPolicy {
        HybridPolicy::new(&QuerySource::embedded(), 4, true).unwrap()
    }

    #[test]
    fn a_position_error_rules_out_the_region_at_every_force() {
        let store = kb(&[(
            "cylinder",
            "small",
            g(Region::Bottom, Force::Small),
            Outcome::PositionError,
        )]);
        let diagnosis = policy()
            .diagnose(&store, &grasping("cylinder"), &grasping("small"))
            .unwrap();
        let bottom: BTreeSet<Grasp> = Grasp::ALL
            .into_iter()
            .filter(|g| g.region == Region::Bottom)
            .collect();
        assert_eq!(diagnosis.ruled_out, bottom);
        assert!(!diagnosis.prefer_above);
        // Another object type's diagnosis is its own.
        let other = policy()
            .diagnose(&store, &grasping("box"), &grasping("small"))
            .unwrap();
        assert_eq!(other, Diagnosis::default());
    }

    #[test]
    fn a_lift_error_rules_out_that_force_and_weaker_at_the_region() {
        let store = kb(&[(
            "box",
            "large",
            g(Region::Middle, Force::Small),
            Outcome::LiftError,
        )]);
        let diagnosis = policy()
            .diagnose(&store, &grasping("box"), &grasping("large"))
            .unwrap();
        assert_eq!(
            diagnosis.ruled_out,
            [
                g(Region::Middle, Force::NoForce),
                g(Region::Middle, Force::Small)
            ]
            .into_iter()
            .collect()
        );
    }

    #[test]
    fn a_grasp_error_asks_for_more_force_and_prefers_a_grasp_from_above() {
        let store = kb(&[(
            "complex",
            "small",
            g(Region::Top, Force::NoForce),
            Outcome::GraspError,
        )]);
        let diagnosis = policy()
            .diagnose(&store, &grasping("complex"), &grasping("small"))
            .unwrap();
        assert!(diagnosis.prefer_above);
        assert_eq!(
            diagnosis.ruled_out,
            [g(Region::Top, Force::NoForce)].into_iter().collect()
        );
        // With no other evidence, V chooses among grasps from above.
        let evidence = Evidence {
            failed: [g(Region::Top, Force::NoForce)].into_iter().collect(),
            ..Evidence::default()
        };
        let Step::Votes(candidates) = plan(&evidence, &diagnosis, &[], DEFAULT_SWITCH) else {
            panic!("expected votes");
        };
        assert_eq!(candidates.len(), 4);
        assert!(candidates.iter().all(|g| g.region == Region::Above));
    }

    #[test]
    fn known_success_then_rules_while_thin_then_votes() {
        let top_small = g(Region::Top, Force::Small);
        let known = Evidence {
            known: [top_small].into_iter().collect(),
            ..Evidence::default()
        };
        assert_eq!(
            plan(&known, &Diagnosis::default(), &[], 4),
            Step::Known(vec![top_small])
        );
        let thin = Evidence {
            shape: [top_small].into_iter().collect(),
            related_attempts: 3,
            ..Evidence::default()
        };
        assert_eq!(
            plan(&thin, &Diagnosis::default(), &[], 4),
            Step::Rules(Rung::Shape, vec![top_small])
        );
        let thick = Evidence {
            related_attempts: 4,
            ..thin
        };
        assert!(matches!(
            plan(&thick, &Diagnosis::default(), &[], 4),
            Step::Votes(c) if c.len() == 16
        ));
    }

    #[test]
    fn when_the_diagnosis_rules_out_everything_left_it_is_set_aside() {
        let diagnosis = Diagnosis {
            ruled_out: Grasp::ALL.into_iter().collect(),
            prefer_above: false,
        };
        let tried = [g(Region::Top, Force::Large)];
        let Step::Votes(candidates) = plan(&Evidence::default(), &diagnosis, &tried, 0) else {
            panic!("expected votes");
        };
        assert_eq!(candidates.len(), 15);
        assert!(!candidates.contains(&tried[0]));
    }

    #[test]
    fn chooses_through_the_store_and_counts_its_branches() {
        let store = kb(&[
            (
                "cylinder",
                "small",
                g(Region::Bottom, Force::Large),
                Outcome::PositionError,
            ),
            (
                "cylinder",
                "small",
                g(Region::Top, Force::Medium),
                Outcome::Success,
            ),
        ]);
        let mut policy = policy();
        let object = Perceived {
            index: 0,
            shape: grasping("cylinder"),
            size: grasping("small"),
        };
        let mut rng = StdRng::seed_from_u64(1);
        let situation = Situation {
            store: &store,
            object: &object,
            tried: &[],
        };
        let choice = policy.choose(&situation, &mut rng).unwrap();
        assert_eq!(choice.grasp, g(Region::Top, Force::Medium));
        assert!(choice.reason.contains("known"), "{}", choice.reason);
        assert!(choice.reason.contains("rules out 4"), "{}", choice.reason);
        // A new size of cylinder: two related attempts (thin), so the rules pick actionShape.
        let medium = Perceived {
            size: grasping("medium"),
            ..object
        };
        let situation = Situation {
            store: &store,
            object: &medium,
            tried: &[],
        };
        let choice = policy.choose(&situation, &mut rng).unwrap();
        assert_eq!(choice.grasp, g(Region::Top, Force::Medium));
        assert!(choice.reason.contains("actionShape"), "{}", choice.reason);
        assert_eq!(policy.branches, [1, 1, 0]);
    }
}
