//! Symplectic Euler at the end of the pressure loop, and the step's completion
//! (`shaders/integrate.wgsl`): the largest speed and the wall force copied into `Control`, the
//! step marked integrated. Both run once, in whichever submission the loop stops.

use super::{Pass, particle_source};
use crate::context::GpuContext;
use crate::state::DeviceState;

const SOURCE: &str = include_str!("../../../../shaders/integrate.wgsl");

/// Integration into `predicted` (the moved positions) and `v`.
pub struct IntegratePass(Pass);

impl IntegratePass {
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
        Self(Pass::new(ctx, "integrate", &particle_source(SOURCE), "integrate", &bindings, s.groups))
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.0.record(encoder);
    }
}

/// Copies the reduced speed and wall force into `Control` (one invocation).
pub struct CompletePass(Pass);

impl CompletePass {
    /// `speed` holds (max, sum) of |v|², `wall` the wall force's sum.
    pub fn new(ctx: &GpuContext, s: &DeviceState, speed: &wgpu::Buffer, wall: &wgpu::Buffer) -> Self {
        let bindings = [(5, &s.control), (14, speed), (15, wall)];
        Self(Pass::new(ctx, "complete", &particle_source(SOURCE), "complete", &bindings, (1, 1)))
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.0.record(encoder);
    }
}
