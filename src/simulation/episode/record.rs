//! The storyboard's frames: snapshots of the hand, its fingers and the object as the run goes.

use rapier3d::math::{Pose, Vector};

use super::super::world::a3;
use super::super::{BoxPose, Frame};
use super::Runner;
use super::profile::quat;

/// Snapshots every this many steps when recording.
pub(super) const FRAME_EVERY: u32 = 8;

impl Runner<'_> {
    pub(super) fn record(&mut self) {
        let forces = self.world.pad_forces();
        self.record_with(forces);
    }

    pub(super) fn record_with(&mut self, forces: [f64; 2]) {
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
    pub(super) fn record_pose(&mut self, pose: Pose) {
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
}
