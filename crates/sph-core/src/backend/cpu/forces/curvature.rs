//! The curvature ("surface area minimisation") term of the Akinci 2013 baseline
//! ([`crate::interaction::akinci2013`] states the model), evaluated once per step at x(t).

use super::{FluidContext, NonPressureForce};
use crate::interaction::AkinciCohesion;
use crate::phase::PhaseKind;
use crate::phase::PhaseTable;
use crate::phase::coefficients::CoefficientTable;
use glam::Vec3;
use rayon::prelude::*;

/// The curvature term of Akinci 2013 between fluid particles within h.
#[derive(Debug)]
pub struct AkinciCurvature {
    phases: usize,
    /// γ_ab·2m_b/(m_a + m_b) with γ_ab = −c_ab/|C(0; R)| for fluid pairs, 0 otherwise: the
    /// acceleration of an a particle per unit n_i − n_j.
    gamma: Vec<f32>,
    /// n_i, reused every step.
    normals: Vec<Vec3>,
}

impl AkinciCurvature {
    /// The term for `table`'s fluid pairs with cohesion radius `radius`; None when no fluid
    /// pair has a coefficient.
    pub fn new(table: &CoefficientTable, phases: &PhaseTable, radius: f32, capacity: usize) -> Option<Self> {
        let n = phases.len();
        let c0 = AkinciCohesion::new(radius).cohesion_at_zero();
        let mut gamma = vec![0.0f32; n * n];
        for a in 0..n {
            for b in 0..n {
                let (pa, pb) = (phases.get(a), phases.get(b));
                if pa.kind == PhaseKind::Fluid && pb.kind == PhaseKind::Fluid {
                    gamma[a * n + b] = -table.get(a, b) / c0 * (2.0 * pb.mass / (pa.mass + pb.mass));
                }
            }
        }
        gamma.iter().any(|&g| g != 0.0).then(|| Self { phases: n, gamma, normals: Vec::with_capacity(capacity) })
    }
}

impl NonPressureForce for AkinciCurvature {
    fn name(&self) -> &'static str {
        "Akinci 2013 curvature"
    }

    fn add_acceleration(&mut self, ctx: &FluidContext<'_>, accel: &mut [Vec3]) {
        let fluid = ctx.fluid;
        self.normals.clear();
        let scale = ctx.h / ctx.rest_number_density;
        self.normals.par_extend((0..fluid.len()).into_par_iter().map(|i| {
            let (_, gradients) = ctx.fluid_neighbours.pairs(i);
            gradients.iter().copied().sum::<Vec3>() * scale
        }));
        let normals = &self.normals;
        let n = self.phases;
        accel.par_iter_mut().enumerate().for_each(|(i, a)| {
            let row = fluid.phase[i] as usize * n;
            let mut sum = Vec3::ZERO;
            for &j in ctx.fluid_neighbours.pairs(i).0 {
                let j = j as usize;
                sum -= (normals[i] - normals[j]) * self.gamma[row + fluid.phase[j] as usize];
            }
            // F_i / m_i = −Σ γ_ab·(2m_j/(m_i + m_j))·(n_i − n_j).
            *a += sum;
        });
    }
}
