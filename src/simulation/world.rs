//! The rapier3d world of one episode: a table, the object, a palm and two fingers.
//!
//! Frames: z up, the table top at z = 0, the nominal bounding-box centre of the object over the
//! origin. The hand frame's local axes are (approach, closing, across): x points from the palm
//! towards the fingertips, y is the closing axis, z completes the frame.

use std::f32::consts::FRAC_PI_2;

use rapier3d::dynamics::{
    CoefficientCombineRule, FrictionModel, ImpulseJointHandle, IntegrationParameters, JointAxis,
    MotorModel, PrismaticJointBuilder, RigidBodyBuilder, RigidBodyHandle, SpringCoefficients,
};
use rapier3d::geometry::{ColliderBuilder, ColliderHandle, ContactPair};
use rapier3d::math::{Pose, Rotation, Vector};
use rapier3d::pipeline::PhysicsWorld;

use super::gripper::Gripper;
use super::model::{ObjectModel, PartShape};
use super::quality::Contact;

/// Friction given to every collider but the object's. With the `Min` combine rule on all
/// colliders a pair takes the smaller coefficient, so each pair involving the object uses the
/// object's own µ (the catalogue's figure is the object's surface against the pads).
const NON_OBJECT_FRICTION: f32 = 2.0;

/// Damping of the finger drives' velocity servo (N·s/m). Large enough that a blocked finger
/// always asks for more than its force limit, so the pad presses with exactly that limit.
const DRIVE_DAMPING: f32 = 1.0e5;

/// Position servo of the fingers while the hand moves in (N/m, N·s/m): a 1 N bump moves a
/// pad by half a millimetre.
const HOLD_STIFFNESS: f32 = 2000.0;
const HOLD_DAMPING: f32 = 60.0;

/// Where the object sits and how it is turned, in the world frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Placement {
    /// Position of the object's model frame origin (its footprint centre at the base).
    pub origin: [f64; 3],
    /// Yaw of the model frame about z.
    pub yaw: f64,
    /// Friction coefficient actually used (after noise).
    pub friction: f64,
}

/// Solver settings of an episode.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Solver {
    pub timestep_s: f64,
    pub iterations: usize,
}

pub(crate) struct World {
    pub physics: PhysicsWorld,
    pub table_collider: ColliderHandle,
    pub object: RigidBodyHandle,
    pub object_colliders: Vec<ColliderHandle>,
    pub palm: RigidBodyHandle,
    pub palm_collider: ColliderHandle,
    pub fingers: [RigidBodyHandle; 2],
    pub pads: [ColliderHandle; 2],
    pub joints: [ImpulseJointHandle; 2],
}

pub(crate) fn v3(a: [f64; 3]) -> Vector {
    Vector::new(a[0] as f32, a[1] as f32, a[2] as f32)
}

pub(crate) fn a3(v: Vector) -> [f64; 3] {
    [f64::from(v.x), f64::from(v.y), f64::from(v.z)]
}

/// The hand frame for a side grasp (approach +x) or a top grasp (approach −z).
pub(crate) fn hand_rotation(top: bool) -> Rotation {
    if top {
        // Maps local x (approach) to −z and keeps local y (closing) on world y.
        Rotation::from_rotation_y(FRAC_PI_2)
    } else {
        Rotation::IDENTITY
    }
}

