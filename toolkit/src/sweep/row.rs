//! One cell's result as a flat row: its index and status, its parameters, and the
//! [`Summary`] of `elsync simulate --json` flattened to dotted column names
//! (`agents.<id>.errors.position.tail_max`, `theorem.assessment.kc2_margin`, `stats.steps`).
//! The columns are a function of the spec alone ([`summary_columns`] of every follower id
//! the spec's graphs have): a value a run does not have is an empty cell.

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::sim::run::SimulateError;
use crate::sim::summary::Summary;

/// One value of a table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(into = "Wire", try_from = "Wire")]
pub enum Datum {
    /// A float (never NaN or infinite: serde writes those as null).
    Float(f64),
    /// An integer (counts, ids given as numbers).
    Int(i64),
    /// A verdict.
    Bool(bool),
    /// Text (status, error message, a string parameter).
    Text(String),
    /// No value (an option that is absent, a column this cell does not have).
    Null,
}

/// A datum in a chunk file: a float as the text of its shortest round-trip decimal (read
/// back with Rust's exact parser, so a resumed sweep has the bits of an uninterrupted one;
/// a non-finite float is refused, as no row holds one), an integer as a number, text as a
/// one-element array.
#[derive(Serialize, Deserialize)]
#[serde(untagged)]
enum Wire {
    Float(String),
    Int(i64),
    Bool(bool),
    Text([String; 1]),
    Null,
}

impl From<Datum> for Wire {
    fn from(d: Datum) -> Self {
        match d {
            Datum::Float(x) => Wire::Float(format!("{x:?}")),
            Datum::Int(i) => Wire::Int(i),
            Datum::Bool(b) => Wire::Bool(b),
            Datum::Text(t) => Wire::Text([t]),
            Datum::Null => Wire::Null,
        }
    }
}

impl TryFrom<Wire> for Datum {
    type Error = String;

    fn try_from(w: Wire) -> Result<Self, String> {
        Ok(match w {
            Wire::Float(text) => match text.parse::<f64>() {
                Ok(x) if x.is_finite() => Datum::Float(x),
                _ => return Err(format!("`{text}` is not a finite number")),
            },
            Wire::Int(i) => Datum::Int(i),
            Wire::Bool(b) => Datum::Bool(b),
            Wire::Text([t]) => Datum::Text(t),
            Wire::Null => Datum::Null,
        })
    }
}

impl Datum {
    /// A JSON scalar as a datum (objects and arrays are not scalars: `None`).
    #[must_use]
    pub fn from_scalar(v: &Value) -> Option<Self> {
        Some(match v {
            Value::Null => Datum::Null,
            Value::Bool(b) => Datum::Bool(*b),
            Value::String(s) => Datum::Text(s.clone()),
            Value::Number(n) => match (n.as_i64(), n.as_f64()) {
                (Some(i), _) if !n.is_f64() => Datum::Int(i),
                (_, Some(x)) => Datum::Float(x),
                _ => Datum::Null,
            },
            Value::Array(_) | Value::Object(_) => return None,
        })
    }
}

/// How a cell's run ended.
pub const STATUS: &str = "status";

/// One cell's row: (column, value) in column order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The cell's index.
    pub cell: usize,
    /// Its columns.
    pub columns: Vec<(String, Datum)>,
}

/// How a cell's run ended: its summary as JSON, or why there is none.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The run finished: the JSON of its [`Summary`].
    Finished(Value),
    /// It diverged (the message names time and follower).
    Diverged(String),
    /// Its integrator or the summary's serialisation failed.
    Failed(String),
    /// It needed more work than the spec's budget allows (not run, or stopped).
    OverBudget(String),
    /// Its graph (of a generated family) has no spanning tree from the leader: not run.
    NoSpanningTree(String),
}

/// The statuses of a row, one per [`Outcome`] variant.
pub const STATUSES: [&str; 5] = [
    "ok",
    "diverged",
    "failed",
    "over budget",
    "no spanning tree",
];

impl Outcome {
    /// The outcome of a run's result.
    #[must_use]
    pub fn of(result: Result<&Summary, &SimulateError>) -> Self {
        match result {
            Ok(summary) => match serde_json::to_value(summary) {
                Ok(v) => Outcome::Finished(v),
                Err(e) => Outcome::Failed(format!("internal: cannot serialise the summary: {e}")),
            },
            Err(e @ SimulateError::Diverged { .. }) => Outcome::Diverged(e.to_string()),
            Err(e) => Outcome::Failed(e.to_string()),
        }
    }

    /// Its status and error message.
    fn status(&self) -> (&'static str, Datum) {
        let (k, message) = match self {
            Outcome::Finished(_) => return (STATUSES[0], Datum::Null),
            Outcome::Diverged(m) => (1, m),
            Outcome::Failed(m) => (2, m),
            Outcome::OverBudget(m) => (3, m),
            Outcome::NoSpanningTree(m) => (4, m),
        };
        (STATUSES[k], Datum::Text(message.clone()))
    }
}

