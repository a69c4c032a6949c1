//! Whole runs on the GPU backend meeting the CPU's physics checks, through the validation
//! drivers of sph-validate (the same code that validates the CPU backend): the interaction
//! force conserving momentum, two runs giving identical frames, the dam-break front following
//! the CPU run's on boundary particles and on smooth walls, water in a curved smooth bowl
//! following the CPU's, the 90° drop at the CPU's angle, a checkpoint resuming on either
//! backend, smooth mesh walls refused (and run on the CPU under `auto`), and (on demand,
//! `-- --ignored`, long on a software adapter) the hydrostatic tank's slope, cube → sphere and
//! a 90° drop on smooth walls.
//!
//! Without an adapter the tests say so and pass, unless `SPHRS_REQUIRE_GPU=1` (as in CI).

use sph_core::BackendChoice;
use sph_core::glam::DVec3;
use sph_core::scene::SceneSource;
use sph_validate::Options;

mod common;
use common::{gpu_available, scene};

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
    dam_break_fronts_agree(&[]);
}

/// The dam break on smooth walls (`simulation.boundary = "smooth"`): the GPU's surge front
/// follows the CPU's as closely as on boundary particles.
#[test]
fn the_dam_break_on_smooth_walls_follows_the_cpu() {
    if !gpu_available() {
        return;
    }
    dam_break_fronts_agree(&["simulation.boundary=smooth"]);
}

/// The dam break at Δx = 0.15 m for 0.6 s with `extra` overrides: the GPU's front within 3 %
/// of the distance the CPU's has travelled, every frame.
fn dam_break_fronts_agree(extra: &[&str]) {
    let (spacing, duration) = (0.15, 0.6);
    let (n, cpu) = sph_validate::dam_break::dam_break_front(Options::default(), spacing, duration, extra);
    let (_, gpu) =
        sph_validate::dam_break::dam_break_front(Options::default().on(BackendChoice::Gpu), spacing, duration, extra);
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
    println!("{extra:?}: {n} fluid particles: worst front difference {:.2} % of the distance travelled", worst * 100.0);
    assert!(worst < 0.03, "the GPU front is {:.2} % off the CPU's", worst * 100.0);
}

/// The hydrostatic tank settled on the GPU (6400 particles, 3 s; about 15 minutes on a
/// two-core software adapter): the pressure slope within 3 % of ρ0·g and the walls carrying
/// the weight, as on the CPU (tests/hydrostatic.rs checks 6 s there).
#[test]
#[ignore]
fn the_hydrostatic_tank_on_the_gpu() {
    if !gpu_available() {
        return;
    }
    let t = sph_validate::hydrostatic::hydrostatic_tank(Options::default().on(BackendChoice::Gpu), "cubic", 3.0, None);
    println!("hydrostatic tank on the GPU after 3 s: {t}");
    assert!(t.fitted > 200);
    assert!((t.slope_ratio - 1.0).abs() < 0.03, "pressure slope {:.4}·ρ0·g", t.slope_ratio);
    assert!(t.worst_mean_error <= t.max_density_error_threshold);
    assert!((t.support - 1.0).abs() < 0.01, "the walls carry {:.4} of the weight", t.support);
}

/// Cube → sphere (the quick table: 12³ particles, 3 s) on the GPU: at k = 1.4 within the
/// table's bound like the CPU's run, and its r_max/r_min within a quarter of the bound's margin
/// of the CPU's (at 3 s the drop still rings in its l = 2 mode, so the ratio depends on the
/// phase, which rounding shifts: measured 1.0836 against the CPU's 1.0635, bound 1.2687). k = 1.0 (the paper's original support,
/// which fails the bound on both backends: clusters form) is printed, not compared — where
/// particles cluster, rounding decides which ones, and the shapes part ways.
#[test]
#[ignore]
fn cube_to_sphere_on_the_gpu_is_as_round_as_on_the_cpu() {
    if !gpu_available() {
        return;
    }
    let cpu = sph_validate::cube::cube_to_sphere(Options::quick());
    let gpu = sph_validate::cube::cube_to_sphere(Options::quick().on(BackendChoice::Gpu));
    for (c, g) in cpu.iter().zip(&gpu) {
        println!("{} k = {}: r_max/r_min cpu {:.4}, gpu {:.4} (bound {:.4})", c.model, c.k, c.ratio, g.ratio, g.bound);
        if g.k == 1.4 {
            assert!(g.ratio <= g.bound && g.clustered < 0.01, "k = {}: gpu {:.4}", g.k, g.ratio);
            let margin = 0.25 * (g.bound - 1.0);
            assert!((g.ratio - c.ratio).abs() < margin, "k = {}: gpu {:.4} vs cpu {:.4}", g.k, g.ratio, c.ratio);
        }
    }
    assert_eq!(cpu.len(), gpu.len());
}