impl World {
    pub fn build(
        object: &ObjectModel,
        placement: Placement,
        gripper: &Gripper,
        hand_start: Pose,
        opening: f64,
        solver: Solver,
    ) -> World {
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vector::new(0.0, 0.0, -9.81);
        physics.integration_parameters = integration_parameters(solver);

        let table = physics.bodies.insert(
            RigidBodyBuilder::fixed()
                .translation(Vector::new(0.0, 0.0, -0.025))
                .build(),
        );
        let table_collider = physics.colliders.insert_with_parent(
            ColliderBuilder::cuboid(0.5, 0.5, 0.025)
                .friction(NON_OBJECT_FRICTION)
                .friction_combine_rule(CoefficientCombineRule::Min),
            table,
            &mut physics.bodies,
        );

        let (object_body, object_colliders) = insert_object(&mut physics, object, placement);

        let hand_rotation = hand_start.rotation;
        let palm = physics.bodies.insert(
            RigidBodyBuilder::kinematic_position_based()
                .pose(hand_start)
                .build(),
        );
        let palm_offset = -(gripper.reach_m() + gripper.palm_depth_m / 2.0);
        let palm_collider = physics.colliders.insert_with_parent(
            ColliderBuilder::cuboid(
                (gripper.palm_depth_m / 2.0) as f32,
                (gripper.palm_width_m / 2.0) as f32,
                (gripper.palm_height_m / 2.0) as f32,
            )
            .translation(Vector::new(palm_offset as f32, 0.0, 0.0))
            .friction(NON_OBJECT_FRICTION)
            .friction_combine_rule(CoefficientCombineRule::Min),
            palm,
            &mut physics.bodies,
        );

        let half_t = gripper.pad_thickness_m / 2.0;
        let open = gripper.max_opening_m / 2.0 + half_t;
        let start_offset = opening / 2.0 + half_t;
        let mut fingers = [palm; 2];
        let mut pads = [palm_collider; 2];
        let mut joints = Vec::with_capacity(2);
        for (i, side) in [1.0f32, -1.0].into_iter().enumerate() {
            let axis = Vector::new(0.0, side, 0.0);
            let start = hand_start.transform_point(axis * start_offset as f32);
            let finger = physics.bodies.insert(
                RigidBodyBuilder::dynamic()
                    .pose(Pose::from_parts(start, hand_rotation))
                    // The hand's mechanism carries the fingers' own weight.
                    .gravity_scale(0.0)
                    .can_sleep(false)
                    .build(),
            );
            let pad = physics.colliders.insert_with_parent(
                ColliderBuilder::cuboid(
                    (gripper.pad_length_m / 2.0) as f32,
                    half_t as f32,
                    (gripper.pad_width_m / 2.0) as f32,
                )
                .mass(pad_mass_kg(gripper) as f32)
                .friction(NON_OBJECT_FRICTION)
                .friction_combine_rule(CoefficientCombineRule::Min),
                finger,
                &mut physics.bodies,
            );
            let joint = PrismaticJointBuilder::new(axis)
                .local_anchor1(Vector::ZERO)
                .local_anchor2(Vector::ZERO)
                .limits([half_t as f32, open as f32])
                .motor_model(MotorModel::ForceBased)
                .motor_velocity(gripper.closing_speed_m_s as f32, DRIVE_DAMPING)
                .motor_max_force(gripper.max_force_n as f32)
                .contacts_enabled(false)
                .build();
            joints.push(physics.impulse_joints.insert(palm, finger, joint, true));
            fingers[i] = finger;
            pads[i] = pad;
        }

        World {
            physics,
            table_collider,
            object: object_body,
            object_colliders,
            palm,
            palm_collider,
            fingers,
            pads,
            joints: [joints[0], joints[1]],
        }
    }

    pub fn step(&mut self) {
        self.physics.step();
    }

    pub fn dt(&self) -> f64 {
        f64::from(self.physics.integration_parameters.dt)
    }

    /// Moves the palm to `pose` over the next step.
    pub fn move_hand(&mut self, pose: Pose) {
        self.physics.bodies[self.palm].set_next_kinematic_position(pose);
    }

    pub fn hand_pose(&self) -> Pose {
        *self.physics.bodies[self.palm].position()
    }

    /// Holds both pad faces `gap` from the hand's centre line, with up to the gripper's force.
    pub fn hold_fingers(&mut self, gripper: &Gripper, gap: f64) {
        let target = (gap + gripper.pad_thickness_m / 2.0) as f32;
        for joint in self.joints {
            if let Some(joint) = self.physics.impulse_joints.get_mut(joint, true) {
                joint
                    .data
                    .set_motor_position(JointAxis::LinX, target, HOLD_STIFFNESS, HOLD_DAMPING)
                    .set_motor_max_force(JointAxis::LinX, gripper.max_force_n as f32);
            }
        }
    }

