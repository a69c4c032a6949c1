//! The paper's pairwise interaction forces (§3–4.1; docs/design.md#the-force-convention):
//! surface tension, adhesion and fluid–fluid interaction in one form. For particles i, j of
//! phases a, b at distance r ≤ R:
//!
//!   f_i←j = c_ab · m_i · m_j · S(r) · (x_j − x_i)/r,   f_j←i = −f_i←j exactly,
//!
//! with c_ab from the phase-pair table ([`crate::phase::coefficients`]) and a shape S of support
//! R = k·h normalised to S(0) = 1. A negative c repels below the shape's zero crossing and
//! attracts beyond it. A boundary particle b of solid phase σ takes part with pseudo-mass
//! ρ0_a·ψ_b; its force on the fluid is not applied back to the static solid.
//!
//! Algorithm 1 evaluates this force from the predicted positions inside the PCISPH loop, so
//! [`PairwiseForce`] is a [`PredictedForce`]: S at the predicted distance |x*_j − x*_i|,
//! applied along x_j − x_i of the step's start, where the particles move from (a force along
//! x*_j − x*_i would not be central there and would not conserve angular momentum). It reads
//! S(r)/r from a [`ShapeTable`] in r² ([`table`]): the shapes cost a `cos` or a few powers per
//! pair, and the square root and division a few more. Each shape is one file: [`cosine`]
//! (Eq. 4, the default), [`dpd`] (Eq. 5) and [`akinci`] (Akinci 2013's cohesion kernel);
//! [`akinci2013`] completes the last into the full Akinci 2013 baseline (adhesion kernel,
//! curvature term); [`calibration`] converts a surface tension in N/m into a coefficient.

pub mod akinci;
pub mod akinci2013;
pub mod calibration;
pub mod cosine;
pub mod dpd;
pub mod table;

pub use akinci::AkinciCohesion;
pub use akinci2013::{AkinciAdhesion, AkinciCurvature};
pub use cosine::Cosine;
pub use dpd::Dpd;
pub use table::ShapeTable;

use super::{FluidContext, PredictedForce};
use crate::phase::PhaseTable;
use crate::phase::coefficients::CoefficientTable;
use crate::scene::{InteractionModel, SimulationSettings};
use glam::Vec3;
use rayon::prelude::*;

/// The radial shape S(r) of a pair force, S = 0 from `radius()` on; normalised so that
/// coefficients are comparable across models (S(0) = 1 for the cohesion shapes, peak −1 for
/// Akinci's adhesion kernel).
pub trait PairShape: Copy + Send + Sync {
    /// S(r) for r ≥ 0.
    fn value(&self, r: f32) -> f32;
    /// Support R (m).
    fn radius(&self) -> f32;
}

/// The shape a scene selects: sampled into a [`ShapeTable`] for the force, integrated directly
/// by the calibration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InteractionShape {
    /// [`Cosine`].
    Cosine(Cosine),
    /// [`Dpd`].
    Dpd(Dpd),
    /// [`AkinciCohesion`] (also the cohesion of the `akinci2013` baseline).
    Akinci(AkinciCohesion),
    /// [`AkinciAdhesion`]: the fluid–solid shape of the `akinci2013` baseline.
    AkinciAdhesion(AkinciAdhesion),
}

impl InteractionShape {
    /// The shape of `settings.interaction_model` for support radius `h`.
    pub fn for_settings(settings: &SimulationSettings, h: f32) -> Self {
        let radius = settings.interaction_ratio * h;
        match settings.interaction_model {
            InteractionModel::Cosine => Self::Cosine(Cosine::new(radius)),
            InteractionModel::Dpd => {
                let d = &settings.dpd;
                let k1 = d.k1.unwrap_or(settings.interaction_ratio);
                let k2 = d.k2.unwrap_or(default_dpd_k2(settings.interaction_ratio));
                Self::Dpd(Dpd::new(k1 * h, k2 * h, d.a.zip(d.b)))
            }
            InteractionModel::Akinci | InteractionModel::Akinci2013 => Self::Akinci(AkinciCohesion::new(radius)),
        }
    }

