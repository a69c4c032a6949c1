//! Criterion bench: one PCISPH step of the dam break (scenes/dam_break.toml) at about 10k and
//! 50k fluid particles, of the cube → sphere (scenes/cube_to_sphere.toml, at its 8000
//! particles and as a 50 653-particle cube) with and without its pairwise interaction force,
//! and of a 39k-particle cube with and without surface detection in every step (plus the
//! detector alone on the same particles), after 10 warm-up steps. `sphrs bench` gives the same
//! figures with the stage breakdown; docs/performance.md has the measured numbers. The
//! `neighbour_lists` group builds only the lists of a jittered 37³ lattice: the h-list alone
//! (no interaction force), and the R- and h-lists together with full rows or each pair once.

use criterion::{Criterion, criterion_group, criterion_main};
use sph_core::Simulation;
use sph_core::scene::Override;
use std::hint::black_box;
use std::time::Duration;

/// `scenes/NAME.toml` with overrides, after 10 warm-up steps.
fn warmed_up(name: &str, overrides: &[String]) -> Simulation {
    let path = format!("{}/scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let overrides: Vec<Override> = overrides.iter().map(|s| s.parse().unwrap()).collect();
    let mut sim = Simulation::from_file(&path, &overrides).expect("scene loads");
    for _ in 0..10 {
        sim.step().expect("warm-up step");
    }
    sim
}

fn step(c: &mut Criterion) {
    let mut group = c.benchmark_group("dam_break_step");
    group.sample_size(10).measurement_time(Duration::from_secs(10)).warm_up_time(Duration::from_secs(2));
    for (label, spacing) in [("10k", 0.085f32), ("50k", 0.05)] {
        let mut sim = warmed_up("dam_break", &[format!("simulation.particle_spacing={spacing}")]);
        let n = sim.fluid().len();
        group.bench_function(format!("{label} ({n} fluid)"), |b| {
            b.iter(|| {
                black_box(sim.step().expect("step"));
            })
        });
    }
    group.finish();
}

fn interaction(c: &mut Criterion) {
    let mut group = c.benchmark_group("cube_to_sphere_step");
    group.sample_size(10).measurement_time(Duration::from_secs(10)).warm_up_time(Duration::from_secs(2));
    // The scene's 8000 particles, and the 50 653 of a ±0.185 m cube (issue 3's size).
    let sizes = [("8k", vec![]), ("50k", ["min=[-0.185,-0.185,-0.185]", "max=[0.185,0.185,0.185]"].to_vec())];
    for (size, box_overrides) in sizes {
        for (label, force) in [("with interaction", None), ("without", Some("interaction[0].c=0"))] {
            let mut overrides: Vec<String> = box_overrides.iter().map(|o| format!("fluid[0].shape.{o}")).collect();
            overrides.extend(force.map(String::from));
            let mut sim = warmed_up("cube_to_sphere", &overrides);
            group.bench_function(format!("{size} {label}"), |b| {
                b.iter(|| {
                    black_box(sim.step().expect("step"));
                })
            });
        }
    }
    group.finish();
}

fn surface_detection(c: &mut Criterion) {
    use sph_core::surface::{DetectorChoice, SurfaceClassifier};
    let mut group = c.benchmark_group("surface_detection_39k");
    group.sample_size(10).measurement_time(Duration::from_secs(10)).warm_up_time(Duration::from_secs(2));
    let cube = ["fluid[0].shape.min=[-0.17,-0.17,-0.17]", "fluid[0].shape.max=[0.17,0.17,0.17]"].map(String::from);
    for (label, every_step) in [("step without detection", false), ("step with detection", true)] {
        let mut overrides = cube.to_vec();
        overrides.push(format!("simulation.surface.every_step={every_step}"));
        let mut sim = warmed_up("cube_to_sphere", &overrides);
        group.bench_function(label, |b| {
            b.iter(|| {
                black_box(sim.step().expect("step"));
            })
        });
    }
    let sim = warmed_up("cube_to_sphere", &cube);
    let positions = sim.fluid().position.clone();
    let mut flags = vec![false; positions.len()];
    for choice in DetectorChoice::ALL {
        let mut detector = choice.build(0.01, 0.02).expect("defaults");
        group.bench_function(format!("{} alone, own grid", choice.name()), |b| {
            b.iter(|| detector.classify(black_box(&positions), None, &mut flags))
        });
    }
    group.finish();
}

fn neighbour_lists(c: &mut Criterion) {
    use sph_core::glam::Vec3;
    use sph_core::kernels::CubicSpline;
    use sph_core::neighbours::NeighbourList;
    use sph_core::neighbours::grid::{CellSort, UniformGrid};
    // The 50k cube's lattice (Δx = 1 cm, h = 2Δx, R = 1.4h), jittered by 0.1Δx.
    let (dx, h, big_r, side) = (0.01f32, 0.02f32, 0.028f32, 37);
    let mut state = 5u64;
    let mut jitter = || (sph_core::rng::unit(&mut state) - 0.5) * 0.1 * dx;
    let mut positions = Vec::new();
    for a in 0..side {
        for b in 0..side {
            for c in 0..side {
                let x = Vec3::new(a as f32, b as f32, c as f32) * dx;
                positions.push(x + Vec3::new(jitter(), jitter(), jitter()));
            }
        }
    }
    let (lo, hi) = (Vec3::splat(-0.1), Vec3::splat(0.5));
    let kernel = CubicSpline::new(h);
    let mut group = c.benchmark_group("neighbour_lists");
    group.sample_size(20).measurement_time(Duration::from_secs(5)).warm_up_time(Duration::from_secs(1));
    for (label, radius, cells_per_radius, each_pair_once) in [
        ("h-list alone", h, 1, None),
        ("R and h, full rows", big_r, 2, Some(false)),
        ("R and h, each pair once", big_r, 2, Some(true)),
    ] {
        let grid = UniformGrid::new(lo, hi, radius, cells_per_radius);
        let mut cells = CellSort::default();
        cells.sort(&grid, &positions);
        let sorted: Vec<Vec3> = cells.order.iter().map(|&o| positions[o as usize]).collect();
        let (mut wide, mut narrow) = (NeighbourList::default(), NeighbourList::default());
        group.bench_function(format!("{label} ({} particles)", sorted.len()), |b| {
            b.iter(|| match each_pair_once {
                None => narrow.build(&sorted, &sorted, &cells, &grid, h, &kernel, true),
                Some(once) => wide.build_with_narrower(
                    &mut narrow,
                    &sorted,
                    &sorted,
                    &cells,
                    &grid,
                    (big_r, h),
                    &kernel,
                    (true, once),
                ),
            })
        });
    }
    group.finish();
}

criterion_group!(benches, step, interaction, surface_detection, neighbour_lists);
criterion_main!(benches);
