//! The physics simulator: one grasp attempt on one object, run in rapier3d.
//!
//! [`simulate`] builds a world with a static table (top at z = 0), the object resting on it and a
//! two-finger hand (a kinematic palm, two fingers on force-limited prismatic drives), then runs the
//! grasp's phases:
//!
//! 1. **approach**: the hand, pre-shaped 15 mm wider than the object on each side, moves in to
//!    the grasp pose (horizontally for a side grasp, downwards for a top grasp);
//! 2. **close**: the fingers close with the touch force until each pad meets the object;
//! 3. **squeeze**: the pad force ramps to the grasp's force level;
//! 4. **lift**: the hand rises 200 mm (the paper's success height) on a trapezoidal profile;
//! 5. **hold**: the hand stays still for half a second.
//!
//! The [`Outcome`] comes from what happens: the pose cannot be reached
//! ([`Outcome::PositionError`]), the fingers find nothing to hold or the object never leaves the
//! table ([`Outcome::GraspError`]), the object slips, turns or drops out of the fingers on the
//! way up ([`Outcome::LiftError`]), or the physics stops being valid
//! ([`Outcome::SimulationError`]). [`Episode::cause`] says which physical fact decided it.
//!
//! Regions come from the object's bounding box, as in the paper: Bottom, Middle and Top are side
//! grasps at the centres of the box's three height segments, closing across its narrower
//! horizontal dimension; Above is a top grasp whose fingertips reach one pad length below the top.
//!
//! Forces are measured, not assumed: a pad's normal force is the contact impulse over the step.
//! The world runs at 240 Hz with 6 solver iterations, contacts stiffened to 120 Hz and rapier's
//! simplified (per-manifold) friction. Measured on the catalogues' objects built through their
//! adapter (tests/physics.rs, which fails outside the bounds in brackets): the pads press with
//! 0.971 to 1.023 times the commanded force at the end of the squeeze [0.96, 1.04] (the lab's
//! nine, the Barrett pinch), and the least force that lifts an object on a straight side is 0.971
//! to 1.015 times Coulomb's m (g + a) / (2 µ) [0.96, 1.025], for every hand that can press that
//! force and every catalogue (the exceptions that test names aside). So friction carries up to 3 % more than 2 µ F:
//! during the lift the contact impulse rises a few percent above the drive's force limit (the
//! peak pad force at the threshold is 1.03 to 1.08 times it for side grasps). At rapier's game
//! defaults (60 Hz, soft contacts) the pads sink one to two centimetres into a squeezed object.
//!
//! Friction: every collider combines by `Min` and all but the object have µ = 2, so the pads
//! (and the table) act on the object with the object's own µ, the catalogue's figure.
//!
//! The simulation takes plain geometry and parameters; it never reads the store.

mod episode;
mod gripper;
mod model;
pub mod quality;
mod svg;
mod world;

#[cfg(test)]
mod tests;

use rayon::prelude::*;

use crate::domain::{Grasp, Outcome, Region};

pub use episode::width_to_open;
pub use gripper::Gripper;
pub use model::{Geometry, ObjectModel, Part, PartShape, SimulationError};
pub use svg::render_svg;

/// Random perturbations of an episode, as standard deviations of normal distributions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    /// Object position error in x and y (m): where the object is versus where the hand aims.
    pub position_m: f64,
    /// Object yaw error about the vertical (rad).
    pub yaw_rad: f64,
    /// Relative error of the friction coefficient (0.1 = 10 %).
    pub friction_rel: f64,
}

impl Noise {
    /// No perturbation: the nominal episode.
    pub const NONE: Noise = Noise {
        position_m: 0.0,
        yaw_rad: 0.0,
        friction_rel: 0.0,
    };

    fn is_none(&self) -> bool {
        *self == Noise::NONE
    }
}

impl Default for Noise {
    fn default() -> Self {
        Noise::NONE
    }
}

