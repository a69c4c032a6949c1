//! Cherry sauce on a ball (Fig. 13 of the paper; docs/validation.md, "Cherry sauce on a
//! ball"): whether the sauce coats the ball as one film and drips from its underside, or dots it
//! and sprays.
//!
//! - **Coverage**: the ball's outermost boundary layer stands for its surface. A point of it is
//!   *wet* in a frame when a sauce particle lies within 1.5Δx, *wetted* once it has been wet in
//!   any frame so far. The coverage is the share of the wetted points wet now: a film that runs
//!   round the ball keeps what it wetted covered, sauce in drops leaves dry ball behind it.
//! - **Isolated**: sauce particles with no other sauce within 2Δx.
//! - **Drips**: pieces of sauce (links under 2Δx) wholly below the ball's lowest point, counted
//!   once when first seen, with their particle counts; and the share of the sauce below the ball
//!   that is isolated (a spray is all isolated particles, a drip none).

use crate::Options;
use crate::analysis::{Departures, component_labels, isolated_count, near};
use sph_core::Simulation;
use sph_core::glam::Vec3;
use std::fmt::Write;

/// The sauce at one time.
#[derive(Clone, Debug, PartialEq)]
pub struct SauceFigures {
    /// Simulated time (s).
    pub time: f64,
    /// Sauce particles in the scene.
    pub sauce: usize,
    /// Share of the ball's wetted surface wet now.
    pub coverage: f64,
    /// The wetted surface, as a share of the ball's.
    pub wetted: f64,
    /// Share of the sauce isolated.
    pub isolated: f64,
    /// Sauce particles below the ball.
    pub below: usize,
    /// Share of those isolated.
    pub isolated_below: f64,
    /// Particle counts of the pieces that have dripped off the ball so far, in order.
    pub drips: Vec<usize>,
}

/// The Markdown table of docs/validation.md.
pub fn table(figures: &[SauceFigures]) -> String {
    let mut s = String::from(
        "| t (s) | sauce | wetted (of the ball) | covered (of the wetted) | isolated | below the ball | isolated below | drips so far (pieces: particles in them) |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for f in figures {
        let drips = if f.drips.is_empty() {
            "none".to_string()
        } else {
            let mut sizes = f.drips.clone();
            sizes.sort_unstable();
            let single = sizes.iter().filter(|&&n| n == 1).count();
            format!(
                "{}: median {}, largest {}, {:.0} % single particles",
                sizes.len(),
                sizes[sizes.len() / 2],
                sizes[sizes.len() - 1],
                100.0 * single as f64 / sizes.len() as f64
            )
        };
        let _ = writeln!(
            s,
            "| {:.1} | {} | {:.1} % | {:.1} % | {:.2} % | {} | {:.1} % | {} |",
            f.time,
            f.sauce,
            100.0 * f.wetted,
            100.0 * f.coverage,
            100.0 * f.isolated,
            f.below,
            100.0 * f.isolated_below,
            drips
        );
    }
    s
}

/// The ball's outermost layer of boundary particles and its lowest point.
fn ball_surface(sim: &Simulation, dx: f64) -> (Vec<Vec3>, f64) {
    let boundary = sim.boundary();
    let centre = crate::analysis::centroid(&boundary.position);
    let reach = boundary.position.iter().map(|p| p.as_dvec3().distance(centre)).fold(0.0, f64::max);
    let outer =
        boundary.position.iter().filter(|p| p.as_dvec3().distance(centre) > reach - 0.6 * dx).copied().collect();
    let bottom = boundary.position.iter().map(|p| p.y as f64).fold(f64::INFINITY, f64::min);
    (outer, bottom)
}

/// Runs scenes/cherry_sauce.toml with `overrides` and measures it at each of `times` (s,
/// ascending).
pub fn cherry_sauce(options: Options, overrides: &[&str], times: &[f64]) -> Vec<SauceFigures> {
    let scene = crate::load_scene(&crate::shipped_scene("cherry_sauce"), overrides);
    let mut sim = crate::start(scene, options.backend);
    let dx = sim.model().resolution.dx as f64;
    let (surface, bottom) = ball_surface(&sim, dx);
    let mut wetted = vec![false; surface.len()];
    let mut dripped = Departures::default();
    let mut drips = Vec::new();
    let mut figures = Vec::new();
    for &t in times {
        loop {
            let fluid = sim.fluid();
            let wet = near(&surface, &fluid.position, 1.5 * dx);
            for (w, now) in wetted.iter_mut().zip(&wet) {
                *w |= *now;
            }
            let labels = component_labels(&fluid.position, 2.0 * dx);
            let mut top = vec![f64::NEG_INFINITY; fluid.len()];
            for (p, &l) in fluid.position.iter().zip(&labels) {
                top[l as usize] = top[l as usize].max(p.y as f64);
            }
            drips.extend(dripped.new_pieces(&fluid.id, &labels, |l| top[l as usize] < bottom - dx));
            if sim.time() >= t - 1e-9 {
                let below: Vec<Vec3> = fluid.position.iter().filter(|p| (p.y as f64) < bottom).copied().collect();
                let share = |part: usize, whole: usize| if whole == 0 { 0.0 } else { part as f64 / whole as f64 };
                let ever = wetted.iter().filter(|w| **w).count();
                figures.push(SauceFigures {
                    time: sim.time(),
                    sauce: fluid.len(),
                    coverage: share(wet.iter().zip(&wetted).filter(|(now, ever)| **now && **ever).count(), ever),
                    wetted: share(ever, surface.len()),
                    isolated: share(isolated_count(&fluid.position, 2.0 * dx), fluid.len()),
                    below: below.len(),
                    isolated_below: share(isolated_count(&below, 2.0 * dx), below.len()),
                    drips: drips.clone(),
                });
                break;
            }
            sim.advance_frame().unwrap_or_else(|e| panic!("cherry sauce: {e}"));
        }
    }
    figures
}
