//! Symplectic Euler at the end of the pressure loop, and the step's completion
//! (`shaders/integrate.wgsl`): the largest speed and the wall force copied into `Control`, the
//! step marked integrated. Both run once, in whichever submission the loop stops.

use super::Pass;
use crate::context::GpuContext;
use crate::state::DeviceState;

const SOURCE: &str = include_str!("../../../../shaders/integrate.wgsl");

/// Integration into `predicted` (the moved positions) and `v`.
pub struct IntegratePass(Pass);

impl IntegratePass {
    pub fn new(ctx: &GpuContext, s: &DeviceState) -> Self {
        Self(Pass::particle(ctx, "integrate", SOURCE, "integrate", s, &s.motion()))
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
        let bindings = [&s.header()[..], &[(14, speed), (15, wall)]].concat();
        Self(Pass::new(ctx, "complete", &super::particle_source(SOURCE), "complete", &bindings, (1, 1)))
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.0.record(encoder);
    }
}
