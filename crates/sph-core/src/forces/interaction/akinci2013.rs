//! The full Akinci et al. 2013 model, a baseline for comparison (the paper's Fig. 2g): its
//! cohesion kernel C(r) for fluid pairs (the [`super::akinci`] shape at R), its adhesion kernel
//! A(r) for fluid–solid pairs, and the curvature ("surface area minimisation") term
//!
//!   F_i = −γ_ab·m_i·Σ_j (n_i − n_j),   n_i = h·Σ_j (1/n0)·∇W_ij,
//!
//! evaluated once per step at x(t) (a [`NonPressureForce`]). Between phases of different
//! particle mass, m_i is replaced by the pair's harmonic mean 2·m_i·m_j/(m_i + m_j): that is
//! m_i for Akinci's single fluid, and it makes each pair's two forces cancel exactly, as the
//! pairwise force's do. γ_ab = −c_ab/|C(0; R)| makes the cohesion part identical to the
//! `akinci` model's pair force. The adhesion kernel is
//!
//!   A(r) = 0.007/R^3.25 · (−4r²/R + 6r − 2R)^¼ for R/2 < r ≤ R, 0 otherwise,
//!
//! used here normalised by its peak A(3R/4) = 0.007/R^3.25·(R/4)^¼, so that c_aσ means the
//! same peak force as in the other models. Akinci's density correction K_ij = 2ρ0/(ρ_i + ρ_j)
//! is left out (taken as 1): the pair force is evaluated inside the pressure loop, where the
//! densities of the step are not final.

use super::PairShape;
use crate::forces::{FluidContext, NonPressureForce};
use crate::phase::PhaseTable;
use crate::phase::coefficients::CoefficientTable;
use crate::scene::PhaseKind;
use glam::Vec3;
use rayon::prelude::*;

/// Akinci's adhesion kernel A(r; R)/A(3R/4; R): 0 below R/2, peak 1 at 3R/4, 0 at R.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AkinciAdhesion {
    radius: f32,
}

impl AkinciAdhesion {
    /// The shape with support `radius` = R.
    pub fn new(radius: f32) -> Self {
        Self { radius }
    }
}

impl PairShape for AkinciAdhesion {
    #[inline]
    fn value(&self, r: f32) -> f32 {
        let big_r = self.radius;
        if 2.0 * r <= big_r || r >= big_r {
            return 0.0;
        }
        // The common factor 0.007/R^3.25 cancels in the normalisation. As an attraction it is
        // negative, like the attractive part of the other shapes.
        let bracket = (-4.0 * r * r / big_r + 6.0 * r - 2.0 * big_r).max(0.0);
        -(bracket / (0.25 * big_r)).powf(0.25)
    }

    fn radius(&self) -> f32 {
        self.radius
    }
}

/// The curvature term of Akinci 2013 between fluid particles within h.
#[derive(Debug)]
pub struct AkinciCurvature {
    phases: usize,
    /// γ_ab·2m_b/(m_a + m_b) with γ_ab = −c_ab/|C(0; R)| for fluid pairs, 0 otherwise: the
    /// acceleration of an a particle per unit n_i − n_j.
    gamma: Vec<f32>,
    /// n_i, reused every step.
    normals: Vec<Vec3>,
}

impl AkinciCurvature {
    /// The term for `table`'s fluid pairs with cohesion radius `radius`; None when no fluid
    /// pair has a coefficient.
    pub fn new(table: &CoefficientTable, phases: &PhaseTable, radius: f32, capacity: usize) -> Option<Self> {
        let n = phases.len();
        let c0 = super::AkinciCohesion::new(radius).cohesion_at_zero();
        let mut gamma = vec![0.0f32; n * n];
        for a in 0..n {
            for b in 0..n {
                let (pa, pb) = (phases.get(a), phases.get(b));
                if pa.kind == PhaseKind::Fluid && pb.kind == PhaseKind::Fluid {
                    gamma[a * n + b] = -table.get(a, b) / c0 * (2.0 * pb.mass / (pa.mass + pb.mass));
                }
            }
        }
        gamma.iter().any(|&g| g != 0.0).then(|| Self { phases: n, gamma, normals: Vec::with_capacity(capacity) })
    }
}

impl NonPressureForce for AkinciCurvature {
    fn name(&self) -> &'static str {
        "Akinci 2013 curvature"
    }

    fn add_acceleration(&mut self, ctx: &FluidContext<'_>, accel: &mut [Vec3]) {
        let fluid = ctx.fluid;
        self.normals.clear();
        let scale = ctx.h / ctx.rest_number_density;
        self.normals.par_extend((0..fluid.len()).into_par_iter().map(|i| {
            let (_, gradients) = ctx.fluid_neighbours.pairs(i);
            gradients.iter().copied().sum::<Vec3>() * scale
        }));
        let normals = &self.normals;
        let n = self.phases;
        accel.par_iter_mut().enumerate().for_each(|(i, a)| {
            let row = fluid.phase[i] as usize * n;
            let mut sum = Vec3::ZERO;
            for &j in ctx.fluid_neighbours.pairs(i).0 {
                let j = j as usize;
                sum -= (normals[i] - normals[j]) * self.gamma[row + fluid.phase[j] as usize];
            }
            // F_i / m_i = −Σ γ_ab·(2m_j/(m_i + m_j))·(n_i − n_j).
            *a += sum;
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adhesion_kernel_peaks_at_three_quarters() {
        let s = AkinciAdhesion::new(1.0);
        assert_eq!(s.value(0.4), 0.0);
        assert_eq!(s.value(1.0), 0.0);
        assert!((s.value(0.75) + 1.0).abs() < 1e-6);
        assert!(s.value(0.6) > s.value(0.75) && s.value(0.9) > s.value(0.75));
    }
}
