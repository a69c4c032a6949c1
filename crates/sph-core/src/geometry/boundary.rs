//! Solid sampling into boundary particles and their Akinci et al. 2012 volumes.
//!
//! Boundary particles sit half a spacing behind the solid's surface, on the continuation of
//! the fluid lattice (whose particles sit half a spacing in front of it), so a fluid block
//! that fills a container exactly starts on one regular lattice with the walls. Further
//! layers go away from the fluid side.
//!
//! Volume (Akinci 2012, Eq. 4), capped at the fluid's rest volume:
//!
//!   V_b = 1 / max(Σ_k W(x_b − x_k), n0)    over boundary particles k (self included),
//!
//! and a fluid particle counts a boundary neighbour as ρ0_i·V_b of mass. Akinci's sum sees
//! only the solid's side, so on a wall sampled on the fluid lattice it is below n0 and the
//! uncapped volume over-weights the wall: the first fluid layer would read ≈ 5 % above ρ0 and
//! PCISPH would fire it off the wall in the first step. With the cap, a lattice wall completes
//! the fluid's neighbourhood exactly (with h = 2Δx one layer already does: the second layer
//! is 2Δx = h away from the first fluid layer), while an oversampled surface
//! (Σ > n0) keeps Akinci's correction.

use super::sdf::{LoadedMesh, Sdf};
use super::shape::{Shape, SolidSurface};
use crate::kernels::Kernel;
use crate::neighbours::grid::{CellSort, UniformGrid};
use glam::Vec3;
use rayon::prelude::*;

/// Samples one solid at spacing `dx`, appending positions to `out`; `mesh` is the loaded
/// mesh of a mesh shape. Points cut away by the solid's `keep` half-spaces are dropped.
pub fn sample_solid(solid: &SolidSurface<'_>, dx: f32, mesh: Option<&LoadedMesh>, out: &mut Vec<Vec3>) {
    let first = out.len();
    sample_shape(solid, dx, mesh, out);
    if !solid.keep.is_empty() {
        let mut k = first;
        for i in first..out.len() {
            if solid.keeps(out[i]) {
                out[k] = out[i];
                k += 1;
            }
        }
        out.truncate(k);
    }
}

fn sample_shape(solid: &SolidSurface<'_>, dx: f32, mesh: Option<&LoadedMesh>, out: &mut Vec<Vec3>) {
    let layers = solid.layers as i32;
    let thickness = solid.layers as f32 * dx;
    match solid.shape {
        Shape::Plane { point, normal, size } => {
            let n = Vec3::from(*normal).normalize();
            let (t1, t2) = n.any_orthonormal_pair();
            let c = Vec3::from(*point);
            let na = ((size[0] / dx).round() as i32).max(1);
            let nb = ((size[1] / dx).round() as i32).max(1);
            for l in 0..layers {
                for a in 0..na {
                    for b in 0..nb {
                        let u = (a as f32 + 0.5 - na as f32 * 0.5) * dx;
                        let v = (b as f32 + 0.5 - nb as f32 * 0.5) * dx;
                        out.push(c + t1 * u + t2 * v - n * ((l as f32 + 0.5) * dx));
                    }
                }
            }
        }
        Shape::Box { min, max } => {
            let (lo, hi) = (Vec3::from(*min), Vec3::from(*max));
            // Per-axis spacing close to dx that tiles the box exactly.
            let counts = ((hi - lo) / dx).round().as_ivec3().max(glam::IVec3::ONE);
            let step = (hi - lo) / counts.as_vec3();
            let at = |i: i32, j: i32, k: i32| lo + (glam::IVec3::new(i, j, k).as_vec3() + 0.5) * step;
            let inside_index = |i: i32, n: i32| (0..n).contains(&i);
            if solid.inside {
                // Container: the shell of lattice cells outside [lo, hi], `layers` thick.
                for k in -layers..counts.z + layers {
                    for j in -layers..counts.y + layers {
                        for i in -layers..counts.x + layers {
                            let interior =
                                inside_index(i, counts.x) && inside_index(j, counts.y) && inside_index(k, counts.z);
                            if !interior {
                                out.push(at(i, j, k));
                            }
                        }
                    }
                }
            } else {
                // Obstacle: the outer `layers` of lattice cells inside the box.
                for k in 0..counts.z {
                    for j in 0..counts.y {
                        for i in 0..counts.x {
                            let depth = [i, j, k, counts.x - 1 - i, counts.y - 1 - j, counts.z - 1 - k]
                                .into_iter()
                                .min()
                                .unwrap_or(0);
                            if depth < layers {
                                out.push(at(i, j, k));
                            }
                        }
                    }
                }
            }
        }
        Shape::Sphere { centre, radius } => {
            let c = Vec3::from(*centre);
            for l in 0..layers {
                let offset = (l as f32 + 0.5) * dx;
                let r = if solid.inside { radius + offset } else { radius - offset };
                if r <= 0.0 {
                    break;
                }
                fibonacci_sphere(c, r, dx, out);
            }
        }
        Shape::Ellipsoid { .. } | Shape::Cylinder { .. } => {
            let sdf = Sdf::of(solid.shape).expect("an analytic shape");
            let band = if solid.inside { (0.0, thickness) } else { (-thickness, 0.0) };
            sdf.sample(dx, band, thickness + dx, out);
        }
        Shape::Mesh { .. } => {
            let mesh = mesh.expect("the mesh of a mesh solid is loaded");
            super::mesh::sample_mesh_band(&mesh.query, mesh.bounds, dx, solid.layers, solid.inside, out);
        }
    }
}

