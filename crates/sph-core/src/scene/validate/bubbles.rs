//! `[[bubble]]` and `[[pop]]`: soap bubbles in air, simulated as droplets of gas whose surface
//! particles carry a film (§4.2 of the paper, docs/surface.md), and the pops scheduled for
//! them by name.

use super::phases::Phases;
use super::{Issue, Segment, key};
use crate::scene::{PhaseKind, Scene};
use std::collections::HashMap;

/// The smallest bubble radius in particle spacings: below it a bubble has no interior
/// particles, so nothing separates its film from its gas (§4.2 of the paper, docs/surface.md).
pub const MIN_BUBBLE_RADIUS_DX: f32 = 3.0;

/// Each bubble's film and gas must be fluid phases.
pub(super) fn check_bubble_phases(scene: &Scene, phases: &Phases, issues: &mut Vec<Issue>) {
    for (i, b) in scene.bubbles.iter().enumerate() {
        let at = |k: &str| vec![key("bubble"), Segment::Index(i), key(k)];
        phases.check_ref(at("film_phase"), &b.film_phase, PhaseKind::Fluid, issues);
        phases.check_ref(at("gas_phase"), &b.gas_phase, PhaseKind::Fluid, issues);
    }
}

/// `[[bubble]]` entries: a unique name, a finite centre, a radius with an interior, exactly
/// one positive film measure, distinct film and gas phases, a jitter below half a spacing and
/// a finite velocity. Returns each name's first index, for the pops.
pub(super) fn check_bubbles(scene: &Scene, issues: &mut Vec<Issue>) -> HashMap<String, usize> {
    let dx = scene.simulation.particle_spacing;
    let mut names: HashMap<String, usize> = HashMap::new();
    for (i, b) in scene.bubbles.iter().enumerate() {
        let at = |k: &str| vec![key("bubble"), Segment::Index(i), key(k)];
        let mut bad = |k: &str, message: String| issues.push(Issue { path: at(k), message });
        let name = b.name_at(i);
        if name.is_empty() {
            bad("name", "must not be empty".into());
        } else if let Some(first) = names.insert(name.clone(), i) {
            bad("name", format!("bubble \"{name}\" is already bubble[{first}]; names must be unique"));
        }
        if b.centre.iter().any(|c| !c.is_finite()) {
            bad("centre", "must be three finite numbers in m".into());
        }
        if !(b.radius.is_finite() && b.radius >= MIN_BUBBLE_RADIUS_DX * dx) {
            bad(
                "radius",
                format!(
                    "must be at least {MIN_BUBBLE_RADIUS_DX} particle spacings ({:.4} m) so the bubble has an interior, got {}",
                    MIN_BUBBLE_RADIUS_DX * dx,
                    b.radius
                ),
            );
        }
        match (b.film_volume, b.film_thickness) {
            (Some(_), Some(_)) | (None, None) => {
                bad("film_volume", "give exactly one of `film_volume` (m³) and `film_thickness` (m)".into())
            }
            (Some(v), None) if !(v.is_finite() && v > 0.0) => {
                bad("film_volume", format!("must be a positive volume in m³, got {v}"))
            }
            (None, Some(t)) if !(t.is_finite() && t > 0.0) => {
                bad("film_thickness", format!("must be a positive thickness in m, got {t}"))
            }
            _ => {}
        }
        if b.film_phase == b.gas_phase {
            bad("film_phase", format!("must differ from gas_phase (both are \"{}\")", b.gas_phase));
        }
        if !(b.jitter.is_finite() && (0.0..0.5).contains(&b.jitter)) {
            bad("jitter", format!("must be a fraction of Δx within [0, 0.5), got {}", b.jitter));
        }
        if b.velocity.iter().any(|v| !v.is_finite()) {
            bad("velocity", "must be three finite numbers in m/s".into());
        }
    }
    names
}

/// `[[pop]]` entries: a bubble of `names` (from [`check_bubbles`]) and a time within the run.
pub(super) fn check_pops(scene: &Scene, names: &HashMap<String, usize>, issues: &mut Vec<Issue>) {
    for (i, p) in scene.pops.iter().enumerate() {
        let at = |k: &str| vec![key("pop"), Segment::Index(i), key(k)];
        if !names.contains_key(&p.bubble) {
            let known: Vec<&String> = names.keys().collect();
            let message = if known.is_empty() {
                format!("bubble \"{}\" does not exist: the scene has no [[bubble]]", p.bubble)
            } else {
                let mut known = known;
                known.sort();
                format!("bubble \"{}\" does not exist; the scene's bubbles are {known:?}", p.bubble)
            };
            issues.push(Issue { path: at("bubble"), message });
        }
        if !(p.time.is_finite() && p.time >= 0.0 && p.time <= scene.simulation.duration) {
            issues.push(Issue {
                path: at("time"),
                message: format!(
                    "must be a time within [0, duration = {} s], got {}",
                    scene.simulation.duration, p.time
                ),
            });
        }
    }
}
