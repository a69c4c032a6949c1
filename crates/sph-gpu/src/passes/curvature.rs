//! The akinci2013 baseline's curvature term at x(t) (`shaders/curvature.wgsl`), the CPU's
//! `backend::cpu::forces::curvature`: the normals, then their differences added to the
//! non-pressure acceleration.

use super::{Pass, particle_source};
use crate::context::GpuContext;
use crate::state::DeviceState;

const SOURCE: &str = include_str!("../../../../shaders/curvature.wgsl");

/// Adds to `nonpressure` (after the viscosity pass).
pub struct CurvaturePass {
    normals: Pass,
    curvature: Pass,
}

impl CurvaturePass {
    /// None when the state has no normals buffer (the model has no curvature term).
    pub fn new(ctx: &GpuContext, s: &DeviceState) -> Option<Self> {
        let normals = s.normals.as_ref()?;
        let source = particle_source(SOURCE);
        let head = [(0, &s.grid), (1, &s.constants), (2, &s.fluid_start), (8, &s.x)];
        let compute = [head.as_slice(), &[(9, normals)]].concat();
        let add = [head.as_slice(), &[(4, &s.tables), (10, normals), (11, &s.nonpressure)]].concat();
        Some(Self {
            normals: Pass::new(ctx, "curvature.normals", &source, "compute_normals", &compute, s.groups),
            curvature: Pass::new(ctx, "curvature.add", &source, "add_curvature", &add, s.groups),
        })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.normals.record(encoder);
        self.curvature.record(encoder);
    }
}
