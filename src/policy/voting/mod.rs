//! Approach I (paper, Section II): the voting function.
//!
//! V = P(s|R,F) · P(s|R,F,Sh) · P(s|R,F,Sz) · P(s|R,F,Sh,Sz) (Eq. 1) for every grasp, over the
//! attempts the knowledge base holds; the grasp with the largest V is tried next. Each term is
//! successes / attempts, with m = 0.001 where that is zero and m = 0.5 where it is undefined (no
//! attempt). A [`Terms`] set picks which of the four factors V multiplies (named as in the paper's
//! Fig. 4: `G`, `Sh`, `Sz`, `ShSz` joined with `+`).
//!
//! The evidence is the vote table ([`votes`]: one aggregate query, queries/voting/votes.rq); the
//! decision ([`decide`]) takes the largest V over it.

mod table;
mod terms;
mod votes;

pub use table::{vote_number, vote_table_text};
pub use terms::{Terms, Ties};
pub use votes::{TermCount, UNDEFINED_ESTIMATE, VoteQuery, VoteRow, ZERO_ESTIMATE, estimate};

use super::{Choice, Explained, Policy, PolicyError, Situation};
use crate::domain::Grasp;
use crate::store::KnowledgeStore;
use crate::store::queries::QuerySource;
use oxigraph::model::NamedNode;
use rand::prelude::*;
use rand::rngs::StdRng;

/// Relative tolerance within which two votes are equal. V is a product of at most four doubles, so
/// equal products computed in another order differ by under 1e-15; distinct products of the counts
/// an experiment produces differ by far more than 1e-13.
pub const TIE_TOLERANCE: f64 = 1e-13;

/// Approach I: the grasp with the largest V.
#[derive(Clone)]
pub struct VotingPolicy {
    votes: VoteQuery,
    /// How to choose among grasps of equal V.
    pub ties: Ties,
    /// Exclude grasps already tried in this visit (the paper does not: off by default, and a grasp
    /// that failed can keep the largest V).
    pub no_repeat: bool,
}

impl VotingPolicy {
    /// The policy with queries/voting/votes.rq.
    pub fn new(
        queries: &QuerySource,
        terms: Terms,
        ties: Ties,
        no_repeat: bool,
    ) -> Result<Self, PolicyError> {
        Ok(VotingPolicy {
            votes: VoteQuery::new(queries, terms)?,
            ties,
            no_repeat,
        })
    }

    /// Which terms V multiplies.
    pub fn terms(&self) -> Terms {
        self.votes.terms
    }

    /// The vote table for an object of this shape and size: counts, terms and V for each of the 16
    /// grasps, in grasp order.
    pub fn votes(
        &self,
        store: &KnowledgeStore,
        shape: &NamedNode,
        size: &NamedNode,
    ) -> Result<Vec<VoteRow>, PolicyError> {
        self.votes.read(store, shape, size)
    }

    /// The vote table for the situation's object and the decision over it: what `choose`
    /// returns the choice of.
    pub fn explanation(
        &self,
        situation: &Situation<'_>,
        rng: &mut StdRng,
    ) -> Result<Explanation, PolicyError> {
        let object = situation.object;
        let votes = self.votes(situation.store, &object.shape, &object.size)?;
        let decision = decide(
            &votes,
            self.terms(),
            self.ties,
            self.no_repeat,
            situation.tried,
            rng,
        )?;
        Ok(Explanation { votes, decision })
    }
}

/// Which grasps the largest V was sought among.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pool {
    /// Every row given.
    All,
    /// The grasps not yet tried in the visit (`no_repeat`).
    TriedExcluded,
    /// Every grasp was tried (`no_repeat`): all of them again.
    EveryGraspTried,
}

/// The voting decision over a vote table.
#[derive(Debug, Clone, PartialEq)]
pub struct Decision {
    /// The terms V multiplies.
    pub terms: Terms,
    /// How ties were broken.
    pub ties: Ties,
    /// Which grasps were considered.
    pub pool: Pool,
    /// The largest finite V among them.
    pub best: f64,
    /// The grasps whose V equals it (within [`TIE_TOLERANCE`]), in grasp order.
    pub tied: Vec<Grasp>,
    /// The one taken.
    pub grasp: Grasp,
}

impl Decision {
    /// Why, for people.
    pub fn reason(&self) -> String {
        let tie_text = match (self.tied.len(), self.ties) {
            (1, _) => String::new(),
            (n, Ties::Random) => format!(", random among {n} tied"),
            (n, Ties::First) => format!(", first of {n} tied"),
        };
        let note = match self.pool {
            Pool::All => "",
            Pool::TriedExcluded => ", tried grasps excluded",
            Pool::EveryGraspTried => ", every grasp tried: repeats allowed",
        };
        format!(
            "voting {}: largest V = {}{tie_text}{note}",
            self.terms,
            vote_number(self.best)
        )
    }
}

/// True when `vote` equals `best` within [`TIE_TOLERANCE`] (relative).
fn ties_with(vote: f64, best: f64) -> bool {
    (best - vote).abs() <= TIE_TOLERANCE * best.abs()
}