/// How an episode is run: the hand, the noise, the solver and the motion profile.
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodeConfig {
    /// The gripper.
    pub gripper: Gripper,
    /// Perturbations, drawn only when `noise_seed` is set.
    pub noise: Noise,
    /// Seed of the noise draw; `None` runs the nominal episode whatever `noise` says.
    pub noise_seed: Option<u64>,
    /// Keep snapshots of the world for [`render_svg`].
    pub record_frames: bool,
    /// Physics timestep (s). 1/240 s: at 60 Hz rapier's soft contacts let the pads sink ~18 mm.
    pub timestep_s: f64,
    /// Constraint solver iterations (substeps) per step. 4, 6 and 8 give the same lifting
    /// thresholds; 6 keeps a margin at 1.3 × the cost of 4.
    pub solver_iterations: usize,
    /// How high the hand lifts (m); the paper counts contact held to 200 mm as success.
    pub lift_height_m: f64,
    /// Cruise speed of the lift (m/s); 0.25 m/s is a typical arm tool speed.
    pub lift_speed_m_s: f64,
    /// Acceleration and deceleration of the lift (m/s²); 1.2 m/s² is a typical arm default.
    pub lift_acceleration_m_s2: f64,
    /// How long the hand holds the object still at the top (s).
    pub hold_s: f64,
    /// Largest displacement of the object relative to the fingers that still counts as held
    /// (m). Rapier's contact compliance alone moves a held object by about a millimetre; 10 mm
    /// is gross slip.
    pub slip_tolerance_m: f64,
}

impl Default for EpisodeConfig {
    fn default() -> Self {
        EpisodeConfig {
            gripper: Gripper::default(),
            noise: Noise::NONE,
            noise_seed: None,
            record_frames: false,
            timestep_s: 1.0 / 240.0,
            solver_iterations: 6,
            lift_height_m: 0.2,
            lift_speed_m_s: 0.25,
            lift_acceleration_m_s2: 1.2,
            hold_s: 0.5,
            slip_tolerance_m: 0.01,
        }
    }
}

impl EpisodeConfig {
    fn validate(&self) -> Result<(), SimulationError> {
        self.gripper
            .validate()
            .map_err(SimulationError::BadConfig)?;
        let figures = [
            ("timestep_s", self.timestep_s),
            ("lift_height_m", self.lift_height_m),
            ("lift_speed_m_s", self.lift_speed_m_s),
            ("lift_acceleration_m_s2", self.lift_acceleration_m_s2),
            ("slip_tolerance_m", self.slip_tolerance_m),
        ];
        for (what, value) in figures {
            if !(value.is_finite() && value > 0.0) {
                return Err(SimulationError::BadConfig(format!(
                    "{what} must be positive, got {value}"
                )));
            }
        }
        if self.timestep_s > 0.05 {
            return Err(SimulationError::BadConfig(format!(
                "timestep_s {} is too coarse for contact (at most 0.05 s)",
                self.timestep_s
            )));
        }
        if !(self.hold_s.is_finite() && self.hold_s >= 0.0) {
            return Err(SimulationError::BadConfig(format!(
                "hold_s must be zero or positive, got {}",
                self.hold_s
            )));
        }
        if self.solver_iterations == 0 {
            return Err(SimulationError::BadConfig(
                "solver_iterations must be at least 1".to_owned(),
            ));
        }
        let noise = [
            self.noise.position_m,
            self.noise.yaw_rad,
            self.noise.friction_rel,
        ];
        if noise.iter().any(|n| !(n.is_finite() && *n >= 0.0)) {
            return Err(SimulationError::BadConfig(
                "noise standard deviations must be zero or positive".to_owned(),
            ));
        }
        Ok(())
    }
}

/// A phase of the grasp.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Phase {
    /// The open hand moves to the grasp pose.
    Approach,
    /// The fingers close onto the object.
    Close,
    /// The pad force ramps to the target.
    Squeeze,
    /// The hand rises.
    Lift,
    /// The hand holds still at the top.
    Hold,
}

impl Phase {
    /// A lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Approach => "approach",
            Phase::Close => "close",
            Phase::Squeeze => "squeeze",
            Phase::Lift => "lift",
            Phase::Hold => "hold",
        }
    }
}

/// An oriented box in the world frame (z up, table top at z = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxPose {
    /// Centre (m).
    pub centre: [f64; 3],
    /// Orientation as a unit quaternion [x, y, z, w].
    pub rotation: [f64; 4],
    /// Half extents along the box's own axes (m).
    pub half_extents: [f64; 3],
}

