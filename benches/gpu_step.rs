//! Criterion bench of the GPU backend's step: the dam break (scenes/dam_break.toml) at about
//! 10k and 50k fluid particles and the cube → sphere with its k = 1.4 interaction force
//! (8000 particles), after 10 warm-up steps, on whatever adapter wgpu finds (without one the
//! group says so and measures nothing). On Mesa's lavapipe the figures are a CPU emulation's;
//! scripts/gpu_bench.sh measures the sizes on a real GPU.

use criterion::{Criterion, criterion_group, criterion_main};
use sph_core::scene::{Override, SceneSource};
use sph_core::{BackendChoice, Simulation};
use std::hint::black_box;
use std::time::Duration;

/// `scenes/NAME.toml` with overrides on the GPU, after 10 warm-up steps; None without an adapter.
fn warmed_up(name: &str, overrides: &[String]) -> Option<Simulation> {
    let path = format!("{}/scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let overrides: Vec<Override> = overrides.iter().map(|s| s.parse().unwrap()).collect();
    let (scene, _) = SceneSource::from_file(&path).and_then(|s| s.load(&overrides)).expect("scene loads");
    let (mut sim, _) = match sph_gpu::start(scene, BackendChoice::Gpu) {
        Ok(started) => started,
        Err(e) => {
            eprintln!("gpu_step: skipped: {e}");
            return None;
        }
    };
    for _ in 0..10 {
        sim.step().expect("warm-up step");
    }
    Some(sim)
}

fn gpu_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("gpu_step");
    group.sample_size(10).measurement_time(Duration::from_secs(10)).warm_up_time(Duration::from_secs(2));
    let cases = [
        ("dam break 10k", "dam_break", vec!["simulation.particle_spacing=0.085".to_owned()]),
        ("dam break 50k", "dam_break", vec!["simulation.particle_spacing=0.05".to_owned()]),
        ("cube 8k with interaction", "cube_to_sphere", vec![]),
    ];
    for (label, scene, overrides) in cases {
        let Some(mut sim) = warmed_up(scene, &overrides) else { break };
        let n = sim.fluid().len();
        group.bench_function(format!("{label} ({n} fluid)"), |b| {
            b.iter(|| {
                black_box(sim.step().expect("step"));
            })
        });
    }
    group.finish();
}

criterion_group!(benches, gpu_step);
criterion_main!(benches);
