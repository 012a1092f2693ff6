//! Between Python objects and the JSON the Rust side reads and writes.
//!
//! Results go through the text the CLI prints, so `elsync.gains` returns exactly the
//! structure of `elsync gains --json` (serde_json writes the shortest round-trip decimal,
//! which Python's `json` reads back to the same float). Dict inputs go through `json.dumps`,
//! with numpy arrays and scalars (e.g. `np.int64` node ids) turned into lists and numbers.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::IntoPyDict;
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

/// The JSON text of the dict `value`, given as `what`; `InputError` if it has something
/// JSON cannot hold.
pub fn from_python(py: Python<'_>, value: &Bound<'_, PyAny>, what: &str) -> PyResult<String> {
    let kwargs = [("default", wrap_pyfunction!(numpy_to_json, py)?)].into_py_dict(py)?;
    py.import("json")?
        .call_method("dumps", (value,), Some(&kwargs))
        .map_err(|e| input_error(format!("{what}: {e}")))?
        .extract()
}
