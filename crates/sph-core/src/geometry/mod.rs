//! Geometry: the [`shape`]s scene files describe, their signed distances ([`sdf`]), closed
//! OBJ meshes ([`mesh`]), and what the simulator makes of them: boundary particles with
//! their Akinci volumes ([`boundary`]), fluid volumes filled with particles ([`fill`]) and
//! the wall guard's exact surfaces ([`collide`]).

pub mod boundary;
pub mod collide;
pub mod fill;
pub mod mesh;
pub mod sdf;
pub mod shape;

pub use shape::{HalfSpace, Shape, SolidSurface, shape_bounds};
