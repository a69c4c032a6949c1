//! PCISPH's predicted density in its number-density form (`shaders/density.wgsl`): per fluid
//! particle m_i·(W(0) + Σ_j W_ij + Σ_b n0·V_b·W_ib), gathered over the grid cells within h of
//! it, with the fluid and the boundary particles each sorted by cell (a [`super::cell_sort`]).
//! The CPU computes the same sum from its neighbour lists
//! (`sph_core::backend::cpu::solver::pcisph`); the order of the additions differs, so the two
//! agree to rounding (the test asks 1e-6 relative).

use super::grid::{grid_buffer, with_grid};
use super::{WORKGROUP_SIZE, dispatch};
use crate::buffers::{storage, uniform};
use crate::context::{GpuContext, workgroups};
use sph_core::kernels::{Kernel, KernelPair};
use sph_core::neighbours::grid::UniformGrid;

const SOURCE: &str = include_str!("../../../../shaders/density.wgsl");

/// The shader's `Params` uniform.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct Params {
    n: u32,
    groups_x: u32,
    kernel: u32,
    h: f32,
    norm: f32,
    n0: f32,
}

/// What the density pass reads: each set sorted by the grid's cells, with its cell ranges.
pub struct DensityInputs<'a> {
    /// Fluid particles: xyz the position, w the particle's mass.
    pub fluid: &'a wgpu::Buffer,
    /// The fluid's `cell_start` (cells + 1).
    pub fluid_start: &'a wgpu::Buffer,
    /// Boundary particles: xyz the position, w the Akinci volume.
    pub boundary: &'a wgpu::Buffer,
    /// The boundary's `cell_start`.
    pub boundary_start: &'a wgpu::Buffer,
}

/// The density of `n` fluid particles.
pub struct DensityPass {
    pipeline: wgpu::ComputePipeline,
    bind: wgpu::BindGroup,
    groups: (u32, u32),
    /// ρ per sorted fluid particle (kg/m³).
    pub density: wgpu::Buffer,
}

impl DensityPass {
    /// The pass over `grid` (whose cells span at least h in `grid.reach()` cells) with the
    /// density kernel of `kernels` and rest number density `n0`.
    pub fn new(
        ctx: &GpuContext,
        grid: &UniformGrid,
        kernels: &KernelPair,
        n0: f32,
        inputs: DensityInputs<'_>,
        n: u32,
    ) -> Self {
        let (kernel, h, norm) = match kernels {
            KernelPair::Poly6Spiky { density, .. } => (0, density.support(), density.norm()),
            KernelPair::Cubic(k) => (1, k.support(), k.norm()),
        };
        let groups = workgroups(n, WORKGROUP_SIZE);
        let params = uniform(ctx, "density.params", &Params { n, groups_x: groups.0, kernel, h, norm, n0 });
        let density = storage::<f32>(ctx, "density", n as usize);
        let pipeline = ctx.pipeline("density", &with_grid(SOURCE), "main");
        let bind = ctx.bind(
            &pipeline,
            &[
                (0, &grid_buffer(ctx, grid)),
                (6, &params),
                (1, inputs.fluid),
                (2, inputs.fluid_start),
                (3, inputs.boundary),
                (4, inputs.boundary_start),
                (5, &density),
            ],
        );
        Self { pipeline, bind, groups, density }
    }

    /// Records the pass.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        dispatch(encoder, "density", &self.pipeline, &self.bind, self.groups);
    }
}
