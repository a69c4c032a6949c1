//! # sph-mesh
//!
//! Liquid surfaces from sphrs particles: what a user of the paper looks at instead of particle
//! spheres. [`reconstruct`] turns one frame's fluid particles into one closed triangle mesh per
//! phase (egg white and yolk apart; a bubble's gas phase gives the bubble's film surface) with
//! splashsurf_lib, the SPH surface reconstruction of the SPlisHSPlasH group (an SPH density
//! field on a marching-cubes grid, thresholded at a fraction of the rest density);
//! [`mesh::TriangleMesh`] measures it (volume, closedness) and [`export`] writes it as binary
//! PLY or OBJ, which Blender, Houdini, MeshLab and ParaView open. docs/meshing.md says which
//! parameters are used and why.

pub mod export;
pub mod mesh;
pub mod reconstruct;

pub use export::MeshFormat;
pub use mesh::TriangleMesh;
pub use reconstruct::{MeshError, MeshSettings, PhaseSurface, reconstruct};
