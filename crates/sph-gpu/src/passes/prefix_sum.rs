//! The exclusive prefix sum of a u32 buffer (`shaders/prefix_sum.wgsl`), over as many levels as
//! its length needs: each level scans blocks of 256 and leaves the blocks' totals for the next,
//! whose scan is then added back. The grid's cell ranges come from it.

use super::{WORKGROUP_SIZE, dispatch};
use crate::buffers::{storage, uniform};
use crate::context::{GpuContext, workgroups};

const SOURCE: &str = include_str!("../../../../shaders/prefix_sum.wgsl");

/// The uniform of one level.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct Level {
    n: u32,
    groups_x: u32,
}

/// A prefix sum over a buffer of a fixed length, with its levels' buffers.
pub struct PrefixSum {
    scan: wgpu::ComputePipeline,
    add: wgpu::ComputePipeline,
    /// Per level: (scan bind group, add bind group, workgroups).
    levels: Vec<(wgpu::BindGroup, wgpu::BindGroup, (u32, u32))>,
    /// The block totals of each level (the data of the next).
    _sums: Vec<wgpu::Buffer>,
}

impl PrefixSum {
    /// The scan of the first `len` elements of `data`, in place.
    pub fn new(ctx: &GpuContext, data: &wgpu::Buffer, len: u32) -> Self {
        let scan = ctx.pipeline("prefix_sum.scan_blocks", SOURCE, "scan_blocks");
        let add = ctx.pipeline("prefix_sum.add_offsets", SOURCE, "add_offsets");
        let mut levels = Vec::new();
        let mut sums = Vec::new();
        let mut n = len;
        loop {
            let groups = workgroups(n, WORKGROUP_SIZE);
            let blocks = n.div_ceil(WORKGROUP_SIZE).max(1);
            let level = uniform(ctx, "prefix_sum.level", &Level { n, groups_x: groups.0 });
            let block_sums = storage::<u32>(ctx, "prefix_sum.sums", blocks as usize);
            let level_data = sums.last().unwrap_or(data);
            let bindings = [(0, level_data), (1, &block_sums), (2, &level)];
            levels.push((ctx.bind(&scan, &bindings), ctx.bind(&add, &bindings), groups));
            sums.push(block_sums);
            if blocks == 1 {
                break;
            }
            n = blocks;
        }
        Self { scan, add, levels, _sums: sums }
    }

    /// Records the scan: every level's blocks upwards, then the offsets back downwards.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        for (scan, _, groups) in &self.levels {
            dispatch(encoder, "prefix_sum.scan_blocks", &self.scan, scan, *groups);
        }
        // The top level is one block: its offsets are all 0.
        for (_, add, groups) in self.levels.iter().rev().skip(1) {
            dispatch(encoder, "prefix_sum.add_offsets", &self.add, add, *groups);
        }
    }
}
