//! The engine's physical calibration (`sph_core::calibration::surface_tension`): the surface
//! tension γ (N/m) a pair coefficient c means, for a pair-force shape S(r) of support R.
//! `sphrs/calibration.py` gives the functions their Python signatures and documentation.

use crate::convert::to_json;
use crate::errors::value_error;
use crate::scene::PyScene;
use numpy::{AllowTypeChange, PyArrayDyn, PyArrayLikeDyn};
use pyo3::prelude::*;
use serde_json::json;
use sph_core::calibration::surface_tension;
use sph_core::interaction::{InteractionShape, PairShape};
use sph_core::scene::{InteractionModel, SimulationSettings};

/// Interaction model names, as in scene files (`simulation.interaction_model`).
pub const MODELS: [&str; 4] = ["cosine", "dpd", "akinci", "akinci2013"];

/// A model by its scene-file name.
pub fn model(name: &str) -> PyResult<InteractionModel> {
    let parsed = serde_json::from_value::<InteractionModel>(serde_json::Value::String(name.to_owned()));
    match parsed {
        Ok(m) => Ok(m),
        Err(_) => Err(value_error(format!("model must be one of {MODELS:?}, got {name:?}"))),
    }
}

/// k as written (1.4, not the 1.3999999761 of the f32 widened), so Python compares it as given.
fn as_written(k: f32) -> f64 {
    k.to_string().parse().unwrap_or(k as f64)
}

fn check_positive(name: &str, value: f64) -> PyResult<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(value_error(format!("{name} must be finite and > 0, got {value}")))
    }
}

/// The radial shape S(r) of a pair force (S(0) = 1 for the cohesion shapes), as a scene's
/// `[simulation]` settings select it.
///
/// `InteractionShape(support_radius, model="cosine", interaction_ratio=1.4, dpd=None)`: h in
/// m, R = interaction_ratio·h (for "dpd", R = max(k1, k2)·h); `dpd` is a dict of the
/// `[simulation.dpd]` keys (k1, k2, a, b). `InteractionShape.from_scene(scene)` takes all of
/// it from a scene.
#[pyclass(module = "sphrs.calibration", name = "InteractionShape", frozen)]
#[derive(Clone, Copy)]
pub struct PyShape {
    pub shape: InteractionShape,
    pub model: InteractionModel,
    /// k in R = k·h, which the discrete ratio depends on.
    pub interaction_ratio: f32,
}

#[pymethods]
impl PyShape {
    #[new]
    #[pyo3(signature = (support_radius, model = "cosine", interaction_ratio = 1.4, dpd = None))]
    fn new(support_radius: f64, model: &str, interaction_ratio: f64, dpd: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        check_positive("support_radius", support_radius)?;
        check_positive("interaction_ratio", interaction_ratio)?;
        let parsed = self::model(model)?;
        let dpd = match dpd {
            Some(d) if !d.is_none() => to_json(d, "dpd").map_err(value_error)?,
            _ => json!({}),
        };
        if let Some(map) = dpd.as_object() {
            for k in ["k1", "k2"] {
                if let Some(v) = map.get(k).and_then(|v| v.as_f64()) {
                    check_positive(&format!("dpd.{k}"), v)?;
                }
            }
            if map.contains_key("a") != map.contains_key("b") {
                return Err(value_error("dpd: give both `a` and `b` or neither"));
            }
        }
        // The engine's own settings type reads the model and the dpd table, so the keys and
        // their meaning are the scene file's.
        let settings: SimulationSettings = serde_json::from_value(json!({
            "particle_spacing": 1.0,
            "interaction_model": model,
            "interaction_ratio": interaction_ratio,
            "dpd": dpd,
        }))
        .map_err(|e| value_error(format!("dpd: {e}")))?;
        Ok(Self {
            shape: settings.interaction_shape(support_radius as f32),
            model: parsed,
            interaction_ratio: interaction_ratio as f32,
        })
    }

    /// The shape a scene uses: the fluid–fluid shape, or with `solid=True` the fluid–solid
    /// one (Akinci's adhesion kernel for "akinci2013", the same shape otherwise).
    #[staticmethod]
    #[pyo3(signature = (scene, solid = false))]
    fn from_scene(scene: PyRef<'_, PyScene>, solid: bool) -> Self {
        let sim = &scene.scene.simulation;
        let h = sim.support_ratio * sim.particle_spacing;
        let shape = if solid { sim.solid_interaction_shape(h) } else { sim.interaction_shape(h) };
        Self { shape, model: sim.interaction_model, interaction_ratio: sim.interaction_ratio }
    }

