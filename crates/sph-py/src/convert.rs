//! Plain data between Python and the engine's serde types: Python objects → JSON values (for
//! scenes given as dicts and for override values) and serde types → Python dicts/lists.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyMapping, PyString, PyTuple};
use serde::Serialize;
use serde_json::Value;

/// Converts a Python value into JSON, or says at which key path (`simulation.gravity[1]`) a
/// value has no JSON form. Accepts None, bool, int, float, str, mappings with str keys, lists
/// and tuples, and anything with `tolist()` (numpy arrays and scalars).
pub fn to_json(obj: &Bound<'_, PyAny>, path: &str) -> Result<Value, String> {
    // Recursion depth is bounded by the caller's nesting; cyclic containers are cut off here
    // instead of overflowing the stack.
    to_json_at(obj, path, 0)
}

/// Nesting no scene comes near (the deepest key path has five levels).
const MAX_DEPTH: usize = 64;

fn to_json_at(obj: &Bound<'_, PyAny>, path: &str, depth: usize) -> Result<Value, String> {
    let at = |p: &str| if p.is_empty() { "the scene".to_owned() } else { format!("`{p}`") };
    if depth > MAX_DEPTH {
        return Err(format!(
            "{}: nested more than {MAX_DEPTH} levels deep (a container that contains itself?)",
            at(path)
        ));
    }
    if obj.is_none() {
        return Ok(Value::Null);
    }
    // bool before int: Python's bool is an int subclass.
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if obj.cast::<PyInt>().is_ok() {
        if let Ok(i) = obj.extract::<i64>() {
            return Ok(Value::from(i));
        }
        if let Ok(u) = obj.extract::<u64>() {
            return Ok(Value::from(u));
        }
        return Err(format!("{}: the integer {obj} does not fit in 64 bits", at(path)));
    }
    if let Ok(f) = obj.cast::<PyFloat>() {
        let x = f.value();
        return serde_json::Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| format!("{}: {x} is not a finite number (scene values must be finite)", at(path)));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Value::String(s.to_cow().map_err(|e| e.to_string())?.into_owned()));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        return mapping_to_json(d.items().into_any(), path, depth);
    }
    if let Ok(m) = obj.cast::<PyMapping>() {
        let items = m.items().map_err(|e| format!("{}: {e}", at(path)))?;
        return mapping_to_json(items.into_any(), path, depth);
    }
    if obj.cast::<PyList>().is_ok() || obj.cast::<PyTuple>().is_ok() {
        let mut items = Vec::new();
        for (i, item) in obj.try_iter().map_err(|e| e.to_string())?.enumerate() {
            let item = item.map_err(|e| e.to_string())?;
            items.push(to_json_at(&item, &format!("{path}[{i}]"), depth + 1)?);
        }
        return Ok(Value::Array(items));
    }
    // numpy arrays and scalars (np.float32(0.02), np.array([0, -9.81, 0])).
    if let Ok(list) = obj.call_method0("tolist")
        && !list.is(obj)
    {
        return to_json_at(&list, path, depth + 1);
    }
    let type_name = obj.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into());
    Err(format!(
        "{}: a value of type {type_name} has no place in a scene (use dict, list, tuple, str, int, float, bool or None)",
        at(path)
    ))
}

fn mapping_to_json(items: Bound<'_, PyAny>, path: &str, depth: usize) -> Result<Value, String> {
    let mut map = serde_json::Map::new();
    for pair in items.try_iter().map_err(|e| e.to_string())? {
        let (key, value): (Bound<'_, PyAny>, Bound<'_, PyAny>) =
            pair.and_then(|p| p.extract()).map_err(|e| e.to_string())?;
        let Ok(key) = key.extract::<String>() else {
            let shown = key.repr().map(|r| r.to_string()).unwrap_or_default();
            let at = if path.is_empty() { "the scene".to_owned() } else { format!("`{path}`") };
            return Err(format!("{at}: key {shown} is not a string (scene keys are strings)"));
        };
        let child = if path.is_empty() { key.clone() } else { format!("{path}.{key}") };
        map.insert(key, to_json_at(&value, &child, depth + 1)?);
    }
    Ok(Value::Object(map))
}

/// Converts a JSON value into Python objects (dict, list, str, int, float, bool, None).
pub fn from_json<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(items) => {
            PyList::new(py, items.iter().map(|x| from_json(py, x)).collect::<PyResult<Vec<_>>>()?)?.into_any()
        }
        Value::Object(map) => {
            let d = PyDict::new(py);
            for (k, x) in map {
                d.set_item(k, from_json(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A serde value of the engine as Python data. Goes through JSON text so that f32 fields
/// print as written (0.025, not 0.02500000037252903): serde_json writes the shortest
/// representation of each f32.
pub fn to_python<'py>(py: Python<'py>, value: &impl Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("internal: cannot serialise: {e}")))?;
    let v: Value = serde_json::from_str(&text)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("internal: cannot reparse: {e}")))?;
    from_json(py, &v)
}
