//! The pair loop's view of a shape: S(r) sampled at equal steps of r² over [0, R²] and read
//! with linear interpolation, so that a pair's force costs neither `cos` nor a square root,
//! and the same lookup serves both particles of a pair. The force acts at the predicted
//! distance r* along the pair's direction at x(t), d/r, and 1/r comes from the R-list, which
//! computes it once per step ([`crate::neighbours::NeighbourList::pairs_with_inverse_distance`])
//! instead of in each PCISPH iteration. Sums over a particle's pairs
//! ([`ShapeTable::pair_sum`]) take [`LANES`] pairs at a time: their distances and force terms
//! are arrays the compiler keeps in vector registers, and only the reads of positions and
//! samples are made pair by pair. The force was the largest cost of a step with interaction
//! (docs/performance.md).

use super::{InteractionShape, PairShape};
use glam::Vec3;

/// Intervals of the table over r²/R² ∈ [0, 1].
const TABLE_INTERVALS: usize = 2048;

/// The table's first intervals (r < 0.15R) are not interpolated: Akinci's cohesion shape goes
/// like r³ = (r²)^{3/2} there, too curved in r² for a straight line. Pairs that close are rare,
/// and the shape is evaluated for them.
const NEAR_INTERVALS: usize = 48;

/// Pairs summed together by [`ShapeTable::pair_sum`].
const LANES: usize = 8;

/// S(r) of one shape, tabulated in r².
#[derive(Clone, Debug, PartialEq)]
pub struct ShapeTable {
    shape: InteractionShape,
    /// Below this r² the shape itself is evaluated.
    near2: f32,
    steps_per_r2: f32,
    /// Samples 0..=N and one past the end, both 0 (S(R) = 0): any r² ≥ R² reads 0, and a
    /// fixed length lets sample k and k + 1 for k ≤ N be read without bounds checks.
    samples: Box<[f32; TABLE_INTERVALS + 2]>,
}

impl ShapeTable {
    /// Samples `shape`.
    pub fn new(shape: &InteractionShape) -> Self {
        let radius = shape.radius();
        let radius2 = radius * radius;
        // The samples below `NEAR_INTERVALS` are never read.
        let samples = Box::new(std::array::from_fn(|k| {
            if !(NEAR_INTERVALS..TABLE_INTERVALS).contains(&k) {
                return 0.0;
            }
            let r = (k as f64 / TABLE_INTERVALS as f64).sqrt() * radius as f64;
            shape.value(r as f32)
        }));
        let steps_per_r2 = TABLE_INTERVALS as f32 / radius2;
        Self { shape: *shape, near2: NEAR_INTERVALS as f32 / steps_per_r2, steps_per_r2, samples }
    }

    /// The samples of S(r)/r in r² (index k at r² = k/[`ShapeTable::steps_per_r2`], one past
    /// the end): the plain array a device buffer takes.
    pub fn samples(&self) -> &[f32] {
        &self.samples[..]
    }

    /// Samples per unit of r² (1/m²).
    pub fn steps_per_r2(&self) -> f32 {
        self.steps_per_r2
    }

    /// Below this r² (m²) the shape is evaluated directly instead of read from the samples.
    pub fn near_r2(&self) -> f32 {
        self.near2
    }

    /// S(r) at squared distance `r2`: 0 from R² on.
    #[inline]
    pub fn value(&self, r2: f32) -> f32 {
        if r2 < self.near2 { self.near_value(r2) } else { self.interpolate(r2) }
    }

    /// The table read for r² ≥ `near2`.
    #[inline(always)]
    fn interpolate(&self, r2: f32) -> f32 {
        // Adding 1.5·2²³ rounds any |x| < 2²² to an integer held in the low mantissa bits: the
        // interval index without a float-to-int cast, which costs a saturation fix-up per pair
        // and does not vectorise. Rounding t − ½ gives ⌊t⌋, or t − 1 when t is an integer;
        // either interval holds t.
        const ROUND: f32 = 12_582_912.0;
        // `min` sends every r² ≥ R² (and NaN) to sample N, which is 0 like the one after it.
        let t = (r2 * self.steps_per_r2).min(TABLE_INTERVALS as f32);
        let shifted = (t - 0.5) + ROUND;
        let f = t - (shifted - ROUND);
        // The clamp lets the compiler drop the bounds checks (and catches t < ½, near r = 0,
        // where the caller does not use the table).
        let k = (shifted.to_bits() as i32 - ROUND.to_bits() as i32).clamp(0, TABLE_INTERVALS as i32) as usize;
        self.samples[k] + f * (self.samples[k + 1] - self.samples[k])
    }

