//! Baseline detector: the neighbour count. A particle is surface if fewer particles than a
//! fraction of the full lattice's count lie within the kernel support h (the cheapest
//! indicator, used e.g. to pick candidates for surface reconstruction).
//!
//! The full count comes from the lattice ([`lattice_neighbourhood`]): 26 at h = 2Δx (the
//! 3×3×3 block; the 6 neighbours at exactly 2Δx are outside r < h). A flat face keeps 17 of
//! them, an edge 11, a corner 7; the default fraction 0.8 (threshold 20.8) sits between the
//! face and the bulk. Neighbours at r = h are a knife edge on a perfect lattice whose spacing
//! is not a binary fraction: rounding decides whether each of those 6 counts.
//!
//! What the paper criticises: the count measures density, not openness. A surface particle of
//! a concave region (the wall of a cavity) or under a compressed layer has nearly the bulk's
//! count, and jitter spreads the bulk's count over the threshold.

use super::{PAR_MIN_LEN, SortedScratch, SurfaceClassifier, SurfaceParamsError, check_fraction, check_lattice};
use crate::kernels::lattice_neighbourhood;
use glam::Vec3;
use rayon::prelude::*;

/// Default threshold as a fraction of the full lattice's neighbour count.
pub const DEFAULT_COUNT_FRACTION: f32 = 0.8;

/// The neighbour-count detector with its reusable scratch.
#[derive(Clone, Debug)]
pub struct NeighbourCountDetector {
    h: f32,
    threshold: f32,
    scratch: SortedScratch,
}

impl NeighbourCountDetector {
    /// Surface if fewer than `fraction` × (the lattice count of neighbours within `h` at
    /// spacing `dx`) neighbours lie within `h`.
    pub fn new(dx: f32, h: f32, fraction: f32) -> Result<Self, SurfaceParamsError> {
        check_lattice(dx, h)?;
        check_fraction("fraction", fraction)?;
        let full = lattice_neighbourhood(dx, h).len() as f32;
        Ok(Self { h, threshold: fraction * full, scratch: SortedScratch::default() })
    }

    /// The default: threshold at [`DEFAULT_COUNT_FRACTION`] of the full lattice count.
    pub fn for_lattice(dx: f32, h: f32) -> Result<Self, SurfaceParamsError> {
        Self::new(dx, h, DEFAULT_COUNT_FRACTION)
    }

    /// The count below which a particle is surface.
    pub fn threshold(&self) -> f32 {
        self.threshold
    }
}

impl SurfaceClassifier for NeighbourCountDetector {
    fn name(&self) -> &'static str {
        "neighbour_count"
    }

    fn classify(&mut self, positions: &[Vec3], bodies: Option<&[u32]>, surface: &mut [bool]) {
        assert_eq!(surface.len(), positions.len(), "one output flag per position");
        let (h_sq, threshold) = (self.h * self.h, self.threshold);
        let (sorted, flags) = self.scratch.prepare(positions, bodies, self.h);
        flags.par_iter_mut().with_min_len(PAR_MIN_LEN).enumerate().for_each(|(i, is_surface)| {
            let mut count = 0u32;
            sorted.for_each_candidate(i, |_, xji| count += (xji.length_squared() < h_sq) as u32);
            *is_surface = (count as f32) < threshold;
        });
        self.scratch.scatter(surface);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_threshold_is_four_fifths_of_26() {
        let d = NeighbourCountDetector::for_lattice(0.01, 0.02).expect("valid");
        assert!((d.threshold() - 0.8 * 26.0).abs() < 1e-4, "{}", d.threshold());
    }

    #[test]
    fn a_face_is_surface_and_the_centre_of_a_5_cube_interior() {
        // Δx = 1 keeps the lattice exact, so the 2Δx neighbours stay outside r < h.
        let mut points = Vec::new();
        for k in 0..5 {
            for j in 0..5 {
                for i in 0..5 {
                    points.push(Vec3::new(i as f32, j as f32, k as f32));
                }
            }
        }
        let mut d = NeighbourCountDetector::for_lattice(1.0, 2.0).expect("valid");
        let mut surface = vec![false; points.len()];
        d.classify(&points, None, &mut surface);
        assert_eq!(surface.iter().filter(|&&s| s).count(), 125 - 27);
        assert!(!surface[62]);
        let mut lone = [false];
        d.classify(&[Vec3::ZERO], None, &mut lone);
        assert_eq!(lone, [true]);
    }
}
