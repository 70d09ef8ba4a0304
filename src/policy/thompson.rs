//! A Thompson-sampling bandit over the 16 grasps, as robot grasp learners use today, with the
//! evidence pooled over shape and size (the hierarchical prior of Dex-Net-style learners).
//!
//! For the object being grasped, queries/thompson/evidence.rq counts each grasp's attempts and
//! successes over every recorded attempt and over those on the same shape, the same size and the
//! same shape and size. Every attempt then counts once, weighted by how alike its object type was
//! ([`WEIGHT_SAME_CELL`], [`WEIGHT_SAME_SHAPE_OR_SIZE`], [`WEIGHT_OTHER`]), as pseudo-counts on a
//! Beta(1, 1) prior for the success rate of the grasp on this (shape, size). One θ is drawn from
//! each grasp's posterior with the trial's RNG and the largest θ among the grasps not yet failed in
//! this visit is tried.

use super::evidence::{GraspRow, rows_about, rows_by_grasp};
use super::{Choice, Explained, Policy, PolicyError, Situation};
use crate::domain::Grasp;
use crate::store::queries::QuerySource;
use crate::store::{KnowledgeStore, Query, StoreError};
use oxigraph::model::NamedNode;
use oxigraph::sparql::QuerySolution;
use rand::prelude::*;
use rand::rngs::StdRng;

/// The prior's pseudo-successes and pseudo-failures: Beta(1, 1), uniform on the success rate, so
/// an untried grasp is as likely as not to work and every grasp gets explored.
pub const PRIOR: (f64, f64) = (1.0, 1.0);
/// An attempt on the same (shape, size) is direct evidence of the cell: full weight.
pub const WEIGHT_SAME_CELL: f64 = 1.0;
/// An attempt on the same shape and another size, or the same size and another shape, shares half
/// of what decides a grasp (the region's geometry, or the weight the force must carry): half.
pub const WEIGHT_SAME_SHAPE_OR_SIZE: f64 = 0.5;
/// An attempt on an object of another shape and size still says something about the grasp (a
/// force too small for anything, a region out of reach) but little: a quarter, so four such
/// failures move the posterior as much as one direct failure.
pub const WEIGHT_OTHER: f64 = 0.25;

/// Attempts and successes of one grasp under one condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Count {
    /// Attempts (n).
    pub attempts: u64,
    /// Successful attempts (k).
    pub successes: u64,
}

impl Count {
    fn failures(self) -> u64 {
        self.attempts - self.successes
    }
}

/// One grasp's evidence, as the query counts it (each level includes the narrower ones).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Evidence {
    /// The grasp.
    pub grasp: Grasp,
    /// Every attempt with the grasp.
    pub g: Count,
    /// Attempts on object types of the object's shape.
    pub sh: Count,
    /// Attempts on object types of the object's size.
    pub sz: Count,
    /// Attempts on object types of the object's shape and size.
    pub shsz: Count,
}

impl Evidence {
    /// The Beta posterior (α, β) of the grasp's success rate on the object's (shape, size).
    ///
    /// The query's levels are nested (ShSz ⊆ Sh, Sz ⊆ G), so they are split into disjoint groups
    /// first: same cell; same shape only or same size only; neither. Each attempt counts once.
    pub fn posterior(&self) -> (f64, f64) {
        let pooled = |part: fn(Count) -> u64| {
            let cell = part(self.shsz);
            let shape_only = part(self.sh) - cell;
            let size_only = part(self.sz) - cell;
            // G − Sh − Sz + ShSz, by inclusion and exclusion.
            let other = part(self.g) + cell - part(self.sh) - part(self.sz);
            WEIGHT_SAME_CELL * cell as f64
                + WEIGHT_SAME_SHAPE_OR_SIZE * (shape_only + size_only) as f64
                + WEIGHT_OTHER * other as f64
        };
        (
            PRIOR.0 + pooled(|c| c.successes),
            PRIOR.1 + pooled(Count::failures),
        )
    }
}

