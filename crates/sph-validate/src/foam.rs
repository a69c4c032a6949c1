//! The geometry of a bubble cluster (Fig. 10 of the paper; docs/validation.md, "Popping
//! bubbles"): the films two bubbles share and the angles at which three films meet, against
//! Plateau's laws — a wall between two bubbles at the same pressure is flat, and three films
//! meet along a line at 120° each.
//!
//! A film between bubbles a and b is sampled by the particles of each that have a particle of
//! the other within `link`; a plane fitted to them (least squares: the covariance's smallest
//! eigenvector) gives its normal, oriented from a's centroid towards b's, and its flatness
//! (the RMS distance of its particles from the plane, and the radius of the sphere that fits
//! them). Where films ab, ac and bc all exist, the angle inside bubble a between its films ab
//! and ac is 180° less the angle between their outward normals; Plateau's 120° makes the three
//! angles equal.

use crate::Options;
use crate::analysis::fit_sphere;
use glam::{DMat3, DVec3, Vec3};

/// The film between two bubbles.
#[derive(Clone, Debug, PartialEq)]
pub struct Film {
    /// The two bubbles, by name.
    pub between: [String; 2],
    /// Particles that sample it.
    pub particles: usize,
    /// Unit normal of the fitted plane, from the first bubble towards the second.
    pub normal: DVec3,
    /// RMS distance of its particles from the plane (m).
    pub rms_from_plane: f64,
    /// Radius of the sphere fitted to its particles (m; ∞ when they are coplanar).
    pub curvature_radius: f64,
    /// Radius of the film's disc: the largest in-plane distance from its centre (m).
    pub extent: f64,
}

/// The angles inside three bubbles where their films meet.
#[derive(Clone, Debug, PartialEq)]
pub struct Junction {
    /// The bubbles.
    pub bubbles: [String; 3],
    /// The angle inside each (degrees), in the order of `bubbles`.
    pub angles_deg: [f64; 3],
}

/// Eigenvector of the smallest eigenvalue of a symmetric 3×3 matrix (cyclic Jacobi rotations).
fn smallest_eigenvector(m: DMat3) -> DVec3 {
    let mut a = m.to_cols_array_2d();
    let mut v = DMat3::IDENTITY.to_cols_array_2d();
    for _ in 0..50 {
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q].abs() < 1e-30 {
                continue;
            }
            let theta = 0.5 * (a[q][q] - a[p][p]) / a[p][q];
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let (c, s) = (1.0 / (t * t + 1.0).sqrt(), t / (t * t + 1.0).sqrt());
            for column in &mut a {
                let (akp, akq) = (column[p], column[q]);
                column[p] = c * akp - s * akq;
                column[q] = s * akp + c * akq;
            }
            let (column_p, column_q) = (a[p], a[q]);
            a[p] = std::array::from_fn(|k| c * column_p[k] - s * column_q[k]);
            a[q] = std::array::from_fn(|k| s * column_p[k] + c * column_q[k]);
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    let k = (0..3).min_by(|&i, &j| a[i][i].total_cmp(&a[j][j])).expect("three");
    DVec3::new(v[0][k], v[1][k], v[2][k]).normalize()
}

/// The film between bubbles `a` and `b` (their particles), or None when they do not touch
/// (fewer than 10 particles within `link` of the other).
pub fn film(names: [&str; 2], a: &[Vec3], b: &[Vec3], link: f64) -> Option<Film> {
    let near = |p: &Vec3, other: &[Vec3]| other.iter().any(|q| (p.as_dvec3() - q.as_dvec3()).length() < link);
    let points: Vec<DVec3> =
        a.iter().filter(|p| near(p, b)).chain(b.iter().filter(|p| near(p, a))).map(|p| p.as_dvec3()).collect();
    if points.len() < 10 {
        return None;
    }
    let centre = points.iter().copied().sum::<DVec3>() / points.len() as f64;
    let covariance = points.iter().fold(DMat3::ZERO, |m, p| {
        let d = *p - centre;
        m + DMat3::from_cols(d * d.x, d * d.y, d * d.z)
    });
    let mut normal = smallest_eigenvector(covariance);
    let mean = |s: &[Vec3]| s.iter().map(|p| p.as_dvec3()).sum::<DVec3>() / s.len() as f64;
    if normal.dot(mean(b) - mean(a)) < 0.0 {
        normal = -normal;
    }
    let distances: Vec<f64> = points.iter().map(|p| (*p - centre).dot(normal)).collect();
    let rms = (distances.iter().map(|d| d * d).sum::<f64>() / points.len() as f64).sqrt();
    let extent =
        points.iter().map(|p| ((*p - centre) - normal * (*p - centre).dot(normal)).length()).fold(0.0, f64::max);
    let as_f32: Vec<Vec3> = points.iter().map(|p| p.as_vec3()).collect();
    let curvature_radius = fit_sphere(&as_f32).map_or(f64::INFINITY, |s| s.radius);
    Some(Film {
        between: [names[0].to_owned(), names[1].to_owned()],
        particles: points.len(),
        normal,
        rms_from_plane: rms,
        curvature_radius,
        extent,
    })
}