/// A drop asked for 90° on a plate (the quick contact-angle run: a 15Δx hemisphere's volume
/// from a flat and a tall start, 3 s) settles on the GPU at the CPU's angle within 3°.
#[test]
#[ignore]
fn a_90_degree_drop_on_the_gpu_settles_at_the_cpus_angle() {
    if !gpu_available() {
        return;
    }
    let (cpu, _) = sph_validate::contact::contact_angles_of(Options::quick(), Some(90.0));
    let (gpu, _) = sph_validate::contact::contact_angles_of(Options::quick().on(BackendChoice::Gpu), Some(90.0));
    let (c, g) = (&cpu[0], &gpu[0]);
    println!(
        "asked 90°: cpu {:.1}° (hysteresis {:.1}°), gpu {:.1}° (hysteresis {:.1}°)",
        c.measured, c.hysteresis, g.measured, g.hysteresis
    );
    assert!((g.measured - c.measured).abs() <= 3.0, "gpu {:.1}° vs cpu {:.1}°", g.measured, c.measured);
}

/// A drop asked for 90° on a smooth wall, started as a hemisphere and left alone (the
/// smooth walls' table of docs/validation.md: 11Δx, ν = 2e-4, 7 s, zero gravity): on the GPU it
/// settles at the CPU's angle within 2°.
#[test]
#[ignore]
fn a_90_degree_drop_on_smooth_walls_on_the_gpu_settles_at_the_cpus_angle() {
    if !gpu_available() {
        return;
    }
    let case = sph_validate::contact::Unagitated {
        adhesion: "contact_angle_deg = 90".into(),
        c_fluid: -1400.0,
        cells: 11.0,
        starts: vec![sph_validate::contact::Start::Cap(90.0)],
        viscosity: 2e-4,
        duration: 7.0,
        boundary: sph_core::wall::BoundaryMethod::Smooth,
        dt: 0.002,
        jitter: 0.0,
    };
    let angle = |choice: BackendChoice| {
        let ended = sph_validate::contact::settle_unagitated(Options::default().on(choice), &case);
        let (cap, sphere) = ended[0].angle.clone().unwrap_or_else(|e| panic!("{choice}: {e}"));
        0.5 * (cap + sphere)
    };
    let (cpu, gpu) = (angle(BackendChoice::Cpu), angle(BackendChoice::Gpu));
    println!("asked 90° on smooth walls, hemisphere start: cpu {cpu:.1}°, gpu {gpu:.1}°");
    assert!((gpu - cpu).abs() <= 2.0, "gpu {gpu:.1}° vs cpu {cpu:.1}°");
}

/// A GPU run checkpointed and resumed on the GPU goes on as the uninterrupted run (to rounding:
/// the checkpoint holds the particles in id order, the device's sort then orders each cell
/// anew), and the same checkpoint resumes on the CPU.
#[test]
fn a_gpu_checkpoint_resumes_on_either_backend() {
    if !gpu_available() {
        return;
    }
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/dam_break.toml");
    let overrides = ["simulation.particle_spacing=0.15", "simulation.duration=0.2"].map(|s| s.parse().unwrap());
    let (scene, _) = SceneSource::from_file(path).and_then(|s| s.load(&overrides)).unwrap();
    let dx = scene.simulation.particle_spacing;
    let mut sim = sph_validate::start(scene, BackendChoice::Gpu);
    for _ in 0..2 {
        sim.advance_frame().unwrap();
    }
    let checkpoint = sph_core::checkpoint::Checkpoint::decode(&sim.checkpoint().encode(), "gpu").unwrap();
    assert_eq!(checkpoint.backend(), "gpu");
    let frames = sim.frame_count();
    let finish = |sim: &mut sph_core::Simulation| {
        while sim.frame() < frames {
            sim.advance_frame().unwrap();
        }
        sim.fluid().position.clone()
    };
    let reference = finish(&mut sim);
    for choice in [BackendChoice::Gpu, BackendChoice::Cpu] {
        let (mut resumed, _) = sph_gpu::resume(checkpoint.clone(), choice).unwrap();
        assert_eq!(resumed.backend().name(), choice.name());
        let x = finish(&mut resumed);
        let worst = x.iter().zip(&reference).map(|(a, b)| (*a - *b).length()).fold(0.0f32, f32::max);
        println!(
            "resumed on the {choice} after frame 2: worst position difference {:.2e} Δx after {} more frames",
            worst / dx,
            frames - 2
        );
        assert!(worst < 0.02 * dx, "resumed on the {choice}: {worst} m off");
    }
}

