//! The phase-pair coefficient table c_ab of the pairwise interaction force
//! (docs/design.md#the-phase-table): square over all phases (fluids and solids), symmetric, and
//! complete: a pair no `[[interaction]]` entry names is 0 (no interaction; validation warns
//! about such pairs).
//!
//! An entry gives c directly, or a surface tension γ for a fluid with itself (converted by the
//! calibration of docs/interaction.md#calibration), or a contact angle for a fluid on a solid
//! (converted by the scene's wetting relation, [`crate::calibration::wetting`]). Self-pairs are resolved
//! first, since a contact angle is relative to the fluid's own cohesion c_ββ.

use super::PhaseKind;
use super::PhaseTable;
use crate::calibration::surface_tension;
use crate::calibration::wetting::{
    ContactAngle, ThreePhase, WettingError, WettingRelation, contact_angle, contact_angle_three_phase,
    solid_fluid_coefficient_for_angle, weighted_coefficient,
};
use crate::interaction::InteractionModel;
use crate::interaction::InteractionShape;

/// Where a coefficient came from, for `sphrs info` and `sphrs wetting`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CoefficientSource {
    /// No entry: 0.
    Unset,
    /// `c = …`.
    Given,
    /// `surface_tension = γ` (N/m).
    SurfaceTension(f64),
    /// `contact_angle_deg = θ` under a relation.
    ContactAngle(f64, WettingRelation),
}

/// As `sphrs info` prints it: `unset`, `c`, `surface_tension = 0.0728 N/m`,
/// `contact_angle_deg = 60 (vacuum relation)`.
impl std::fmt::Display for CoefficientSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // The scene gave these as f32; printing them as f32 shows what was written.
        match self {
            Self::Unset => f.write_str("unset"),
            Self::Given => f.write_str("c"),
            Self::SurfaceTension(g) => write!(f, "surface_tension = {} N/m", *g as f32),
            Self::ContactAngle(t, r) => write!(f, "contact_angle_deg = {} ({} relation)", *t as f32, r.name()),
        }
    }
}

/// How one pair's coefficient is given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PairValue {
    /// c directly.
    Coefficient(f32),
    /// For a fluid with itself: a surface tension γ (N/m).
    SurfaceTension(f32),
    /// For a fluid–solid pair: a contact angle (degrees).
    ContactAngle(f32),
}

/// One `[[interaction]]` entry with its phases as table indices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairEntry {
    /// First phase.
    pub a: usize,
    /// Second phase.
    pub b: usize,
    /// The value given.
    pub value: PairValue,
}

/// What converting the entries takes.
#[derive(Clone, Debug)]
pub struct CoefficientSetup<'a> {
    /// The fluid shape `surface_tension` entries are calibrated for.
    pub shape: &'a InteractionShape,
    /// Its model.
    pub model: InteractionModel,
    /// k = R/h.
    pub ratio: f32,
    /// The factor given `c` values are scaled by ((reference Δx/Δx)⁵ of `coefficient_spacing`).
    pub given_scale: f64,
    /// The relation contact angles are converted with.
    pub relation: WettingRelation,
    /// The measured curve of the scene's boundary (`measured` or `measured_smooth`).
    pub measured: WettingRelation,
    /// Why that measured calibration does not apply, if it does not.
    pub uncalibrated: Option<String>,
}

/// An `[[interaction]]` entry whose coefficient cannot be represented: `index` is its place
/// among the entries (the scene's `interaction[index]`).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct UnresolvedPair {
    /// The entry's index.
    pub index: usize,
    /// What went wrong, and what would be valid.
    pub message: String,
}