/// A snapshot of the world during an episode.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The phase the snapshot was taken in.
    pub phase: Phase,
    /// Simulated time (s).
    pub time_s: f64,
    /// The object's model frame (footprint centre at its base): position (m).
    pub object_position: [f64; 3],
    /// The object's model frame: orientation as a unit quaternion [x, y, z, w].
    pub object_rotation: [f64; 4],
    /// The palm.
    pub palm: BoxPose,
    /// The two pads.
    pub pads: [BoxPose; 2],
    /// The finger links between the palm and the pads (drawn only, they do not collide).
    pub links: [BoxPose; 2],
    /// Each pad's normal force on the object (N).
    pub pad_forces_n: [f64; 2],
}

/// What one grasp attempt did.
#[derive(Debug, Clone, PartialEq)]
pub struct Episode {
    /// The grasp region tried.
    pub region: Region,
    /// The outcome.
    pub outcome: Outcome,
    /// One sentence: the physical reason for the outcome.
    pub cause: String,
    /// The commanded pad force (N per finger).
    pub force_newtons: f64,
    /// The mean measured pad force at the end of the squeeze (N per finger); 0 if not reached.
    pub grip_force_n: f64,
    /// Height the object's centre of mass had gained when the episode ended (m).
    pub lift_height_m: f64,
    /// Displacement of the object relative to the fingers since the squeeze (m).
    pub slip_m: f64,
    /// Peak normal force of either pad on the object (N).
    pub peak_force_n: f64,
    /// Deepest interpenetration of the object with the pads or the table seen (m).
    pub penetration_m: f64,
    /// Physics steps run.
    pub steps: u32,
    /// Snapshots, when [`EpisodeConfig::record_frames`] is set.
    pub frames: Vec<Frame>,
    /// The pads' contacts on the object at the end of the squeeze (empty when the episode
    /// ended before it), for [`quality::grasp_quality`]; measured, never fed back.
    pub squeeze_contacts: Vec<quality::Contact>,
}

/// Runs one grasp attempt of `grasp` on `object`.
///
/// The force is the gripper's figure for the grasp's level ([`Gripper::force_newtons`]). With
/// `config.noise_seed` set, the object's position, yaw and friction are perturbed by draws from
/// that seed; without it the episode is nominal. Either way the result is a pure function of the
/// inputs: the same inputs give a bit-identical [`Episode`].
pub fn simulate(
    object: &ObjectModel,
    grasp: Grasp,
    config: &EpisodeConfig,
) -> Result<Episode, SimulationError> {
    let force = config.gripper.force_newtons(grasp.force);
    simulate_with_force(object, grasp.region, force, config)
}

/// Runs one grasp attempt at `region` with an explicit pad force in newtons (per finger),
/// for force sweeps; [`simulate`] is this with the gripper's force for a level.
pub fn simulate_with_force(
    object: &ObjectModel,
    region: Region,
    force_newtons: f64,
    config: &EpisodeConfig,
) -> Result<Episode, SimulationError> {
    object.validate()?;
    config.validate()?;
    if !(force_newtons.is_finite() && force_newtons > 0.0) {
        return Err(SimulationError::BadConfig(format!(
            "the pad force must be positive, got {force_newtons}"
        )));
    }
    Ok(episode::run(object, region, force_newtons, config))
}

/// One entry of [`simulate_all`]: the object's index, the grasp, and its episode.
pub type EpisodeResult = (usize, Grasp, Result<Episode, SimulationError>);

/// Runs every grasp of [`Grasp::ALL`] on every object, in parallel on rayon's current pool.
///
/// The output is ordered object-major, then in [`Grasp::ALL`] order, whatever the number of
/// threads. With `config.noise_seed` set, each episode draws from its own seed derived from it,
/// the object's index and the grasp's index, so results do not depend on scheduling either.
pub fn simulate_all(objects: &[ObjectModel], config: &EpisodeConfig) -> Vec<EpisodeResult> {
    let jobs: Vec<(usize, Grasp)> = (0..objects.len())
        .flat_map(|index| Grasp::ALL.into_iter().map(move |grasp| (index, grasp)))
        .collect();
    jobs.into_par_iter()
        .map(|(index, grasp)| {
            let episode_config;
            let config = match config.noise_seed {
                Some(seed) => {
                    episode_config = EpisodeConfig {
                        noise_seed: Some(episode_seed(seed, index, grasp)),
                        ..config.clone()
                    };
                    &episode_config
                }
                None => config,
            };
            (index, grasp, simulate(&objects[index], grasp, config))
        })
        .collect()
}

