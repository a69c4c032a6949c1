//! PCISPH's prediction x* = x + Δt(v + Δt·a) with the accelerations so far
//! (`shaders/predict.wgsl`): at the loop's start and after each iteration's pressure force.

use super::{Pass, particle_source};
use crate::context::GpuContext;
use crate::state::DeviceState;

const SOURCE: &str = include_str!("../../../../shaders/predict.wgsl");

/// Writes `predicted`.
pub struct PredictPass(Pass);

impl PredictPass {
    pub fn new(ctx: &GpuContext, s: &DeviceState) -> Self {
        let bindings = [
            (1, &s.constants),
            (5, &s.control),
            (8, &s.x),
            (9, &s.v),
            (10, &s.nonpressure),
            (11, &s.pressure_accel),
            (12, &s.interaction_accel),
            (13, &s.predicted),
        ];
        Self(Pass::new(ctx, "predict", &particle_source(SOURCE), "main", &bindings, s.groups))
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.0.record(encoder);
    }
}
