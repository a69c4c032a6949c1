//! `sphrs.Scene`: a validated scene, read from a file, a dict or text through the engine's own
//! loader (so the errors are the CLI's), with `--set` style overrides.

use crate::convert::{self, to_json};
use crate::errors::{scene_error, value_error};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyMapping, PyString};
use sph_core::scene::load::SourceFormat;
use sph_core::scene::{Override, SceneSource};
use std::path::PathBuf;

/// A validated scene (the schema of docs/scene-format.md). Immutable: overrides make a new one.
///
/// Build one with `Scene.load(path, set=...)`, `Scene.from_dict(d, set=...)` or
/// `Scene.from_text(text, format="toml")`. `set` takes overrides like `sphrs run --set`: a
/// mapping `{"simulation.particle_spacing": 0.02}` (values are Python data) or a list of
/// `"key.path=value"` strings (values are read as TOML, as on the command line).
#[pyclass(module = "sphrs", name = "Scene", frozen, eq)]
#[derive(Clone, Debug)]
pub struct PyScene {
    pub scene: sph_core::Scene,
    /// The text the scene was loaded from, kept so that further overrides are applied to the
    /// original document and errors keep pointing at its lines.
    source: SceneSource,
    overrides: Vec<Override>,
    warnings: Vec<String>,
    /// Where the text came from.
    kind: SourceKind,
}

/// Where a scene's text came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum SourceKind {
    /// A file: the engine names an unnamed scene after its stem, as the CLI does.
    File,
    /// Text given by the caller: its lines are real, but it has no file stem to be named after.
    Text,
    /// JSON generated here from a dict or a running simulation: no meaningful lines either.
    Generated,
}

/// Origin of scenes built from dicts.
pub const DICT_ORIGIN: &str = "<dict>";

impl PartialEq for PyScene {
    /// Two scenes are equal when they describe the same simulation, however they were built.
    fn eq(&self, other: &Self) -> bool {
        self.scene == other.scene
    }
}

