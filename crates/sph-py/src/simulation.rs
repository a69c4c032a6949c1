//! `sphrs.Simulation`: a running simulation. Stepping releases the GIL; particle data comes
//! out as numpy arrays in ascending-id order (see `arrays`).
//!
//! The engine state sits behind a `Mutex`, so the class is `frozen` and `Sync`: a second Python
//! thread that reads `positions` while `step` runs in the first waits for the step to end (with
//! the GIL released while it waits) instead of failing with "already borrowed".

use crate::arrays::{IdOrder, array1, read_vec3, vec3_array};
use crate::convert::to_python;
use crate::errors::{BackendError, CheckpointError, SimulationError, simulation_error, start_error, value_error};
use crate::scene::{PyScene, scene_argument};
use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArrayLikeDyn};
use pyo3::exceptions::PyOSError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sph_core::checkpoint::Checkpoint;
use sph_core::io::Snapshot;
use sph_core::{BackendChoice, Simulation};
use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard, TryLockError};
use std::time::{Duration, Instant};

/// The names of the backends this build has.
pub fn backends() -> Vec<&'static str> {
    BackendChoice::ALL.iter().map(|c| c.name()).collect()
}

/// How often a long `step(n)`/`advance_frames(n)` takes the GIL back to look for Ctrl-C. Per
/// step would stall each step behind any busy Python thread (the GIL switch interval is 5 ms);
/// this keeps the interrupt latency short at no measurable cost.
const SIGNAL_CHECK_INTERVAL: Duration = Duration::from_millis(50);

/// A running simulation of a scene.
///
/// `Simulation(scene, backend="cpu")`: `scene` is a `Scene`, a path to a scene file or a dict
/// of the file schema. Building samples the particles (the GIL is released meanwhile).
///
/// Per-particle properties (`positions`, `velocities`, `ids`, `phases`, `densities`,
/// `pressures`, `surface`, `film`, `bodies`) cover the fluid particles, one row per particle in
/// ascending stable-id order, and are fresh numpy arrays (snapshots: they do not change when
/// the simulation steps, and writing to them does not change the simulation). `particles()`
/// returns all of them at once, optionally with the boundary particles and their `kinds`.
#[pyclass(module = "sphrs", name = "Simulation", frozen)]
pub struct PySimulation {
    inner: Mutex<Simulation>,
    /// The backend that runs it (what `auto` chose).
    backend: &'static str,
}

/// The snapshot of the engine as a dict of numpy arrays.
fn snapshot_dict<'py>(py: Python<'py>, snap: Snapshot, phase_names: Vec<String>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("time", snap.time)?;
    d.set_item("positions", vec3_array(py, snap.position))?;
    d.set_item("velocities", vec3_array(py, snap.velocity))?;
    d.set_item("ids", array1(py, snap.id))?;
    d.set_item("phases", array1(py, snap.phase))?;
    d.set_item("kinds", array1(py, snap.kind))?;
    d.set_item("densities", array1(py, snap.density))?;
    d.set_item("pressures", array1(py, snap.pressure))?;
    d.set_item("surface", array1(py, snap.surface.iter().map(|&s| s != 0).collect::<Vec<bool>>()))?;
    d.set_item("film", array1(py, snap.film))?;
    d.set_item("phase_names", phase_names)?;
    Ok(d)
}

/// Checks a count argument: at least 1.
fn count(n: i64, what: &str) -> PyResult<u64> {
    if n < 1 {
        return Err(value_error(format!("{what} must be at least 1, got {n}")));
    }
    Ok(n as u64)
}

