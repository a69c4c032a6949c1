//! Two-phase particles (§4.2; docs/surface.md#bubbles): the surface particles of a bubble hold
//! a film fraction a of the film phase α and 1 − a of the gas phase β. The coefficient between
//! two such particles mixes the phase-pair table bilinearly (Eq. 11):
//!
//!   c̃ = a·b·c_αα + (a(1−b) + (1−a)b)·c_αβ + (1−a)(1−b)·c_ββ.
//!
//! [`pair_coefficient`] is the same bilinear mixture for particles that need not share their
//! phases: each particle is a composition (own phase with weight 1 − a, film phase with weight
//! a), and c̃ is the table's bilinear form on the two compositions. It reduces to Eq. 11 for two
//! particles of one bubble, and to the table entry for single-phase particles (a = 0).

/// One particle's composition: `film` of `film_phase`, the rest of `phase`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Composition {
    /// The particle's own phase (a bubble's gas β).
    pub phase: u16,
    /// The film phase α (equal to `phase` for a single-phase particle).
    pub film_phase: u16,
    /// Film fraction a ∈ [0, 1].
    pub film: f32,
}

/// Eq. 11 for two particles of one bubble: film fractions `a` and `b`, coefficients of
/// film–film, film–gas and gas–gas.
pub fn mixed_coefficient(a: f32, b: f32, c_film_film: f32, c_film_gas: f32, c_gas_gas: f32) -> f32 {
    a * b * c_film_film + (a * (1.0 - b) + (1.0 - a) * b) * c_film_gas + (1.0 - a) * (1.0 - b) * c_gas_gas
}

/// c̃ between two compositions, with `c(p, q)` the phase-pair table.
#[inline]
pub fn pair_coefficient(c: impl Fn(u16, u16) -> f32, i: Composition, j: Composition) -> f32 {
    let (a, b) = (i.film, j.film);
    // The cross terms are summed first: swapping i and j swaps them, and x + y = y + x
    // exactly, so c̃_ij = c̃_ji to the bit and the pair force stays exactly antisymmetric.
    let cross = a * (1.0 - b) * c(i.film_phase, j.phase) + (1.0 - a) * b * c(i.phase, j.film_phase);
    (1.0 - a) * (1.0 - b) * c(i.phase, j.phase) + cross + a * b * c(i.film_phase, j.film_phase)
}

/// c̃ between a composition and a single-phase particle of phase `q` (a solid).
#[inline]
pub fn single_coefficient(c: impl Fn(u16, u16) -> f32, i: Composition, q: u16) -> f32 {
    (1.0 - i.film) * c(i.phase, q) + i.film * c(i.film_phase, q)
}

#[cfg(test)]
mod tests {
    use super::*;

    // Film α = 0, gas β = 1, a third fluid 2; a symmetric table.
    const TABLE: [[f32; 3]; 3] = [[-3.0, 1.5, 0.25], [1.5, -0.5, -2.0], [0.25, -2.0, -7.0]];
    fn c(p: u16, q: u16) -> f32 {
        TABLE[p as usize][q as usize]
    }
    fn bubble(a: f32) -> Composition {
        Composition { phase: 1, film_phase: 0, film: a }
    }

    #[test]
    fn eq_11_limits() {
        let (aa, ab, bb) = (c(0, 0), c(0, 1), c(1, 1));
        assert_eq!(mixed_coefficient(0.0, 0.0, aa, ab, bb), bb);
        assert_eq!(mixed_coefficient(1.0, 1.0, aa, ab, bb), aa);
        assert_eq!(mixed_coefficient(1.0, 0.0, aa, ab, bb), ab);
        assert_eq!(mixed_coefficient(0.0, 1.0, aa, ab, bb), ab);
    }

    #[test]
    fn eq_11_is_symmetric_and_bilinear() {
        let (aa, ab, bb) = (c(0, 0), c(0, 1), c(1, 1));
        let m = |a, b| mixed_coefficient(a, b, aa, ab, bb);
        let samples = [0.0, 0.1, 0.37, 0.5, 0.82, 1.0];
        for &a in &samples {
            for &b in &samples {
                assert!((m(a, b) - m(b, a)).abs() < 1e-6, "c̃({a}, {b}) ≠ c̃({b}, {a})");
                // Linear in a at fixed b: the midpoint of two values is the value at the midpoint.
                let (a0, a1) = (a * 0.5, 0.5 + a * 0.5);
                let mid = 0.5 * (m(a0, b) + m(a1, b));
                assert!((m(0.5 * (a0 + a1), b) - mid).abs() < 1e-5, "not linear in a at a = {a}, b = {b}");
                // Linear in b, and exactly the composition form.
                let (b0, b1) = (b * 0.5, 0.5 + b * 0.5);
                assert!((m(a, 0.5 * (b0 + b1)) - 0.5 * (m(a, b0) + m(a, b1))).abs() < 1e-5);
                assert!((pair_coefficient(c, bubble(a), bubble(b)) - m(a, b)).abs() < 1e-6);
                let water = Composition { phase: 2, film_phase: 2, film: 0.0 };
                for (x, y) in [(bubble(a), bubble(b)), (bubble(a), water)] {
                    assert_eq!(pair_coefficient(c, x, y).to_bits(), pair_coefficient(c, y, x).to_bits());
                }
            }
        }
    }

    #[test]
    fn single_phase_particles_read_the_table() {
        let water = Composition { phase: 2, film_phase: 2, film: 0.0 };
        assert_eq!(pair_coefficient(c, water, water), c(2, 2));
        assert_eq!(pair_coefficient(c, bubble(0.0), water), c(1, 2));
        // A full-film particle meets the third fluid as the film phase does.
        assert!((pair_coefficient(c, bubble(1.0), water) - c(0, 2)).abs() < 1e-6);
        assert!((pair_coefficient(c, bubble(0.3), water) - pair_coefficient(c, water, bubble(0.3))).abs() < 1e-6);
        assert!((single_coefficient(c, bubble(0.25), 2) - (0.75 * c(1, 2) + 0.25 * c(0, 2))).abs() < 1e-6);
    }
}
