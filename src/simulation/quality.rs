//! Grasp quality from contacts: the grasp wrench space (GWS) and its epsilon and volume.
//!
//! The measures are those of Ferrari and Canny, "Planning optimal grasps" (ICRA 1992), as
//! GraspIt! reports them ("epsilon" and "volume" of its L1 wrench space): each contact's friction
//! cone is linearised by [`FRICTION_CONE_EDGES`] edges, each a force of unit normal component
//! (`n + µ (cos θ t₁ + sin θ t₂)`), with its torque about the object's centre of mass divided by a
//! characteristic length (the object's largest distance from its centre of mass, as GraspIt!
//! scales torques). The GWS is the convex hull of every edge's 6-D wrench: the wrenches that
//! contact forces summing to one unit of normal force can resist. Epsilon is the radius of the
//! largest ball about the origin inside it (0 when the origin is not inside: some wrench cannot be
//! resisted at all), volume its 6-D volume.
//!
//! The hull is Qhull's (the `qhull` crate, its C source vendored): parry3d's hulls are 3-D only,
//! and Qhull is what GraspIt! builds its wrench spaces with; a linear program would give epsilon
//! but not the volume. The volume is summed over the hull's simplicial facets (the cone from the
//! centroid to each), and a full-rank set that Qhull cannot hull is an error, never a zero
//! quality. The quality is measured and never fed back into an episode.

use nalgebra::{DMatrix, Vector3};

use super::model::{ObjectModel, PartShape};

/// Edges of each linearised friction cone (GraspIt!'s default is 8).
pub const FRICTION_CONE_EDGES: usize = 8;

/// A wrench set whose 6th singular value is below this share of its first spans fewer than six
/// dimensions: its hull has no interior (epsilon and volume 0). The wrenches are of order one.
const RANK_TOLERANCE: f64 = 1e-6;

/// One point where the hand presses on the object.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Position relative to the object's centre of mass (m), in any frame fixed to the world.
    pub point: [f64; 3],
    /// Unit direction of the normal force the hand applies to the object (into the object).
    pub normal: [f64; 3],
    /// Coulomb friction coefficient of the contact.
    pub friction: f64,
}

/// Epsilon and volume of a grasp's wrench space.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GraspQuality {
    /// Radius of the largest origin-centred ball inside the wrench space (0 if none).
    pub epsilon: f64,
    /// The wrench space's 6-D volume.
    pub volume: f64,
}

/// Why a quality could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum QualityError {
    /// An input figure is unusable.
    #[error("grasp quality: {0}")]
    BadInput(String),
    /// Qhull refused a full-rank wrench set.
    #[error("grasp quality: Qhull failed on {points} wrenches: {message}")]
    Hull {
        /// Number of wrenches given.
        points: usize,
        /// Qhull's message.
        message: String,
    },
}

/// The primitive wrenches of `contacts`: [`FRICTION_CONE_EDGES`] per contact, force then torque
/// over `length`.
pub fn wrenches(contacts: &[Contact], length: f64) -> Result<Vec<[f64; 6]>, QualityError> {
    if !(length.is_finite() && length > 0.0) {
        return Err(QualityError::BadInput(format!(
            "the torque scale must be a positive length, got {length}"
        )));
    }
    let mut out = Vec::with_capacity(contacts.len() * FRICTION_CONE_EDGES);
    for contact in contacts {
        let n = Vector3::from(contact.normal);
        let r = Vector3::from(contact.point);
        let finite = n.iter().chain(r.iter()).all(|x| x.is_finite());
        if !finite || n.norm() < 1e-9 || !(contact.friction.is_finite() && contact.friction >= 0.0)
        {
            return Err(QualityError::BadInput(format!(
                "contact at {:?} with normal {:?} and µ {}",
                contact.point, contact.normal, contact.friction
            )));
        }
        let n = n.normalize();
        // Any unit vector not along n starts the tangent basis.
        let seed = if n.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let t1 = n.cross(&seed).normalize();
        let t2 = n.cross(&t1);
        for k in 0..FRICTION_CONE_EDGES {
            let angle = std::f64::consts::TAU * k as f64 / FRICTION_CONE_EDGES as f64;
            let force = n + (t1 * angle.cos() + t2 * angle.sin()) * contact.friction;
            let torque = r.cross(&force) / length;
            out.push([force.x, force.y, force.z, torque.x, torque.y, torque.z]);
        }
    }
    Ok(out)
}

/// Epsilon and volume of the grasp whose contacts are `contacts`, torques over `length`.
pub fn grasp_quality(contacts: &[Contact], length: f64) -> Result<GraspQuality, QualityError> {
    wrench_space_quality(&wrenches(contacts, length)?)
}

