//! The grid's counting sort on the GPU (`shaders/cell_sort.wgsl`): per particle its cell, the
//! cells' counts, their exclusive prefix sum (the cell ranges), the scatter into the ranges and
//! a sort of each range by particle index. It gives exactly what the CPU's
//! `sph_core::neighbours::grid::CellSort` gives for the same grid: `cell_start` and the stable
//! `order`, so a GPU step visits neighbours in the CPU's order.

use super::grid::{grid_buffer, with_grid};
use super::prefix_sum::PrefixSum;
use super::{WORKGROUP_SIZE, dispatch};
use crate::buffers::{storage, uniform};
use crate::context::{GpuContext, workgroups};
use sph_core::neighbours::grid::UniformGrid;

const SOURCE: &str = include_str!("../../../../shaders/cell_sort.wgsl");

/// The shader's `Params` uniform.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct Params {
    n: u32,
    groups_x: u32,
    n_cells: u32,
    cell_groups_x: u32,
}

/// The sort of up to `capacity` particles into the cells of one grid.
pub struct CellSortPass {
    count: wgpu::ComputePipeline,
    scatter: wgpu::ComputePipeline,
    order_cells: wgpu::ComputePipeline,
    groups: (u32, u32),
    cell_groups: (u32, u32),
    bind_count: wgpu::BindGroup,
    bind_scatter: wgpu::BindGroup,
    bind_order: wgpu::BindGroup,
    scan: PrefixSum,
    n_cells: u32,
    /// Per particle its cell.
    pub cell_of: wgpu::Buffer,
    /// Counts, then (after the scan) the first sorted particle of each cell; n_cells + 1.
    pub cell_start: wgpu::Buffer,
    cursor: wgpu::Buffer,
    /// order[k] = the particle that goes to sorted position k.
    pub order: wgpu::Buffer,
}

impl CellSortPass {
    /// The pass for `n` particles whose positions (xyz of `vec4<f32>`, 16 bytes each) are in
    /// `positions`, over `grid`.
    pub fn new(ctx: &GpuContext, grid: &UniformGrid, positions: &wgpu::Buffer, n: u32) -> Self {
        let cell_start = storage::<u32>(ctx, "cell_sort.cell_start", grid.cell_count() + 1);
        Self::with_ranges(ctx, grid, positions, n, cell_start)
    }

    /// The same, writing the cell ranges into `cell_start` (cells + 1 elements), a buffer the
    /// caller shares with the passes that read them.
    pub fn with_ranges(
        ctx: &GpuContext,
        grid: &UniformGrid,
        positions: &wgpu::Buffer,
        n: u32,
        cell_start: wgpu::Buffer,
    ) -> Self {
        let n_cells = grid.cell_count() as u32;
        let groups = workgroups(n, WORKGROUP_SIZE);
        let cell_groups = workgroups(n_cells, WORKGROUP_SIZE);
        let params = Params { n, groups_x: groups.0, n_cells, cell_groups_x: cell_groups.0 };
        let params = uniform(ctx, "cell_sort.params", &params);
        let grid_uniform = grid_buffer(ctx, grid);
        let source = with_grid(SOURCE);
        let cell_of = storage::<u32>(ctx, "cell_sort.cell_of", n as usize);
        let cursor = storage::<u32>(ctx, "cell_sort.cursor", n_cells as usize + 1);
        let order = storage::<u32>(ctx, "cell_sort.order", n as usize);
        let count = ctx.pipeline("cell_sort.count", &source, "count");
        let scatter = ctx.pipeline("cell_sort.scatter", &source, "scatter");
        let order_cells = ctx.pipeline("cell_sort.order_cells", &source, "order_cells");
        let (g, p) = ((0, &grid_uniform), (7, &params));
        let bind_count = ctx.bind(&count, &[g, p, (1, positions), (2, &cell_of), (3, &cell_start)]);
        let bind_scatter = ctx.bind(&scatter, &[p, (2, &cell_of), (4, &cursor), (5, &order)]);
        let bind_order = ctx.bind(&order_cells, &[p, (5, &order), (6, &cell_start)]);
        let scan = PrefixSum::new(ctx, &cell_start, n_cells + 1);
        Self {
            count,
            scatter,
            order_cells,
            groups,
            cell_groups,
            bind_count,
            bind_scatter,
            bind_order,
            scan,
            n_cells,
            cell_of,
            cell_start,
            cursor,
            order,
        }
    }

    /// Records the sort.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.clear_buffer(&self.cell_start, 0, None);
        dispatch(encoder, "cell_sort.count", &self.count, &self.bind_count, self.groups);
        self.scan.record(encoder);
        let bytes = (self.n_cells as u64 + 1) * 4;
        encoder.copy_buffer_to_buffer(&self.cell_start, 0, &self.cursor, 0, bytes);
        dispatch(encoder, "cell_sort.scatter", &self.scatter, &self.bind_scatter, self.groups);
        dispatch(encoder, "cell_sort.order_cells", &self.order_cells, &self.bind_order, self.cell_groups);
    }
}
