//! What statics predicts of a grasp, from the object's parts and the hand's figures alone: whether
//! the hand reaches the pose, which part its pads close on, and the least pad force that carries
//! the object there (Coulomb's on a straight side, the wedge's on a taper).

use afford::domain::Region;
use afford::simulation::{EpisodeConfig, Gripper, ObjectModel, PartShape, width_to_open};

const G: f64 = 9.81;
/// The hand may graze the table by this much (m), as the simulator allows.
const GRAZE_M: f64 = 0.001;
/// Parts whose slices within the pads' band are this close in width (m) are touched alike: a
/// straight part there takes the load before a taper does.
const SAME_WIDTH_M: f64 = 0.0005;

/// Where the pads close.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Side {
    /// A vertical side: the pads carry 2 µ F.
    Straight,
    /// A side leaning this far from the vertical (rad), narrowing upwards.
    Taper(f64),
}

/// The weight the pads must carry while the lift accelerates (N).
pub fn load(object: &ObjectModel) -> f64 {
    object.mass_kg * (G + EpisodeConfig::default().lift_acceleration_m_s2)
}

/// Coulomb's least pad force (N per pad) to lift `object` with the lift's acceleration: two pads
/// each pressing F carry at most 2 µ F.
pub fn coulomb(object: &ObjectModel) -> f64 {
    load(object) / (2.0 * object.friction)
}

/// What two pads pressing `force` each carry on a cone leaning `taper` from the vertical: the
/// contact force's steepest direction within the friction cone, 2 F (µ − tan a) / (1 + µ tan a),
/// nothing once the taper is steeper than the friction angle.
pub fn carried_on_taper(object: &ObjectModel, taper: f64, force: f64) -> f64 {
    let (mu, t) = (object.friction, taper.tan());
    (2.0 * force * (mu - t) / (1.0 + mu * t)).max(0.0)
}

/// The heights (m above the base) the pads span at `region`: their width about the grasp height
/// of a side grasp, their length below the top from above.
fn band(object: &ObjectModel, region: Region, gripper: &Gripper) -> (f64, f64) {
    let height = object.bounding_box()[2];
    let z = match region {
        Region::Bottom => height / 6.0,
        Region::Middle => height / 2.0,
        Region::Top => height * 5.0 / 6.0,
        Region::Above => return (height - gripper.pad_length_m, height),
    };
    (z - gripper.pad_width_m / 2.0, z + gripper.pad_width_m / 2.0)
}

/// Why the hand cannot reach the grasp, if it cannot: the palm or pads below the table, the
/// fingertips through it, or the object wider than the hand opens.
pub fn unreachable(object: &ObjectModel, region: Region, config: &EpisodeConfig) -> Option<String> {
    let gripper = &config.gripper;
    let (low, high) = band(object, region, gripper);
    let below = if region == Region::Above {
        low
    } else {
        (low + high) / 2.0 - gripper.palm_height_m.max(gripper.pad_width_m) / 2.0
    };
    if below < -GRAZE_M {
        return Some(format!("{:.0} mm below the table", -below * 1000.0));
    }
    let across = width_to_open(object, region, config);
    if across > gripper.max_opening_m {
        return Some(format!(
            "{:.0} mm across, the hand opens {:.0} mm",
            across * 1000.0,
            gripper.max_opening_m * 1000.0
        ));
    }
    if region != Region::Above {
        // The palm's face stops the finger's reach from the pads' centre, at the object's axis.
        let z = (low + high) / 2.0;
        let half = gripper.palm_height_m / 2.0;
        let deep = extent(object, approach_axis(object), (z - half, z + half));
        let reach = gripper.finger_length_m - gripper.pad_length_m / 2.0;
        if deep > reach {
            return Some(format!(
                "{:.0} mm deep from its axis at the palm, the fingers reach {:.0} mm",
                deep * 1000.0,
                reach * 1000.0
            ));
        }
    }
    None
}

/// How far each open pad clears the object on the way in (m): the hand pre-shapes 15 mm wider
/// than the object on each side, as far as it opens.
pub fn clearance(object: &ObjectModel, region: Region, config: &EpisodeConfig) -> f64 {
    let across = width_to_open(object, region, config);
    ((across + 0.030).min(config.gripper.max_opening_m) - across) / 2.0
}

/// The horizontal axis the hand approaches along in a side grasp: the bounding box's longer.
fn approach_axis(object: &ObjectModel) -> usize {
    let [width, depth, _] = object.bounding_box();
    usize::from(depth > width)
}

/// The parts' farthest reach from the object's vertical axis along `axis` within the heights
/// `band` (m).
fn extent(object: &ObjectModel, axis: usize, band: (f64, f64)) -> f64 {
    let parts = object.parts();
    let base = parts
        .iter()
        .map(|p| p.centre[2] - p.shape.extents()[2] / 2.0)
        .fold(f64::INFINITY, f64::min);
    let [low, high] = [0, 1].map(|side| {
        parts
            .iter()
            .map(|p| p.centre[axis] + (side as f64 - 0.5) * p.shape.extents()[axis])
            .fold(
                if side == 0 {
                    f64::INFINITY
                } else {
                    f64::NEG_INFINITY
                },
                |a, b| {
                    if side == 0 { a.min(b) } else { a.max(b) }
                },
            )
    });
    let centre = (low + high) / 2.0;
    parts
        .iter()
        .filter(|p| {
            let bottom = p.centre[2] - p.shape.extents()[2] / 2.0 - base;
            bottom + p.shape.extents()[2] > band.0 && bottom < band.1
        })
        .map(|p| (p.centre[axis] - centre).abs() + p.shape.extents()[axis] / 2.0)
        .fold(0.0, f64::max)
}

/// The side the pads close on at `region`: that of the part widest across the closing axis (the
/// bounding box's narrower horizontal extent) within the pads' band.
pub fn side(object: &ObjectModel, region: Region, gripper: &Gripper) -> Side {
    let [width, depth, _] = object.bounding_box();
    let axis = usize::from(depth <= width);
    let parts = object.parts();
    let base = parts
        .iter()
        .map(|p| p.centre[2] - p.shape.extents()[2] / 2.0)
        .fold(f64::INFINITY, f64::min);
    let (low, high) = band(object, region, gripper);
    let mut touched: Vec<(f64, f64)> = Vec::new();
    for part in &parts {
        let bottom = part.centre[2] - part.shape.extents()[2] / 2.0 - base;
        let top = bottom + part.shape.extents()[2];
        if top > low && bottom < high {
            let across = part.shape.extents_between(low - bottom, high - bottom)[axis];
            let reach = part.centre[axis].abs() + across / 2.0;
            let taper = match part.shape {
                PartShape::Frustum { .. } => part.shape.taper_rad(),
                _ => 0.0,
            };
            touched.push((reach, taper));
        }
    }
    let widest = touched.iter().map(|t| t.0).fold(0.0, f64::max);
    // Among the parts as wide as the widest, the straightest takes the load.
    let taper = touched
        .iter()
        .filter(|t| t.0 >= widest - SAME_WIDTH_M)
        .map(|t| t.1)
        .fold(f64::INFINITY, f64::min);
    if taper > 0.0 && taper.is_finite() {
        Side::Taper(taper)
    } else {
        Side::Straight
    }
}
