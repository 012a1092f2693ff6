//! One cell's result as a flat row: its index and status, its parameters, and the values of
//! its [`Summary`] under dotted column names (`agents.<id>.errors.position.tail_max`,
//! `theorem.assessment.kc2_margin`, `stats.steps`), each column listed explicitly.
//! The columns are a function of the spec alone ([`summary_columns`] of every follower id
//! the spec's graphs have): a value a run does not have is an empty cell.

use serde::{Deserialize, Serialize};
use serde_json::Value;

use elsync_gains::{Assessment, PChoice};

use crate::sim::correction::PositionLoop;
use crate::sim::run::SimulateError;
use crate::sim::summary::{AgentSummary, DesignRecord, ErrorStats, Summary};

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
    /// The run finished with this summary.
    Finished(Box<Summary>),
    /// It diverged (the message names time and follower).
    Diverged(String),
    /// Its integrator failed.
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
            Ok(summary) => Outcome::Finished(Box::new(summary.clone())),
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
            summary_row(summary, &mut columns);
        }
        Self {
            cell: index,
            columns,
        }
    }
}

/// The type a column holds, fixed by the spec (the expansion's `column_types`), never by the
/// results: a column that a run leaves empty keeps its type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnType {
    /// Numbers, any of them missing (integers in a float column are widened).
    Float,
    /// Integers that every row has (the cell index, an axis of integers).
    Int,
    /// Verdicts, any of them missing.
    Bool,
    /// Text, or values of mixed kinds (written as their CSV text).
    Text,
}

impl ColumnType {
    /// The type of a column that can hold exactly `values` (a [`Datum::Null`] among them is
    /// a missing value): integers stay integers only without a missing value.
    pub fn of<'a>(values: impl IntoIterator<Item = &'a Datum>) -> Self {
        let mut kind = None;
        let mut missing = false;
        for d in values {
            let k = match d {
                Datum::Null => {
                    missing = true;
                    continue;
                }
                Datum::Float(_) => ColumnType::Float,
                Datum::Int(_) => ColumnType::Int,
                Datum::Bool(_) => ColumnType::Bool,
                Datum::Text(_) => ColumnType::Text,
            };
            kind = Some(match (kind, k) {
                (None, k) => k,
                (Some(a), b) if a == b => a,
                (Some(ColumnType::Int), ColumnType::Float)
                | (Some(ColumnType::Float), ColumnType::Int) => ColumnType::Float,
                _ => ColumnType::Text,
            });
        }
        match (kind, missing) {
            (Some(ColumnType::Int), true) => ColumnType::Float,
            (Some(k), _) => k,
            (None, _) => ColumnType::Text,
        }
    }
}

/// The summary's columns for followers `ids`, in table order, each with its type: every
/// field of [`Summary`] a run can have, listed explicitly (per follower [`agent_fields`],
/// then [`RUN_COLUMNS`]); a part absent from a run (the theorem's assessment, a design's
/// fields) leaves its columns empty, so every number may be missing and is a float column.
#[must_use]
pub fn summary_columns(ids: &[String]) -> Vec<(String, ColumnType)> {
    let per_agent = ids.iter().flat_map(|id| {
        agent_fields(None).map(move |(name, kind, _)| (format!("agents.{id}.{name}"), kind))
    });
    let run = RUN_COLUMNS
        .iter()
        .map(|(name, kind, _)| (name.to_string(), *kind));
    per_agent.chain(run).collect()
}

/// The values of `summary` in its columns ([`summary_columns`]); a column it has no value
/// in is left out.
fn summary_row(summary: &Summary, out: &mut Vec<(String, Datum)>) {
    for agent in &summary.agents {
        let values = agent_fields(Some(agent))
            .filter_map(|(name, _, d)| Some((format!("agents.{}.{name}", agent.id), d?)));
        out.extend(values);
    }
    let run = RUN_COLUMNS
        .iter()
        .filter_map(|(name, _, get)| Some((name.to_string(), get(summary)?)));
    out.extend(run);
}

/// A follower's columns (after `agents.<id>.`), their types and `agent`'s values: its
/// errors' statistics by error name in alphabetical order, then its peak torque.
fn agent_fields(
    agent: Option<&AgentSummary>,
) -> impl Iterator<Item = (String, ColumnType, Option<Datum>)> + '_ {
    let mut names = crate::sim::series::ERROR_NAMES;
    names.sort_unstable();
    let errors = names.into_iter().flat_map(move |error| {
        let stats = agent.and_then(|a| a.errors.get(error));
        ERROR_STATS.iter().map(move |&(stat, kind, get)| {
            (format!("errors.{error}.{stat}"), kind, stats.and_then(get))
        })
    });
    let torque = (
        "peak_torque".to_string(),
        F,
        agent.and_then(|a| float(a.peak_torque)),
    );
    errors.chain(std::iter::once(torque))
}

