//! What the simulator's coefficients mean physically, as measured: the surface tension a
//! pair coefficient gives ([`surface_tension`]), the contact angle an adhesion gives
//! ([`contact_angle`], with its sweep data), and the wetting algebra that relates coefficients
//! to contact angles ([`wetting`], Eqs. 6–10). Each measurement holds for the interaction
//! set-up it was made with ([`InteractionSetup`]); docs/interaction.md tells how each was
//! measured.

pub mod contact_angle;
pub mod surface_tension;
pub mod wetting;

use crate::interaction::InteractionModel;
use crate::interaction::dpd::DpdSettings;
use crate::kernels::KernelChoice;

/// The settings a calibration depends on.
#[derive(Clone, Debug, PartialEq)]
pub struct InteractionSetup {
    /// The kernel pair.
    pub kernel: KernelChoice,
    /// The interaction model.
    pub interaction_model: InteractionModel,
    /// k = R/h.
    pub interaction_ratio: f32,
    /// h/Δx.
    pub support_ratio: f32,
    /// The `dpd` model's terms.
    pub dpd: DpdSettings,
    /// How solids act on the fluid: the contact angle a coefficient gives depends on it (the
    /// surface tension does not).
    pub boundary: crate::wall::BoundaryMethod,
}
