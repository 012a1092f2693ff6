//! `elsync._elsync.gains`, behind `elsync.gains`: [`elsync::gains_report::report`], the
//! function behind `elsync gains --json`, returning the same structure as Python objects.

use std::path::PathBuf;

use elsync::gains_report::{report_with, GainsRequest, GraphInput, PSelection};
use elsync_gains::eigopt::Settings;
use elsync_gains::Gains;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyString};

use crate::errors::{input_error, GainsFailure};

/// What stands for a graph given as a dict in messages and in `graph.source`.
pub const DICT_SOURCE: &str = "<graph dict>";

/// The graph argument: None (the paper's Fig. 1), a path, or a dict in one of the JSON
/// graph formats (ours or networkx node-link), held as the document
/// [`GraphInput::Text`] reads (the gain report's one way in for a graph that is not a file).
enum GraphArg {
    Paper,
    File(PathBuf),
    Document(String),
}

fn graph_arg(graph: Option<&Bound<'_, PyAny>>) -> PyResult<GraphArg> {
    let Some(graph) = graph else {
        return Ok(GraphArg::Paper);
    };
    if let Ok(path) = graph.extract::<PathBuf>() {
        return Ok(GraphArg::File(path));
    }
    let value = crate::values::from_python(graph, DICT_SOURCE)?;
    match value {
        serde_json::Value::Object(_) => Ok(GraphArg::Document(value.to_string())),
        _ => Err(input_error(format!(
            "graph must be None, a path, a dict or a networkx graph, got {}",
            graph.get_type().name()?
        ))),
    }
}

/// A number argument `name` (None: absent): an `InputError` naming it for anything else (a
/// string, a list, a bool).
fn number_arg(name: &str, value: Option<&Bound<'_, PyAny>>) -> PyResult<Option<f64>> {
    let Some(value) = value.filter(|v| !v.is_none()) else {
        return Ok(None);
    };
    let number = match value.is_instance_of::<PyBool>() {
        true => None,
        false => value.extract::<f64>().ok(),
    };
    match number {
        Some(x) => Ok(Some(x)),
        None => Err(input_error(format!(
            "{name}: expected a number, got {} ({})",
            value.repr()?,
            value.get_type().name()?
        ))),
    }
}

/// κ: None or "auto" for the κ minimising the k_c2 bound, else a number.
fn kappa_arg(kappa: Option<&Bound<'_, PyAny>>) -> PyResult<Option<f64>> {
    match kappa {
        None => Ok(None),
        Some(k) if k.is_instance_of::<PyString>() => match k.extract::<String>()?.as_str() {
            "auto" => Ok(None),
            text => Err(input_error(format!(
                "kappa: expected a number or `auto`, got `{text}`"
            ))),
        },
        Some(k) => k
            .extract::<f64>()
            .map(Some)
            .map_err(|_| input_error(format!("kappa: expected a number or `auto`, got {k}"))),
    }
}

fn p_arg(p: &str) -> PyResult<PSelection> {
    PSelection::from_name(p).ok_or_else(|| {
        let names: Vec<String> = PSelection::NAMES
            .iter()
            .map(|(n, _)| format!("\"{n}\""))
            .collect();
        input_error(format!(
            "p must be one of {}, got \"{p}\"",
            names.join(", ")
        ))
    })
}

/// A positive finite number for `name`, or the default if None (as the CLI's `--gap` and
/// `--max-seconds`).
fn positive_arg(name: &str, value: Option<&Bound<'_, PyAny>>, default: f64) -> PyResult<f64> {
    match number_arg(name, value)? {
        None => Ok(default),
        Some(v) if v.is_finite() && v > 0.0 => Ok(v),
        Some(v) => Err(input_error(format!(
            "{name}: expected a positive finite number, got {}",
            elsync_gains::number::shortest(v)
        ))),
    }
}

/// The report of `elsync gains --json` for the same input (schema "elsync-gains/2") as a
/// dict; `elsync.gains` documents the arguments.
#[pyfunction]
#[pyo3(signature = (
    graph=None, *, kappa=None, kc1=None, kc2=None, kc3=None, ko1=None, ko2=None, zbar0=None,
    p="both", gap=None, max_seconds=None
))]
#[allow(clippy::too_many_arguments)]
pub fn gains<'py>(
    py: Python<'py>,
    graph: Option<&Bound<'py, PyAny>>,
    kappa: Option<&Bound<'py, PyAny>>,
    kc1: Option<&Bound<'py, PyAny>>,
    kc2: Option<&Bound<'py, PyAny>>,
    kc3: Option<&Bound<'py, PyAny>>,
    ko1: Option<&Bound<'py, PyAny>>,
    ko2: Option<&Bound<'py, PyAny>>,
    zbar0: Option<&Bound<'py, PyAny>>,
    p: &str,
    gap: Option<&Bound<'py, PyAny>>,
    max_seconds: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let defaults = Settings::default();
    let settings = Settings {
        gap_tolerance: positive_arg("gap", gap, defaults.gap_tolerance)?,
        max_seconds: positive_arg("max_seconds", max_seconds, defaults.max_seconds)?,
        ..defaults
    };
    let graph = graph_arg(graph)?;
    let kappa = kappa_arg(kappa)?;
    let paper = Gains::default();
    let request = GainsRequest {
        graph: match &graph {
            GraphArg::Paper => GraphInput::Paper,
            GraphArg::File(path) => GraphInput::File(path),
            GraphArg::Document(text) => GraphInput::Text {
                text,
                name: DICT_SOURCE,
            },
        },
        gains: Gains {
            ko1: number_arg("ko1", ko1)?.unwrap_or(paper.ko1),
            ko2: number_arg("ko2", ko2)?.unwrap_or(paper.ko2),
            kc1: number_arg("kc1", kc1)?.unwrap_or(paper.kc1),
            kc2: number_arg("kc2", kc2)?.unwrap_or(paper.kc2),
            kc3: number_arg("kc3", kc3)?.unwrap_or(paper.kc3),
            kappa: kappa.unwrap_or(paper.kappa),
        },
        kappa_auto: kappa.is_none(),
        zbar0: number_arg("zbar0", zbar0)?,
        p: p_arg(p)?,
    };
    let report = py
        .detach(|| report_with(&request, settings, &mut |_| {}))
        .map_err(GainsFailure)?;
    crate::values::serialize_to_python(py, &report)
}
