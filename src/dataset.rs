//! The training set: every catalogue object × 16 grasps, simulated (144 episodes for the lab), as
//! the CSV of the design, as triples of the ontology, and as the outcome table experiments read.

use crate::catalogue::{Catalogue, CatalogueError};
use crate::domain::{Grasp, Outcome};
use crate::failure::EngineError;
use crate::ontology::vocab::local_name;
use crate::simulation::quality::{self, GraspQuality};
use crate::simulation::{self, Episode, EpisodeConfig};
use crate::world::OutcomeTable;

/// Why a dataset cannot be simulated or written: an object the simulator cannot model (bad
/// input), or a hull or an encoder failing (the engine).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DatasetError {
    /// A catalogue object cannot be simulated.
    #[error(transparent)]
    Catalogue(#[from] CatalogueError),
    /// The engine failed.
    #[error(transparent)]
    Engine(#[from] EngineError),
}

/// One simulated instance of the training set.
#[derive(Debug, Clone)]
pub struct Instance {
    /// Catalogue index of the object.
    pub object: usize,
    /// The grasp.
    pub grasp: Grasp,
    /// What happened.
    pub episode: Episode,
    /// Epsilon and volume of the wrench space of the squeeze's contacts, when measured
    /// ([`Dataset::measure_quality`]); it never feeds back into outcomes.
    pub quality: Option<GraspQuality>,
}

/// The simulated training set.
#[derive(Debug, Clone)]
pub struct Dataset {
    /// Instances, object-major, then grasp order.
    pub instances: Vec<Instance>,
}

impl Dataset {
    /// Simulate every catalogue object × 16 grasps in parallel (order independent of threads).
    pub fn simulate(catalogue: &Catalogue, config: &EpisodeConfig) -> Result<Self, DatasetError> {
        let models = catalogue
            .objects
            .iter()
            .map(|o| o.model())
            .collect::<Result<Vec<_>, _>>()?;
        let instances = simulation::simulate_all(&models, config)
            .into_iter()
            .map(|(object, grasp, episode)| {
                let episode = episode.map_err(|e| CatalogueError {
                    iri: catalogue.objects[object].iri.as_str().to_owned(),
                    message: e.to_string(),
                })?;
                Ok(Instance {
                    object,
                    grasp,
                    episode,
                    quality: None,
                })
            })
            .collect::<Result<Vec<_>, DatasetError>>()?;
        Ok(Dataset { instances })
    }

    /// Measure every instance's grasp quality from its squeeze's contacts (in parallel): what
    /// `afford dataset` reports; experiments need the outcomes only, and skip its cost.
    pub fn measure_quality(&mut self, catalogue: &Catalogue) -> Result<(), DatasetError> {
        use rayon::prelude::*;
        let models = catalogue
            .objects
            .iter()
            .map(|o| o.model())
            .collect::<Result<Vec<_>, _>>()?;
        self.instances
            .par_iter_mut()
            .try_for_each(|instance| -> Result<(), DatasetError> {
                let measured = quality::grasp_quality(
                    &instance.episode.squeeze_contacts,
                    quality::characteristic_length(&models[instance.object]),
                )
                .map_err(|e| EngineError::Quality {
                    iri: catalogue.objects[instance.object].iri.as_str().to_owned(),
                    grasp: instance.grasp.to_string(),
                    message: e.to_string(),
                })?;
                instance.quality = Some(measured);
                Ok(())
            })
    }

    /// The outcome table experiments read.
    pub fn outcome_table(&self, catalogue: &Catalogue) -> OutcomeTable {
        let mut outcomes = vec![[Outcome::SimulationError; 16]; catalogue.objects.len()];
        for instance in &self.instances {
            outcomes[instance.object][instance.grasp.index()] = instance.episode.outcome;
        }
        OutcomeTable {
            objects: catalogue.objects.iter().map(|o| o.id.clone()).collect(),
            outcomes,
        }
    }

    /// The CSV of the design:
    /// `object,shape,size,region,force,force_newtons,mass_kg,friction,outcome,lift_height_m,slip_m,peak_force_n`
    /// and, after those, `epsilon,volume` (the grasp's quality), `steps,cause`.
    pub fn to_csv(&self, catalogue: &Catalogue) -> Result<Vec<u8>, DatasetError> {
        let mut writer = csv::Writer::from_writer(Vec::new());
        let csv_error = |e: csv::Error| EngineError::Csv {
            what: "dataset",
            message: e.to_string(),
        };
        writer
            .write_record([
                "object",
                "shape",
                "size",
                "region",
                "force",
                "force_newtons",
                "mass_kg",
                "friction",
                "outcome",
                "lift_height_m",
                "slip_m",
                "peak_force_n",
                "epsilon",
                "volume",
                "steps",
                "cause",
            ])
            .map_err(csv_error)?;
        for instance in &self.instances {
            let object = &catalogue.objects[instance.object];
            let episode = &instance.episode;
            let name = |node: &Option<oxigraph::model::NamedNode>| {
                node.as_ref()
                    .map(|n| local_name(n.as_str()).to_owned())
                    .unwrap_or_default()
            };
            writer
                .write_record([
                    object.id.clone(),
                    name(&object.shape),
                    name(&object.size),
                    instance.grasp.region.name().to_owned(),
                    instance.grasp.force.name().to_owned(),
                    format!("{:.3}", episode.force_newtons),
                    format!("{}", object.mass.unwrap_or_default()),
                    format!("{}", object.friction.unwrap_or_default()),
                    episode.outcome.name().to_owned(),
                    format!("{:.4}", episode.lift_height_m),
                    format!("{:.4}", episode.slip_m),
                    format!("{:.3}", episode.peak_force_n),
                    instance
                        .quality
                        .map_or(String::new(), |q| format!("{:.6}", q.epsilon)),
                    instance
                        .quality
                        .map_or(String::new(), |q| format!("{:.6}", q.volume)),
                    episode.steps.to_string(),
                    episode.cause.clone(),
                ])
                .map_err(csv_error)?;
        }
        writer.into_inner().map_err(|e| {
            EngineError::Csv {
                what: "dataset",
                message: e.to_string(),
            }
            .into()
        })
    }

    /// A table of outcomes, one line per object, for people.
    pub fn summary(&self, catalogue: &Catalogue) -> String {
        outcome_summary(&self.outcome_table(catalogue))
    }
}

/// A table of outcomes, one line per object and a column per grasp, for people.
pub fn outcome_summary(table: &OutcomeTable) -> String {
    let mut out = format!("{:<16}", "object");
    for grasp in Grasp::ALL {
        out += &format!(" {:>3}", short_grasp(grasp));
    }
    out.push('\n');
    for (object, row) in table.objects.iter().zip(&table.outcomes) {
        out += &format!("{object:<16}");
        for outcome in row {
            out += &format!(" {:>3}", short_outcome(*outcome));
        }
        out.push('\n');
    }
    out += "S success, P position error, G grasp error, L lift error, X simulation error; \
            columns: region (b m t a) and force (0 none, 1 small, 2 medium, 3 large)\n";
    out
}

fn short_grasp(grasp: Grasp) -> String {
    format!("{}{}", &grasp.region.name()[..1], grasp.force.index())
}

fn short_outcome(outcome: Outcome) -> &'static str {
    match outcome {
        Outcome::Success => "S",
        Outcome::PositionError => "P",
        Outcome::GraspError => "G",
        Outcome::LiftError => "L",
        Outcome::SimulationError => "X",
    }
}
