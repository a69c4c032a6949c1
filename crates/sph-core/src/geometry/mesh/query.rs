//! [`MeshQuery`]: a mesh prepared once for the questions the samplers ask many times, from many
//! threads: is a point inside, how far is the surface, where is its closest point and which way
//! does the surface face there.
//!
//! Inside means a non-zero winding number of a +x ray cast with the exact predicates, so that
//! fluid cannot leak through a wall at lattice points on edges and diagonals (see "Robust
//! inside test" in the [module documentation](super)). Distances search the bucket grid ring
//! by ring and stop at `max`, so band queries near the surface stay cheap. Normals at edges
//! and corners are the pseudo-normals of Bærentzen & Aanæs (2005), so a closest point on an
//! edge gets the normal of the surface around it rather than of whichever face came first.

use super::TriMesh;
use super::buckets::Buckets;
use super::predicates::{Feature, box_distance2, closest_on_triangle, orient2d, side};
use glam::{DVec3, Vec3};
use std::collections::HashMap;

/// A triangle prepared for distance queries.
pub(super) struct DistTri {
    pub(super) v: [Vec3; 3],
    ids: [u32; 3],
    pub(super) lo: Vec3,
    pub(super) hi: Vec3,
    normal: Vec3,
    edge_normals: [Vec3; 3],
}

/// A triangle prepared for the +x ray: its (y, z) projection, orientation and plane.
struct RayTri {
    uv: [[f32; 2]; 3],
    uv_lo: [f32; 2],
    uv_hi: [f32; 2],
    orientation: i32,
    a: DVec3,
    n: DVec3,
    x_lo: f64,
    x_hi: f64,
}

impl RayTri {
    /// Whether the perturbed ray through (u, v) + (ε, ε²) passes through the triangle.
    fn covers(&self, q: [f32; 2]) -> bool {
        let o = self.orientation;
        side(self.uv[0], self.uv[1], q) == o
            && side(self.uv[1], self.uv[2], q) == o
            && side(self.uv[2], self.uv[0], q) == o
    }

    /// Where the ray through (u, v) meets the triangle's plane; kept inside the triangle's x
    /// range, so a nearly edge-on triangle cannot throw the crossing far away.
    fn crossing_x(&self, q: [f32; 2]) -> f64 {
        let (u, v) = (q[0] as f64, q[1] as f64);
        let x = self.a.x - (self.n.y * (u - self.a.y) + self.n.z * (v - self.a.z)) / self.n.x;
        if x.is_finite() { x.clamp(self.x_lo, self.x_hi) } else { 0.5 * (self.x_lo + self.x_hi) }
    }
}

/// Accelerated queries over one mesh (build once, query from many threads: it is `Sync`).
///
/// Distances use a uniform grid of triangle bounding boxes searched in rings around the query
/// point, so a query within `max` of the surface visits only the cells within `max`. The
/// inside test uses a 2D grid of the triangles' (y, z) projections and the exact +x ray
/// described in the [module documentation](super). Normals face outward: when the mesh is
/// wound inward (negative volume) they are flipped.
pub struct MeshQuery {
    pub(super) lo: Vec3,
    pub(super) hi: Vec3,
    pub(super) tris: Vec<DistTri>,
    vertex_normals: Vec<Vec3>,
    grid: Buckets<3>,
    ray_tris: Vec<RayTri>,
    rays: Buckets<2>,
}

/// The nearest surface point found by [`MeshQuery::nearest`].
struct Nearest {
    d2: f32,
    tri: usize,
    point: Vec3,
    feature: Feature,
}

