//! Frame export: binary PLY, VTK XML PolyData with a `.pvd` series, and the per-frame
//! stats log. Writers take a [`Snapshot`], the particle state in stable-id order.

pub mod output;
pub mod ply;
pub mod vtk;

/// Particle kinds as exported (`kind` property).
pub const KIND_FLUID: u8 = 0;
/// Boundary particle.
pub const KIND_BOUNDARY: u8 = 1;

/// The exported state of one frame, every array in stable-id order (fluid ids first, then
/// boundary ids when boundary particles are included).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Snapshot {
    /// Simulated time (s).
    pub time: f64,
    /// Positions (m).
    pub position: Vec<[f32; 3]>,
    /// Velocities (m/s); zero for boundary particles.
    pub velocity: Vec<[f32; 3]>,
    /// Density (kg/m³); the solid's rest density for boundary particles.
    pub density: Vec<f32>,
    /// Pressure (Pa); 0 for boundary particles.
    pub pressure: Vec<f32>,
    /// Stable particle id.
    pub id: Vec<u32>,
    /// Index into the scene's phase list.
    pub phase: Vec<u32>,
    /// [`KIND_FLUID`] or [`KIND_BOUNDARY`].
    pub kind: Vec<u8>,
}

impl Snapshot {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }
}
