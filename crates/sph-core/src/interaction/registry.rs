//! The registry of interaction models: each model's file declares one [`ModelEntry`] (its
//! name in scene files, its fluid and solid shapes, whether it adds the curvature term, the
//! discrete ratios measured for its calibration), and [`MODELS`] lists them. Adding a model is
//! its file, its [`InteractionModel`] variant and one line here.

use super::dpd::DpdSettings;
use super::{InteractionModel, InteractionShape, akinci, akinci2013, cosine, dpd};

/// One Young–Laplace measurement of a model's discrete ratio: γ of the simulated drops over
/// the continuum estimate, at R = `interaction_ratio`·h (how each was measured:
/// `crate::calibration::surface_tension`, docs/validation.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeasuredRatio {
    /// k = R/h.
    pub interaction_ratio: f32,
    /// γ measured over the continuum γ.
    pub ratio: f64,
}

impl MeasuredRatio {
    /// The point (k, ratio).
    pub const fn at(interaction_ratio: f32, ratio: f64) -> Self {
        Self { interaction_ratio, ratio }
    }
}

/// What a model is.
#[derive(Clone, Copy, Debug)]
pub struct ModelEntry {
    /// Its variant.
    pub model: InteractionModel,
    /// Its name in scene files.
    pub name: &'static str,
    /// The fluid–fluid shape at k = `ratio` for support `h` (`dpd`: the `dpd` model's terms).
    pub fluid_shape: fn(ratio: f32, dpd: &DpdSettings, h: f32) -> InteractionShape,
    /// The fluid–solid shape.
    pub solid_shape: fn(ratio: f32, dpd: &DpdSettings, h: f32) -> InteractionShape,
    /// Whether it adds Akinci 2013's curvature term, once per step.
    pub curvature_term: bool,
    /// Its measured discrete ratios, in increasing k (empty: never measured).
    pub measured_ratios: &'static [MeasuredRatio],
}

/// Every model, one line each.
pub const MODELS: [ModelEntry; 4] = [cosine::MODEL, dpd::MODEL, akinci::MODEL, akinci2013::MODEL];

impl InteractionModel {
    /// The model's registry entry.
    pub fn entry(self) -> &'static ModelEntry {
        MODELS.iter().find(|m| m.model == self).expect("every model has an entry")
    }
}
