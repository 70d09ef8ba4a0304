//! The uncertain world: noise levels, and for each object and grasp K noisy episodes (the object
//! a little off where the hand aims, turned, its friction off), one of which each attempt meets.

use super::{World, WorldError};
use crate::catalogue::Catalogue;
use crate::domain::{Grasp, Outcome, derive_seed};
use crate::setting::{BadValue, Setting};
use crate::simulation::{self, EpisodeConfig, Noise};
use rand::prelude::*;
use rand::rngs::StdRng;
use rayon::prelude::*;

/// The highest noise level `--noise` accepts.
pub const MAX_NOISE_LEVEL: u8 = 3;

/// The noise of a level, as standard deviations: level L is L × (5 mm of position in x and y, 5° of
/// yaw, 10 % of friction). Level 1 is what a good table-top vision pipeline leaves; level 3
/// (15 mm, 15°, 30 %) is a poor one, and already more than the pads' 15 mm pre-shape margin.
pub fn noise_level(level: u8) -> Result<Noise, BadValue> {
    if level > MAX_NOISE_LEVEL {
        return Err(noise_refused(&level.to_string()));
    }
    let scale = f64::from(level);
    Ok(Noise {
        position_m: 0.005 * scale,
        yaw_rad: (5.0 * scale).to_radians(),
        friction_rel: 0.10 * scale,
    })
}

fn noise_refused(value: &str) -> BadValue {
    BadValue {
        setting: Setting::NoiseLevel,
        value: value.to_owned(),
        expected: format!("a level from 0 (nominal) to {MAX_NOISE_LEVEL}"),
    }
}

/// A noise level as text (a `--noise` argument): a level from 0 to [`MAX_NOISE_LEVEL`].
pub fn parse_noise_level(text: &str) -> Result<u8, BadValue> {
    text.trim()
        .parse::<u8>()
        .ok()
        .filter(|level| *level <= MAX_NOISE_LEVEL)
        .ok_or_else(|| noise_refused(text))
}

/// Noisy episodes simulated per object and grasp unless told otherwise.
pub const DEFAULT_EPISODES: usize = 8;

/// The seed of episode `k` of a grasp on an object in a bank seeded with `seed`: the batch seed
/// of episode `k` (splitmix64 of the pair) through the simulator's per-episode derivation, so the
/// K episodes of one cell are independent and none depends on scheduling.
pub fn bank_episode_seed(seed: u64, object: usize, grasp: Grasp, k: usize) -> u64 {
    simulation::episode_seed(derive_seed(seed, k as u64), object, grasp)
}

/// The uncertain world: for each object and grasp, K noisy episodes; an attempt is one of them,
/// drawn uniformly with the world's stream for that attempt.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EpisodeBank {
    /// Object identifiers, in catalogue order.
    pub objects: Vec<String>,
    /// Episodes per object and grasp (K).
    pub episodes: usize,
    /// `outcomes[object][grasp index * K + k]`.
    pub outcomes: Vec<Vec<Outcome>>,
}

impl EpisodeBank {
    /// Simulate K episodes of every grasp on every catalogue object with `noise`, in parallel on
    /// rayon's current pool; episode seeds come from `seed` ([`bank_episode_seed`]).
    pub fn simulate(
        catalogue: &Catalogue,
        base: &EpisodeConfig,
        noise: Noise,
        seed: u64,
        episodes: usize,
    ) -> Result<Self, WorldError> {
        Self::simulate_with(catalogue, base, noise, (seed, episodes), &|| {})
    }

    /// [`EpisodeBank::simulate`], calling `progress` once per episode simulated (from any
    /// worker thread).
    pub fn simulate_with(
        catalogue: &Catalogue,
        base: &EpisodeConfig,
        noise: Noise,
        (seed, episodes): (u64, usize),
        progress: &(dyn Fn() + Sync),
    ) -> Result<Self, WorldError> {
        if episodes == 0 {
            return Err(BadValue {
                setting: Setting::Episodes,
                value: episodes.to_string(),
                expected: "at least 1".to_owned(),
            }
            .into());
        }
        let models = catalogue
            .objects
            .iter()
            .map(|o| o.model())
            .collect::<Result<Vec<_>, _>>()?;
        let jobs: Vec<(usize, Grasp, usize)> = (0..models.len())
            .flat_map(|object| {
                Grasp::ALL
                    .into_iter()
                    .flat_map(move |grasp| (0..episodes).map(move |k| (object, grasp, k)))
            })
            .collect();
        // Collected in job order: object-major, then grasp, then k, whatever the threads.
        let flat = jobs
            .into_par_iter()
            .map(|(object, grasp, k)| {
                let config = EpisodeConfig {
                    noise,
                    noise_seed: Some(bank_episode_seed(seed, object, grasp, k)),
                    record_frames: false,
                    ..base.clone()
                };
                let episode = simulation::simulate(&models[object], grasp, &config);
                progress();
                episode.map(|episode| episode.outcome).map_err(|e| {
                    crate::catalogue::CatalogueError {
                        iri: catalogue.objects[object].iri.as_str().to_owned(),
                        message: e.to_string(),
                    }
                })
            })
            .collect::<Result<Vec<Outcome>, crate::catalogue::CatalogueError>>()?;
        let per_object = Grasp::ALL.len() * episodes;
        Ok(EpisodeBank {
            objects: catalogue.objects.iter().map(|o| o.id.clone()).collect(),
            episodes,
            outcomes: flat.chunks(per_object).map(<[Outcome]>::to_vec).collect(),
        })
    }

