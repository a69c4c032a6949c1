//! The akinci2013 baseline's curvature term at x(t) (`shaders/curvature.wgsl`), the CPU's
//! `backend::cpu::forces::curvature`: the normals, then their differences added to the
//! non-pressure acceleration.

use super::Pass;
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
        let (compute, add) = ([(8, &s.x), (9, normals)], [(8, &s.x), (10, normals), (11, &s.nonpressure)]);
        Some(Self {
            normals: Pass::particle(ctx, "curvature.normals", SOURCE, "compute_normals", s, &compute),
            curvature: Pass::particle(ctx, "curvature.add", SOURCE, "add_curvature", s, &add),
        })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.normals.record(encoder);
        self.curvature.record(encoder);
    }
}
