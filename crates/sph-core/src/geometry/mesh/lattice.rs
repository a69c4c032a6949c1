//! Particles on the simulator's global lattice x = (i + ½)·Δx: fluid inside a mesh
//! ([`fill_mesh`]) and a band of boundary particles along its surface ([`sample_mesh_band`]).
//!
//! Asking [`MeshQuery::contains`] point by point would cast one ray per particle; instead each
//! lattice row shares one ray, whose crossings are sorted and swept along the row, which is what
//! makes a million points cost milliseconds. The sweep counts the crossings exactly as `contains`
//! does, and the band tests distance with the same f32 arithmetic as the distance queries, so the
//! fluid agrees with `contains` point for point and fluid and band leave no gap between them.
//! Rows run in parallel but are appended in lattice order, so the result does not depend on the
//! threads.

use super::MeshQuery;
use super::predicates::{box_distance2, closest_on_triangle};
use glam::Vec3;
use rayon::prelude::*;

/// The coordinate of lattice index `i` along one axis: (i + ½)·Δx in f32, the expression both
/// samplers use, so a point from one equals the same point from the other bit for bit.
pub fn lattice_coordinate(i: i64, dx: f32) -> f32 {
    (i as f32 + 0.5) * dx
}

/// Lattice coordinates along each axis within [lo, hi] (inclusive); None when the box is
/// empty or Δx is not positive and finite.
fn lattice_axes(lo: Vec3, hi: Vec3, dx: f32) -> Option<[Vec<f32>; 3]> {
    if !(dx > 0.0 && dx.is_finite() && lo.is_finite() && hi.is_finite()) || lo.cmpgt(hi).any() {
        return None;
    }
    Some(std::array::from_fn(|a| {
        // One index of slack on each side; the exact f32 comparison below decides.
        let first = (lo[a] as f64 / dx as f64 - 0.5).ceil() as i64 - 1;
        let last = (hi[a] as f64 / dx as f64 - 0.5).floor() as i64 + 1;
        (first..=last).map(|i| lattice_coordinate(i, dx)).filter(|&x| x >= lo[a] && x <= hi[a]).collect()
    }))
}

/// Runs `row(y, z, row_out)` for every lattice row (z outer, y inner) in parallel and
/// appends the rows to `out` in that order, so the result does not depend on the threads.
fn for_rows(axes: &[Vec<f32>; 3], out: &mut Vec<Vec3>, row: impl Fn(f32, f32, &mut Vec<Vec3>) + Sync) {
    let (ny, nz) = (axes[1].len(), axes[2].len());
    let rows: Vec<Vec<Vec3>> = (0..ny * nz)
        .into_par_iter()
        .map(|r| {
            let mut points = Vec::new();
            row(axes[1][r % ny], axes[2][r / ny], &mut points);
            points
        })
        .collect();
    out.reserve(rows.iter().map(Vec::len).sum());
    for points in rows {
        out.extend(points);
    }
}

/// Boundary particles for a mesh solid: lattice points whose signed distance d lies in
/// (0, layers·dx] when `fluid_inside` (a container: the particle band is outside the
/// surface) or in [−layers·dx, 0) otherwise (an obstacle: the band is inside). Appends to
/// out, in lattice order (z, then y, then x; deterministic).
///
/// `bounds` is the box of the solid, normally the mesh's own
/// [`TriMesh::bounds`](super::TriMesh::bounds): the band is sampled over it grown by layers·dx
/// on every side (a container's band lies outside the mesh's box), and never beyond the
/// query's box grown so (a larger box costs nothing). A smaller box clips the solid, e.g. to
/// leave out a part outside the domain. The side is [`MeshQuery::contains`]'s, which
/// [`fill_mesh`] uses too: a point exactly on the surface (d = 0) joins the band when
/// `contains` puts it on the band's side, so with layers ≥ 1 every lattice neighbour of a
/// fluid point is fluid or band.
pub fn sample_mesh_band(
    query: &MeshQuery,
    bounds: (Vec3, Vec3),
    dx: f32,
    layers: u32,
    fluid_inside: bool,
    out: &mut Vec<Vec3>,
) {
    let reach = layers as f32 * dx;
    if layers == 0 || query.tris.is_empty() {
        return;
    }
    let grow = Vec3::splat(reach);
    let lo = (bounds.0 - grow).max(query.lo - grow);
    let hi = (bounds.1 + grow).min(query.hi + grow);
    let Some(axes) = lattice_axes(lo, hi, dx) else { return };
    let reach2 = reach * reach;
    // The x window in which a triangle can be within reach, a little wide: the exact test
    // below decides, with the same f32 tests as `nearest`, so the band is exactly the points
    // with `distance_within(p, reach)` and the wrong side by `contains`.
    let slack = reach as f64 * (1.0 + 1e-4);
    for_rows(&axes, out, |y, z, points| {
        let mut near = query.row_candidates(y, z, reach);
        if near.is_empty() {
            return;
        }
        near.sort_unstable_by(|&a, &b| query.tris[a as usize].lo.x.total_cmp(&query.tris[b as usize].lo.x));
        let mut winding = RowWinding::new(query, y, z);
        let (mut next, mut active) = (0, Vec::new());
        for &x in &axes[0] {
            while next < near.len() && query.tris[near[next] as usize].lo.x as f64 - slack <= x as f64 {
                active.push(near[next]);
                next += 1;
            }
            active.retain(|&t| query.tris[t as usize].hi.x as f64 + slack >= x as f64);
            let p = Vec3::new(x, y, z);
            let within = active.iter().any(|&t| {
                let t = &query.tris[t as usize];
                box_distance2(p, t.lo, t.hi) <= reach2
                    && (p - closest_on_triangle(p, &t.v).0).length_squared() <= reach2
            });
            // Advanced for every x, so the sweep stays in step.
            let inside = winding.at(x) != 0 && query.in_box(p);
            if within && inside != fluid_inside {
                points.push(p);
            }
        }
    });
}

