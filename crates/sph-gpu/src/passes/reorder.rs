//! A `vec4<f32>` field put in a sort's order (`shaders/reorder.wgsl`): sorted[k] =
//! unsorted[order[k]], what the CPU's `FluidParticles::permute` does with a cell sort's order.

use super::{WORKGROUP_SIZE, dispatch};
use crate::buffers::uniform;
use crate::context::{GpuContext, workgroups};

const SOURCE: &str = include_str!("../../../../shaders/reorder.wgsl");

#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct Params {
    n: u32,
    groups_x: u32,
}

/// The reorder of `n` elements of one buffer into another.
pub struct ReorderPass {
    pipeline: wgpu::ComputePipeline,
    bind: wgpu::BindGroup,
    groups: (u32, u32),
}

impl ReorderPass {
    /// `sorted[k] = unsorted[order[k]]` for k < `n`.
    pub fn new(ctx: &GpuContext, order: &wgpu::Buffer, unsorted: &wgpu::Buffer, sorted: &wgpu::Buffer, n: u32) -> Self {
        let groups = workgroups(n, WORKGROUP_SIZE);
        let params = uniform(ctx, "reorder.params", &Params { n, groups_x: groups.0 });
        let pipeline = ctx.pipeline("reorder", SOURCE, "main");
        let bind = ctx.bind(&pipeline, &[(0, &params), (1, order), (2, unsorted), (3, sorted)]);
        Self { pipeline, bind, groups }
    }

    /// Records the pass.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        dispatch(encoder, "reorder", &self.pipeline, &self.bind, self.groups);
    }
}
