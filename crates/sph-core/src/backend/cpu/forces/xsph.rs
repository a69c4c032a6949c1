//! XSPH velocity smoothing (Monaghan 1989): after integration,
//! v_i ← v_i + ε Σ_j (1/n0) W_ij (v_j − v_i), a filter that damps particle noise. Off by
//! default (`simulation.xsph = 0`). It is symmetric per pair, so momentum is conserved
//! for equal masses.

use crate::kernels::Kernel;
use crate::neighbours::NeighbourList;
use glam::Vec3;
use rayon::prelude::*;

/// Applies XSPH with strength `epsilon` using this step's fluid neighbour list; `scratch`
/// is a reusable buffer of the same length as `velocity`.
pub fn apply<K: Kernel>(
    epsilon: f32,
    kernel: &K,
    rest_number_density: f32,
    position: &[Vec3],
    velocity: &mut [Vec3],
    neighbours: &NeighbourList,
    scratch: &mut Vec<Vec3>,
) {
    scratch.clear();
    scratch.extend_from_slice(velocity);
    let old = &scratch[..];
    let scale = epsilon / rest_number_density;
    velocity.par_iter_mut().enumerate().for_each(|(i, v)| {
        let mut dv = Vec3::ZERO;
        for &j in neighbours.pairs(i).0 {
            let j = j as usize;
            dv += (old[j] - old[i]) * kernel.value((position[i] - position[j]).length());
        }
        *v = old[i] + dv * scale;
    });
}
