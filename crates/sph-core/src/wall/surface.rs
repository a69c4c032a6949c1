//! Where a smooth wall is: the signed distance from a solid's surface (positive on the fluid
//! side) and the unit normal pointing to the fluid, per solid kind.
//!
//! A box container is its six faces, each its own flat slab, so a particle in a corner sees
//! every face within reach (the wedges behind two faces are then counted twice, a surplus
//! that keeps the corner's fluid slightly off it rather than packed into it). A plane is
//! flat within its rectangle; across the rim its terms fade with the smoothstep of the
//! in-plane distance over ±reach (one half at the rim itself, where half the kernel's disc
//! lies over the plate). Curved shapes use their signed distance and its gradient.

use crate::geometry::mesh::MeshQuery;
use crate::geometry::sdf::{LoadedMesh, Sdf};
use crate::geometry::shape::{Shape, SolidSurface};
use glam::Vec3;
use std::sync::Arc;

/// The surface of one smooth solid.
#[derive(Clone, Debug, PartialEq)]
pub enum WallGeometry {
    /// A rectangle: centre, fluid-side normal, in-plane axes and half sizes.
    Plane { point: Vec3, normal: Vec3, t1: Vec3, t2: Vec3, half: [f32; 2] },
    /// Fluid inside [min, max].
    BoxContainer { min: Vec3, max: Vec3 },
    /// Fluid outside [min, max].
    BoxObstacle { min: Vec3, max: Vec3 },
    /// A sphere; `inside`: the fluid is inside it.
    Sphere { centre: Vec3, radius: f32, inside: bool },
    /// An ellipsoid or cylinder by its signed distance; `inside`: the fluid is inside it.
    Analytic { sdf: Sdf, inside: bool },
    /// A closed mesh by its nearest point; `inside`: the fluid is inside it.
    Mesh { mesh: SharedMesh, inside: bool },
}

/// A mesh's query structure, shared with the mesh's loaded shape.
#[derive(Clone)]
pub struct SharedMesh(pub Arc<MeshQuery>);

impl std::fmt::Debug for SharedMesh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("SharedMesh")
    }
}

impl PartialEq for SharedMesh {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

/// The share of a wall present at in-plane distance `e` inside an edge (negative: beyond it):
/// the smoothstep over ±`width`, one half on the edge itself (a sharp cut for width 0).
#[inline]
pub fn rim(e: f32, width: f32) -> f32 {
    if width <= 0.0 {
        return if e >= 0.0 { 1.0 } else { 0.0 };
    }
    let s = ((e + width) / (2.0 * width)).clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// One surface within reach of a particle: distance (fluid side positive), fluid-side normal
/// and the fraction of the slab present (below 1 only across a plane's rim).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Touch {
    /// Signed distance (m).
    pub distance: f32,
    /// Unit normal towards the fluid.
    pub normal: Vec3,
    /// Share of the slab's terms.
    pub coverage: f32,
}

impl WallGeometry {
    /// The smooth geometry of a solid; `mesh` is the loaded mesh of a mesh shape (None for a
    /// mesh shape whose mesh is not given).
    pub fn of(solid: &SolidSurface<'_>, mesh: Option<&LoadedMesh>) -> Option<Self> {
        Some(match solid.shape {
            Shape::Plane { point, normal, size } => {
                let n = Vec3::from(*normal).normalize();
                let (t1, t2) = n.any_orthonormal_pair();
                WallGeometry::Plane { point: (*point).into(), normal: n, t1, t2, half: [size[0] * 0.5, size[1] * 0.5] }
            }
            Shape::Box { min, max } if solid.inside => {
                WallGeometry::BoxContainer { min: (*min).into(), max: (*max).into() }
            }
            Shape::Box { min, max } => WallGeometry::BoxObstacle { min: (*min).into(), max: (*max).into() },
            Shape::Sphere { centre, radius } => {
                WallGeometry::Sphere { centre: (*centre).into(), radius: *radius, inside: solid.inside }
            }
            Shape::Ellipsoid { .. } | Shape::Cylinder { .. } => {
                WallGeometry::Analytic { sdf: Sdf::of(solid.shape)?, inside: solid.inside }
            }
            Shape::Mesh { .. } => WallGeometry::Mesh { mesh: SharedMesh(mesh?.query.clone()), inside: solid.inside },
        })
    }

