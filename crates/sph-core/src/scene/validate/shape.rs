//! The geometry of a `shape` table, shared by `[[fluid]]` and `[[solid]]`: finite values,
//! positive sizes, and a closed mesh.

use crate::scene::Shape;

/// The shape's problem, if any; `solid` admits a plane, which has no volume to fill.
pub(super) fn check_shape(shape: &Shape, solid: bool) -> Result<(), String> {
    let finite = |v: &[f32]| v.iter().all(|x| x.is_finite());
    match shape {
        Shape::Ellipsoid { centre, radii } => {
            if !(finite(centre) && radii.iter().all(|r| r.is_finite() && *r > 0.0)) {
                return Err(format!("ellipsoid needs a finite centre and three positive radii, got radii {radii:?}"));
            }
        }
        Shape::Cylinder { base, axis, radius, .. } => {
            if !(finite(base) && finite(axis) && glam::Vec3::from(*axis).length() > 0.0) {
                return Err(format!(
                    "cylinder needs a finite base and a non-zero axis (base to top), got axis {axis:?}"
                ));
            }
            if !(radius.is_finite() && *radius > 0.0) {
                return Err(format!("cylinder needs a positive radius, got {radius}"));
            }
        }
        Shape::Mesh { path, scale, translation } => {
            if !(scale.is_finite() && *scale > 0.0 && finite(translation)) {
                return Err(format!("mesh needs a positive scale and a finite translation, got scale {scale}"));
            }
            // Containers and fluid volumes need an inside, and a mesh solid's band is placed
            // by inside/outside queries too: every mesh must be closed.
            let mesh =
                crate::geometry::mesh::TriMesh::from_obj_file(std::path::Path::new(path)).map_err(|e| e.to_string())?;
            mesh.check_closed(path).map_err(|e| e.to_string())?;
        }
        Shape::Box { min, max } => {
            if !finite(min) || !finite(max) || (0..3).any(|a| max[a] <= min[a]) {
                return Err(format!("box needs finite min < max on every axis, got min {min:?} max {max:?}"));
            }
        }
        Shape::Sphere { centre, radius } => {
            if !(finite(centre) && radius.is_finite() && *radius > 0.0) {
                return Err(format!("sphere needs a finite centre and a positive radius, got radius {radius}"));
            }
        }
        Shape::Plane { point, normal, size } => {
            if !solid {
                return Err("a fluid cannot be a plane; use a box, sphere, ellipsoid, cylinder or mesh".into());
            }
            if !finite(point) || !finite(normal) || glam::Vec3::from(*normal).length() < 1e-6 {
                return Err("plane needs a finite point and a non-zero normal".into());
            }
            if !(size.iter().all(|s| s.is_finite() && *s > 0.0)) {
                return Err(format!("plane size must be two positive lengths in m, got {size:?}"));
            }
        }
    }
    Ok(())
}
