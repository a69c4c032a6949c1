//! One PCISPH iteration's predicted density, pressure update and compression
//! (`shaders/density.wgsl`), the CPU's `backend::cpu::solver::pcisph` in its number-density
//! form: m_i·(W(0) + Σ_j W(|x*_ij|) + Σ_b n0·V_b·W(|x*_i − x_b|)) over the neighbours of x(t)
//! within h, gathered over the grid's cells (the CPU sums its h-lists; the order of the
//! additions differs, so the two agree to rounding).

use super::Pass;
use crate::context::GpuContext;
use crate::state::DeviceState;

const SOURCE: &str = include_str!("../../../../shaders/density.wgsl");

/// Writes `solve` (ρ, p, compression).
pub struct DensityPass(Pass);

impl DensityPass {
    pub fn new(ctx: &GpuContext, s: &DeviceState) -> Self {
        Self(Pass::particle(
            ctx,
            "density",
            &super::with_solids(s, SOURCE),
            "main",
            s,
            &[(8, &s.x), (9, &s.predicted), (11, &s.solve)],
        ))
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.0.record(encoder);
    }
}
