//! The shapes of solids and fluid volumes, as scene files give them (`shape = { type = … }`),
//! with containment and bounds; [`super::sdf`] gives the curved ones their signed distance,
//! [`super::mesh`] the OBJ meshes.

use super::mesh::TriMesh;
use super::sdf::{LoadedMesh, Sdf};
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// A geometric shape; which shapes a fluid or a solid accepts is checked by validation.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Shape {
    /// Axis-aligned box.
    Box {
        /// Lower corner (m).
        min: [f32; 3],
        /// Upper corner (m).
        max: [f32; 3],
    },
    /// Sphere.
    Sphere {
        /// Centre (m).
        centre: [f32; 3],
        /// Radius (m).
        radius: f32,
    },
    /// Ellipsoid with semi-axes along x, y and z; as a solid with `inside = true`, a shell
    /// (an egg).
    Ellipsoid {
        /// Centre (m).
        centre: [f32; 3],
        /// Semi-axes along x, y, z (m).
        radii: [f32; 3],
    },
    /// Circular cylinder from `base` along `axis` (its length is the height); as a solid with
    /// `capped = false`, an open tube (a tap's nozzle).
    Cylinder {
        /// Centre of the base disc (m).
        base: [f32; 3],
        /// From the base centre to the top centre (m).
        axis: [f32; 3],
        /// Radius (m).
        radius: f32,
        /// Closed by two flat discs (default); false = the side wall only, open at both ends.
        #[serde(default = "default_true")]
        capped: bool,
    },
    /// A closed triangle mesh read from a Wavefront OBJ file (crate::geometry::mesh), scaled about the
    /// origin and then translated.
    Mesh {
        /// The OBJ file; relative paths are relative to the scene file.
        path: String,
        /// Uniform scale applied to the file's coordinates.
        #[serde(default = "default_scale")]
        scale: f32,
        /// Translation applied after scaling (m).
        #[serde(default)]
        translation: [f32; 3],
    },
    /// A finite rectangular piece of a plane (solids only).
    Plane {
        /// A point on the plane, the centre of the sampled rectangle (m).
        point: [f32; 3],
        /// Normal, pointing to the fluid side.
        normal: [f32; 3],
        /// Side lengths of the sampled rectangle (m).
        size: [f32; 2],
    },
}

impl Shape {
    /// True when `p` lies inside the shape; `mesh` is the loaded mesh of a mesh shape.
    pub fn contains(&self, p: Vec3, mesh: Option<&LoadedMesh>) -> bool {
        match self {
            Shape::Box { min, max } => p.cmpge((*min).into()).all() && p.cmple((*max).into()).all(),
            Shape::Sphere { centre, radius } => p.distance(Vec3::from(*centre)) < *radius,
            Shape::Ellipsoid { .. } | Shape::Cylinder { .. } => Sdf::of(self).is_some_and(|sdf| sdf.distance(p) < 0.0),
            Shape::Mesh { .. } => mesh.is_some_and(|m| m.query.contains(p)),
            Shape::Plane { .. } => false,
        }
    }

    /// The name used in scene files.
    pub fn type_name(&self) -> &'static str {
        match self {
            Shape::Box { .. } => "box",
            Shape::Sphere { .. } => "sphere",
            Shape::Ellipsoid { .. } => "ellipsoid",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Mesh { .. } => "mesh",
            Shape::Plane { .. } => "plane",
        }
    }
}

/// A half-space `(x − point)·normal ≥ 0`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HalfSpace {
    /// A point on the cutting plane (m).
    pub point: [f32; 3],
    /// Points into the kept side.
    pub normal: [f32; 3],
}

/// A solid as the boundary sampling and the wall guard see it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolidSurface<'a> {
    /// Its shape.
    pub shape: &'a Shape,
    /// For closed shapes: true = a container (fluid inside), false = an obstacle.
    pub inside: bool,
    /// Particle layers, growing away from the fluid side.
    pub layers: u32,
    /// Half-spaces that cut the sampled solid (only particles on each normal's side stay).
    pub keep: &'a [HalfSpace],
    /// Whether keyframes move it.
    pub moves: bool,
}

impl SolidSurface<'_> {
    /// True when a point of the sampled solid survives the `keep` cuts.
    pub fn keeps(&self, p: Vec3) -> bool {
        self.keep.iter().all(|h| (p - Vec3::from(h.point)).dot(Vec3::from(h.normal)) >= 0.0)
    }
}

/// Axis-aligned bounds of one shape (a mesh's from its file; an unreadable one has none).
pub fn shape_bounds(shape: &Shape) -> (Vec3, Vec3) {
    match shape {
        Shape::Ellipsoid { .. } | Shape::Cylinder { .. } => {
            let (_, lo, hi) = Sdf::of(shape).expect("an analytic shape").frame();
            (lo, hi)
        }
        Shape::Mesh { path, scale, translation } => match TriMesh::from_obj_file(std::path::Path::new(path)) {
            Ok(mesh) => mesh.transformed(*scale, Vec3::from(*translation)).bounds(),
            Err(_) => (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
        },
        Shape::Box { min, max } => (Vec3::from(*min), Vec3::from(*max)),
        Shape::Sphere { centre, radius } => {
            let c = Vec3::from(*centre);
            (c - Vec3::splat(*radius), c + Vec3::splat(*radius))
        }
        Shape::Plane { point, size, .. } => {
            let c = Vec3::from(*point);
            let r = Vec3::splat(0.5 * size[0].hypot(size[1]));
            (c - r, c + r)
        }
    }
}

fn default_true() -> bool {
    true
}

fn default_scale() -> f32 {
    1.0
}
