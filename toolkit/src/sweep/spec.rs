//! The sweep spec (schema: `schemas/sweep.schema.json`, example: `examples/sweep_kc2_epsilon.json`):
//! a base scenario, the axes that vary it by field path, and how the axes are combined.

use serde::{Deserialize, Serialize};

use super::error::SweepError;
use super::path::FieldPath;

/// The most cells a sweep may have (a grid's product of axis sizes, or a sample's `cells`).
pub const MAX_CELLS: usize = 100_000_000;

/// A sweep: every cell is the base scenario with one value per axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// The scenario every cell starts from (the scenario file's format; `{}` is the paper's
    /// example).
    #[serde(default = "empty_object")]
    pub base: serde_json::Value,
    /// What varies, in order (a grid's first axis varies slowest).
    pub axes: Vec<Axis>,
    /// How the axes are combined into cells.
    #[serde(default)]
    pub sampling: Sampling,
    /// Seed of the random and Latin-hypercube samples and of the per-cell seeds.
    #[serde(default)]
    pub seed: u64,
    /// Give every cell its own initial-condition seed (`initial.seed` of `random_x`) and
    /// noise seed (`mode.seed` of `sampled`), derived from (`seed`, cell index); an axis on
    /// those fields overrides it.
    #[serde(default)]
    pub per_cell_seeds: bool,
}

fn empty_object() -> serde_json::Value {
    serde_json::Value::Object(serde_json::Map::new())
}

/// One varied field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// The field: a JSON pointer (`/gains/kc2`, `/robots/2/m2`) or a dotted path
    /// (`gains.kc2`, `leader.trajectory.q2.sinusoids.0.amplitude`) into the scenario.
    pub path: String,
    /// An explicit list of values (any JSON: numbers, seeds, whole graphs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<serde_json::Value>>,
    /// A numeric interval.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range: Option<Range>,
}

/// A numeric interval of an axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// Lower end (included).
    pub low: f64,
    /// Upper end (included in a grid).
    pub high: f64,
    /// Points of a grid, equally spaced on the scale from `low` to `high` (grid only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<usize>,
    /// Linear or logarithmic spacing (and sampling density).
    #[serde(default)]
    pub scale: Scale,
}

/// Spacing of a range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    /// Equal steps in the value.
    #[default]
    Linear,
    /// Equal steps in its logarithm (both ends > 0).
    Log,
}

/// How the axes are combined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Sampling {
    /// Every combination (ranges need `count`), the first axis slowest.
    #[default]
    Grid,
    /// `cells` independent uniform draws (log-uniform on a log range; a values axis draws
    /// one of its values).
    Random {
        /// Number of cells.
        cells: usize,
    },
    /// A Latin hypercube of `cells` points: each axis's interval cut into `cells` equal
    /// strata, each stratum used once, a uniform draw inside it.
    LatinHypercube {
        /// Number of cells.
        cells: usize,
    },
    /// An explicit list: every axis gives `values` of the same length, cell k takes the
    /// k-th value of each.
    List,
}

/// An axis's domain, checked.
#[derive(Debug, Clone, PartialEq)]
pub enum Domain {
    /// Explicit values.
    Values(Vec<serde_json::Value>),
    /// A numeric interval.
    Range(Range),
}

/// A checked axis.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckedAxis {
    /// The field.
    pub path: FieldPath,
    /// Its values.
    pub domain: Domain,
}

fn spec_error(field: String, problem: impl Into<String>) -> SweepError {
    SweepError::Spec {
        field,
        problem: problem.into(),
    }
}

impl SweepSpec {
    /// Parses the spec text of `file` (strictly: unknown keys are refused).
    ///
    /// # Errors
    /// [`SweepError::Input`] with line and column.
    pub fn parse(text: &str, file: &std::path::Path) -> Result<Self, SweepError> {
        Ok(crate::input::parse_json(text, file)?)
    }

    /// Reads a spec file.
    ///
    /// # Errors
    /// [`SweepError::Input`] if it cannot be read or parsed.
    pub fn read(file: &std::path::Path) -> Result<Self, SweepError> {
        Ok(crate::input::read_json(file)?)
    }

