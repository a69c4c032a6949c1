//! Dam break at about 20k fluid particles: 2 s of simulated time without error and no
//! particle outside the container. Run twice: with the wall guard (the default), whose
//! interventions must stay rare, and without it, where the boundary particles alone must
//! keep every particle from passing through the wall's particle layers.

use sph_core::Simulation;
use sph_core::scene::{Override, Shape};

struct Outcome {
    /// Largest distance of a particle centre beyond the container's inner faces (m).
    deepest: f32,
    outside_at_end: usize,
    corrections: u64,
    particle_steps: u64,
    dx: f32,
    layers: u32,
}

fn run(wall_guard: bool) -> Outcome {
    run_with(wall_guard, "particles")
}

fn run_with(wall_guard: bool, boundary: &str) -> Outcome {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/dam_break.toml");
    let overrides: Vec<Override> = [
        "simulation.particle_spacing=0.0659",
        "simulation.duration=2.0",
        &format!("simulation.wall_guard={wall_guard}"),
        &format!("simulation.boundary={boundary}"),
    ]
    .iter()
    .map(|s| s.parse().unwrap())
    .collect();
    let mut sim = Simulation::from_file(path, &overrides).unwrap();
    let Shape::Box { min, max } = sim.scene().solids[0].shape.clone() else { panic!("the container is a box") };
    let n = sim.fluid().len();
    assert!((18_000..25_000).contains(&n));
    let (mut deepest, mut iterations, mut steps, mut worst_error, mut fastest, mut corrections) =
        (f32::MIN, 0.0, 0u64, 0.0f32, 0.0f32, 0u64);
    for _ in 0..sim.frame_count() {
        let stats = sim.advance_frame().unwrap_or_else(|e| panic!("{e}"));
        iterations += stats.avg_iterations * stats.steps as f64;
        steps += stats.steps as u64;
        corrections += stats.wall_corrections;
        worst_error = worst_error.max(stats.max_density_error);
        fastest = fastest.max(sim.last_step().max_speed);
        for p in &sim.fluid().position {
            for a in 0..3 {
                deepest = deepest.max(min[a] - p[a]).max(p[a] - max[a]);
            }
        }
    }
    let outside_at_end = sim.fluid().position.iter().filter(|p| (0..3).any(|a| p[a] < min[a] || p[a] > max[a])).count();
    assert!((sim.time() - 2.0).abs() < 1e-9);
    let dx = sim.scene().simulation.particle_spacing;
    println!(
        "dam break, {boundary} walls, wall guard {}: {n} fluid + {} boundary particles, t = {:.2} s after {steps} steps\n  \
         {:.2} iterations/step, worst max density error {:.2} %, fastest particle {fastest:.2} m/s\n  \
         deepest particle centre beyond the inner wall faces {:.4} m = {:.2}Δx, {outside_at_end} outside at the end, \
         wall-guard interventions {corrections} ({:.2e} of particle-steps)",
        if wall_guard { "on" } else { "off" },
        sim.boundary().len(),
        sim.time(),
        iterations / steps as f64,
        worst_error * 100.0,
        deepest,
        deepest / dx,
        corrections as f64 / (steps * n as u64) as f64,
    );
    Outcome {
        deepest,
        outside_at_end,
        corrections,
        particle_steps: steps * n as u64,
        dx,
        layers: sim.scene().solids[0].layers,
    }
}

#[test]
fn dam_break_with_the_wall_guard_stays_inside_its_container() {
    let o = run(true);
    assert!(o.deepest <= 0.0, "a particle was outside the container by {} m", o.deepest);
    assert_eq!(o.outside_at_end, 0);
    let rate = o.corrections as f64 / o.particle_steps as f64;
    assert!(
        rate < 1e-3,
        "the guard intervened in {rate:.2e} of particle-steps; the boundary particles should do the work"
    );
}

#[test]
fn dam_break_boundary_particles_alone_never_let_a_particle_through() {
    let o = run(false);
    assert_eq!(o.corrections, 0);
    let through = o.layers as f32 * o.dx;
    assert!(o.deepest < through, "a particle passed the wall's {} layers: {} m beyond its face", o.layers, o.deepest);
}

/// The same run on smooth walls (`simulation.boundary = "smooth"`): nothing outside, and the
/// guard works about ten times as often as on particle walls (1.1e-3 of particle-steps
/// against 1.0e-4: a continuum wall has no particle right under a splashing particle to read
/// it dense early), so its bound here is 2e-3. Smooth walls need the guard: without it a
/// splash that reached deep into the wall was fired out at 222 m/s at step 911, so a scene
/// asking for both is refused (docs/validation.md).
#[test]
fn dam_break_on_smooth_walls_stays_inside_its_container() {
    let o = run_with(true, "smooth");
    assert!(o.deepest <= 0.0 && o.outside_at_end == 0, "a particle was outside by {} m", o.deepest);
    let rate = o.corrections as f64 / o.particle_steps as f64;
    assert!(rate < 2e-3, "the guard intervened in {rate:.2e} of particle-steps");
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/dam_break.toml");
    let overrides: Vec<Override> =
        ["simulation.boundary=smooth", "simulation.wall_guard=false"].iter().map(|s| s.parse().unwrap()).collect();
    let refused = Simulation::from_file(path, &overrides).err().expect("smooth walls without the guard are refused");
    assert!(refused.to_string().contains("need the wall guard"), "{refused}");
}