    #[cold]
    fn near_value(&self, r2: f32) -> f32 {
        self.shape.value(r2.max(0.0).sqrt())
    }

    /// Σ_j weight(j) · S(r*_ij) · (x_j − x_i)/r_ij over the `neighbours` j of particle i: the
    /// magnitude at the predicted distance r*_ij = |x*_j − x*_i|, the direction that of the
    /// pair at x(t), with `inverse_distances` the 1/r_ij of the row (0 for a pair at one
    /// point, which has no direction). `xi` is [x_i, x*_i] and `position(j)` gives [x_j,
    /// x*_j]. A force along x(t) is central where it acts, so the pair's torque vanishes and
    /// angular momentum is conserved; along x* it would not be, since the solver moves
    /// particles from x(t). Each pair's term is the exact negative of its mirror's (the same
    /// r*², 1/r and negated difference), whatever the order of the sum.
    #[inline]
    pub fn pair_sum(
        &self,
        xi: [Vec3; 2],
        neighbours: &[u32],
        inverse_distances: &[f32],
        position: impl Fn(usize) -> [Vec3; 2],
        weight: impl Fn(usize) -> f32,
    ) -> Vec3 {
        self.pair_sum_mirrored(xi, neighbours, inverse_distances, position, weight, |_, _| {})
    }

