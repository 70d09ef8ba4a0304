//! The world an experiment runs in, made one value: the objects it visits (as the policies
//! perceive them), where each attempt's outcome comes from, and what an oracle knows. It is either
//! the simulated catalogue (nominal or noisy) or an outcome table read from a file.

use super::perceive_catalogue;
use super::protocol::Protocol;
use crate::catalogue::Catalogue;
use crate::dataset::Dataset;
use crate::domain::Grasp;
use crate::error::Error;
use crate::policy::Perceived;
use crate::simulation::EpisodeConfig;
use crate::world::OutcomeTable;
use crate::world::TableWorld;
use crate::world::{EpisodeBank, World, noise_level};

/// Where the attempts' outcomes come from.
pub enum Outcomes {
    /// The simulator's one episode per object and grasp.
    Nominal(OutcomeTable),
    /// K noisy episodes per object and grasp, one drawn per attempt.
    Noisy {
        /// The noise level (1 to 3).
        level: u8,
        /// The episodes.
        bank: EpisodeBank,
    },
    /// An outcome table given as a file.
    Table(TableWorld),
}

/// The visited objects and their world.
pub struct Visits {
    /// Object identifiers, in visit-index order.
    pub ids: Vec<String>,
    /// How the policies perceive each object.
    pub perceived: Vec<Perceived>,
    /// Where outcomes come from.
    pub outcomes: Outcomes,
    /// For each object, the grasps an oracle takes (the nominal successes, or a table's best).
    pub oracle: Vec<Vec<Grasp>>,
    /// How a trial visits them: one block (the paper's), or several in turn (a transfer).
    pub protocol: Protocol,
}

impl Visits {
    /// The simulated catalogue: the nominal table always (the oracle reads it), and at noise
    /// level 1-3 a bank of `episodes` noisy episodes per object and grasp seeded from `seed`.
    /// Simulation runs on rayon's current pool.
    pub fn simulated(
        catalogue: &Catalogue,
        config: &EpisodeConfig,
        level: u8,
        episodes: usize,
        seed: u64,
    ) -> Result<Visits, Error> {
        Self::simulated_with(catalogue, config, level, (episodes, seed), &|| {})
    }

    /// [`Visits::simulated`], calling `progress` once per noisy episode of the bank simulated.
    pub fn simulated_with(
        catalogue: &Catalogue,
        config: &EpisodeConfig,
        level: u8,
        (episodes, seed): (usize, u64),
        progress: &(dyn Fn() + Sync),
    ) -> Result<Visits, Error> {
        let noise = noise_level(level)?;
        let perceived = perceive_catalogue(catalogue)?;
        let nominal = Dataset::simulate(catalogue, config)?.outcome_table(catalogue);
        let oracle = nominal.successes();
        let outcomes = if level == 0 {
            Outcomes::Nominal(nominal)
        } else {
            let bank =
                EpisodeBank::simulate_with(catalogue, config, noise, (seed, episodes), progress)?;
            Outcomes::Noisy { level, bank }
        };
        Ok(Visits {
            ids: catalogue.objects.iter().map(|o| o.id.clone()).collect(),
            protocol: Protocol::single(perceived.len()),
            perceived,
            outcomes,
            oracle,
        })
    }

    /// An outcome table's objects and outcomes.
    pub fn table(table: TableWorld) -> Visits {
        Visits {
            ids: table.table.objects.clone(),
            protocol: Protocol::single(table.objects.len()),
            perceived: table.perceived(),
            oracle: table.best_grasps(),
            outcomes: Outcomes::Table(table),
        }
    }

    /// The same visits in blocks of these sizes, one after the other in each trial.
    pub fn in_blocks(mut self, sizes: &[usize]) -> Visits {
        let mut start = 0;
        let blocks = sizes
            .iter()
            .map(|n| {
                start += n;
                start - n..start
            })
            .collect();
        self.protocol = Protocol::new(blocks);
        self
    }

    /// The world attempts draw from.
    pub fn world(&self) -> &dyn World {
        match &self.outcomes {
            Outcomes::Nominal(table) => table,
            Outcomes::Noisy { bank, .. } => bank,
            Outcomes::Table(table) => table,
        }
    }

    /// The world in a few words, for the header of every printed figure.
    pub fn describe(&self) -> String {
        match &self.outcomes {
            Outcomes::Nominal(_) => "simulated, nominal".to_owned(),
            Outcomes::Noisy { level, bank } => format!(
                "simulated, noise {level} ({} episodes per grasp)",
                bank.episodes
            ),
            Outcomes::Table(table) => format!(
                "outcome table {}{}",
                table.source_name,
                if table.p_success.is_some() {
                    " (stochastic)"
                } else {
                    ""
                }
            ),
        }
    }
}
