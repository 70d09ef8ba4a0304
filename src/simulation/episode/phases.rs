//! The episode's phases, in order: approach, close, squeeze, then lift and hold. Each moves the
//! hand or drives the fingers step by step and hands its readings to `classify`, which says
//! whether the phase ended the run and why.

use rapier3d::math::{Pose, Vector};

use super::super::Phase;
use super::classify::{self, CLOSED_STOP_M, HOLD_SHARE, TOUCH_SHARE};
use super::profile::{distance, steps_for, sub, trapezoid, trapezoid_duration};
use super::{Runner, Stop};

const APPROACH_SPEED_M_S: f64 = 0.25;
const APPROACH_ACCELERATION_M_S2: f64 = 2.5;
const SETTLE_S: f64 = 0.05;
const SQUEEZE_RAMP_S: f64 = 0.15;
const SQUEEZE_SETTLE_S: f64 = 0.05;
/// Contact lost for this long ends the lift (s).
const LOST_CONTACT_S: f64 = 0.05;

impl Runner<'_> {
    /// Settle, then move the open hand along its approach axis to the grasp pose.
    pub(super) fn approach(&mut self) -> Result<(), Stop> {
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
            classify::clear_on_the_way_in(forces, palm, pushed, d - s)?;
        }
        self.record();
        Ok(())
    }

    /// Close the fingers at the touch force until each touches the object or reaches its stop.
    pub(super) fn close(&mut self) -> Result<(), Stop> {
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
        classify::closed_on_the_object(touched, z)?;
        self.check_not_pushed(start, "closing")
    }

    /// Ramp the grip from the touch force to the commanded force, then let it settle.
    pub(super) fn squeeze(&mut self) -> Result<(), Stop> {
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
        classify::squeezed(forces, self.force_n)?;
        self.check_not_pushed(start, "squeezing")
    }

    /// Raise the hand to the lift height and hold it there, watching contact, slip and turn;
    /// the cause of a success when the object stayed held throughout.
    pub(super) fn lift_and_hold(&mut self) -> Result<String, Stop> {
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
            let unloaded = classify::unloaded(self.world.table_force(), self.object.mass_kg);
            unloaded_steps = if unloaded { unloaded_steps + 1 } else { 0 };
            left_table |= classify::left_table(com[2] - com0[2], unloaded_steps, lost_limit);
            self.slip_m = distance(sub(com, self.world.pad_midpoint()), offset0);
            let hand_rise = rise * 1000.0;
            let holding = forces[0].min(forces[1]) >= HOLD_SHARE * self.force_n;
            lost = if holding { 0 } else { lost + 1 };
            let turned = {
                let rotation = hand_start.rotation.inverse() * self.world.object_pose().rotation;
                f64::from(rotation0.angle_between(rotation))
            };
            let reading = classify::LiftReading {
                lost_steps: lost,
                lost_limit,
                slip_m: self.slip_m,
                slip_tolerance_m: self.config.slip_tolerance_m,
                turned_rad: turned,
                hand_rise_mm: hand_rise,
            };
            if let Some(failure) = reading.failure() {
                return Err(self.lift_stop(failure, left_table));
            }
        }
        Ok(format!(
            "held through the lift and the {:.1} s hold: the object rose {:.0} mm, slipping {:.1} mm",
            self.config.hold_s,
            self.lift_height_m * 1000.0,
            self.slip_m * 1000.0
        ))
    }
}
