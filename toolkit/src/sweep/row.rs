//! One cell's result as a flat row: its index and status, its parameters, and the
//! [`Summary`] of `elsync simulate --json` flattened to dotted column names
//! (`agents.<id>.errors.position.tail_max`, `theorem.assessment.kc2_margin`, `stats.steps`).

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
/// back with Rust's exact parser, so a resumed sweep has the bits of an uninterrupted one),
/// an integer as a number, text as a one-element array.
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
    type Error = std::num::ParseFloatError;

    fn try_from(w: Wire) -> Result<Self, Self::Error> {
        Ok(match w {
            Wire::Float(x) => Datum::Float(x.parse()?),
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
}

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
}

/// One axis value of a cell: the column's name (the dotted path), the value, and its index
/// in the axis's list of values (for a values axis).
pub type Param = (String, Value, Option<usize>);

impl Row {
    /// The row of cell `index` with its axis values and its run's outcome. A value that is
    /// not a scalar (a graph) is recorded as its index in the axis's list.
    #[must_use]
    pub fn new(index: usize, params: &[Param], outcome: &Outcome) -> Self {
        let (status, error) = match outcome {
            Outcome::Finished(_) => ("ok", Datum::Null),
            Outcome::Diverged(m) => ("diverged", Datum::Text(m.clone())),
            Outcome::Failed(m) => ("failed", Datum::Text(m.clone())),
        };
        let mut columns = vec![
            ("cell".to_string(), Datum::Int(index as i64)),
            (STATUS.into(), Datum::Text(status.into())),
            ("error".into(), error),
        ];
        for (name, value, position) in params {
            let datum = Datum::from_scalar(value)
                .unwrap_or_else(|| Datum::Int(position.map_or(-1, |p| p as i64)));
            columns.push((format!("param.{name}"), datum));
        }
        if let Outcome::Finished(summary) = outcome {
            flatten(summary, String::new(), &mut columns);
        }
        Self {
            cell: index,
            columns,
        }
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
