//! Baseline detector: the colour-field gradient (the usual SPH surface indicator, e.g. Müller
//! et al. 2003's surface-tension normal). With c ≡ 1 on the particles,
//!
//! ```text
//! ∇c_i = Σ_j V_j ∇W(x_i − x_j, h),   V_j = Δx³,
//! ```
//!
//! vanishes in a uniform bulk and grows where neighbours are missing on one side. A particle is
//! surface if |∇c_i| exceeds a fraction of the value a particle on a flat face of the lattice
//! reads ([`flat_face_colour_gradient`], computed from the lattice, not typed in). The default
//! fraction ½ puts the threshold midway between the bulk (0) and a flat face.
//!
//! The kernel is the crate's cubic spline ([`CubicSpline`]), whose gradient vanishes at r = h,
//! so the lattice neighbours sitting exactly at h = 2Δx contribute nothing and rounding cannot
//! change a perfect lattice's result.
//!
//! What the paper criticises shows up in tests/surface_detection.rs: |∇c| measures an
//! imbalance of the neighbourhood, not whether a side is open, so it reads 0 for a lone
//! particle (no neighbours, no gradient: called interior), it is blurred over the kernel's
//! reach (particles one layer below a curved or jittered surface cross the threshold), and
//! thin covering layers and concave surfaces weaken it.

use super::{PAR_MIN_LEN, SortedScratch, SurfaceClassifier, SurfaceParamsError, check_fraction, check_lattice};
use crate::kernels::{CubicSpline, Kernel, lattice_neighbourhood};
use glam::Vec3;
use rayon::prelude::*;

/// Default threshold as a fraction of [`flat_face_colour_gradient`].
pub const DEFAULT_FACE_FRACTION: f32 = 0.5;

/// |∇c| of a particle in the middle of a flat face of a simple-cubic lattice of spacing `dx`:
/// the sum over the lattice neighbours within `h` on one side of the face plane (offset
/// z ≤ 0, the particle's own layer included), with the cubic spline and V = Δx³.
pub fn flat_face_colour_gradient(dx: f32, h: f32) -> f32 {
    let kernel = CubicSpline::new(h);
    let sum: Vec3 =
        lattice_neighbourhood(dx, h).iter().filter(|o| o.z <= 0.0).map(|&o| kernel.gradient(-o, o.length())).sum();
    (sum * dx.powi(3)).length()
}

/// The colour-gradient detector with its reusable scratch.
#[derive(Clone, Debug)]
pub struct ColourGradientDetector {
    kernel: CubicSpline,
    volume: f32,
    threshold: f32,
    scratch: SortedScratch,
}

impl ColourGradientDetector {
    /// Surface if |∇c_i| > `face_fraction` × [`flat_face_colour_gradient`]`(dx, h)`.
    pub fn new(dx: f32, h: f32, face_fraction: f32) -> Result<Self, SurfaceParamsError> {
        check_lattice(dx, h)?;
        check_fraction("face_fraction", face_fraction)?;
        let threshold = face_fraction * flat_face_colour_gradient(dx, h);
        Ok(Self { kernel: CubicSpline::new(h), volume: dx.powi(3), threshold, scratch: SortedScratch::default() })
    }

    /// The default: threshold at [`DEFAULT_FACE_FRACTION`] of a flat face's |∇c|.
    pub fn for_lattice(dx: f32, h: f32) -> Result<Self, SurfaceParamsError> {
        Self::new(dx, h, DEFAULT_FACE_FRACTION)
    }

    /// The |∇c| above which a particle is surface (units 1/length).
    pub fn threshold(&self) -> f32 {
        self.threshold
    }
}

impl SurfaceClassifier for ColourGradientDetector {
    fn name(&self) -> &'static str {
        "colour_gradient"
    }

    fn classify(&mut self, positions: &[Vec3], bodies: Option<&[u32]>, surface: &mut [bool]) {
        assert_eq!(surface.len(), positions.len(), "one output flag per position");
        let (kernel, volume, threshold) = (self.kernel, self.volume, self.threshold);
        let h_sq = kernel.support() * kernel.support();
        let (sorted, flags) = self.scratch.prepare(positions, bodies, kernel.support());
        flags.par_iter_mut().with_min_len(PAR_MIN_LEN).enumerate().for_each(|(i, is_surface)| {
            let mut grad = Vec3::ZERO;
            sorted.for_each_candidate(i, |_, xji| {
                let r_sq = xji.length_squared();
                if r_sq < h_sq {
                    grad += kernel.gradient(-xji, r_sq.sqrt());
                }
            });
            *is_surface = (grad * volume).length() > threshold;
        });
        self.scratch.scatter(surface);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DX: f32 = 0.01;

    #[test]
    fn a_lattice_face_reads_the_calibration_value_and_the_bulk_zero() {
        let face = flat_face_colour_gradient(DX, 2.0 * DX);
        // Only the layer below contributes at h = 2Δx; Δx³ ∇W scales as 1/Δx.
        assert!(face > 0.0 && (face * DX - flat_face_colour_gradient(1.0, 2.0)).abs() < 1e-4, "{face}");
        let mut d = ColourGradientDetector::for_lattice(DX, 2.0 * DX).expect("valid");
        assert!((d.threshold() - 0.5 * face).abs() <= 1e-6 * face);
        let block = crate::surface::test_lattice([6; 3], DX);
        let mut surface = vec![false; block.len()];
        d.classify(&block, None, &mut surface);
        assert_eq!(surface.iter().filter(|&&s| s).count(), 6 * 6 * 6 - 4 * 4 * 4);
    }

    #[test]
    fn a_lone_particle_reads_interior_the_baselines_blind_spot() {
        let mut d = ColourGradientDetector::for_lattice(DX, 2.0 * DX).expect("valid");
        let mut surface = [true];
        d.classify(&[Vec3::ZERO], None, &mut surface);
        assert_eq!(surface, [false]);
    }

    #[test]
    fn bad_fractions_are_rejected() {
        for f in [0.0, -0.5, f32::NAN, f32::INFINITY] {
            assert!(matches!(ColourGradientDetector::new(DX, 2.0 * DX, f), Err(SurfaceParamsError::Fraction { .. })));
        }
    }
}
