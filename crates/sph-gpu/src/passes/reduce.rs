//! The largest value and the sum of a non-negative f32 buffer (`shaders/reduce.wgsl`): a tree
//! per block of 256, then one workgroup over the blocks. A step reads back these two numbers
//! (the density error's maximum and mean), never the particles.

use super::{WORKGROUP_SIZE, dispatch};
use crate::buffers::{storage, uniform};
use crate::context::{GpuContext, workgroups};

const SOURCE: &str = include_str!("../../../../shaders/reduce.wgsl");

#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct Params {
    n: u32,
    groups_x: u32,
    blocks: u32,
    _pad: u32,
}

/// The reduction of the first `n` values of a buffer.
pub struct ReducePass {
    blocks: wgpu::ComputePipeline,
    finish: wgpu::ComputePipeline,
    bind_blocks: wgpu::BindGroup,
    bind_finish: wgpu::BindGroup,
    groups: (u32, u32),
    _partial: wgpu::Buffer,
    /// (max, sum) as two f32.
    pub result: wgpu::Buffer,
}

impl ReducePass {
    /// The pass over `values[..n]`, all ≥ 0.
    pub fn new(ctx: &GpuContext, values: &wgpu::Buffer, n: u32) -> Self {
        let groups = workgroups(n, WORKGROUP_SIZE);
        let block_count = n.div_ceil(WORKGROUP_SIZE).max(1);
        let params = uniform(ctx, "reduce.params", &Params { n, groups_x: groups.0, blocks: block_count, _pad: 0 });
        let partial = storage::<[f32; 2]>(ctx, "reduce.partial", block_count as usize);
        let result = storage::<[f32; 2]>(ctx, "reduce.result", 1);
        let blocks = ctx.pipeline("reduce.blocks", SOURCE, "blocks");
        let finish = ctx.pipeline("reduce.finish", SOURCE, "finish");
        let bind_blocks = ctx.bind(&blocks, &[(0, &params), (1, values), (2, &partial)]);
        let bind_finish = ctx.bind(&finish, &[(0, &params), (2, &partial), (3, &result)]);
        Self { blocks, finish, bind_blocks, bind_finish, groups, _partial: partial, result }
    }

    /// Records the reduction.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        dispatch(encoder, "reduce.blocks", &self.blocks, &self.bind_blocks, self.groups);
        dispatch(encoder, "reduce.finish", &self.finish, &self.bind_finish, (1, 1));
    }
}
