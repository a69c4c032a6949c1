//! The CPU pair loop of the paper's interaction force (Eqs. 3–5, 11), a [`PredictedForce`]:
//! Algorithm 1 evaluates it from the predicted positions inside the PCISPH loop, S at the
//! predicted distance |x*_j − x*_i|, applied along x_j − x_i of the step's start, where the
//! particles move from (a force along x*_j − x*_i would not be central there and would not
//! conserve angular momentum). The shapes and their tables are [`crate::interaction`]'s.

use super::{FluidContext, PredictedForce};
use crate::interaction::{InteractionShape, PairShape, ShapeTable};
use crate::model::InteractionParams;
use crate::phase::coefficients::CoefficientTable;
use crate::phase::{PhaseKind, PhaseTable};
use glam::Vec3;
use rayon::prelude::*;

/// The pairwise force of every phase pair, ready for the solver loop.
#[derive(Clone, Debug)]
pub struct PairwiseForce {
    shape: InteractionShape,
    table: ShapeTable,
    /// The fluid–solid shape: the same as `table` except for the `akinci2013` adhesion kernel.
    solid_table: ShapeTable,
    phases: usize,
    /// c_ab·m_a·m_b for fluid pairs and c_aσ·m_a·ρ0_a for fluid–solid pairs (times ψ_b per
    /// boundary particle); row a, column b. Symmetric in the fluid block, so f_j←i = −f_i←j to
    /// the bit.
    factor: Vec<f32>,
    /// c_ab alone, and the masses, for two-phase particles whose coefficient mixes the table
    /// (Eq. 11, [`crate::bubbles::film`]).
    coefficient: Vec<f32>,
    mass: Vec<f32>,
    rest_density: Vec<f32>,
    films: bool,
    /// The one fluid–fluid factor when every fluid particle is of one phase (most scenes):
    /// the pair loop then reads no phase and no table entry per neighbour.
    uniform_fluid_factor: Option<f32>,
    fluid_pairs: bool,
    solid_pairs: bool,
    /// [x(t), x*] of every fluid particle, rebuilt per evaluation: a pair reads both from one
    /// place.
    positions: Vec<[Vec3; 2]>,
}

impl PairwiseForce {
    /// The force of `table` with the shapes of `params`; None when every coefficient involving
    /// a fluid is 0.
    pub fn new(params: &InteractionParams, table: &CoefficientTable, phases: &PhaseTable) -> Option<Self> {
        let n = phases.len();
        let mut factor = vec![0.0f32; n * n];
        let (mut fluid_pairs, mut solid_pairs) = (false, false);
        for a in 0..n {
            for b in 0..n {
                let (pa, pb) = (phases.get(a), phases.get(b));
                let c = table.get(a, b);
                if c == 0.0 || pa.kind != PhaseKind::Fluid {
                    continue;
                }
                factor[a * n + b] = match pb.kind {
                    PhaseKind::Fluid => {
                        fluid_pairs = true;
                        c * (pa.mass * pb.mass)
                    }
                    PhaseKind::Solid => {
                        solid_pairs = true;
                        c * (pa.mass * pa.rest_density)
                    }
                };
            }
        }
        let coefficient = (0..n * n).map(|k| table.get(k / n, k % n)).collect();
        let fluids: Vec<usize> = (0..n).filter(|&a| phases.get(a).kind == PhaseKind::Fluid).collect();
        let uniform_fluid_factor = (fluids.len() == 1).then(|| factor[fluids[0] * n + fluids[0]]);
        (fluid_pairs || solid_pairs).then(|| Self {
            shape: params.shape,
            table: params.table.clone(),
            solid_table: params.solid_table.clone(),
            phases: n,
            factor,
            coefficient,
            mass: phases.iter().map(|p| p.mass).collect(),
            rest_density: phases.iter().map(|p| p.rest_density).collect(),
            films: false,
            uniform_fluid_factor,
            fluid_pairs,
            solid_pairs,
            positions: Vec::new(),
        })
    }

    /// The shape in use.
    pub fn shape(&self) -> &InteractionShape {
        &self.shape
    }

    /// Reads the particles' film fractions (bubbles): every pair then mixes the table by
    /// Eq. 11 instead of reading one entry.
    pub fn with_films(mut self) -> Self {
        self.films = true;
        // A film phase may interact where the particles' own phases do not.
        self.fluid_pairs = true;
        self.solid_pairs = true;
        self
    }

    /// Room for `capacity` fluid particles in the per-evaluation buffer, so that the step
    /// loop does not allocate.
    pub fn with_capacity(mut self, capacity: usize) -> Self {
        self.positions.reserve(capacity);
        self
    }

    /// c_pq·m_p·m_q with the compositions of fluid particles i, j (Eq. 11).
    #[inline]
    fn film_factor(&self, fluid: &crate::particles::FluidParticles, i: usize, j: usize) -> f32 {
        let n = self.phases;
        let c = |p: u16, q: u16| self.coefficient[p as usize * n + q as usize];
        let (pi, pj) = (fluid.phase[i], fluid.phase[j]);
        crate::bubbles::film::pair_coefficient(c, composition(fluid, i), composition(fluid, j))
            * (self.mass[pi as usize] * self.mass[pj as usize])
    }

