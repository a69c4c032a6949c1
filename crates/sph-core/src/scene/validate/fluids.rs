//! `[[fluid]]`: volumes filled with particles at the start, and the rule that a scene has
//! something to simulate at all.

use super::phases::Phases;
use super::shape::check_shape;
use super::{Issue, Segment, key};
use crate::scene::{PhaseKind, Scene};

/// A scene needs a fluid, a bubble or an emitter; each `[[fluid]]` a fluid phase, a shape
/// with an inside, a jitter below half a spacing and a finite velocity.
pub(super) fn check_fluids(scene: &Scene, phases: &Phases, issues: &mut Vec<Issue>) {
    if scene.fluids.is_empty() && scene.bubbles.is_empty() && scene.emitters.is_empty() {
        issues.push(Issue {
            path: vec![key("fluid")],
            message: "the scene has no [[fluid]], [[bubble]] or [[emitter]] entry: nothing to simulate".into(),
        });
    }
    for (i, f) in scene.fluids.iter().enumerate() {
        let at = |k: &str| vec![key("fluid"), Segment::Index(i), key(k)];
        phases.check_ref(at("phase"), &f.phase, PhaseKind::Fluid, issues);
        if let Err(m) = check_shape(&f.shape, false) {
            issues.push(Issue { path: at("shape"), message: m });
        }
        if !(f.jitter.is_finite() && (0.0..0.5).contains(&f.jitter)) {
            issues.push(Issue {
                path: at("jitter"),
                message: format!("must be a fraction of Δx within [0, 0.5), got {}", f.jitter),
            });
        }
        if f.velocity.iter().any(|v| !v.is_finite()) {
            issues.push(Issue { path: at("velocity"), message: "must be three finite numbers in m/s".into() });
        }
    }
}
