//! Each particle's smooth-wall contacts at x(t), once per step after the cell sort
//! (`shaders/wall_contacts.wgsl`), the CPU's `SmoothWalls::update`: which walls are within
//! reach, at what distance, along which normal and with what coverage. The density, pressure,
//! interaction and viscosity passes read them (`shaders/smooth_walls.wgsl`).

use super::Pass;
use crate::context::GpuContext;
use crate::state::DeviceState;

const SOURCE: &str = include_str!("../../../../shaders/wall_contacts.wgsl");

/// Writes `contacts`.
pub struct WallContactsPass(Pass);

impl WallContactsPass {
    /// The pass of `s`, None when its solids are not smooth walls.
    pub fn new(ctx: &GpuContext, s: &DeviceState) -> Option<Self> {
        s.smooth_walls.then(|| {
            Self(Pass::particle(ctx, "wall contacts", &format!("{}\n{SOURCE}", super::WALLS), "main", s, &[(8, &s.x)]))
        })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.0.record(encoder);
    }
}
