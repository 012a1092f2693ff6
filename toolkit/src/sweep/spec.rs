//! The sweep spec (schema: `schemas/sweep.schema.json`, example: `examples/sweep_kc2_epsilon.json`):
//! a base scenario, the axes that vary it by field path, and how the axes are combined.

use serde::{Deserialize, Serialize};

use super::error::SweepError;
use super::family::{FamilyKind, Member};
use super::path::FieldPath;
use elsync_gains::number::shortest;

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
    /// Give every cell its own initial-condition seed (`initial.seed` of `random_x`), noise
    /// seed (`mode.seed` of `sampled`) and network seed (`network.seed`, when the base has a
    /// network), derived from (`seed`, cell index); an axis on those fields overrides it.
    #[serde(default)]
    pub per_cell_seeds: bool,
    /// The work limit of every cell.
    #[serde(default)]
    pub budget: Budget,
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
    /// A generated family of graphs (path `graph` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub family: Option<Family>,
}

/// A family of graphs generated from one graph: plausible failures and extensions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Family {
    /// Which family.
    pub kind: FamilyKind,
    /// The graph it is generated from (the format of `elsync gains`); default: the base
    /// scenario's graph.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub of: Option<serde_json::Value>,
}

/// The work limit of every cell: a cell over it is a row with status `over budget`, never a
/// hang. `steps` is deterministic (the same rows on any machine); `seconds` is a safety net
/// whose outcome depends on the machine's speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Budget {
    /// The most integration steps (accepted + rejected) of one cell: a fixed-step cell that
    /// needs more is not run, an adaptive integrator's `max_steps` is capped at it.
    pub steps: usize,
    /// The most wall-clock seconds of one cell's run.
    pub seconds: f64,
}

/// Default [`Budget::steps`]: 50 times the 2·10⁴ RK4 steps of the paper's 20-s example at
/// 1 ms.
pub const DEFAULT_BUDGET_STEPS: usize = 1_000_000;
/// Default [`Budget::seconds`].
pub const DEFAULT_BUDGET_SECONDS: f64 = 60.0;
/// The largest budget in steps (a fixed-step run's own limit).
pub const MAX_BUDGET_STEPS: usize = 100_000_000;
/// The smallest budget in seconds: the watchdog's clock looks every tenth of the budget,
/// and a run's own clock is read at its end (a cell that took longer is over the budget
/// whether or not the watchdog saw it), so that no budget is shorter than a run can be
/// timed meaningfully.
pub const MIN_BUDGET_SECONDS: f64 = 1e-3;
/// The largest budget in seconds (a day).
pub const MAX_BUDGET_SECONDS: f64 = 86_400.0;

impl Default for Budget {
    fn default() -> Self {
        Self {
            steps: DEFAULT_BUDGET_STEPS,
            seconds: DEFAULT_BUDGET_SECONDS,
        }
    }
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
#[serde(
    tag = "kind",
    rename_all = "snake_case",
    deny_unknown_fields,
    try_from = "RawSampling"
)]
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

/// `sampling` as written: `cells` is refused where it means nothing (grid, list).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSampling {
    kind: SamplingKind,
    cells: Option<usize>,
}

#[derive(Deserialize)]
#[serde(rename_all = "snake_case")]
enum SamplingKind {
    Grid,
    Random,
    LatinHypercube,
    List,
}

impl TryFrom<RawSampling> for Sampling {
    type Error = String;

    fn try_from(raw: RawSampling) -> Result<Self, String> {
        match (raw.kind, raw.cells) {
            (SamplingKind::Grid, None) => Ok(Sampling::Grid),
            (SamplingKind::List, None) => Ok(Sampling::List),
            (SamplingKind::Random, Some(cells)) => Ok(Sampling::Random { cells }),
            (SamplingKind::LatinHypercube, Some(cells)) => Ok(Sampling::LatinHypercube { cells }),
            (SamplingKind::Grid | SamplingKind::List, Some(_)) => Err(
                "`sampling.cells`: a grid or a list takes no `cells` (its size comes from the \
                 axes)"
                    .into(),
            ),
            (SamplingKind::Random | SamplingKind::LatinHypercube, None) => {
                Err("`sampling.cells`: a random or Latin-hypercube sample needs `cells`".into())
            }
        }
    }
}