/// Epsilon and volume of the convex hull of `points` (6-D wrenches).
pub fn wrench_space_quality(points: &[[f64; 6]]) -> Result<GraspQuality, QualityError> {
    if let Some(bad) = points.iter().find(|w| w.iter().any(|x| !x.is_finite())) {
        return Err(QualityError::BadInput(format!(
            "a wrench {bad:?} is not finite"
        )));
    }
    if points.len() < 7 || rank(points) < 6 {
        return Ok(GraspQuality::default());
    }
    // "QJ" joggles the input by a few ulps so every facet is a simplex: the contacts of a pad
    // on a cylinder lie almost on a line, and unjoggled Qhull stops on such nearly flat sets
    // (a topology error, QH6271); the joggle draws from reentrant Qhull's own generator at its
    // fixed default seed, so results repeat.
    hull_quality(points, &["QJ"])
}

/// Epsilon and volume of the hull Qhull builds of a full-rank wrench set with `options`. A hull
/// of full rank has an interior: a Qhull failure, a hull without facets, a facet that is no
/// simplex (the joggle makes every one a simplex) or a volume that is not positive is an error,
/// never a zero quality.
fn hull_quality(points: &[[f64; 6]], options: &[&str]) -> Result<GraspQuality, QualityError> {
    let hull_error = |message: String| QualityError::Hull {
        points: points.len(),
        message,
    };
    let qh = qhull::Qh::builder()
        .qhull_args(options.iter().copied())
        .map_err(|e| hull_error(e.to_string()))?
        .build_from_iter(points.iter().map(|w| w.iter().copied()))
        .map_err(|e| hull_error(e.to_string()))?;
    // The centroid lies inside a full-rank hull: the hull is the union of the cones from it
    // to each simplicial facet, whose volumes are |det(v₁ - c, ..., v₆ - c)| / 6!.
    let mut centroid = [0.0; 6];
    for w in points {
        for (c, x) in centroid.iter_mut().zip(w) {
            *c += x / points.len() as f64;
        }
    }
    let (mut epsilon, mut volume, mut facets) = (f64::INFINITY, 0.0, 0usize);
    for facet in qh.facets() {
        facets += 1;
        // Qhull's hyperplanes: normal · x + offset = 0, negative inside, so the origin lies
        // -offset inside each facet.
        epsilon = epsilon.min(-facet.offset());
        let corners: Vec<&[f64]> = facet
            .vertices()
            .map(|set| set.iter().filter_map(|v| v.point()).collect())
            .unwrap_or_default();
        if corners.len() != 6 {
            return Err(hull_error(format!(
                "facet {} has {} vertices, expected a simplex of 6",
                facet.id(),
                corners.len()
            )));
        }
        let edges = DMatrix::from_fn(6, 6, |row, col| corners[col][row] - centroid[row]);
        volume += edges.determinant().abs() / 720.0;
    }
    if facets == 0 || !epsilon.is_finite() || !(volume.is_finite() && volume > 0.0) {
        return Err(hull_error(format!(
            "a hull of {facets} facets, epsilon {epsilon}, volume {volume}: a full-rank set has \
             an interior"
        )));
    }
    Ok(GraspQuality {
        epsilon: epsilon.max(0.0),
        volume,
    })
}

/// The dimension of the affine span of the wrenches (the linear span about their centroid), by
/// singular values.
fn rank(points: &[[f64; 6]]) -> usize {
    let n = points.len() as f64;
    let mut mean = [0.0; 6];
    for w in points {
        for (m, x) in mean.iter_mut().zip(w) {
            *m += x / n;
        }
    }
    let matrix = DMatrix::from_fn(6, points.len(), |row, col| points[col][row] - mean[row]);
    let values = matrix.singular_values();
    let largest = values.iter().copied().fold(0.0, f64::max);
    values
        .iter()
        .filter(|&&s| s > RANK_TOLERANCE * largest && largest > 0.0)
        .count()
}