/// Parses the `set` argument: a mapping of key paths to Python values, or an iterable of
/// `key.path=value` strings.
pub fn parse_overrides(set: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<Override>> {
    let Some(set) = set else { return Ok(Vec::new()) };
    if set.is_none() {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    if let Ok(map) = set.cast::<PyMapping>() {
        for pair in map.items()?.try_iter()? {
            let (key, value): (Bound<'_, PyAny>, Bound<'_, PyAny>) = pair?.extract()?;
            let key: String = key
                .extract()
                .map_err(|_| value_error("override keys must be str, e.g. \"simulation.particle_spacing\""))?;
            if key.contains('=') {
                return Err(value_error(format!(
                    "override key `{key}` contains '=': give either {{\"key.path\": value}} or [\"key.path=value\"]"
                )));
            }
            // The engine's parser reads the key path; the value comes from Python as it is.
            let mut o: Override = format!("{key}=0").parse().map_err(value_error)?;
            o.value = to_json(&value, &key).map_err(value_error)?;
            o.raw = format!("{key}={}", o.value);
            out.push(o);
        }
        return Ok(out);
    }
    let shape_hint = "set must be a mapping {\"key.path\": value} or a list of \"key.path=value\" strings";
    if set.cast::<PyString>().is_ok() {
        return Err(value_error(format!("{shape_hint}, not one string")));
    }
    for item in set.try_iter().map_err(|_| value_error(shape_hint))? {
        let raw: String =
            item?.extract().map_err(|_| value_error("each override in a list must be a \"key.path=value\" string"))?;
        out.push(raw.parse::<Override>().map_err(value_error)?);
    }
    Ok(out)
}

impl PyScene {
    /// Loads `source` with `overrides` through the engine's loader.
    fn load_source(py: Python<'_>, source: SceneSource, overrides: Vec<Override>, kind: SourceKind) -> PyResult<Self> {
        let generated = kind == SourceKind::Generated;
        let (mut scene, warnings) = source.load(&overrides).map_err(|e| scene_error(py, e, generated))?;
        // The engine names an unnamed scene after its origin's file stem; text and dicts have
        // no file, so such a scene stays unnamed.
        let stem = std::path::Path::new(&source.origin).file_stem().and_then(|s| s.to_str());
        if kind != SourceKind::File && scene.name.as_deref() == stem {
            scene.name = None;
        }
        let warnings = warnings.iter().map(|w| w.to_string()).collect();
        Ok(Self { scene, source, overrides, warnings, kind })
    }

    /// A scene handed over by a running simulation: its source is its own JSON form.
    pub fn from_engine(scene: &sph_core::Scene) -> PyResult<Self> {
        let text = serde_json::to_string(scene).map_err(|e| {
            pyo3::exceptions::PyRuntimeError::new_err(format!("internal: cannot serialise the scene: {e}"))
        })?;
        Ok(Self {
            scene: scene.clone(),
            source: SceneSource::from_text(DICT_ORIGIN, SourceFormat::Json, text),
            overrides: Vec::new(),
            warnings: Vec::new(),
            kind: SourceKind::Generated,
        })
    }
}

#[pymethods]
impl PyScene {
    /// Reads a `.toml` or `.json` scene file and validates it. `set`: overrides (see the class
    /// doc). Raises SceneError naming the file, line, key and what would be valid.
    #[staticmethod]
    #[pyo3(signature = (path, set = None))]
    fn load(py: Python<'_>, path: PathBuf, set: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let overrides = parse_overrides(set)?;
        let source = SceneSource::from_file(&path).map_err(|e| scene_error(py, e, false))?;
        Self::load_source(py, source, overrides, SourceKind::File)
    }

    /// Builds a scene from a dict of the file schema (the form `to_dict()` returns). Goes
    /// through the engine's JSON loader, so unknown keys, wrong types and invalid values raise
    /// SceneError with the key path (origin '<dict>', no line numbers).
    #[staticmethod]
    #[pyo3(signature = (d, set = None))]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyAny>, set: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let overrides = parse_overrides(set)?;
        if d.cast::<PyMapping>().is_err() {
            let type_name = d.get_type().name()?.to_string();
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "Scene.from_dict takes a dict of the scene schema, got {type_name}"
            )));
        }
        let value = to_json(d, "")
            .map_err(|m| scene_error(py, sph_core::SceneError::single(DICT_ORIGIN, "", None, m), true))?;
        let source = SceneSource::from_text(DICT_ORIGIN, SourceFormat::Json, value.to_string());
        Self::load_source(py, source, overrides, SourceKind::Generated)
    }

    /// Parses scene text: `format` is "toml" (the default) or "json". `origin` names it in
    /// error messages.
    #[staticmethod]
    #[pyo3(signature = (text, format = "toml", set = None, origin = "<text>"))]
    fn from_text(
        py: Python<'_>,
        text: String,
        format: &str,
        set: Option<&Bound<'_, PyAny>>,
        origin: &str,
    ) -> PyResult<Self> {
        let format = match format {
            "toml" => SourceFormat::Toml,
            "json" => SourceFormat::Json,
            other => return Err(value_error(format!("format must be \"toml\" or \"json\", got {other:?}"))),
        };
        let overrides = parse_overrides(set)?;
        Self::load_source(py, SceneSource::from_text(origin, format, text), overrides, SourceKind::Text)
    }

    /// A new scene with more overrides applied on top of this one's (same syntax as `set`).
    fn with_overrides(&self, py: Python<'_>, set: &Bound<'_, PyAny>) -> PyResult<Self> {
        let new = parse_overrides(Some(set))?;
        // A new value for a key replaces the old override, so that an error names the value
        // that is in effect (the engine attributes a problem to the first matching override).
        let mut overrides: Vec<Override> =
            self.overrides.iter().filter(|o| !new.iter().any(|n| n.path == o.path)).cloned().collect();
        overrides.extend(new);
        Self::load_source(py, self.source.clone(), overrides, self.kind)
    }

    /// The scene as a dict of the file schema, every default filled in; `Scene.from_dict`
    /// reads it back to an equal scene.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::to_python(py, &self.scene)
    }

    /// The scene as JSON text (the `.json` file form). `indent`: spaces per level, or None
    /// for one line.
    #[pyo3(signature = (indent = Some(2)))]
    fn to_json(&self, indent: Option<usize>) -> PyResult<String> {
        let value: serde_json::Value =
            serde_json::from_str(&serde_json::to_string(&self.scene).map_err(|e| value_error(e.to_string()))?)
                .map_err(|e| value_error(e.to_string()))?;
        match indent {
            None => Ok(value.to_string()),
            Some(n) => {
                let pad = vec![b' '; n];
                let mut out = Vec::new();
                let mut ser = serde_json::Serializer::with_formatter(
                    &mut out,
                    serde_json::ser::PrettyFormatter::with_indent(&pad),
                );
                serde::Serialize::serialize(&value, &mut ser).map_err(|e| value_error(e.to_string()))?;
                String::from_utf8(out).map_err(|e| value_error(e.to_string()))
            }
        }
    }

    /// The scene's name (None for an unnamed dict or text).
    #[getter]
    fn name(&self) -> Option<String> {
        self.scene.name.clone()
    }

    /// Where the scene came from: the file path, '<dict>' or the text's origin.
    #[getter]
    fn origin(&self) -> String {
        self.source.origin.clone()
    }

    /// The overrides applied, as "key.path=value" strings.
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.overrides.iter().map(|o| o.raw.clone()).collect()
    }

    /// Validation warnings: legal but probably unintended settings (the CLI prints them).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// Δx, the particle spacing (m).
    #[getter]
    fn particle_spacing(&self) -> f32 {
        self.scene.simulation.particle_spacing
    }

    /// The phase names in scene order (the values of the `phases` arrays index this list).
    #[getter]
    fn phase_names(&self) -> Vec<String> {
        self.scene.phases.iter().map(|p| p.name.clone()).collect()
    }

    fn __repr__(&self) -> String {
        let s = &self.scene;
        format!(
            "Scene(name={:?}, origin={:?}, particle_spacing={}, phases={}, fluids={}, solids={}, bubbles={}, overrides={})",
            s.name.as_deref().unwrap_or(""),
            self.source.origin,
            s.simulation.particle_spacing,
            s.phases.len(),
            s.fluids.len(),
            s.solids.len(),
            s.bubbles.len(),
            self.overrides.len()
        )
    }

    /// Pickling support: the scene's JSON form.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyAny>,))> {
        let from_dict = py.get_type::<PyScene>().getattr("from_dict")?;
        Ok((from_dict, (self.to_dict(py)?,)))
    }
}

/// Accepts a Scene, a path (str or os.PathLike) or a dict, as `Simulation(scene)` does.
pub fn scene_argument(py: Python<'_>, scene: &Bound<'_, PyAny>) -> PyResult<PyScene> {
    if let Ok(s) = scene.cast::<PyScene>() {
        return Ok(s.get().clone());
    }
    if scene.cast::<PyDict>().is_ok() {
        return PyScene::from_dict(py, scene, None);
    }
    if let Ok(path) = scene.extract::<PathBuf>() {
        return PyScene::load(py, path, None);
    }
    let type_name = scene.get_type().name()?.to_string();
    Err(pyo3::exceptions::PyTypeError::new_err(format!(
        "scene must be a sphrs.Scene, a path to a .toml/.json file or a dict, got {type_name}"
    )))
}