/// A standard normal draw (Box–Muller; rand 0.10 has no normal distribution without rand_distr).
fn standard_normal(rng: &mut StdRng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A Gamma(shape, 1) draw, by Marsaglia and Tsang's squeeze method (shape ≥ 1), boosted with
/// U^(1/shape) below 1.
pub fn sample_gamma(shape: f64, rng: &mut StdRng) -> f64 {
    if shape < 1.0 {
        let u: f64 = 1.0 - rng.random::<f64>();
        return sample_gamma(shape + 1.0, rng) * u.powf(1.0 / shape);
    }
    let d = shape - 1.0 / 3.0;
    let c = 1.0 / (9.0 * d).sqrt();
    loop {
        let x = standard_normal(rng);
        let v = (1.0 + c * x).powi(3);
        if v <= 0.0 {
            continue;
        }
        let u: f64 = 1.0 - rng.random::<f64>();
        if u < 1.0 - 0.0331 * x.powi(4) || u.ln() < 0.5 * x * x + d * (1.0 - v + v.ln()) {
            return d * v;
        }
    }
}

/// A Beta(α, β) draw: X / (X + Y) with X ~ Gamma(α), Y ~ Gamma(β).
pub fn sample_beta(alpha: f64, beta: f64, rng: &mut StdRng) -> f64 {
    let x = sample_gamma(alpha, rng);
    let y = sample_gamma(beta, rng);
    x / (x + y)
}

/// Thompson sampling with pooled Beta priors.
#[derive(Clone)]
pub struct ThompsonPolicy {
    query: Query,
}

impl ThompsonPolicy {
    /// The policy with queries/thompson/evidence.rq.
    pub fn new(queries: &QuerySource) -> Result<Self, PolicyError> {
        Ok(ThompsonPolicy {
            query: queries.query("thompson/evidence.rq")?,
        })
    }

    /// Each grasp's evidence for an object of this shape and size, in grasp order.
    pub fn evidence(
        &self,
        store: &KnowledgeStore,
        shape: &NamedNode,
        size: &NamedNode,
    ) -> Result<Vec<Evidence>, PolicyError> {
        let rows = rows_about(store, &self.query, shape, size, &[])?;
        evidence_from_solutions(&self.query.source_name, &rows).map_err(PolicyError::from)
    }

    /// The evidence for the situation's object and the decision over it: what `choose` returns
    /// the choice of.
    pub fn explanation(
        &self,
        situation: &Situation<'_>,
        rng: &mut StdRng,
    ) -> Result<Explanation, PolicyError> {
        let object = situation.object;
        let evidence = self.evidence(situation.store, &object.shape, &object.size)?;
        let decision = decide(&evidence, situation.tried, rng)?;
        Ok(Explanation { evidence, decision })
    }
}

/// The 16 rows of the evidence query, in grasp order; the levels must be nested.
fn evidence_from_solutions(
    source_name: &str,
    solutions: &[QuerySolution],
) -> Result<Vec<Evidence>, StoreError> {
    rows_by_grasp(source_name, solutions, |row: &GraspRow<'_>| {
        let level = |suffix: &str| -> Result<Count, StoreError> {
            let counted = Count {
                attempts: row.count(&format!("n{suffix}"))?,
                successes: row.count(&format!("k{suffix}"))?,
            };
            if counted.successes > counted.attempts {
                return Err(row.unexpected(format!("more successes than attempts in ?k{suffix}")));
            }
            Ok(counted)
        };
        let evidence = Evidence {
            grasp: row.grasp,
            g: level("G")?,
            sh: level("Sh")?,
            sz: level("Sz")?,
            shsz: level("ShSz")?,
        };
        let nested = |outer: Count, inner: Count| {
            inner.attempts <= outer.attempts && inner.successes <= outer.successes
        };
        let (g, sh, sz, shsz) = (evidence.g, evidence.sh, evidence.sz, evidence.shsz);
        // Inclusion and exclusion in the posterior need the levels nested and Sh ∪ Sz within G.
        let union_fits = |part: fn(Count) -> u64| part(sh) + part(sz) <= part(g) + part(shsz);
        if !(nested(g, sh)
            && nested(g, sz)
            && nested(sh, shsz)
            && nested(sz, shsz)
            && union_fits(|c| c.attempts)
            && union_fits(|c| c.successes)
            && union_fits(Count::failures))
        {
            return Err(row.unexpected("the counts of G, Sh, Sz and ShSz are not nested"));
        }
        Ok(evidence)
    })
}

