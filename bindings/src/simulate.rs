//! `elsync.simulate`: [`elsync::sim::closed_loop::run`], the function behind `elsync simulate`,
//! returning its summary (the dict `elsync simulate --json` prints) and its time series
//! (the rows of `--out`'s timeseries.csv) as numpy arrays.

use std::path::{Path, PathBuf};

use elsync::input;
use elsync::sim::scenario::{Scenario, ScenarioError};
use elsync::sim::closed_loop::{run, SimulateError};
use elsync::sim::summary::{ERROR_NAMES, FOLLOWER_COLUMNS, LEADER_COLUMNS};
use numpy::ndarray::{Array1, Array2, Array3, Axis};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::errors::{input_error, InputError, InternalError};

/// What stands for a scenario given as a dict in messages.
pub const DICT_SOURCE: &str = "<scenario dict>";

/// The per-follower columns of the time series that form 2-vectors, by result key.
const VECTORS: [(&str, [&str; 2]); 3] = [
    ("q", [FOLLOWER_COLUMNS[0], FOLLOWER_COLUMNS[1]]),
    ("qd", [FOLLOWER_COLUMNS[2], FOLLOWER_COLUMNS[3]]),
    ("tau", [FOLLOWER_COLUMNS[4], FOLLOWER_COLUMNS[5]]),
];

/// The leader's columns, by result key.
const LEADER: [(&str, [&str; 2]); 2] = [
    ("q", [LEADER_COLUMNS[0], LEADER_COLUMNS[1]]),
    ("qd", [LEADER_COLUMNS[2], LEADER_COLUMNS[3]]),
];

fn scenario_arg(py: Python<'_>, scenario: Option<&Bound<'_, PyAny>>) -> PyResult<Scenario> {
    let Some(scenario) = scenario else {
        return Ok(Scenario::default());
    };
    let parsed = if scenario.is_instance_of::<PyDict>() {
        let text = crate::json::from_python(py, scenario, DICT_SOURCE)?;
        input::parse_json(&text, Path::new(DICT_SOURCE)).map_err(ScenarioError::from)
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

/// The time series: its column names and its rows.
struct Table {
    header: Vec<String>,
    rows: Array2<f64>,
}

impl Table {
    fn parse(csv: &str) -> PyResult<Self> {
        let bad = |what: String| InternalError::new_err(format!("internal: time series: {what}"));
        let mut lines = csv.lines();
        let header: Vec<String> = lines
            .next()
            .ok_or_else(|| bad("empty".into()))?
            .split(',')
            .map(str::to_string)
            .collect();
        let mut values = Vec::new();
        let mut n_rows = 0;
        for (k, line) in lines.enumerate() {
            let row: Vec<f64> = line
                .split(',')
                .map(str::parse)
                .collect::<Result<_, _>>()
                .map_err(|e| bad(format!("row {}: {e}", k + 1)))?;
            if row.len() != header.len() {
                return Err(bad(format!("row {} has {} fields", k + 1, row.len())));
            }
            values.extend(row);
            n_rows += 1;
        }
        let rows = Array2::from_shape_vec((n_rows, header.len()), values)
            .expect("every row has the header's length");
        Ok(Table { header, rows })
    }

    fn column(&self, name: &str) -> PyResult<Array1<f64>> {
        let j = self.header.iter().position(|h| h == name).ok_or_else(|| {
            InternalError::new_err(format!("internal: time series has no column `{name}`"))
        })?;
        Ok(self.rows.column(j).to_owned())
    }

    /// Columns `{id}_{suffix}` for every follower: shape (rows, followers).
    fn per_follower(&self, ids: &[String], suffix: &str) -> PyResult<Array2<f64>> {
        let columns = ids
            .iter()
            .map(|id| self.column(&format!("{id}_{suffix}")))
            .collect::<PyResult<Vec<_>>>()?;
        let views: Vec<_> = columns.iter().map(|c| c.view()).collect();
        Ok(numpy::ndarray::stack(Axis(1), &views).expect("columns of one table"))
    }

    /// Two per-follower columns as a vector: shape (rows, followers, 2).
    fn per_follower_vector(&self, ids: &[String], suffixes: [&str; 2]) -> PyResult<Array3<f64>> {
        let a = self.per_follower(ids, suffixes[0])?;
        let b = self.per_follower(ids, suffixes[1])?;
        Ok(numpy::ndarray::stack(Axis(2), &[a.view(), b.view()]).expect("same shapes"))
    }

    fn vector(&self, names: [&str; 2]) -> PyResult<Array2<f64>> {
        let a = self.column(names[0])?;
        let b = self.column(names[1])?;
        Ok(numpy::ndarray::stack(Axis(1), &[a.view(), b.view()]).expect("same lengths"))
    }
}

/// Simulates the closed loop of a scenario (default: the paper's Section V example), as
/// `elsync simulate` does.
///
/// scenario: None, a path to a scenario JSON file, or a dict of the same structure
/// (schemas/scenario.schema.json; every field has the paper's default, so {} is the paper's
/// example).
///
/// Returns a dict: "summary" (the dict `elsync simulate --json` prints), "ids" (follower
/// ids, in the order of the arrays), "t" (T,), "leader" {"q", "qd": (T, 2)}, "q", "qd",
/// "tau" (T, N, 2), "errors" {name: (T, N)} with the summary's error names (position,
/// velocity, x, z, x_observer, z_observer; norms of the errors), and "csv" (the text of
/// timeseries.csv). The arrays hold the rows of timeseries.csv (every
/// output.csv_interval seconds).
///
/// Raises elsync.InputError (a ValueError) with the CLI's message for a bad scenario,
/// elsync.InternalError if the run diverges or its integrator fails.
#[pyfunction]
#[pyo3(signature = (scenario=None))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let scenario = scenario_arg(py, scenario)?;
    let result = py.detach(|| run(&scenario)).map_err(|e| match e {
        SimulateError::Scenario(e) => InputError::new_err(e.to_string()),
        other => InternalError::new_err(other.to_string()),
    })?;
    let ids: Vec<String> = result.summary.agents.iter().map(|a| a.id.clone()).collect();
    let table = Table::parse(&result.csv)?;
    let out = PyDict::new(py);
    out.set_item("summary", crate::json::to_python(py, &result.summary)?)?;
    out.set_item("ids", &ids)?;
    out.set_item("t", table.column("t_s")?.into_pyarray(py))?;
    let leader = PyDict::new(py);
    for (key, names) in LEADER {
        leader.set_item(key, table.vector(names)?.into_pyarray(py))?;
    }
    out.set_item("leader", leader)?;
    for (key, suffixes) in VECTORS {
        let values = table.per_follower_vector(&ids, suffixes)?;
        out.set_item(key, values.into_pyarray(py))?;
    }
    let errors = PyDict::new(py);
    // The error-norm columns follow q, q̇ and τ, in the order of ERROR_NAMES.
    for (name, suffix) in ERROR_NAMES.into_iter().zip(&FOLLOWER_COLUMNS[6..]) {
        errors.set_item(name, table.per_follower(&ids, suffix)?.into_pyarray(py))?;
    }
    out.set_item("errors", errors)?;
    out.set_item("csv", PyString::new(py, &result.csv))?;
    Ok(out)
}
