//! Per-frame cost of every paper scene at its reduced size (the size its example runs at by
//! default) on the CPU, in the paper's units, beside Table 1's GTX 980 figures:
//! `cargo bench --bench scenes [-- NAME...]`.
//!
//! Each scene is first advanced to the time where its action is (the egg after its crack
//! opens, the tap once it drips), then a fixed number of frames is timed. The table gives
//! particles (fluid + boundary, as the paper counts them), steps per frame, PCISPH iterations
//! per step, ms per frame and ns per particle-step. Frame times are wall-clock and noisy on a
//! shared machine: compare ratios from one run. docs/performance.md has a recorded run.

use sph_core::Simulation;
use sph_core::scene::Override;
use std::time::Instant;

struct Case {
    scene: &'static str,
    /// The reduced size (the example's default overrides).
    overrides: &'static [&'static str],
    /// Simulated time skipped before timing (s).
    skip: f64,
    /// Frames timed.
    frames: u32,
    /// Table 1: particles, steps/frame, ms/frame.
    paper: (&'static str, u32, f64),
}

const CASES: &[Case] = &[
    Case {
        scene: "egg",
        overrides: &["simulation.particle_spacing=0.0025"],
        skip: 0.5,
        frames: 5,
        paper: ("180k", 3, 30.0),
    },
    Case {
        scene: "water_crown",
        overrides: &["simulation.particle_spacing=0.009"],
        skip: 0.05,
        frames: 5,
        paper: ("232k", 2, 52.0),
    },
    Case {
        scene: "cherry_sauce",
        overrides: &["simulation.particle_spacing=0.008"],
        skip: 2.0,
        frames: 20,
        paper: ("10k–40k", 1, 14.6),
    },
    Case { scene: "wetting", overrides: &[], skip: 0.05, frames: 5, paper: ("9k", 2, 12.5) },
    Case { scene: "dripping_tap", overrides: &[], skip: 3.0, frames: 20, paper: ("0k–7k", 2, 16.5) },
    Case { scene: "blowing_bubbles", overrides: &[], skip: 0.5, frames: 10, paper: ("0k–7k", 2, 25.6) },
    Case { scene: "popping_bubbles", overrides: &[], skip: 0.5, frames: 10, paper: ("41k", 2, 40.5) },
];

fn main() {
    // `cargo bench` passes `--bench`; anything else names scenes to run.
    let only: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    println!(
        "{:<16} {:>16} {:>10} {:>9} {:>10} {:>12} {:>14}   Table 1 (GTX 980): particles, steps/frame, ms/frame",
        "scene", "particles", "steps/fr", "it/step", "ms/frame", "ns/part-step", "threads"
    );
    for case in CASES.iter().filter(|c| only.is_empty() || only.iter().any(|o| o == c.scene)) {
        let path = format!("{}/scenes/{}.toml", env!("CARGO_MANIFEST_DIR"), case.scene);
        let overrides: Vec<Override> = case.overrides.iter().map(|s| s.parse().expect("override")).collect();
        let mut sim = Simulation::from_file(&path, &overrides).unwrap_or_else(|e| panic!("{e}"));
        while sim.time() < case.skip {
            sim.advance_frame().unwrap_or_else(|e| panic!("{}: {e}", case.scene));
        }
        let (mut steps, mut iterations, mut particle_steps) = (0u64, 0f64, 0f64);
        let mut counts = (usize::MAX, 0usize);
        let start = Instant::now();
        for _ in 0..case.frames {
            let f = sim.advance_frame().unwrap_or_else(|e| panic!("{}: {e}", case.scene));
            steps += f.steps as u64;
            iterations += f.avg_iterations * f.steps as f64;
            particle_steps += (f.particles as u64 * f.steps as u64) as f64;
            counts = (counts.0.min(f.particles), counts.1.max(f.particles));
        }
        let seconds = start.elapsed().as_secs_f64();
        let particles =
            if counts.0 == counts.1 { format!("{}", counts.0) } else { format!("{}–{}", counts.0, counts.1) };
        println!(
            "{:<16} {:>16} {:>10.1} {:>9.2} {:>10.1} {:>12.0} {:>14}   {}, {}, {:.1}",
            case.scene,
            particles,
            steps as f64 / case.frames as f64,
            iterations / steps as f64,
            seconds * 1e3 / case.frames as f64,
            seconds * 1e9 / particle_steps,
            rayon::current_num_threads(),
            case.paper.0,
            case.paper.1,
            case.paper.2
        );
    }
}