/// `c` as the f32 the table stores, or why it cannot be: a value that overflows, or one that
/// was meant to be non-zero and underflows to 0 (a `surface_tension` at an extreme rest
/// density or spacing), would silently change the physics.
fn representable(index: usize, c: f64, given: PairValue) -> Result<f32, UnresolvedPair> {
    let stored = c as f32;
    let meant_nonzero = !matches!(given, PairValue::Coefficient(g) if g == 0.0);
    if stored.is_finite() && (stored != 0.0 || !meant_nonzero) {
        return Ok(stored);
    }
    Err(UnresolvedPair {
        index,
        message: format!(
            "resolves to c = {c:e}, which single precision holds as {stored}: the rest densities, `particle_spacing` \
             or `coefficient_spacing` are too extreme for this value (c scales as γ/(ρ0²R⁵))"
        ),
    })
}

/// c_ab for every ordered pair of phases (symmetric).
#[derive(Clone, Debug, PartialEq)]
pub struct CoefficientTable {
    phases: usize,
    c: Vec<f32>,
    source: Vec<CoefficientSource>,
    /// The measured curve of the scene's boundary, and why it does not apply to the scene, if
    /// it does not.
    measured: WettingRelation,
    uncalibrated: Option<String>,
}

impl CoefficientTable {
    /// Builds the table from `entries` (a validated scene's `[[interaction]]` entries with
    /// their phases resolved): given values first, surface tensions converted by the
    /// calibration of `setup`, then contact angles, which need the fluid's self-coefficient.
    pub fn new(
        entries: &[PairEntry],
        phases: &PhaseTable,
        setup: &CoefficientSetup<'_>,
    ) -> Result<Self, UnresolvedPair> {
        let n = phases.len();
        let mut table = Self {
            phases: n,
            c: vec![0.0; n * n],
            source: vec![CoefficientSource::Unset; n * n],
            measured: setup.measured,
            uncalibrated: setup.uncalibrated.clone(),
        };
        for (index, entry) in entries.iter().enumerate() {
            let (a, b) = (entry.a, entry.b);
            let (c, source) = match entry.value {
                PairValue::Coefficient(c) => (c as f64 * setup.given_scale, CoefficientSource::Given),
                PairValue::SurfaceTension(gamma) => {
                    let rho0 = phases.get(a).rest_density as f64;
                    let c = surface_tension::coefficient_for_surface_tension(
                        setup.shape,
                        setup.model,
                        setup.ratio,
                        gamma as f64,
                        rho0,
                    );
                    (c, CoefficientSource::SurfaceTension(gamma as f64))
                }
                PairValue::ContactAngle(_) => continue,
            };
            table.set(a, b, representable(index, c, entry.value)?, source);
        }
        for (index, entry) in entries.iter().enumerate() {
            let PairValue::ContactAngle(theta) = entry.value else { continue };
            let (a, b) = (entry.a, entry.b);
            let fluid = if phases.get(a).kind == PhaseKind::Fluid { a } else { b };
            let c_fluid = table.get(fluid, fluid) as f64;
            // Validation makes sure the fluid has a cohesion entry; a value that underflowed to
            // 0 in f32 (an extreme density or spacing) still leaves nothing to be relative to.
            let c = solid_fluid_coefficient_for_angle(setup.relation, theta as f64, c_fluid).map_err(|e| {
                UnresolvedPair { index, message: format!("the contact angle {theta}° cannot be resolved: {e}") }
            })?;
            table.set(
                a,
                b,
                representable(index, c, entry.value)?,
                CoefficientSource::ContactAngle(theta as f64, setup.relation),
            );
        }
        Ok(table)
    }

    fn set(&mut self, a: usize, b: usize, c: f32, source: CoefficientSource) {
        let n = self.phases;
        for (i, j) in [(a, b), (b, a)] {
            self.c[i * n + j] = c;
            self.source[i * n + j] = source;
        }
    }

    /// c_ab.
    #[inline]
    pub fn get(&self, a: usize, b: usize) -> f32 {
        self.c[a * self.phases + b]
    }

    /// The table as a plain row-major n×n array (c_ab at a·n + b), as a device buffer takes it.
    pub fn as_slice(&self) -> &[f32] {
        &self.c
    }

