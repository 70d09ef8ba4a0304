//! One grasp attempt: place the object, check the pose can be reached, run the phases and
//! classify what happened.

use rand::prelude::*;
use rapier3d::math::{Pose, Rotation, Vector};

use super::gripper::Gripper;
use super::model::ObjectModel;
use super::quality::Contact;
use super::world::{self, Placement, Solver, World, a3, v3};
use super::{BoxPose, Episode, EpisodeConfig, Frame, Phase};
use crate::domain::{Outcome, Region};

/// The hand may graze the table top by this much (m) and still count as clear of it.
const TABLE_GRAZE_M: f64 = 0.001;
/// Gap between the open pads' leading edges and the object's box when the approach starts (m).
const APPROACH_STANDOFF_M: f64 = 0.015;
const APPROACH_SPEED_M_S: f64 = 0.25;
const APPROACH_ACCELERATION_M_S2: f64 = 2.5;
/// The hand pre-shapes to the object's perceived width plus this on each side (m), as a grasp
/// planner does, rather than closing all the way from fully open.
const PRESHAPE_CLEARANCE_M: f64 = 0.015;
/// A hand force on the object above this during the approach is a collision (N).
const APPROACH_CONTACT_N: f64 = 0.3;
/// The object moved this much during the approach: something pushed it (m).
const APPROACH_PUSH_M: f64 = 0.002;
const SETTLE_S: f64 = 0.05;
const SQUEEZE_RAMP_S: f64 = 0.15;
const SQUEEZE_SETTLE_S: f64 = 0.05;
/// A pad touches the object when it presses with at least this share of the commanded force.
const TOUCH_SHARE: f64 = 0.5;
/// During the lift a pad has lost contact below this share of the commanded force.
const HOLD_SHARE: f64 = 0.25;
/// Contact lost for this long ends the lift (s).
const LOST_CONTACT_S: f64 = 0.05;
/// A finger this close to its closed stop has closed on nothing (m).
const CLOSED_STOP_M: f64 = 0.0005;
/// The object has left the table once its centre of mass rose this much (m).
const LEFT_TABLE_M: f64 = 0.005;
/// ... or once the table bears less than this share of its weight.
const TABLE_SHARE: f64 = 0.01;
/// Closing or squeezing tipped the object over by more than this (rad).
const PUSHED_OVER_RAD: f64 = 0.35;
/// Closing or squeezing shoved the object this far (m).
const PUSHED_AWAY_M: f64 = 0.03;
/// The object turned this much relative to the fingers: it is no longer held as grasped (rad).
const TURNED_RAD: f64 = 0.26;
/// Contacts sunk this deep mean the contact model broke down (m); a valid 20 N squeeze sinks
/// the pads about a millimetre.
const PENETRATION_BOUND_M: f64 = 0.01;
/// Faster than this, the object has been flung by a solver blow-up (m/s).
const SPEED_BOUND_M_S: f64 = 10.0;
/// Snapshots every this many steps when recording.
const FRAME_EVERY: u32 = 8;

const GRAVITY: f64 = 9.81;

struct Setup {
    placement: Placement,
    height: f64,
    /// The object's perceived extent along the closing axis within the pads' height band (m).
    across: f64,
    /// Opening between the pads during the approach (m).
    preshape: f64,
    top: bool,
    grasp_pose: Pose,
    approach_start: Pose,
    approach_distance: f64,
}

pub(crate) fn run(
    object: &ObjectModel,
    region: Region,
    force_n: f64,
    config: &EpisodeConfig,
) -> Episode {
    let setup = setup(object, region, config);
    let mut run = Runner::new(object, region, &setup, force_n, config);
    if let Some(cause) = unreachable_cause(&setup, &config.gripper) {
        run.record_pose(setup.grasp_pose);
        return run.finish(Outcome::PositionError, cause);
    }
    run.execute()
}

