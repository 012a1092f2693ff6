//! `elsync._elsync.Prepared`, behind `elsync.Scenario`: a scenario checked and prepared once
//! ([`elsync::sim::scenario::Prepared`]), varied by changes given as a dict, run as often as
//! needed. [`varied`] is the one place that turns such changes into a new `Prepared`.

use std::path::{Path, PathBuf};

use elsync::sim::run::run_cancellable;
use elsync::sim::scenario::{self, Scenario, ScenarioError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::Value;

use crate::errors::{input_error, InputError, SimulateFailure};
use crate::interrupt::run_interruptible;
use crate::run::Run;

/// What stands for a scenario given as a dict in messages.
pub const DICT_SOURCE: &str = "<scenario dict>";

fn scenario_error(e: ScenarioError) -> PyErr {
    InputError::new_err(e.to_string())
}

/// The scenario parsed from the JSON value of a dict, strictly (as a file is).
fn from_value(value: &Value) -> Result<Scenario, ScenarioError> {
    Scenario::parse(&value.to_string(), Path::new(DICT_SOURCE))
}

fn scenario_arg(scenario: Option<&Bound<'_, PyAny>>) -> PyResult<Scenario> {
    let Some(scenario) = scenario else {
        return Ok(Scenario::default());
    };
    let parsed = if scenario.is_instance_of::<PyDict>() {
        from_value(&crate::values::from_python(scenario, DICT_SOURCE)?)
    } else if let Ok(path) = scenario.extract::<PathBuf>() {
        Scenario::read(&path)
    } else {
        return Err(input_error(format!(
            "scenario must be None, a path or a dict, got {}",
            scenario.get_type().name()?
        )));
    };
    parsed.map_err(scenario_error)
}

/// `patch` merged into `target`: an object into an object key by key (recursively), unless
/// it names another `kind` (another variant: its fields replace the old ones); any other
/// value replaces the target.
fn merge(target: &mut Value, patch: Value) {
    match (target, patch) {
        (Value::Object(old), Value::Object(new))
            if new.get("kind").is_none_or(|kind| old.get("kind") == Some(kind)) =>
        {
            for (key, value) in new {
                merge(old.entry(key).or_insert(Value::Null), value);
            }
        }
        (target, patch) => *target = patch,
    }
}

/// `prepared` with `changes` (a JSON object of scenario fields) merged into its scenario:
/// the result parsed as strictly as a file and prepared by [`scenario::Prepared::vary`],
/// which re-checks the changed scenario's fields and reuses the parsed graph and its analysis
/// when the graph and the arms are unchanged.
///
/// # Errors
/// [`ScenarioError::Invalid`] naming the first invalid field.
pub fn varied(
    prepared: &scenario::Prepared,
    changes: Value,
) -> Result<scenario::Prepared, ScenarioError> {
    let mut value = serde_json::to_value(prepared.scenario())
        .map_err(|e| ScenarioError::Invalid {
            field: "(scenario)".into(),
            problem: format!("cannot be serialised: {e}"),
        })?;
    merge(&mut value, changes);
    let changed = from_value(&value)?;
    prepared.vary(|s| *s = changed)
}

/// A checked, prepared scenario (None: the paper's Section V example, a dict or a path).
#[pyclass(frozen, module = "elsync._elsync")]
pub struct Prepared {
    inner: scenario::Prepared,
}

#[pymethods]
impl Prepared {
    #[new]
    #[pyo3(signature = (scenario=None))]
    fn new(py: Python<'_>, scenario: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let scenario = scenario_arg(scenario)?;
        let inner = py.detach(|| scenario.prepare()).map_err(scenario_error)?;
        Ok(Self { inner })
    }

    /// This scenario with `changes` (a dict of fields) merged in: see [`varied`].
    fn vary(&self, py: Python<'_>, changes: &Bound<'_, PyDict>) -> PyResult<Self> {
        let changes = crate::values::from_python(changes, DICT_SOURCE)?;
        let inner = py
            .detach(|| varied(&self.inner, changes))
            .map_err(scenario_error)?;
        Ok(Self { inner })
    }

    /// The scenario as a dict (every field, defaults filled in).
    #[getter]
    fn scenario<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::values::serialize_to_python(py, self.inner.scenario())
    }

    /// The follower ids in graph order.
    #[getter]
    fn ids(&self) -> Vec<String> {
        self.inner.checked().ids.clone()
    }

    /// Simulates the closed loop; Ctrl-C stops it at its next step (KeyboardInterrupt).
    fn run(&self, py: Python<'_>) -> PyResult<Run> {
        let prepared = &self.inner;
        let run = run_interruptible(py, |cancel| run_cancellable(prepared, cancel))?
            .map_err(SimulateFailure)?;
        Ok(Run::new(run))
    }
}
