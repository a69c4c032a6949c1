//! Criterion bench: one PCISPH step of the dam break (scenes/dam_break.toml) at about 10k and
//! 50k fluid particles, after 10 warm-up steps. `sphrs bench` gives the same figure with the
//! stage breakdown; docs/performance.md has the measured numbers.

use criterion::{Criterion, criterion_group, criterion_main};
use sph_core::Simulation;
use sph_core::scene::Override;
use std::hint::black_box;
use std::time::Duration;

fn dam_break(spacing: f32) -> Simulation {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/dam_break.toml");
    let overrides: Vec<Override> =
        [format!("simulation.particle_spacing={spacing}")].iter().map(|s| s.parse().unwrap()).collect();
    let mut sim = Simulation::from_file(path, &overrides).expect("dam break scene loads");
    for _ in 0..10 {
        sim.step().expect("warm-up step");
    }
    sim
}

fn step(c: &mut Criterion) {
    let mut group = c.benchmark_group("dam_break_step");
    group.sample_size(10).measurement_time(Duration::from_secs(10)).warm_up_time(Duration::from_secs(2));
    for (label, spacing) in [("10k", 0.085f32), ("50k", 0.05)] {
        let mut sim = dam_break(spacing);
        let n = sim.fluid().len();
        group.bench_function(format!("{label} ({n} fluid)"), |b| {
            b.iter(|| {
                black_box(sim.step().expect("step"));
            })
        });
    }
    group.finish();
}

criterion_group!(benches, step);
criterion_main!(benches);
