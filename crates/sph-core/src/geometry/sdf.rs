//! Signed distances (negative inside) of the curved analytic shapes, and the lattice they are
//! sampled on.
//!
//! Ellipsoids and cylinders are sampled by the same rule for fluids and solids: the points of
//! one simple-cubic lattice at spacing Δx, anchored at the shape's centre, whose signed
//! distance lies in a band. A fluid is the band (−∞, 0); a container wall `layers` thick is
//! (0, layers·Δx]; an obstacle's is [−layers·Δx, 0). Both sides use one lattice, so a fluid
//! filling a shell starts on a regular lattice with it. A band of the default two layers has
//! no gap a lattice particle could pass through (tested); one layer of an ellipsoid can have
//! single-point gaps where the distance estimate runs ahead of the true distance.

use super::mesh::{MeshError, MeshQuery, TriMesh};
use super::shape::Shape;
use glam::{IVec3, Vec3};

/// A mesh shape read, transformed, checked closed and indexed for queries.
pub struct LoadedMesh {
    /// Inside and distance queries (shared with a smooth wall of the mesh).
    pub query: std::sync::Arc<MeshQuery>,
    /// Bounds of the transformed mesh.
    pub bounds: (Vec3, Vec3),
}

impl LoadedMesh {
    /// Loads the mesh of a mesh shape (None for other shapes). Open meshes are errors: a
    /// container or fluid volume with a hole has no inside.
    pub fn of(shape: &Shape) -> Result<Option<Self>, MeshError> {
        let Shape::Mesh { path, scale, translation } = shape else {
            return Ok(None);
        };
        let mesh = TriMesh::from_obj_file(std::path::Path::new(path))?.transformed(*scale, Vec3::from(*translation));
        mesh.check_closed(path)?;
        Ok(Some(Self { bounds: mesh.bounds(), query: std::sync::Arc::new(MeshQuery::new(&mesh)) }))
    }
}

/// An analytic shape with a signed distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sdf {
    /// Centre and semi-axes.
    Ellipsoid { centre: Vec3, radii: Vec3 },
    /// Base centre, unit axis, height and radius; uncapped = the side wall only (a tube), whose
    /// distance is radial and defined between the end planes.
    Cylinder { base: Vec3, axis: Vec3, height: f32, radius: f32, capped: bool },
}

impl Sdf {
    /// The signed distance of an ellipsoid or cylinder shape; None for the others.
    pub fn of(shape: &Shape) -> Option<Self> {
        match shape {
            Shape::Ellipsoid { centre, radii } => {
                Some(Sdf::Ellipsoid { centre: (*centre).into(), radii: (*radii).into() })
            }
            Shape::Cylinder { base, axis, radius, capped } => {
                let axis = Vec3::from(*axis);
                Some(Sdf::Cylinder {
                    base: (*base).into(),
                    axis: axis.normalize(),
                    height: axis.length(),
                    radius: *radius,
                    capped: *capped,
                })
            }
            _ => None,
        }
    }

    /// Signed distance at `p` (negative inside). For an ellipsoid it is the first-order
    /// estimate k0(k0 − 1)/k1 with k0 = |p/r|, k1 = |p/r²| (exact on the surface and for a
    /// sphere, within a few per cent of the true distance near the surface of an egg-shaped
    /// one). An uncapped cylinder returns +∞ beyond its end planes.
    pub fn distance(&self, p: Vec3) -> f32 {
        match *self {
            Sdf::Ellipsoid { centre, radii } => {
                let q = p - centre;
                let k0 = (q / radii).length();
                let k1 = (q / (radii * radii)).length();
                if k1 > 0.0 { k0 * (k0 - 1.0) / k1 } else { -radii.min_element() }
            }
            Sdf::Cylinder { base, axis, height, radius, capped } => {
                let q = p - base;
                let t = q.dot(axis);
                let radial = (q - axis * t).length() - radius;
                if !capped {
                    return if (0.0..=height).contains(&t) { radial } else { f32::INFINITY };
                }
                let axial = (t - 0.5 * height).abs() - 0.5 * height;
                let outside = Vec3::new(radial.max(0.0), axial.max(0.0), 0.0).length();
                outside + radial.max(axial).min(0.0)
            }
        }
    }

    /// The lattice anchor (the shape's centre) and a box holding the shape.
    pub fn frame(&self) -> (Vec3, Vec3, Vec3) {
        match *self {
            Sdf::Ellipsoid { centre, radii } => (centre, centre - radii, centre + radii),
            Sdf::Cylinder { base, axis, height, radius, .. } => {
                let top = base + axis * height;
                // Each axis' extent of a disc of radius r with normal a is r·sqrt(1 − a_i²).
                let disc = radius * (Vec3::ONE - axis * axis).max(Vec3::ZERO).powf(0.5);
                (0.5 * (base + top), base.min(top) - disc, base.max(top) + disc)
            }
        }
    }

