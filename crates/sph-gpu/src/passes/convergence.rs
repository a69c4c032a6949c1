//! The PCISPH loop's stopping rule on the GPU (`shaders/convergence.wgsl`): the compressions'
//! maximum and mean reduced per iteration into the step's `Control` record, the loop marked
//! finished by the CPU's rule and stopped after that iteration's force and prediction.

use super::{Pass, WORKGROUP_SIZE, particle_source};
use crate::buffers::storage;
use crate::context::GpuContext;
use crate::state::DeviceState;

const SOURCE: &str = include_str!("../../../../shaders/convergence.wgsl");

/// The reduction after each iteration's density, and the stop after its prediction.
pub struct ConvergencePass {
    blocks: Pass,
    finish: Pass,
    close: Pass,
    _partial: wgpu::Buffer,
}

impl ConvergencePass {
    pub fn new(ctx: &GpuContext, s: &DeviceState) -> Self {
        let partial = storage::<[f32; 2]>(ctx, "convergence.partial", s.n.div_ceil(WORKGROUP_SIZE) as usize);
        let source = particle_source(SOURCE);
        let own = [&s.header()[..], &[(8, &s.solve), (9, &partial)]].concat();
        Self {
            blocks: Pass::new(ctx, "convergence.blocks", &source, "blocks", &own, s.groups),
            finish: Pass::new(ctx, "convergence.finish", &source, "finish", &own, (1, 1)),
            close: Pass::new(ctx, "convergence.close", &source, "close", &own, (1, 1)),
            _partial: partial,
        }
    }

    /// Records the reduction and the stopping rule (after the density pass).
    pub fn record_test(&self, encoder: &mut wgpu::CommandEncoder) {
        self.blocks.record(encoder);
        self.finish.record(encoder);
    }

    /// Records the stop (after the iteration's prediction).
    pub fn record_close(&self, encoder: &mut wgpu::CommandEncoder) {
        self.close.record(encoder);
    }
}
