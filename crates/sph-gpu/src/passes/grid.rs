//! The grid the neighbour passes share (`shaders/grid.wgsl`): its uniform, built from the CPU's
//! `UniformGrid`, and the shader header that finds a point's cell the way the CPU does, so that
//! every pass uses one cell function.

use crate::buffers::uniform;
use crate::context::GpuContext;
use sph_core::neighbours::grid::UniformGrid;

const HEADER: &str = include_str!("../../../../shaders/grid.wgsl");

/// The shader's `Grid` uniform (binding 0 of every shader that includes the header).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct GridUniform {
    origin: [f32; 3],
    inv_cell: f32,
    dims: [u32; 3],
    reach: u32,
}

/// The uniform buffer of `grid`.
pub fn grid_buffer(ctx: &GpuContext, grid: &UniformGrid) -> wgpu::Buffer {
    let dims = grid.dims();
    let value = GridUniform {
        origin: grid.origin().into(),
        inv_cell: grid.inv_cell(),
        dims: [dims.x as u32, dims.y as u32, dims.z as u32],
        reach: grid.reach() as u32,
    };
    uniform(ctx, "grid", &value)
}

/// `source` with the grid header before it.
pub fn with_grid(source: &str) -> String {
    format!("{HEADER}\n{source}")
}