/// One grasp's draw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Draw {
    /// The grasp.
    pub grasp: Grasp,
    /// Its posterior (α, β).
    pub posterior: (f64, f64),
    /// The success rate drawn from it.
    pub theta: f64,
}

/// Thompson sampling's decision.
#[derive(Debug, Clone, PartialEq)]
pub struct Decision {
    /// Every grasp's draw, in grasp order.
    pub draws: Vec<Draw>,
    /// The draw taken: the largest θ among the grasps allowed.
    pub best: Draw,
    /// Whether grasps tried in the visit were excluded.
    pub tried_excluded: bool,
    /// Whether every grasp had been tried (and all were allowed again).
    pub every_tried: bool,
}

impl Decision {
    /// Why, for people.
    pub fn reason(&self) -> String {
        let note = if self.every_tried {
            ", every grasp tried: repeats allowed"
        } else if self.tried_excluded {
            ", failed grasps excluded"
        } else {
            ""
        };
        let Draw {
            theta,
            posterior: (alpha, beta),
            ..
        } = self.best;
        format!("thompson: largest θ = {theta:.3} from Beta({alpha:.2}, {beta:.2}){note}")
    }
}

/// The decision over the evidence: one θ drawn from each grasp's posterior, in grasp order (so a
/// choice always takes 16 Beta draws from `rng`), and the largest θ among the grasps not in
/// `tried` (all of them once every grasp was tried).
pub fn decide(
    evidence: &[Evidence],
    tried: &[Grasp],
    rng: &mut StdRng,
) -> Result<Decision, PolicyError> {
    let draws: Vec<Draw> = evidence
        .iter()
        .map(|e| {
            let posterior = e.posterior();
            Draw {
                grasp: e.grasp,
                theta: sample_beta(posterior.0, posterior.1, rng),
                posterior,
            }
        })
        .collect();
    let every_tried = draws.iter().all(|draw| tried.contains(&draw.grasp));
    let best = *draws
        .iter()
        .filter(|draw| every_tried || !tried.contains(&draw.grasp))
        .fold(None, |best: Option<&Draw>, draw| {
            // Ties between continuous draws have probability zero; the first is kept.
            match best {
                Some(b) if b.theta >= draw.theta => Some(b),
                _ => Some(draw),
            }
        })
        .ok_or_else(|| PolicyError::NothingToChoose {
            policy: "thompson".to_owned(),
        })?;
    Ok(Decision {
        draws,
        best,
        tried_excluded: !tried.is_empty(),
        every_tried,
    })
}

/// What the Thompson policy read and decided for one choice.
#[derive(Debug, Clone, PartialEq)]
pub struct Explanation {
    /// Each grasp's counts, in grasp order.
    pub evidence: Vec<Evidence>,
    /// The draws and the one taken.
    pub decision: Decision,
}

impl Explanation {
    /// The choice the policy makes.
    pub fn choice(&self) -> Choice {
        Choice {
            grasp: self.decision.best.grasp,
            reason: self.decision.reason(),
        }
    }
}

impl Policy for ThompsonPolicy {
    fn name(&self) -> String {
        "thompson".to_owned()
    }

