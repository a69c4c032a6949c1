//! The water crown (Fig. 12 of the paper; docs/validation.md, "Water crown"): the splash wall
//! a drop raises from a shallow pool, its height, and its radius against time beside Yarin &
//! Weiss's kinematic-discontinuity law.
//!
//! Every frame, the fluid more than Δx above the pool's resting surface y = H and outside the
//! drop's quarter radius is the splash. Its *sheet* particles are those with at least
//! [`SHEET_NEIGHBOURS`] others within 1.5Δx (a particle inside a sheet has 6–8, one in a chain
//! 2); the largest connected piece of sheet (links under 1.5Δx) is the *crown*, and the crown
//! is a *wall* when it stands in at least 33 of 36 sectors about the impact axis. Its *height* is the median over those sectors of its highest particle, less H; its
//! *base radius* the median distance from the axis of its particles less than 3Δx above the
//! pool. The rest of the splash is *droplets* (pieces of 2 or more particles) and *spray*
//! (single particles).
//!
//! Yarin & Weiss (J. Fluid Mech. 283, 1995, 141–173) give the base radius of a crown on a film
//! of depth H as r/D = (2/(3H/D))^¼·√(τ − τ0), τ = tV/D, for a drop of diameter D at speed V;
//! Cossali et al. (Exp. Fluids 36, 2004, 888–900) measured the √τ growth on films of
//! H/D = 0.1–1. τ0 is the contact: the drop's lowest point reaching the surface.

use crate::Options;
use crate::analysis::{component_labels, in_largest_component, neighbour_counts};
use sph_core::glam::Vec3;
use sph_core::scene::Shape;
use std::collections::HashMap;
use std::fmt::Write;

/// Sectors about the impact axis.
const SECTORS: usize = 36;

/// Neighbours within 1.5Δx that make a splash particle part of a sheet.
pub const SHEET_NEIGHBOURS: usize = 4;

/// The splash at one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct CrownFrame {
    /// Time since the drop touched the pool (s).
    pub since_contact: f64,
    /// Sectors of [`SECTORS`] the crown stands in.
    pub sectors: usize,
    /// The crown's height above the pool (m).
    pub height: f64,
    /// Its base radius (m; NaN without particles near its base).
    pub base_radius: f64,
    /// Particles in the crown.
    pub crown: usize,
    /// Pieces of 2 or more particles off the crown.
    pub droplets: usize,
    /// Single particles off the crown.
    pub spray: usize,
}

/// The run: one row per frame and the scene's figures.
#[derive(Clone, Debug, PartialEq)]
pub struct CrownReport {
    /// Per frame, from the contact on.
    pub frames: Vec<CrownFrame>,
    /// Drop diameter D (m).
    pub diameter: f64,
    /// Impact speed V (m/s).
    pub speed: f64,
    /// Pool depth H (m).
    pub depth: f64,
    /// Particle spacing (m).
    pub spacing: f64,
}

impl CrownReport {
    /// Yarin & Weiss's base radius at `since_contact` s.
    pub fn yarin_weiss(&self, since_contact: f64) -> f64 {
        let tau = since_contact * self.speed / self.diameter;
        self.diameter * (2.0 / (3.0 * self.depth / self.diameter)).powf(0.25) * tau.max(0.0).sqrt()
    }

    /// Whether the crown is a wall in `frame`: standing in at least 33 of the 36 sectors.
    pub fn is_wall(frame: &CrownFrame) -> bool {
        frame.sectors >= SECTORS * 11 / 12
    }

    /// The exponent n and prefactor C of r/D = C·(τ − τ0)^n fitted (least squares in logs) to
    /// the base radius of the frames from `from` s after the contact on (before it the drop
    /// itself is the splash).
    pub fn radius_law(&self, from: f64) -> (f64, f64) {
        let rows: Vec<&CrownFrame> =
            self.frames.iter().filter(|f| f.since_contact >= from && f.base_radius.is_finite()).collect();
        let tau: Vec<f64> = rows.iter().map(|f| (f.since_contact * self.speed / self.diameter).ln()).collect();
        let r: Vec<f64> = rows.iter().map(|f| (f.base_radius / self.diameter).ln()).collect();
        let fit = crate::analysis::linear_fit(&tau, &r);
        (fit.slope, fit.intercept.exp())
    }

