//! Baselines that do not learn: random without replacement, and an oracle that knows the world.

use super::{Choice, Explained, Policy, Situation};
use crate::domain::Grasp;
use crate::policy::PolicyError;
use rand::prelude::*;
use rand::rngs::StdRng;

/// Uniformly random among the grasps not yet tried in this visit. With k successful grasps among
/// 16, the expected number of attempts is 17 / (k + 1).
#[derive(Debug, Clone, Default)]
pub struct RandomPolicy;

impl Policy for RandomPolicy {
    fn name(&self) -> String {
        "random".to_owned()
    }

    fn explain(
        &self,
        situation: &Situation<'_>,
        rng: &mut StdRng,
    ) -> Result<Explained, PolicyError> {
        Ok(Explained::Baseline(untried_at_random(situation.tried, rng)))
    }
}

/// A grasp not in `tried` drawn uniformly (any grasp once all were tried): one draw from `rng`.
pub fn untried_at_random(tried: &[Grasp], rng: &mut StdRng) -> Choice {
    let untried: Vec<Grasp> = Grasp::ALL
        .into_iter()
        .filter(|g| !tried.contains(g))
        .collect();
    let pool = if untried.is_empty() {
        Grasp::ALL.to_vec()
    } else {
        untried
    };
    let grasp = *pool.choose(rng).expect("16 grasps");
    Choice {
        grasp,
        reason: format!("random among {} untried grasps", pool.len()),
    }
}

/// Always a grasp that succeeds on the object (when one does): the floor of 1 attempt.
#[derive(Debug, Clone)]
pub struct OraclePolicy {
    /// For each catalogue object, its successful grasps.
    pub successes: Vec<Vec<Grasp>>,
}

impl Policy for OraclePolicy {
    fn name(&self) -> String {
        "oracle".to_owned()
    }

    fn explain(
        &self,
        situation: &Situation<'_>,
        rng: &mut StdRng,
    ) -> Result<Explained, PolicyError> {
        let known = &self.successes[situation.object.index];
        Ok(Explained::Baseline(match known.choose(rng) {
            Some(grasp) => Choice {
                grasp: *grasp,
                reason: "a grasp the simulator says succeeds".to_owned(),
            },
            None => untried_at_random(situation.tried, rng),
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::Perceived;
    use crate::store::KnowledgeStore;
    use oxigraph::model::NamedNode;
    use rand::SeedableRng;

    /// Random without replacement needs 17 / (k + 1) attempts on average with k successes in 16.
    #[test]
    fn random_matches_seventeen_over_k_plus_one() {
        let store = KnowledgeStore::new();
        let object = Perceived {
            index: 0,
            shape: NamedNode::new_unchecked("https://w3id.org/afford/grasping#box"),
            size: NamedNode::new_unchecked("https://w3id.org/afford/grasping#small"),
        };
        let mut rng = StdRng::seed_from_u64(11);
        for k in [1usize, 4, 9] {
            let successes: Vec<Grasp> = Grasp::ALL[..k].to_vec();
            let visits = 20_000;
            let mut total = 0usize;
            for _ in 0..visits {
                let mut tried = Vec::new();
                loop {
                    let situation = Situation {
                        store: &store,
                        object: &object,
                        tried: &tried,
                    };
                    let grasp = RandomPolicy.choose(&situation, &mut rng).unwrap().grasp;
                    tried.push(grasp);
                    if successes.contains(&grasp) {
                        break;
                    }
                }
                total += tried.len();
            }
            let mean = total as f64 / visits as f64;
            let expected = 17.0 / (k as f64 + 1.0);
            assert!(
                (mean - expected).abs() < 0.05 * expected,
                "k = {k}: mean {mean}, expected {expected}"
            );
        }
    }
}