impl PySimulation {
    /// The engine, waiting with the GIL released while another thread holds it.
    fn lock(&self, py: Python<'_>) -> PyResult<MutexGuard<'_, Simulation>> {
        loop {
            match self.inner.try_lock() {
                Ok(guard) => return Ok(guard),
                Err(TryLockError::WouldBlock) => {
                    // Wait without the GIL (the holder may need it to return), then try again:
                    // the guard itself cannot leave the detached closure (it is not Send).
                    py.detach(|| drop(self.inner.lock()));
                }
                Err(TryLockError::Poisoned(_)) => {
                    return Err(SimulationError::new_err(
                        "the simulation is unusable: an internal error interrupted an earlier call \
                         (please report it with the scene)",
                    ));
                }
            }
        }
    }

    /// Runs `f` `n` times with the GIL released, looking for Ctrl-C every
    /// [`SIGNAL_CHECK_INTERVAL`]. Stops at the first error. Returns every result, or with
    /// `last_only` just the last one (so that `step(10**9)` holds one record, not 10⁹).
    fn run_detached<T: Send>(
        &self,
        py: Python<'_>,
        n: u64,
        last_only: bool,
        mut f: impl FnMut(&mut Simulation) -> Result<T, sph_core::SimulationError> + Send,
    ) -> PyResult<Vec<T>> {
        let mut guard = self.lock(py)?;
        let sim: &mut Simulation = &mut guard;
        py.detach(|| {
            let mut out = Vec::with_capacity(if last_only { 1 } else { n.min(1 << 16) as usize });
            let mut checked = Instant::now();
            for _ in 0..n {
                let result = f(sim).map_err(simulation_error)?;
                if last_only {
                    out.clear();
                }
                out.push(result);
                if checked.elapsed() >= SIGNAL_CHECK_INTERVAL {
                    Python::attach(|py| py.check_signals())?;
                    checked = Instant::now();
                }
            }
            Ok(out)
        })
    }

    fn fluid_array<'py, T: Copy, U: Copy + Default + numpy::Element>(
        &self,
        py: Python<'py>,
        field: impl Fn(&sph_core::particles::FluidParticles) -> &[T],
        map: impl Fn(T) -> U,
    ) -> PyResult<Bound<'py, PyArray1<U>>> {
        let sim = self.lock(py)?;
        let f = sim.fluid();
        let values = IdOrder::of(&f.id).gather(&f.id, field(f), map);
        drop(sim);
        Ok(array1(py, values))
    }

    fn fluid_vec3<'py>(
        &self,
        py: Python<'py>,
        field: impl Fn(&sph_core::particles::FluidParticles) -> &[glam::Vec3],
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let sim = self.lock(py)?;
        let f = sim.fluid();
        let flat = IdOrder::of(&f.id).gather_vec3(&f.id, field(f));
        drop(sim);
        Ok(vec3_array(py, flat))
    }

    fn export(
        &self,
        py: Python<'_>,
        path: PathBuf,
        include_boundary: Option<bool>,
        write: fn(&std::path::Path, &Snapshot) -> std::io::Result<()>,
    ) -> PyResult<()> {
        let snap = {
            let sim = self.lock(py)?;
            let boundary = include_boundary.unwrap_or(sim.scene().output.include_boundary);
            sim.snapshot(boundary)
        };
        py.detach(|| write(&path, &snap))
            .map_err(|e| PyOSError::new_err(format!("cannot write {}: {e}", path.display())))
    }
}

/// The particles of `snap` where `keep`.
fn keep_only(snap: Snapshot, keep: &[bool]) -> Snapshot {
    fn pick<T: Copy>(v: &[T], keep: &[bool]) -> Vec<T> {
        v.iter().zip(keep).filter(|(_, k)| **k).map(|(x, _)| *x).collect()
    }
    Snapshot {
        time: snap.time,
        position: pick(&snap.position, keep),
        velocity: pick(&snap.velocity, keep),
        density: pick(&snap.density, keep),
        pressure: pick(&snap.pressure, keep),
        id: pick(&snap.id, keep),
        phase: pick(&snap.phase, keep),
        kind: pick(&snap.kind, keep),
        surface: pick(&snap.surface, keep),
        film: pick(&snap.film, keep),
    }
}

