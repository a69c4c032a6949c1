//! The full Akinci et al. 2013 model, a baseline for comparison (the paper's Fig. 2g): its
//! cohesion kernel C(r) for fluid pairs (the [`super::akinci`] shape at R), its adhesion kernel
//! A(r) for fluid–solid pairs, and the curvature ("surface area minimisation") term
//!
//!   F_i = −γ_ab·m_i·Σ_j (n_i − n_j),   n_i = h·Σ_j (1/n0)·∇W_ij,
//!
//! evaluated once per step at x(t) (the CPU backend's `forces::curvature`). Between phases of different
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
use super::{InteractionModel, InteractionShape, MeasuredRatio, ModelEntry, dpd::DpdSettings};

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

/// The discrete ratio at the default k = 1.4.
pub const RATIO_AT_DEFAULT_K: f64 = 2.57;

/// The full Akinci 2013 baseline: cohesion kernel, adhesion kernel for solids, curvature term.
/// Its ratio at k = 1.4 counts the curvature term's 1.57 × the cohesion's continuum γ.
pub const MODEL: ModelEntry = ModelEntry {
    model: InteractionModel::Akinci2013,
    name: "akinci2013",
    fluid_shape: super::akinci::shape,
    solid_shape,
    curvature_term: true,
    measured_ratios: &[
        MeasuredRatio::at(1.4, RATIO_AT_DEFAULT_K),
        MeasuredRatio::at(1.7, 1.791),
        MeasuredRatio::at(2.0, 1.614),
    ],
};

fn solid_shape(ratio: f32, _: &DpdSettings, h: f32) -> InteractionShape {
    InteractionShape::AkinciAdhesion(AkinciAdhesion::new(ratio * h))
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
