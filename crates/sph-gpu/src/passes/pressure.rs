//! PCISPH's pressure acceleration with the boundary's extrapolated pressure
//! (`shaders/pressure.wgsl`), the CPU's `backend::cpu::solver::pcisph`; also the wall's force
//! on each particle.

use super::{Pass, particle_source};
use crate::context::GpuContext;
use crate::state::DeviceState;

const SOURCE: &str = include_str!("../../../../shaders/pressure.wgsl");

/// Writes `pressure_accel` and `wall_force`.
pub struct PressurePass(Pass);

impl PressurePass {
    pub fn new(ctx: &GpuContext, s: &DeviceState) -> Self {
        let bindings = [
            (0, &s.grid),
            (1, &s.constants),
            (2, &s.fluid_start),
            (3, &s.boundary_start),
            (4, &s.tables),
            (5, &s.control),
            (8, &s.x),
            (9, &s.solve),
            (10, &s.boundary),
            (11, &s.pressure_accel),
            (12, &s.wall_force),
        ];
        Self(Pass::new(ctx, "pressure", &particle_source(SOURCE), "main", &bindings, s.groups))
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.0.record(encoder);
    }
}
