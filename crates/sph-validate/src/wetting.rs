//! The wetting strips (Fig. 11 of the paper; docs/validation.md, "Wetting strips"): each
//! drop's contact angle measured in scenes/wetting.toml itself, against the angle its strip
//! asks for.
//!
//! A strip is a `plane` solid; its drop is the fluid nearest its centre (across the plate).
//! Each frame of the last `settled` share of the run, the drop's angle is measured with
//! [`analysis::contact_angle`]: the cap (2·atan(height/base radius)) and the sphere fitted to
//! its outer layer of particles above the contact zone (1.4·h up); the figure is the mean of
//! both over those frames. A drop that sheds particles (more than 1 % outside its main body at
//! the end) or leaves the plate (a fit without a first layer is NaN) has no angle.

use crate::Options;
use crate::analysis;
use sph_core::geometry::Shape;
use sph_core::glam::Vec3;
use std::fmt::Write;

/// One strip's drop, settled.
#[derive(Clone, Debug, PartialEq)]
pub struct StripAngle {
    /// The strip's phase.
    pub strip: String,
    /// Its `contact_angle_deg`.
    pub asked: f64,
    /// Mean over the settled frames of the cap and sphere-fit angles (NaN: not measurable).
    pub cap: f64,
    pub sphere: f64,
    /// Fluid particles over the strip at the end.
    pub particles: usize,
    /// Of those, outside the drop's main body.
    pub outside: usize,
}

impl StripAngle {
    /// The mean of cap and sphere, NaN for a drop that shed more than 1 % of itself.
    pub fn measured(&self) -> f64 {
        if 100 * self.outside > self.particles { f64::NAN } else { 0.5 * (self.cap + self.sphere) }
    }
}

/// A strip of the scene: its phase, asked angle and centre.
struct Strip {
    phase: String,
    asked: f64,
    centre: Vec3,
}

/// The strips of `scene`: each `plane` solid whose phase has a `contact_angle_deg` with the
/// fluid `fluid`.
fn strips(scene: &sph_core::scene::Scene, fluid: &str) -> Vec<Strip> {
    scene
        .solids
        .iter()
        .filter_map(|solid| {
            let Shape::Plane { point, .. } = solid.shape else { return None };
            let asked = scene.interactions.iter().find(|i| i.names(fluid, &solid.phase))?.contact_angle_deg?;
            Some(Strip { phase: solid.phase.clone(), asked: asked as f64, centre: Vec3::from(point) })
        })
        .collect()
}

/// `positions` split into one drop per strip: each particle goes to the strip whose centre is
/// nearest across the plate.
fn drops(positions: &[Vec3], strips: &[Strip]) -> Vec<Vec<Vec3>> {
    let across = |p: Vec3, strip: &Strip| (p - strip.centre).with_y(0.0).length_squared();
    let mut drops = vec![Vec::new(); strips.len()];
    for &p in positions {
        let nearest = (0..strips.len()).min_by(|&a, &b| across(p, &strips[a]).total_cmp(&across(p, &strips[b])));
        if let Some(k) = nearest {
            drops[k].push(p);
        }
    }
    drops
}

/// Runs scenes/wetting.toml with `overrides` and measures each strip's drop over the last
/// `settled` share of the run (0 < settled ≤ 1).
pub fn strip_angles(options: Options, overrides: &[&str], settled: f64) -> Vec<StripAngle> {
    let scene = crate::load_scene(&crate::shipped_scene("wetting"), overrides);
    let fluid =
        scene.phases.iter().find(|p| p.kind == sph_core::scene::PhaseKind::Fluid).expect("a fluid").name.clone();
    let strips = strips(&scene, &fluid);
    let mut sim = crate::start(scene, options.backend);
    let dx = sim.model().resolution.dx as f64;
    // The contact zone the sphere fit leaves out: the interaction radius k·h.
    let kh = (sim.scene().simulation.interaction_ratio * sim.support_radius()) as f64;
    let frames = sim.frame_count();
    let first_sampled = ((1.0 - settled) * frames as f64).round() as u64;
    let mut sums = vec![(0.0, 0.0); strips.len()];
    let mut samples = 0u32;
    while sim.frame() < frames {
        sim.advance_frame().unwrap_or_else(|e| panic!("wetting: {e}"));
        if sim.frame() <= first_sampled {
            continue;
        }
        samples += 1;
        for ((strip, sum), drop) in strips.iter().zip(&mut sums).zip(drops(&sim.fluid().position, &strips)) {
            let m = analysis::contact_angle(&drop, strip.centre.y as f64, dx, kh);
            sum.0 += m.cap_deg;
            sum.1 += m.sphere_deg;
        }
    }
    strips
        .iter()
        .zip(&sums)
        .zip(drops(&sim.fluid().position, &strips))
        .map(|((strip, &(cap, sphere)), drop)| StripAngle {
            strip: strip.phase.clone(),
            asked: strip.asked,
            cap: cap / samples as f64,
            sphere: sphere / samples as f64,
            particles: drop.len(),
            outside: analysis::outside_main_body(&drop, 2.0 * dx),
        })
        .collect()
}

/// The Markdown table of docs/validation.md.
pub fn table(angles: &[StripAngle]) -> String {
    let mut s = String::from(
        "| strip | asked | cap | sphere fit | measured (mean) | error | particles outside the drop |\n|---|---|---|---|---|---|---|\n",
    );
    for a in angles {
        let _ = writeln!(
            s,
            "| {} | {:.0}° | {:.1}° | {:.1}° | {:.1}° | {:+.1}° | {} of {} |",
            a.strip,
            a.asked,
            a.cap,
            a.sphere,
            a.measured(),
            a.measured() - a.asked,
            a.outside,
            a.particles
        );
    }
    s
}
