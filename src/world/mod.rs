//! The worlds attempts happen in, below the experiment that visits them and the files that
//! describe them: the outcome table the simulator gave (nominal), a table read from a file
//! (deterministic or stochastic), and the bank of noisy episodes (`bank`). A world answers one
//! question: what happens when this grasp is tried on this object. Reading a table from a file,
//! which needs the ontology's names, is `outcomes`' job; simulating the episodes, `simulation`'s.

mod bank;

pub use bank::{
    DEFAULT_EPISODES, EpisodeBank, MAX_NOISE_LEVEL, bank_episode_seed, noise_level,
    parse_noise_level,
};

use crate::catalogue::CatalogueError;
use crate::domain::{Grasp, Outcome};
use crate::setting::BadValue;
use oxigraph::model::NamedNode;
use rand::RngExt;
use rand::rngs::StdRng;

/// What can go wrong in making a world: a setting's value, or a catalogue object the simulator
/// cannot model. Both are the input's fault.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WorldError {
    /// A setting's value (noise level, episodes) is outside what it may be.
    #[error(transparent)]
    BadValue(#[from] BadValue),
    /// A catalogue object cannot be simulated.
    #[error(transparent)]
    Catalogue(#[from] CatalogueError),
}

/// Where an attempt's outcome comes from.
pub trait World: Sync {
    /// The outcome of one attempt of `grasp` on catalogue object `object`. A world may draw from
    /// `rng`, the world's own stream for this attempt (`experiment::attempt_stream`), never the
    /// policy's; the nominal one draws nothing.
    fn outcome(&self, object: usize, grasp: Grasp, rng: &mut StdRng) -> Outcome;
}

impl World for OutcomeTable {
    fn outcome(&self, object: usize, grasp: Grasp, _rng: &mut StdRng) -> Outcome {
        self.outcomes[object][grasp.index()]
    }
}

/// The outcome of every grasp on every object, as the simulator gave it (nominal world).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutcomeTable {
    /// Object identifiers, in catalogue order.
    pub objects: Vec<String>,
    /// `outcomes[object][grasp index]`.
    pub outcomes: Vec<[Outcome; 16]>,
}

impl OutcomeTable {
    /// The successful grasps of each object.
    pub fn successes(&self) -> Vec<Vec<Grasp>> {
        self.outcomes
            .iter()
            .map(|row| {
                Grasp::ALL
                    .into_iter()
                    .filter(|g| row[g.index()].is_success())
                    .collect()
            })
            .collect()
    }
}

/// An object a table describes: its identifier and how policies perceive it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TableObject {
    /// `shape-size` (`cylinder-small`), or the table's `object` cell.
    pub id: String,
    /// The shape value.
    pub shape: NamedNode,
    /// The size value.
    pub size: NamedNode,
}

/// A world read from an outcome table.
#[derive(Debug, Clone, PartialEq)]
pub struct TableWorld {
    /// The file it came from.
    pub source_name: String,
    /// The objects visited, in the order the table first names them.
    pub objects: Vec<TableObject>,
    /// Each object's 16 outcomes: success, or the row's failure kind.
    pub table: OutcomeTable,
    /// `p_success[object][grasp index]`, when the table has that column.
    pub p_success: Option<Vec<[f64; 16]>>,
}

impl TableWorld {
    /// For each object, the grasps an oracle takes: the successes of a deterministic table, or
    /// the grasps of the highest success probability (above 0) of a stochastic one.
    pub fn best_grasps(&self) -> Vec<Vec<Grasp>> {
        let Some(p) = &self.p_success else {
            return self.table.successes();
        };
        p.iter()
            .map(|row| {
                let best = row.iter().copied().fold(0.0, f64::max);
                Grasp::ALL
                    .into_iter()
                    .filter(|g| best > 0.0 && row[g.index()] == best)
                    .collect()
            })
            .collect()
    }
}

impl World for TableWorld {
    /// A deterministic table draws nothing; a stochastic one draws one Bernoulli from `rng`.
    fn outcome(&self, object: usize, grasp: Grasp, rng: &mut StdRng) -> Outcome {
        let recorded = self.table.outcomes[object][grasp.index()];
        match &self.p_success {
            None => recorded,
            Some(p) if rng.random_bool(p[object][grasp.index()]) => Outcome::Success,
            Some(_) => recorded,
        }
    }
}
