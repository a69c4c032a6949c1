//! The exception hierarchy and the conversion of engine errors into it.
//!
//! `SphError` is the base of everything the engine itself reports: `SceneError` (a scene that
//! cannot be read or is not valid), `SimulationError` (a run that cannot go on) and
//! `BackendError` (a backend this build does not have). Bad *arguments* get Python's own
//! exceptions, as Python code expects: `ValueError` for a wrong shape or value (the engine's
//! `InvalidState` included), `TypeError` for a wrong type, `OSError` for a file that cannot be
//! written. The messages are the engine's.

use pyo3::exceptions::{PyException, PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

pyo3::create_exception!(sphrs, SphError, PyException, "Base class of the errors the sphrs engine reports.");
pyo3::create_exception!(
    sphrs,
    SceneError,
    SphError,
    "A scene that cannot be read or is not valid. `problems` lists each problem as a dict with \
     `key` (e.g. 'simulation.particle_spacing'), `line` (int or None) and `message`; `origin` is \
     the file, '<dict>' or the override."
);
pyo3::create_exception!(
    sphrs,
    SimulationError,
    SphError,
    "A run that cannot go on: a non-finite value or a speed beyond the scene's bound. The \
     simulation keeps the state of the failed step."
);
pyo3::create_exception!(sphrs, BackendError, SphError, "A backend that this build of sphrs does not have.");
pyo3::create_exception!(
    sphrs,
    CheckpointError,
    SphError,
    "A checkpoint that cannot be read (not one, another format, damaged) or cannot resume its run \
     (its scene no longer builds to the state it holds)."
);

/// A simulation that cannot start: its scene, its backend or its checkpoint, each as its own
/// exception.
pub fn start_error(py: Python<'_>, e: sph_core::StartError) -> PyErr {
    match e {
        sph_core::StartError::Scene(e) => scene_error(py, e, false),
        sph_core::StartError::Backend(e) => BackendError::new_err(e.to_string()),
        sph_core::StartError::Checkpoint(e) => CheckpointError::new_err(e.to_string()),
    }
}

/// A `SceneError` exception carrying the engine's message (one line per problem) and the
/// problems as `problems`, `origin` as `origin`. `generated`: the scene text was generated
/// here (from a dict), so its line numbers would mean nothing to the caller and are dropped.
pub fn scene_error(py: Python<'_>, mut e: sph_core::SceneError, generated: bool) -> PyErr {
    if generated {
        for p in &mut e.problems {
            p.line = None;
        }
    }
    let err = SceneError::new_err(e.to_string());
    // Attaching the attributes can only fail on memory exhaustion; the message is there anyway.
    let _ = (|| -> PyResult<()> {
        let problems = e
            .problems
            .iter()
            .map(|p| {
                let d = PyDict::new(py);
                d.set_item("key", &p.key)?;
                d.set_item("line", p.line)?;
                d.set_item("message", &p.message)?;
                Ok(d)
            })
            .collect::<PyResult<Vec<_>>>()?;
        let value = err.value(py);
        value.setattr("problems", problems)?;
        value.setattr("origin", &e.origin)?;
        Ok(())
    })();
    err
}

/// `Unstable`, `Diverged` and `Device` (the GPU failed) → `SimulationError`; `InvalidState` (state handed
/// in from Python that does not fit) → `ValueError`; `Io` → `OSError`.
pub fn simulation_error(e: sph_core::SimulationError) -> PyErr {
    use sph_core::SimulationError as E;
    match e {
        E::Unstable { .. } | E::Diverged { .. } | E::Device { .. } => SimulationError::new_err(e.to_string()),
        E::InvalidState { .. } => PyValueError::new_err(e.to_string()),
        E::Io { .. } => PyOSError::new_err(e.to_string()),
    }
}

/// A `ValueError` with `message`.
pub fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// Registers the exception classes under their Python names.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SphError", py.get_type::<SphError>())?;
    m.add("SceneError", py.get_type::<SceneError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add("BackendError", py.get_type::<BackendError>())?;
    m.add("CheckpointError", py.get_type::<CheckpointError>())?;
    Ok(())
}
