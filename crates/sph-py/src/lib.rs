//! `sphrs._sphrs`, the native half of the Python package `sphrs` (crates/sph-py/python/sphrs
//! holds the Python half: re-exports, typed wrappers, stubs). See docs/python.md.
//!
//! Every entry point validates its input before the engine sees it, so no Python call reaches
//! an engine panic; long computations release the GIL.

mod arrays;
mod calibration;
mod convert;
mod errors;
mod scene;
mod simulation;
mod surface;
mod wetting;

use pyo3::prelude::*;

/// Test hook for the GIL test: spins for `seconds` *holding* the GIL, the behaviour
/// `Simulation.step` must not have. The test measures that a second thread stalls here and
/// runs during `step`, so it can tell the two apart.
#[pyfunction]
fn _spin_holding_gil(seconds: f64) {
    let start = std::time::Instant::now();
    while start.elapsed().as_secs_f64() < seconds {
        std::hint::spin_loop();
    }
}

/// The native module.
#[pymodule]
fn _sphrs(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("BACKENDS", simulation::backends())?;
    errors::register(m)?;
    m.add_class::<scene::PyScene>()?;
    m.add_class::<simulation::PySimulation>()?;
    wetting::register(m)?;
    calibration::register(m)?;
    surface::register(m)?;
    m.add_function(wrap_pyfunction!(_spin_holding_gil, m)?)?;
    Ok(())
}
