//! Dam break at about 20k fluid particles: 2 s of simulated time without error, and no
//! particle leaves the container.

use sph_core::Simulation;
use sph_core::scene::{Override, Shape};

#[test]
fn dam_break_runs_two_seconds_and_stays_in_its_container() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/dam_break.toml");
    let overrides: Vec<Override> =
        ["simulation.particle_spacing=0.0659", "simulation.duration=2.0"].iter().map(|s| s.parse().unwrap()).collect();
    let mut sim = Simulation::from_file(path, &overrides).unwrap();
    let Shape::Box { min, max } = sim.scene().solids[0].shape.clone() else { panic!("the container is a box") };
    let n = sim.fluid().len();
    println!("dam break: {n} fluid + {} boundary particles", sim.boundary().len());
    assert!((18_000..25_000).contains(&n));
    let (mut worst_outside, mut iterations, mut steps, mut worst_error, mut fastest) = (f32::MIN, 0.0, 0u32, 0.0f32, 0.0f32);
    for _ in 0..sim.frame_count() {
        let stats = sim.advance_frame().unwrap_or_else(|e| panic!("{e}"));
        iterations += stats.avg_iterations * stats.steps as f64;
        steps += stats.steps;
        worst_error = worst_error.max(stats.max_density_error);
        fastest = fastest.max(sim.last_step().max_speed);
        for p in &sim.fluid().position {
            for a in 0..3 {
                worst_outside = worst_outside.max(min[a] - p[a]).max(p[a] - max[a]);
            }
        }
    }
    let outside = sim
        .fluid()
        .position
        .iter()
        .filter(|p| (0..3).any(|a| p[a] < min[a] || p[a] > max[a]))
        .count();
    println!(
        "t = {:.2} s after {steps} steps: {:.2} iterations/step, worst max density error {:.2} %, fastest {fastest:.2} m/s,\n  \
         deepest excursion beyond the container's walls over the run {:.4} m (negative = inside), {outside} particles outside at the end",
        sim.time(),
        iterations / steps as f64,
        worst_error * 100.0,
        worst_outside
    );
    assert!((sim.time() - 2.0).abs() < 1e-9);
    assert!(worst_outside <= 0.0, "a particle left the container by {worst_outside} m");
}
