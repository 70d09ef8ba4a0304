//! One grasp attempt: place the object, check the pose can be reached, run the phases and
//! classify what happened.
//!
//! `setup` makes the configuration concrete (placement, noise, grasp and approach poses, reach);
//! `phases` moves the hand through approach, close, squeeze, lift and hold; `classify` judges
//! each phase's readings (touch, push, hold, slip) into an outcome and its cause; `record` keeps
//! the storyboard's frames; this file holds the run's state and the checks every step makes.

mod classify;
mod phases;
mod profile;
mod record;
mod setup;

use super::gripper::Gripper;
use super::model::ObjectModel;
use super::quality::Contact;
use super::world::{Solver, World};
use super::{Episode, EpisodeConfig, Frame, Phase};
use crate::domain::{Outcome, Region};
use setup::Setup;

/// Contacts sunk this deep mean the contact model broke down (m); a valid 20 N squeeze sinks
/// the pads about a millimetre.
const PENETRATION_BOUND_M: f64 = 0.01;
/// Faster than this, the object has been flung by a solver blow-up (m/s).
const SPEED_BOUND_M_S: f64 = 10.0;

/// How far the hand must open for a grasp at `region`: the object's extent across the pads at
/// the grasp height (m), as an episode measures it before any physics (a position error when
/// it exceeds the hand's opening).
pub fn width_to_open(object: &ObjectModel, region: Region, config: &EpisodeConfig) -> f64 {
    setup::setup(object, region, config).across
}

pub(crate) fn run(
    object: &ObjectModel,
    region: Region,
    force_n: f64,
    config: &EpisodeConfig,
) -> Episode {
    let setup = setup::setup(object, region, config);
    let mut run = Runner::new(object, region, &setup, force_n, config);
    if let Some(cause) = setup::unreachable_cause(&setup, &config.gripper) {
        run.record_pose(setup.grasp_pose);
        return run.finish(Outcome::PositionError, cause);
    }
    run.execute()
}

/// Why a run ended before its natural end: the outcome and its cause.
struct Stop(Outcome, String);

struct Runner<'a> {
    object: &'a ObjectModel,
    region: Region,
    setup: &'a Setup,
    config: &'a EpisodeConfig,
    gripper: &'a Gripper,
    force_n: f64,
    world: World,
    dt: f64,
    steps: u32,
    phase: Phase,
    frames: Vec<Frame>,
    peak_force_n: f64,
    grip_force_n: f64,
    start_com: [f64; 3],
    lift_height_m: f64,
    slip_m: f64,
    penetration_m: f64,
    /// The pads' contacts on the object at the end of the squeeze.
    squeeze_contacts: Vec<Contact>,
    /// Deeper than this into a part, a contact has broken down (m): the fixed bound, or half
    /// the part's thinnest extent, past which a pad is going through it.
    penetration_bounds: Vec<f64>,
}

impl<'a> Runner<'a> {
    fn new(
        object: &'a ObjectModel,
        region: Region,
        setup: &'a Setup,
        force_n: f64,
        config: &'a EpisodeConfig,
    ) -> Self {
        let world = World::build(
            object,
            setup.placement,
            &config.gripper,
            setup.approach_start,
            setup.preshape,
            Solver {
                timestep_s: config.timestep_s,
                iterations: config.solver_iterations,
            },
        );
        let start_com = world.object_com();
        Runner {
            object,
            region,
            setup,
            config,
            gripper: &config.gripper,
            force_n,
            dt: world.dt(),
            world,
            steps: 0,
            phase: Phase::Approach,
            frames: Vec::new(),
            peak_force_n: 0.0,
            grip_force_n: 0.0,
            start_com,
            lift_height_m: 0.0,
            slip_m: 0.0,
            penetration_m: 0.0,
            squeeze_contacts: Vec::new(),
            penetration_bounds: object
                .parts()
                .iter()
                .map(|part| {
                    let thinnest = part
                        .shape
                        .extents()
                        .into_iter()
                        .fold(f64::INFINITY, f64::min);
                    PENETRATION_BOUND_M.min(thinnest / 2.0)
                })
                .collect(),
        }
    }

    fn finish(self, outcome: Outcome, cause: String) -> Episode {
        Episode {
            region: self.region,
            outcome,
            cause,
            force_newtons: self.force_n,
            grip_force_n: self.grip_force_n,
            lift_height_m: self.lift_height_m,
            slip_m: self.slip_m,
            peak_force_n: self.peak_force_n,
            penetration_m: self.penetration_m,
            steps: self.steps,
            frames: self.frames,
            squeeze_contacts: self.squeeze_contacts,
        }
    }

    fn execute(mut self) -> Episode {
        let result = self
            .approach()
            .and_then(|()| self.close())
            .and_then(|()| self.squeeze())
            .and_then(|()| self.lift_and_hold());
        self.record();
        match result {
            Ok(cause) => self.finish(Outcome::Success, cause),
            Err(Stop(outcome, cause)) => self.finish(outcome, cause),
        }
    }

    /// One physics step, with the checks that hold in every phase.
    fn step(&mut self) -> Result<[f64; 2], Stop> {
        self.world.step();
        self.steps += 1;
        if self.world.went_non_finite() {
            return Err(Stop(
                Outcome::SimulationError,
                format!(
                    "the physics state became non-finite during the {}",
                    self.phase.name()
                ),
            ));
        }
        let depths = self.world.deepest_penetrations();
        for (depth, bound) in depths.iter().zip(&self.penetration_bounds) {
            self.penetration_m = self.penetration_m.max(*depth);
            if depth > bound {
                return Err(Stop(
                    Outcome::SimulationError,
                    format!(
                        "contacts sank {:.1} mm into the object during the {}, past the {:.1} mm bound of a valid contact",
                        depth * 1000.0,
                        self.phase.name(),
                        bound * 1000.0
                    ),
                ));
            }
        }
        let speed = self.world.object_speed();
        if speed > SPEED_BOUND_M_S {
            return Err(Stop(
                Outcome::SimulationError,
                format!(
                    "the object was flung at {speed:.0} m/s during the {}",
                    self.phase.name()
                ),
            ));
        }
        let forces = self.world.pad_forces();
        if self.phase != Phase::Approach {
            self.peak_force_n = self.peak_force_n.max(forces[0]).max(forces[1]);
        }
        if self.config.record_frames && self.steps.is_multiple_of(record::FRAME_EVERY) {
            self.record_with(forces);
        }
        Ok(forces)
    }
}