    /// Calls `touch` for each part of the surface within (−`behind`, `reach`) of `x`; a plane's
    /// rim fades over ±`fade`.
    #[inline]
    pub fn touches(&self, x: Vec3, behind: f32, reach: f32, fade: f32, mut touch: impl FnMut(Touch)) {
        let within = |d: f32| d > -behind && d < reach;
        let mut flat = |distance: f32, normal: Vec3| {
            if within(distance) {
                touch(Touch { distance, normal, coverage: 1.0 });
            }
        };
        match *self {
            WallGeometry::Plane { point, normal, t1, t2, half } => {
                let q = x - point;
                let distance = q.dot(normal);
                if within(distance) {
                    let coverage = rim(half[0] - q.dot(t1).abs(), fade) * rim(half[1] - q.dot(t2).abs(), fade);
                    if coverage > 0.0 {
                        touch(Touch { distance, normal, coverage });
                    }
                }
            }
            WallGeometry::BoxContainer { min, max } => {
                for a in 0..3 {
                    let mut n = Vec3::ZERO;
                    n[a] = 1.0;
                    flat(x[a] - min[a], n);
                    flat(max[a] - x[a], -n);
                }
            }
            WallGeometry::BoxObstacle { min, max } => {
                let centre = 0.5 * (min + max);
                let q = (x - centre).abs() - 0.5 * (max - min);
                let outside = q.max(Vec3::ZERO);
                let sign = (x - centre).signum();
                let (distance, normal) = if outside != Vec3::ZERO {
                    (outside.length(), (outside * sign).normalize())
                } else {
                    // Inside: the nearest face.
                    let a = if q.x >= q.y && q.x >= q.z {
                        0
                    } else if q.y >= q.z {
                        1
                    } else {
                        2
                    };
                    let mut n = Vec3::ZERO;
                    n[a] = sign[a];
                    (q[a], n)
                };
                flat(distance, normal);
            }
            WallGeometry::Sphere { centre, radius, inside } => {
                let q = x - centre;
                let r = q.length();
                let outward = if r > 0.0 { q / r } else { Vec3::Y };
                if inside { flat(radius - r, -outward) } else { flat(r - radius, outward) }
            }
            WallGeometry::Mesh { ref mesh, inside } => {
                let Some((foot, face_normal)) = mesh.0.closest_within(x, behind.max(reach)) else { return };
                let away = x - foot;
                let length = away.length();
                // Outside where the offset leaves along the feature's (pseudo-)normal.
                let outside = away.dot(face_normal) >= 0.0;
                let outward = if length > 1e-6 * reach {
                    if outside { away / length } else { -away / length }
                } else {
                    face_normal
                };
                let signed = if outside { length } else { -length };
                if inside { flat(-signed, -outward) } else { flat(signed, outward) }
            }
            WallGeometry::Analytic { sdf, inside } => {
                let d = sdf.distance(x);
                if !d.is_finite() {
                    return;
                }
                let distance = if inside { -d } else { d };
                if within(distance) {
                    // The step from the wall's own reach: the guard's window (`reach` < 0)
                    // would turn the difference round.
                    let normal = gradient(&sdf, x, reach.abs().max(fade) * 1e-3);
                    flat(distance, if inside { -normal } else { normal });
                }
            }
        }
    }
}

/// The unit gradient of `sdf` at `x` by central differences of step `e`.
fn gradient(sdf: &Sdf, x: Vec3, e: f32) -> Vec3 {
    let diff = |axis: Vec3| sdf.distance(x + axis * e) - sdf.distance(x - axis * e);
    let g = Vec3::new(diff(Vec3::X), diff(Vec3::Y), diff(Vec3::Z));
    g.try_normalize().unwrap_or(Vec3::Y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn touches(g: &WallGeometry, x: Vec3) -> Vec<Touch> {
        let mut out = Vec::new();
        g.touches(x, 0.1, 0.05, 0.05, |t| out.push(t));
        out
    }

    #[test]
    fn each_kind_reports_its_distance_and_fluid_side_normal() {
        let close = |a: Vec3, b: Vec3| (a - b).length() < 1e-4;
        let boxed = WallGeometry::BoxContainer { min: Vec3::ZERO, max: Vec3::ONE };
        // A corner sees three faces.
        let t = touches(&boxed, Vec3::splat(0.01));
        assert_eq!(t.len(), 3);
        assert!(t.iter().all(|t| (t.distance - 0.01).abs() < 1e-6));
        let obstacle = WallGeometry::BoxObstacle { min: Vec3::ZERO, max: Vec3::ONE };
        let t = touches(&obstacle, Vec3::new(0.5, 1.02, 0.5));
        assert!((t[0].distance - 0.02).abs() < 1e-6 && close(t[0].normal, Vec3::Y));
        let t = touches(&obstacle, Vec3::new(0.5, 0.99, 0.5));
        assert!((t[0].distance + 0.01).abs() < 1e-6 && close(t[0].normal, Vec3::Y));
        let ball = WallGeometry::Sphere { centre: Vec3::ZERO, radius: 1.0, inside: false };
        let t = touches(&ball, Vec3::new(0.0, 0.0, 1.03));
        assert!((t[0].distance - 0.03).abs() < 1e-6 && close(t[0].normal, Vec3::Z));
        let shell = WallGeometry::Analytic {
            sdf: Sdf::Ellipsoid { centre: Vec3::ZERO, radii: Vec3::new(1.0, 2.0, 1.0) },
            inside: true,
        };
        let t = touches(&shell, Vec3::new(0.0, 1.98, 0.0));
        assert!((t[0].distance - 0.02).abs() < 1e-4 && close(t[0].normal, -Vec3::Y), "{t:?}");
        // Farther than the reach: nothing.
        assert!(touches(&ball, Vec3::new(0.0, 0.0, 1.2)).is_empty());
    }

    #[test]
    fn a_mesh_reads_like_the_shape_it_approximates() {
        // A closed cube mesh as an obstacle: above its top face, the face's distance and normal.
        let dir = std::env::temp_dir().join(format!("sphrs-wall-mesh-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("cube.obj");
        let v = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n";
        let f = "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
        std::fs::write(&path, format!("{v}{f}")).unwrap();
        let shape = Shape::Mesh { path: path.to_string_lossy().into_owned(), scale: 1.0, translation: [0.0; 3] };
        let loaded = LoadedMesh::of(&shape).unwrap().unwrap();
        let solid = SolidSurface { shape: &shape, inside: false, layers: 2, keep: &[], moves: false };
        let g = WallGeometry::of(&solid, Some(&loaded)).unwrap();
        let t = touches(&g, Vec3::new(0.5, 1.03, 0.5));
        assert!((t[0].distance - 0.03).abs() < 1e-5 && (t[0].normal - Vec3::Y).length() < 1e-4, "{t:?}");
        let t = touches(&g, Vec3::new(0.5, 0.98, 0.5));
        assert!((t[0].distance + 0.02).abs() < 1e-5 && (t[0].normal - Vec3::Y).length() < 1e-4, "{t:?}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_plane_fades_across_its_rim() {
        let plane =
            WallGeometry::Plane { point: Vec3::ZERO, normal: Vec3::Y, t1: Vec3::X, t2: Vec3::Z, half: [0.5, 0.5] };
        let coverage = |x: f32| touches(&plane, Vec3::new(x, 0.01, 0.0)).first().map_or(0.0, |t| t.coverage);
        assert_eq!(coverage(0.0), 1.0);
        assert!((coverage(0.5) - 0.5).abs() < 1e-6);
        assert_eq!(coverage(0.56), 0.0);
        assert!(coverage(0.47) > 0.5 && coverage(0.47) < 1.0);
    }
}
