//! `elsync.gains`: [`elsync::gains_report::report`], the function behind `elsync gains --json`,
//! returning the same structure as a dict.

use std::path::PathBuf;

use elsync::gains_report::{report_with, GainsRequest, GraphInput, PSelection};
use elsync_gains::eigopt::Settings;
use elsync_gains::Gains;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::errors::{input_error, GainsFailure};

/// What stands for a graph given as a dict in messages and in `graph.source`.
pub const DICT_SOURCE: &str = "<graph dict>";

/// The graph argument: None (the paper's Fig. 1), a path, or a dict in one of the JSON
/// graph formats (ours or networkx node-link).
enum GraphArg {
    Paper,
    File(PathBuf),
    Json(String),
}

fn graph_arg(py: Python<'_>, graph: Option<&Bound<'_, PyAny>>) -> PyResult<GraphArg> {
    let Some(graph) = graph else {
        return Ok(GraphArg::Paper);
    };
    if graph.is_instance_of::<PyDict>() {
        return crate::json::from_python(py, graph, DICT_SOURCE).map(GraphArg::Json);
    }
    graph.extract::<PathBuf>().map(GraphArg::File).map_err(|_| {
        input_error(format!(
            "graph must be None, a path or a dict, got {}",
            graph
                .get_type()
                .name()
                .map_or("?".into(), |n| n.to_string())
        ))
    })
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
fn positive_arg(name: &str, value: Option<f64>, default: f64) -> PyResult<f64> {
    match value {
        None => Ok(default),
        Some(v) if v.is_finite() && v > 0.0 => Ok(v),
        Some(v) => Err(input_error(format!(
            "{name}: expected a positive finite number, got {v}"
        ))),
    }
}

/// The gains Theorem 1 guarantees for a communication graph (eq. (eq_r2_them)), for Lemma
/// 2's P and the SDP's optimal P: the dict `elsync gains --json` prints for the same input
/// (schema "elsync-gains/2").
///
/// graph: None (the paper's Fig. 1), a path to a JSON graph file, or a dict in our format
/// or networkx's node-link format (`networkx.node_link_data(G)` of a DiGraph).
/// kappa: κ > 1 of eq. (cd-02), or None / "auto" for the κ minimising the k_c2 bound.
/// kc1, kc2, kc3, ko1, ko2: the gains (None: the paper's Sec. V values, `Gains::default()`).
/// zbar0: z̄₀ = sup_t ‖ż₀(t)‖ of Assumption 1, if known.
/// p: "lemma2", "corrected", "optimal", "both" or "all" (as `--p`).
/// gap: the relative gap (bound − value)/value at which the optimal P's search stops
/// (`--gap`); max_seconds: its wall-time budget (`--max-seconds`); None: the CLI's defaults.
/// The optimal P's value, certified upper bound and gap are in its entry of `p`, under
/// `["sdp"]["solve"]`.
///
/// Raises elsync.InputError (a ValueError) with the CLI's message for a bad graph or bad
/// gains, elsync.InternalError for a numerical failure.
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
    kc1: Option<f64>,
    kc2: Option<f64>,
    kc3: Option<f64>,
    ko1: Option<f64>,
    ko2: Option<f64>,
    zbar0: Option<f64>,
    p: &str,
    gap: Option<f64>,
    max_seconds: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let defaults = Settings::default();
    let settings = Settings {
        gap_tolerance: positive_arg("gap", gap, defaults.gap_tolerance)?,
        max_seconds: positive_arg("max_seconds", max_seconds, defaults.max_seconds)?,
        ..defaults
    };
    let graph = graph_arg(py, graph)?;
    let kappa = kappa_arg(kappa)?;
    let paper = Gains::default();
    let request = GainsRequest {
        graph: match &graph {
            GraphArg::Paper => GraphInput::Paper,
            GraphArg::File(path) => GraphInput::File(path),
            GraphArg::Json(text) => GraphInput::Text {
                text,
                name: DICT_SOURCE,
            },
        },
        gains: Gains {
            ko1: ko1.unwrap_or(paper.ko1),
            ko2: ko2.unwrap_or(paper.ko2),
            kc1: kc1.unwrap_or(paper.kc1),
            kc2: kc2.unwrap_or(paper.kc2),
            kc3: kc3.unwrap_or(paper.kc3),
            kappa: kappa.unwrap_or(paper.kappa),
        },
        kappa_auto: kappa.is_none(),
        zbar0,
        p: p_arg(p)?,
    };
    let report = py
        .detach(|| report_with(&request, settings, &mut |_| {}))
        .map_err(GainsFailure)?;
    crate::json::to_python(py, &report)
}