    /// Appends the lattice points (anchored at the shape's centre, spacing `dx`) with
    /// `band.0 < d ≤ band.1`, in lattice order, `pad` metres beyond the shape's box.
    pub fn sample(&self, dx: f32, band: (f32, f32), pad: f32, out: &mut Vec<Vec3>) {
        let (anchor, lo, hi) = self.frame();
        let first = ((lo - Vec3::splat(pad) - anchor) / dx).floor().as_ivec3();
        let last = ((hi + Vec3::splat(pad) - anchor) / dx).ceil().as_ivec3();
        for k in first.z..=last.z {
            for j in first.y..=last.y {
                for i in first.x..=last.x {
                    let p = anchor + IVec3::new(i, j, k).as_vec3() * dx;
                    let d = self.distance(p);
                    if d > band.0 && d <= band.1 {
                        out.push(p);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_match_the_closed_forms() {
        let sphere = Sdf::Ellipsoid { centre: Vec3::ONE, radii: Vec3::splat(2.0) };
        for p in [Vec3::new(4.0, 1.0, 1.0), Vec3::new(1.0, 1.5, 1.0), Vec3::new(-2.0, 5.0, 1.0)] {
            let exact = (p - Vec3::ONE).length() - 2.0;
            assert!((sphere.distance(p) - exact).abs() < 1e-5, "{p}");
        }
        // An egg (1.3 : 1): on the surface exactly 0, 2 % of a semi-axis off it within 5 %.
        let egg = Sdf::Ellipsoid { centre: Vec3::ZERO, radii: Vec3::new(1.3, 1.0, 1.0) };
        assert!(egg.distance(Vec3::new(1.3, 0.0, 0.0)).abs() < 1e-6 && egg.distance(Vec3::Y).abs() < 1e-6);
        let near = egg.distance(Vec3::new(0.0, 1.02, 0.0));
        println!("egg distance 0.02 above the pole: {near:.5}");
        assert!((near - 0.02).abs() < 0.001);
        let c = Sdf::of(&Shape::Cylinder { base: [0.0; 3], axis: [0.0, 2.0, 0.0], radius: 0.5, capped: true })
            .expect("a cylinder");
        assert!((c.distance(Vec3::new(1.0, 1.0, 0.0)) - 0.5).abs() < 1e-6);
        assert!((c.distance(Vec3::new(0.0, 2.5, 0.0)) - 0.5).abs() < 1e-6);
        assert!((c.distance(Vec3::new(0.0, 1.0, 0.0)) + 0.5).abs() < 1e-6);
        let tube = Sdf::of(&Shape::Cylinder { base: [0.0; 3], axis: [0.0, 2.0, 0.0], radius: 0.5, capped: false })
            .expect("a tube");
        assert!((tube.distance(Vec3::new(0.0, 1.0, 0.0)) + 0.5).abs() < 1e-6);
        assert_eq!(tube.distance(Vec3::new(0.0, 2.5, 0.0)), f32::INFINITY);
    }

    #[test]
    fn a_wall_band_is_closed_around_the_fluid_lattice() {
        // Every lattice neighbour of a fluid point is fluid or wall: nothing can leave through
        // a gap in a shell of the default two layers.
        let dx = 0.1;
        let s = Sdf::Ellipsoid { centre: Vec3::ZERO, radii: Vec3::new(1.3, 1.0, 0.9) };
        let (mut fluid, mut wall) = (Vec::new(), Vec::new());
        s.sample(dx, (f32::NEG_INFINITY, 0.0), dx, &mut fluid);
        s.sample(dx, (0.0, 2.0 * dx), 3.0 * dx, &mut wall);
        let key = |p: Vec3| (p / dx).round().as_ivec3();
        let known: std::collections::HashSet<IVec3> = fluid.iter().chain(&wall).map(|p| key(*p)).collect();
        let steps = [IVec3::X, IVec3::NEG_X, IVec3::Y, IVec3::NEG_Y, IVec3::Z, IVec3::NEG_Z];
        let leaks = fluid.iter().filter(|p| steps.iter().any(|s| !known.contains(&(key(**p) + *s)))).count();
        println!(
            "ellipsoid: {} fluid, {} wall points, {leaks} fluid points next to the outside",
            fluid.len(),
            wall.len()
        );
        assert_eq!(leaks, 0);
        let volume = 4.0 / 3.0 * std::f32::consts::PI * 1.3 * 0.9 / (dx * dx * dx);
        assert!((fluid.len() as f32 / volume - 1.0).abs() < 0.03);
    }
}
