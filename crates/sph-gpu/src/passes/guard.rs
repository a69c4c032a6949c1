//! The wall guard and each particle's |v|² for the stability check (`shaders/guard.wgsl`),
//! the CPU's `geometry::collide::Collider::resolve` after integration (and XSPH), then the
//! curved and cut smooth walls' own guard; it writes the step's final positions and velocities.

use super::Pass;
use crate::context::GpuContext;
use crate::state::DeviceState;

const SOURCE: &str = include_str!("../../../../shaders/guard.wgsl");

/// Writes `x`, `v` and `speed2`; counts corrections in `Control`.
pub struct GuardPass(Pass);

impl GuardPass {
    pub fn new(ctx: &GpuContext, s: &DeviceState) -> Self {
        let mut own = vec![(8, &s.predicted), (9, &s.x), (10, &s.v), (12, &s.speed2), (16, &s.colliders)];
        let entry = match &s.smoothed {
            Some(smoothed) => {
                own.push((11, smoothed));
                "guard_smoothed"
            }
            None => "guard_direct",
        };
        Self(Pass::particle(ctx, "guard", &super::with_solids(s, SOURCE), entry, s, &own))
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.0.record(encoder);
    }
}
