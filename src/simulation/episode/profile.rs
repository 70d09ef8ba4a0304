//! Motion profiles and small vector arithmetic the phases share.

use rapier3d::math::Rotation;

/// Position along a trapezoidal velocity profile covering `distance` at time `t`.
pub(super) fn trapezoid(distance: f64, speed: f64, acceleration: f64, t: f64) -> f64 {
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

pub(super) fn trapezoid_duration(distance: f64, speed: f64, acceleration: f64) -> f64 {
    let ramp_time = speed / acceleration;
    if acceleration * ramp_time * ramp_time >= distance {
        2.0 * (distance / acceleration).sqrt()
    } else {
        2.0 * ramp_time + (distance - speed * ramp_time) / speed
    }
}

pub(super) fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

pub(super) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(super) fn steps_for(seconds: f64, dt: f64) -> u32 {
    (seconds / dt).ceil().max(1.0) as u32
}

pub(super) fn quat(rotation: Rotation) -> [f64; 4] {
    [
        f64::from(rotation.x),
        f64::from(rotation.y),
        f64::from(rotation.z),
        f64::from(rotation.w),
    ]
}