    /// Whether any coefficient involving a fluid is non-zero: only then does a scene have a
    /// pairwise interaction force.
    pub fn involves_fluid(&self, phases: &PhaseTable) -> bool {
        let n = self.phases;
        (0..n * n).any(|k| self.c[k] != 0.0 && phases.get(k / n).kind == PhaseKind::Fluid)
    }

    /// Where c_ab came from.
    pub fn source(&self, a: usize, b: usize) -> CoefficientSource {
        self.source[a * self.phases + b]
    }

    /// Number of phases.
    pub fn len(&self) -> usize {
        self.phases
    }

    /// True for a scene without phases.
    pub fn is_empty(&self) -> bool {
        self.phases == 0
    }

    /// The measured curve the `measured` column of [`CoefficientTable::contact_angles`] is:
    /// the one of the scene's boundary.
    pub fn measured_relation(&self) -> WettingRelation {
        self.measured
    }

    /// The contact angle every relation predicts for every fluid β on every solid σ, alone
    /// and surrounded by each other fluid α, from the weighted coefficients c̄ (a solid's
    /// boundary particles carry the fluid's rest density, so c̄_σβ = ρ_β²·c_σβ); the measured
    /// one is the curve of the scene's boundary.
    pub fn contact_angles(&self, phases: &PhaseTable) -> Vec<ContactAnglePrediction> {
        let kind = |p: usize| phases.get(p).kind;
        let rho = |p: usize| phases.get(p).rest_density as f64;
        let c = |a: usize, b: usize| self.get(a, b) as f64;
        let fluids: Vec<usize> = (0..self.phases).filter(|&p| kind(p) == PhaseKind::Fluid).collect();
        let solids: Vec<usize> = (0..self.phases).filter(|&p| kind(p) == PhaseKind::Solid).collect();
        let mut out = Vec::new();
        for &solid in &solids {
            for &beta in &fluids {
                let solid_beta = weighted_coefficient(c(solid, beta), rho(beta), rho(beta));
                let beta_beta = weighted_coefficient(c(beta, beta), rho(beta), rho(beta));
                let angles = WettingRelation::ALL.map(|r| match (&self.uncalibrated, r) {
                    (Some(why), WettingRelation::Measured) => Err(WettingError::OtherConditions(why.clone())),
                    (None, WettingRelation::Measured) => contact_angle(self.measured, solid_beta, beta_beta),
                    _ => contact_angle(r, solid_beta, beta_beta),
                });
                out.push(ContactAnglePrediction { fluid: beta, solid, surrounding: None, angles });
                for &alpha in fluids.iter().filter(|&&a| a != beta) {
                    let three = ThreePhase {
                        alpha_alpha: weighted_coefficient(c(alpha, alpha), rho(alpha), rho(alpha)),
                        beta_beta,
                        alpha_beta: weighted_coefficient(c(alpha, beta), rho(alpha), rho(beta)),
                        solid_alpha: weighted_coefficient(c(solid, alpha), rho(alpha), rho(alpha)),
                        solid_beta,
                    };
                    let angles = WettingRelation::ALL.map(|r| contact_angle_three_phase(r, &three));
                    out.push(ContactAnglePrediction { fluid: beta, solid, surrounding: Some(alpha), angles });
                }
            }
        }
        out
    }
}

/// A predicted contact angle of fluid `fluid` on `solid`, alone or inside `surrounding`.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactAnglePrediction {
    /// The fluid β whose angle this is (measured through β).
    pub fluid: usize,
    /// The solid σ.
    pub solid: usize,
    /// The fluid α around the drop, or None for vacuum/ghost air.
    pub surrounding: Option<usize>,
    /// The prediction of each relation, in the order of [`WettingRelation::ALL`].
    pub angles: [Result<ContactAngle, WettingError>; 3],
}
