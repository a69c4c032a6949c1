//! The engine's wetting algebra (`sph_core::calibration::wetting`): contact angle ↔ weighted pair
//! coefficients c̄ = ρ_a ρ_b c_ab. `sphrs/wetting.py` gives these functions their Python
//! signatures and documentation.

use crate::errors::value_error;
use pyo3::prelude::*;
use sph_core::calibration::wetting::{self, Clamp, ContactAngle, ThreePhase, WettingError, WettingRelation};

/// A relation by its scene-file name.
pub fn relation(name: &str) -> PyResult<WettingRelation> {
    WettingRelation::from_name(name).ok_or_else(|| {
        let names: Vec<&str> =
            WettingRelation::ALL.iter().chain(&[WettingRelation::MeasuredSmooth]).map(|r| r.name()).collect();
        value_error(format!("relation must be one of {names:?}, got {name:?}"))
    })
}

fn wetting_error(e: WettingError) -> PyErr {
    value_error(e.to_string())
}

/// A contact angle of fluid β on solid σ, measured through β.
///
/// `degrees` ∈ [0, 180]; `cosine` as the relation gives it, before clamping (it may lie
/// outside [−1, 1]); `clamp` is "none", "full_wetting" (cos θ > 1: spreads, reported as 0°)
/// or "non_wetting" (cos θ < −1: balls up, reported as 180°). `str()` prints the engine's
/// form, e.g. "0° (cos θ = 1.33 > 1: spreads completely)"; `float()` gives the degrees.
#[pyclass(module = "sphrs.wetting", name = "ContactAngle", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub struct PyContactAngle(ContactAngle);

#[pymethods]
impl PyContactAngle {
    /// θ in degrees, in [0, 180].
    #[getter]
    fn degrees(&self) -> f64 {
        self.0.degrees
    }

    /// cos θ before clamping.
    #[getter]
    fn cosine(&self) -> f64 {
        self.0.cosine
    }

    /// "none", "full_wetting" or "non_wetting".
    #[getter]
    fn clamp(&self) -> &'static str {
        match self.0.clamp {
            Clamp::None => "none",
            Clamp::FullWetting => "full_wetting",
            Clamp::NonWetting => "non_wetting",
        }
    }

    fn __float__(&self) -> f64 {
        self.0.degrees
    }

    fn __str__(&self) -> String {
        self.0.to_string()
    }

    fn __repr__(&self) -> String {
        format!("ContactAngle(degrees={}, cosine={}, clamp={:?})", self.0.degrees, self.0.cosine, self.clamp())
    }
}

/// c̄_ab = ρ_a ρ_b c_ab.
#[pyfunction]
fn _wetting_weighted_coefficient(c: f64, density_a: f64, density_b: f64) -> f64 {
    wetting::weighted_coefficient(c, density_a, density_b)
}

/// θ of fluid β on solid σ with nothing around, from c̄_σβ and c̄_ββ.
#[pyfunction]
fn _wetting_contact_angle(relation_name: &str, solid_fluid: f64, fluid_fluid: f64) -> PyResult<PyContactAngle> {
    wetting::contact_angle(relation(relation_name)?, solid_fluid, fluid_fluid)
        .map(PyContactAngle)
        .map_err(wetting_error)
}

/// The c̄_σβ that gives θ (inverse of the two-phase contact angle).
#[pyfunction]
fn _wetting_solid_fluid_coefficient_for_angle(relation_name: &str, theta_deg: f64, fluid_fluid: f64) -> PyResult<f64> {
    wetting::solid_fluid_coefficient_for_angle(relation(relation_name)?, theta_deg, fluid_fluid).map_err(wetting_error)
}

/// θ_β of fluid β on solid σ surrounded by fluid α.
#[pyfunction]
fn _wetting_contact_angle_three_phase(
    relation_name: &str,
    alpha_alpha: f64,
    beta_beta: f64,
    alpha_beta: f64,
    solid_alpha: f64,
    solid_beta: f64,
) -> PyResult<PyContactAngle> {
    let c = ThreePhase { alpha_alpha, beta_beta, alpha_beta, solid_alpha, solid_beta };
    wetting::contact_angle_three_phase(relation(relation_name)?, &c).map(PyContactAngle).map_err(wetting_error)
}

/// The c̄_σβ that gives θ_β, the other four coefficients given.
#[pyfunction]
fn _wetting_solid_beta_coefficient_for_angle(
    relation_name: &str,
    theta_deg: f64,
    alpha_alpha: f64,
    beta_beta: f64,
    alpha_beta: f64,
    solid_alpha: f64,
) -> PyResult<f64> {
    // solid_beta is what is solved for; the engine ignores the value passed.
    let c = ThreePhase { alpha_alpha, beta_beta, alpha_beta, solid_alpha, solid_beta: 0.0 };
    wetting::solid_beta_coefficient_for_angle(relation(relation_name)?, theta_deg, &c).map_err(wetting_error)
}

/// Registers the class and functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyContactAngle>()?;
    m.add_function(wrap_pyfunction!(_wetting_weighted_coefficient, m)?)?;
    m.add_function(wrap_pyfunction!(_wetting_contact_angle, m)?)?;
    m.add_function(wrap_pyfunction!(_wetting_solid_fluid_coefficient_for_angle, m)?)?;
    m.add_function(wrap_pyfunction!(_wetting_contact_angle_three_phase, m)?)?;
    m.add_function(wrap_pyfunction!(_wetting_solid_beta_coefficient_for_angle, m)?)?;
    let names: Vec<&str> = WettingRelation::ALL.iter().map(|r| r.name()).collect();
    m.add("WETTING_RELATIONS", names)?;
    Ok(())
}