    /// Drives both fingers: closing (or opening, for a positive speed) at `speed` with at most
    /// `max_force` newtons.
    pub fn drive_fingers(&mut self, speed: f64, max_force: f64) {
        for joint in self.joints {
            if let Some(joint) = self.physics.impulse_joints.get_mut(joint, true) {
                joint
                    .data
                    .set_motor_velocity(JointAxis::LinX, speed as f32, DRIVE_DAMPING)
                    .set_motor_max_force(JointAxis::LinX, max_force as f32);
            }
        }
    }

    /// Normal force (N) the object receives from `collider` over the last step.
    fn force_from(&self, collider: ColliderHandle) -> f64 {
        let impulse: f32 = self
            .object_colliders
            .iter()
            .filter_map(|&part| self.physics.narrow_phase.contact_pair(collider, part))
            .map(solved_normal_impulse)
            .sum();
        f64::from(impulse) / self.dt()
    }

    /// Each pad's normal force on the object over the last step.
    pub fn pad_forces(&self) -> [f64; 2] {
        [self.force_from(self.pads[0]), self.force_from(self.pads[1])]
    }

    /// The table's normal force on the object over the last step.
    pub fn table_force(&self) -> f64 {
        self.force_from(self.table_collider)
    }

    /// The palm's force on the object over the last step.
    pub fn palm_force(&self) -> f64 {
        self.force_from(self.palm_collider)
    }

    /// Where the pads pressed on the object over the last step, relative to its centre of mass:
    /// every manifold point the solver used with a positive impulse, the unit direction of the
    /// pad's push on the object and the pair's friction coefficient. Read only, for the grasp's
    /// quality ([`super::quality`]); it changes nothing in the world.
    pub fn pad_contacts(&self) -> Vec<Contact> {
        let com = self.physics.bodies[self.object].center_of_mass();
        let mut contacts = Vec::new();
        for pad in self.pads {
            for &part in &self.object_colliders {
                let Some(pair) = self.physics.narrow_phase.contact_pair(pad, part) else {
                    continue;
                };
                // The manifold normal points out of the pair's first collider.
                let pad_first = pair.collider1 == pad;
                let sign = if pad_first { 1.0f32 } else { -1.0 };
                let pad_pose = self.physics.colliders[pad].position();
                for manifold in pair.manifolds() {
                    let normal = manifold.data.normal * sign;
                    for solver in &manifold.data.solver_contacts {
                        let index = solver.contact_indices()[0] as usize;
                        let Some(point) = manifold.points.get(index) else {
                            continue;
                        };
                        if point.data.impulse <= 0.0 {
                            continue;
                        }
                        let local = if pad_first {
                            point.local_p1
                        } else {
                            point.local_p2
                        };
                        let world = pad_pose.transform_point(local);
                        contacts.push(Contact {
                            point: a3(world - com),
                            normal: a3(normal),
                            friction: f64::from(manifold.data.friction),
                        });
                    }
                }
            }
        }
        contacts
    }

    /// Deepest penetration (m, positive) of each of the object's parts into anything, among the
    /// current contacts, in the order of [`ObjectModel::parts`].
    pub fn deepest_penetrations(&self) -> Vec<f64> {
        self.object_colliders
            .iter()
            .map(|&part| {
                self.physics
                    .narrow_phase
                    .contact_pairs_with(part)
                    .filter_map(|pair| pair.find_deepest_contact())
                    .fold(0.0f64, |deepest, (_, contact)| {
                        deepest.max(f64::from(-contact.dist))
                    })
            })
            .collect()
    }

    /// How far each finger's pad face is from the closed position (m).
    pub fn finger_travel_left(&self, gripper: &Gripper) -> [f64; 2] {
        let hand = self.hand_pose();
        let half_t = gripper.pad_thickness_m / 2.0;
        std::array::from_fn(|i| {
            let local =
                hand.inverse_transform_point(self.physics.bodies[self.fingers[i]].translation());
            f64::from(local.y.abs()) - half_t
        })
    }