    fn explain(
        &self,
        situation: &Situation<'_>,
        rng: &mut StdRng,
    ) -> Result<Explained, PolicyError> {
        Ok(Explained::Thompson(self.explanation(situation, rng)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::Outcome;
    use crate::ontology::vocab::grasping;
    use crate::policy::Perceived;
    use rand::SeedableRng;

    use crate::policy::test_kb::{BOTTOM_LARGE, TOP_MEDIUM};

    struct Kb {
        store: KnowledgeStore,
        policy: ThompsonPolicy,
    }

    /// A knowledge base holding the attempts (shape, size, grasp, outcome).
    fn kb(attempts: &[(&str, &str, Grasp, Outcome)]) -> Kb {
        Kb {
            store: crate::policy::test_kb::Kb::with(attempts).store,
            policy: ThompsonPolicy::new(&QuerySource::embedded()).unwrap(),
        }
    }

    /// Counts worked out by hand for a small cylinder:
    ///   top/medium    G 3/5  Sh 2/3  Sz 2/3  ShSz 1/2
    ///   bottom/large  G 0/2  Sh 0/0  Sz 0/1  ShSz 0/0
    fn hand_built() -> Kb {
        use Outcome::*;
        kb(&[
            ("cylinder", "small", TOP_MEDIUM, Success),
            ("cylinder", "small", TOP_MEDIUM, GraspError),
            ("cylinder", "medium", TOP_MEDIUM, Success),
            ("box", "small", TOP_MEDIUM, Success),
            ("box", "large", TOP_MEDIUM, LiftError),
            ("box", "small", BOTTOM_LARGE, PositionError),
            ("complex", "large", BOTTOM_LARGE, GraspError),
        ])
    }

    fn count(successes: u64, attempts: u64) -> Count {
        Count {
            attempts,
            successes,
        }
    }

    fn evidence(kb: &Kb, shape: &str, size: &str) -> Vec<Evidence> {
        kb.policy
            .evidence(&kb.store, &grasping(shape), &grasping(size))
            .unwrap()
    }

    #[test]
    fn evidence_counts_match_the_hand_computation() {
        let kb = hand_built();
        let rows = evidence(&kb, "cylinder", "small");
        assert_eq!(rows.len(), 16);
        let top = rows[TOP_MEDIUM.index()];
        assert_eq!(
            [top.g, top.sh, top.sz, top.shsz],
            [count(3, 5), count(2, 3), count(2, 3), count(1, 2)]
        );
        let bottom = rows[BOTTOM_LARGE.index()];
        assert_eq!(
            [bottom.g, bottom.sh, bottom.sz, bottom.shsz],
            [count(0, 2), count(0, 0), count(0, 1), count(0, 0)]
        );
        for (row, grasp) in rows.iter().zip(Grasp::ALL) {
            assert_eq!(row.grasp, grasp);
            if grasp != TOP_MEDIUM && grasp != BOTTOM_LARGE {
                assert_eq!([row.g, row.sh, row.sz, row.shsz], [Count::default(); 4]);
            }
        }
        // The same attempts seen from a large box: top/medium G 3/5, Sh 1/2, Sz 0/1, ShSz 0/1.
        let top = evidence(&kb, "box", "large")[TOP_MEDIUM.index()];
        assert_eq!(
            [top.g, top.sh, top.sz, top.shsz],
            [count(3, 5), count(1, 2), count(0, 1), count(0, 1)]
        );
    }

    #[test]
    fn posterior_weights_each_attempt_once_by_likeness() {
        let kb = hand_built();
        let rows = evidence(&kb, "cylinder", "small");
        // top/medium for a small cylinder: the cell 1 success, 1 failure (weight 1); same shape
        // only (cylinder medium) 1 success, same size only (box small) 1 success (weight 0.5);
        // other (box large) 1 failure (weight 0.25).
        assert_eq!(rows[TOP_MEDIUM.index()].posterior(), (3.0, 2.25));
        // bottom/large: a failure on a small box (0.5), one on a large homer (0.25).
        assert_eq!(rows[BOTTOM_LARGE.index()].posterior(), (1.0, 1.75));
        // An untried grasp keeps the prior.
        assert_eq!(rows[0].posterior(), PRIOR);
        // A medium homer has no attempt of its own: top/medium's success on a medium cylinder
        // weighs a half, the other four attempts a quarter; bottom/large's failure on a large
        // homer shares the shape (a half), the one on a small box nothing (a quarter).
        let top = evidence(&kb, "complex", "medium")[TOP_MEDIUM.index()];
        assert_eq!(top.posterior(), (1.0 + 0.5 + 0.25 * 2.0, 1.0 + 0.25 * 2.0));
        let bottom = evidence(&kb, "complex", "medium")[BOTTOM_LARGE.index()];
        assert_eq!(bottom.posterior(), (1.0, 1.0 + 0.5 + 0.25));
    }

    #[test]
    fn beta_draws_have_the_right_mean_and_variance() {
        let mut rng = StdRng::seed_from_u64(3);
        for (alpha, beta) in [(1.0, 1.0), (3.0, 2.25), (0.5, 0.5), (20.0, 2.0)] {
            let n = 40_000;
            let draws: Vec<f64> = (0..n).map(|_| sample_beta(alpha, beta, &mut rng)).collect();
            assert!(draws.iter().all(|x| (0.0..=1.0).contains(x)));
            let mean = draws.iter().sum::<f64>() / n as f64;
            let variance = draws.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
            let expected_mean = alpha / (alpha + beta);
            let expected_variance = alpha * beta / ((alpha + beta).powi(2) * (alpha + beta + 1.0));
            // Five standard errors of the mean; 5 % of the variance.
            let tolerance = 5.0 * (expected_variance / n as f64).sqrt();
            assert!(
                (mean - expected_mean).abs() < tolerance,
                "Beta({alpha}, {beta}): mean {mean}, expected {expected_mean}"
            );
            assert!(
                (variance - expected_variance).abs() < 0.05 * expected_variance,
                "Beta({alpha}, {beta}): variance {variance}, expected {expected_variance}"
            );
        }
    }

    #[test]
    fn evidence_steers_the_choice_and_failed_grasps_are_skipped() {
        use Outcome::*;
        // Top/medium worked four times on small cylinders; every other grasp failed once there.
        let mut attempts: Vec<(&str, &str, Grasp, Outcome)> =
            vec![("cylinder", "small", TOP_MEDIUM, Success); 4];
        for grasp in Grasp::ALL.into_iter().filter(|g| *g != TOP_MEDIUM) {
            attempts.push(("cylinder", "small", grasp, GraspError));
        }
        let kb = kb(&attempts);
        let rows = evidence(&kb, "cylinder", "small");
        let mut rng = StdRng::seed_from_u64(11);
        let picks = (0..200)
            .filter(|_| decide(&rows, &[], &mut rng).unwrap().best.grasp == TOP_MEDIUM)
            .count();
        // Beta(5, 1) against fifteen Beta(1, 2): top/medium wins 66 % of the draws (by
        // quadrature), against 1 in 16 without evidence; ±5 standard deviations.
        assert!(
            (99..=165).contains(&picks),
            "top/medium picked {picks} of 200"
        );
        for _ in 0..50 {
            let decision = decide(&rows, &[TOP_MEDIUM], &mut rng).unwrap();
            assert_ne!(decision.best.grasp, TOP_MEDIUM);
            assert!(decision.reason().contains("failed grasps excluded"));
        }
        let all = decide(&rows, &Grasp::ALL, &mut rng).unwrap();
        assert!(
            all.reason().contains("every grasp tried"),
            "{}",
            all.reason()
        );
    }

    #[test]
    fn the_same_seed_gives_the_same_choices() {
        let kb = hand_built();
        let object = Perceived {
            index: 0,
            shape: grasping("cylinder"),
            size: grasping("small"),
        };
        let run = |seed| {
            let mut policy = kb.policy.clone();
            let mut rng = StdRng::seed_from_u64(seed);
            let mut tried = Vec::new();
            for _ in 0..10 {
                let situation = Situation {
                    store: &kb.store,
                    object: &object,
                    tried: &tried,
                };
                let choice = policy.choose(&situation, &mut rng).unwrap();
                tried.push(choice.grasp);
            }
            tried
        };
        let first = run(21);
        assert_eq!(first, run(21));
        // Ten distinct grasps: a failed one is not tried again in the visit.
        let mut distinct = first.clone();
        distinct.sort();
        distinct.dedup();
        assert_eq!(distinct.len(), 10);
        assert_ne!(first, run(22));
        assert_eq!(kb.policy.name(), "thompson");
    }

    #[test]
    fn no_evidence_row_is_an_engine_failure() {
        let error = decide(&[], &[], &mut StdRng::seed_from_u64(1)).unwrap_err();
        assert_eq!(error.to_string(), "thompson: no grasp to choose from");
        assert!(!error.is_bad_input());
    }
}
