//! The compute passes, one type per file beside its shader in `shaders/`, each with a test
//! against the CPU engine's function in `crates/sph-gpu/tests/`.

pub mod cell_sort;
pub mod density;
pub mod grid;
pub mod prefix_sum;
pub mod reduce;
pub mod reorder;

/// Invocations per workgroup of every pass (WebGPU's default limit).
pub const WORKGROUP_SIZE: u32 = 256;

/// Records one dispatch of `pipeline` with `bind_group` over `groups` (x, y).
pub(crate) fn dispatch(
    encoder: &mut wgpu::CommandEncoder,
    label: &str,
    pipeline: &wgpu::ComputePipeline,
    bind_group: &wgpu::BindGroup,
    groups: (u32, u32),
) {
    let mut pass =
        encoder.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some(label), timestamp_writes: None });
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, bind_group, &[]);
    pass.dispatch_workgroups(groups.0, groups.1, 1);
}