/// Fluid particles for a closed mesh volume: lattice points inside the mesh (exactly those
/// for which [`MeshQuery::contains`] holds) within `bounds` (inclusive). Appends in lattice
/// order (z, then y, then x).
///
/// Each lattice row shares one ray: its crossings are found once and the row's points are
/// classified by a sweep, which is what makes a million points cost milliseconds.
pub fn fill_mesh(query: &MeshQuery, bounds: (Vec3, Vec3), dx: f32, out: &mut Vec<Vec3>) {
    let Some(axes) = lattice_axes(bounds.0.max(query.lo), bounds.1.min(query.hi), dx) else { return };
    for_rows(&axes, out, |y, z, points| {
        let mut winding = RowWinding::new(query, y, z);
        if winding.crossings.is_empty() {
            return;
        }
        for &x in &axes[0] {
            if winding.at(x) != 0 {
                points.push(Vec3::new(x, y, z));
            }
        }
    });
}

/// The winding number along one lattice row, for x visited in increasing order: the
/// crossings of the row's ray, sorted, swept once.
struct RowWinding {
    crossings: Vec<(f64, i32)>,
    next: usize,
    winding: i32,
}

impl RowWinding {
    fn new(query: &MeshQuery, y: f32, z: f32) -> RowWinding {
        let mut crossings = Vec::new();
        query.for_each_crossing([y, z], |at, o| crossings.push((at, o)));
        crossings.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let winding = crossings.iter().map(|c| c.1).sum();
        RowWinding { crossings, next: 0, winding }
    }

    /// The winding at x: the crossings ahead (x < at), as [`MeshQuery::contains`] counts.
    fn at(&mut self, x: f32) -> i32 {
        while self.next < self.crossings.len() && self.crossings[self.next].0 <= x as f64 {
            self.winding -= self.crossings[self.next].1;
            self.next += 1;
        }
        self.winding
    }
}

#[cfg(test)]
mod tests {
    use super::super::TriMesh;
    use super::super::tests::{mesh_file, unit_cube};
    use super::*;
    use std::collections::{HashMap, HashSet};
    use std::time::Instant;