    /// [`ShapeTable::pair_sum`], also handing each pair's term to `mirror(j, term)`: a caller
    /// that subtracts it from particle j's sum evaluates each pair once for both particles.
    #[inline]
    pub fn pair_sum_mirrored(
        &self,
        xi: [Vec3; 2],
        neighbours: &[u32],
        inverse_distances: &[f32],
        position: impl Fn(usize) -> [Vec3; 2],
        weight: impl Fn(usize) -> f32,
        mut mirror: impl FnMut(usize, Vec3),
    ) -> Vec3 {
        debug_assert_eq!(neighbours.len(), inverse_distances.len());
        let mut acc = [[0.0f32; LANES]; 3];
        let mut chunks = neighbours.chunks_exact(LANES);
        let mut inverse_chunks = inverse_distances.chunks_exact(LANES);
        for (chunk, inverse) in (&mut chunks).zip(&mut inverse_chunks) {
            let (mut d, mut w, mut r2_pred) = ([[0.0f32; LANES]; 3], [0.0f32; LANES], [0.0f32; LANES]);
            for (l, &j) in chunk.iter().enumerate() {
                let [now, pred] = position(j as usize);
                let dj = now - xi[0];
                (d[0][l], d[1][l], d[2][l]) = (dj.x, dj.y, dj.z);
                r2_pred[l] = (pred - xi[1]).length_squared();
                w[l] = weight(j as usize) * inverse[l];
            }
            let mut s: [f32; LANES] = std::array::from_fn(|l| self.interpolate(r2_pred[l]));
            if r2_pred.iter().any(|&r2| r2 < self.near2) {
                for (s, &r2) in s.iter_mut().zip(&r2_pred) {
                    if r2 < self.near2 {
                        *s = self.near_value(r2);
                    }
                }
            }
            let mut term = [[0.0f32; LANES]; 3];
            for l in 0..LANES {
                let ws = w[l] * s[l];
                for ((acc, term), d) in acc.iter_mut().zip(&mut term).zip(&d) {
                    term[l] = d[l] * ws;
                    acc[l] += term[l];
                }
            }
            for (l, &j) in chunk.iter().enumerate() {
                mirror(j as usize, Vec3::new(term[0][l], term[1][l], term[2][l]));
            }
        }
        let mut sum = Vec3::new(acc[0].iter().sum(), acc[1].iter().sum(), acc[2].iter().sum());
        for (&j, &inverse) in chunks.remainder().iter().zip(inverse_chunks.remainder()) {
            let [now, pred] = position(j as usize);
            let r2_pred = (pred - xi[1]).length_squared();
            let term = (now - xi[0]) * (weight(j as usize) * inverse * self.value(r2_pred));
            sum += term;
            mirror(j as usize, term);
        }
        sum
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interaction::{AkinciAdhesion, AkinciCohesion, Cosine, Dpd};
    use crate::neighbours::inverse_distance;

    /// `side`³ points at spacing h/2, each shifted by a fixed pattern of up to 13·`jitter`.
    fn jittered_lattice(side: usize, h: f32, jitter: f32) -> Vec<Vec3> {
        (0..side * side * side)
            .map(|k| {
                let shift = Vec3::new((k * 37 % 11) as f32, (k * 53 % 13) as f32, (k * 71 % 7) as f32) * jitter;
                let cell = Vec3::new((k % side) as f32, ((k / side) % side) as f32, (k / (side * side)) as f32);
                cell * (0.5 * h) + shift
            })
            .collect()
    }

    #[test]
    fn the_table_reads_every_shape() {
        let h = 0.02;
        let big_r = 1.4 * h;
        for (shape, roots, bound) in [
            (InteractionShape::Cosine(Cosine::new(big_r)), vec![], 1e-5),
            (InteractionShape::Dpd(Dpd::new(big_r, h, None)), vec![], 1e-5),
            (InteractionShape::Akinci(AkinciCohesion::new(big_r)), vec![], 1e-5),
            // (r − R/2)^¼ and (R − r)^¼ have unbounded slopes: no straight line fits the
            // interval at either root, so those intervals are left out of the pointwise check
            // and the integral checks them; next to them the slope is still steep (1e-3).
            (InteractionShape::AkinciAdhesion(AkinciAdhesion::new(big_r)), vec![0.5 * big_r, big_r], 1e-3),
        ] {
            let table = ShapeTable::new(&shape);
            let samples = 20_000;
            let dr = big_r * 1.01 / samples as f32;
            let (mut worst, mut integral, mut exact) = (0.0f32, 0.0f64, 0.0f64);
            for k in 1..samples {
                let r = k as f32 * dr;
                // S(r) read back across the near branch, the table and past R.
                let read = table.value(r * r);
                let near_root = roots.iter().any(|&root: &f32| (r - root).abs() < 4.0 * big_r / TABLE_INTERVALS as f32);
                if !near_root {
                    worst = worst.max((read - shape.value(r)).abs());
                }
                integral += (read * r * r * r) as f64;
                exact += (shape.value(r) * r * r * r) as f64;
            }
            let integral_error = ((integral - exact) / exact).abs();
            println!("{shape:?}: largest error of the table against S {worst:.2e}, of ∫S r³ dr {integral_error:.1e}");
            assert!(worst < bound, "{shape:?}: {worst:.2e}");
            assert!(integral_error < 2e-4, "{shape:?}: {integral_error:.1e}");
        }
        let table = ShapeTable::new(&InteractionShape::Cosine(Cosine::new(big_r)));
        for r2 in [big_r * big_r, 1.5 * big_r * big_r, f32::INFINITY] {
            assert_eq!(table.value(r2), 0.0, "r² = {r2}");
        }
        assert_eq!(table.value(0.0), 1.0);
    }

    #[test]
    fn pair_sums_equal_the_pair_by_pair_sum_and_cancel_in_mirror() {
        let h = 0.02;
        let table = ShapeTable::new(&InteractionShape::Cosine(Cosine::new(1.4 * h)));
        // A jittered lattice, some pairs beyond R, one pair very close (the near branch), one
        // particle on top of another (no direction), and rows of every length mod LANES.
        let mut positions = jittered_lattice(5, h, 1e-4);
        positions.push(positions[62] + Vec3::new(0.05 * h, 0.0, 0.0));
        positions.push(positions[62]);
        let weight = |j: usize| 1.0 + (j % 3) as f32;
        let n = positions.len();
        let inverse = |i: usize, row: &[u32]| -> Vec<f32> {
            row.iter().map(|&j| inverse_distance((positions[j as usize] - positions[i]).length())).collect()
        };
        let mut total = Vec3::ZERO;
        let mut magnitude = 0.0f32;
        for i in 0..n {
            for len in [0, 1, LANES - 1, LANES, LANES + 3, n] {
                let row: Vec<u32> = (0..n as u32).filter(|&j| j as usize != i).take(len).collect();
                let by_pair = row.iter().fold(Vec3::ZERO, |s, &j| {
                    let d = positions[j as usize] - positions[i];
                    let r = d.length();
                    s + if r > 0.0 { d / r * (weight(j as usize) * table.value(r * r)) } else { Vec3::ZERO }
                });
                let chunked = table.pair_sum([positions[i]; 2], &row, &inverse(i, &row), |j| [positions[j]; 2], weight);
                assert!((chunked - by_pair).length() <= 1e-5 * (1.0 + by_pair.length()), "i {i}, {len} pairs");
            }
            // With a symmetric weight the full sums cancel: Σ_i Σ_j f_ij = 0.
            let row: Vec<u32> = (0..n as u32).filter(|&j| j as usize != i).collect();
            let f = table.pair_sum([positions[i]; 2], &row, &inverse(i, &row), |j| [positions[j]; 2], |_| 1.0);
            total += f;
            magnitude += f.length();
        }
        println!("|Σ F| / Σ |F| = {:.2e}", total.length() / magnitude);
        assert!(total.length() < 1e-5 * magnitude);
    }

    #[test]
    fn mirrored_sums_over_later_pairs_equal_the_sums_over_every_pair() {
        let h = 0.02;
        let table = ShapeTable::new(&InteractionShape::Cosine(Cosine::new(1.4 * h)));
        let now = jittered_lattice(6, h, 2e-4);
        let predicted: Vec<Vec3> = now.iter().map(|&x| x + Vec3::new(0.03 * x.y, 0.0, -0.02 * x.x)).collect();
        let n = now.len();
        let position = |j: usize| [now[j], predicted[j]];
        let weight = |i: usize, j: usize| 1.0 + ((i + j) % 3) as f32;
        let inverse = |i: usize, row: &[u32]| -> Vec<f32> {
            row.iter().map(|&j| inverse_distance((now[j as usize] - now[i]).length())).collect()
        };
        let mut mirrored = vec![Vec3::ZERO; n];
        for i in 0..n {
            let later: Vec<u32> = (i as u32 + 1..n as u32).collect();
            let own = table.pair_sum_mirrored(
                position(i),
                &later,
                &inverse(i, &later),
                position,
                |j| weight(i, j),
                |j, term| mirrored[j] -= term,
            );
            mirrored[i] += own;
        }
        let mut worst = 0.0f32;
        for (i, got) in mirrored.iter().enumerate() {
            let every: Vec<u32> = (0..n as u32).filter(|&j| j as usize != i).collect();
            let full = table.pair_sum(position(i), &every, &inverse(i, &every), position, |j| weight(i, j));
            worst = worst.max((*got - full).length() / (1.0 + full.length()));
        }
        println!("largest difference of a mirrored sum from the full sum: {worst:.2e} (relative)");
        assert!(worst < 1e-5);
    }

    #[test]
    fn pair_sums_at_predicted_distances_act_along_the_pairs_at_x_t() {
        let h = 0.02;
        let table = ShapeTable::new(&InteractionShape::Cosine(Cosine::new(1.4 * h)));
        // x(t) on a jittered lattice, x* displaced by a shear and a spin, as a step would.
        let now = jittered_lattice(5, h, 1e-4);
        let predicted: Vec<Vec3> =
            now.iter().map(|&x| x + 0.05 * Vec3::new(x.y, -x.x, 0.0) + Vec3::new(0.0, 0.0, 0.1 * x.x)).collect();
        let n = now.len();
        let inverse = |i: usize, row: &[u32]| -> Vec<f32> {
            row.iter().map(|&j| inverse_distance((now[j as usize] - now[i]).length())).collect()
        };
        let (mut force, mut magnitude, mut torque, mut scale) = (Vec3::ZERO, 0.0f32, Vec3::ZERO, 0.0f32);
        for i in 0..n {
            let row: Vec<u32> = (0..n as u32).filter(|&j| j as usize != i).collect();
            let f =
                table.pair_sum([now[i], predicted[i]], &row, &inverse(i, &row), |j| [now[j], predicted[j]], |_| 1.0);
            // Each term is S(r*)·(x_j − x_i)/r: its length is the shape at the predicted distance.
            let j = (i + 1) % n;
            let pair = [j as u32];
            let one =
                table.pair_sum([now[i], predicted[i]], &pair, &inverse(i, &pair), |j| [now[j], predicted[j]], |_| 1.0);
            let expected = table.value((predicted[j] - predicted[i]).length_squared());
            assert!((one.length() - expected.abs()).abs() <= 1e-5 * (1.0 + expected.abs()), "pair {i}–{j}");
            force += f;
            magnitude += f.length();
            torque += now[i].cross(f);
            scale += now[i].length() * f.length();
        }
        println!(
            "|Σ F| / Σ|F| = {:.2e}, |Σ x × F| / Σ |x||F| = {:.2e}",
            force.length() / magnitude,
            torque.length() / scale
        );
        assert!(torque.length() < 1e-6 * scale && force.length() < 1e-5 * magnitude);
    }
}
