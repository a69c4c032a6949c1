//! Smooth walls that move: a keyframed solid's surface stays in its rest pose, and each step
//! a particle is carried into that pose (by the inverse of the solid's pose at the step's
//! start) to read its distance and normal there; the normal is turned back into the world.
//!
//! The wall's velocity at a particle is the solid's rigid motion over the step,
//! (x(t + Δt) − x(t))/Δt, of the point of the solid's frame where the particle is: what a sum
//! over rigidly moving boundary particles reads, since each one's velocity differs from it by
//! ω × x_ib, which is perpendicular to x_ib and drops out of the friction sum (the foot's
//! velocity instead would drag the water in a spinning can ω·d too fast at distance d). It
//! enters where a boundary particle's position or velocity would:
//! - the predicted distance d* of the pressure loop reads the wall where it will be at
//!   t + Δt, d* = d + n·(x* − x) − n·v_w Δt, so a wall closing on the fluid compresses it in
//!   the prediction, not one step late (boundary particles stay where they are at t through
//!   the loop; a smooth wall has its end pose at no cost);
//! - friction acts on the velocity relative to the wall, v − v_w;
//! - the wall guard removes only the velocity into the wall relative to it.

use crate::kinematics::Motion;
use glam::{Quat, Vec3};

/// A rigid pose: where a rest-pose point x goes, pivot + translation + rotation·(x − pivot).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Pose {
    translation: Vec3,
    rotation: Quat,
}

/// One smooth wall's keyframed motion over the current step.
#[derive(Clone, Debug, PartialEq)]
pub struct WallMotion {
    motion: Motion,
    start: Pose,
    end: Pose,
    /// 1/Δt of the step, 0 while the solid is still.
    inv_dt: f32,
}

impl WallMotion {
    /// `motion`, posed at t = 0 and still.
    pub fn new(motion: Motion) -> Self {
        let start = pose(&motion, 0.0);
        Self { motion, start, end: start, inv_dt: 0.0 }
    }

    /// Poses the wall for the step from `t0` to `t1`.
    pub fn step(&mut self, t0: f64, t1: f64) {
        self.start = pose(&self.motion, t0);
        self.end = pose(&self.motion, t1);
        let still = self.motion.still_between(t0, t1) || t1 <= t0;
        self.inv_dt = if still { 0.0 } else { (1.0 / (t1 - t0)) as f32 };
    }

    /// The rest-pose point that sits at `x` at the step's start.
    #[inline]
    pub fn to_rest(&self, x: Vec3) -> Vec3 {
        let pivot = self.motion.pivot();
        pivot + self.start.rotation.inverse() * (x - pivot - self.start.translation)
    }

    /// A rest-pose direction as it points at the step's start.
    #[inline]
    pub fn turn(&self, direction: Vec3) -> Vec3 {
        self.start.rotation * direction
    }

    /// The velocity over the step of the solid's rest-pose point `rest` (inside the solid or
    /// not).
    #[inline]
    pub fn velocity(&self, rest: Vec3) -> Vec3 {
        if self.inv_dt == 0.0 {
            return Vec3::ZERO;
        }
        let pivot = self.motion.pivot();
        let at = |p: &Pose| pivot + p.translation + p.rotation * (rest - pivot);
        (at(&self.end) - at(&self.start)) * self.inv_dt
    }
}

fn pose(motion: &Motion, t: f64) -> Pose {
    let (translation, rotation) = motion.pose(t);
    Pose { translation, rotation }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::Keyframe;

    #[test]
    fn a_turning_wall_maps_points_and_reads_the_velocity_of_its_own_points() {
        // 90° about +z in 1 s about the pivot (1, 0, 0), and 1 m/s along +y.
        let keys = [
            Keyframe { time: 0.0, translation: [0.0; 3], axis: [0.0, 0.0, 1.0], angle_deg: 0.0 },
            Keyframe { time: 1.0, translation: [0.0, 1.0, 0.0], axis: [0.0, 0.0, 1.0], angle_deg: 90.0 },
        ];
        let motion = Motion::new(&keys, Vec3::X);
        let mut wall = WallMotion::new(motion.clone());
        let (t0, t1) = (0.25, 0.2501);
        wall.step(t0, t1);
        let rest = Vec3::new(2.0, 0.0, 0.0);
        let world = motion.place(rest, t0);
        assert!((wall.to_rest(world) - rest).length() < 1e-5);
        assert!(
            (wall.turn(Vec3::X) - (motion.place(Vec3::new(2.0, 0.0, 0.0), t0) - motion.place(Vec3::X, t0))).length()
                < 1e-5
        );
        // The point 1 m from the pivot moves at ω = π/2 rad/s round it, plus 1 m/s up.
        let v = wall.velocity(rest);
        let expect = wall.turn(Vec3::Y) * std::f32::consts::FRAC_PI_2 + Vec3::Y;
        println!("velocity {v}, expected {expect}");
        assert!((v - expect).length() < 2e-3, "{v} against {expect}");
        // Still after the last keyframe.
        wall.step(2.0, 2.1);
        assert_eq!(wall.velocity(rest), Vec3::ZERO);
        assert!((wall.to_rest(motion.place(rest, 2.0)) - rest).length() < 1e-5);
    }
}