/// The object's largest distance from its centre of mass (m): the torque scale GraspIt! uses.
pub fn characteristic_length(object: &ObjectModel) -> f64 {
    let parts = object.parts();
    let masses = object.part_masses();
    let total: f64 = masses.iter().sum();
    let mut com = [0.0; 3];
    for (part, mass) in parts.iter().zip(&masses) {
        for (c, x) in com.iter_mut().zip(part.centre) {
            *c += x * mass / total;
        }
    }
    let mut farthest = 0.0f64;
    for part in &parts {
        let [cx, cy, cz] = part.centre;
        let (dx, dy, dz) = (cx - com[0], cy - com[1], cz - com[2]);
        let mut ends = |radius: f64, height: f64| {
            // The farthest point of a round end lies on its rim, on the side away from the
            // centre of mass.
            let across = (dx * dx + dy * dy).sqrt() + radius;
            for z in [dz - height / 2.0, dz + height / 2.0] {
                farthest = farthest.max((across * across + z * z).sqrt());
            }
        };
        match part.shape {
            PartShape::Cylinder { diameter, height } => ends(diameter / 2.0, height),
            PartShape::Frustum {
                bottom_diameter,
                top_diameter,
                height,
            } => {
                let across = (dx * dx + dy * dy).sqrt();
                for (radius, z) in [
                    (bottom_diameter / 2.0, dz - height / 2.0),
                    (top_diameter / 2.0, dz + height / 2.0),
                ] {
                    farthest = farthest.max(((across + radius).powi(2) + z * z).sqrt());
                }
            }
            PartShape::Cuboid {
                width,
                depth,
                height,
            } => {
                let corner = |d: f64, half: f64| d.abs() + half;
                let (x, y, z) = (
                    corner(dx, width / 2.0),
                    corner(dy, depth / 2.0),
                    corner(dz, height / 2.0),
                );
                farthest = farthest.max((x * x + y * y + z * z).sqrt());
            }
        }
    }
    farthest
}

