//! XSPH velocity smoothing after integration (`shaders/xsph.wgsl`), the CPU's
//! `backend::cpu::forces::xsph`.

use super::Pass;
use crate::context::GpuContext;
use crate::state::DeviceState;

const SOURCE: &str = include_str!("../../../../shaders/xsph.wgsl");

/// Writes `smoothed`, which the wall guard reads.
pub struct XsphPass(Pass);

impl XsphPass {
    /// None when the state has no `smoothed` buffer (XSPH off).
    pub fn new(ctx: &GpuContext, s: &DeviceState) -> Option<Self> {
        let smoothed = s.smoothed.as_ref()?;
        let own = [(8, &s.x), (9, &s.predicted), (10, &s.v), (11, smoothed)];
        Some(Self(Pass::particle(ctx, "xsph", SOURCE, "main", s, &own)))
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.0.record(encoder);
    }
}