/// A summary's value in one column, `None` for none: an absent part, a number that is not
/// finite (the summary's JSON writes it as null), a count the method does not make (the
/// JSON leaves it out).
type Get<T> = fn(&T) -> Option<Datum>;

fn float(x: f64) -> Option<Datum> {
    x.is_finite().then_some(Datum::Float(x))
}

fn count(n: usize) -> Option<Datum> {
    Some(Datum::Int(n as i64))
}

fn nonzero(n: usize) -> Option<Datum> {
    (n > 0).then_some(Datum::Int(n as i64))
}

fn text(t: &str) -> Option<Datum> {
    Some(Datum::Text(t.to_string()))
}

fn verdict(b: bool) -> Option<Datum> {
    Some(Datum::Bool(b))
}

const F: ColumnType = ColumnType::Float;
const B: ColumnType = ColumnType::Bool;
const T: ColumnType = ColumnType::Text;

/// The statistics of one error, `errors.<name>.<stat>`, in table order.
const ERROR_STATS: [(&str, ColumnType, Get<ErrorStats>); 5] = [
    ("converged", B, |e| verdict(e.converged)),
    ("decay_rate", F, |e| e.decay_rate.and_then(float)),
    ("final_value", F, |e| float(e.final_value)),
    ("peak", F, |e| float(e.peak)),
    ("tail_max", F, |e| float(e.tail_max)),
];

/// The theorem's assessment, if the run has one.
fn assessment(s: &Summary) -> Option<&Assessment> {
    s.theorem.assessment.as_ref()
}

/// The repaired or heterogeneous design's (γ, γ was auto, saturation).
fn correction(s: &Summary) -> Option<(f64, bool, Option<f64>)> {
    match s.design {
        DesignRecord::Paper { .. } => None,
        DesignRecord::Repaired {
            gamma,
            gamma_auto,
            saturation,
            ..
        }
        | DesignRecord::Heterogeneous {
            gamma,
            gamma_auto,
            saturation,
            ..
        } => Some((gamma, gamma_auto, saturation)),
    }
}

/// The heterogeneous design's values that only it has.
struct Tracking {
    mu: Option<f64>,
    beta: Option<f64>,
    exosystem_states: usize,
    ko3: Option<f64>,
}

/// The heterogeneous design's μ, β, exosystem states and k_{o,3}.
fn tracking(s: &Summary) -> Option<Tracking> {
    match s.design {
        DesignRecord::Heterogeneous {
            mu,
            beta,
            exosystem_states,
            ko3,
            ..
        } => Some(Tracking {
            mu,
            beta,
            exosystem_states,
            ko3,
        }),
        _ => None,
    }
}

/// The run's columns, after the followers', in table order (alphabetical by path, the
/// order of the summary's JSON keys).
const RUN_COLUMNS: [(&str, ColumnType, Get<Summary>); 38] = [
    ("converged_threshold", F, |s| float(s.converged_threshold)),
    ("design.beta", F, |s| tracking(s)?.beta.and_then(float)),
    ("design.exosystem_states", F, |s| {
        count(tracking(s)?.exosystem_states)
    }),
    ("design.gamma", F, |s| float(correction(s)?.0)),
    ("design.gamma_auto", B, |s| verdict(correction(s)?.1)),
    ("design.kind", T, |s| text(design_kind(&s.design))),
    ("design.ko3", F, |s| tracking(s)?.ko3.and_then(float)),
    ("design.mu", F, |s| tracking(s)?.mu.and_then(float)),
    ("design.position_loop", T, |s| {
        text(position_loop(&s.design)?)
    }),
    ("design.saturation", F, |s| correction(s)?.2.and_then(float)),
    ("design.x_error", T, |s| text(x_error(&s.design))),
    ("horizon", F, |s| float(s.horizon)),
    ("stats.factorisations", F, |s| {
        nonzero(s.stats.factorisations)
    }),
    ("stats.jacobian_evaluations", F, |s| {
        nonzero(s.stats.jacobian_evaluations)
    }),
    ("stats.rejected", F, |s| count(s.stats.rejected)),
    ("stats.rhs_evaluations", F, |s| {
        count(s.stats.rhs_evaluations)
    }),
    ("stats.steps", F, |s| count(s.stats.steps)),
    ("theorem.assessment.alpha_bar", F, |s| {
        assessment(s)?.alpha_bar.and_then(float)
    }),
    ("theorem.assessment.alphas.alpha1", F, |s| {
        float(assessment(s)?.alphas?.alpha1)
    }),
    ("theorem.assessment.alphas.alpha2", F, |s| {
        float(assessment(s)?.alphas?.alpha2)
    }),
    ("theorem.assessment.alphas.alpha3", F, |s| {
        float(assessment(s)?.alphas?.alpha3)
    }),
    ("theorem.assessment.alphas.alpha4", F, |s| {
        float(assessment(s)?.alphas?.alpha4)
    }),
    ("theorem.assessment.kc2_bound", F, |s| {
        float(assessment(s)?.kc2_bound)
    }),
    ("theorem.assessment.kc2_margin", F, |s| {
        float(assessment(s)?.kc2_margin)
    }),
    ("theorem.assessment.kc3.satisfied", B, |s| {
        verdict(assessment(s)?.kc3.satisfied?)
    }),
    ("theorem.assessment.kc3.zbar0", F, |s| {
        float(assessment(s)?.kc3.zbar0?)
    }),
    ("theorem.assessment.satisfied", B, |s| {
        verdict(assessment(s)?.satisfied?)
    }),
    ("theorem.assessment.varpi", F, |s| {
        float(assessment(s)?.varpi?)
    }),
    ("theorem.assessment.varpi_interval.0", F, |s| {
        float(assessment(s)?.varpi_interval?.0)
    }),
    ("theorem.assessment.varpi_interval.1", F, |s| {
        float(assessment(s)?.varpi_interval?.1)
    }),
    ("theorem.lyapunov.final_value", F, |s| {
        float(s.theorem.lyapunov?.final_value)
    }),
    ("theorem.lyapunov.initial", F, |s| {
        float(s.theorem.lyapunov?.initial)
    }),
    ("theorem.lyapunov.intervals", F, |s| {
        count(s.theorem.lyapunov?.intervals)
    }),
    ("theorem.lyapunov.violations", F, |s| {
        count(s.theorem.lyapunov?.violations)
    }),
    ("theorem.lyapunov.worst_excess", F, |s| {
        float(s.theorem.lyapunov?.worst_excess)
    }),
    ("theorem.lyapunov.worst_time", F, |s| {
        float(s.theorem.lyapunov?.worst_time)
    }),
    ("theorem.p_choice", T, |s| {
        text(p_choice(s.theorem.p_choice?))
    }),
    ("theorem.zbar0", F, |s| float(s.theorem.zbar0)),
];

