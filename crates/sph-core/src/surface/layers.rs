//! Layer-by-layer peeling (the paper's Fig. 6): layer 0 is the surface of the whole set; those
//! particles are removed and the detector runs again on the rest, whose surface is layer 1,
//! and so on. It shows that a detector finds one layer of particles, not a band.

use super::SurfaceClassifier;
use glam::Vec3;

/// The layer index of a particle that was not peeled within the allowed number of layers.
pub const NOT_PEELED: u32 = u32::MAX;

/// The layer of every `positions[i]`: 0 for the surface, 1 for the surface of the rest, …, up
/// to `max_layers − 1`, and [`NOT_PEELED`] for the particles left after `max_layers` layers.
/// With `bodies`, each layer is detected within bodies. Stops early when a layer comes out
/// empty, since detecting the same set again would give the same result.
///
/// Allocates the remaining subset on each call (it is an analysis, not a per-step routine);
/// the classifier's own scratch is reused across layers.
///
/// # Panics
///
/// If `bodies` is given and not as long as `positions`.
pub fn peel_layers<C: SurfaceClassifier + ?Sized>(
    classifier: &mut C,
    positions: &[Vec3],
    bodies: Option<&[u32]>,
    max_layers: u32,
) -> Vec<u32> {
    if let Some(b) = bodies {
        assert_eq!(b.len(), positions.len(), "one body id per position");
    }
    let mut layer = vec![NOT_PEELED; positions.len()];
    // `remaining[k]` is the caller's index of the k-th particle still in the set.
    let mut remaining: Vec<u32> = (0..positions.len() as u32).collect();
    let (mut subset, mut sub_bodies, mut flags) = (Vec::new(), Vec::new(), Vec::new());
    for l in 0..max_layers {
        if remaining.is_empty() {
            break;
        }
        subset.clear();
        subset.extend(remaining.iter().map(|&i| positions[i as usize]));
        sub_bodies.clear();
        if let Some(b) = bodies {
            sub_bodies.extend(remaining.iter().map(|&i| b[i as usize]));
        }
        flags.clear();
        flags.resize(subset.len(), false);
        classifier.classify(&subset, bodies.map(|_| sub_bodies.as_slice()), &mut flags);
        let before = remaining.len();
        let mut k = 0;
        remaining.retain(|&i| {
            let peeled = flags[k];
            k += 1;
            if peeled {
                layer[i as usize] = l;
            }
            !peeled
        });
        if remaining.len() == before {
            break;
        }
    }
    layer
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::surface::{CoverVectorDetector, CoverVectorParams};

    #[test]
    fn a_6_cube_peels_into_shells_and_the_rest_is_marked() {
        let dx = 0.01;
        let mut d = CoverVectorDetector::new(CoverVectorParams::for_support(2.0 * dx)).expect("valid");
        let points = crate::surface::test_lattice([6; 3], dx);
        let layers = peel_layers(&mut d, &points, None, 8);
        let size = |l: u32| layers.iter().filter(|&&x| x == l).count();
        assert_eq!([size(0), size(1), size(2)], [216 - 64, 64 - 8, 8]);
        assert_eq!(size(NOT_PEELED), 0);
        let two = peel_layers(&mut d, &points, None, 2);
        assert_eq!(two.iter().filter(|&&x| x == NOT_PEELED).count(), 8);
        assert!(peel_layers(&mut d, &[], None, 3).is_empty());
        assert_eq!(peel_layers(&mut d, &points, None, 0), vec![NOT_PEELED; points.len()]);
    }
}
