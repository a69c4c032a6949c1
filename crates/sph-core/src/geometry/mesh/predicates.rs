//! The geometric predicates the mesh queries rest on: exact 2D orientation, the side of an edge
//! under a symbolic perturbation, and the closest point on a triangle.
//!
//! They are kept apart from the queries because they carry the numerical guarantees. The inside
//! test must count each crossing of a ray once even when lattice points lie exactly on edges and
//! face diagonals, so the orientation is exact: a floating-point filter, then Shewchuk's
//! grow-expansion sum of the exact f64 products of f32 coordinates; and the ray's (y, z) is
//! perturbed by (ε, ε²), so it never meets an edge or a vertex. The closest point follows
//! Ericson, *Real-Time Collision Detection*, §5.1.5, and reports which feature (corner, edge or
//! face) it lies on, so that the query can answer with the pseudo-normal of that feature.

use glam::Vec3;

/// Which part of a triangle a closest point lies on: a corner, an edge (0 = ab, 1 = bc,
/// 2 = ca) or the interior.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Feature {
    Vertex(usize),
    Edge(usize),
    Face,
}

/// Squared distance from p to the box [lo, hi] (0 inside).
pub(super) fn box_distance2(p: Vec3, lo: Vec3, hi: Vec3) -> f32 {
    (lo - p).max(p - hi).max(Vec3::ZERO).length_squared()
}

/// Closest point on triangle `v` to p (Ericson, *Real-Time Collision Detection*, §5.1.5),
/// with the feature it lies on.
pub(super) fn closest_on_triangle(p: Vec3, v: &[Vec3; 3]) -> (Vec3, Feature) {
    let [a, b, c] = *v;
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, Feature::Vertex(0));
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return (b, Feature::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return (a + ab * (d1 / (d1 - d3)), Feature::Edge(0));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return (c, Feature::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return (a + ac * (d2 / (d2 - d6)), Feature::Edge(2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        return (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), Feature::Edge(1));
    }
    let denom = 1.0 / (va + vb + vc);
    (a + ab * (vb * denom) + ac * (vc * denom), Feature::Face)
}

/// Sign of the 2D orientation of (a, b, c): +1 counter-clockwise, −1 clockwise, 0 collinear,
/// exactly. A product of two f32 is exact in f64, so the determinant is an exact sum of six
/// f64 products; the plain f64 evaluation decides unless it is within its error bound.
pub(super) fn orient2d(a: [f32; 2], b: [f32; 2], c: [f32; 2]) -> i32 {
    let [ax, ay] = a.map(f64::from);
    let [bx, by] = b.map(f64::from);
    let [cx, cy] = c.map(f64::from);
    let (left, right) = ((bx - ax) * (cy - ay), (by - ay) * (cx - ax));
    let det = left - right;
    // Shewchuk's bound for this evaluation is ≈ 3.3e-16 (|left| + |right|); this is generous.
    let bound = 1e-14 * (left.abs() + right.abs());
    if det > bound {
        return 1;
    }
    if det < -bound {
        return -1;
    }
    exact_sum_sign([bx * cy, -(bx * ay), -(ax * cy), -(by * cx), by * ax, ay * cx])
}

/// Sign of an exact sum, by Shewchuk's grow-expansion: the running sum is kept as
/// non-overlapping components of increasing magnitude, whose largest non-zero one has the
/// sign of the total.
fn exact_sum_sign(terms: [f64; 6]) -> i32 {
    let mut expansion = [0.0f64; 6];
    for (len, &term) in terms.iter().enumerate() {
        let mut q = term;
        for e in expansion.iter_mut().take(len) {
            let sum = q + *e;
            let bv = sum - q;
            let av = sum - bv;
            *e = (q - av) + (*e - bv);
            q = sum;
        }
        expansion[len] = q;
    }
    match expansion.iter().rev().find(|&&e| e != 0.0) {
        Some(&e) if e > 0.0 => 1,
        Some(_) => -1,
        None => 0,
    }
}

/// Which side of the directed line a → b the point q + (ε, ε²) lies on, for infinitesimal ε:
/// never 0 unless a = b, so the perturbed ray misses every edge and vertex. Swapping a and b
/// flips the sign, so two triangles sharing an edge agree about it.
pub(super) fn side(a: [f32; 2], b: [f32; 2], q: [f32; 2]) -> i32 {
    let s = orient2d(a, b, q);
    if s != 0 {
        return s;
    }
    // orient(a, b, q + (ε, ε²)) = (b − a)ᵤ·ε² − (b − a)ᵥ·ε.
    if b[1] != a[1] {
        if a[1] > b[1] { 1 } else { -1 }
    } else if b[0] != a[0] {
        if b[0] > a[0] { 1 } else { -1 }
    } else {
        0
    }
}
