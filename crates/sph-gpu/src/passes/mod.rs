//! The compute passes, one type per file beside its shader in `shaders/`. The passes of a step
//! read the shared header `shaders/sph.wgsl` (constants, phase and pair tables, kernels, the
//! walk over cells) after the grid's; [`crate::state::DeviceState`] owns the buffers they bind
//! and [`crate::step::StepPasses`] records them. `crates/sph-gpu/tests/` checks them against
//! the CPU engine.

pub mod cell_sort;
pub mod convergence;
pub mod curvature;
pub mod density;
pub mod grid;
pub mod guard;
pub mod integrate;
pub mod interaction;
pub mod predict;
pub mod prefix_sum;
pub mod pressure;
pub mod reduce;
pub mod reorder;
pub mod viscosity;
pub mod xsph;

use crate::context::GpuContext;
use crate::state::DeviceState;

const SPH_HEADER: &str = include_str!("../../../../shaders/sph.wgsl");
const SHAPES: &str = include_str!("../../../../shaders/shape_table.wgsl");
const WALLS: &str = include_str!("../../../../shaders/walls.wgsl");
const BOUNDARY_PARTICLES: &str = include_str!("../../../../shaders/boundary_particles.wgsl");
const SMOOTH_WALLS: &str = include_str!("../../../../shaders/smooth_walls.wgsl");

/// A particle pass's `body` after the grid header and the shared `shaders/sph.wgsl`.
pub(crate) fn particle_source(body: &str) -> String {
    grid::with_grid(&format!("{SPH_HEADER}\n{body}"))
}

/// `body` after the interaction shapes, the smooth walls' header and the solid terms of `s`:
/// on its smooth walls, or on its boundary particles.
pub(crate) fn with_solids(s: &DeviceState, body: &str) -> String {
    let solids = if s.smooth_walls { SMOOTH_WALLS } else { BOUNDARY_PARTICLES };
    format!("{SHAPES}\n{WALLS}\n{solids}\n{body}")
}

/// Invocations per workgroup of every pass (WebGPU's default limit).
pub const WORKGROUP_SIZE: u32 = 256;

/// One compute pipeline with its bind group and dispatch size: what most passes are.
pub struct Pass {
    label: &'static str,
    pipeline: wgpu::ComputePipeline,
    bind: wgpu::BindGroup,
    groups: (u32, u32),
}

impl Pass {
    /// `entry` of `source` bound to those of `bindings` it uses (offering more is fine: a
    /// pass offers the shared headers' buffers whole), dispatched over `groups`.
    pub fn new(
        ctx: &GpuContext,
        label: &'static str,
        source: &str,
        entry: &str,
        bindings: &[(u32, &wgpu::Buffer)],
        groups: (u32, u32),
    ) -> Self {
        let pipeline = ctx.pipeline(label, source, entry);
        let used = GpuContext::used_bindings(source, entry);
        let bindings: Vec<(u32, &wgpu::Buffer)> =
            bindings.iter().copied().filter(|(b, _)| used.as_ref().is_none_or(|u| u.contains(b))).collect();
        let bind = ctx.bind(&pipeline, &bindings);
        Self { label, pipeline, bind, groups }
    }

    /// A particle pass: `entry` of `body` after the shared headers, offered the state's header
    /// buffers (bindings 0–7) and `own` (8 on), one invocation per fluid particle.
    pub fn particle(
        ctx: &GpuContext,
        label: &'static str,
        body: &str,
        entry: &str,
        state: &DeviceState,
        own: &[(u32, &wgpu::Buffer)],
    ) -> Self {
        Self::new(ctx, label, &particle_source(body), entry, &[&state.header()[..], own].concat(), state.groups)
    }

    /// Records the dispatch.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        dispatch(encoder, self.label, &self.pipeline, &self.bind, self.groups);
    }
}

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