/// An axis's domain, checked.
#[derive(Debug, Clone, PartialEq)]
pub enum Domain {
    /// Explicit values.
    Values(Vec<serde_json::Value>),
    /// A numeric interval.
    Range(Range),
    /// Generated graphs.
    Family {
        /// The graph they are generated from.
        of: serde_json::Value,
        /// The graphs.
        members: Vec<Member>,
    },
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
    /// [`SweepError::Input`] with line and column (for a spec that is not an object, where
    /// its value starts).
    pub fn parse(text: &str, file: &std::path::Path) -> Result<Self, SweepError> {
        let value: serde_json::Value = crate::input::parse_json(text, file)?;
        if !value.is_object() {
            let start = text.len() - text.trim_start().len();
            let (line, column) = super::span::line_column(text, start);
            return Err(SweepError::Input(crate::input::InputError::Json {
                file: file.to_path_buf(),
                line,
                column,
                message: "a sweep spec must be a JSON object with `axes` (and optionally \
                          `base`, `sampling`, `seed`, `per_cell_seeds`, `budget`; \
                          schemas/sweep.schema.json)"
                    .into(),
            }));
        }
        Ok(crate::input::parse_json(text, file)?)
    }

    /// The axes checked against the sampling and the base scenario `base` (the whole
    /// scenario as JSON: families generated from its graph where they name no graph, array
    /// indices of the paths checked against its arrays), and the number of cells.
    ///
    /// # Errors
    /// [`SweepError::Spec`] naming the axis field (`axes[1].range.count`) and the problem.
    pub fn check(&self, base: &serde_json::Value) -> Result<(Vec<CheckedAxis>, usize), SweepError> {
        if self.axes.is_empty() {
            return Err(spec_error("axes".into(), "at least one axis is needed"));
        }
        check_budget(&self.budget)?;
        let axes = self
            .axes
            .iter()
            .enumerate()
            .map(|(i, a)| check_axis(i, a, self.sampling, &base["graph"]))
            .collect::<Result<Vec<_>, _>>()?;
        refuse_loose_indices(&axes, base)?;
        for (i, a) in axes.iter().enumerate() {
            if let Some(j) = axes[..i].iter().position(|b| b.path == a.path) {
                return Err(spec_error(
                    format!("axes[{i}].path"),
                    format!("`{}` is already axis {j}", a.path),
                ));
            }
            // One axis inside another (`mode.integrator.rtol` and `mode.integrator`): the
            // later would overwrite the earlier's values while its column still showed them.
            let overlapping = |b: &CheckedAxis| b.path.within(&a.path) || a.path.within(&b.path);
            if let Some(j) = axes[..i].iter().position(overlapping) {
                return Err(spec_error(
                    format!("axes[{i}].path"),
                    format!(
                        "`{}` and axis {j}'s `{}` overlap: one is part of the other",
                        a.path, axes[j].path
                    ),
                ));
            }
        }
        let cells = self.cell_count(&axes)?;
        Ok((axes, cells))
    }

    /// The spec with every axis path that parses in its JSON-pointer form: specs that differ
    /// only in how their paths are spelt (`gains.kc2`, `/gains/kc2`, `/a~1b`) are the same
    /// sweep, with the same rows.
    #[must_use]
    pub fn normalised(&self) -> Self {
        let mut spec = self.clone();
        for axis in &mut spec.axes {
            if let Ok(path) = FieldPath::parse(&axis.path) {
                axis.path = path.pointer();
            }
        }
        spec
    }

    fn cell_count(&self, axes: &[CheckedAxis]) -> Result<usize, SweepError> {
        let cells = match self.sampling {
            Sampling::Grid => {
                let sizes: Vec<usize> = axes
                    .iter()
                    .map(|a| axis_len(&a.domain).unwrap_or(0))
                    .collect();
                let product = sizes.iter().map(|&n| n as f64).product::<f64>();
                if product > MAX_CELLS as f64 {
                    let factors: Vec<String> = sizes
                        .iter()
                        .enumerate()
                        .map(|(i, n)| format!("{n} (axes[{i}])"))
                        .collect();
                    return Err(spec_error(
                        "sampling".into(),
                        format!(
                            "a grid of {} = {} cells is more than the limit of {} cells",
                            factors.join(" × "),
                            shortest(product),
                            shortest(MAX_CELLS as f64)
                        ),
                    ));
                }
                Some(sizes.iter().product())
            }
            Sampling::Random { cells } | Sampling::LatinHypercube { cells } => {
                if !(1..=MAX_CELLS).contains(&cells) {
                    return Err(spec_error(
                        "sampling.cells".into(),
                        format!(
                            "must be between 1 and {}, got {cells}",
                            shortest(MAX_CELLS as f64)
                        ),
                    ));
                }
                Some(cells)
            }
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
                format!(
                    "the sweep must have between 1 and {} cells",
                    shortest(MAX_CELLS as f64)
                ),
            )),
        }
    }
}

