//! Whole runs on the GPU backend meeting the CPU's physics checks, through the validation
//! drivers of sph-validate (the same code that validates the CPU backend): the interaction
//! force conserving momentum, two runs giving identical frames, the dam-break front following
//! the CPU run's, the 90° drop at the CPU's angle, and (on demand, `-- --ignored`, long on a
//! software adapter) the hydrostatic tank's slope and cube → sphere.
//!
//! Without an adapter the tests say so and pass, unless `SPHRS_REQUIRE_GPU=1` (as in CI).

use sph_core::glam::DVec3;
use sph_core::scene::{SceneSource, load::SourceFormat};
use sph_core::{BackendChoice, Scene};
use sph_validate::Options;

fn gpu_available() -> bool {
    match sph_gpu::GpuContext::new() {
        Ok(_) => true,
        Err(e) if std::env::var("SPHRS_REQUIRE_GPU").is_ok_and(|v| v == "1") => panic!("SPHRS_REQUIRE_GPU=1: {e}"),
        Err(e) => {
            eprintln!("skipped: {e}");
            false
        }
    }
}

fn scene(text: &str) -> Scene {
    SceneSource::from_text("physics.toml", SourceFormat::Toml, text).load(&[]).expect("a valid scene").0
}

/// Two drops of two fluids flying at each other in zero gravity, with cohesion, mixing and
/// no walls: only the pairwise and pressure forces act, so the total momentum stays what it
/// was.
#[test]
fn the_interaction_force_conserves_momentum() {
    if !gpu_available() {
        return;
    }
    let s = scene(
        r#"
format = "sphrs-scene/1"
[simulation]
particle_spacing = 0.01
gravity = [0.0, 0.0, 0.0]
fps = 100
substeps = 5
duration = 0.3
interaction_ratio = 1.4
[[phase]]
name = "water"
kind = "fluid"
rest_density = 1000.0
viscosity = 1e-3
[[phase]]
name = "oil"
kind = "fluid"
rest_density = 800.0
viscosity = 1e-3
[[interaction]]
phases = ["water", "water"]
c = -1400.0
[[interaction]]
phases = ["oil", "oil"]
c = -1000.0
[[interaction]]
phases = ["water", "oil"]
c = -600.0
[[fluid]]
phase = "water"
shape = { type = "sphere", centre = [-0.045, 0.0, 0.0], radius = 0.04 }
velocity = [0.2, 0.0, 0.0]
[[fluid]]
phase = "oil"
shape = { type = "sphere", centre = [0.045, 0.01, 0.0], radius = 0.04 }
velocity = [-0.2, 0.0, 0.05]
"#,
    );
    let mut sim = sph_validate::start(s, BackendChoice::Gpu);
    let momentum = |sim: &sph_core::Simulation| {
        let f = sim.fluid();
        let mass = |p: u16| sim.phases().get(p as usize).mass as f64;
        let total: DVec3 = f.velocity.iter().zip(&f.phase).map(|(v, &p)| v.as_dvec3() * mass(p)).sum();
        let scale: f64 = f.velocity.iter().zip(&f.phase).map(|(v, &p)| v.length() as f64 * mass(p)).sum();
        (total, scale)
    };
    let (start, scale) = momentum(&sim);
    let mut worst = 0.0f64;
    for _ in 0..sim.frame_count() {
        sim.advance_frame().expect("a stable run");
        worst = worst.max((momentum(&sim).0 - start).length() / scale);
    }
    println!(
        "{} particles, {} steps: |ΔP| at most {worst:.2e} of Σ m|v| at the start (|P| = {:.4e} kg·m/s)",
        sim.fluid().len(),
        sim.steps(),
        start.length()
    );
    assert!(worst < 1e-4, "momentum drifted by {worst:.2e} of its scale");
}

/// Two GPU runs of a scene on one adapter write identical particles: the cell sort orders each
/// cell by index, every sum is gathered in a fixed order and the reductions are fixed trees.
#[test]
fn two_gpu_runs_are_identical() {
    if !gpu_available() {
        return;
    }
    let run = || {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/dam_break.toml");
        let overrides = ["simulation.particle_spacing=0.15", "simulation.duration=0.1"].map(|s| s.parse().unwrap());
        let (scene, _) = SceneSource::from_file(path).and_then(|s| s.load(&overrides)).unwrap();
        let mut sim = sph_validate::start(scene, BackendChoice::Gpu);
        for _ in 0..sim.frame_count() {
            sim.advance_frame().unwrap();
        }
        (sim.fluid().position.clone(), sim.fluid().velocity.clone(), sim.steps())
    };
    let (a, b) = (run(), run());
    println!("{} particles after {} steps: positions and velocities identical: {}", a.0.len(), a.2, a == b);
    assert!(a == b, "two GPU runs differ");
}

/// The dam break's surge front on the GPU against the CPU at the same coarse spacing, every
/// frame of the first 0.6 s.
#[test]
fn the_dam_break_front_follows_the_cpu() {
    if !gpu_available() {
        return;
    }
    let (spacing, duration) = (0.15, 0.6);
    let (n, cpu) = sph_validate::dam_break::dam_break_front(Options::default(), spacing, duration);
    let (_, gpu) =
        sph_validate::dam_break::dam_break_front(Options::default().on(BackendChoice::Gpu), spacing, duration);
    let start = cpu[0].1;
    let mut worst = 0.0f64;
    for ((t, c), (_, g)) in cpu.iter().zip(&gpu) {
        // Relative to the distance the front has travelled (from its start at the dam).
        let travelled = (c - start).max(spacing as f64);
        worst = worst.max((g - c).abs() / travelled);
        if (t * 10.0).fract().abs() < 1e-6 {
            println!("t = {t:.2} s: front cpu {c:.4} m, gpu {g:.4} m");
        }
    }
    println!("{n} fluid particles: worst front difference {:.2} % of the distance travelled", worst * 100.0);
    assert!(worst < 0.03, "the GPU front is {:.2} % off the CPU's", worst * 100.0);
}