    /// One midpoint subdivision of a sphere mesh centred at the origin, back onto the sphere.
    fn subdivide_sphere(mesh: &TriMesh, radius: f32) -> TriMesh {
        let mut out = TriMesh { vertices: mesh.vertices.clone(), triangles: Vec::new() };
        let mut midpoints = HashMap::new();
        let mut mid = |out: &mut TriMesh, a: u32, b: u32| {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let m = (out.vertices[a as usize] + out.vertices[b as usize]).normalize() * radius;
                out.vertices.push(m);
                out.vertices.len() as u32 - 1
            })
        };
        for &[a, b, c] in &mesh.triangles {
            let (ab, bc, ca) = (mid(&mut out, a, b), mid(&mut out, b, c), mid(&mut out, c, a));
            out.triangles.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        out
    }

    #[test]
    fn jar_and_ball_fill_their_volume() {
        let dx = 0.005;
        for (name, analytic) in [
            ("jar.obj", std::f64::consts::PI * 0.1 * 0.1 * 0.2),
            ("ball.obj", 4.0 / 3.0 * std::f64::consts::PI * 0.05f64.powi(3)),
        ] {
            let mesh = mesh_file(name);
            assert_eq!(mesh.check_closed(name), Ok(()));
            let volume = mesh.volume();
            let query = MeshQuery::new(&mesh);
            let mut points = Vec::new();
            fill_mesh(&query, mesh.bounds(), dx, &mut points);
            let ideal = volume / (dx as f64).powi(3);
            let error = points.len() as f64 / ideal - 1.0;
            println!(
                "{name}: {} triangles, volume {volume:.6e} m³ (smooth shape {analytic:.6e}), dx = {dx}: {} particles, volume/dx³ = {ideal:.0}, {:+.2} %",
                mesh.triangles.len(),
                points.len(),
                100.0 * error
            );
            assert!(error.abs() < 0.02);
            assert!(points.iter().all(|&p| query.contains(p)));
        }
        let jar = mesh_file("jar.obj");
        assert!(jar.triangles.len() < 1000);
        assert_eq!(jar.bounds().0.y, 0.0);
        assert!((jar.bounds().1.y - 0.2).abs() < 1e-7);
    }

    #[test]
    fn cube_container_band_is_watertight() {
        let dx = 0.1;
        let cube = unit_cube();
        let query = MeshQuery::new(&cube);
        let mut band = Vec::new();
        // The mesh's own bounds, as the scene loader passes them: the band reaches beyond.
        let bounds = cube.bounds();
        sample_mesh_band(&query, bounds, dx, 2, true, &mut band);
        for &p in &band {
            let d = query.signed_distance_within(p, 1.0).unwrap_or(f32::NAN);
            assert!(d > 0.0 && d <= 0.2 + 1e-6, "{p}: {d}");
        }
        // 6 faces × 100 × 2 layers, 12 edges × 10 × 3 (offsets 0.05/0.05, 0.05/0.15, 0.15/0.05)
        // and 8 corners × 4 (0.15/0.15 is 0.21 away: out of the band).
        println!("cube container, dx = 0.1, 2 layers: {} band particles (expected 1592)", band.len());
        assert_eq!(band.len(), 1200 + 360 + 32);
        let mut again = Vec::new();
        sample_mesh_band(&query, bounds, dx, 2, true, &mut again);
        assert_eq!(again, band, "deterministic");
        // A smaller box clips the solid (here at x = 0.5), the band still reaching 2Δx beyond.
        let mut clipped = Vec::new();
        sample_mesh_band(&query, (Vec3::ZERO, Vec3::new(0.5, 1.0, 1.0)), dx, 2, true, &mut clipped);
        assert!(clipped.iter().all(|p| p.x < 0.7) && clipped.iter().all(|p| band.contains(p)));

        let mut fluid = Vec::new();
        fill_mesh(&query, bounds, dx, &mut fluid);
        assert_eq!(fluid.len(), 1000);
        let index = |p: Vec3| (p / dx - 0.5).round().as_ivec3();
        let band_set: HashSet<_> = band.iter().map(|&p| index(p)).collect();
        let fluid_set: HashSet<_> = fluid.iter().map(|&p| index(p)).collect();
        let mut leaks = 0;
        for &c in &fluid_set {
            for step in [glam::IVec3::X, glam::IVec3::Y, glam::IVec3::Z] {
                for n in [c + step, c - step] {
                    leaks += (!fluid_set.contains(&n) && !band_set.contains(&n)) as usize;
                }
            }
        }
        println!("neighbours of fluid points that are neither fluid nor band: {leaks}");
        assert_eq!(leaks, 0);

        // An obstacle: the band is inside, within 0.2 of a face: all but the inner 6³.
        let mut obstacle = Vec::new();
        sample_mesh_band(&query, bounds, dx, 2, false, &mut obstacle);
        println!("cube obstacle, dx = 0.1, 2 layers: {} band particles (expected 784)", obstacle.len());
        assert_eq!(obstacle.len(), 1000 - 216);
        assert!(
            obstacle.iter().all(|&p| query.signed_distance_within(p, 1.0).is_some_and(|d| (-0.2..0.0).contains(&d)))
        );
    }

    #[test]
    fn band_matches_its_definition() {
        // The row sweep in sample_mesh_band must pick exactly the points that
        // distance_within and contains pick one by one.
        for (name, dx) in [("jar.obj", 0.007), ("ball.obj", 0.0023)] {
            let mesh = mesh_file(name).transformed(1.3, Vec3::new(0.0123, -0.031, 0.007));
            let query = MeshQuery::new(&mesh);
            let (lo, hi) = mesh.bounds();
            for (layers, fluid_inside) in [(2, true), (3, false), (1, true)] {
                let reach = layers as f32 * dx;
                let mut band = Vec::new();
                let bounds = if fluid_inside { (lo, hi) } else { (lo - 1.0, hi + 1.0) };
                sample_mesh_band(&query, bounds, dx, layers, fluid_inside, &mut band);
                let axes = lattice_axes(lo - reach, hi + reach, dx).unwrap_or_default();
                let mut expected = Vec::new();
                for &z in &axes[2] {
                    for &y in &axes[1] {
                        for &x in &axes[0] {
                            let p = Vec3::new(x, y, z);
                            if query.distance_within(p, reach).is_some() && query.contains(p) != fluid_inside {
                                expected.push(p);
                            }
                        }
                    }
                }
                println!("{name}, dx = {dx}, {layers} layers, fluid inside {fluid_inside}: {} band points", band.len());
                assert_eq!(band, expected);
            }
        }
    }

    #[test]
    fn jar_band_encloses_its_fluid() {
        let dx = 0.005;
        let jar = mesh_file("jar.obj");
        let query = MeshQuery::new(&jar);
        let (lo, hi) = jar.bounds();
        let start = Instant::now();
        let mut band = Vec::new();
        sample_mesh_band(&query, (lo, hi), dx, 2, true, &mut band);
        let band_time = start.elapsed();
        let mut fluid = Vec::new();
        fill_mesh(&query, (lo, hi), dx, &mut fluid);
        let index = |p: Vec3| (p / dx - 0.5).round().as_ivec3();
        let solid: HashSet<_> = band.iter().chain(&fluid).map(|&p| index(p)).collect();
        let fluid_set: HashSet<_> = fluid.iter().map(|&p| index(p)).collect();
        let mut leaks = 0;
        for &c in &fluid_set {
            for step in [glam::IVec3::X, glam::IVec3::Y, glam::IVec3::Z] {
                leaks += !solid.contains(&(c + step)) as usize + !solid.contains(&(c - step)) as usize;
            }
        }
        println!(
            "jar.obj, dx = {dx}, 2 layers: {} band particles in {band_time:.2?}, {} fluid, {leaks} leaks",
            band.len(),
            fluid.len()
        );
        assert_eq!(leaks, 0);
    }

    #[test]
    fn fill_timing() {
        fn assert_sync<T: Sync + Send>() {}
        assert_sync::<MeshQuery>();
        let ball = mesh_file("ball.obj");
        let fine = subdivide_sphere(&ball, 0.05);
        assert!(fine.open_edges().is_empty());
        let dx = 0.001;
        for (name, mesh) in [("ball.obj", &ball), ("ball.obj subdivided", &fine)] {
            let start = Instant::now();
            let query = MeshQuery::new(mesh);
            let built = start.elapsed();
            let start = Instant::now();
            let mut points = Vec::new();
            fill_mesh(&query, mesh.bounds(), dx, &mut points);
            let filled = start.elapsed();
            let ideal = mesh.volume() / (dx as f64).powi(3);
            // The same lattice, one contains() per point.
            let (lo, hi) = mesh.bounds();
            let axes = lattice_axes(lo, hi, dx).unwrap_or_default();
            let lattice_points = axes.iter().map(Vec::len).product::<usize>();
            let start = Instant::now();
            let count: usize = (0..axes[2].len())
                .into_par_iter()
                .map(|k| {
                    let mut n = 0;
                    for &y in &axes[1] {
                        for &x in &axes[0] {
                            n += query.contains(Vec3::new(x, y, axes[2][k])) as usize;
                        }
                    }
                    n
                })
                .sum();
            let pointwise = start.elapsed();
            println!(
                "{name} ({} triangles), dx = {dx}: query built in {built:.2?}; fill_mesh {} particles (volume/dx³ = {ideal:.0}) in {filled:.2?}; {lattice_points} contains() calls in {pointwise:.2?} on {} threads",
                mesh.triangles.len(),
                points.len(),
                rayon::current_num_threads()
            );
            assert_eq!(count, points.len());
            let start = Instant::now();
            let mut band = Vec::new();
            sample_mesh_band(&query, (lo, hi), dx, 2, false, &mut band);
            println!("  sample_mesh_band, 2 layers: {} particles in {:.2?}", band.len(), start.elapsed());
        }
    }
}
