//! Gravity, viscosity and wall friction at x(t) (`shaders/viscosity.wgsl`): the non-pressure
//! acceleration of the CPU's `backend::cpu::forces::viscosity`, before the pressure loop.

use super::{Pass, particle_source};
use crate::context::GpuContext;
use crate::state::DeviceState;

const SOURCE: &str = include_str!("../../../../shaders/viscosity.wgsl");

/// Writes `nonpressure`.
pub struct ViscosityPass(Pass);

impl ViscosityPass {
    pub fn new(ctx: &GpuContext, s: &DeviceState) -> Self {
        let bindings = [
            (0, &s.grid),
            (1, &s.constants),
            (2, &s.fluid_start),
            (3, &s.boundary_start),
            (4, &s.tables),
            (8, &s.x),
            (9, &s.v),
            (10, &s.boundary),
            (11, &s.boundary_phase),
            (12, &s.nonpressure),
        ];
        Self(Pass::new(ctx, "viscosity", &particle_source(SOURCE), "main", &bindings, s.groups))
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.0.record(encoder);
    }
}
