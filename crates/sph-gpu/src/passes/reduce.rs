//! Reductions of a buffer (`shaders/reduce.wgsl`): the largest value and the sum of a
//! non-negative f32 buffer, or the sum of a `vec4<f32>` one; a tree per block of 256, then one
//! workgroup over the blocks. A step reads back these figures (the largest speed, the wall
//! force), never the particles.

use super::{Pass, WORKGROUP_SIZE};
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
    blocks: Pass,
    finish: Pass,
    _params: wgpu::Buffer,
    _partial: wgpu::Buffer,
    /// (max, sum) as two f32, or the vec4 sum.
    pub result: wgpu::Buffer,
}

impl ReducePass {
    /// (max, sum) of `values[..n]`, all ≥ 0.
    pub fn new(ctx: &GpuContext, values: &wgpu::Buffer, n: u32) -> Self {
        Self::build::<[f32; 2]>(ctx, values, n, ("blocks", "finish"), [1, 2, 3])
    }

    /// The sum of the `vec4<f32>` values `values[..n]`.
    pub fn vector_sum(ctx: &GpuContext, values: &wgpu::Buffer, n: u32) -> Self {
        Self::build::<[f32; 4]>(ctx, values, n, ("sum4_blocks", "sum4_finish"), [4, 5, 6])
    }

    fn build<T: bytemuck::Pod>(
        ctx: &GpuContext,
        values: &wgpu::Buffer,
        n: u32,
        (blocks_entry, finish_entry): (&str, &str),
        [b_values, b_partial, b_result]: [u32; 3],
    ) -> Self {
        let groups = workgroups(n, WORKGROUP_SIZE);
        let block_count = n.div_ceil(WORKGROUP_SIZE).max(1);
        let params = uniform(ctx, "reduce.params", &Params { n, groups_x: groups.0, blocks: block_count, _pad: 0 });
        let partial = storage::<T>(ctx, "reduce.partial", block_count as usize);
        let result = storage::<T>(ctx, "reduce.result", 1);
        let blocks = [(0, &params), (b_values, values), (b_partial, &partial)];
        let finish = [(0, &params), (b_partial, &partial), (b_result, &result)];
        Self {
            blocks: Pass::new(ctx, "reduce.blocks", SOURCE, blocks_entry, &blocks, groups),
            finish: Pass::new(ctx, "reduce.finish", SOURCE, finish_entry, &finish, (1, 1)),
            _params: params,
            _partial: partial,
            result,
        }
    }

    /// Records the reduction.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.blocks.record(encoder);
        self.finish.record(encoder);
    }
}
