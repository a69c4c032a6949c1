//! `[[emitter]]`: circular nozzles that add fluid during the run, optionally as film-forming
//! gas for blowing bubbles.

use super::phases::Phases;
use super::{Issue, Segment, key, positive};
use crate::scene::{EmitterSpec, PhaseKind, Scene, SimulationSettings};

/// Every `[[emitter]]` entry, in file order.
pub(super) fn check_emitters(scene: &Scene, phases: &Phases, issues: &mut Vec<Issue>) {
    for (i, e) in scene.emitters.iter().enumerate() {
        let at = |k: &str| vec![key("emitter"), Segment::Index(i), key(k)];
        phases.check_ref(at("phase"), &e.phase, PhaseKind::Fluid, issues);
        check_film(e, phases, &at, issues);
        check_nozzle(e, &scene.simulation, &at, issues);
    }
}

/// `film_phase` and `film_fraction` come together: a fluid phase and a fraction in (0, 1].
fn check_film(e: &EmitterSpec, phases: &Phases, at: &dyn Fn(&str) -> Vec<Segment>, issues: &mut Vec<Issue>) {
    match (&e.film_phase, e.film_fraction) {
        (Some(film), Some(a)) => {
            phases.check_ref(at("film_phase"), film, PhaseKind::Fluid, issues);
            if !(a.is_finite() && a > 0.0 && a <= 1.0) {
                issues.push(Issue { path: at("film_fraction"), message: format!("must be within (0, 1], got {a}") });
            }
        }
        (None, None) => {}
        (Some(_), None) => issues.push(Issue {
            path: at("film_fraction"),
            message: "a film-forming emitter needs film_fraction, in (0, 1], with its film_phase".into(),
        }),
        (None, Some(_)) => issues.push(Issue {
            path: at("film_phase"),
            message: "film_fraction needs the film_phase (a fluid phase) it is a fraction of".into(),
        }),
    }
}

/// The nozzle and its stream: a finite centre, a direction, a radius that holds a particle, a
/// positive speed, and a start (and end) within the run.
fn check_nozzle(e: &EmitterSpec, sim: &SimulationSettings, at: &dyn Fn(&str) -> Vec<Segment>, issues: &mut Vec<Issue>) {
    let mut bad = |k: &str, message: String| issues.push(Issue { path: at(k), message });
    if e.centre.iter().any(|c| !c.is_finite()) {
        bad("centre", "must be three finite numbers in m".into());
    }
    let d = glam::Vec3::from(e.direction);
    if !(d.is_finite() && d.length() > 1e-6) {
        bad("direction", format!("must be a finite, non-zero vector, got {:?}", e.direction));
    }
    if !(e.radius.is_finite() && e.radius >= 0.5 * sim.particle_spacing) {
        bad(
            "radius",
            format!(
                "must be at least half a particle spacing ({} m) so a layer holds a particle, got {}",
                0.5 * sim.particle_spacing,
                e.radius
            ),
        );
    }
    if !positive(e.speed) {
        bad("speed", format!("must be a positive speed in m/s, got {}", e.speed));
    }
    if !(e.start.is_finite() && e.start >= 0.0 && e.start < sim.duration) {
        bad("start", format!("must be a time within [0, duration = {} s), got {}", sim.duration, e.start));
    }
    if let Some(end) = e.end
        && !(end.is_finite() && end > e.start)
    {
        bad("end", format!("must be after start ({} s), got {end}", e.start));
    }
}
