//! Criterion bench: the per-frame cost of every paper scene, one group per scene
//! (`cargo bench --bench scenes [-- NAME]`), beside Table 1's figures (GTX 980).
//!
//! Each scene is built at its example's reduced size (sphrs::paper::PAPER_SCENES) — and with
//! `SPHRS_BENCH_FULL=1` also at Table 1's particle count (its `full` overrides) — on every
//! backend this build has (`cpu`, and `gpu` when an adapter exists and the scene has only the
//! features the GPU backend runs; otherwise it says why it is skipped; `-- /cpu` runs the CPU
//! rows alone), advanced untimed to where its action is (the egg after its crack opens, the tap
//! once it drips), and then each iteration advances one frame. After each benchmark a line
//! gives the particles, ms per frame and the ratio to Table 1's ms per frame. Frames are
//! seconds of work on two cores, so the samples are few (flat sampling, 10 of one frame each)
//! and the figures are wall-clock: compare ratios from one run. docs/performance.md has a recorded run.

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use sph_core::BackendChoice;
use sph_core::scene::{Override, SceneSource};
use sphrs::paper::PAPER_SCENES;
use std::time::{Duration, Instant};

fn scenes(c: &mut Criterion) {
    let full = std::env::var("SPHRS_BENCH_FULL").is_ok_and(|v| v == "1");
    // Criterion's filter (`cargo bench --bench scenes -- NAME`): a scene it would skip is not
    // built and advanced at all.
    let filter = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    for scene in PAPER_SCENES {
        let mut group = c.benchmark_group(scene.name);
        group.sampling_mode(SamplingMode::Flat).sample_size(10).warm_up_time(Duration::from_millis(1));
        let sizes: Vec<(&str, &[&str])> =
            std::iter::once(("example", scene.reduced)).chain(full.then_some(("table1", scene.full))).collect();
        for (size, overrides) in sizes {
            for backend in [BackendChoice::Cpu, BackendChoice::Gpu] {
                let id = format!("{}/{size}/{backend}", scene.name);
                if filter.as_ref().is_some_and(|f| !id.contains(f.as_str())) {
                    continue;
                }
                let path = format!("{}/scenes/{}.toml", env!("CARGO_MANIFEST_DIR"), scene.name);
                let overrides: Vec<Override> = overrides.iter().map(|s| s.parse().expect("an override")).collect();
                let (spec, _) = SceneSource::from_file(&path).and_then(|s| s.load(&overrides)).expect("a scene");
                let mut sim = match sph_gpu::start(spec, backend) {
                    Ok((sim, _)) => sim,
                    Err(e) => {
                        println!("{id}: skipped: {e}");
                        continue;
                    }
                };
                while sim.time() < scene.action {
                    sim.advance_frame().unwrap_or_else(|e| panic!("{}: {e}", scene.name));
                }
                let (mut frames, mut spent, mut particles) = (0u64, Duration::ZERO, 0usize);
                group.bench_function(format!("{size}/{backend}"), |b| {
                    b.iter_custom(|iterations| {
                        let start = Instant::now();
                        for _ in 0..iterations {
                            let f = sim.advance_frame().unwrap_or_else(|e| panic!("{}: {e}", scene.name));
                            particles = particles.max(f.particles);
                        }
                        let took = start.elapsed();
                        (frames, spent) = (frames + iterations, spent + took);
                        took
                    })
                });
                let ms = spent.as_secs_f64() * 1e3 / frames.max(1) as f64;
                let t = scene.table1;
                println!(
                    "{id}: {particles} particles, {ms:.1} ms/frame; Table 1 (GTX 980): {} particles, {} steps/frame, \
                     {:.1} ms/frame; ratio {:.1}",
                    t.particles,
                    t.steps_per_frame,
                    t.ms_per_frame,
                    ms / t.ms_per_frame
                );
            }
        }
        group.finish();
    }
}

criterion_group!(benches, scenes);
criterion_main!(benches);