/// An axis path with an array index that RFC 6901 does not allow (`edges.00`, `edges.+0`)
/// is refused, naming the axis that already has the field it would address, if one does:
/// two spellings of one field would pass the check for two axes while the later overwrote
/// the earlier.
fn refuse_loose_indices(axes: &[CheckedAxis], base: &serde_json::Value) -> Result<(), SweepError> {
    for (i, a) in axes.iter().enumerate() {
        let Err(loose) = a.path.check_indices(base) else {
            continue;
        };
        let other = axes
            .iter()
            .position(|b| b.path.within(&loose.addresses) || loose.addresses.within(&b.path));
        let clash = match other {
            Some(j) => format!(
                "; it would address `{}`, the field of axis {j} (`{}`)",
                loose.addresses, axes[j].path
            ),
            None => format!("; write `{}`", loose.addresses),
        };
        return Err(spec_error(
            format!("axes[{i}].path"),
            format!(
                "`{}`: `{}` is not an array index (RFC 6901: decimal digits without a sign or a \
                 leading zero){clash}",
                a.path, loose.key
            ),
        ));
    }
    Ok(())
}

fn check_budget(b: &Budget) -> Result<(), SweepError> {
    if !(1..=MAX_BUDGET_STEPS).contains(&b.steps) {
        return Err(spec_error(
            "budget.steps".into(),
            format!(
                "must be between 1 and {}, got {}",
                shortest(MAX_BUDGET_STEPS as f64),
                b.steps
            ),
        ));
    }
    if !(b.seconds >= MIN_BUDGET_SECONDS && b.seconds <= MAX_BUDGET_SECONDS) {
        return Err(spec_error(
            "budget.seconds".into(),
            format!(
                "must be at least {} (the watchdog's resolution) and at most {} (a day), got {}",
                shortest(MIN_BUDGET_SECONDS),
                shortest(MAX_BUDGET_SECONDS),
                shortest(b.seconds)
            ),
        ));
    }
    Ok(())
}

/// Number of values of a domain: a list's or a family's length, a range's `count` (`None`
/// without one).
#[must_use]
pub fn axis_len(domain: &Domain) -> Option<usize> {
    match domain {
        Domain::Values(v) => Some(v.len()),
        Domain::Family { members, .. } => Some(members.len()),
        Domain::Range(r) => r.count,
    }
}

fn check_axis(
    i: usize,
    axis: &Axis,
    sampling: Sampling,
    base_graph: &serde_json::Value,
) -> Result<CheckedAxis, SweepError> {
    let field = |name: &str| format!("axes[{i}].{name}");
    let path = FieldPath::parse(&axis.path).map_err(|p| spec_error(field("path"), p))?;
    let domain = match (&axis.values, &axis.range, &axis.family) {
        (Some(v), None, None) if v.is_empty() => {
            return Err(spec_error(field("values"), "must not be empty"))
        }
        (Some(v), None, None) => Domain::Values(v.clone()),
        (None, Some(r), None) => {
            check_range(r, sampling).map_err(|(name, p)| spec_error(field(name), p))?;
            Domain::Range(*r)
        }
        (None, None, Some(f)) => {
            if path.to_string() != "graph" {
                return Err(spec_error(
                    field("family"),
                    format!("a graph family varies `graph`, not `{path}`"),
                ));
            }
            let of = f.of.as_ref().unwrap_or(base_graph);
            let members =
                super::family::members(f.kind, of).map_err(|p| spec_error(field("family"), p))?;
            if sampling == Sampling::List {
                return Err(spec_error(field("family"), "a list takes `values` only"));
            }
            Domain::Family {
                of: of.clone(),
                members,
            }
        }
        _ => {
            return Err(spec_error(
                field("values"),
                "an axis has exactly one of `values`, `range` and `family`",
            ))
        }
    };
    Ok(CheckedAxis { path, domain })
}

fn check_range(r: &Range, sampling: Sampling) -> Result<(), (&'static str, String)> {
    if !(r.low.is_finite() && r.high.is_finite() && r.low <= r.high) {
        return Err((
            "range",
            format!(
                "needs finite low ≤ high, got [{}, {}]",
                shortest(r.low),
                shortest(r.high)
            ),
        ));
    }
    if r.scale == Scale::Log && r.low <= 0.0 {
        return Err((
            "range.low",
            format!("a log range needs low > 0, got {}", shortest(r.low)),
        ));
    }
    match (sampling, r.count) {
        (Sampling::Grid, None | Some(0)) => Err((
            "range.count",
            "a grid needs count ≥ 1 on every range".into(),
        )),
        (Sampling::Grid, Some(1)) if r.low != r.high => Err((
            "range.count",
            format!(
                "count 1 is one point, but low {} ≠ high {}: set low = high, or use `values`",
                shortest(r.low),
                shortest(r.high)
            ),
        )),
        (Sampling::List, _) => Err(("range", "a list takes `values` only".into())),
        (Sampling::Random { .. } | Sampling::LatinHypercube { .. }, Some(_)) => Err((
            "range.count",
            "only a grid takes a count (a sample's size is `sampling.cells`)".into(),
        )),
        _ => Ok(()),
    }
}
