//! `[[solid]]`: boundary shapes, their layers, kept half-spaces, pivot and keyframed motion,
//! and the warning for a falling scene with nothing to land on.

use super::phases::Phases;
use super::shape::check_shape;
use super::{Issue, Segment, Warning, key};
use crate::scene::{KeyframeSpec, PhaseKind, Scene, Shape, SolidSpec};

/// Every `[[solid]]` entry, in file order.
pub(super) fn check_solids(scene: &Scene, phases: &Phases, issues: &mut Vec<Issue>) {
    for (i, s) in scene.solids.iter().enumerate() {
        check_solid(i, s, phases, issues);
    }
}

/// `solid[i]`: a solid phase, a valid shape, 1–8 layers, an inside only where the shape has
/// one, finite half-spaces, keyframes and pivot.
fn check_solid(i: usize, s: &SolidSpec, phases: &Phases, issues: &mut Vec<Issue>) {
    let at = |k: &str| vec![key("solid"), Segment::Index(i), key(k)];
    phases.check_ref(at("phase"), &s.phase, PhaseKind::Solid, issues);
    if let Err(m) = check_shape(&s.shape, true) {
        issues.push(Issue { path: at("shape"), message: m });
    }
    if !(1..=8).contains(&s.layers) {
        issues.push(Issue { path: at("layers"), message: format!("must be within 1..=8, got {}", s.layers) });
    }
    if matches!(s.shape, Shape::Plane { .. }) && s.inside {
        issues.push(Issue { path: at("inside"), message: "a plane has no inside; remove `inside`".into() });
    }
    for (k, h) in s.keep.iter().enumerate() {
        let n = glam::Vec3::from(h.normal);
        if !(h.point.iter().all(|c| c.is_finite()) && n.is_finite() && n.length() > 1e-6) {
            issues.push(Issue {
                path: vec![key("solid"), Segment::Index(i), key("keep"), Segment::Index(k)],
                message: "needs a finite point and a finite, non-zero normal pointing into the kept side".into(),
            });
        }
    }
    check_keyframes(
        &s.keyframes,
        |k, field| vec![key("solid"), Segment::Index(i), key("keyframes"), Segment::Index(k), key(field)],
        issues,
    );
    if s.pivot.is_some_and(|p| p.iter().any(|c| !c.is_finite())) {
        issues.push(Issue { path: at("pivot"), message: "must be three finite numbers in m".into() });
    }
}

/// Keyframes: finite values, a rotation axis when there is an angle, times strictly
/// increasing and not negative.
fn check_keyframes(keys: &[KeyframeSpec], at: impl Fn(usize, &str) -> Vec<Segment>, issues: &mut Vec<Issue>) {
    for (k, key) in keys.iter().enumerate() {
        if !(key.time.is_finite() && key.time >= 0.0) {
            issues.push(Issue { path: at(k, "time"), message: format!("must be a time ≥ 0 in s, got {}", key.time) });
        } else if k > 0 && key.time <= keys[k - 1].time {
            issues.push(Issue {
                path: at(k, "time"),
                message: format!(
                    "keyframes must be in increasing time order: {} s follows {} s",
                    key.time,
                    keys[k - 1].time
                ),
            });
        }
        if key.translation.iter().any(|c| !c.is_finite()) {
            issues.push(Issue { path: at(k, "translation"), message: "must be three finite numbers in m".into() });
        }
        if !key.angle_deg.is_finite() {
            issues.push(Issue { path: at(k, "angle_deg"), message: format!("must be finite, got {}", key.angle_deg) });
        }
        let axis = glam::Vec3::from(key.axis);
        if !(axis.is_finite() && (axis.length() > 1e-6 || key.angle_deg == 0.0)) {
            issues.push(Issue { path: at(k, "axis"), message: "must be a finite, non-zero vector".into() });
        }
    }
}

/// Legal, but the fluid never comes to rest.
pub(super) fn warn_no_solids(scene: &Scene, warnings: &mut Vec<Warning>) {
    if scene.solids.is_empty() && glam::Vec3::from(scene.simulation.gravity).length() > 0.0 {
        warnings.push(Warning("the scene has gravity but no solids: the fluid falls forever".into()));
    }
}
