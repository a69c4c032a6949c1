//! PCISPH's prediction x* = x + Δt(v + Δt·a) with the accelerations so far
//! (`shaders/predict.wgsl`): at the loop's start and after each iteration's pressure force.

use super::Pass;
use crate::context::GpuContext;
use crate::state::DeviceState;

const SOURCE: &str = include_str!("../../../../shaders/predict.wgsl");

/// Writes `predicted`.
pub struct PredictPass(Pass);

impl PredictPass {
    pub fn new(ctx: &GpuContext, s: &DeviceState) -> Self {
        Self(Pass::particle(ctx, "predict", SOURCE, "main", s, &s.motion()))
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.0.record(encoder);
    }
}