/// The area under the ROC curve of `scores` ranking the `positives` above the others: the
/// probability that a positive drawn at random scores above a negative drawn at random, ties
/// counting one half (the Mann-Whitney statistic over the product of the class sizes). `None`
/// when either class is empty or the slices differ in length.
pub fn roc_auc(scores: &[f64], positives: &[bool]) -> Option<f64> {
    if scores.len() != positives.len() {
        return None;
    }
    let pos: Vec<f64> = scores
        .iter()
        .zip(positives)
        .filter(|(_, p)| **p)
        .map(|(s, _)| *s)
        .collect();
    let neg: Vec<f64> = scores
        .iter()
        .zip(positives)
        .filter(|(_, p)| !**p)
        .map(|(s, _)| *s)
        .collect();
    if pos.is_empty() || neg.is_empty() {
        return None;
    }
    let mut wins = 0.0;
    for p in &pos {
        for n in &neg {
            wins += if p > n {
                1.0
            } else if p == n {
                0.5
            } else {
                0.0
            };
        }
    }
    Some(wins / (pos.len() * neg.len()) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contact(point: [f64; 3], normal: [f64; 3], friction: f64) -> Contact {
        Contact {
            point,
            normal,
            friction,
        }
    }

    #[test]
    fn a_single_contact_resists_nothing_in_every_direction() {
        let one = [contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], 0.5)];
        assert_eq!(grasp_quality(&one, 1.0).unwrap(), GraspQuality::default());
        assert_eq!(grasp_quality(&[], 1.0).unwrap(), GraspQuality::default());
    }

    #[test]
    fn two_antipodal_point_contacts_cannot_resist_torsion_about_their_axis() {
        // On a unit sphere, pressing at ±x: every torque r × f is normal to x, so the wrenches
        // span five dimensions and the hull has no interior (epsilon 0), whatever µ is.
        let pair = [
            contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], 0.5),
            contact([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.5),
        ];
        let w = wrenches(&pair, 1.0).unwrap();
        assert_eq!(w.len(), 16);
        assert!(w.iter().all(|w| w[3] == 0.0));
        assert_eq!(rank(&w), 5);
        assert_eq!(grasp_quality(&pair, 1.0).unwrap(), GraspQuality::default());
    }

    #[test]
    fn the_cross_polytope_has_epsilon_and_volume_by_hand() {
        // The hull of ±e_i in 6-D is the L1 unit ball: its facets lie 1/√6 from the origin and
        // its volume is 2⁶ / 6!.
        let mut points = Vec::new();
        for i in 0..6 {
            for sign in [1.0, -1.0] {
                let mut w = [0.0; 6];
                w[i] = sign;
                points.push(w);
            }
        }
        let q = wrench_space_quality(&points).unwrap();
        // Within Qhull's joggle (QJ moves each point by a few parts in 10⁹).
        assert!((q.epsilon - 1.0 / 6f64.sqrt()).abs() < 1e-6, "{q:?}");
        assert!((q.volume - 64.0 / 720.0).abs() < 1e-6, "{q:?}");
    }

    #[test]
    fn a_hull_beside_the_origin_has_zero_epsilon_and_its_volume() {
        // The unit cube [0, 1]⁶ shifted by 2 along x: origin outside, volume 1.
        let mut points = Vec::new();
        for corner in 0..64u32 {
            let mut w = [0.0; 6];
            for (i, x) in w.iter_mut().enumerate() {
                *x = f64::from((corner >> i) & 1);
            }
            w[0] += 2.0;
            points.push(w);
        }
        let q = wrench_space_quality(&points).unwrap();
        assert_eq!(q.epsilon, 0.0);
        assert!((q.volume - 1.0).abs() < 1e-6, "{q:?}");
    }

    #[test]
    fn four_contacts_of_two_pads_on_a_box_hold_in_every_direction() {
        // Two square pads pressing a cube of side 2 across y, each touching at four corners
        // of a 1 × 1 square: forces, torsion and every torque can be resisted.
        let mut contacts = Vec::new();
        for (y, ny) in [(1.0, -1.0), (-1.0, 1.0)] {
            for (x, z) in [(0.5, 0.5), (-0.5, 0.5), (0.5, -0.5), (-0.5, -0.5)] {
                contacts.push(contact([x, y, z], [0.0, ny, 0.0], 0.5));
            }
        }
        let q = grasp_quality(&contacts, 3f64.sqrt()).unwrap();
        assert!(q.epsilon > 0.0 && q.volume > 0.0, "{q:?}");
        // Without friction nothing holds the cube along x or z: epsilon 0 though the normal
        // forces alone span the wrenches in y and about x and z.
        let frictionless: Vec<_> = contacts
            .iter()
            .map(|c| Contact {
                friction: 0.0,
                ..*c
            })
            .collect();
        assert_eq!(
            grasp_quality(&frictionless, 3f64.sqrt()).unwrap().epsilon,
            0.0
        );
        // More friction, a wider cone: a larger ball fits.
        let grippy: Vec<_> = contacts
            .iter()
            .map(|c| Contact {
                friction: 1.0,
                ..*c
            })
            .collect();
        assert!(grasp_quality(&grippy, 3f64.sqrt()).unwrap().epsilon > q.epsilon);
    }

    /// Qhull runs that fail on a full-rank set: an option error, an input error and a topology
    /// error (angle post-merging, "A0", merges until only 7 facets remain).
    const REFUSED: &[&[&str]] = &[&["QJ", "Qbogus"], &["QJ", "QV100"], &["QJ", "A0"]];

    #[test]
    fn a_hull_qhull_refuses_is_an_error_not_a_zero() {
        // The cross-polytope is full rank; Qhull refusing it (here an option it rejects) must
        // surface as an error, not as epsilon 0.
        let mut points = Vec::new();
        for i in 0..6 {
            for sign in [1.0, -1.0] {
                let mut w = [0.0; 6];
                w[i] = sign;
                points.push(w);
            }
        }
        for options in REFUSED {
            let refused = hull_quality(&points, options);
            assert!(
                matches!(refused, Err(QualityError::Hull { points: 12, .. })),
                "{options:?}: {refused:?}"
            );
        }
        let mut nan = points.clone();
        nan[0][0] = f64::NAN;
        assert!(matches!(
            wrench_space_quality(&nan),
            Err(QualityError::BadInput(_))
        ));
    }

    #[test]
    fn bad_inputs_are_refused() {
        let c = contact([0.0; 3], [0.0; 3], 0.5);
        assert!(grasp_quality(&[c], 1.0).is_err());
        let c = contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], 0.5);
        assert!(grasp_quality(&[c], 0.0).is_err());
    }

    #[test]
    fn the_characteristic_length_of_a_box_is_its_half_diagonal() {
        let cube = ObjectModel {
            name: "cube".to_owned(),
            geometry: super::super::Geometry::Cuboid {
                width: 2.0,
                depth: 2.0,
                height: 2.0,
            },
            mass_kg: 1.0,
            friction: 0.5,
        };
        assert!((characteristic_length(&cube) - 3f64.sqrt()).abs() < 1e-12);
        let can = ObjectModel {
            name: "can".to_owned(),
            geometry: super::super::Geometry::Cylinder {
                diameter: 0.06,
                height: 0.08,
            },
            mass_kg: 0.3,
            friction: 0.5,
        };
        assert!((characteristic_length(&can) - 0.05).abs() < 1e-12);
    }

    #[test]
    fn roc_auc_by_hand() {
        // Perfect ranking, reversed ranking, all tied.
        assert_eq!(roc_auc(&[0.9, 0.8, 0.1], &[true, true, false]), Some(1.0));
        assert_eq!(roc_auc(&[0.1, 0.9], &[true, false]), Some(0.0));
        assert_eq!(roc_auc(&[0.0, 0.0, 0.0], &[true, false, false]), Some(0.5));
        // Positives 0.8, 0.4; negatives 0.6, 0.4, 0.2: pairs won 1 + 1 + 1 + 0 + 0.5 + 1 = 4.5 of 6.
        let auc = roc_auc(
            &[0.8, 0.4, 0.6, 0.4, 0.2],
            &[true, true, false, false, false],
        );
        assert_eq!(auc, Some(0.75));
        assert_eq!(roc_auc(&[1.0], &[true]), None);
        assert_eq!(roc_auc(&[1.0, 2.0], &[true]), None);
    }
}
