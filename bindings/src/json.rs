//! Rust results as Python objects, through the JSON text the CLI prints: so `elsync.gains`
//! returns exactly the structure of `elsync gains --json` (serde_json writes the shortest
//! round-trip decimal, which Python's `json` reads back to the same float).

use pyo3::prelude::*;
use serde::Serialize;

use crate::errors::InternalError;

/// `value` as Python dicts, lists, floats, strings, bools and None.
pub fn to_python<'py, T: Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value)
        .map_err(|e| InternalError::new_err(format!("internal: cannot serialise: {e}")))?;
    py.import("json")?.call_method1("loads", (text,))
}