/// The columns before the parameters.
pub const LEADING: [&str; 3] = ["cell", STATUS, "error"];

impl Row {
    /// The row of cell `index` with its parameter columns (`param.<path>`, value) and its
    /// run's outcome.
    #[must_use]
    pub fn new(index: usize, params: Vec<(String, Datum)>, outcome: &Outcome) -> Self {
        let (status, error) = outcome.status();
        let mut columns = vec![
            (LEADING[0].to_string(), Datum::Int(index as i64)),
            (LEADING[1].into(), Datum::Text(status.into())),
            (LEADING[2].into(), error),
        ];
        columns.extend(params);
        if let Outcome::Finished(summary) = outcome {
            flatten(summary, String::new(), &mut columns);
        }
        Self {
            cell: index,
            columns,
        }
    }
}

/// The summary's columns for followers `ids`, each with a value of its kind: those of a
/// summary in which every optional part is present (the theorem's assessment and V_c check,
/// the repaired design's fields), so that every run's columns are among them. A part that is
/// absent from a run leaves its columns empty.
#[must_use]
pub fn summary_columns(ids: &[String]) -> Vec<(String, Datum)> {
    let mut columns = Vec::new();
    let prototype = serde_json::to_value(prototype(ids)).unwrap_or(Value::Null);
    flatten(&prototype, String::new(), &mut columns);
    columns
}

/// A summary with every option present (its numbers mean nothing: only its shape is used).
fn prototype(ids: &[String]) -> Summary {
    use crate::sim::summary::{AgentSummary, DesignRecord, ErrorStats, REPAIRED_X_ERROR};
    use crate::sim::theorem::{LyapunovCheck, TheoremCheck};
    let stats = ErrorStats {
        final_value: 0.0,
        peak: 0.0,
        tail_max: 0.0,
        decay_rate: Some(0.0),
        converged: true,
    };
    let agents = ids
        .iter()
        .map(|id| AgentSummary {
            id: id.clone(),
            errors: crate::sim::series::ERROR_NAMES
                .iter()
                .map(|name| (name.to_string(), stats))
                .collect(),
            peak_torque: 0.0,
        })
        .collect();
    let assessment = elsync_gains::Assessment {
        kc2_bound: 0.0,
        kc2_margin: 0.0,
        varpi_interval: Some((0.0, 0.0)),
        varpi: Some(0.0),
        alphas: Some(elsync_gains::Alphas {
            alpha1: 0.0,
            alpha2: 0.0,
            alpha3: 0.0,
            alpha4: 0.0,
        }),
        alpha_bar: Some(0.0),
        kc3: elsync_gains::analysis::Kc3Condition {
            zbar0: Some(0.0),
            satisfied: Some(true),
        },
        satisfied: Some(true),
    };
    Summary {
        horizon: 0.0,
        converged_threshold: 0.0,
        // The implicit methods' counts are left out of a summary when zero: nonzero here so
        // that their columns exist (empty for explicit runs).
        stats: crate::integrate::Stats {
            jacobian_evaluations: 1,
            factorisations: 1,
            ..Default::default()
        },
        agents,
        theorem: TheoremCheck {
            zbar0: 0.0,
            p_choice: Some(elsync_gains::PChoice::Lemma2),
            assessment: Some(assessment),
            lyapunov: Some(LyapunovCheck {
                initial: 0.0,
                final_value: 0.0,
                intervals: 0,
                violations: 0,
                worst_excess: 0.0,
                worst_time: 0.0,
            }),
        },
        design: DesignRecord::Repaired {
            gamma: 0.0,
            gamma_auto: false,
            saturation: Some(0.0),
            x_error: REPAIRED_X_ERROR,
        },
    }
}
/// Appends the scalars of `v` under dotted names; an array of objects with an `id` is keyed
/// by the ids, any other array by position.
fn flatten(v: &Value, prefix: String, out: &mut Vec<(String, Datum)>) {
    let join = |key: &str| match prefix.is_empty() {
        true => key.to_string(),
        false => format!("{prefix}.{key}"),
    };
    match v {
        Value::Object(map) => {
            for (key, value) in map {
                flatten(value, join(key), out);
            }
        }
        Value::Array(items) => {
            for (k, item) in items.iter().enumerate() {
                let key = match item.get("id") {
                    Some(Value::String(id)) => id.clone(),
                    _ => k.to_string(),
                };
                let inner = match item {
                    Value::Object(map) => {
                        let mut map = map.clone();
                        map.remove("id");
                        Value::Object(map)
                    }
                    other => other.clone(),
                };
                flatten(&inner, join(&key), out);
            }
        }
        scalar => {
            if let Some(d) = Datum::from_scalar(scalar) {
                out.push((prefix, d));
            }
        }
    }
}