    /// The model name.
    #[getter]
    fn model(&self) -> &'static str {
        self.model.name()
    }

    /// k in R = k·h (`simulation.interaction_ratio`).
    #[getter]
    fn interaction_ratio(&self) -> f64 {
        as_written(self.interaction_ratio)
    }

    /// Support R (m): S = 0 from here on.
    #[getter]
    fn radius(&self) -> f32 {
        self.shape.radius()
    }

    /// S(r) for an array-like (or scalar) of distances r ≥ 0 in m; float64 of the same shape.
    fn values<'py>(
        &self,
        py: Python<'py>,
        r: PyArrayLikeDyn<'py, f32, AllowTypeChange>,
    ) -> Bound<'py, PyArrayDyn<f64>> {
        let out = r.as_array().mapv(|x| self.shape.value(x) as f64);
        PyArrayDyn::from_owned_array(py, out)
    }

    /// I_S = ∫₀^R r⁴ S(r) dr (m⁵), the integral the calibration rests on.
    fn fourth_moment(&self) -> f64 {
        surface_tension::fourth_moment(&self.shape)
    }

    fn __repr__(&self) -> String {
        format!("InteractionShape(model={:?}, radius={})", self.model.name(), self.shape.radius())
    }
}

/// Continuum γ (N/m) for coefficient c at rest density ρ0.
#[pyfunction]
fn _calibration_continuum_surface_tension(shape: PyRef<'_, PyShape>, c: f64, rest_density: f64) -> f64 {
    surface_tension::continuum_surface_tension(&shape.shape, c, rest_density)
}

/// The coefficient whose continuum γ is `gamma`.
#[pyfunction]
fn _calibration_continuum_coefficient(shape: PyRef<'_, PyShape>, gamma: f64, rest_density: f64) -> f64 {
    surface_tension::continuum_coefficient(&shape.shape, gamma, rest_density)
}

/// The coefficient that gives γ = `gamma` in the simulation.
#[pyfunction]
fn _calibration_coefficient_for_surface_tension(shape: PyRef<'_, PyShape>, gamma: f64, rest_density: f64) -> f64 {
    surface_tension::coefficient_for_surface_tension(
        &shape.shape,
        shape.model,
        shape.interaction_ratio,
        gamma,
        rest_density,
    )
}

/// The γ (N/m) coefficient `c` gives in the simulation.
#[pyfunction]
fn _calibration_surface_tension_for_coefficient(shape: PyRef<'_, PyShape>, c: f64, rest_density: f64) -> f64 {
    surface_tension::surface_tension_for_coefficient(
        &shape.shape,
        shape.model,
        shape.interaction_ratio,
        c,
        rest_density,
    )
}

/// Simulated γ over the continuum estimate for a model at R = k·h.
#[pyfunction]
fn _calibration_discrete_ratio(model_name: &str, interaction_ratio: f64) -> PyResult<f64> {
    check_positive("interaction_ratio", interaction_ratio)?;
    Ok(surface_tension::discrete_ratio(model(model_name)?, interaction_ratio as f32))
}

/// The (k, ratio) points a model's discrete ratio was measured at.
#[pyfunction]
fn _calibration_measured_ratios(model_name: &str) -> PyResult<Vec<(f64, f64)>> {
    Ok(surface_tension::measured_ratios(model(model_name)?)
        .iter()
        .map(|p| (as_written(p.interaction_ratio), p.ratio))
        .collect())
}

/// Registers the class and functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyShape>()?;
    m.add_function(wrap_pyfunction!(_calibration_continuum_surface_tension, m)?)?;
    m.add_function(wrap_pyfunction!(_calibration_continuum_coefficient, m)?)?;
    m.add_function(wrap_pyfunction!(_calibration_coefficient_for_surface_tension, m)?)?;
    m.add_function(wrap_pyfunction!(_calibration_surface_tension_for_coefficient, m)?)?;
    m.add_function(wrap_pyfunction!(_calibration_discrete_ratio, m)?)?;
    m.add_function(wrap_pyfunction!(_calibration_measured_ratios, m)?)?;
    m.add("INTERACTION_MODELS", MODELS.to_vec())?;
    m.add("COSINE_DISCRETE_RATIO", surface_tension::COSINE_DISCRETE_RATIO)?;
    Ok(())
}