/// The design's `kind`, as the summary's JSON names it.
fn design_kind(d: &DesignRecord) -> &'static str {
    match d {
        DesignRecord::Paper { .. } => "paper",
        DesignRecord::Repaired { .. } => "repaired",
        DesignRecord::Heterogeneous { .. } => "heterogeneous",
    }
}

/// The heterogeneous design's position loop (hd-12), `None` for the other designs.
fn position_loop(d: &DesignRecord) -> Option<&'static str> {
    match d {
        DesignRecord::Heterogeneous { position_loop, .. } => Some(match position_loop {
            PositionLoop::Graph => "graph",
            PositionLoop::Local => "local",
        }),
        _ => None,
    }
}

/// The quantity the design's `x` error measures.
fn x_error(d: &DesignRecord) -> &'static str {
    match *d {
        DesignRecord::Paper { x_error }
        | DesignRecord::Repaired { x_error, .. }
        | DesignRecord::Heterogeneous { x_error, .. } => x_error,
    }
}

/// The P of the theorem's check, as the summary's JSON names it.
fn p_choice(p: PChoice) -> &'static str {
    match p {
        PChoice::Lemma2 => "lemma2",
        PChoice::Corrected => "corrected",
        PChoice::Optimal => "optimal",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::correction::{Auto, Design, GammaSpec, PositionLoop};
    use crate::sim::scenario::Scenario;

    /// Every value of a run's row has its column, in each design: the heterogeneous
    /// design's μ, β, exosystem states and k_o3 are columns (they were not when the columns came
    /// from a summary of the repaired design, and its cells failed).
    #[test]
    fn every_design_has_its_columns() {
        let auto = GammaSpec::Auto(Auto::Auto);
        let designs = [
            Design::Paper,
            Design::Repaired {
                gamma: auto,
                saturation: Some(0.5),
            },
            Design::Heterogeneous {
                gamma: auto,
                mu: auto,
                beta: Some(auto),
                saturation: Some(0.5),
                ko3: Some(10.0),
                position_loop: PositionLoop::Graph,
            },
        ];
        for design in designs {
            let scenario = Scenario {
                design,
                horizon: 0.01,
                ..Scenario::default()
            };
            let run = crate::sim::run::run_scenario(&scenario).unwrap();
            let ids: Vec<String> = run.summary.agents.iter().map(|a| a.id.clone()).collect();
            let columns: Vec<String> = summary_columns(&ids).into_iter().map(|c| c.0).collect();
            let mut row = Vec::new();
            summary_row(&run.summary, &mut row);
            for (name, _) in &row {
                assert!(columns.contains(name), "{design:?}: {name}");
            }
            assert!(row.iter().any(|(n, _)| n == "design.kind"));
            // The extended-state observer's k_o3 is the heterogeneous design's column.
            let ko3 = row.iter().find(|(n, _)| n == "design.ko3").map(|(_, v)| v);
            match design {
                Design::Heterogeneous { .. } => {
                    assert_eq!(ko3, Some(&Datum::Float(10.0)), "{design:?}");
                }
                _ => assert_eq!(ko3, None, "{design:?}"),
            }
        }
    }
}
