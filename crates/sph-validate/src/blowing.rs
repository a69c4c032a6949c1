//! Blowing bubbles (Fig. 9 of the paper; docs/validation.md, "Blowing bubbles"): whether a
//! stream of air blown through a nozzle inflates bubbles that neck and pinch off, how many and
//! how large.
//!
//! Every frame the fluid (air and its soap film) is cut into connected pieces (links under
//! 2Δx). The piece that reaches back into the nozzle (a particle behind its mouth) is the
//! *attached* stream; any other piece of at least [`MIN_BUBBLE`] particles is a *bubble*,
//! counted once, when first seen, with its particle count and the radius of a sphere of its
//! volume NΔx³. Of the attached stream the report keeps, per frame, its *head radius* (its
//! widest distance from the nozzle's axis beyond the mouth) and its *neck radius* (the narrowest
//! of its Δx-thick slices between the mouth and the head's widest slice): a bubble inflating on
//! the nozzle has a head wider than the nozzle, and one about to pinch off a neck far narrower.

use crate::Options;
use crate::analysis::{Departures, component_labels};
use sph_core::glam::Vec3;
use sph_core::scene::Shape;
use std::collections::BTreeMap;
use std::fmt::Write;

/// The fewest particles a detached piece needs to count as a bubble (smaller ones are spray).
pub const MIN_BUBBLE: usize = 20;

/// A bubble that pinched off.
#[derive(Clone, Debug, PartialEq)]
pub struct Pinch {
    /// When it was first seen detached (s).
    pub time: f64,
    /// Its particles.
    pub particles: usize,
    /// The radius of a sphere of its volume (m).
    pub radius: f64,
}

/// The attached stream at one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Stream {
    /// Time (s).
    pub time: f64,
    /// Its widest distance from the nozzle's axis beyond the mouth (m).
    pub head_radius: f64,
    /// Its narrowest slice between the mouth and the widest one (m).
    pub neck_radius: f64,
    /// How far beyond the mouth it reaches (m).
    pub length: f64,
}

/// The run.
#[derive(Clone, Debug, PartialEq)]
pub struct BlowingReport {
    /// The bubbles, in the order they pinched off.
    pub bubbles: Vec<Pinch>,
    /// Pieces too small to be bubbles.
    pub spray: usize,
    /// The attached stream, every frame.
    pub stream: Vec<Stream>,
    /// The nozzle's inner radius (m).
    pub nozzle_radius: f64,
}

impl BlowingReport {
    /// The Markdown summary and the stream's table (every `every`-th frame).
    pub fn table(&self, every: usize) -> String {
        let mut s = format!(
            "nozzle radius {:.3} m\n\n| pinch-off | t (s) | particles | radius |\n|---|---|---|---|\n",
            self.nozzle_radius
        );
        for (k, b) in self.bubbles.iter().enumerate() {
            let _ = writeln!(s, "| {} | {:.2} | {} | {:.3} m |", k + 1, b.time, b.particles, b.radius);
        }
        let _ = writeln!(
            s,
            "\n{} bubbles, {} smaller pieces\n\n| t (s) | stream length | head radius | neck radius |\n|---|---|---|---|",
            self.bubbles.len(),
            self.spray
        );
        for f in self.stream.iter().step_by(every.max(1)) {
            let _ =
                writeln!(s, "| {:.2} | {:.3} m | {:.3} m | {:.3} m |", f.time, f.length, f.head_radius, f.neck_radius);
        }
        s
    }
}

/// The attached stream's figures: `points` beyond the mouth at x = `mouth`, the axis along x
/// through (y, z) = 0.
fn stream_shape(points: &[Vec3], mouth: f64, dx: f64, time: f64) -> Stream {
    let mut slices: BTreeMap<i64, f64> = BTreeMap::new();
    for p in points.iter().filter(|p| p.x as f64 > mouth) {
        let r = (p.y as f64).hypot(p.z as f64);
        let slice = slices.entry(((p.x as f64 - mouth) / dx).floor() as i64).or_insert(0.0);
        *slice = slice.max(r);
    }
    let widest = slices.iter().max_by(|a, b| a.1.total_cmp(b.1)).map(|(k, r)| (*k, *r));
    let (head_slice, head_radius) = widest.unwrap_or((0, 0.0));
    let neck_radius = slices.range(..head_slice).map(|(_, r)| *r).fold(head_radius, f64::min);
    let length = slices.keys().next_back().map_or(0.0, |k| (*k + 1) as f64 * dx);
    Stream { time, head_radius, neck_radius, length }
}

/// Runs the blowing-bubbles scene at `path` (`shipped_scene("blowing_bubbles")`, or a variant
/// of it) with `overrides`
/// and follows its bubbles.
pub fn blowing_bubbles(options: Options, path: &str, overrides: &[&str]) -> BlowingReport {
    let scene = crate::load_scene(path, overrides);
    let (mouth, nozzle_radius) = match &scene.solids[0].shape {
        Shape::Cylinder { base, axis, radius, .. } => ((base[0] + axis[0]) as f64, *radius as f64),
        other => panic!("the nozzle is a cylinder along x, not {other:?}"),
    };
    let dx = scene.simulation.particle_spacing as f64;
    let mut sim = crate::start(scene, options.backend);
    let mut departures = Departures::default();
    let mut report = BlowingReport { bubbles: Vec::new(), spray: 0, stream: Vec::new(), nozzle_radius };
    for _ in 0..sim.frame_count() {
        sim.advance_frame().unwrap_or_else(|e| panic!("blowing bubbles: {e}"));
        let fluid = sim.fluid();
        let labels = component_labels(&fluid.position, 2.0 * dx);
        let mut attached = vec![false; fluid.len()];
        for (p, &l) in fluid.position.iter().zip(&labels) {
            attached[l as usize] |= (p.x as f64) < mouth;
        }
        let stream: Vec<Vec3> =
            fluid.position.iter().zip(&labels).filter(|(_, l)| attached[**l as usize]).map(|(p, _)| *p).collect();
        report.stream.push(stream_shape(&stream, mouth, dx, sim.time()));
        for n in departures.new_pieces(&fluid.id, &labels, |l| !attached[l as usize]) {
            if n >= MIN_BUBBLE {
                let radius = (n as f64 * dx.powi(3) * 3.0 / (4.0 * std::f64::consts::PI)).cbrt();
                report.bubbles.push(Pinch { time: sim.time(), particles: n, radius });
            } else {
                report.spray += 1;
            }
        }
    }
    report
}