    /// c_iσ·m_i·ρ0_i of fluid particle i with solid phase σ (Eq. 11 against a single phase).
    #[inline]
    fn film_solid_factor(&self, fluid: &crate::particles::FluidParticles, i: usize, solid: u16) -> f32 {
        let n = self.phases;
        let c = |p: u16, q: u16| self.coefficient[p as usize * n + q as usize];
        let pi = fluid.phase[i] as usize;
        crate::bubbles::film::single_coefficient(c, composition(fluid, i), solid)
            * (self.mass[pi] * self.rest_density[pi])
    }
}

fn composition(fluid: &crate::particles::FluidParticles, i: usize) -> crate::bubbles::film::Composition {
    crate::bubbles::film::Composition { phase: fluid.phase[i], film_phase: fluid.film_phase[i], film: fluid.film[i] }
}

impl PredictedForce for PairwiseForce {
    fn name(&self) -> &'static str {
        "pairwise interaction"
    }

    fn radius(&self) -> f32 {
        self.shape.radius()
    }

    fn acceleration(&mut self, ctx: &FluidContext<'_>, x: &[Vec3], accel: &mut [Vec3]) {
        self.positions.clear();
        self.positions.par_extend(ctx.fluid.position.par_iter().zip(x).map(|(&now, &pred)| [now, pred]));
        match (self.films, self.uniform_fluid_factor) {
            (true, _) => self.accumulate::<true, false>(ctx, accel),
            (false, Some(_)) => self.accumulate::<false, true>(ctx, accel),
            (false, None) => self.accumulate::<false, false>(ctx, accel),
        }
    }
}

impl PairwiseForce {
    /// The force sum; `FILMS` selects Eq. 11's mixed coefficients over the table's entries,
    /// `UNIFORM` one factor for every fluid pair (compile-time switches, so that scenes
    /// without bubbles pay nothing for them). Each fluid pair is evaluated once, by its lower
    /// index, and added to both particles: the R-list holds only the pairs j > i or, when the
    /// surface detector needs every pair, sorted rows whose ends are those pairs; the list's
    /// slabs keep the two writes of parallel rows apart.
    fn accumulate<const FILMS: bool, const UNIFORM: bool>(&self, ctx: &FluidContext<'_>, accel: &mut [Vec3]) {
        let fluid = ctx.fluid;
        let boundary = ctx.boundary;
        let (table, solid_table) = (&self.table, &self.solid_table);
        let n = self.phases;
        let uniform = self.uniform_fluid_factor.unwrap_or(0.0);
        accel.par_iter_mut().for_each(|a| *a = Vec3::ZERO);
        if self.fluid_pairs {
            let list = ctx.fluid_interaction_neighbours;
            let once = list.lists_each_pair_once();
            let fluid_position = |j: usize| self.positions[j];
            list.for_each_slab(accel, |slab, window, offset| {
                for i in slab {
                    let (neighbours, inverse) = list.pairs_with_inverse_distance(i);
                    let later = if once { 0 } else { neighbours.partition_point(|&j| j as usize <= i) };
                    let (neighbours, inverse) = (&neighbours[later..], &inverse[later..]);
                    let xi = self.positions[i];
                    let row = fluid.phase[i] as usize * n;
                    let mirror = |j: usize, term: Vec3| window[j - offset] -= term;
                    let force = if FILMS {
                        table.pair_sum_mirrored(
                            xi,
                            neighbours,
                            inverse,
                            fluid_position,
                            |j| self.film_factor(fluid, i, j),
                            mirror,
                        )
                    } else if UNIFORM {
                        table.pair_sum_mirrored(xi, neighbours, inverse, fluid_position, |_| uniform, mirror)
                    } else {
                        table.pair_sum_mirrored(
                            xi,
                            neighbours,
                            inverse,
                            fluid_position,
                            |j| self.factor[row + fluid.phase[j] as usize],
                            mirror,
                        )
                    };
                    window[i - offset] += force;
                }
            });
        }
        accel.par_iter_mut().enumerate().for_each(|(i, a)| {
            let mut force = *a;
            if self.solid_pairs {
                let xi = self.positions[i];
                let wall_position = |b: usize| [boundary.position[b]; 2];
                let row = fluid.phase[i] as usize * n;
                let (walls, inverse) = ctx.boundary_interaction_neighbours.pairs_with_inverse_distance(i);
                force += if FILMS {
                    solid_table.pair_sum(xi, walls, inverse, wall_position, |b| {
                        self.film_solid_factor(fluid, i, boundary.phase[b]) * boundary.volume[b]
                    })
                } else {
                    solid_table.pair_sum(xi, walls, inverse, wall_position, |b| {
                        self.factor[row + boundary.phase[b] as usize] * boundary.volume[b]
                    })
                };
                // Smooth walls: the sum's continuum limit, along the normal.
                force += ctx.walls.adhesion(i, xi[0], xi[1], |phase| {
                    if FILMS { self.film_solid_factor(fluid, i, phase) } else { self.factor[row + phase as usize] }
                });
            }
            *a = force / ctx.phases.get(fluid.phase[i] as usize).mass;
        });
    }
}
