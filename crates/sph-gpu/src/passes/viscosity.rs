//! Gravity, viscosity and wall friction at x(t) (`shaders/viscosity.wgsl`): the non-pressure
//! acceleration of the CPU's `backend::cpu::forces::viscosity`, before the pressure loop.

use super::Pass;
use crate::context::GpuContext;
use crate::state::DeviceState;

const SOURCE: &str = include_str!("../../../../shaders/viscosity.wgsl");

/// Writes `nonpressure`.
pub struct ViscosityPass(Pass);

impl ViscosityPass {
    pub fn new(ctx: &GpuContext, s: &DeviceState) -> Self {
        Self(Pass::particle(
            ctx,
            "viscosity",
            &super::with_solids(s, SOURCE),
            "main",
            s,
            &[(8, &s.x), (9, &s.v), (12, &s.nonpressure)],
        ))
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.0.record(encoder);
    }
}