/// Water sloshing in an egg-shaped bowl of smooth walls (curved, so the walls' own guard
/// acts): on the GPU its centre of mass follows the CPU's, and no particle leaves the bowl.
#[test]
fn water_sloshing_in_a_curved_smooth_bowl_follows_the_cpu() {
    if !gpu_available() {
        return;
    }
    let text = r#"
format = "sphrs-scene/1"
name = "bowl"
[simulation]
particle_spacing = 0.02
gravity = [0.0, -9.81, 0.0]
fps = 50
substeps = 20
duration = 0.4
boundary = "smooth"
[[phase]]
name = "water"
kind = "fluid"
rest_density = 1000.0
viscosity = 1e-3
[[phase]]
name = "bowl"
kind = "solid"
[[fluid]]
phase = "water"
shape = { type = "box", min = [-0.16, -0.2, -0.1], max = [0.04, -0.08, 0.1] }
velocity = [1.0, 0.0, 0.0]
[[solid]]
phase = "bowl"
shape = { type = "ellipsoid", centre = [0.0, 0.0, 0.0], radii = [0.3, 0.25, 0.2] }
inside = true
"#;
    let run = |choice: BackendChoice| {
        let mut sim = sph_validate::start(scene(text), choice);
        let mut centres = Vec::new();
        let (mut outside, mut corrected) = (0usize, 0u64);
        for _ in 0..sim.frame_count() {
            corrected += sim.advance_frame().unwrap_or_else(|e| panic!("{choice}: {e}")).wall_corrections;
            let x = &sim.fluid().position;
            centres.push(x.iter().map(|p| p.as_dvec3()).sum::<DVec3>() / x.len() as f64);
            // Past the wall's first layer (Δx/2 beyond the surface) counts as out.
            let beyond =
                |p: &sph_core::glam::Vec3| (*p / sph_core::glam::Vec3::new(0.3, 0.25, 0.2)).length() > 1.0 + 0.01 / 0.2;
            outside = outside.max(x.iter().filter(|p| beyond(p)).count());
        }
        (sim.fluid().len(), centres, outside, corrected)
    };
    let ((n, cpu, cpu_out, cpu_guard), (_, gpu, gpu_out, gpu_guard)) =
        (run(BackendChoice::Cpu), run(BackendChoice::Gpu));
    let worst = cpu.iter().zip(&gpu).map(|(c, g)| (*c - *g).length()).fold(0.0f64, f64::max);
    let swing = cpu.iter().map(|c| c.x).fold(f64::MIN, f64::max) - cpu.iter().map(|c| c.x).fold(f64::MAX, f64::min);
    println!(
        "{n} particles in the bowl: the centre of mass swings {:.1} mm; GPU within {:.2} mm of the CPU's; outside the bowl: cpu {cpu_out}, gpu {gpu_out}; guard corrections: cpu {cpu_guard}, gpu {gpu_guard}",
        swing * 1e3,
        worst * 1e3
    );
    assert!(swing > 0.02, "the water hardly moved: {swing} m");
    assert!(worst < 0.05 * swing, "the GPU's centre of mass is {worst} m off the CPU's");
    assert_eq!(gpu_out, 0, "{gpu_out} particles left the bowl on the GPU");
    // The curved wall's guard acts, as often on both.
    let (c, g) = (cpu_guard as f64, gpu_guard as f64);
    assert!(c > 0.0 && (g - c).abs() < 0.2 * c, "guard corrections: cpu {cpu_guard}, gpu {gpu_guard}");
}

/// Smooth walls on a mesh solid, which the GPU backend does not have yet, are refused on it
/// with the feature named, and `auto` runs the scene on the CPU.
#[test]
fn smooth_mesh_walls_are_refused_by_the_gpu_and_run_on_the_cpu_under_auto() {
    if !gpu_available() {
        return;
    }
    let ball = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/meshes/ball.obj");
    let text = format!(
        r#"
format = "sphrs-scene/1"
name = "mesh_walls"
[simulation]
particle_spacing = 0.02
duration = 0.02
boundary = "smooth"
[[phase]]
name = "water"
kind = "fluid"
[[phase]]
name = "ball"
kind = "solid"
[[fluid]]
phase = "water"
shape = {{ type = "box", min = [-0.1, 0.06, -0.1], max = [0.1, 0.12, 0.1] }}
[[solid]]
phase = "ball"
shape = {{ type = "mesh", path = "{ball}" }}
"#
    );
    let refused = sph_gpu::start(scene(&text), BackendChoice::Gpu).err().expect("refused on the GPU").to_string();
    println!("{refused}");
    assert!(refused.contains("smooth walls on mesh solids"), "{refused}");
    let (sim, _) = sph_gpu::start(scene(&text), BackendChoice::Auto).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(sim.backend().name(), "cpu");
}
