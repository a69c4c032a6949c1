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

/// A jittered lattice block of fluid (two phases of different mass, alternating) over a floor
/// of boundary particles, both sorted by cell, and the CPU solver's density of each fluid
/// particle computed from the engine's neighbour lists exactly as PCISPH does.
struct DensityCase {
    grid: UniformGrid,
    fluid: Vec<[f32; 4]>,
    boundary: Vec<[f32; 4]>,
    fluid_cells: CellSort,
    boundary_cells: CellSort,
    cpu: Vec<f32>,
}

fn density_case(kernels: sph_core::kernels::KernelPair, dx: f32, h: f32) -> DensityCase {
    use sph_core::kernels::{Kernel, KernelPair};
    use sph_core::neighbours::NeighbourList;
    let (lo, hi) = (Vec3::new(0.0, -3.0 * dx, 0.0), Vec3::new(20.0 * dx, 12.0 * dx, 16.0 * dx));
    let grid = UniformGrid::new(lo - Vec3::splat(h), hi + Vec3::splat(h), h, 1);
    let mut state = 7u64;
    let mut x = Vec::new();
    for k in 0..12 {
        for j in 0..10 {
            for i in 0..18 {
                let jitter = Vec3::new(
                    sph_core::rng::unit(&mut state),
                    sph_core::rng::unit(&mut state),
                    sph_core::rng::unit(&mut state),
                ) - Vec3::splat(0.5);
                x.push(Vec3::new(i as f32 + 1.0, j as f32 + 0.5, k as f32 + 2.0) * dx + 0.2 * dx * jitter);
            }
        }
    }
    let mut walls = Vec::new();
    for k in 0..20 {
        for layer in 0..2 {
            for i in 0..24 {
                walls.push(Vec3::new(i as f32 - 2.0, -0.5 - layer as f32, k as f32 - 2.0) * dx);
            }
        }
    }
    let mut fluid_cells = CellSort::default();
    fluid_cells.sort(&grid, &x);
    let x: Vec<Vec3> = fluid_cells.order.iter().map(|&k| x[k as usize]).collect();
    // m = ρ0/n0 for ρ0 = 1000 and 800 kg/m³.
    let n0 = kernels.rest_number_density(dx);
    let mass: Vec<f32> = (0..x.len()).map(|i| if i % 2 == 0 { 1000.0 } else { 800.0 } / n0).collect();
    let mut boundary_cells = CellSort::default();
    boundary_cells.sort(&grid, &walls);
    let walls: Vec<Vec3> = boundary_cells.order.iter().map(|&k| walls[k as usize]).collect();
    let density_kernel: Box<dyn Fn(f32) -> f32> = match kernels {
        KernelPair::Poly6Spiky { density, .. } => Box::new(move |r| density.value(r)),
        KernelPair::Cubic(k) => Box::new(move |r| k.value(r)),
    };
    let volume = match kernels {
        KernelPair::Poly6Spiky { density, .. } => {
            sph_core::geometry::boundary::akinci_volumes(&walls, &boundary_cells, &grid, &density, n0)
        }
        KernelPair::Cubic(k) => sph_core::geometry::boundary::akinci_volumes(&walls, &boundary_cells, &grid, &k, n0),
    };
    let gradient = sph_core::kernels::Spiky::new(h);
    let (mut fluid_list, mut boundary_list) = (NeighbourList::default(), NeighbourList::default());
    // The lists need the cell ranges of the sorted arrays.
    let mut sorted_fluid = CellSort::default();
    sorted_fluid.sort(&grid, &x);
    fluid_list.build(&x, &x, &sorted_fluid, &grid, h, &gradient, true);
    boundary_list.build(&x, &walls, &boundary_cells, &grid, h, &gradient, false);
    let h2 = h * h;
    let cpu: Vec<f32> = (0..x.len())
        .map(|i| {
            let mut number = density_kernel(0.0);
            for &j in fluid_list.neighbours(i) {
                let d2 = (x[i] - x[j as usize]).length_squared();
                if d2 < h2 {
                    number += density_kernel(d2.sqrt());
                }
            }
            for &b in boundary_list.neighbours(i) {
                let d2 = (x[i] - walls[b as usize]).length_squared();
                if d2 < h2 {
                    number += n0 * volume[b as usize] * density_kernel(d2.sqrt());
                }
            }
            mass[i] * number
        })
        .collect();
    DensityCase {
        grid,
        fluid: x.iter().zip(&mass).map(|(p, &m)| [p.x, p.y, p.z, m]).collect(),
        boundary: walls.iter().zip(&volume).map(|(p, &v)| [p.x, p.y, p.z, v]).collect(),
        fluid_cells: sorted_fluid,
        boundary_cells,
        cpu,
    }
}

