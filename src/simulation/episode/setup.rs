//! An episode's configuration made concrete: where the object stands (with the noise drawn from
//! the episode's seed), where the hand grasps and starts its approach, and whether that pose can be
//! reached at all.

use rand::prelude::*;
use rapier3d::math::{Pose, Vector};

use super::super::gripper::Gripper;
use super::super::model::ObjectModel;
use super::super::world::{self, Placement, v3};
use crate::domain::Region;
use crate::simulation::EpisodeConfig;

/// The hand may graze the table top by this much (m) and still count as clear of it.
const TABLE_GRAZE_M: f64 = 0.001;
/// Gap between the open pads' leading edges and the object's box when the approach starts (m).
const APPROACH_STANDOFF_M: f64 = 0.015;
/// The hand pre-shapes to the object's perceived width plus this on each side (m), as a grasp
/// planner does, rather than closing all the way from fully open.
const PRESHAPE_CLEARANCE_M: f64 = 0.015;

/// The episode's geometry, fixed before the physics starts.
pub(super) struct Setup {
    pub(super) placement: Placement,
    pub(super) height: f64,
    /// The object's perceived extent along the closing axis within the pads' height band (m).
    pub(super) across: f64,
    /// Opening between the pads during the approach (m).
    pub(super) preshape: f64,
    pub(super) top: bool,
    pub(super) grasp_pose: Pose,
    pub(super) approach_start: Pose,
    pub(super) approach_distance: f64,
}

fn normal(rng: &mut StdRng) -> f64 {
    // Box-Muller: rand 0.10 has no normal distribution without rand_distr.
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

pub(super) fn setup(object: &ObjectModel, region: Region, config: &EpisodeConfig) -> Setup {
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
pub(super) fn unreachable_cause(setup: &Setup, gripper: &Gripper) -> Option<String> {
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