/// The seed of one episode of a seeded batch (splitmix64 of the batch seed and the indices).
pub fn episode_seed(seed: u64, object_index: usize, grasp: Grasp) -> u64 {
    crate::domain::splitmix_finalise(
        seed ^ (object_index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
            ^ (grasp.index() as u64).wrapping_mul(0xD1B5_4A32_D192_ED03),
    )
}

/// Benchmark body: every grasp on every object, one after the other on this thread.
/// Returns the number of successes so the work cannot be optimised away.
pub fn bench_sequential(objects: &[ObjectModel], config: &EpisodeConfig) -> usize {
    objects
        .iter()
        .flat_map(|object| Grasp::ALL.into_iter().map(move |grasp| (object, grasp)))
        .filter(|(object, grasp)| {
            simulate(object, *grasp, config).is_ok_and(|episode| episode.outcome.is_success())
        })
        .count()
}

/// The nine objects of the paper's set (coke bottles, salt boxes, "homer" figures in three
/// sizes), with figures from the real objects, for tests and benchmarks. The engine's catalogue
/// is the ontology's; this is only a fixed reference set, its bottles the paper's plain
/// cylinders (the catalogue's have a shoulder, a neck and a cap).
pub fn reference_objects() -> Vec<ObjectModel> {
    let bottle = |size: &str, diameter: f64, height: f64, mass_kg: f64| ObjectModel {
        name: format!("coke bottle {size}"),
        geometry: Geometry::Cylinder { diameter, height },
        mass_kg,
        friction: 0.5,
    };
    let salt = |size: &str, width: f64, depth: f64, height: f64, mass_kg: f64| ObjectModel {
        name: format!("salt box {size}"),
        geometry: Geometry::Cuboid {
            width,
            depth,
            height,
        },
        mass_kg,
        friction: 0.45,
    };
    vec![
        bottle("small", 0.065, 0.205, 0.54),
        bottle("medium", 0.080, 0.270, 1.06),
        bottle("large", 0.090, 0.310, 1.34),
        salt("small", 0.070, 0.040, 0.100, 0.27),
        salt("medium", 0.090, 0.055, 0.140, 0.53),
        salt("large", 0.120, 0.070, 0.180, 1.05),
        homer("small", 0.10, 0.08),
        homer("medium", 0.18, 0.25),
        homer("large", 0.30, 0.90),
    ]
}

/// A "homer" figure of height `height`: two legs, a round belly wider than the legs, a round
/// head and two arms at the sides, in the proportions of the toy. PVC, µ ≈ 0.6.
pub fn homer(size: &str, height: f64, mass_kg: f64) -> ObjectModel {
    let h = height;
    let cuboid = |width: f64, depth: f64, tall: f64, centre: [f64; 3]| Part {
        shape: PartShape::Cuboid {
            width: width * h,
            depth: depth * h,
            height: tall * h,
        },
        centre: centre.map(|c| c * h),
        mass_kg: None,
    };
    let cylinder = |diameter: f64, tall: f64, centre: [f64; 3]| Part {
        shape: PartShape::Cylinder {
            diameter: diameter * h,
            height: tall * h,
        },
        centre: centre.map(|c| c * h),
        mass_kg: None,
    };
    ObjectModel {
        name: format!("homer {size}"),
        geometry: Geometry::Compound {
            parts: vec![
                cuboid(0.11, 0.14, 0.36, [-0.07, 0.0, 0.18]),
                cuboid(0.11, 0.14, 0.36, [0.07, 0.0, 0.18]),
                cylinder(0.40, 0.34, [0.0, 0.0, 0.53]),
                cylinder(0.26, 0.30, [0.0, 0.0, 0.85]),
                cuboid(0.07, 0.09, 0.28, [-0.235, 0.0, 0.55]),
                cuboid(0.07, 0.09, 0.28, [0.235, 0.0, 0.55]),
            ],
        },
        mass_kg,
        friction: 0.6,
    }
}
