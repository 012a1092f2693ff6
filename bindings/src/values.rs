//! Values between Python and Rust as Python objects: a dict argument (a graph, a scenario, a
//! sweep spec, a scenario's changes) becomes a [`serde_json::Value`] by pyo3's own types,
//! and a result (the gain report, a run's summary, a scenario) becomes dicts, lists,
//! floats, ints, strings, bools and None. No JSON text crosses the boundary.
//!
//! Numpy arrays and scalars (`np.int64` node ids, an `np.ndarray` of weights) are read
//! through their `tolist`, a networkx graph through its node-link data; a NaN or infinity (JSON has neither) is refused naming its field
//! path, as is anything else JSON cannot hold.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde::Serialize;
use serde_json::{Map, Number, Value};

use crate::errors::{input_error, InternalError};

/// The deepest nesting of dicts and lists an input may have: serde_json's recursion limit,
/// so nothing the Rust side could read is refused, and a dict that contains itself is an
/// error instead of a native stack overflow.
const MAX_DEPTH: usize = 128;

/// The dict (or list, number, ...) `value`, given as `what`, as a [`Value`].
///
/// # Errors
/// `InputError` naming the field path of a NaN or infinity, of a value JSON cannot hold,
/// or of a nesting deeper than [`MAX_DEPTH`].
pub fn from_python(value: &Bound<'_, PyAny>, what: &str) -> PyResult<Value> {
    Reader { what }.read(value, "", 0)
}

/// The dict `dict`, given as `what`, as a JSON object: [`from_python`] of a dict.
///
/// # Errors
/// As [`from_python`].
pub fn dict_from_python(dict: &Bound<'_, PyDict>, what: &str) -> PyResult<Map<String, Value>> {
    Reader { what }.object(dict, "", 0)
}

/// What names the input in messages.
struct Reader<'a> {
    what: &'a str,
}

impl Reader<'_> {
    fn error(&self, path: &str, problem: &str) -> PyErr {
        match path {
            "" => input_error(format!("{}: {problem}", self.what)),
            _ => input_error(format!("{}: field `{path}` {problem}", self.what)),
        }
    }

    fn read(&self, value: &Bound<'_, PyAny>, path: &str, depth: usize) -> PyResult<Value> {
        if depth > MAX_DEPTH {
            let problem = format!(
                "is nested more than {MAX_DEPTH} levels deep (a dict or list that contains \
                 itself?)"
            );
            return Err(self.error(path, &problem));
        }
        if value.is_none() {
            Ok(Value::Null)
        } else if value.is_instance_of::<PyBool>() {
            Ok(Value::Bool(value.extract()?))
        } else if value.is_instance_of::<PyInt>() {
            self.integer(value, path)
        } else if value.is_instance_of::<PyFloat>() {
            let x: f64 = value.extract()?;
            Number::from_f64(x)
                .map(Value::Number)
                .ok_or_else(|| self.error(path, "is not a finite number (NaN or infinity)"))
        } else if value.is_instance_of::<PyString>() {
            Ok(Value::String(value.extract()?))
        } else if let Ok(dict) = value.cast::<PyDict>() {
            self.object(dict, path, depth).map(Value::Object)
        } else if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
            let items = value
                .try_iter()?
                .enumerate()
                .map(|(k, item)| self.read(&item?, &format!("{path}[{k}]"), depth + 1));
            Ok(Value::Array(items.collect::<PyResult<_>>()?))
        } else if value.hasattr("tolist")? {
            self.read(&value.call_method0("tolist")?, path, depth)
        } else if let Some(data) = networkx_node_link(value).map_err(|e| self.error(path, &e))? {
            self.read(&data, path, depth)
        } else {
            let problem = format!("({}) is not JSON-compatible", value.get_type().name()?);
            Err(self.error(path, &problem))
        }
    }

    fn integer(&self, value: &Bound<'_, PyAny>, path: &str) -> PyResult<Value> {
        if let Ok(i) = value.extract::<i64>() {
            return Ok(Value::from(i));
        }
        match value.extract::<u64>() {
            Ok(u) => Ok(Value::from(u)),
            Err(_) => Err(self.error(path, "is an integer out of the 64-bit range")),
        }
    }

    fn object(
        &self,
        dict: &Bound<'_, PyDict>,
        path: &str,
        depth: usize,
    ) -> PyResult<Map<String, Value>> {
        let mut map = Map::new();
        for (key, item) in dict.iter() {
            let name = if key.is_instance_of::<PyString>() || key.is_instance_of::<PyInt>() {
                key.str()?.to_string()
            } else {
                let problem = format!("has a key of type {}", key.get_type().name()?);
                return Err(self.error(path, &problem));
            };
            let at = match path {
                "" => name.clone(),
                _ => format!("{path}.{name}"),
            };
            map.insert(name, self.read(&item, &at, depth + 1)?);
        }
        Ok(map)
    }
}

/// A networkx graph (`networkx.DiGraph`, `networkx.Graph`) as its node-link dict,
/// `networkx.node_link_data(value, edges="edges")`: the graph's `leader` attribute (else
/// node 0) is the leader and an edge's `weight` attribute its weight (default 1), as in a
/// node-link file (`gains/src/format.rs`); `None` for anything else.
///
/// # Errors
/// A message saying how to convert the graph where networkx cannot (networkx < 3.4).
fn networkx_node_link<'py>(value: &Bound<'py, PyAny>) -> Result<Option<Bound<'py, PyAny>>, String> {
    let module = value
        .get_type()
        .module()
        .map_or(String::new(), |m| m.to_string());
    if !module.starts_with("networkx.") || !value.hasattr("adj").unwrap_or(false) {
        return Ok(None);
    }
    let convert = || -> PyResult<Bound<'py, PyAny>> {
        let json_graph = value.py().import("networkx.readwrite.json_graph")?;
        let kwargs = PyDict::new(value.py());
        kwargs.set_item("edges", "edges")?;
        json_graph.call_method("node_link_data", (value,), Some(&kwargs))
    };
    convert().map(Some).map_err(|e| {
        format!(
            "is a networkx graph that networkx could not write as node-link data ({e}): \
             pass networkx.node_link_data(G) instead (examples/paper_graph_networkx.json \
             shows the format)"
        )
    })
}

/// `value` as Python objects: objects as dicts (keys in serde_json's order), arrays as
/// lists, integers as ints, other numbers as floats (the same f64), null as None.
pub fn to_python<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any(),
            // Without serde_json's arbitrary precision every other number is an f64.
            (None, None) => PyFloat::new(py, n.as_f64().unwrap_or_default()).into_any(),
        },
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(items) => {
            let items = items.iter().map(|v| to_python(py, v));
            PyList::new(py, items.collect::<PyResult<Vec<_>>>()?)?.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (key, v) in map {
                dict.set_item(key, to_python(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

/// A Rust result (a report, a summary, a scenario) as Python objects, by [`to_python`].
pub fn serialize_to_python<'py, T: Serialize>(
    py: Python<'py>,
    value: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let value = serde_json::to_value(value)
        .map_err(|e| InternalError::new_err(format!("internal: cannot serialise: {e}")))?;
    to_python(py, &value)
}