    /// The axes checked against the sampling, and the number of cells.
    ///
    /// # Errors
    /// [`SweepError::Spec`] naming the axis field (`axes[1].range.count`) and the problem.
    pub fn check(&self) -> Result<(Vec<CheckedAxis>, usize), SweepError> {
        if self.axes.is_empty() {
            return Err(spec_error("axes".into(), "at least one axis is needed"));
        }
        let axes = self
            .axes
            .iter()
            .enumerate()
            .map(|(i, a)| check_axis(i, a, self.sampling))
            .collect::<Result<Vec<_>, _>>()?;
        for (i, a) in axes.iter().enumerate() {
            if let Some(j) = axes[..i].iter().position(|b| b.path == a.path) {
                return Err(spec_error(
                    format!("axes[{i}].path"),
                    format!("`{}` is already axis {j}", a.path),
                ));
            }
        }
        let cells = self.cell_count(&axes)?;
        Ok((axes, cells))
    }

    fn cell_count(&self, axes: &[CheckedAxis]) -> Result<usize, SweepError> {
        let cells = match self.sampling {
            Sampling::Grid => axes.iter().try_fold(1_usize, |n, a| {
                n.checked_mul(axis_len(&a.domain).unwrap_or(0))
                    .filter(|&n| n <= MAX_CELLS)
            }),
            Sampling::Random { cells } | Sampling::LatinHypercube { cells } => Some(cells),
            Sampling::List => {
                let n = axis_len(&axes[0].domain).unwrap_or(0);
                if let Some(i) = axes.iter().position(|a| axis_len(&a.domain) != Some(n)) {
                    return Err(spec_error(
                        format!("axes[{i}].values"),
                        format!(
                            "a list needs the same number of values on every axis ({n} on axis 0)"
                        ),
                    ));
                }
                Some(n)
            }
        };
        match cells {
            Some(n) if (1..=MAX_CELLS).contains(&n) => Ok(n),
            _ => Err(spec_error(
                "sampling".into(),
                format!("the sweep must have between 1 and {MAX_CELLS:e} cells"),
            )),
        }
    }
}

/// Number of values of a domain: a list's length, a range's `count` (`None` without one).
#[must_use]
pub fn axis_len(domain: &Domain) -> Option<usize> {
    match domain {
        Domain::Values(v) => Some(v.len()),
        Domain::Range(r) => r.count,
    }
}

fn check_axis(i: usize, axis: &Axis, sampling: Sampling) -> Result<CheckedAxis, SweepError> {
    let field = |name: &str| format!("axes[{i}].{name}");
    let path = FieldPath::parse(&axis.path).map_err(|p| spec_error(field("path"), p))?;
    let domain = match (&axis.values, &axis.range) {
        (Some(v), None) if v.is_empty() => {
            return Err(spec_error(field("values"), "must not be empty"))
        }
        (Some(v), None) => Domain::Values(v.clone()),
        (None, Some(r)) => {
            check_range(r, sampling).map_err(|(name, p)| spec_error(field(name), p))?;
            Domain::Range(*r)
        }
        _ => {
            return Err(spec_error(
                field("values"),
                "an axis has exactly one of `values` and `range`",
            ))
        }
    };
    Ok(CheckedAxis { path, domain })
}

fn check_range(r: &Range, sampling: Sampling) -> Result<(), (&'static str, String)> {
    if !(r.low.is_finite() && r.high.is_finite() && r.low <= r.high) {
        return Err((
            "range",
            format!("needs finite low ≤ high, got [{}, {}]", r.low, r.high),
        ));
    }
    if r.scale == Scale::Log && r.low <= 0.0 {
        return Err((
            "range.low",
            format!("a log range needs low > 0, got {}", r.low),
        ));
    }
    match (sampling, r.count) {
        (Sampling::Grid, None | Some(0)) => Err((
            "range.count",
            "a grid needs count ≥ 1 on every range".into(),
        )),
        (Sampling::List, _) => Err(("range", "a list takes `values` only".into())),
        (Sampling::Random { .. } | Sampling::LatinHypercube { .. }, Some(_)) => Err((
            "range.count",
            "only a grid takes a count (a sample's size is `sampling.cells`)".into(),
        )),
        _ => Ok(()),
    }
}