/// Every film and every junction of three mutually touching bubbles.
pub fn cluster(bubbles: &[(String, Vec<Vec3>)], link: f64) -> (Vec<Film>, Vec<Junction>) {
    let n = bubbles.len();
    let mut films = Vec::new();
    let mut normal = vec![vec![None; n]; n];
    for i in 0..n {
        for j in i + 1..n {
            let names = [bubbles[i].0.as_str(), bubbles[j].0.as_str()];
            if let Some(f) = film(names, &bubbles[i].1, &bubbles[j].1, link) {
                normal[i][j] = Some(f.normal);
                normal[j][i] = Some(-f.normal);
                films.push(f);
            }
        }
    }
    let mut junctions = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                let inside = |a: usize, b: usize, c: usize| -> Option<f64> {
                    let (x, y) = (normal[a][b]?, normal[a][c]?);
                    Some(180.0 - x.dot(y).clamp(-1.0, 1.0).acos().to_degrees())
                };
                if let (Some(a), Some(b), Some(c)) = (inside(i, j, k), inside(j, i, k), inside(k, i, j)) {
                    let names = [i, j, k].map(|m| bubbles[m].0.clone());
                    junctions.push(Junction { bubbles: names, angles_deg: [a, b, c] });
                }
            }
        }
    }
    (films, junctions)
}

/// The cluster of scenes/popping_bubbles.toml (with `overrides`) at each of `times` (s): its
/// films and junctions, with the bubble radius for scale.
pub fn popping_bubbles(options: Options, overrides: &[&str], times: &[f64]) -> Vec<(f64, Vec<Film>, Vec<Junction>)> {
    let scene = crate::load_scene(&crate::shipped_scene("popping_bubbles"), overrides);
    let dx = scene.simulation.particle_spacing as f64;
    let mut sim = crate::start(scene, options.backend);
    let mut out = Vec::new();
    for &t in times {
        while sim.time() < t - 1e-9 {
            sim.advance_frame().unwrap_or_else(|e| panic!("popping bubbles: {e}"));
        }
        let fluid = sim.fluid();
        let bubbles: Vec<(String, Vec<Vec3>)> = sim
            .bubbles()
            .iter()
            .filter(|b| !b.popped)
            .map(|b| {
                let points = (0..fluid.len()).filter(|&k| fluid.body[k] == b.body).map(|k| fluid.position[k]).collect();
                (b.name.clone(), points)
            })
            .collect();
        let (films, junctions) = cluster(&bubbles, 1.5 * dx);
        out.push((sim.time(), films, junctions));
    }
    out
}

/// The Markdown tables of [`popping_bubbles`]' figures, with `radius` the bubbles' radius.
pub fn tables(figures: &[(f64, Vec<Film>, Vec<Junction>)], radius: f64, dx: f64) -> String {
    let mut s = String::new();
    for (t, films, junctions) in figures {
        s += &format!(
            "t = {t:.2} s: {} films, {} junctions\n\n| film | particles | RMS from plane (Δx) | curvature radius / bubble radius | disc radius (Δx) |\n|---|---|---|---|---|\n",
            films.len(),
            junctions.len()
        );
        for f in films {
            s += &format!(
                "| {}–{} | {} | {:.2} | {:.1} | {:.1} |\n",
                f.between[0],
                f.between[1],
                f.particles,
                f.rms_from_plane / dx,
                f.curvature_radius / radius,
                f.extent / dx
            );
        }
        s += "\n| junction | angles inside each bubble (°) | sum |\n|---|---|---|\n";
        for j in junctions {
            let [a, b, c] = j.angles_deg;
            s += &format!("| {} | {a:.1} / {b:.1} / {c:.1} | {:.1} |\n", j.bubbles.join("–"), a + b + c);
        }
        s += "\n";
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three half-planes at 120° about the z axis, sampled as two-sided films (points on
    /// either side of each): the junction reads 120° in each bubble, the films are flat.
    #[test]
    fn three_flat_films_at_120_degrees_read_as_such() {
        let dx = 0.01f32;
        // Bubble k fills the sector [120k°, 120(k+1)°) of a cylinder of radius 0.1, height 0.1.
        let mut bubbles: Vec<(String, Vec<Vec3>)> = (0..3).map(|k| (format!("b{k}"), Vec::new())).collect();
        for i in -10..=10 {
            for j in -10..=10 {
                for k in -5..=5 {
                    let p = Vec3::new(i as f32 * dx, j as f32 * dx, k as f32 * dx);
                    let r = (p.x * p.x + p.y * p.y).sqrt();
                    if !(1e-6..=0.1).contains(&r) {
                        continue;
                    }
                    let angle = p.y.atan2(p.x).to_degrees().rem_euclid(360.0);
                    bubbles[(angle / 120.0) as usize].1.push(p);
                }
            }
        }
        let (films, junctions) = cluster(&bubbles, 1.5 * dx as f64);
        assert_eq!(films.len(), 3);
        for f in &films {
            println!(
                "{:?}: rms {:.2}Δx, curvature radius {:.1} × its extent, {} particles",
                f.between,
                f.rms_from_plane / dx as f64,
                f.curvature_radius / f.extent,
                f.particles
            );
            // Two-sided sampling makes a band about ±1.5Δx thick, whatever the curvature.
            assert!(f.rms_from_plane < dx as f64, "{}", f.rms_from_plane);
            assert!(f.curvature_radius > 5.0 * f.extent, "flat: {}", f.curvature_radius);
        }
        let [a, b, c] = junctions[0].angles_deg;
        println!("angles {a:.1} {b:.1} {c:.1}");
        for x in [a, b, c] {
            // The lattice cut into sectors is ragged by a spacing at the junction: a few degrees.
            assert!((x - 120.0).abs() < 5.0, "{x}");
        }
    }

    #[test]
    fn the_smallest_eigenvector_of_a_diagonal_matrix_is_its_axis() {
        let v = smallest_eigenvector(DMat3::from_diagonal(DVec3::new(3.0, 0.5, 2.0)));
        assert!((v.abs() - DVec3::Y).length() < 1e-9, "{v}");
    }
}