impl MeshQuery {
    /// Prepares `mesh` for queries. Triangles with an index out of range, a non-finite corner
    /// or no area are left out (a zero-area triangle of a closed mesh lies on its neighbours).
    pub fn new(mesh: &TriMesh) -> MeshQuery {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        let mut tris = Vec::new();
        let mut ray_tris = Vec::new();
        let mut face_normals = Vec::new();
        let mut volume = 0.0;
        for t in &mesh.triangles {
            let Some(v) = mesh.corners(t) else { continue };
            if !v.iter().all(|p| p.is_finite()) {
                continue;
            }
            let [a, b, c] = v.map(|p| p.as_dvec3());
            let n = (b - a).cross(c - a);
            if n == DVec3::ZERO {
                continue;
            }
            volume += a.dot(b.cross(c));
            let (tlo, thi) = (v[0].min(v[1]).min(v[2]), v[0].max(v[1]).max(v[2]));
            lo = lo.min(tlo);
            hi = hi.max(thi);
            let uv = v.map(|p| [p.y, p.z]);
            let orientation = orient2d(uv[0], uv[1], uv[2]);
            if orientation != 0 {
                ray_tris.push(RayTri {
                    uv,
                    uv_lo: [tlo.y, tlo.z],
                    uv_hi: [thi.y, thi.z],
                    orientation,
                    a,
                    n,
                    x_lo: tlo.x as f64,
                    x_hi: thi.x as f64,
                });
            }
            let unit = n.normalize();
            face_normals.push(unit);
            tris.push(DistTri { v, ids: *t, lo: tlo, hi: thi, normal: unit.as_vec3(), edge_normals: [Vec3::ZERO; 3] });
        }
        if tris.is_empty() {
            lo = Vec3::ZERO;
            hi = Vec3::ZERO;
        }
        let outward = if volume < 0.0 { -1.0 } else { 1.0 };

        // Pseudo-normals (Bærentzen & Aanæs 2005): at an edge the mean of the two faces', at a
        // vertex the faces' weighted by their angle there, so a closest point on an edge or a
        // corner gets the normal of the surface around it, not of whichever face came first.
        let mut edge_sums: HashMap<(u32, u32), DVec3> = HashMap::with_capacity(tris.len() * 2);
        let mut vertex_sums = vec![DVec3::ZERO; mesh.vertices.len()];
        for (t, n) in tris.iter().zip(&face_normals) {
            for e in 0..3 {
                let (a, b) = (t.ids[e], t.ids[(e + 1) % 3]);
                *edge_sums.entry((a.min(b), a.max(b))).or_insert(DVec3::ZERO) += *n;
                let p = t.v[e].as_dvec3();
                let (u, w) = (t.v[(e + 1) % 3].as_dvec3() - p, t.v[(e + 2) % 3].as_dvec3() - p);
                let angle = u.cross(w).length().atan2(u.dot(w));
                vertex_sums[t.ids[e] as usize] += angle * *n;
            }
        }
        let unit_or = |s: DVec3, fallback: DVec3| (outward * s.try_normalize().unwrap_or(fallback)).as_vec3();
        for (t, n) in tris.iter_mut().zip(&face_normals) {
            for e in 0..3 {
                let (a, b) = (t.ids[e], t.ids[(e + 1) % 3]);
                t.edge_normals[e] = unit_or(edge_sums[&(a.min(b), a.max(b))], *n);
            }
            t.normal = (outward * *n).as_vec3();
        }
        let vertex_normals = vertex_sums.into_iter().map(|s| unit_or(s, DVec3::ZERO)).collect();

        let boxes: Vec<([f32; 3], [f32; 3])> = tris.iter().map(|t| (t.lo.to_array(), t.hi.to_array())).collect();
        let grid =
            Buckets::build(&boxes, lo.to_array(), hi.to_array(), 8 * boxes.len(), (64 * boxes.len()).max(1 << 22));
        let boxes: Vec<([f32; 2], [f32; 2])> = ray_tris.iter().map(|t| (t.uv_lo, t.uv_hi)).collect();
        let rays = Buckets::build(&boxes, [lo.y, lo.z], [hi.y, hi.z], 4 * boxes.len(), (64 * boxes.len()).max(1 << 22));
        MeshQuery { lo, hi, tris, vertex_normals, grid, ray_tris, rays }
    }