#[test]
fn the_density_is_the_cpu_solvers_number_density() {
    use sph_core::kernels::{CubicSpline, KernelPair, Poly6, Spiky};
    use sph_gpu::passes::density::{DensityInputs, DensityPass};
    let Some(ctx) = context() else { return };
    let (dx, h) = (0.01f32, 0.02f32);
    let pairs = [
        ("poly6", KernelPair::Poly6Spiky { density: Poly6::new(h), gradient: Spiky::new(h) }),
        ("cubic", KernelPair::Cubic(CubicSpline::new(h))),
    ];
    for (name, kernels) in pairs {
        let case = density_case(kernels, dx, h);
        let n0 = kernels.rest_number_density(dx);
        let u32s = |v: &[u32]| storage_from(ctx, "cell_start", v);
        let (fluid, boundary) =
            (storage_from(ctx, "fluid", &case.fluid), storage_from(ctx, "boundary", &case.boundary));
        let (fluid_start, boundary_start) = (u32s(&case.fluid_cells.cell_start), u32s(&case.boundary_cells.cell_start));
        let inputs = DensityInputs {
            fluid: &fluid,
            fluid_start: &fluid_start,
            boundary: &boundary,
            boundary_start: &boundary_start,
        };
        let n = case.fluid.len();
        let pass = DensityPass::new(ctx, &case.grid, &kernels, n0, inputs, n as u32);
        run(ctx, |e| pass.record(e));
        let gpu: Vec<f32> = read_back(ctx, &pass.density, n).unwrap();
        let worst = gpu.iter().zip(&case.cpu).map(|(g, c)| ((g - c) / c).abs()).fold(0.0f32, f32::max);
        let mean = case.cpu.iter().sum::<f32>() / n as f32;
        println!(
            "density ({name}) of {n} particles beside {} walls: mean {mean:.4}, worst |GPU − CPU|/CPU {worst:.2e}",
            case.boundary.len()
        );
        assert!(worst < 1e-6, "{name}: the GPU density is {worst:.2e} off the CPU's");
        // Interior particles near their ρ0 (800–1000 kg/m³), the free surface below.
        assert!(mean > 500.0 && mean < 1100.0, "{name}: mean density {mean} kg/m³");
    }
}

#[test]
fn sort_reorder_and_density_from_unsorted_particles_give_the_cpu_densities() {
    use sph_core::kernels::{CubicSpline, KernelPair};
    use sph_gpu::passes::density::{DensityInputs, DensityPass};
    use sph_gpu::passes::reorder::ReorderPass;
    let Some(ctx) = context() else { return };
    let (dx, h) = (0.01f32, 0.02f32);
    let kernels = KernelPair::Cubic(CubicSpline::new(h));
    let case = density_case(kernels, dx, h);
    let n = case.fluid.len();
    // The particles as a run would hold them: in no particular order.
    let shuffled: Vec<usize> = (0..n).map(|k| (k * 7919) % n).collect();
    let unsorted: Vec<[f32; 4]> = shuffled.iter().map(|&k| case.fluid[k]).collect();
    let unsorted_buffer = storage_from(ctx, "unsorted", &unsorted);
    let sort = CellSortPass::new(ctx, &case.grid, &unsorted_buffer, n as u32);
    let sorted = sph_gpu::buffers::storage::<[f32; 4]>(ctx, "sorted", n);
    let reorder = ReorderPass::new(ctx, &sort.order, &unsorted_buffer, &sorted, n as u32);
    let (boundary, boundary_start) =
        (storage_from(ctx, "boundary", &case.boundary), storage_from(ctx, "start", &case.boundary_cells.cell_start));
    let inputs = DensityInputs {
        fluid: &sorted,
        fluid_start: &sort.cell_start,
        boundary: &boundary,
        boundary_start: &boundary_start,
    };
    let density = DensityPass::new(ctx, &case.grid, &kernels, kernels.rest_number_density(dx), inputs, n as u32);
    run(ctx, |e| {
        sort.record(e);
        reorder.record(e);
        density.record(e);
    });
    let order: Vec<u32> = read_back(ctx, &sort.order, n).unwrap();
    let gpu: Vec<f32> = read_back(ctx, &density.density, n).unwrap();
    let positions: Vec<[f32; 4]> = read_back(ctx, &sorted, n).unwrap();
    let mut worst = 0.0f32;
    for k in 0..n {
        let original = shuffled[order[k] as usize];
        assert_eq!(positions[k], case.fluid[original], "sorted particle {k} is not the one the order names");
        worst = worst.max(((gpu[k] - case.cpu[original]) / case.cpu[original]).abs());
    }
    println!("sort → reorder → density of {n} shuffled particles: worst |GPU − CPU|/CPU {worst:.2e}");
    assert!(worst < 1e-6, "the GPU densities are {worst:.2e} off the CPU's");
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
    }
}
