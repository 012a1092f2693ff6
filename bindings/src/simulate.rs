//! `elsync.simulate`: [`elsync::sim::run::run_scenario`], the function behind
//! `elsync simulate`, returning its summary (the dict `elsync simulate --json` prints) and
//! every recorded quantity of its time series as numpy arrays.

use std::path::{Path, PathBuf};

use elsync::sim::run::run_cancellable;
use elsync::sim::scenario::Scenario;
use elsync::sim::series::{FollowerSeries, TimeSeries, Vector};
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::errors::{input_error, InputError, SimulateFailure};
use crate::interrupt::run_interruptible;

/// What stands for a scenario given as a dict in messages.
pub const DICT_SOURCE: &str = "<scenario dict>";

fn scenario_arg(py: Python<'_>, scenario: Option<&Bound<'_, PyAny>>) -> PyResult<Scenario> {
    let Some(scenario) = scenario else {
        return Ok(Scenario::default());
    };
    let parsed = if scenario.is_instance_of::<PyDict>() {
        let text = crate::json::from_python(py, scenario, DICT_SOURCE)?;
        Scenario::parse(&text, Path::new(DICT_SOURCE))
    } else if let Ok(path) = scenario.extract::<PathBuf>() {
        Scenario::read(&path)
    } else {
        return Err(input_error(format!(
            "scenario must be None, a path or a dict, got {}",
            scenario
                .get_type()
                .name()
                .map_or("?".into(), |n| n.to_string())
        )));
    };
    parsed.map_err(|e| InputError::new_err(e.to_string()))
}

/// One vector quantity over time: shape (T, 2).
fn over_time(v: &Vector) -> Array2<f64> {
    Array2::from_shape_fn((v.values.len(), 2), |(k, c)| v.values[k][c])
}

/// Quantity `pick` of every follower: shape (T, N, 2).
fn per_follower<'a>(
    ts: &'a TimeSeries,
    pick: impl Fn(&'a FollowerSeries) -> &'a Vector,
) -> Array3<f64> {
    Array3::from_shape_fn((ts.len(), ts.followers.len(), 2), |(k, i, c)| {
        pick(&ts.followers[i]).values[k][c]
    })
}

/// Error norm `index` (of `ERROR_NAMES`) of every follower: shape (T, N).
fn error_norms(ts: &TimeSeries, index: usize) -> Array2<f64> {
    Array2::from_shape_fn((ts.len(), ts.followers.len()), |(k, i)| {
        ts.followers[i].errors[index].values[k]
    })
}

/// Simulates the closed loop of a scenario (default: the paper's Section V example), as
/// `elsync simulate` does.
///
/// scenario: None, a path to a scenario JSON file, or a dict of the same structure
/// (schemas/scenario.schema.json; every field has the paper's default, so {} is the paper's
/// example).
///
/// Returns a dict: "summary" (the dict `elsync simulate --json` prints), "ids" (follower
/// ids, in the order of the arrays), "t" (T,), "leader" {"q", "qd", "x", "z": (T, 2)},
/// "q", "qd", "x", "z", "xhat", "zhat", "tau" (T, N, 2) (x and z from the true states, x̂
/// and ẑ the observers' estimates), with the repaired design also "w" (T, N, 2) (the
/// correction of rp-01; summary["design"] gives γ), with the heterogeneous design's leader
/// observer also "sigma" (T, N, 2) (the integral term's state, rp-10) and "q0hat" (T, N, 2)
/// (each follower's estimate C η_i of the leader's angles), "errors" {name: (T, N)} with the
/// summary's error names (position, velocity, x, z, x_observer, z_observer; norms of the
/// errors; x is ‖x − w − x₀‖ with the repaired design), "units"
/// {name: unit} of every array, and "csv" (the text of timeseries.csv). The arrays hold
/// the recorded instants (every output.csv_interval seconds).
///
/// Raises elsync.InputError (a ValueError) with the CLI's message for a bad scenario,
/// elsync.InternalError if the run diverges or its integrator fails, KeyboardInterrupt
/// on Ctrl-C (the run stops at its next step).
#[pyfunction]
#[pyo3(signature = (scenario=None))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let scenario = scenario_arg(py, scenario)?;
    let prepared = scenario
        .prepare()
        .map_err(|e| InputError::new_err(e.to_string()))?;
    // On Ctrl-C the run stops at its next step.
    let result = run_interruptible(py, |cancel| run_cancellable(&prepared, cancel))?
        .map_err(SimulateFailure)?;
    let ts = &result.series;
    let ids: Vec<&str> = ts.followers.iter().map(|f| f.id.as_str()).collect();
    let out = PyDict::new(py);
    let units = PyDict::new(py);
    out.set_item("summary", crate::json::to_python(py, &result.summary)?)?;
    out.set_item("ids", &ids)?;
    out.set_item("t", Array1::from(ts.t.values.clone()).into_pyarray(py))?;
    units.set_item("t", ts.t.unit)?;
    let leader = PyDict::new(py);
    let l = &ts.leader;
    for v in [&l.q, &l.qd, &l.x, &l.z] {
        leader.set_item(v.name, over_time(v).into_pyarray(py))?;
    }
    out.set_item("leader", leader)?;
    if let Some(first) = ts.followers.first() {
        for (index, v) in first.vectors().iter().enumerate() {
            let array = per_follower(ts, |f| f.vectors()[index]);
            out.set_item(v.name, array.into_pyarray(py))?;
            units.set_item(v.name, v.units)?;
        }
        if let Some(w) = &first.correction {
            // Every follower has w when the first has (one design for all).
            let array = per_follower(ts, |f| f.correction.as_ref().unwrap_or(w));
            out.set_item(w.name, array.into_pyarray(py))?;
            units.set_item(w.name, w.units)?;
        }
        if let Some(tracking) = &first.tracking {
            for (index, v) in tracking.iter().enumerate() {
                let array = per_follower(ts, |f| f.tracking.as_ref().map_or(v, |t| &t[index]));
                out.set_item(v.name, array.into_pyarray(py))?;
                units.set_item(v.name, v.units)?;
            }
        }
    }
    let errors = PyDict::new(py);
    let error_units = PyDict::new(py);
    for (index, e) in ts
        .followers
        .first()
        .map_or(&[][..], |f| &f.errors[..])
        .iter()
        .enumerate()
    {
        errors.set_item(e.name, error_norms(ts, index).into_pyarray(py))?;
        error_units.set_item(e.name, e.unit)?;
    }
    out.set_item("errors", errors)?;
    units.set_item("errors", error_units)?;
    out.set_item("units", units)?;
    out.set_item("csv", PyString::new(py, &ts.to_csv()))?;
    Ok(out)
}