/// Points on a sphere at about `dx` apart (Fibonacci lattice, N = round(4πr²/dx²)).
fn fibonacci_sphere(c: Vec3, r: f32, dx: f32, out: &mut Vec<Vec3>) {
    let n = ((4.0 * std::f32::consts::PI * r * r / (dx * dx)).round() as usize).max(1);
    let golden = std::f32::consts::PI * (3.0 - 5.0f32.sqrt());
    for i in 0..n {
        let z = 1.0 - 2.0 * (i as f32 + 0.5) / n as f32;
        let ring = (1.0 - z * z).max(0.0).sqrt();
        let phi = golden * i as f32;
        out.push(c + Vec3::new(ring * phi.cos(), z, ring * phi.sin()) * r);
    }
}

/// Capped Akinci 2012 volumes V_b = 1/max(Σ_k W_bk, n0) for boundary particles sorted by `cells`.
pub fn akinci_volumes<K: Kernel>(
    positions: &[Vec3],
    cells: &CellSort,
    grid: &UniformGrid,
    kernel: &K,
    rest_number_density: f32,
) -> Vec<f32> {
    let h2 = kernel.support() * kernel.support();
    positions
        .par_iter()
        .map(|&xb| {
            let mut sum = 0.0f32;
            cells.for_each_candidate(grid, xb, |k| {
                let d2 = (xb - positions[k]).length_squared();
                if d2 < h2 {
                    sum += kernel.value(d2.sqrt());
                }
            });
            1.0 / sum.max(rest_number_density)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::Poly6;

    fn solid(shape: &Shape, inside: bool, layers: u32) -> SolidSurface<'_> {
        SolidSurface { shape, inside, layers, keep: &[], moves: false }
    }

    #[test]
    fn box_container_is_a_closed_shell_on_the_fluid_lattice() {
        let dx = 0.1;
        let mut pts = Vec::new();
        sample_solid(&solid(&Shape::Box { min: [0.0; 3], max: [1.0, 0.5, 0.3] }, true, 2), dx, None, &mut pts);
        // (10+4)(5+4)(3+4) − 10·5·3 lattice cells.
        assert_eq!(pts.len(), 14 * 9 * 7 - 150);
        // Nearest boundary particle to the fluid corner particle (0.05, 0.05, 0.05) is one spacing away.
        let corner = Vec3::splat(0.05);
        let nearest = pts.iter().map(|p| (*p - corner).length()).fold(f32::MAX, f32::min);
        println!("box container: {} particles, nearest to the fluid corner {nearest:.4} m", pts.len());
        assert!((nearest - dx).abs() < 1e-5);
    }

    #[test]
    fn plane_layers_sit_behind_the_surface() {
        let dx = 0.05;
        let mut pts = Vec::new();
        let plane = Shape::Plane { point: [0.0, 1.0, 0.0], normal: [0.0, 2.0, 0.0], size: [1.0, 0.5] };
        sample_solid(&solid(&plane, false, 3), dx, None, &mut pts);
        assert_eq!(pts.len(), 20 * 10 * 3);
        let ys: Vec<f32> = pts.iter().map(|p| p.y).collect();
        let top = ys.iter().cloned().fold(f32::MIN, f32::max);
        let bottom = ys.iter().cloned().fold(f32::MAX, f32::min);
        assert!((top - (1.0 - 0.5 * dx)).abs() < 1e-5 && (bottom - (1.0 - 2.5 * dx)).abs() < 1e-5);
    }

    #[test]
    fn akinci_volumes_are_capped_at_the_lattice_volume() {
        // Deep inside a thick block Σ W = n0, and nowhere is a boundary particle heavier
        // than a fluid particle.
        let dx = 0.1f32;
        let h = 2.0 * dx;
        let mut pts = Vec::new();
        sample_solid(&solid(&Shape::Box { min: [0.0; 3], max: [1.2; 3] }, false, 8), dx, None, &mut pts);
        let lo = Vec3::splat(-0.5);
        let grid = UniformGrid::new(lo, Vec3::splat(2.0), h, 1);
        let mut cells = CellSort::default();
        cells.sort(&grid, &pts);
        let sorted: Vec<Vec3> = cells.order.iter().map(|&o| pts[o as usize]).collect();
        let kernel = Poly6::new(h);
        let n0 = crate::kernels::lattice_number_density(&kernel, dx);
        let vol = akinci_volumes(&sorted, &cells, &grid, &kernel, n0);
        let centre = sorted.iter().position(|p| (*p - Vec3::splat(0.65)).length() < 1e-4).unwrap();
        let corner = sorted.iter().position(|p| (*p - Vec3::splat(0.05)).length() < 1e-4).unwrap();
        println!("V_b·n0: centre {:.5}, corner {:.5}", vol[centre] * n0, vol[corner] * n0);
        assert!((vol[centre] * n0 - 1.0).abs() < 1e-4);
        assert!(vol.iter().all(|v| v * n0 <= 1.0 + 1e-5));
    }
}