    pub fn object_pose(&self) -> Pose {
        *self.physics.bodies[self.object].position()
    }

    pub fn object_com(&self) -> [f64; 3] {
        a3(self.physics.bodies[self.object].center_of_mass())
    }

    pub fn object_speed(&self) -> f64 {
        f64::from(self.physics.bodies[self.object].linvel().length())
    }

    /// Midpoint of the two pads, world frame.
    pub fn pad_midpoint(&self) -> [f64; 3] {
        let a = self.physics.bodies[self.fingers[0]].translation();
        let b = self.physics.bodies[self.fingers[1]].translation();
        a3((a + b) * 0.5)
    }

    pub fn finger_poses(&self) -> [Pose; 2] {
        [
            *self.physics.bodies[self.fingers[0]].position(),
            *self.physics.bodies[self.fingers[1]].position(),
        ]
    }

    /// True when rapier had to neutralise a non-finite state in the last step.
    pub fn went_non_finite(&self) -> bool {
        !self.physics.quarantine().is_empty()
            || !self.object_pose().is_finite()
            || self.finger_poses().iter().any(|pose| !pose.is_finite())
    }
}

/// The normal impulse the solver applied to a pair in the last step.
///
/// `ContactPair::total_impulse_magnitude` sums every manifold point, but the solver only
/// writes the impulses of the (at most four) points it solved: a point left out keeps its
/// stale impulse, which overstated a pad's force on a cylinder by about 15 %. So this sums
/// the points the solver contacts name.
fn solved_normal_impulse(pair: &ContactPair) -> f32 {
    pair.solver_manifolds()
        .iter()
        .flat_map(|manifold| {
            manifold.data.solver_contacts.iter().filter_map(|contact| {
                let index = contact.contact_indices()[0] as usize;
                manifold.points.get(index).map(|point| point.data.impulse)
            })
        })
        .sum()
}

/// The most force per kilogram of moving finger the contacts keep valid at: the Barrett's 20 N
/// on its 0.1 kg fingers, at which the pads sink about a millimetre.
const FORCE_PER_FINGER_MASS: f64 = 20.0 / 0.1;

/// The mass the simulated pad moves with: the finger's, or more for a hand whose force is large
/// for it. rapier's soft contact is a spring of stiffness m ω², m the pair's effective mass, which
/// the pad's own mass bounds, so a light pad pressing hard sinks into the object and creeps on
/// it: a Robotiq 2F-85's 235 N on its 0.06 kg fingers sank the pads 10 mm (a simulation error),
/// and the Franka Hand's 70 N on 29 g fingers let a salt box creep 10 mm down the pads. A real
/// finger is driven through a transmission whose reflected inertia exceeds its links' mass, so the
/// pad is given at least its maximum force over 200 N/kg (the Barrett's ratio): the Barrett keeps
/// its 0.1 kg, the 2F-85's pads move 1.175 kg, the Franka Hand's 0.35 kg.
pub(crate) fn pad_mass_kg(gripper: &Gripper) -> f64 {
    gripper
        .finger_mass_kg
        .max(gripper.max_force_n / FORCE_PER_FINGER_MASS)
}

