//! The GPU backend against the CPU backend from identical states, through sph-core's
//! `Simulation`: a step's density and pressure (1e-5 relative), pressure and interaction
//! accelerations (1e-4 of the field's RMS, worst particle) for each pair-force model, on a
//! few thousand particles of two fluids in a walled box; then positions after several steps,
//! momentum conservation of the interaction force, and determinism.
//!
//! Without an adapter the tests say so and pass, unless `SPHRS_REQUIRE_GPU=1` (as in CI).

use sph_core::glam::Vec3;
use sph_core::{BackendChoice, Scene, Simulation};
use sph_gpu::BackendSelector;

mod common;
use common::{gpu_available, scene};

/// Water, oil and a tank, with every pair of the table set: the phases and interactions of
/// both comparison scenes.
const TWO_FLUIDS: &str = r#"[[phase]]
name = "water"
kind = "fluid"
rest_density = 1000.0
viscosity = 1e-3
[[phase]]
name = "oil"
kind = "fluid"
rest_density = 800.0
viscosity = 2e-3
[[phase]]
name = "tank"
kind = "solid"
viscosity = 1e-4
[[interaction]]
phases = ["water", "water"]
surface_tension = 0.0728
[[interaction]]
phases = ["oil", "oil"]
surface_tension = 0.032
[[interaction]]
phases = ["water", "oil"]
c = -40.0
[[interaction]]
phases = ["water", "tank"]
contact_angle_deg = 70.0
[[interaction]]
phases = ["oil", "tank"]
contact_angle_deg = 40.0"#;

/// Two fluids (water under oil) in a closed box.
fn two_fluid_box(model: &str, kernel: &str, xsph: f32, iterations: u32) -> Scene {
    let text = format!(
        r#"
format = "sphrs-scene/1"
name = "gpu_vs_cpu"
[simulation]
particle_spacing = 0.01
gravity = [0.0, -9.81, 0.0]
fps = 100
substeps = 10
duration = 0.1
kernel = "{kernel}"
interaction_model = "{model}"
interaction_ratio = 1.4
xsph = {xsph}
[simulation.solver]
min_iterations = {iterations}
max_iterations = {iterations}
{TWO_FLUIDS}
[[fluid]]
phase = "water"
shape = {{ type = "box", min = [0.0, 0.0, 0.0], max = [0.2, 0.07, 0.2] }}
velocity = [0.1, 0.0, -0.05]
[[fluid]]
phase = "oil"
shape = {{ type = "box", min = [0.03, 0.07, 0.03], max = [0.17, 0.12, 0.17] }}
[[solid]]
phase = "tank"
shape = {{ type = "box", min = [0.0, 0.0, 0.0], max = [0.2, 0.3, 0.2] }}
inside = true
layers = 2
"#
    );
    scene(&text)
}

fn start(scene: Scene, choice: BackendChoice) -> Simulation {
    let mut selector = BackendSelector::new(choice);
    Simulation::with_backend_from(scene, &mut |m, p| selector.build(m, p)).expect("the backend starts")
}

fn rms(v: &[Vec3]) -> f32 {
    (v.iter().map(|a| a.length_squared() as f64).sum::<f64>() / v.len() as f64).sqrt() as f32
}

/// Worst |a − b| over the RMS of `a`.
fn worst_relative(a: &[Vec3], b: &[Vec3]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (*x - *y).length()).fold(0.0, f32::max) / rms(a).max(f32::MIN_POSITIVE)
}

/// The figures of one step of `b` against `a`: density (worst relative), pressure (worst over
/// the largest), pressure and interaction accelerations (worst over the RMS).
#[derive(Debug)]
struct Differences {
    density: f32,
    pressure: f32,
    pressure_accel: f32,
    interaction_accel: f32,
    velocity: f32,
}

impl std::fmt::Display for Differences {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "density {:.2e}, pressure {:.2e}, pressure accel {:.2e}, interaction accel {:.2e}, velocity {:.2e}",
            self.density, self.pressure, self.pressure_accel, self.interaction_accel, self.velocity
        )
    }
}

fn differences(a: &Simulation, b: &Simulation) -> Differences {
    let (fa, fb) = (a.fluid(), b.fluid());
    assert_eq!(fa.id, fb.id);
    let p_scale = fa.pressure.iter().fold(0.0f32, |m, p| m.max(p.abs()));
    Differences {
        density: fa.density.iter().zip(&fb.density).map(|(x, y)| ((x - y) / x).abs()).fold(0.0, f32::max),
        pressure: fa.pressure.iter().zip(&fb.pressure).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max) / p_scale,
        pressure_accel: worst_relative(a.pressure_acceleration(), b.pressure_acceleration()),
        interaction_accel: worst_relative(a.interaction_acceleration(), b.interaction_acceleration()),
        velocity: worst_relative(&fa.velocity, &fb.velocity),
    }
}

/// One step from the same state on the GPU and on the CPU, and on the CPU from positions moved
/// by one ulp in x: the last says how far f32 rounding alone moves each figure. Pressure is
/// δ·(ρ − ρ0), which magnifies density's rounding (a few ulps of ρ) by ρ/(ρ − ρ0), and the
/// pressure acceleration is a small difference of large pressures, so those two are held to
/// the CPU's own one-ulp spread; density and the interaction force to the fixed bounds.
#[test]
fn one_step_matches_the_cpu_for_every_model() {
    if !gpu_available() {
        return;
    }
    for (model, kernel) in
        [("cosine", "cubic"), ("dpd", "poly6_spiky"), ("akinci", "cubic"), ("akinci2013", "poly6_spiky")]
    {
        one_step_against_the_cpu(two_fluid_box(model, kernel, 0.3, 3), &format!("{model}/{kernel}"));
    }
}