/// The backend a Python `backend=` names.
fn backend_choice(backend: &str) -> PyResult<BackendChoice> {
    backend
        .parse::<BackendChoice>()
        .map_err(|_| BackendError::new_err(format!("unknown backend {backend:?}: valid backends are {:?}", backends())))
}

impl PySimulation {
    /// The Python object of a started simulation, with `auto`'s notice as a RuntimeWarning.
    fn started(py: Python<'_>, (sim, selector): (Simulation, sph_gpu::BackendSelector)) -> PyResult<Self> {
        if let Some(notice) = selector.notice() {
            let message = std::ffi::CString::new(notice).unwrap_or_default();
            PyErr::warn(py, &py.get_type::<pyo3::exceptions::PyRuntimeWarning>(), &message, 1)?;
        }
        let backend = sim.info().backend;
        Ok(Self { inner: Mutex::new(sim), backend })
    }
}

#[pymethods]
impl PySimulation {
    #[new]
    #[pyo3(signature = (scene, backend = "cpu"))]
    fn new(py: Python<'_>, scene: &Bound<'_, PyAny>, backend: &str) -> PyResult<Self> {
        let choice = backend_choice(backend)?;
        let scene = scene_argument(py, scene)?.scene;
        let started = py.detach(|| sph_gpu::start(scene, choice)).map_err(|e| start_error(py, e))?;
        Self::started(py, started)
    }

    /// The simulation a checkpoint holds (written by `save_checkpoint` or `sphrs run
    /// --checkpoint-every`), continued on `backend`: on the CPU it steps bit for bit as the run
    /// that wrote it would have. Raises CheckpointError for a file that is not a checkpoint,
    /// of another format, damaged, or whose scene no longer builds to the state it holds.
    #[staticmethod]
    #[pyo3(signature = (path, backend = "cpu"))]
    fn from_checkpoint(py: Python<'_>, path: PathBuf, backend: &str) -> PyResult<Self> {
        let choice = backend_choice(backend)?;
        let checkpoint = py.detach(|| Checkpoint::read(&path)).map_err(|e| CheckpointError::new_err(e.to_string()))?;
        let started = py.detach(|| sph_gpu::resume(checkpoint, choice)).map_err(|e| start_error(py, e))?;
        Self::started(py, started)
    }

    /// Writes the complete state (particles, clock, emitters, bubbles, pops) to `path`
    /// atomically, for `Simulation.from_checkpoint`. Raises OSError when it cannot be written.
    fn save_checkpoint(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let checkpoint = self.lock(py)?.checkpoint();
        py.detach(|| checkpoint.write(&path))
            .map_err(|e| PyOSError::new_err(format!("cannot write {}: {e}", path.display())))
    }

