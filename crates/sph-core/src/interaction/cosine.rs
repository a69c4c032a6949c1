//! The refined Tartakovsky–Meakin shape (the paper's Eq. 4): S(r) = cos(3πr/(2R)) on r ≤ R = k·h.
//! Repulsive below R/3 and attractive from R/3 to R for a negative coefficient; S(0) = 1.

use super::PairShape;
use super::{InteractionModel, InteractionShape, MeasuredRatio, ModelEntry, dpd::DpdSettings};

/// cos(3πr/(2R)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cosine {
    radius: f32,
    wavenumber: f32,
}

impl Cosine {
    /// The shape with support `radius` = R.
    pub fn new(radius: f32) -> Self {
        Self { radius, wavenumber: 1.5 * std::f32::consts::PI / radius }
    }

    /// 3π/(2R), the factor of r in the cosine.
    pub fn wavenumber(&self) -> f32 {
        self.wavenumber
    }
}

impl PairShape for Cosine {
    #[inline]
    fn value(&self, r: f32) -> f32 {
        if r < self.radius { (self.wavenumber * r).cos() } else { 0.0 }
    }

    fn radius(&self) -> f32 {
        self.radius
    }
}

/// The discrete ratio at the default k = 1.4.
pub const RATIO_AT_DEFAULT_K: f64 = 1.05;

/// The cosine model (the default), with its measured discrete ratios (Young–Laplace,
/// docs/validation.md).
pub const MODEL: ModelEntry = ModelEntry {
    model: InteractionModel::Cosine,
    name: "cosine",
    fluid_shape: shape,
    solid_shape: shape,
    curvature_term: false,
    measured_ratios: &[
        MeasuredRatio::at(1.2, 0.819),
        MeasuredRatio::at(1.3, 0.885),
        MeasuredRatio::at(1.4, RATIO_AT_DEFAULT_K),
        MeasuredRatio::at(1.7, 1.047),
        MeasuredRatio::at(2.0, 0.989),
    ],
};

fn shape(ratio: f32, _: &DpdSettings, h: f32) -> InteractionShape {
    InteractionShape::Cosine(Cosine::new(ratio * h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zeros_at_a_third_and_at_the_radius() {
        let s = Cosine::new(0.3);
        assert_eq!(s.value(0.0), 1.0);
        assert!(s.value(0.1).abs() < 1e-6);
        assert!(s.value(0.29999).abs() < 1e-3);
        assert_eq!(s.value(0.3), 0.0);
        assert!(s.value(0.05) > 0.0 && s.value(0.2) < 0.0);
    }
}
