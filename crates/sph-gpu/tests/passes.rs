//! Each GPU pass against the CPU engine's function, on whatever adapter there is (lavapipe in
//! CI): the prefix sum against a sequential scan, the cell sort against
//! `sph_core::neighbours::grid::CellSort`, both exactly.
//!
//! Without an adapter the tests say so and pass, unless `SPHRS_REQUIRE_GPU=1` (as in CI), which
//! makes a missing adapter a failure.

use sph_core::glam::Vec3;
use sph_core::neighbours::grid::{CellSort, UniformGrid};
use sph_gpu::buffers::{read_back, storage_from};
use sph_gpu::passes::cell_sort::CellSortPass;
use sph_gpu::passes::prefix_sum::PrefixSum;
use sph_gpu::{GpuContext, GpuError};
use std::sync::OnceLock;

/// One device for the whole test binary (lavapipe spins up a thread pool per device).
fn context() -> Option<&'static GpuContext> {
    static CONTEXT: OnceLock<Result<GpuContext, String>> = OnceLock::new();
    match CONTEXT.get_or_init(|| GpuContext::new().map_err(|e: GpuError| e.to_string())) {
        Ok(ctx) => Some(ctx),
        Err(e) if std::env::var("SPHRS_REQUIRE_GPU").is_ok_and(|v| v == "1") => panic!("SPHRS_REQUIRE_GPU=1: {e}"),
        Err(e) => {
            eprintln!("skipped: {e}");
            None
        }
    }
}

fn run(ctx: &GpuContext, record: impl FnOnce(&mut wgpu::CommandEncoder)) {
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    record(&mut encoder);
    ctx.queue.submit([encoder.finish()]);
}

#[test]
fn the_adapter_is_named() {
    let Some(ctx) = context() else { return };
    println!("adapter: {}", ctx.adapter);
    assert!(!ctx.adapter.name.is_empty());
    assert_eq!(ctx.limits.max_storage_buffers_per_shader_stage, 8, "passes are held to WebGPU's defaults");
}

#[test]
fn the_prefix_sum_is_the_sequential_exclusive_scan() {
    let Some(ctx) = context() else { return };
    // One block, a block and one, three levels, and past 65,535 workgroups (a 2D dispatch).
    for len in [1usize, 255, 256, 257, 300_000, 256 * 65_536 + 3] {
        let data: Vec<u32> = (0..len as u64).map(|i| ((i * 2_654_435_761) % 7) as u32).collect();
        let buffer = storage_from(ctx, "data", &data);
        let scan = PrefixSum::new(ctx, &buffer, len as u32);
        run(ctx, |e| scan.record(e));
        let gpu: Vec<u32> = read_back(ctx, &buffer, len).unwrap();
        let mut total = 0u32;
        let cpu: Vec<u32> = data
            .iter()
            .map(|&v| {
                let before = total;
                total += v;
                before
            })
            .collect();
        let first_difference = gpu.iter().zip(&cpu).position(|(a, b)| a != b);
        assert_eq!(first_difference, None, "length {len}: GPU and CPU scans differ");
        println!("prefix sum of {len}: equal (total {total})");
    }
}

/// `n` points spread over [lo − margin, hi + margin], a few of them outside the grid.
fn points(n: usize, lo: Vec3, hi: Vec3, seed: u64) -> Vec<Vec3> {
    let mut state = seed;
    let mut unit = || sph_core::rng::unit(&mut state);
    let margin = 0.05 * (hi - lo);
    (0..n)
        .map(|_| {
            let t = Vec3::new(unit(), unit(), unit());
            lo - margin + t * (hi - lo + 2.0 * margin)
        })
        .collect()
}

#[test]
fn the_cell_sort_is_the_cpu_cell_sort() {
    let Some(ctx) = context() else { return };
    let (lo, hi) = (Vec3::new(-0.3, 0.0, -0.2), Vec3::new(0.5, 0.4, 0.2));
    for (n, radius, cells_per_radius) in [(1, 0.04, 1), (1_000, 0.04, 1), (60_000, 0.02, 1), (60_000, 0.028, 2)] {
        let grid = UniformGrid::new(lo, hi, radius, cells_per_radius);
        let x = points(n, lo, hi, n as u64 + cells_per_radius as u64);
        let mut cpu = CellSort::default();
        cpu.sort(&grid, &x);
        let packed: Vec<[f32; 4]> = x.iter().map(|p| [p.x, p.y, p.z, 0.0]).collect();
        let positions = storage_from(ctx, "positions", &packed);
        let pass = CellSortPass::new(ctx, &grid, &positions, n as u32);
        run(ctx, |e| pass.record(e));
        let cell_start: Vec<u32> = read_back(ctx, &pass.cell_start, grid.cell_count() + 1).unwrap();
        let order: Vec<u32> = read_back(ctx, &pass.order, n).unwrap();
        assert_eq!(cell_start, cpu.cell_start, "{n} particles, {} cells: cell ranges differ", grid.cell_count());
        assert_eq!(order, cpu.order, "{n} particles: sorted orders differ");
        let outside = x.iter().filter(|p| p.cmplt(lo).any() || p.cmpgt(hi).any()).count();
        println!(
            "cell sort of {n} particles ({outside} outside [lo, hi], clamped into border cells) into {} cells ({}/radius): equal",
            grid.cell_count(),
            cells_per_radius
        );
    }
}

#[test]
fn the_reduction_gives_the_largest_value_and_the_sum() {
    use sph_gpu::passes::reduce::ReducePass;
    let Some(ctx) = context() else { return };
    // One value, a partial block, many blocks, and more blocks than one dispatch dimension.
    for n in [1usize, 300, 70_000, 256 * 65_536 + 5] {
        let mut state = n as u64;
        let values: Vec<f32> = (0..n).map(|_| sph_core::rng::unit(&mut state)).collect();
        let buffer = storage_from(ctx, "values", &values);
        let pass = ReducePass::new(ctx, &buffer, n as u32);
        run(ctx, |e| pass.record(e));
        let [max, sum]: [f32; 2] = read_back::<[f32; 2]>(ctx, &pass.result, 1).unwrap()[0];
        let cpu_max = values.iter().copied().fold(0.0f32, f32::max);
        let cpu_sum: f64 = values.iter().map(|&v| v as f64).sum();
        let error = (sum as f64 - cpu_sum).abs() / cpu_sum;
        println!("reduction of {n}: max {max} (CPU {cpu_max}), sum {sum} (CPU f64 {cpu_sum:.3}, {error:.1e} off)");
        assert_eq!(max, cpu_max);
        assert!(error < 1e-5, "the f32 tree sum is {error:.1e} off the f64 sum");
        // The vector sum (the wall force) over the same values in four lanes, where 16 bytes a
        // value fit one buffer.
        if n * 16 > ctx.limits.max_buffer_size as usize {
            continue;
        }
        let vectors: Vec<[f32; 4]> = values.iter().map(|&v| [v, -2.0 * v, 0.5, 0.0]).collect();
        let buffer = storage_from(ctx, "vectors", &vectors);
        let pass = ReducePass::vector_sum(ctx, &buffer, n as u32);
        run(ctx, |e| pass.record(e));
        let gpu: [f32; 4] = read_back::<[f32; 4]>(ctx, &pass.result, 1).unwrap()[0];
        let expected = [cpu_sum, -2.0 * cpu_sum, 0.5 * n as f64, 0.0];
        for (g, e) in gpu.iter().zip(expected) {
            assert!((*g as f64 - e).abs() <= 1e-5 * e.abs(), "vector sum {gpu:?}, expected {expected:?}");
        }
    }
}
