//! Kinematic solids: rigid motion by keyframes (docs/scene-format.md#moving-solids), so that an
//! egg shell can crack open or a nozzle can swing.
//!
//! A solid with keyframes is sampled once in its rest pose. At time t every one of its
//! boundary particles sits at
//!
//!   x(t) = pivot + T(t) + R(t)·(x_rest − pivot),
//!
//! where T and R are interpolated between the two keyframes around t: T linearly, R by
//! spherical linear interpolation of the keyframes' axis–angle rotations (the constant-speed
//! turn between them, which is what "linear" means for a rotation). Before the first keyframe
//! the solid holds the first pose, after the last it holds the last. A boundary particle's
//! velocity over a step is (x(t + Δt) − x(t))/Δt, so the positions the fluid sees and the
//! velocities its wall friction reads agree exactly over the step.

use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

/// One pose of a kinematic solid: at `time`, translated by `translation` and turned by
/// `angle_deg` about `axis` through the solid's pivot, both from the rest pose.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Keyframe {
    /// Time (s).
    pub time: f32,
    /// Displacement from the rest pose (m).
    #[serde(default)]
    pub translation: [f32; 3],
    /// Rotation axis (normalised by the simulator).
    #[serde(default = "default_up")]
    pub axis: [f32; 3],
    /// Rotation angle in degrees (right-handed about `axis`).
    #[serde(default)]
    pub angle_deg: f32,
}

fn default_up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}

/// One solid's motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    pivot: Vec3,
    keys: Vec<Key>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Key {
    time: f64,
    translation: Vec3,
    rotation: Quat,
}

impl Motion {
    /// The motion of validated keyframes (times strictly increasing, axes non-zero) about
    /// `pivot`.
    pub fn new(keyframes: &[Keyframe], pivot: Vec3) -> Self {
        let keys = keyframes
            .iter()
            .map(|k| Key { time: k.time as f64, translation: Vec3::from(k.translation), rotation: rotation_of(k) })
            .collect();
        Self { pivot, keys }
    }

    /// Translation and rotation at time `t`.
    pub fn pose(&self, t: f64) -> (Vec3, Quat) {
        let (first, last) = match (self.keys.first(), self.keys.last()) {
            (Some(f), Some(l)) => (f, l),
            _ => return (Vec3::ZERO, Quat::IDENTITY),
        };
        if t <= first.time {
            return (first.translation, first.rotation);
        }
        if t >= last.time {
            return (last.translation, last.rotation);
        }
        let next = self.keys.partition_point(|k| k.time <= t);
        let (a, b) = (&self.keys[next - 1], &self.keys[next]);
        let s = ((t - a.time) / (b.time - a.time)) as f32;
        (a.translation.lerp(b.translation, s), a.rotation.slerp(b.rotation, s))
    }

    /// Where a point of the rest pose is at time `t`.
    pub fn place(&self, rest: Vec3, t: f64) -> Vec3 {
        let (translation, rotation) = self.pose(t);
        self.pivot + translation + rotation * (rest - self.pivot)
    }

    /// True when the solid is at rest between `t0` and `t1` (both poses equal and no keyframe
    /// in between), so its particles need not move.
    pub fn still_between(&self, t0: f64, t1: f64) -> bool {
        self.pose(t0) == self.pose(t1) && !self.keys.iter().any(|k| k.time > t0 && k.time < t1)
    }

    /// The rotation centre.
    pub fn pivot(&self) -> Vec3 {
        self.pivot
    }

    /// Every keyframe's pose, for bounds of the swept region.
    pub fn poses(&self) -> impl Iterator<Item = (Vec3, Quat)> + '_ {
        self.keys.iter().map(|k| (k.translation, k.rotation))
    }
}

fn rotation_of(k: &Keyframe) -> Quat {
    let axis = Vec3::from(k.axis);
    if k.angle_deg == 0.0 || axis.length_squared() == 0.0 {
        Quat::IDENTITY
    } else {
        Quat::from_axis_angle(axis.normalize(), k.angle_deg.to_radians())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(time: f32, translation: [f32; 3], angle_deg: f32) -> Keyframe {
        Keyframe { time, translation, axis: [0.0, 0.0, 1.0], angle_deg }
    }

    #[test]
    fn translation_is_linear_and_held_outside_the_keys() {
        let m = Motion::new(&[key(1.0, [0.0; 3], 0.0), key(3.0, [2.0, 0.0, -4.0], 0.0)], Vec3::ZERO);
        let p = Vec3::new(0.5, 0.5, 0.5);
        assert_eq!(m.place(p, 0.0), p);
        assert!((m.place(p, 2.0) - (p + Vec3::new(1.0, 0.0, -2.0))).length() < 1e-6);
        assert!((m.place(p, 9.0) - (p + Vec3::new(2.0, 0.0, -4.0))).length() < 1e-6);
        assert!(m.still_between(0.0, 0.9) && !m.still_between(0.9, 1.1) && m.still_between(3.0, 4.0));
    }

    #[test]
    fn rotation_turns_about_the_pivot_at_constant_speed() {
        // 0° at t = 0 to 90° about +z at t = 1, pivot (1, 0, 0): the point (2, 0, 0) goes round
        // a unit circle; at t = 0.5 it is 45° on.
        let m = Motion::new(&[key(0.0, [0.0; 3], 0.0), key(1.0, [0.0; 3], 90.0)], Vec3::X);
        let p = Vec3::new(2.0, 0.0, 0.0);
        let half = m.place(p, 0.5);
        let expect = Vec3::X + Vec3::new(std::f32::consts::FRAC_1_SQRT_2, std::f32::consts::FRAC_1_SQRT_2, 0.0);
        println!("rotated point at t = 0.5: {half}, expected {expect}");
        assert!((half - expect).length() < 1e-6);
        assert!((m.place(p, 1.0) - Vec3::new(1.0, 1.0, 0.0)).length() < 1e-6);
        // Distance to the pivot is kept all the way.
        for i in 0..=10 {
            let q = m.place(p, i as f64 / 10.0);
            assert!(((q - Vec3::X).length() - 1.0).abs() < 1e-6);
        }
    }
}