    /// The fluid–solid shape of `settings`: Akinci's adhesion kernel for `akinci2013`, the
    /// fluid shape otherwise.
    pub fn solid_for_settings(settings: &SimulationSettings, h: f32) -> Self {
        match settings.interaction_model {
            InteractionModel::Akinci2013 => Self::AkinciAdhesion(AkinciAdhesion::new(settings.interaction_ratio * h)),
            _ => Self::for_settings(settings, h),
        }
    }
}

/// The selected shape is itself a shape (one `match` per evaluation: fine for the table and
/// the calibration integral, which sample it once).
impl PairShape for InteractionShape {
    fn value(&self, r: f32) -> f32 {
        match self {
            Self::Cosine(s) => s.value(r),
            Self::Dpd(s) => s.value(r),
            Self::Akinci(s) => s.value(r),
            Self::AkinciAdhesion(s) => s.value(r),
        }
    }

    fn radius(&self) -> f32 {
        match self {
            Self::Cosine(s) => s.radius(),
            Self::Dpd(s) => s.radius(),
            Self::Akinci(s) => s.radius(),
            Self::AkinciAdhesion(s) => s.radius(),
        }
    }
}

/// The B term's support over h when the scene gives none: 1.0 for the refined model (k > 1),
/// Liu et al.'s 0.8 for the original (k = 1), so that the two terms never share a support.
pub fn default_dpd_k2(interaction_ratio: f32) -> f32 {
    if interaction_ratio > 1.0 { 1.0 } else { 0.8 }
}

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
    /// (Eq. 11, [`crate::phase::film`]).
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
    /// The force of `table` with `shape` (and `solid_shape` for fluid–solid pairs); None when
    /// every coefficient involving a fluid is 0.
    pub fn new(
        shape: InteractionShape,
        solid_shape: InteractionShape,
        table: &CoefficientTable,
        phases: &PhaseTable,
    ) -> Option<Self> {
        let n = phases.len();
        let mut factor = vec![0.0f32; n * n];
        let (mut fluid_pairs, mut solid_pairs) = (false, false);
        for a in 0..n {
            for b in 0..n {
                let (pa, pb) = (phases.get(a), phases.get(b));
                let c = table.get(a, b);
                if c == 0.0 || pa.kind != crate::scene::PhaseKind::Fluid {
                    continue;
                }
                factor[a * n + b] = match pb.kind {
                    crate::scene::PhaseKind::Fluid => {
                        fluid_pairs = true;
                        c * (pa.mass * pb.mass)
                    }
                    crate::scene::PhaseKind::Solid => {
                        solid_pairs = true;
                        c * (pa.mass * pa.rest_density)
                    }
                };
            }
        }
        let coefficient = (0..n * n).map(|k| table.get(k / n, k % n)).collect();
        let fluids: Vec<usize> = (0..n).filter(|&a| phases.get(a).kind == crate::scene::PhaseKind::Fluid).collect();
        let uniform_fluid_factor = (fluids.len() == 1).then(|| factor[fluids[0] * n + fluids[0]]);
        (fluid_pairs || solid_pairs).then(|| Self {
            shape,
            table: ShapeTable::new(&shape),
            solid_table: ShapeTable::new(&solid_shape),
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
        crate::phase::film::pair_coefficient(c, composition(fluid, i), composition(fluid, j))
            * (self.mass[pi as usize] * self.mass[pj as usize])
    }

    /// c_iσ·m_i·ρ0_i of fluid particle i with solid phase σ (Eq. 11 against a single phase).
    #[inline]
    fn film_solid_factor(&self, fluid: &crate::particles::FluidParticles, i: usize, solid: u16) -> f32 {
        let n = self.phases;
        let c = |p: u16, q: u16| self.coefficient[p as usize * n + q as usize];
        let pi = fluid.phase[i] as usize;
        crate::phase::film::single_coefficient(c, composition(fluid, i), solid)
            * (self.mass[pi] * self.rest_density[pi])
    }
}

fn composition(fluid: &crate::particles::FluidParticles, i: usize) -> crate::phase::film::Composition {
    crate::phase::film::Composition { phase: fluid.phase[i], film_phase: fluid.film_phase[i], film: fluid.film[i] }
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
            }
            *a = force / ctx.phases.get(fluid.phase[i] as usize).mass;
        });
    }
}
