//! `elsync._elsync.Prepared`, behind `elsync.Scenario`: a scenario checked and prepared once
//! ([`elsync::sim::scenario::Prepared`]), varied by changes given as a dict, run as often as
//! needed. [`varied`] is the one place that turns such changes into a new `Prepared`.

use std::path::{Path, PathBuf};

use elsync::sim::run::run_cancellable;
use elsync::sim::scenario::{self, Scenario, ScenarioError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::{Map, Value};

use crate::errors::{input_error, SimulateFailure};
use crate::interrupt::run_interruptible;
use crate::run::Run;

/// What stands for a scenario given as a dict in messages.
pub const DICT_SOURCE: &str = "<scenario dict>";

fn scenario_error(e: ScenarioError) -> PyErr {
    crate::errors::InputError::new_err(e.to_string())
}

/// `base` (a scenario's fields) with each of `fields` merged into its field ([`merge`]; a
/// field the base does not write, such as a default `design` or an absent `network`, is
/// added, never the whole scenario replaced), parsed as strictly as a file; an error names
/// the field by its full path ([`Scenario::from_value`]).
fn parse_merged(
    base: &Map<String, Value>,
    fields: &Map<String, Value>,
) -> Result<Scenario, ScenarioError> {
    let mut value = base.clone();
    for (key, field) in fields {
        merge(
            value.entry(key.clone()).or_insert(Value::Null),
            field.clone(),
        );
    }
    Scenario::from_value(Value::Object(value), Path::new(DICT_SOURCE))
}

fn scenario_arg(scenario: Option<&Bound<'_, PyAny>>) -> PyResult<Scenario> {
    let Some(scenario) = scenario else {
        return Ok(Scenario::default());
    };
    let parsed = if let Ok(dict) = scenario.cast::<PyDict>() {
        parse_merged(
            &Map::new(),
            &crate::values::dict_from_python(dict, DICT_SOURCE)?,
        )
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

/// `patch` merged into `target`: an object that [`refines`] an object is merged key by key
/// (recursively); anything else replaces the target (another variant, a robot from its URDF
/// instead of its parameters, a graph in another format, a number).
fn merge(target: &mut Value, patch: Value) {
    match (target, patch) {
        (Value::Object(old), Value::Object(new)) if refines(old, &new) => {
            for (key, value) in new {
                merge(old.entry(key).or_insert(Value::Null), value);
            }
        }
        (target, patch) => *target = patch,
    }
}

/// Whether `new` changes some fields of `old`: every key of `new` is one of `old`'s, and
/// its `kind`, if it names one, is `old`'s.
fn refines(old: &Map<String, Value>, new: &Map<String, Value>) -> bool {
    new.iter().all(|(key, value)| match old.get(key) {
        Some(same) if key == "kind" => same == value,
        Some(_) => true,
        None => false,
    })
}

/// `prepared` with `changes` (scenario fields) merged into its scenario: the result parsed
/// as strictly as a file and prepared by [`scenario::Prepared::vary`], which re-checks the
/// changed scenario's fields and reuses the parsed graph and its analysis when the graph and
/// the arms are unchanged.
///
/// # Errors
/// [`ScenarioError::Invalid`] naming the first invalid field.
pub fn varied(
    prepared: &scenario::Prepared,
    changes: &Map<String, Value>,
) -> Result<scenario::Prepared, ScenarioError> {
    let Ok(Value::Object(base)) = serde_json::to_value(prepared.scenario()) else {
        return Err(ScenarioError::Invalid {
            field: "(scenario)".into(),
            problem: "cannot be written as a JSON object".into(),
        });
    };
    let changed = parse_merged(&base, changes)?;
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
        let changes = crate::values::dict_from_python(changes, DICT_SOURCE)?;
        let inner = py
            .detach(|| varied(&self.inner, &changes))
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
