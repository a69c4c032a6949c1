//! PCISPH's pressure acceleration with the boundary's extrapolated pressure
//! (`shaders/pressure.wgsl`), the CPU's `backend::cpu::solver::pcisph`; also the wall's force
//! on each particle.

use super::Pass;
use crate::context::GpuContext;
use crate::state::DeviceState;

const SOURCE: &str = include_str!("../../../../shaders/pressure.wgsl");

/// Writes `pressure_accel` and `wall_force`.
pub struct PressurePass(Pass);

impl PressurePass {
    pub fn new(ctx: &GpuContext, s: &DeviceState) -> Self {
        Self(Pass::particle(
            ctx,
            "pressure",
            &super::with_solids(s, SOURCE),
            "main",
            s,
            &[(8, &s.x), (9, &s.solve), (11, &s.pressure_accel), (12, &s.wall_force)],
        ))
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.0.record(encoder);
    }
}
