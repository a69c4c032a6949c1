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
//! This module holds what every backend shares: the shapes, sampled into a [`ShapeTable`] of
//! S(r)/r in r² ([`table`]; the shapes cost a `cos` or a few powers per pair, and the square
//! root and division a few more), and the model [`registry`]. The CPU backend's pair loop is
//! `backend::cpu::forces::pairwise`. Each shape is one file: [`cosine`]
//! (Eq. 4, the default), [`dpd`] (Eq. 5) and [`akinci`] (Akinci 2013's cohesion kernel);
//! [`akinci2013`] completes the last into the full Akinci 2013 baseline (its adhesion kernel
//! here, its curvature term in the backend); [`crate::calibration`] converts
//! a surface tension in N/m into a coefficient.

pub mod akinci;
pub mod akinci2013;
pub mod cosine;
pub mod dpd;
pub mod registry;
pub mod table;

pub use akinci::AkinciCohesion;
pub use akinci2013::AkinciAdhesion;
pub use cosine::Cosine;
pub use dpd::Dpd;
pub use registry::{MODELS, MeasuredRatio, ModelEntry};
pub use table::ShapeTable;

use dpd::DpdSettings;
use serde::{Deserialize, Serialize};

/// The pairwise interaction force model (the paper's §3–4.1, docs/interaction.md), each in its
/// own file under `interaction/` with its entry in the registry.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum InteractionModel {
    /// Refined Tartakovsky–Meakin, S(r) = cos(3πr/(2R)) (the paper's Eq. 4).
    #[default]
    Cosine,
    /// Refined Liu et al., S(r) = A·W6(r, k1·h) + B·W6(r, k2·h) (Eq. 5).
    Dpd,
    /// Akinci 2013's cohesion kernel at radius R (Fig. 2f).
    Akinci,
    /// The full Akinci 2013 model: cohesion kernel, curvature term and adhesion kernel
    /// (Fig. 2g), a baseline for comparison.
    Akinci2013,
}

impl InteractionModel {
    /// The name used in scene files.
    pub fn name(self) -> &'static str {
        self.entry().name
    }
}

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
    /// The shape of `model` at k = `ratio` for support radius `h` (`dpd` sets the two terms
    /// of Eq. 5 where the model is `dpd`).
    pub fn new(model: InteractionModel, ratio: f32, dpd: &DpdSettings, h: f32) -> Self {
        (model.entry().fluid_shape)(ratio, dpd, h)
    }

    /// The fluid–solid shape of `model` (Akinci's adhesion kernel for `akinci2013`, the fluid
    /// shape for the others).
    pub fn for_solids(model: InteractionModel, ratio: f32, dpd: &DpdSettings, h: f32) -> Self {
        (model.entry().solid_shape)(ratio, dpd, h)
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