    /// The box around the triangles used for queries.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        (self.lo, self.hi)
    }

    /// True when p is inside the closed mesh (any orientation; nested shells count by their
    /// winding, so a hollow ball's cavity is outside). Points exactly on the surface may go
    /// either way, but always the same way for the same point.
    pub fn contains(&self, p: Vec3) -> bool {
        if !self.in_box(p) {
            return false;
        }
        let x = p.x as f64;
        let mut winding = 0;
        self.for_each_crossing([p.y, p.z], |at, o| {
            if x < at {
                winding += o;
            }
        });
        winding != 0
    }

    pub(super) fn in_box(&self, p: Vec3) -> bool {
        p.cmpge(self.lo).all() && p.cmple(self.hi).all()
    }

    /// The triangles whose box comes within `reach` of the line through (·, y, z), once each.
    pub(super) fn row_candidates(&self, y: f32, z: f32, reach: f32) -> Vec<u32> {
        let g = &self.grid;
        let r = reach as f64 * (1.0 + 1e-4);
        let (j0, j1) = (g.cell(1, y as f64 - r), g.cell(1, y as f64 + r));
        let (k0, k1) = (g.cell(2, z as f64 - r), g.cell(2, z as f64 + r));
        let mut ids = Vec::new();
        for k in k0..=k1 {
            for j in j0..=j1 {
                for i in 0..g.dims[0] {
                    ids.extend_from_slice(g.bucket(g.index([i, j, k])));
                }
            }
        }
        ids.sort_unstable();
        ids.dedup();
        let reach2 = (r * r) as f32;
        ids.retain(|&t| {
            let t = &self.tris[t as usize];
            let (dy, dz) = ((t.lo.y - y).max(y - t.hi.y).max(0.0), (t.lo.z - z).max(z - t.hi.z).max(0.0));
            dy * dy + dz * dz <= reach2
        });
        ids
    }

    /// Calls `f(x, ±1)` for every triangle the +x ray through (y, z) = `q` passes through,
    /// with the x of the crossing and the sign of the triangle's normal's x.
    pub(super) fn for_each_crossing(&self, q: [f32; 2], mut f: impl FnMut(f64, i32)) {
        if self.ray_tris.is_empty() {
            return;
        }
        let index = self.rays.index([self.rays.cell(0, q[0] as f64), self.rays.cell(1, q[1] as f64)]);
        for &id in self.rays.bucket(index) {
            let t = &self.ray_tris[id as usize];
            // The perturbed point lies in the triangle only if q is in its closed box.
            if q[0] < t.uv_lo[0] || q[0] > t.uv_hi[0] || q[1] < t.uv_lo[1] || q[1] > t.uv_hi[1] {
                continue;
            }
            if t.covers(q) {
                f(t.crossing_x(q), t.orientation);
            }
        }
    }

    /// The nearest surface point within `max` (inclusive), searched ring by ring around p's
    /// cell and stopped once the next ring lies farther than the best so far.
    fn nearest(&self, p: Vec3, max: f32) -> Option<Nearest> {
        if self.tris.is_empty() || !p.is_finite() || max.is_nan() || max < 0.0 {
            return None;
        }
        let mut limit2 = max * max;
        if box_distance2(p, self.lo, self.hi) > limit2 {
            return None;
        }
        let g = &self.grid;
        let h = 1.0 / g.inv_h[0];
        let centre: [i64; 3] = std::array::from_fn(|a| {
            ((p[a] as f64 - g.origin[a]) * g.inv_h[a]).floor().clamp(-(1i64 << 40) as f64, (1i64 << 40) as f64) as i64
        });
        let mut best: Option<Nearest> = None;
        let mut r: i64 = 0;
        loop {
            let radius = limit2.sqrt() as f64 * (1.0 + 1e-6);
            let range: [(i64, i64); 3] = std::array::from_fn(|a| {
                (g.cell(a, p[a] as f64 - radius) as i64, g.cell(a, p[a] as f64 + radius) as i64)
            });
            // Rings nearer than `start` miss the range, rings beyond `reach` lie outside it.
            let start = (0..3).map(|a| (range[a].0 - centre[a]).max(centre[a] - range[a].1).max(0)).max().unwrap_or(0);
            let reach = (0..3).map(|a| (centre[a] - range[a].0).max(range[a].1 - centre[a])).max().unwrap_or(0);
            r = r.max(start);
            if r > reach {
                break;
            }
            if r >= 1 {
                // Cells in ring r lie at least (r − 1) cells away (less a rounding margin).
                let gap = ((r - 1) as f64 * h * (1.0 - 1e-6)) as f32;
                if gap * gap > limit2 {
                    break;
                }
            }
            let mut visit = |i: i64, j: i64, k: i64| {
                for &id in g.bucket(g.index([i as usize, j as usize, k as usize])) {
                    let t = &self.tris[id as usize];
                    if box_distance2(p, t.lo, t.hi) > limit2 {
                        continue;
                    }
                    let (point, feature) = closest_on_triangle(p, &t.v);
                    let d2 = (p - point).length_squared();
                    if d2 < limit2 || (best.is_none() && d2 <= limit2) {
                        limit2 = d2;
                        best = Some(Nearest { d2, tri: id as usize, point, feature });
                    }
                }
            };
            let [ci, cj, ck] = centre;
            for k in (ck - r).max(range[2].0)..=(ck + r).min(range[2].1) {
                for j in (cj - r).max(range[1].0)..=(cj + r).min(range[1].1) {
                    if (k - ck).abs() == r || (j - cj).abs() == r {
                        for i in (ci - r).max(range[0].0)..=(ci + r).min(range[0].1) {
                            visit(i, j, k);
                        }
                    } else {
                        for i in [ci - r, ci + r] {
                            if i >= range[0].0 && i <= range[0].1 {
                                visit(i, j, k);
                            }
                        }
                    }
                }
            }
            r += 1;
        }
        best
    }

    /// Unsigned distance to the nearest point on the surface, or None when it is farther than
    /// `max` (so band queries are cheap: only triangles in grid cells within `max` are
    /// visited). `f32::INFINITY` finds the nearest point anywhere.
    pub fn distance_within(&self, p: Vec3, max: f32) -> Option<f32> {
        self.nearest(p, max).map(|n| n.d2.sqrt())
    }

    /// Signed distance (negative inside, by [`contains`](Self::contains)) when |d| <= max,
    /// else None.
    pub fn signed_distance_within(&self, p: Vec3, max: f32) -> Option<f32> {
        let d = self.distance_within(p, max)?;
        Some(if self.contains(p) { -d } else { d })
    }

    /// Closest point on the surface and the outward unit normal there (of the closest
    /// triangle, or angle-weighted at edges and vertices), when within `max`.
    pub fn closest_within(&self, p: Vec3, max: f32) -> Option<(Vec3, Vec3)> {
        let n = self.nearest(p, max)?;
        let t = &self.tris[n.tri];
        let normal = match n.feature {
            Feature::Face => t.normal,
            Feature::Edge(e) => t.edge_normals[e],
            Feature::Vertex(v) => self.vertex_normals[t.ids[v] as usize],
        };
        Some((n.point, if normal == Vec3::ZERO { t.normal } else { normal }))
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{mesh_file, unit_cube};
    use super::super::{fill_mesh, lattice_coordinate};
    use super::*;

    /// The lattice points (i + ½)·dx for i in `range` on every axis, z outer.
    fn lattice(range: std::ops::Range<i64>, dx: f32) -> Vec<Vec3> {
        let mut points = Vec::new();
        for k in range.clone() {
            for j in range.clone() {
                for i in range.clone() {
                    points.push(Vec3::new(
                        lattice_coordinate(i, dx),
                        lattice_coordinate(j, dx),
                        lattice_coordinate(k, dx),
                    ));
                }
            }
        }
        points
    }

    #[test]
    fn cube_lattice_inside_is_exact() {
        // Points at (i + ½)·0.1 lie exactly on the lines of the faces' diagonals (y = z,
        // y = 1 − z, ...) and rays along x run through them: each must count once.
        let cube = unit_cube();
        let query = MeshQuery::new(&cube);
        let points = lattice(-3..13, 0.1);
        let inside: Vec<Vec3> = points.iter().copied().filter(|&p| query.contains(p)).collect();
        println!("unit cube, dx = 0.1: {} of {} lattice points inside", inside.len(), points.len());
        assert_eq!(inside.len(), 1000);
        assert!(inside.iter().all(|p| p.cmpgt(Vec3::ZERO).all() && p.cmplt(Vec3::ONE).all()));
        let mut filled = Vec::new();
        fill_mesh(&query, (Vec3::splat(-1.0), Vec3::splat(2.0)), 0.1, &mut filled);
        assert_eq!(filled, inside, "fill_mesh agrees with contains, in lattice order");

        // The same cube mirrored, shifted and wound inward: still 1000.
        let mut inverted = cube.transformed(1.0, Vec3::new(-0.5, 0.2, 0.3));
        for t in &mut inverted.triangles {
            t.swap(0, 1);
        }
        let query = MeshQuery::new(&inverted);
        let count = lattice(-10..20, 0.1).into_iter().filter(|&p| query.contains(p)).count();
        assert_eq!(count, 1000);
    }

    #[test]
    fn rays_through_vertices_and_edges_count_once() {
        // An octahedron |x| + |y| + |z| ≤ 1: rays along x at y = z = 0 run through two
        // vertices, and rays at y = 0 or z = 0 along edges. Multiples of 0.25 are exact.
        let vertices = vec![Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
        let mut triangles = Vec::new();
        for (x, y, z) in [(0, 2, 4), (0, 4, 3), (0, 3, 5), (0, 5, 2), (1, 4, 2), (1, 3, 4), (1, 5, 3), (1, 2, 5)] {
            triangles.push([x, y, z]);
        }
        let octahedron = TriMesh { vertices, triangles };
        assert!(octahedron.open_edges().is_empty());
        assert!((octahedron.volume() - 4.0 / 3.0).abs() < 1e-6);
        let query = MeshQuery::new(&octahedron);
        let (mut inside, mut on_surface) = (0, 0);
        for k in -5..=5 {
            for j in -5..=5 {
                for i in -5..=5 {
                    let p = Vec3::new(i as f32, j as f32, k as f32) * 0.25;
                    let l1 = p.abs().element_sum();
                    if l1 == 1.0 {
                        on_surface += 1;
                        continue;
                    }
                    assert_eq!(query.contains(p), l1 < 1.0, "{p}");
                    inside += (l1 < 1.0) as usize;
                }
            }
        }
        println!("octahedron: {inside} lattice points inside, {on_surface} on the surface (either side)");
        assert_eq!(inside, 63, "the octahedral number for |i| + |j| + |k| ≤ 3");
    }

    #[test]
    fn ball_signed_distance_matches_the_sphere() {
        let radius = 0.05f32;
        let ball = mesh_file("ball.obj");
        let query = MeshQuery::new(&ball);
        // Faceting error: the vertices lie on the sphere and the faces inside it, so the two
        // surfaces are at most R − (nearest face point to the centre) apart.
        let faceting = radius - query.distance_within(Vec3::ZERO, f32::INFINITY).unwrap_or(0.0);
        let max = 0.03;
        let (mut worst, mut normal_worst, mut count) = (0.0f32, 0.0f32, 0);
        let step = 0.0037;
        for k in -22..=22 {
            for j in -22..=22 {
                for i in -22..=22 {
                    let p = Vec3::new(i as f32, j as f32, k as f32) * step;
                    let analytic = p.length() - radius;
                    match query.signed_distance_within(p, max) {
                        Some(d) => {
                            count += 1;
                            worst = worst.max((d - analytic).abs());
                            assert!(d.abs() <= max);
                            if let Some((q, n)) = query.closest_within(p, max) {
                                assert!(((p - q).length() - d.abs()).abs() < 1e-6);
                                assert!((n.length() - 1.0).abs() < 1e-5);
                                if p.length() > 0.01 {
                                    normal_worst = normal_worst.max(n.angle_between(p.normalize()).to_degrees());
                                }
                            }
                        }
                        None => assert!(analytic.abs() > max - faceting - 1e-6, "{p}: {analytic}"),
                    }
                }
            }
        }
        println!(
            "ball.obj: {count} points within {max} m, |signed distance − (|p| − R)| ≤ {worst:.3e} m, faceting bound {faceting:.3e} m; normals within {normal_worst:.1}° of radial"
        );
        assert!(worst <= faceting + 1e-6);
        assert!(normal_worst < 12.0);
        let far = query.distance_within(Vec3::new(1.0, 0.0, 0.0), f32::INFINITY).unwrap_or(0.0);
        assert!((far - (1.0 - radius)).abs() <= faceting + 1e-6);
        assert_eq!(query.distance_within(Vec3::new(1.0, 0.0, 0.0), 0.5), None);
        assert_eq!(query.distance_within(Vec3::NAN, 1.0), None);
        assert!(!query.contains(Vec3::NAN));
    }
}
