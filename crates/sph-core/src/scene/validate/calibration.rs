//! Warnings for values that rest on a measured calibration used outside the conditions it was
//! measured under: a `surface_tension`'s γ ↔ c conversion, and the measured wetting relation
//! for `contact_angle_deg` (docs/validation.md).

use super::Warning;
use crate::calibration::contact_angle;
use crate::calibration::surface_tension::unmeasured_settings;
use crate::calibration::wetting::WettingRelation;
use crate::scene::{PhaseKind, Scene};

/// The first `surface_tension` entry, when the scene's kernel or support ratio differ from the
/// ones its model's calibration was measured with.
pub(super) fn warn_surface_tension(scene: &Scene, warnings: &mut Vec<Warning>) {
    let sim = &scene.simulation;
    if let Some(k) = scene.interactions.iter().position(|e| e.surface_tension.is_some()) {
        let pair = scene.interactions[k].phases.join("–");
        let outside = unmeasured_settings(&sim.interaction_setup());
        if !outside.is_empty() {
            warnings.push(Warning(format!(
                "interaction[{k}] ({pair}): surface_tension's calibration for interaction_model = \"{}\" was \
                 measured with kernel = \"{}\" and support_ratio = {}, and this scene has {}: its γ may \
                 differ from the one asked (docs/validation.md)",
                sim.interaction_model.name(),
                contact_angle::CONDITIONS.kernel.name(),
                contact_angle::CONDITIONS.support_ratio,
                outside.join(", ")
            )));
        }
    }
}

/// Contact angles under the measured wetting relation: a scene outside its conditions falls
/// back to the vacuum relation; inside them, angles outside the validated range or below the
/// wall-friction threshold on a frictionless solid.
pub(super) fn warn_wetting(scene: &Scene, warnings: &mut Vec<Warning>) {
    let measured =
        matches!(scene.simulation.wetting_relation, WettingRelation::Measured | WettingRelation::MeasuredSmooth);
    if measured && scene.interactions.iter().any(|e| e.contact_angle_deg.is_some()) {
        let (relation, conditions) = scene.simulation.measured_relation();
        match conditions.check(&scene.simulation.interaction_setup()) {
            Err(why) => warnings.push(Warning(format!(
                "{why}: its contact_angle_deg entries are converted with the vacuum relation instead, which the \
                 simulator follows some 15° too wetting (set simulation.wetting_relation = \"vacuum\" to choose it)"
            ))),
            Ok(()) => warn_contact_angles(scene, relation, warnings),
        }
    }
}

/// Each `contact_angle_deg` outside the angles the measured `relation` was validated for, or
/// (particle walls) below the angle whose validation needed wall friction, on a solid without
/// it.
fn warn_contact_angles(scene: &Scene, relation: WettingRelation, warnings: &mut Vec<Warning>) {
    let smooth = relation == WettingRelation::MeasuredSmooth;
    let (low, high) = if smooth { contact_angle::VALIDATED_SMOOTH_DEG } else { contact_angle::VALIDATED_DEG };
    let frictionless =
        |name: &str| scene.phases.iter().any(|p| p.name == name && p.kind == PhaseKind::Solid && p.viscosity == 0.0);
    for (k, e) in scene.interactions.iter().enumerate() {
        let Some(theta) = e.contact_angle_deg else { continue };
        let pair = e.phases.join("–");
        if !(low..=high).contains(&theta) {
            warnings.push(Warning(format!(
                "interaction[{k}] ({pair}): contact_angle_deg = {theta} is outside {low}°–{high}°, where \
                 asked angles were measured to come out within ±5° (docs/validation.md)"
            )));
        }
        if !smooth && theta < contact_angle::WALL_FRICTION_BELOW_DEG && e.phases.iter().any(|p| frictionless(p)) {
            warnings.push(Warning(format!(
                "interaction[{k}] ({pair}): contact_angle_deg = {theta} below {}° was measured on a solid \
                 with wall friction (viscosity = {} m²/s); on this frictionless solid a drop started \
                 flatter than {theta}° can run away along it (docs/validation.md)",
                contact_angle::WALL_FRICTION_BELOW_DEG,
                contact_angle::VALIDATION_WALL_VISCOSITY
            )));
        }
    }
}
