//! Between Python objects and the JSON the Rust side reads and writes.
//!
//! Results go through the text the CLI prints, so `elsync.gains` returns exactly the
//! structure of `elsync gains --json` (serde_json writes the shortest round-trip decimal,
//! which Python's `json` reads back to the same float). Dict inputs go through `json.dumps`,
//! with numpy arrays and scalars (e.g. `np.int64` node ids) turned into lists and numbers.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{IntoPyDict, PyDict, PyFloat, PyList, PyString, PyTuple};
use serde::Serialize;

use crate::errors::{input_error, InternalError};

/// `value` as Python dicts, lists, floats, strings, bools and None.
pub fn to_python<'py, T: Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value)
        .map_err(|e| InternalError::new_err(format!("internal: cannot serialise: {e}")))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// `json.dumps`'s `default`: what numpy's `tolist` makes of an array or scalar.
#[pyfunction]
fn numpy_to_json<'py>(value: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    match value.hasattr("tolist")? {
        true => value.call_method0("tolist"),
        false => Err(PyTypeError::new_err(format!(
            "{} is not JSON-compatible",
            value.get_type().name()?
        ))),
    }
}

/// The deepest nesting of dicts and lists an input may have: serde_json's recursion limit,
/// so nothing the Rust side could read is refused, and a dict that contains itself is an
/// error instead of a native stack overflow.
const MAX_DEPTH: usize = 128;

/// The path (`gains.kc2`, `initial.agents.1.q[0]`) of the first NaN or infinity in
/// `value`, whose dicts, lists and tuples are searched (numpy arrays through `tolist`), at
/// nesting `depth`; `InputError` for `what` nested deeper than [`MAX_DEPTH`].
fn non_finite_path(
    value: &Bound<'_, PyAny>,
    path: &str,
    depth: usize,
    what: &str,
) -> PyResult<Option<String>> {
    if depth > MAX_DEPTH {
        return Err(input_error(format!(
            "{what}: field `{path}` is nested more than {MAX_DEPTH} levels deep (a dict or \
             list that contains itself?)"
        )));
    }
    let child = |key: &str| match path {
        "" => key.to_string(),
        _ => format!("{path}.{key}"),
    };
    let search = |item: &Bound<'_, PyAny>, at: &str| non_finite_path(item, at, depth + 1, what);
    if let Ok(dict) = value.cast::<PyDict>() {
        for (key, item) in dict.iter() {
            if let Some(found) = search(&item, &child(&key.str()?.to_string()))? {
                return Ok(Some(found));
            }
        }
    } else if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        for (k, item) in value.try_iter()?.enumerate() {
            if let Some(found) = search(&item?, &format!("{path}[{k}]"))? {
                return Ok(Some(found));
            }
        }
    } else if value.is_instance_of::<PyFloat>() {
        if !value.extract::<f64>()?.is_finite() {
            return Ok(Some(path.to_string()));
        }
    } else if value.hasattr("tolist")? && !value.is_instance_of::<PyString>() {
        return non_finite_path(&value.call_method0("tolist")?, path, depth, what);
    }
    Ok(None)
}

/// The JSON text of the dict `value`, given as `what`; `InputError` naming the field path
/// of a NaN or infinity (JSON has neither) or whatever else JSON cannot hold.
pub fn from_python(py: Python<'_>, value: &Bound<'_, PyAny>, what: &str) -> PyResult<String> {
    if let Some(path) = non_finite_path(value, "", 0, what)? {
        return Err(input_error(format!(
            "{what}: field `{path}` is not a finite number (NaN or infinity)"
        )));
    }
    let kwargs = [("default", wrap_pyfunction!(numpy_to_json, py)?)].into_py_dict(py)?;
    py.import("json")?
        .call_method("dumps", (value,), Some(&kwargs))
        .map_err(|e| input_error(format!("{what}: {e}")))?
        .extract()
}
