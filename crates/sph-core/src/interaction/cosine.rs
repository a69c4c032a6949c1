//! The refined Tartakovsky–Meakin shape (the paper's Eq. 4): S(r) = cos(3πr/(2R)) on r ≤ R = k·h.
//! Repulsive below R/3 and attractive from R/3 to R for a negative coefficient; S(0) = 1.

use super::PairShape;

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
