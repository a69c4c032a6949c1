//! The paper's pairwise interaction force at the predicted positions
//! (`shaders/interaction.wgsl` after `shaders/shape_table.wgsl`), the CPU's
//! `backend::cpu::forces::pairwise`: every model's shape, fluid–fluid and fluid–solid, from the
//! phase-pair table, gathered so that f_i←j = −f_j←i.

use super::Pass;
use crate::context::GpuContext;
use crate::state::DeviceState;

const SOURCE: &str = include_str!("../../../../shaders/interaction.wgsl");

/// Writes `interaction_accel`.
pub struct InteractionPass(Pass);

impl InteractionPass {
    pub fn new(ctx: &GpuContext, s: &DeviceState) -> Self {
        let own = [(8, &s.x), (9, &s.predicted), (12, &s.interaction_accel)];
        Self(Pass::particle(ctx, "interaction", &super::with_solids(s, SOURCE), "main", s, &own))
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.0.record(encoder);
    }
}
