//! A field put in a sort's order (`shaders/reorder.wgsl`): sorted[k] = unsorted[order[k]],
//! what the CPU's `FluidParticles::permute` does with a cell sort's order, for `vec4<f32>`
//! fields and for u32 ones (the ids).

use super::{Pass, WORKGROUP_SIZE};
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
    pass: Pass,
    _params: wgpu::Buffer,
}

impl ReorderPass {
    /// `sorted[k] = unsorted[order[k]]` for k < `n`, elements of `vec4<f32>`.
    pub fn new(ctx: &GpuContext, order: &wgpu::Buffer, unsorted: &wgpu::Buffer, sorted: &wgpu::Buffer, n: u32) -> Self {
        Self::build(ctx, "main", [1, 2, 3], order, unsorted, sorted, n)
    }

    /// The same for u32 elements.
    pub fn new_u32(
        ctx: &GpuContext,
        order: &wgpu::Buffer,
        unsorted: &wgpu::Buffer,
        sorted: &wgpu::Buffer,
        n: u32,
    ) -> Self {
        Self::build(ctx, "main_u32", [1, 4, 5], order, unsorted, sorted, n)
    }

    fn build(
        ctx: &GpuContext,
        entry: &str,
        [b_order, b_unsorted, b_sorted]: [u32; 3],
        order: &wgpu::Buffer,
        unsorted: &wgpu::Buffer,
        sorted: &wgpu::Buffer,
        n: u32,
    ) -> Self {
        let groups = workgroups(n, WORKGROUP_SIZE);
        let params = uniform(ctx, "reorder.params", &Params { n, groups_x: groups.0 });
        let bindings = [(0, &params), (b_order, order), (b_unsorted, unsorted), (b_sorted, sorted)];
        Self { pass: Pass::new(ctx, "reorder", SOURCE, entry, &bindings, groups), _params: params }
    }

    /// Records the pass.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.pass.record(encoder);
    }
}
