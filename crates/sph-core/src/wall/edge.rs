//! The correction where two faces of a box container meet: both faces' slabs hold the wedge
//! behind the edge, which a particle near the edge would count twice.
//!
//! For two perpendicular faces at distances a (face A) and b (face B), the wedge is the
//! region behind both, −a − t < s_A < −a and −b − t < s_B < −b (s: the offset along each
//! face's fluid-side normal from the particle). Its number-density share Q(a, b) = ∫ W dy and
//! its pressure-gradient share ∫ ∇W dy (components along n_A and n_B) are tabulated on a grid
//! of (a, b) by a midpoint rule over the wedge, and subtracted once. Only the density and the
//! pressure term are corrected: those hold the fluid off the walls and would push a corner's
//! fluid away from it. Where three faces meet, the corner's octant is then counted three times
//! by the faces and subtracted three times by the edges, so it is missing; its share at the
//! corner particle of a resting lattice is below 1 % of n0 (measured in the tests).

use crate::kernels::Kernel;
use glam::Vec3;

/// Grid steps per axis over [−pad, reach].
pub const STEPS: usize = 48;

/// Midpoint cells per reach of the wedge quadrature.
const CELLS_PER_REACH: usize = 16;

/// Q(a, b) and its gradient, tabulated.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeProfile {
    start: f32,
    steps_per_metre: f32,
    reach: f32,
    /// Per node: [number, gradient along n_A].
    samples: Vec<[f32; 2]>,
}

/// The wedge's shares at one particle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EdgeTerms {
    /// ∫ W dy over the wedge.
    pub number: f32,
    /// ∫ ∇W dy over the wedge.
    pub gradient: Vec3,
}

impl EdgeProfile {
    /// The profile of walls `thickness` thick for the density kernel `density` and the
    /// gradient kernel `gradient`, for distances from −`pad` (a particle slightly inside a
    /// face) up to the kernels' support.
    pub fn new<D: Kernel, G: Kernel>(thickness: f32, pad: f32, density: &D, gradient: &G) -> Self {
        let reach = density.support().max(gradient.support());
        let start = -pad;
        let step = (reach - start) / STEPS as f32;
        let e = reach / CELLS_PER_REACH as f32;
        let volume = e * e * e;
        let span = |lo: f32| ((lo + thickness).min(reach) / e).ceil() as i32;
        let mut samples = vec![[0.0f32; 2]; (STEPS + 1) * (STEPS + 1)];
        for ia in 0..=STEPS {
            for ib in 0..=STEPS {
                let (a, b) = (start + ia as f32 * step, start + ib as f32 * step);
                // Cells of the wedge: s_A ∈ (−a − t, −a), s_B ∈ (−b − t, −b), u along the edge.
                let (mut number, mut along_a) = (0.0f64, 0.0f64);
                let (na, nb) = (span(a), span(b));
                let nu = (reach / e).ceil() as i32;
                for ka in 0..na {
                    let sa = -a - (ka as f32 + 0.5) * e;
                    if sa < -a - thickness {
                        break;
                    }
                    for kb in 0..nb {
                        let sb = -b - (kb as f32 + 0.5) * e;
                        if sb < -b - thickness {
                            break;
                        }
                        for ku in -nu..nu {
                            let u = (ku as f32 + 0.5) * e;
                            // x − y in the (n_A, n_B, edge) frame.
                            let rij = Vec3::new(-sa, -sb, -u);
                            let r = rij.length();
                            if r >= reach {
                                continue;
                            }
                            number += density.value(r) as f64;
                            along_a += gradient.gradient(rij, r).x as f64;
                        }
                    }
                }
                samples[ia * (STEPS + 1) + ib] = [(number * volume as f64) as f32, (along_a * volume as f64) as f32];
            }
        }
        Self { start, steps_per_metre: 1.0 / step, reach, samples }
    }

    /// The wedge's shares for a particle at distance `a` from face A (fluid-side normal
    /// `na`) and `b` from face B (`nb`).
    #[inline]
    pub fn at(&self, a: f32, na: Vec3, b: f32, nb: Vec3) -> EdgeTerms {
        if a >= self.reach || b >= self.reach {
            return EdgeTerms::default();
        }
        let [number, along_a] = self.bilinear(a, b);
        let [_, along_b] = self.bilinear(b, a);
        EdgeTerms { number, gradient: na * along_a + nb * along_b }
    }

    /// The nodes, (number, gradient along n_A) at (start + i/steps_per_metre, start +
    /// j/steps_per_metre), row-major in i, [`STEPS`] + 1 to a side.
    pub fn samples(&self) -> &[[f32; 2]] {
        &self.samples
    }

    /// The grid's (first distance, nodes per metre, reach).
    pub fn grid(&self) -> (f32, f32, f32) {
        (self.start, self.steps_per_metre, self.reach)
    }

    fn bilinear(&self, a: f32, b: f32) -> [f32; 2] {
        let grid = |d: f32| {
            let s = ((d - self.start) * self.steps_per_metre).clamp(0.0, STEPS as f32);
            let k = (s as usize).min(STEPS - 1);
            (k, s - k as f32)
        };
        let ((ia, fa), (ib, fb)) = (grid(a), grid(b));
        let node = |i: usize, j: usize| self.samples[i * (STEPS + 1) + j];
        let lerp = |p: [f32; 2], q: [f32; 2], s: f32| [p[0] + (q[0] - p[0]) * s, p[1] + (q[1] - p[1]) * s];
        let low = lerp(node(ia, ib), node(ia, ib + 1), fb);
        let high = lerp(node(ia + 1, ib), node(ia + 1, ib + 1), fb);
        lerp(low, high, fa)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::CubicSpline;
    use crate::wall::profile::SlabProfile;

    #[test]
    fn the_wedge_behind_an_edge_is_a_quarter_of_the_space_at_the_edge_itself() {
        // A point on the edge line sees the wedge as a quarter of its kernel (number ¼); two
        // layers of spacing away from both faces it is out of reach.
        let h = 0.02f32;
        let kernel = CubicSpline::new(h);
        let edge = EdgeProfile::new(2.0 * h, 0.25 * h, &kernel, &kernel);
        let at_edge = edge.at(0.0, Vec3::X, 0.0, Vec3::Y);
        println!("wedge at the edge: {at_edge:?}");
        assert!((at_edge.number - 0.25).abs() < 5e-3);
        // Its gradient is the half-space's split over the two normals: each component half
        // of a face's.
        let face = SlabProfile::new(2.0 * h, &kernel, &kernel, None).at(0.0).gradient;
        assert!((at_edge.gradient.x / face - 0.5).abs() < 2e-2, "{} vs {face}", at_edge.gradient.x);
        assert!((at_edge.gradient.x - at_edge.gradient.y).abs() < 1e-3 * face.abs());
        assert_eq!(edge.at(h, Vec3::X, 0.0, Vec3::Y), EdgeTerms::default());
    }
}