/// One step of `scene` on the GPU, on the CPU and on the CPU from positions moved by one ulp
/// in x, printed under `label`, with the bounds above asserted.
fn one_step_against_the_cpu(scene: Scene, label: &str) {
    let mut cpu = start(scene.clone(), BackendChoice::Cpu);
    let mut gpu = start(scene.clone(), BackendChoice::Gpu);
    let mut nudged = start(scene, BackendChoice::Cpu);
    let moved: Vec<Vec3> =
        nudged.fluid().position.iter().map(|p| Vec3::new(f32::from_bits(p.x.to_bits() + 1), p.y, p.z)).collect();
    nudged.set_positions(&moved).expect("finite positions");
    for sim in [&mut cpu, &mut gpu, &mut nudged] {
        sim.step().expect("a stable step");
    }
    let (on_gpu, rounding) = (differences(&cpu, &gpu), differences(&cpu, &nudged));
    println!(
        "{label:>22} n = {}, {} iterations, rms pressure accel {:.3e}, rms interaction accel {:.3e} m/s²",
        cpu.fluid().id.len(),
        gpu.last_step().iterations,
        rms(cpu.pressure_acceleration()),
        rms(cpu.interaction_acceleration()),
    );
    println!("    gpu vs cpu:          {on_gpu}");
    println!("    cpu vs cpu + 1 ulp:  {rounding}");
    assert_eq!(cpu.last_step().iterations, gpu.last_step().iterations);
    assert!(on_gpu.density < 1e-5, "{label}: density {:.2e}", on_gpu.density);
    assert!(on_gpu.interaction_accel < 1e-4, "{label}: interaction {:.2e}", on_gpu.interaction_accel);
    assert!(on_gpu.pressure <= 1.5 * rounding.pressure.max(1e-5), "{label}: pressure {on_gpu:?} vs {rounding:?}");
    assert!(
        on_gpu.pressure_accel <= 1.5 * rounding.pressure_accel.max(1e-4),
        "{label}: pressure acceleration {on_gpu:?} vs {rounding:?}"
    );
    // After integration, XSPH (if on) and the wall guard.
    assert!(on_gpu.velocity <= 1.5 * rounding.velocity.max(1e-5), "{label}: velocity {on_gpu:?} vs {rounding:?}");
}

/// Two fluids in a tank of smooth walls (`boundary = "smooth"`) holding a sphere, a dome (a
/// sphere cut in half), an egg-shaped ellipsoid and a capped post in the water: every wall kind
/// the GPU has, the box container's edges and corners, and a cut.
fn smooth_wall_tank(model: &str, kernel: &str) -> Scene {
    let text = format!(
        r#"
format = "sphrs-scene/1"
name = "gpu_vs_cpu_smooth"
[simulation]
particle_spacing = 0.01
gravity = [0.0, -9.81, 0.0]
fps = 100
substeps = 10
duration = 0.1
kernel = "{kernel}"
interaction_model = "{model}"
interaction_ratio = 1.4
boundary = "smooth"
[simulation.solver]
min_iterations = 3
max_iterations = 3
{TWO_FLUIDS}
[[phase]]
name = "stone"
kind = "solid"
viscosity = 0.0
[[interaction]]
phases = ["water", "stone"]
contact_angle_deg = 110.0
[[fluid]]
phase = "water"
shape = {{ type = "box", min = [0.0, 0.0, 0.0], max = [0.2, 0.08, 0.2] }}
velocity = [0.1, 0.0, -0.05]
[[fluid]]
phase = "oil"
shape = {{ type = "box", min = [0.03, 0.08, 0.03], max = [0.17, 0.12, 0.17] }}
[[solid]]
phase = "tank"
shape = {{ type = "box", min = [0.0, 0.0, 0.0], max = [0.2, 0.3, 0.2] }}
inside = true
[[solid]]
phase = "stone"
shape = {{ type = "sphere", centre = [0.05, 0.04, 0.05], radius = 0.025 }}
[[solid]]
phase = "stone"
shape = {{ type = "sphere", centre = [0.15, 0.0, 0.05], radius = 0.03 }}
keep = [{{ point = [0.15, 0.0, 0.05], normal = [0.0, 1.0, 0.0] }}]
[[solid]]
phase = "tank"
shape = {{ type = "ellipsoid", centre = [0.05, 0.045, 0.145], radii = [0.03, 0.02, 0.025] }}
[[solid]]
phase = "stone"
shape = {{ type = "cylinder", base = [0.15, 0.0, 0.15], axis = [0.0, 0.1, 0.0], radius = 0.02, capped = true }}
"#
    );
    scene(&text)
}

/// One step on smooth walls, GPU against CPU, held to the same bounds as on boundary
/// particles.
#[test]
fn one_step_on_smooth_walls_matches_the_cpu() {
    if !gpu_available() {
        return;
    }
    for (model, kernel) in [("cosine", "cubic"), ("akinci2013", "poly6_spiky")] {
        one_step_against_the_cpu(smooth_wall_tank(model, kernel), &format!("smooth walls, {model}/{kernel}"));
    }
}