    /// The K outcomes of a grasp on an object.
    pub fn cell(&self, object: usize, grasp: Grasp) -> &[Outcome] {
        let start = grasp.index() * self.episodes;
        &self.outcomes[object][start..start + self.episodes]
    }

    /// The share of a cell's episodes that succeed, for each object and grasp.
    pub fn success_rates(&self) -> Vec<[f64; 16]> {
        (0..self.outcomes.len())
            .map(|object| {
                Grasp::ALL.map(|grasp| {
                    let cell = self.cell(object, grasp);
                    cell.iter().filter(|o| o.is_success()).count() as f64 / cell.len() as f64
                })
            })
            .collect()
    }
}

impl World for EpisodeBank {
    fn outcome(&self, object: usize, grasp: Grasp, rng: &mut StdRng) -> Outcome {
        let cell = self.cell(object, grasp);
        cell[rng.random_range(0..cell.len())]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalogue::{Catalogue, CatalogueObject};
    use crate::dataset::Dataset;
    use crate::world::OutcomeTable;
    use rand::SeedableRng;

    /// Two objects of the shipped catalogue (a small bottle and a small box) keep the tests quick.
    fn catalogue() -> Catalogue {
        let full = crate::session::Session::open(&Default::default())
            .unwrap()
            .catalogue;
        let objects: Vec<CatalogueObject> = full
            .objects
            .into_iter()
            .filter(|o| o.id == "coke-small" || o.id == "saltbox-small")
            .collect();
        assert_eq!(objects.len(), 2);
        Catalogue { objects }
    }

    #[test]
    fn levels_scale_linearly_and_stop_at_three() {
        assert_eq!(noise_level(0).unwrap(), Noise::NONE);
        let one = noise_level(1).unwrap();
        assert_eq!(one.position_m, 0.005);
        assert!((one.yaw_rad.to_degrees() - 5.0).abs() < 1e-12);
        assert_eq!(one.friction_rel, 0.1);
        let three = noise_level(3).unwrap();
        assert!((three.position_m - 0.015).abs() < 1e-15);
        let error = noise_level(7).unwrap_err().to_string();
        assert_eq!(
            error,
            "noise level 7: expected a level from 0 (nominal) to 3"
        );
    }

    #[test]
    fn the_nominal_table_draws_nothing() {
        let table = OutcomeTable {
            objects: vec!["a".to_owned()],
            outcomes: vec![[Outcome::GraspError; 16]],
        };
        let mut rng = StdRng::seed_from_u64(5);
        let mut untouched = StdRng::seed_from_u64(5);
        assert_eq!(
            table.outcome(0, Grasp::ALL[3], &mut rng),
            Outcome::GraspError
        );
        assert_eq!(rng.random::<u64>(), untouched.random::<u64>());
    }

    #[test]
    fn bank_without_noise_is_the_nominal_table() {
        let catalogue = catalogue();
        let config = EpisodeConfig::default();
        let table = Dataset::simulate(&catalogue, &config)
            .unwrap()
            .outcome_table(&catalogue);
        let bank = EpisodeBank::simulate(&catalogue, &config, Noise::NONE, 9, 2).unwrap();
        assert_eq!(bank.objects, table.objects);
        let mut rng = StdRng::seed_from_u64(1);
        for object in 0..2 {
            for grasp in Grasp::ALL {
                let nominal = table.outcomes[object][grasp.index()];
                assert!(bank.cell(object, grasp).iter().all(|o| *o == nominal));
                assert_eq!(bank.outcome(object, grasp, &mut rng), nominal);
            }
        }
    }

    #[test]
    fn bank_is_deterministic_for_a_seed_and_noise_changes_it() {
        let catalogue = catalogue();
        let config = EpisodeConfig::default();
        // Level 3 so that some cell of the two objects differs from the nominal outcome.
        let noise = noise_level(3).unwrap();
        let build = |seed, threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| EpisodeBank::simulate(&catalogue, &config, noise, seed, 3).unwrap())
        };
        let bank = build(4, 1);
        assert_eq!(bank, build(4, 2), "same seed, other thread count");
        assert_eq!(bank.outcomes[0].len(), 16 * 3);
        let nominal = EpisodeBank::simulate(&catalogue, &config, Noise::NONE, 4, 3).unwrap();
        assert_ne!(bank, nominal, "level 3 noise changes some outcome");
        assert_ne!(bank, build(5, 2), "another seed, another bank");
        // Draws come from the cell: the same RNG gives the same outcomes.
        let draws = |seed| {
            let mut rng = StdRng::seed_from_u64(seed);
            (0..64)
                .map(|i| bank.outcome(i % 2, Grasp::ALL[i % 16], &mut rng))
                .collect::<Vec<_>>()
        };
        assert_eq!(draws(8), draws(8));
    }

    #[test]
    fn zero_episodes_are_refused() {
        let error =
            EpisodeBank::simulate(&catalogue(), &EpisodeConfig::default(), Noise::NONE, 1, 0)
                .unwrap_err();
        assert_eq!(
            error.to_string(),
            "episodes per grasp 0: expected at least 1"
        );
    }
}
