//! Akinci et al. 2013's cohesion kernel used as a pair shape at the enlarged radius R (the
//! paper's Fig. 2f): S(r) = −C(r; R)/|C(0; R)| with
//! C(r; R) = 32/(πR⁹)·{(R−r)³r³ for R/2 < r ≤ R; 2(R−r)³r³ − R⁶/64 for 0 < r ≤ R/2}.
//! The R⁶/64 term carries the 32/(πR⁹) factor, so C is continuous at R/2 (SPlisHSPlasH's
//! version is not; docs/interaction.md#calibration).

use super::PairShape;
use super::{InteractionModel, InteractionShape, MeasuredRatio, ModelEntry, dpd::DpdSettings};

/// −C(r; R)/|C(0; R)|.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AkinciCohesion {
    radius: f32,
}

impl AkinciCohesion {
    /// The shape with support `radius` = R.
    pub fn new(radius: f32) -> Self {
        Self { radius }
    }

    /// Akinci's C(r; R) itself (1/m³), for the full Akinci 2013 baseline.
    #[inline]
    pub fn cohesion_kernel(&self, r: f32) -> f32 {
        let big_r = self.radius;
        if r >= big_r {
            return 0.0;
        }
        let scale = 32.0 / (std::f32::consts::PI * big_r.powi(9));
        let core = (big_r - r).powi(3) * r.powi(3);
        if 2.0 * r > big_r { scale * core } else { scale * (2.0 * core - big_r.powi(6) / 64.0) }
    }

    /// |C(0; R)| = 1/(2πR³).
    pub fn cohesion_at_zero(&self) -> f32 {
        1.0 / (2.0 * std::f32::consts::PI * self.radius.powi(3))
    }
}

impl PairShape for AkinciCohesion {
    #[inline]
    fn value(&self, r: f32) -> f32 {
        -self.cohesion_kernel(r) / self.cohesion_at_zero()
    }

    fn radius(&self) -> f32 {
        self.radius
    }
}

/// Akinci 2013's cohesion kernel alone, at R = k·h.
pub const MODEL: ModelEntry = ModelEntry {
    model: InteractionModel::Akinci,
    name: "akinci",
    fluid_shape: shape,
    solid_shape: shape,
    curvature_term: false,
    measured_ratios: &[MeasuredRatio::at(1.4, 0.948), MeasuredRatio::at(1.7, 0.983)],
};

/// The cohesion kernel at R = k·h (also the cohesion of `akinci2013`).
pub(super) fn shape(ratio: f32, _: &DpdSettings, h: f32) -> InteractionShape {
    InteractionShape::Akinci(AkinciCohesion::new(ratio * h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn continuous_at_half_radius_and_normalised() {
        let s = AkinciCohesion::new(1.0);
        assert!((s.value(0.0) - 1.0).abs() < 1e-6);
        let (below, above) = (s.cohesion_kernel(0.5 - 1e-4), s.cohesion_kernel(0.5 + 1e-4));
        println!("C(R/2 ∓ 1e-4) = {below:.6} / {above:.6}");
        assert!((below - above).abs() < 1e-3 * above.abs());
        assert_eq!(s.value(1.0), 0.0);
        // Repulsive core, attractive tail (for a negative coefficient).
        assert!(s.value(0.1) > 0.0 && s.value(0.7) < 0.0);
    }
}
