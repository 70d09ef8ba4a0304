//! Judging a phase's readings: whether the hand struck the object, closed on it, held it and
//! lifted it, and, when not, which failure that is and the cause in words.

use rapier3d::math::Vector;

use super::super::Phase;
use super::profile::distance;
use super::{Runner, Stop};
use crate::domain::Outcome;

/// A hand force on the object above this during the approach is a collision (N).
const APPROACH_CONTACT_N: f64 = 0.3;
/// The object moved this much during the approach: something pushed it (m).
const APPROACH_PUSH_M: f64 = 0.002;
/// A pad touches the object when it presses with at least this share of the commanded force.
pub(super) const TOUCH_SHARE: f64 = 0.5;
/// During the lift a pad has lost contact below this share of the commanded force.
pub(super) const HOLD_SHARE: f64 = 0.25;
/// A finger this close to its closed stop has closed on nothing (m).
pub(super) const CLOSED_STOP_M: f64 = 0.0005;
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

const GRAVITY: f64 = 9.81;

fn side_name(finger: usize) -> &'static str {
    if finger == 0 { "left" } else { "right" }
}

/// A step of the approach: a pad or the palm struck the object, or it was pushed, `short_m`
/// before the grasp pose.
pub(super) fn clear_on_the_way_in(
    forces: [f64; 2],
    palm: f64,
    pushed: f64,
    short_m: f64,
) -> Result<(), Stop> {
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
                short_m * 1000.0,
                pushed * 1000.0
            ),
        ));
    }
    Ok(())
}

/// The end of the close: both pads must have touched the object (`z_mm`: the grasp height).
pub(super) fn closed_on_the_object(touched: [bool; 2], z_mm: f64) -> Result<(), Stop> {
    match (touched[0], touched[1]) {
        (true, true) => Ok(()),
        (false, false) => Err(Stop(
            Outcome::GraspError,
            format!(
                "the fingers closed on nothing: no part of the object lies between the pads at {z_mm:.0} mm"
            ),
        )),
        (one, _) => {
            let missing = if one { 1 } else { 0 };
            Err(Stop(
                Outcome::GraspError,
                format!(
                    "only one finger reached the object: the {} pad closed on nothing at {z_mm:.0} mm",
                    side_name(missing)
                ),
            ))
        }
    }
}

/// The end of the squeeze: each pad must press with its share of the commanded force.
pub(super) fn squeezed(forces: [f64; 2], force_n: f64) -> Result<(), Stop> {
    if let Some(i) = (0..2).find(|&i| forces[i] < TOUCH_SHARE * force_n) {
        return Err(Stop(
            Outcome::GraspError,
            format!(
                "the {} pad lost the object while squeezing: {:.1} N of the {:.1} N commanded",
                side_name(i),
                forces[i],
                force_n
            ),
        ));
    }
    Ok(())
}

/// The table bears almost none of the object's weight.
pub(super) fn unloaded(table_force_n: f64, mass_kg: f64) -> bool {
    table_force_n < TABLE_SHARE * mass_kg * GRAVITY
}

/// The object has left the table: it rose `rise_m` since the lift began, or the table has borne
/// almost none of its weight for `unloaded_steps` steps.
pub(super) fn left_table(rise_m: f64, unloaded_steps: u32, lost_limit: u32) -> bool {
    rise_m >= LEFT_TABLE_M || unloaded_steps >= lost_limit
}

/// One step's readings during the lift and hold.
pub(super) struct LiftReading {
    /// Steps in a row with a pad below its hold share.
    pub(super) lost_steps: u32,
    /// Steps of lost contact that end the lift.
    pub(super) lost_limit: u32,
    /// How far the object moved in the fingers (m).
    pub(super) slip_m: f64,
    /// Slip the episode tolerates (m).
    pub(super) slip_tolerance_m: f64,
    /// How far the object turned in the fingers (rad).
    pub(super) turned_rad: f64,
    /// How far the hand had risen (mm).
    pub(super) hand_rise_mm: f64,
}

impl LiftReading {
    /// What went wrong, if anything: contact lost, the object slipped, or it turned.
    pub(super) fn failure(&self) -> Option<String> {
        let hand_rise = self.hand_rise_mm;
        if self.lost_steps >= self.lost_limit {
            Some(format!(
                "the fingers lost contact with the object when the hand had risen {hand_rise:.0} mm"
            ))
        } else if self.slip_m > self.slip_tolerance_m {
            Some(format!(
                "the object slipped {:.0} mm in the fingers when the hand had risen {hand_rise:.0} mm",
                self.slip_m * 1000.0
            ))
        } else if self.turned_rad > TURNED_RAD {
            Some(format!(
                "the object turned {:.0}° in the fingers when the hand had risen {hand_rise:.0} mm",
                self.turned_rad.to_degrees()
            ))
        } else {
            None
        }
    }
}

impl Runner<'_> {
    /// Closing or squeezing must leave the object standing where it was (`start`: its centre
    /// of mass before).
    pub(super) fn check_not_pushed(&self, start: [f64; 3], while_doing: &str) -> Result<(), Stop> {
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

    /// A failure during the lift or hold: a lift error once the object had left the table, else
    /// the grasp never held it.
    pub(super) fn lift_stop(&self, failure: String, left_table: bool) -> Stop {
        if !left_table {
            return Stop(Outcome::GraspError, self.no_hold_cause());
        }
        let during = if self.phase == Phase::Hold {
            " during the hold"
        } else {
            ""
        };
        Stop(Outcome::LiftError, format!("{failure}{during}"))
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
