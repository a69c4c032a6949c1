//! Filling fluid volumes with particles: a simple-cubic lattice at spacing Δx, optionally
//! jittered.

use super::sdf::{LoadedMesh, Sdf};
use super::shape::Shape;
use crate::rng;
use glam::Vec3;

/// Appends the particle positions of one fluid volume of `shape` to `out`, each displaced at
/// random by up to `jitter`·Δx; `mesh` is the loaded mesh of a mesh shape.
pub fn fill_fluid(shape: &Shape, jitter: f32, dx: f32, seed: u64, mesh: Option<&LoadedMesh>, out: &mut Vec<Vec3>) {
    let first = out.len();
    match shape {
        Shape::Box { min, max } => {
            let (lo, hi) = (Vec3::from(*min), Vec3::from(*max));
            // Never denser than the rest spacing: a box 12.5Δx wide gets 12 particles, not 13
            // squeezed into it (4 % over rest density against a wall, which the first pressure
            // solve turns into a blow-up). The tolerance keeps exact multiples exact.
            let counts = ((hi - lo) / dx + Vec3::splat(1e-3)).floor().as_ivec3().max(glam::IVec3::ONE);
            // Centre the lattice in the box, so a box that is not a multiple of Δx keeps
            // equal margins.
            let start = lo + 0.5 * ((hi - lo) - counts.as_vec3() * dx) + Vec3::splat(0.5 * dx);
            for k in 0..counts.z {
                for j in 0..counts.y {
                    for i in 0..counts.x {
                        out.push(start + glam::IVec3::new(i, j, k).as_vec3() * dx);
                    }
                }
            }
        }
        Shape::Sphere { centre, radius } => {
            let c = Vec3::from(*centre);
            let reach = (radius / dx).ceil() as i32;
            for k in -reach..=reach {
                for j in -reach..=reach {
                    for i in -reach..=reach {
                        let p = c + glam::IVec3::new(i, j, k).as_vec3() * dx;
                        if (p - c).length() < *radius {
                            out.push(p);
                        }
                    }
                }
            }
        }
        Shape::Ellipsoid { .. } | Shape::Cylinder { .. } => {
            Sdf::of(shape).expect("an analytic shape").sample(dx, (f32::NEG_INFINITY, 0.0), 0.0, out);
        }
        Shape::Mesh { .. } => {
            let mesh = mesh.expect("the mesh of a mesh fluid is loaded");
            super::mesh::fill_mesh(&mesh.query, mesh.bounds, dx, out);
        }
        Shape::Plane { .. } => unreachable!("validation rejects plane fluids"),
    }
    if jitter > 0.0 {
        let mut state = seed;
        for p in &mut out[first..] {
            let r = Vec3::new(rng::unit(&mut state), rng::unit(&mut state), rng::unit(&mut state));
            *p += (r - 0.5) * (2.0 * jitter * dx);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_and_sphere_counts() {
        let mut pts = Vec::new();
        fill_fluid(&Shape::Box { min: [0.0; 3], max: [1.45, 2.9, 1.45] }, 0.0, 0.05, 1, None, &mut pts);
        assert_eq!(pts.len(), 29 * 58 * 29);
        // Not a multiple of Δx: 12.5 and 12.9 spacings hold 12, never more than fit.
        pts.clear();
        fill_fluid(&Shape::Box { min: [0.0; 3], max: [0.5, 0.516, 0.5] }, 0.0, 0.04, 1, None, &mut pts);
        assert_eq!(pts.len(), 12 * 12 * 12);
        let gap = pts.iter().map(|p| p.x.min(0.5 - p.x)).fold(f32::MAX, f32::min);
        assert!(gap >= 0.5 * 0.04 - 1e-6, "a particle sits {gap} m from a face");
        pts.clear();
        fill_fluid(&Shape::Sphere { centre: [0.0; 3], radius: 10.0 }, 0.0, 1.0, 1, None, &mut pts);
        let ideal = 4.0 / 3.0 * std::f32::consts::PI * 1000.0;
        println!("lattice sphere R = 10Δx: {} particles, volume/Δx³ = {ideal:.0}", pts.len());
        assert!((pts.len() as f32 / ideal - 1.0).abs() < 0.02);
    }
}
