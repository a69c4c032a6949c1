//! The refined Liu et al. (DPD) shape (the paper's Eq. 5): S(r) = A·W6(r, k1·h) + B·W6(r, k2·h)
//! with Poly6 W6, written here with each Poly6 term normalised to 1 at r = 0 so that A + B =
//! S(0). By default A and B make S(0) = 1 and S(R/3) = 0 with R = max(k1, k2)·h, the same
//! zero crossing as the cosine shape; the refined supports are k1 = k, k2 = 1.0 (Liu et al.:
//! 1.0 and 0.8).

use super::PairShape;
use super::{InteractionModel, InteractionShape, MeasuredRatio, ModelEntry};
use serde::{Deserialize, Serialize};

/// `[simulation.dpd]`: the two Poly6 terms of Eq. 5.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DpdSettings {
    /// Support of the A term over h (default: `interaction_ratio`, the paper's refinement; Liu
    /// et al. used 1.0).
    #[serde(default)]
    pub k1: Option<f32>,
    /// Support of the B term over h (default 1.0 when k > 1; Liu et al.'s 0.8 when k = 1).
    #[serde(default)]
    pub k2: Option<f32>,
    /// Weight of the A term (default: with B, chosen so that S(0) = 1 and S(R/3) = 0).
    #[serde(default)]
    pub a: Option<f32>,
    /// Weight of the B term (give both A and B or neither).
    #[serde(default)]
    pub b: Option<f32>,
}

/// A·(1 − r²/s1²)³ + B·(1 − r²/s2²)³, each term zero beyond its support.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dpd {
    a: f32,
    b: f32,
    support_a2: f32,
    support_b2: f32,
    radius: f32,
}

impl Dpd {
    /// Supports s1 = k1·h and s2 = k2·h; weights `a`, `b` or, when `None`, the defaults above.
    pub fn new(support_a: f32, support_b: f32, weights: Option<(f32, f32)>) -> Self {
        let radius = support_a.max(support_b);
        let term = |s: f32, r: f32| if r < s { (1.0 - r * r / (s * s)).powi(3) } else { 0.0 };
        let (a, b) = weights.unwrap_or_else(|| {
            let third = radius / 3.0;
            let (wa, wb) = (term(support_a, third), term(support_b, third));
            // a + b = 1 and a·wa + b·wb = 0.
            let a = wb / (wb - wa);
            (a, 1.0 - a)
        });
        Self { a, b, support_a2: support_a * support_a, support_b2: support_b * support_b, radius }
    }

    /// The weights (A, B).
    pub fn weights(&self) -> (f32, f32) {
        (self.a, self.b)
    }

    /// The squared supports (s1², s2²).
    pub fn supports_squared(&self) -> (f32, f32) {
        (self.support_a2, self.support_b2)
    }
}

impl PairShape for Dpd {
    #[inline]
    fn value(&self, r: f32) -> f32 {
        let r2 = r * r;
        let term = |s2: f32| if r2 < s2 { (1.0 - r2 / s2).powi(3) } else { 0.0 };
        self.a * term(self.support_a2) + self.b * term(self.support_b2)
    }

    fn radius(&self) -> f32 {
        self.radius
    }
}

/// The refined DPD model (measured with the default `[simulation.dpd]` only).
pub const MODEL: ModelEntry = ModelEntry {
    model: InteractionModel::Dpd,
    name: "dpd",
    fluid_shape: shape,
    solid_shape: shape,
    curvature_term: false,
    measured_ratios: &[MeasuredRatio::at(1.4, 1.07)],
};

/// The two terms of `dpd` at k = `ratio`: the A term's support defaults to k·h, the B term's
/// to [`super::default_dpd_k2`]·h.
fn shape(ratio: f32, dpd: &DpdSettings, h: f32) -> InteractionShape {
    let k1 = dpd.k1.unwrap_or(ratio);
    let k2 = dpd.k2.unwrap_or(super::default_dpd_k2(ratio));
    InteractionShape::Dpd(Dpd::new(k1 * h, k2 * h, dpd.a.zip(dpd.b)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_weights_give_one_at_zero_and_a_zero_at_a_third() {
        let h = 1.0;
        let s = Dpd::new(1.4 * h, 1.0 * h, None);
        let (a, b) = s.weights();
        println!("refined DPD weights (k1 = 1.4, k2 = 1.0): A = {a:.4}, B = {b:.4}");
        assert!((s.value(0.0) - 1.0).abs() < 1e-6);
        assert!(s.value(1.4 / 3.0).abs() < 1e-5);
        assert!(s.value(0.2) > 0.0 && s.value(1.0) < 0.0);
        assert_eq!(s.value(1.4), 0.0);
        // Liu et al.'s originals, k1 = 1.0, k2 = 0.8.
        let liu = Dpd::new(1.0, 0.8, None);
        assert!(liu.value((1.0f32) / 3.0).abs() < 1e-5 && liu.radius() == 1.0);
    }
}