fn integration_parameters(solver: Solver) -> IntegrationParameters {
    IntegrationParameters {
        dt: solver.timestep_s as f32,
        num_solver_iterations: solver.iterations,
        // One friction constraint at each manifold's centre plus a twist constraint. With one
        // constraint per point (Coulomb) the solver leaves opposing sideways friction between the
        // four corners of a pad, wasting ~13 % of the cone: a box then needed 1.12-1.15 × the
        // Coulomb force to lift, against 0.97-1.0 × here, where mechanics predicts 0.97.
        friction_model: FrictionModel::Simplified,
        // Recycled contacts may be stale by a few millimetres, as much as the slip we measure.
        contact_recycling: false,
        // Decimetre-sized objects: scale rapier's tolerances (slop, prediction distance,
        // corrective speed) down from metre-sized bodies.
        length_unit: 0.1,
        // Stiffer contacts than rapier's game-oriented 30 Hz: at 120 Hz a 20 N squeeze sinks the
        // pads about 1 mm into the object (3 mm at 60 Hz); see `pad_mass_kg` for more forceful
        // hands. Damping ratio 10 as rapier's default: at 5 a box squeezed a few degrees askew
        // kept creeping down the pads (~7 mm/s) though friction could carry it twice over.
        contact_softness: SpringCoefficients::new(120.0, 10.0),
        ..IntegrationParameters::default()
    }
}

fn insert_object(
    physics: &mut PhysicsWorld,
    object: &ObjectModel,
    placement: Placement,
) -> (RigidBodyHandle, Vec<ColliderHandle>) {
    let body = physics.bodies.insert(
        RigidBodyBuilder::dynamic()
            .pose(Pose::from_parts(
                v3(placement.origin),
                Rotation::from_rotation_z(placement.yaw as f32),
            ))
            .can_sleep(false)
            .build(),
    );
    // One density for every part, the mass shared by volume, unless a part states its own mass
    // or is a frustum (whose polyhedron is a little smaller than the round solid): then each
    // part gets its mass of `ObjectModel::part_masses`.
    let density = (object.mass_kg / object.volume()) as f32;
    let parts = object.parts();
    let own_masses = parts
        .iter()
        .any(|part| part.mass_kg.is_some() || matches!(part.shape, PartShape::Frustum { .. }));
    let masses = object.part_masses();
    let mut colliders = Vec::new();
    for (part, mass) in parts.iter().zip(masses) {
        let builder = match part.shape {
            PartShape::Cylinder { diameter, height } => {
                // rapier's cylinders stand along local y; turn them upright (z).
                ColliderBuilder::cylinder((height / 2.0) as f32, (diameter / 2.0) as f32).position(
                    Pose::from_parts(v3(part.centre), Rotation::from_rotation_x(FRAC_PI_2)),
                )
            }
            PartShape::Cuboid {
                width,
                depth,
                height,
            } => ColliderBuilder::cuboid(
                (width / 2.0) as f32,
                (depth / 2.0) as f32,
                (height / 2.0) as f32,
            )
            .translation(v3(part.centre)),
            PartShape::Frustum {
                bottom_diameter,
                top_diameter,
                height,
            } => frustum(bottom_diameter, top_diameter, height).translation(v3(part.centre)),
        };
        let builder = if own_masses {
            builder.mass(mass as f32)
        } else {
            builder.density(density)
        };
        colliders.push(
            physics.colliders.insert_with_parent(
                builder
                    .friction(placement.friction as f32)
                    .friction_combine_rule(CoefficientCombineRule::Min),
                body,
                &mut physics.bodies,
            ),
        );
    }
    (body, colliders)
}

/// Sides of the polygons a frustum's round faces are approximated by: a 64-gon's flats lie
/// within 0.12 % of the radius of the round solid.
const FRUSTUM_SIDES: usize = 64;

/// An upright frustum centred on its local origin, as the convex hull of its two end polygons.
fn frustum(bottom_diameter: f64, top_diameter: f64, height: f64) -> ColliderBuilder {
    let mut points = Vec::with_capacity(2 * FRUSTUM_SIDES);
    for (diameter, z) in [
        (bottom_diameter, -height / 2.0),
        (top_diameter, height / 2.0),
    ] {
        for i in 0..FRUSTUM_SIDES {
            let angle = std::f64::consts::TAU * i as f64 / FRUSTUM_SIDES as f64;
            let r = diameter / 2.0;
            points.push(v3([r * angle.cos(), r * angle.sin(), z]));
        }
    }
    ColliderBuilder::convex_hull(&points)
        .expect("two parallel polygons of positive size span a convex polyhedron")
}