fn normal(rng: &mut StdRng) -> f64 {
    // Box-Muller: rand 0.10 has no normal distribution without rand_distr.
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

fn setup(object: &ObjectModel, region: Region, config: &EpisodeConfig) -> Setup {
    let aabb = object.aabb();
    let [width, depth, height] = aabb.extents();
    // Close across the narrower horizontal dimension: turn the object so it lies along y.
    let base_yaw = if depth <= width {
        0.0
    } else {
        std::f64::consts::FRAC_PI_2
    };
    // Half the object's extent along the approach of a side grasp (world x).
    let (half_x, closing_axis) = if depth <= width {
        (width / 2.0, 1)
    } else {
        (depth / 2.0, 0)
    };

    let (mut dx, mut dy, mut dyaw, mut friction_scale) = (0.0, 0.0, 0.0, 1.0);
    if let Some(seed) = config.noise_seed
        && !config.noise.is_none()
    {
        let mut rng = StdRng::seed_from_u64(seed);
        dx = config.noise.position_m * normal(&mut rng);
        dy = config.noise.position_m * normal(&mut rng);
        dyaw = config.noise.yaw_rad * normal(&mut rng);
        friction_scale = (1.0 + config.noise.friction_rel * normal(&mut rng)).max(0.0);
    }
    // Put the box centre over the origin, then perturb.
    let yaw = base_yaw + dyaw;
    let centre = aabb.centre();
    let (sin, cos) = yaw.sin_cos();
    let origin = [
        dx - (cos * centre[0] - sin * centre[1]),
        dy - (sin * centre[0] + cos * centre[1]),
        -aabb.min[2],
    ];
    let placement = Placement {
        origin,
        yaw,
        friction: (object.friction * friction_scale).clamp(0.0, 2.0),
    };

    let gripper = &config.gripper;
    let top = region == Region::Above;
    let rotation = world::hand_rotation(top);
    let (grasp_centre, approach_distance) = match region {
        Region::Bottom | Region::Middle | Region::Top => {
            let fraction = match region {
                Region::Bottom => 1.0 / 6.0,
                Region::Middle => 0.5,
                _ => 5.0 / 6.0,
            };
            (
                [0.0, 0.0, height * fraction],
                half_x + gripper.pad_length_m / 2.0 + APPROACH_STANDOFF_M,
            )
        }
        Region::Above => (
            // The fingertips reach one pad length below the top.
            [0.0, 0.0, height - gripper.pad_length_m / 2.0],
            gripper.pad_length_m + APPROACH_STANDOFF_M,
        ),
    };
    let grasp_pose = Pose::from_parts(v3(grasp_centre), rotation);
    let approach_axis = rotation * Vector::X;
    let approach_start = Pose::from_parts(
        grasp_pose.translation - approach_axis * approach_distance as f32,
        rotation,
    );
    let z = f64::from(grasp_pose.translation.z);
    let band = if top {
        (height - gripper.pad_length_m, height)
    } else {
        (z - gripper.pad_width_m / 2.0, z + gripper.pad_width_m / 2.0)
    };
    let across = across_extent(object, closing_axis, band);
    Setup {
        placement,
        height,
        across,
        preshape: (across + 2.0 * PRESHAPE_CLEARANCE_M).min(gripper.max_opening_m),
        top,
        grasp_pose,
        approach_start,
        approach_distance,
    }
}

/// Why the grasp pose cannot be reached, judged from the nominal geometry before any physics:
/// the hand would be below the table top, or the object is wider than the hand opens.
fn unreachable_cause(setup: &Setup, gripper: &Gripper) -> Option<String> {
    let z = f64::from(setup.grasp_pose.translation.z);
    if !setup.top {
        let palm_bottom = z - gripper.palm_height_m / 2.0;
        let pad_bottom = z - gripper.pad_width_m / 2.0;
        let (part, bottom, size) = if palm_bottom <= pad_bottom {
            ("palm", palm_bottom, gripper.palm_height_m)
        } else {
            ("pads", pad_bottom, gripper.pad_width_m)
        };
        if bottom < -TABLE_GRAZE_M {
            return Some(format!(
                "a side grasp at {:.0} mm would put the {part} ({:.0} mm tall) {:.0} mm below the table top",
                z * 1000.0,
                size * 1000.0,
                -bottom * 1000.0
            ));
        }
    } else if z - gripper.pad_length_m / 2.0 < -TABLE_GRAZE_M {
        return Some(format!(
            "the object is {:.0} mm tall, shorter than the {:.0} mm pads reach below its top, so the fingertips would go through the table",
            setup.height * 1000.0,
            gripper.pad_length_m * 1000.0
        ));
    }
    let across = setup.across;
    if across > gripper.max_opening_m {
        return Some(format!(
            "the object is {:.0} mm across at the grasp height, wider than the hand's {:.0} mm opening",
            across * 1000.0,
            gripper.max_opening_m * 1000.0
        ));
    }
    None
}

/// Extent (m) along the closing axis of the parts that overlap the height band.
fn across_extent(object: &ObjectModel, axis: usize, band: (f64, f64)) -> f64 {
    let aabb = object.aabb();
    let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
    for part in object.parts() {
        let extents = part.shape.extents();
        let bottom = part.centre[2] - extents[2] / 2.0 - aabb.min[2];
        let top = bottom + extents[2];
        if top > band.0 && bottom < band.1 {
            // A frustum is only as wide as its slice within the band.
            let across = part.shape.extents_between(band.0 - bottom, band.1 - bottom)[axis];
            low = low.min(part.centre[axis] - across / 2.0);
            high = high.max(part.centre[axis] + across / 2.0);
        }
    }
    if high > low { high - low } else { 0.0 }
}

/// Position along a trapezoidal velocity profile covering `distance` at time `t`.
fn trapezoid(distance: f64, speed: f64, acceleration: f64, t: f64) -> f64 {
    let ramp_time = speed / acceleration;
    let (ramp_time, cruise_time, peak) = if acceleration * ramp_time * ramp_time >= distance {
        let ramp = (distance / acceleration).sqrt();
        (ramp, 0.0, acceleration * ramp)
    } else {
        (ramp_time, (distance - speed * ramp_time) / speed, speed)
    };
    let total = 2.0 * ramp_time + cruise_time;
    if t <= 0.0 {
        0.0
    } else if t < ramp_time {
        0.5 * acceleration * t * t
    } else if t < ramp_time + cruise_time {
        0.5 * acceleration * ramp_time * ramp_time + peak * (t - ramp_time)
    } else if t < total {
        let left = total - t;
        distance - 0.5 * acceleration * left * left
    } else {
        distance
    }
}

fn trapezoid_duration(distance: f64, speed: f64, acceleration: f64) -> f64 {
    let ramp_time = speed / acceleration;
    if acceleration * ramp_time * ramp_time >= distance {
        2.0 * (distance / acceleration).sqrt()
    } else {
        2.0 * ramp_time + (distance - speed * ramp_time) / speed
    }
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn steps_for(seconds: f64, dt: f64) -> u32 {
    (seconds / dt).ceil().max(1.0) as u32
}

fn quat(rotation: Rotation) -> [f64; 4] {
    [
        f64::from(rotation.x),
        f64::from(rotation.y),
        f64::from(rotation.z),
        f64::from(rotation.w),
    ]
}

fn side_name(finger: usize) -> &'static str {
    if finger == 0 { "left" } else { "right" }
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
        if self.config.record_frames && self.steps.is_multiple_of(FRAME_EVERY) {
            self.record_with(forces);
        }
        Ok(forces)
    }

    fn record(&mut self) {
        let forces = self.world.pad_forces();
        self.record_with(forces);
    }

    fn record_with(&mut self, forces: [f64; 2]) {
        if !self.config.record_frames {
            return;
        }
        let hand = self.world.hand_pose();
        let object = self.world.object_pose();
        let fingers = self.world.finger_poses();
        let frame = self.frame(hand, object, fingers, forces);
        self.frames.push(frame);
    }

    /// A single snapshot with the hand at `pose` and the fingers open (for unreachable poses).
    fn record_pose(&mut self, pose: Pose) {
        if !self.config.record_frames {
            return;
        }
        let open = (self.setup.preshape + self.gripper.pad_thickness_m) / 2.0;
        let fingers = [1.0f32, -1.0].map(|side| {
            Pose::from_parts(
                pose.transform_point(Vector::new(0.0, side * open as f32, 0.0)),
                pose.rotation,
            )
        });
        let object = self.world.object_pose();
        let frame = self.frame(pose, object, fingers, [0.0; 2]);
        self.frames.push(frame);
    }

    fn frame(&self, hand: Pose, object: Pose, fingers: [Pose; 2], forces: [f64; 2]) -> Frame {
        let g = self.gripper;
        let rotation = quat(hand.rotation);
        let palm_local = Vector::new(-(g.reach_m() + g.palm_depth_m / 2.0) as f32, 0.0, 0.0);
        let palm = BoxPose {
            centre: a3(hand.transform_point(palm_local)),
            rotation,
            half_extents: [
                g.palm_depth_m / 2.0,
                g.palm_width_m / 2.0,
                g.palm_height_m / 2.0,
            ],
        };
        let pad_half = [
            g.pad_length_m / 2.0,
            g.pad_thickness_m / 2.0,
            g.pad_width_m / 2.0,
        ];
        let pads = fingers.map(|finger| BoxPose {
            centre: a3(finger.translation),
            rotation,
            half_extents: pad_half,
        });
        // The link runs from the palm's face to the back of the pad, half a pad outwards.
        let link_length = g.finger_length_m - g.pad_length_m;
        let link_x = -(g.reach_m() + g.pad_length_m / 2.0) / 2.0;
        let links = [0, 1].map(|i| {
            let side = if i == 0 { 1.0 } else { -1.0 };
            let local = hand.inverse_transform_point(fingers[i].translation);
            let centre = Vector::new(
                link_x as f32,
                local.y + side * (g.pad_thickness_m / 2.0) as f32,
                0.0,
            );
            BoxPose {
                centre: a3(hand.transform_point(centre)),
                rotation,
                half_extents: [
                    link_length / 2.0,
                    g.pad_thickness_m / 2.0,
                    g.pad_width_m / 2.0,
                ],
            }
        });
        Frame {
            phase: self.phase,
            time_s: f64::from(self.steps) * self.dt,
            object_position: a3(object.translation),
            object_rotation: quat(object.rotation),
            palm,
            pads,
            links,
            pad_forces_n: forces,
        }
    }

    fn approach(&mut self) -> Result<(), Stop> {
        self.phase = Phase::Approach;
        // Hold the fingers at the pre-shape opening.
        self.world
            .hold_fingers(self.gripper, self.setup.preshape / 2.0);
        for _ in 0..steps_for(SETTLE_S, self.dt) {
            self.step()?;
        }
        let start_position = self.world.object_pose().translation;
        let start = self.setup.approach_start;
        let axis = self.setup.grasp_pose.rotation * Vector::X;
        let d = self.setup.approach_distance;
        let duration = trapezoid_duration(d, APPROACH_SPEED_M_S, APPROACH_ACCELERATION_M_S2);
        let steps = steps_for(duration, self.dt);
        for i in 1..=steps {
            let t = f64::from(i) * self.dt;
            let s = trapezoid(d, APPROACH_SPEED_M_S, APPROACH_ACCELERATION_M_S2, t);
            self.world.move_hand(Pose::from_parts(
                start.translation + axis * s as f32,
                start.rotation,
            ));
            let forces = self.step()?;
            let palm = self.world.palm_force();
            let pushed =
                f64::from((self.world.object_pose().translation - start_position).length());
            let struck = [
                ("left pad", forces[0]),
                ("right pad", forces[1]),
                ("palm", palm),
            ]
            .into_iter()
            .find(|(_, force)| *force > APPROACH_CONTACT_N);
            if struck.is_some() || pushed > APPROACH_PUSH_M {
                let who = struck.map_or("hand", |(who, _)| who);
                return Err(Stop(
                    Outcome::PositionError,
                    format!(
                        "the {who} struck the object on the way in, {:.0} mm short of the grasp pose, pushing it {:.1} mm",
                        (d - s) * 1000.0,
                        pushed * 1000.0
                    ),
                ));
            }
        }
        self.record();
        Ok(())
    }

    fn close(&mut self) -> Result<(), Stop> {
        self.phase = Phase::Close;
        let touch = self.gripper.touch_force_n.min(self.force_n);
        self.world
            .drive_fingers(-self.gripper.closing_speed_m_s, touch);
        let start = self.world.object_com();
        let travel = self.setup.preshape / 2.0;
        let limit = steps_for(travel / self.gripper.closing_speed_m_s + 0.3, self.dt);
        let mut touched = [false; 2];
        let mut stopped = [false; 2];
        for _ in 0..limit {
            let forces = self.step()?;
            let left = self.world.finger_travel_left(self.gripper);
            for i in 0..2 {
                touched[i] |= forces[i] >= TOUCH_SHARE * touch;
                stopped[i] = left[i] <= CLOSED_STOP_M;
            }
            if (0..2).all(|i| touched[i] || stopped[i]) {
                break;
            }
        }
        self.record();
        let z = f64::from(self.setup.grasp_pose.translation.z) * 1000.0;
        match (touched[0], touched[1]) {
            (true, true) => {}
            (false, false) => {
                return Err(Stop(
                    Outcome::GraspError,
                    format!(
                        "the fingers closed on nothing: no part of the object lies between the pads at {z:.0} mm"
                    ),
                ));
            }
            (one, _) => {
                let missing = if one { 1 } else { 0 };
                return Err(Stop(
                    Outcome::GraspError,
                    format!(
                        "only one finger reached the object: the {} pad closed on nothing at {z:.0} mm",
                        side_name(missing)
                    ),
                ));
            }
        }
        self.check_not_pushed(start, "closing")
    }

    fn check_not_pushed(&self, start: [f64; 3], while_doing: &str) -> Result<(), Stop> {
        let now = self.world.object_com();
        let moved = distance([now[0], now[1], 0.0], [start[0], start[1], 0.0]);
        let up = self.world.object_pose().rotation * Vector::Z;
        let tilt = f64::from(up.z.clamp(-1.0, 1.0)).acos();
        if tilt > PUSHED_OVER_RAD {
            return Err(Stop(
                Outcome::GraspError,
                format!(
                    "{while_doing} tipped the object over by {:.0}°",
                    tilt.to_degrees()
                ),
            ));
        }
        if moved > PUSHED_AWAY_M {
            return Err(Stop(
                Outcome::GraspError,
                format!(
                    "{while_doing} shoved the object {:.0} mm across the table",
                    moved * 1000.0
                ),
            ));
        }
        Ok(())
    }

    fn squeeze(&mut self) -> Result<(), Stop> {
        self.phase = Phase::Squeeze;
        let start = self.world.object_com();
        let touch = self.gripper.touch_force_n.min(self.force_n);
        let ramp = steps_for(SQUEEZE_RAMP_S, self.dt);
        let mut forces = [0.0; 2];
        for i in 1..=ramp {
            let share = f64::from(i) / f64::from(ramp);
            let force = touch + (self.force_n - touch) * share;
            self.world
                .drive_fingers(-self.gripper.closing_speed_m_s, force);
            forces = self.step()?;
        }
        for _ in 0..steps_for(SQUEEZE_SETTLE_S, self.dt) {
            forces = self.step()?;
        }
        self.record();
        self.squeeze_contacts = self.world.pad_contacts();
        self.grip_force_n = (forces[0] + forces[1]) / 2.0;
        if let Some(i) = (0..2).find(|&i| forces[i] < TOUCH_SHARE * self.force_n) {
            return Err(Stop(
                Outcome::GraspError,
                format!(
                    "the {} pad lost the object while squeezing: {:.1} N of the {:.1} N commanded",
                    side_name(i),
                    forces[i],
                    self.force_n
                ),
            ));
        }
        self.check_not_pushed(start, "squeezing")
    }

    fn lift_and_hold(&mut self) -> Result<String, Stop> {
        self.phase = Phase::Lift;
        let hand_start = self.world.hand_pose();
        let com0 = self.world.object_com();
        let offset0 = sub(com0, self.world.pad_midpoint());
        let rotation0 = hand_start.rotation.inverse() * self.world.object_pose().rotation;
        let height = self.config.lift_height_m;
        let speed = self.config.lift_speed_m_s;
        let acceleration = self.config.lift_acceleration_m_s2;
        let lift_steps = steps_for(trapezoid_duration(height, speed, acceleration), self.dt);
        let hold_steps = (self.config.hold_s / self.dt).round() as u32;
        let lost_limit = steps_for(LOST_CONTACT_S, self.dt);
        let mut lost = 0;
        let mut left_table = false;
        let mut unloaded_steps = 0;
        for i in 1..=lift_steps + hold_steps {
            if i == lift_steps + 1 {
                self.record();
                self.phase = Phase::Hold;
            }
            let t = f64::from(i.min(lift_steps)) * self.dt;
            let rise = trapezoid(height, speed, acceleration, t);
            self.world.move_hand(Pose::from_parts(
                hand_start.translation + Vector::Z * rise as f32,
                hand_start.rotation,
            ));
            let forces = self.step()?;
            let com = self.world.object_com();
            self.lift_height_m = com[2] - self.start_com[2];
            // Off the table: the pads carry the weight, the table bearing almost none of it
            // for a while (a single step's reading can dip on a light object).
            let unloaded = self.world.table_force() < TABLE_SHARE * self.object.mass_kg * GRAVITY;
            unloaded_steps = if unloaded { unloaded_steps + 1 } else { 0 };
            left_table |= com[2] - com0[2] >= LEFT_TABLE_M || unloaded_steps >= lost_limit;
            self.slip_m = distance(sub(com, self.world.pad_midpoint()), offset0);
            let hand_rise = rise * 1000.0;
            let holding = forces[0].min(forces[1]) >= HOLD_SHARE * self.force_n;
            lost = if holding { 0 } else { lost + 1 };
            let turned = {
                let rotation = hand_start.rotation.inverse() * self.world.object_pose().rotation;
                f64::from(rotation0.angle_between(rotation))
            };
            let failure = if lost >= lost_limit {
                Some(format!(
                    "the fingers lost contact with the object when the hand had risen {hand_rise:.0} mm"
                ))
            } else if self.slip_m > self.config.slip_tolerance_m {
                Some(format!(
                    "the object slipped {:.0} mm in the fingers when the hand had risen {hand_rise:.0} mm",
                    self.slip_m * 1000.0
                ))
            } else if turned > TURNED_RAD {
                Some(format!(
                    "the object turned {:.0}° in the fingers when the hand had risen {hand_rise:.0} mm",
                    turned.to_degrees()
                ))
            } else {
                None
            };
            if let Some(failure) = failure {
                if !left_table {
                    return Err(Stop(Outcome::GraspError, self.no_hold_cause()));
                }
                let during = if self.phase == Phase::Hold {
                    " during the hold"
                } else {
                    ""
                };
                return Err(Stop(Outcome::LiftError, format!("{failure}{during}")));
            }
        }
        Ok(format!(
            "held through the lift and the {:.1} s hold: the object rose {:.0} mm, slipping {:.1} mm",
            self.config.hold_s,
            self.lift_height_m * 1000.0,
            self.slip_m * 1000.0
        ))
    }

    /// Why the object never left the table: friction could not carry its weight.
    fn no_hold_cause(&self) -> String {
        let mu = self.setup.placement.friction;
        let weight = self.object.mass_kg * GRAVITY;
        let carry = 2.0 * mu * self.force_n;
        if carry < weight {
            format!(
                "no hold: the object stayed on the table, as two pads at {:.1} N with µ {mu:.2} carry {carry:.1} N, less than its {weight:.1} N weight",
                self.force_n
            )
        } else {
            format!(
                "no hold: the object stayed on the table while the fingers slid up it ({:.1} N per pad, µ {mu:.2}, weight {weight:.1} N)",
                self.force_n
            )
        }
    }
}