    /// The Markdown table of docs/validation.md.
    pub fn table(&self) -> String {
        let mut s = format!(
            "D = {:.3} m, V = {:.2} m/s, H = {:.3} m (H/D = {:.2}), Δx = {:.4} m\n\n\
             | t − t0 (s) | crown sectors (of 36) | crown height | height / D | base radius | Yarin–Weiss | ratio | droplets | spray |\n\
             |---|---|---|---|---|---|---|---|---|\n",
            self.diameter,
            self.speed,
            self.depth,
            self.depth / self.diameter,
            self.spacing
        );
        for f in &self.frames {
            let predicted = self.yarin_weiss(f.since_contact);
            if f.since_contact < RADIUS_FROM {
                let _ =
                    writeln!(s, "| {:.3} | the drop itself, still above the surface | | | | | | | |", f.since_contact);
                continue;
            }
            let _ = writeln!(
                s,
                "| {:.3} | {} | {:.3} m | {:.2} | {:.3} m | {:.3} m | {:.2} | {} | {} |",
                f.since_contact,
                f.sectors,
                f.height,
                f.height / self.diameter,
                f.base_radius,
                predicted,
                f.base_radius / predicted,
                f.droplets,
                f.spray
            );
        }
        let (n, c) = self.radius_law(RADIUS_FROM);
        let _ = writeln!(
            s,
            "\nBase radius fitted from t − t0 = {RADIUS_FROM} s: r/D = {c:.3}·τ^{n:.3}; Yarin–Weiss: {:.3}·τ^0.5.",
            (2.0 / (3.0 * self.depth / self.diameter)).powf(0.25)
        );
        s
    }
}

/// From this long after the contact the splash is the crown, not the drop going in (s).
pub const RADIUS_FROM: f64 = 0.02;

fn median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// The splash of `fluid` over a pool of surface `pool` about the vertical axis through `axis`.
fn measure(fluid: &[Vec3], pool: f64, axis: Vec3, drop_radius: f64, dx: f64, since_contact: f64) -> CrownFrame {
    let radial = |p: &Vec3| ((p.x - axis.x).hypot(p.z - axis.z)) as f64;
    let splash: Vec<Vec3> =
        fluid.iter().filter(|p| p.y as f64 > pool + dx && radial(p) > 0.25 * drop_radius).copied().collect();
    let counts = neighbour_counts(&splash, 1.5 * dx);
    let sheet_of: Vec<usize> = (0..splash.len()).filter(|&k| counts[k] >= SHEET_NEIGHBOURS).collect();
    let sheet: Vec<Vec3> = sheet_of.iter().map(|&k| splash[k]).collect();
    let mut in_crown = vec![false; splash.len()];
    let mut tops = [f64::NEG_INFINITY; SECTORS];
    let mut base = Vec::new();
    for (&k, main) in sheet_of.iter().zip(in_largest_component(&sheet, 1.5 * dx)) {
        if !main {
            continue;
        }
        in_crown[k] = true;
        let p = splash[k];
        let angle = ((p.z - axis.z) as f64).atan2((p.x - axis.x) as f64);
        let sector = (((angle / std::f64::consts::TAU + 0.5) * SECTORS as f64) as usize).min(SECTORS - 1);
        tops[sector] = tops[sector].max(p.y as f64 - pool);
        if (p.y as f64) < pool + 3.0 * dx {
            base.push(radial(&p));
        }
    }
    let mut standing: Vec<f64> = tops.iter().copied().filter(|t| t.is_finite()).collect();
    // What is not crown, in pieces (links under 2Δx).
    let rest: Vec<Vec3> = splash.iter().zip(&in_crown).filter(|(_, c)| !**c).map(|(p, _)| *p).collect();
    let mut sizes: HashMap<u32, usize> = HashMap::new();
    for l in component_labels(&rest, 2.0 * dx) {
        *sizes.entry(l).or_default() += 1;
    }
    CrownFrame {
        since_contact,
        sectors: standing.len(),
        height: median(&mut standing),
        base_radius: median(&mut base),
        crown: in_crown.iter().filter(|c| **c).count(),
        droplets: sizes.values().filter(|&&n| n >= 2).count(),
        spray: sizes.values().filter(|&&n| n == 1).count(),
    }
}

/// Runs scenes/water_crown.toml with `overrides` until `since_contact` s after the drop
/// touches the pool, measuring every frame.
pub fn water_crown(options: Options, overrides: &[&str], since_contact: f64) -> CrownReport {
    let scene = crate::load_scene(&crate::shipped_scene("water_crown"), overrides);
    let pool = match &scene.fluids[0].shape {
        Shape::Box { max, .. } => max[1] as f64,
        other => panic!("the pool is a box, not {other:?}"),
    };
    let drop = &scene.fluids[1];
    let (centre, radius) = match &drop.shape {
        Shape::Sphere { centre, radius } => (Vec3::from(*centre), *radius as f64),
        other => panic!("the drop is a sphere, not {other:?}"),
    };
    let speed = -drop.velocity[1] as f64;
    let g = -scene.simulation.gravity[1] as f64;
    let dx = scene.simulation.particle_spacing as f64;
    // Free fall from the drop's lowest point to the surface: gap = V t + g t²/2.
    let gap = centre.y as f64 - radius - pool;
    let contact = (-speed + (speed * speed + 2.0 * g * gap).sqrt()) / g;
    let impact_speed = speed + g * contact;
    let mut sim = crate::start(scene, options.backend);
    let mut frames = Vec::new();
    while sim.time() < contact + since_contact - 1e-9 {
        sim.advance_frame().unwrap_or_else(|e| panic!("water crown: {e}"));
        if sim.time() > contact {
            frames.push(measure(&sim.fluid().position, pool, centre, radius, dx, sim.time() - contact));
        }
    }
    CrownReport { frames, diameter: 2.0 * radius, speed: impact_speed, depth: pool, spacing: dx }
}