    /// Advances `n` steps (Algorithm 1) with the GIL released and returns the last step's
    /// figures (as `stats()` without `bodies`). Raises SimulationError when the run becomes
    /// unstable (the state is that of the failed step) and KeyboardInterrupt on Ctrl-C
    /// (the steps done so far stay done).
    #[pyo3(signature = (n = 1))]
    fn step<'py>(&self, py: Python<'py>, n: i64) -> PyResult<Bound<'py, PyAny>> {
        let n = count(n, "n")?;
        let last = self.run_detached(py, n, true, |sim| sim.step().copied())?;
        to_python(py, last.last().expect("n ≥ 1 steps ran"))
    }

    /// Advances `n` frames (to the next frame times; the surface detector runs after each) with
    /// the GIL released. Returns one dict of figures per frame (the `stats.jsonl` records).
    #[pyo3(signature = (n = 1))]
    fn advance_frames<'py>(&self, py: Python<'py>, n: i64) -> PyResult<Vec<Bound<'py, PyAny>>> {
        let n = count(n, "n")?;
        let frames = self.run_detached(py, n, false, |sim| sim.advance_frame())?;
        frames.iter().map(|f| to_python(py, f)).collect()
    }

    /// The last step's figures: `step`, `dt`, `iterations`, `max_density_error`,
    /// `mean_density_error`, `max_speed`, `wall_corrections`, `wall_force`, `times` (ms per
    /// stage), and `bodies` (per `[[fluid]]`/`[[bubble]]`: particles, surface particles, film).
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (last, bodies) = {
            let sim = self.lock(py)?;
            (*sim.last_step(), sim.body_stats())
        };
        let d = to_python(py, &last)?;
        d.set_item("bodies", to_python(py, &bodies)?)?;
        Ok(d)
    }

    /// What the scene resolves to (the `sphrs info --json` record): counts, h, δ, Δt, the
    /// coefficient table and γ per fluid.
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let info = self.lock(py)?.info();
        to_python(py, &info)
    }

    /// Simulated time (s).
    #[getter]
    fn time(&self, py: Python<'_>) -> PyResult<f64> {
        Ok(self.lock(py)?.time())
    }

    /// Frames done.
    #[getter]
    fn frame(&self, py: Python<'_>) -> PyResult<u64> {
        Ok(self.lock(py)?.frame())
    }

    /// Steps done.
    #[getter]
    fn steps(&self, py: Python<'_>) -> PyResult<u64> {
        Ok(self.lock(py)?.steps())
    }

    /// Frames in the scene's duration (what `sphrs run` writes).
    #[getter]
    fn frame_count(&self, py: Python<'_>) -> PyResult<u64> {
        Ok(self.lock(py)?.frame_count())
    }

    /// Fluid particles: the rows of the per-particle arrays.
    #[getter]
    fn n_particles(&self, py: Python<'_>) -> PyResult<usize> {
        Ok(self.lock(py)?.fluid().len())
    }

    /// Boundary (solid) particles.
    #[getter]
    fn n_boundary(&self, py: Python<'_>) -> PyResult<usize> {
        Ok(self.lock(py)?.boundary().len())
    }

    /// The backend in use ("cpu" or "gpu"; for "auto", the one it chose).
    #[getter]
    fn backend(&self) -> &'static str {
        self.backend
    }

    /// The scene this simulation runs (as validated; a copy).
    #[getter]
    fn scene(&self, py: Python<'_>) -> PyResult<PyScene> {
        PyScene::from_engine(self.lock(py)?.scene())
    }

    /// Phase names; `phases[i]` indexes this list.
    #[getter]
    fn phase_names(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        Ok(self.lock(py)?.phases().iter().map(|p| p.name.clone()).collect())
    }

    /// Positions (m), float32 (n, 3), ascending id order. Assign any (n, 3) array-like to move
    /// the particles (float64 is converted); the next step starts from there.
    #[getter]
    fn get_positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        self.fluid_vec3(py, |f| &f.position)
    }

    #[setter]
    fn set_positions(&self, py: Python<'_>, value: PyArrayLikeDyn<'_, f32, AllowTypeChange>) -> PyResult<()> {
        let mut sim = self.lock(py)?;
        let v = read_vec3(&value, "positions", Some(sim.fluid().len()))?;
        sim.set_positions(&v).map_err(simulation_error)
    }

    /// Velocities (m/s), float32 (n, 3), ascending id order. Assignable like `positions`.
    #[getter]
    fn get_velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        self.fluid_vec3(py, |f| &f.velocity)
    }

    #[setter]
    fn set_velocities(&self, py: Python<'_>, value: PyArrayLikeDyn<'_, f32, AllowTypeChange>) -> PyResult<()> {
        let mut sim = self.lock(py)?;
        let v = read_vec3(&value, "velocities", Some(sim.fluid().len()))?;
        sim.set_velocities(&v).map_err(simulation_error)
    }

    /// Stable particle ids, uint32 (n,), ascending (fluid ids start at 0; popped bubbles leave
    /// gaps).
    #[getter]
    fn ids<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<u32>>> {
        self.fluid_array(py, |f| &f.id, |v| v)
    }

    /// Phase index per particle, uint32 (n,), into `phase_names`.
    #[getter]
    fn phases<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<u32>>> {
        self.fluid_array(py, |f| &f.phase, u32::from)
    }

    /// Particle kind, uint8 (n,): 0 (fluid) for every particle of these arrays, which cover
    /// the fluid; `particles(include_boundary=True)` adds the boundary particles with kind 1.
    #[getter]
    fn kinds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<u8>>> {
        self.fluid_array(py, |f| &f.phase, |_| sph_core::io::KIND_FLUID)
    }

    /// Density (kg/m³) of the last PCISPH iteration, float32 (n,).
    #[getter]
    fn densities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f32>>> {
        self.fluid_array(py, |f| &f.density, |v| v)
    }

    /// Pressure (Pa) at the end of the last step, float32 (n,).
    #[getter]
    fn pressures<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f32>>> {
        self.fluid_array(py, |f| &f.pressure, |v| v)
    }

    /// Surface flag of the last detection, bool (n,) (at load, after each frame, or every
    /// step with bubbles or `simulation.surface.every_step`).
    #[getter]
    fn surface<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<bool>>> {
        self.fluid_array(py, |f| &f.surface, |s| s)
    }

    /// Film fraction a ∈ [0, 1] of bubble surface particles, float32 (n,); 0 elsewhere.
    #[getter]
    fn film<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f32>>> {
        self.fluid_array(py, |f| &f.film, |v| v)
    }

    /// The body each particle was created in, uint32 (n,): the index of its `[[fluid]]` entry,
    /// then of its `[[bubble]]` entry after all fluids, then of its `[[emitter]]` (the order
    /// of `stats()["bodies"]`).
    #[getter]
    fn bodies<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<u32>>> {
        self.fluid_array(py, |f| &f.body, |v| v)
    }

    /// Every per-particle array at once, in stable-id order, as a dict: `positions`,
    /// `velocities`, `ids`, `phases`, `kinds` (0 fluid, 1 boundary), `densities`,
    /// `pressures`, `surface`, `film`, plus `time` and `phase_names`. With
    /// `include_boundary`, the boundary particles follow the fluid ones (zero velocity and
    /// pressure, the solid's rest density), as in exported frames.
    #[pyo3(signature = (include_boundary = false))]
    fn particles<'py>(&self, py: Python<'py>, include_boundary: bool) -> PyResult<Bound<'py, PyDict>> {
        let (snap, names) = {
            let sim = self.lock(py)?;
            (sim.snapshot(include_boundary), sim.phases().iter().map(|p| p.name.clone()).collect())
        };
        snapshot_dict(py, snap, names)
    }

    /// The bubbles: name, popped, surface particles, film fraction and film volume as of the
    /// last detection.
    #[getter]
    fn bubbles<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let sim = self.lock(py)?;
        sim.bubbles()
            .iter()
            .map(|b| {
                let d = PyDict::new(py);
                d.set_item("name", &b.name)?;
                d.set_item("popped", b.popped)?;
                d.set_item("surface_particles", b.surface_count)?;
                d.set_item("film_fraction", b.film_fraction)?;
                d.set_item("film_volume", b.held_volume())?;
                d.set_item("film_volume_requested", b.film_volume)?;
                d.set_item("overfull", b.overfull)?;
                Ok(d)
            })
            .collect()
    }

    /// Pops a bubble now: its particles leave the simulation (their ids are retired). Returns
    /// how many particles were removed. ValueError for an unknown or already popped bubble.
    fn pop_bubble(&self, py: Python<'_>, name: &str) -> PyResult<usize> {
        self.lock(py)?.pop_bubble(name).map_err(simulation_error)
    }

    /// Peels surface layers (Fig. 6) with the scene's detector: uint32 (n,) in id order, 0 for
    /// the surface, 1 for the surface of the rest, …, `sphrs.surface.NOT_PEELED` for particles
    /// left after `max_layers` layers.
    #[pyo3(signature = (max_layers = 8))]
    fn surface_layers<'py>(&self, py: Python<'py>, max_layers: u32) -> PyResult<Bound<'py, PyArray1<u32>>> {
        let mut guard = self.lock(py)?;
        // `&mut`, not `&`: the engine is Send but not Sync, so only a unique reference may
        // cross into the detached closure.
        let sim: &mut Simulation = &mut guard;
        let layers = py.detach(move || sim.surface_layers(max_layers));
        drop(guard);
        Ok(array1(py, layers))
    }

    /// Writes the current state as a binary PLY file (the frame format of `sphrs run`).
    /// `include_boundary`: default the scene's `output.include_boundary`.
    #[pyo3(signature = (path, include_boundary = None))]
    fn export_ply(&self, py: Python<'_>, path: PathBuf, include_boundary: Option<bool>) -> PyResult<()> {
        self.export(py, path, include_boundary, sph_core::io::ply::write_ply)
    }

    /// Writes the current state as a VTK XML PolyData (`.vtp`) file for ParaView.
    #[pyo3(signature = (path, include_boundary = None))]
    fn export_vtk(&self, py: Python<'_>, path: PathBuf, include_boundary: Option<bool>) -> PyResult<()> {
        self.export(py, path, include_boundary, sph_core::io::vtk::write_vtp)
    }

    /// Reconstructs the liquid surface of the fluid now (of one phase with `phase`, else of all
    /// fluid particles together) as `sphrs mesh` does, and writes it to `path` as PLY or OBJ
    /// (by the extension). Returns `{"vertices", "triangles", "volume", "particles"}`.
    #[pyo3(signature = (path, phase = None))]
    fn export_surface<'py>(&self, py: Python<'py>, path: PathBuf, phase: Option<&str>) -> PyResult<Bound<'py, PyDict>> {
        let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        let format = sph_mesh::MeshFormat::parse(&extension.to_ascii_lowercase())
            .ok_or_else(|| value_error(format!("{}: give a .ply or .obj path", path.display())))?;
        let (mut snap, dx) = {
            let sim = self.lock(py)?;
            let names: Vec<&str> = sim.phases().iter().map(|p| p.name.as_str()).collect();
            let snap = sim.snapshot(false);
            let snap = match phase {
                None => Snapshot { phase: vec![0; snap.len()], ..snap },
                Some(name) => {
                    let Some(k) = names.iter().position(|n| *n == name) else {
                        return Err(value_error(format!("no phase {name:?}: the scene's phases are {names:?}")));
                    };
                    let keep: Vec<bool> = snap.phase.iter().map(|&p| p == k as u32).collect();
                    if !keep.contains(&true) {
                        return Err(value_error(format!("phase {name:?} has no fluid particles now")));
                    }
                    keep_only(snap, &keep)
                }
            };
            (snap, sim.scene().simulation.particle_spacing)
        };
        snap.phase.fill(0);
        let particles = snap.len();
        let settings = sph_mesh::MeshSettings::new(dx);
        let mesh = py
            .detach(|| sph_mesh::reconstruct(&snap, &settings))
            .map_err(|e| value_error(e.to_string()))?
            .pop()
            .map(|s| s.mesh)
            .unwrap_or_default();
        py.detach(|| sph_mesh::export::write(&path, &mesh, format))
            .map_err(|e| PyOSError::new_err(format!("cannot write {}: {e}", path.display())))?;
        let d = PyDict::new(py);
        d.set_item("vertices", mesh.vertices.len())?;
        d.set_item("triangles", mesh.triangles.len())?;
        d.set_item("volume", mesh.volume())?;
        d.set_item("particles", particles)?;
        Ok(d)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let sim = self.lock(py)?;
        Ok(format!(
            "Simulation(scene={:?}, backend={:?}, n_particles={}, n_boundary={}, time={:.6}, frame={}, steps={})",
            sim.scene().name.as_deref().unwrap_or(""),
            self.backend,
            sim.fluid().len(),
            sim.boundary().len(),
            sim.time(),
            sim.frame(),
            sim.steps()
        ))
    }
}