/// The decision over a vote table: the grasp with the largest V among those allowed (all, or the
/// untried ones with `no_repeat` while any is untried), ties broken by `ties` (one draw from
/// `rng` when they are broken at random).
pub fn decide(
    rows: &[VoteRow],
    terms: Terms,
    ties: Ties,
    no_repeat: bool,
    tried: &[Grasp],
    rng: &mut StdRng,
) -> Result<Decision, PolicyError> {
    let untried: Vec<&VoteRow> = rows
        .iter()
        .filter(|row| !no_repeat || !tried.contains(&row.grasp))
        .collect();
    let (candidates, pool) = if untried.is_empty() {
        (rows.iter().collect(), Pool::EveryGraspTried)
    } else if no_repeat && untried.len() < rows.len() {
        (untried, Pool::TriedExcluded)
    } else {
        (untried, Pool::All)
    };
    let best = candidates
        .iter()
        .map(|row| row.vote)
        .filter(|vote| vote.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    let tied: Vec<Grasp> = candidates
        .iter()
        .filter(|row| ties_with(row.vote, best))
        .map(|row| row.grasp)
        .collect();
    let grasp = match ties {
        Ties::Random => tied.choose(rng).copied(),
        Ties::First => tied.first().copied(),
    }
    .ok_or_else(|| PolicyError::NoFiniteVote {
        policy: format!("voting {terms}"),
    })?;
    Ok(Decision {
        terms,
        ties,
        pool,
        best,
        tied,
        grasp,
    })
}

/// What the voting policy read and decided for one choice.
#[derive(Debug, Clone, PartialEq)]
pub struct Explanation {
    /// The vote table, every grasp in grasp order.
    pub votes: Vec<VoteRow>,
    /// The decision over it.
    pub decision: Decision,
}

impl Explanation {
    /// The choice the policy makes.
    pub fn choice(&self) -> Choice {
        Choice {
            grasp: self.decision.grasp,
            reason: self.decision.reason(),
        }
    }
}

impl Policy for VotingPolicy {
    fn name(&self) -> String {
        let mut options = Vec::new();
        if self.ties == Ties::First {
            options.push("ties first");
        }
        if self.no_repeat {
            options.push("no repeat");
        }
        if options.is_empty() {
            format!("voting {}", self.terms())
        } else {
            format!("voting {} ({})", self.terms(), options.join(", "))
        }
    }

    fn explain(
        &self,
        situation: &Situation<'_>,
        rng: &mut StdRng,
    ) -> Result<Explained, PolicyError> {
        Ok(Explained::Voting(self.explanation(situation, rng)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::{Force, Region};
    use crate::ontology::vocab::grasping;
    use crate::policy::test_kb::{ABOVE_SMALL, Kb, TOP_MEDIUM, object};
    use rand::SeedableRng;

    fn g(region: Region, force: Force) -> Grasp {
        Grasp::new(region, force)
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1e-300)
    }

    fn terms(name: &str) -> Terms {
        name.parse().unwrap()
    }

    fn voting_policy(kb: &Kb, terms: Terms, ties: Ties, no_repeat: bool) -> VotingPolicy {
        VotingPolicy::new(&kb.queries, terms, ties, no_repeat).unwrap()
    }

    fn votes(kb: &Kb, terms: Terms, shape: &str, size: &str) -> Vec<VoteRow> {
        voting_policy(kb, terms, Ties::First, false)
            .votes(&kb.store, &grasping(shape), &grasping(size))
            .unwrap()
    }

    #[test]
    fn term_sets_change_the_choice() {
        let kb = Kb::paper_like();
        let mut rng = StdRng::seed_from_u64(1);
        let mut pick = |name: &str| {
            let set = terms(name);
            let rows = votes(&kb, set, "cylinder", "small");
            let choice = decide(&rows, set, Ties::First, false, &[], &mut rng).unwrap();
            (choice.grasp, rows[choice.grasp.index()].vote)
        };
        // G: above/small 1/1 beats top/medium 3/4.
        assert_eq!(pick("G"), (ABOVE_SMALL, 1.0));
        // Sh: top/medium 2/3 beats the untried 0.5.
        let (grasp, vote) = pick("Sh");
        assert_eq!(grasp, TOP_MEDIUM);
        assert!(close(vote, 2.0 / 3.0));
        // Sz: top/medium and above/small both 1; first in grasp order is top/medium.
        assert_eq!(pick("Sz"), (TOP_MEDIUM, 1.0));
        // G+Sz: above/small 1 · 1 beats top/medium 0.75 · 1.
        assert_eq!(pick("G+Sz"), (ABOVE_SMALL, 1.0));
        // ShSz: above/small has no shape-and-size evidence (0.5); top/medium 2/2.
        assert_eq!(pick("ShSz"), (TOP_MEDIUM, 1.0));
        // Eq. 1: top/medium 0.75 · 2/3 · 1 · 1 = 0.5 beats above/small 1 · 0.5 · 1 · 0.5.
        let (grasp, vote) = pick("G+Sh+Sz+ShSz");
        assert_eq!(grasp, TOP_MEDIUM);
        assert!(close(vote, 0.5));
    }

    #[test]
    fn ties_first_takes_grasp_order_and_random_is_uniform() {
        let kb = Kb::empty();
        let rows = votes(&kb, Terms::EQ1, "cylinder", "small");
        let mut rng = StdRng::seed_from_u64(7);
        let first = decide(&rows, Terms::EQ1, Ties::First, false, &[], &mut rng).unwrap();
        assert_eq!(first.grasp, g(Region::Bottom, Force::NoForce));
        assert!(
            first.reason().contains("first of 16 tied"),
            "{}",
            first.reason()
        );
        let draws = 16_000;
        let mut seen = [0usize; 16];
        for _ in 0..draws {
            let choice = decide(&rows, Terms::EQ1, Ties::Random, false, &[], &mut rng).unwrap();
            seen[choice.grasp.index()] += 1;
        }
        // 1000 expected each; 5 standard deviations is about ±160.
        assert!(seen.iter().all(|n| (840..=1160).contains(n)), "{seen:?}");
        // Random ties draw only among the best.
        let kb = Kb::paper_like();
        let set = terms("Sz");
        let rows = votes(&kb, set, "cylinder", "small");
        for _ in 0..200 {
            let choice = decide(&rows, set, Ties::Random, false, &[], &mut rng).unwrap();
            assert!([TOP_MEDIUM, ABOVE_SMALL].contains(&choice.grasp));
        }
    }

    #[test]
    fn ties_are_robust_to_rounding() {
        let kb = Kb::empty();
        let mut rows = votes(&kb, Terms::EQ1, "cylinder", "small");
        // Equal products multiplied in another order can differ in the last bit.
        for row in &mut rows {
            row.vote = 0.02;
        }
        let (third, fifth) = (1.0 / 3.0, 1.0 / 5.0);
        rows[3].vote = third * third * fifth;
        rows[9].vote = fifth * third * third;
        assert_ne!(rows[3].vote, rows[9].vote);
        let mut rng = StdRng::seed_from_u64(3);
        let mut seen = [false; 16];
        for _ in 0..200 {
            let choice = decide(&rows, Terms::EQ1, Ties::Random, false, &[], &mut rng).unwrap();
            seen[choice.grasp.index()] = true;
        }
        let picked: Vec<usize> = (0..16).filter(|i| seen[*i]).collect();
        assert_eq!(picked, [3, 9]);
    }

    #[test]
    fn no_repeat_excludes_tried_grasps() {
        let kb = Kb::paper_like();
        let rows = votes(&kb, Terms::EQ1, "cylinder", "small");
        let mut rng = StdRng::seed_from_u64(5);
        // The paper repeats: a tried grasp can keep the largest V.
        let again = decide(
            &rows,
            Terms::EQ1,
            Ties::First,
            false,
            &[TOP_MEDIUM],
            &mut rng,
        );
        assert_eq!(again.unwrap().grasp, TOP_MEDIUM);
        let next = decide(
            &rows,
            Terms::EQ1,
            Ties::First,
            true,
            &[TOP_MEDIUM],
            &mut rng,
        )
        .unwrap();
        assert_eq!(next.grasp, ABOVE_SMALL);
        assert!(
            next.reason().contains("tried grasps excluded"),
            "{}",
            next.reason()
        );
        // Every grasp tried: repeats are allowed again rather than nothing chosen.
        let all = decide(&rows, Terms::EQ1, Ties::First, true, &Grasp::ALL, &mut rng).unwrap();
        assert_eq!(all.grasp, TOP_MEDIUM);
        assert!(
            all.reason().contains("every grasp tried"),
            "{}",
            all.reason()
        );
    }

    #[test]
    fn policy_choice_names_terms_and_vote() {
        let kb = Kb::paper_like();
        let object = object("cylinder", "small");
        let mut policy = voting_policy(&kb, Terms::EQ1, Ties::Random, false);
        assert_eq!(policy.name(), "voting G+Sh+Sz+ShSz");
        let situation = Situation {
            store: &kb.store,
            object: &object,
            tried: &[],
        };
        let choice = policy
            .choose(&situation, &mut StdRng::seed_from_u64(0))
            .unwrap();
        assert_eq!(choice.grasp, TOP_MEDIUM);
        assert_eq!(choice.reason, "voting G+Sh+Sz+ShSz: largest V = 0.500000");
        let policy = voting_policy(&kb, terms("Sh+Sz"), Ties::First, true);
        assert_eq!(policy.name(), "voting Sh+Sz (ties first, no repeat)");
    }

    #[test]
    fn a_table_without_a_finite_vote_is_an_engine_failure() {
        let kb = Kb::empty();
        let mut rows = votes(&kb, Terms::EQ1, "cylinder", "small");
        for row in &mut rows {
            row.vote = f64::NAN;
        }
        let mut rng = StdRng::seed_from_u64(1);
        let error = decide(&rows, Terms::EQ1, Ties::Random, false, &[], &mut rng).unwrap_err();
        assert_eq!(
            error.to_string(),
            "voting G+Sh+Sz+ShSz: no grasp has a finite vote"
        );
        assert!(!error.is_bad_input());
    }
}
