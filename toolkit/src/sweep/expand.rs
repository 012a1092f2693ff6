//! Cells from a spec, deterministically: cell index → the axes' values → the scenario (read
//! once from its JSON value) → [`Prepared`] (through [`Prepared::with_scenario`] of the base,
//! or of the first cell with the same graph, so a graph is validated and analysed once per
//! sweep).
//!
//! Randomness (random and Latin-hypercube draws, per-cell seeds) comes from ChaCha8 seeded by
//! the spec's `seed`, stream = cell index: a cell's scenario depends on (spec, index) only,
//! never on which thread or worker expands it. A Latin hypercube's strata permutations use
//! the streams `u64::MAX − axis`.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Mutex;

use rand::seq::SliceRandom;
use rand::{Rng, RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde_json::Value;

use super::error::SweepError;
use super::number::json_number;
use super::path::FieldPath;
use super::row::Datum;
use super::spec::{CheckedAxis, Domain, Range, Sampling, Scale, SweepSpec};
use super::table::ColumnType;
use crate::input::InputError;
use crate::sim::scenario::{Prepared, Scenario, ScenarioError, ScenarioGraph};
use elsync_gains::number::shortest;

/// The most values (cells × columns) a sweep's table may hold: ≈ 1 GiB at
/// [`BYTES_PER_VALUE`]. 10⁵ cells of the paper's 4 followers (164 columns with one axis)
/// fit, 10⁷ cells of one follower do not.
pub const MAX_TABLE_VALUES: f64 = 2e7;

/// The memory of one value of the table while the sweep writes it: the row's datum, its
/// CSV text and its `.npz` entry (measured: 5,000 cells × 159 columns grew the peak RSS by
/// 44 MB over 100 cells).
pub const BYTES_PER_VALUE: usize = 55;

/// A spec with its base scenario prepared: expands any cell on demand.
#[derive(Debug)]
pub struct Expansion {
    spec: SweepSpec,
    axes: Vec<CheckedAxis>,
    cells: usize,
    base_json: Value,
    base: Prepared,
    strata: Vec<Vec<u32>>,
    by_graph: Mutex<HashMap<ScenarioGraph, Prepared>>,
    columns: Vec<String>,
    column_types: Vec<ColumnType>,
}

/// One cell, ready to run.
#[derive(Debug, Clone)]
pub struct Cell {
    /// Its index (0-based).
    pub index: usize,
    /// The value of each axis, in the spec's order.
    pub params: Vec<Value>,
    /// Its parameter columns (`param.<path>`, value): a scalar as it is, another value of a
    /// `values` axis as its index there, a family's graph as its label.
    pub columns: Vec<(String, Datum)>,
    /// What running it means.
    pub work: Work,
}

/// What running a cell means.
#[derive(Debug, Clone)]
pub enum Work {
    /// Its scenario, checked.
    Run(Box<Prepared>),
    /// Its graph (of a family) has no spanning tree from the leader: a row with that
    /// verdict (the message), not run. The rest of its scenario was checked with the
    /// family's original graph.
    NoSpanningTree(String),
}

impl Cell {
    /// Its checked scenario, if it runs.
    #[must_use]
    pub fn prepared(&self) -> Option<&Prepared> {
        match &self.work {
            Work::Run(p) => Some(p.as_ref()),
            Work::NoSpanningTree(_) => None,
        }
    }
}

/// An axis's value at one cell: a point of a range, or the index of a value or a graph.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Choice {
    Point(f64),
    Pick(usize),
}

/// Where the spec's `base` is in its file: its text and the line and column it starts at.
#[derive(Debug, Clone, Copy)]
struct Origin<'a> {
    text: &'a str,
    line: usize,
    column: usize,
}

impl Expansion {
    /// Checks the spec and prepares its base scenario (`file` names the spec in messages).
    ///
    /// # Errors
    /// [`SweepError::Spec`] for a bad axis or sampling, [`SweepError::Base`] for a bad base
    /// scenario.
    pub fn new(spec: SweepSpec, file: &Path) -> Result<Self, SweepError> {
        Self::build(spec, file, None)
    }

    /// Parses the spec text of `file` and checks it as [`Expansion::new`]; an error inside
    /// `base` is reported at its line and column in `text`.
    ///
    /// # Errors
    /// As [`SweepSpec::parse`] and [`Expansion::new`].
    pub fn parse(text: &str, file: &Path) -> Result<Self, SweepError> {
        let spec = SweepSpec::parse(text, file)?;
        let origin = super::span::top_level_value(text, "base").map(|r| {
            let (line, column) = super::span::line_column(text, r.start);
            Origin {
                text: &text[r],
                line,
                column,
            }
        });
        Self::build(spec, file, origin)
    }

    /// Reads a spec file and checks it as [`Expansion::parse`].
    ///
    /// # Errors
    /// As [`Expansion::parse`], and [`SweepError::Input`] if the file cannot be read.
    pub fn read(file: &Path) -> Result<Self, SweepError> {
        Self::parse(&crate::input::read_text(file)?, file)
    }

    fn build(spec: SweepSpec, file: &Path, origin: Option<Origin<'_>>) -> Result<Self, SweepError> {
        let base_text = origin.map_or_else(|| spec.base.to_string(), |o| o.text.to_string());
        let base = Scenario::parse(&base_text, file)
            .and_then(|s| s.prepare())
            .map_err(|e| SweepError::Base(shifted(e, origin)))?;
        let base_json = serde_json::to_value(base.scenario())
            .map_err(|e| SweepError::Internal(format!("the base scenario: {e}")))?;
        let (axes, cells) = spec.check(&base_json)?;
        refuse_ranges_on_integers(&axes, &base_json)?;
        let (columns, column_types): (Vec<String>, Vec<ColumnType>) =
            columns(&axes, &base_json).into_iter().unzip();
        check_column_names(&columns)?;
        if matches!(spec.sampling, Sampling::LatinHypercube { .. }) {
            // Its strata (cells × axes) are allocated here: bounded as a whole table.
            check_table_size(cells, columns.len())?;
        }
        let strata = match spec.sampling {
            Sampling::LatinHypercube { .. } => (0..axes.len())
                .map(|a| permutation(spec.seed, a, cells))
                .collect(),
            _ => Vec::new(),
        };
        Ok(Self {
            spec,
            axes,
            cells,
            base_json,
            base,
            strata,
            by_graph: Mutex::new(HashMap::new()),
            columns,
            column_types,
        })
    }

    /// Checks that a table of `cells` of this sweep's rows fits in memory (cells × columns ≤
    /// [`MAX_TABLE_VALUES`]): for a runner that holds them whole, before any cell is checked
    /// or run. `elsync sweep` and `elsync.sweep` hold the whole sweep; a Dask worker holds
    /// only its chunk, so a sweep too large for one machine's table still runs in chunks.
    ///
    /// # Errors
    /// [`SweepError::Spec`] naming both sizes and the limit.
    pub fn check_table(&self, cells: usize) -> Result<(), SweepError> {
        check_table_size(cells, self.columns.len())
    }

    /// The checked axes, in the spec's order.
    #[must_use]
    pub fn axes(&self) -> &[CheckedAxis] {
        &self.axes
    }

    /// The table's columns, a function of the spec alone: `cell`, `status`, `error`,
    /// `param.<path>` per axis, then the summary's columns for every follower id of the
    /// spec's graphs (the base's first, then new ones in axis and value order).
    #[must_use]
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// The type of each of [`Expansion::columns`], a function of the spec alone: the cell
    /// index an integer, an axis's from its values, the summary's from its fields.
    #[must_use]
    pub fn column_types(&self) -> &[ColumnType] {
        &self.column_types
    }

    /// What the sweep will do, before anything is expanded: the cells, how they arise, and
    /// the work per cell of the base scenario within the budget.
    #[must_use]
    pub fn plan(&self) -> String {
        let sizes: Vec<String> = self
            .axes
            .iter()
            .map(|a| super::spec::axis_len(&a.domain).map_or("·".into(), |n| n.to_string()))
            .collect();
        let how = match self.spec.sampling {
            Sampling::Grid => format!("a grid of {}", sizes.join(" × ")),
            Sampling::Random { .. } => "a random sample".into(),
            Sampling::LatinHypercube { .. } => "a Latin hypercube".into(),
            Sampling::List => "a list".into(),
        };
        let budget = self.spec.budget;
        let steps = match super::budget::fixed_steps(self.base.scenario()) {
            Some(n) => format!("{} fixed steps", shortest(n)),
            None => format!("adaptive steps, at most {}", budget.steps),
        };
        format!(
            "sweep: {} cells ({how}); each cell of the base scenario: {steps}, at most {} s \
             (budget); total up to {} steps",
            self.cells,
            shortest(budget.seconds),
            shortest(self.cells as f64 * budget.steps as f64),
        )
    }

    /// The spec.
    #[must_use]
    pub fn spec(&self) -> &SweepSpec {
        &self.spec
    }

    /// Number of cells.
    #[must_use]
    pub fn len(&self) -> usize {
        self.cells
    }

    /// Never: a checked spec has at least one cell.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.cells == 0
    }

    /// The axes' paths in dotted form, in the spec's order.
    #[must_use]
    pub fn axis_names(&self) -> Vec<String> {
        self.axes.iter().map(|a| a.path.to_string()).collect()
    }

    /// The value of every axis at cell `index` (< [`Self::len`]).
    #[must_use]
    pub fn params(&self, index: usize) -> Vec<Value> {
        self.axes
            .iter()
            .zip(self.choices(index))
            .map(|(a, c)| value(&a.domain, c))
            .collect()
    }

    /// Each axis's choice at cell `index`.
    fn choices(&self, index: usize) -> Vec<Choice> {
        let mut rng = cell_rng(self.spec.seed, index);
        match self.spec.sampling {
            Sampling::Grid => {
                let mut rest = index;
                let mut choices: Vec<Choice> = self
                    .axes
                    .iter()
                    .rev()
                    .map(|a| {
                        let n = super::spec::axis_len(&a.domain).unwrap_or(1);
                        let (j, r) = (rest % n, rest / n);
                        rest = r;
                        grid_choice(&a.domain, j, n)
                    })
                    .collect();
                choices.reverse();
                choices
            }
            Sampling::List => vec![Choice::Pick(index); self.axes.len()],
            Sampling::Random { .. } => self
                .axes
                .iter()
                .map(|a| drawn_choice(&a.domain, rng.random::<f64>()))
                .collect(),
            Sampling::LatinHypercube { .. } => self
                .axes
                .iter()
                .zip(&self.strata)
                .map(|(a, perm)| {
                    let u = (f64::from(perm[index]) + rng.random::<f64>()) / self.cells as f64;
                    drawn_choice(&a.domain, u.min(1.0 - f64::EPSILON / 2.0))
                })
                .collect(),
        }
    }

    /// The parameter columns of `choices`.
    fn param_columns(&self, choices: &[Choice]) -> Vec<(String, Datum)> {
        self.axes
            .iter()
            .zip(choices)
            .map(|(a, &c)| (format!("param.{}", a.path), datum(&a.domain, c)))
            .collect()
    }

    /// `choices` as `path = value` pairs, for messages.
    fn describe(&self, choices: &[Choice]) -> String {
        self.axes
            .iter()
            .zip(choices)
            .map(|(a, &c)| format!("{} = {}", a.path, shown(&a.domain, c)))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The scenario JSON of cell `index` with its `params` (an adaptive integrator's
    /// `max_steps` capped at the budget).
    fn cell_json(
        &self,
        index: usize,
        params: &[Value],
        choices: &[Choice],
    ) -> Result<Value, SweepError> {
        let mut json = self.base_json.clone();
        if self.spec.per_cell_seeds {
            self.seed_cell(index, &mut json);
        }
        // `robot` axes first: an override that a `robots.K.…` or `leader.robot.…` axis
        // creates starts from the cell's common robot, whatever the order of the axes.
        let mut order: Vec<usize> = (0..self.axes.len()).collect();
        order.sort_by_key(|&k| self.axes[k].path.first() != Some("robot"));
        for k in order {
            let (axis, value) = (&self.axes[k], &params[k]);
            axis.path.set(&mut json, value.clone()).map_err(|problem| {
                self.cell_error(index, choices, axis.path.to_string(), problem)
            })?;
        }
        super::budget::cap_max_steps(&mut json, self.spec.budget.steps);
        Ok(json)
    }

    /// Per-cell seeds, drawn after the axes' draws of the cell's stream.
    fn seed_cell(&self, index: usize, json: &mut Value) {
        let mut rng = cell_rng(self.spec.seed, index);
        for _ in 0..self.axes.len() {
            let _ = rng.random::<f64>();
        }
        let (initial, noise, network) = (rng.next_u64(), rng.next_u64(), rng.next_u64());
        if json["initial"]["kind"] == "random_x" {
            json["initial"]["seed"] = initial.into();
        }
        if json["mode"]["kind"] == "sampled" {
            json["mode"]["seed"] = noise.into();
        }
        if json["network"].is_object() {
            json["network"]["seed"] = network.into();
        }
    }

    fn cell_error(
        &self,
        index: usize,
        choices: &[Choice],
        field: String,
        problem: String,
    ) -> SweepError {
        SweepError::Cell {
            index,
            params: self.describe(choices),
            field,
            problem,
        }
    }

    /// The first axis whose value alone makes the base scenario unparsable, for a message
    /// about a cell whose scenario does not parse.
    fn culprit(&self, params: &[Value]) -> String {
        self.axes
            .iter()
            .zip(params)
            .find(|(axis, value)| {
                let mut json = self.base_json.clone();
                axis.path.set(&mut json, (*value).clone()).is_err()
                    || Scenario::from_value(json, Path::new("")).is_err()
            })
            .map_or_else(|| "(scenario)".to_string(), |(a, _)| a.path.to_string())
    }

    /// Cell `index` (< [`Self::len`]), checked.
    ///
    /// # Errors
    /// [`SweepError::Cell`] naming the index, its parameters and the field.
    pub fn cell(&self, index: usize) -> Result<Cell, SweepError> {
        let choices = self.choices(index);
        let params = self.params(index);
        // A family graph without a spanning tree: the rest is checked with the original.
        let lost = self
            .axes
            .iter()
            .zip(&choices)
            .find_map(|(a, c)| match (&a.domain, c) {
                (Domain::Family { members, .. }, Choice::Pick(j)) => {
                    members[*j].no_spanning_tree.clone()
                }
                _ => None,
            });
        let checked: Vec<Value> = self
            .axes
            .iter()
            .zip(&params)
            .map(|(a, v)| match (&a.domain, &lost) {
                (Domain::Family { of, .. }, Some(_)) => of.clone(),
                _ => v.clone(),
            })
            .collect();
        let json = self.cell_json(index, &checked, &choices)?;
        let scenario = Scenario::from_value(json, Path::new("")).map_err(|e| match e {
            ScenarioError::Invalid { field, problem } => {
                self.cell_error(index, &choices, field, problem)
            }
            ScenarioError::Shape { message } => {
                self.cell_error(index, &choices, self.culprit(&checked), message)
            }
            other => self.cell_error(index, &choices, self.culprit(&checked), other.to_string()),
        })?;
        let prepared = self.prepare(scenario).map_err(|e| match e {
            ScenarioError::Invalid { field, problem } => {
                self.cell_error(index, &choices, field, problem)
            }
            other => self.cell_error(index, &choices, "(scenario)".into(), other.to_string()),
        })?;
        Ok(Cell {
            index,
            params,
            columns: self.param_columns(&choices),
            work: match lost {
                Some(why) => Work::NoSpanningTree(why),
                None => Work::Run(Box::new(prepared)),
            },
        })
    }

    /// The budget of every cell.
    #[must_use]
    pub fn budget(&self) -> super::spec::Budget {
        self.spec.budget
    }

    /// Prepares `scenario` by varying the base, or the first prepared scenario with its graph.
    fn prepare(&self, scenario: Scenario) -> Result<Prepared, ScenarioError> {
        if scenario.graph == self.base.scenario().graph {
            return self.base.with_scenario(scenario);
        }
        let key = scenario.graph.clone();
        let known = self.lock().get(&key).cloned();
        match known {
            Some(p) => p.with_scenario(scenario),
            None => {
                let prepared = scenario.prepare()?;
                self.lock().entry(key).or_insert_with(|| prepared.clone());
                Ok(prepared)
            }
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, HashMap<ScenarioGraph, Prepared>> {
        // A panic while holding the lock cannot leave the map half-written (one insert).
        self.by_graph
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// Checks every cell (in parallel), before anything runs.
    ///
    /// # Errors
    /// The [`SweepError::Cell`] of the lowest bad index.
    pub fn check_all(&self) -> Result<(), SweepError> {
        match (0..self.cells)
            .into_par_iter()
            .find_map_first(|k| self.cell(k).err())
        {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

/// A table held in memory (and written as CSV and `.npz` from it): its cells × columns must
/// not exceed [`MAX_TABLE_VALUES`].
fn check_table_size(cells: usize, columns: usize) -> Result<(), SweepError> {
    let values = cells as f64 * columns as f64;
    if values <= MAX_TABLE_VALUES {
        return Ok(());
    }
    Err(SweepError::Spec {
        field: "axes".into(),
        problem: format!(
            "the table of {cells} cells × {columns} columns = {} values is more than the \
             limit of {} values (≈ {} bytes in memory each); split the sweep",
            shortest(values),
            shortest(MAX_TABLE_VALUES),
            BYTES_PER_VALUE
        ),
    })
}

/// A cell's random stream.
fn cell_rng(seed: u64, index: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index as u64);
    rng
}

/// A range's points are real numbers, so a range axis over a field that takes only integers
/// (the base parses with 1 there but not with 1.0, e.g. `initial.seed`) is refused up front
/// with what to use instead (before: every cell failed with serde's "expected u64").
fn refuse_ranges_on_integers(axes: &[CheckedAxis], base: &Value) -> Result<(), SweepError> {
    let parses = |path: &FieldPath, value: Value| {
        let mut json = base.clone();
        path.set(&mut json, value).is_ok() && Scenario::from_value(json, Path::new("")).is_ok()
    };
    let on_integers = |a: &CheckedAxis| {
        matches!(a.domain, Domain::Range(_))
            && parses(&a.path, 1.into())
            && !parses(&a.path, number(1.0))
    };
    match axes.iter().position(on_integers) {
        Some(i) => Err(SweepError::Spec {
            field: format!("axes[{i}].range"),
            problem: format!(
                "`{}` takes integers and a range's points are real numbers: list the \
                 integers in `values`",
                axes[i].path
            ),
        }),
        None => Ok(()),
    }
}

/// A Latin hypercube's strata for `axis`: a permutation of 0..cells.
fn permutation(seed: u64, axis: usize, cells: usize) -> Vec<u32> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(u64::MAX - axis as u64);
    // MAX_CELLS < 2³² so every index fits.
    let mut perm: Vec<u32> = (0..cells as u32).collect();
    perm.shuffle(&mut rng);
    perm
}

/// Point `j` of `n` of a domain: the j-th value or graph, or the j-th of n equally spaced
/// points of a range (its ends exactly).
fn grid_choice(domain: &Domain, j: usize, n: usize) -> Choice {
    match domain {
        Domain::Values(_) | Domain::Family { .. } => Choice::Pick(j),
        Domain::Range(r) if j == 0 => Choice::Point(r.low),
        Domain::Range(r) if j + 1 == n => Choice::Point(r.high),
        Domain::Range(r) => Choice::Point(on_scale(r, j as f64 / (n.max(2) - 1) as f64)),
    }
}

/// The choice at `u` ∈ [0, 1) of a domain: on a range's scale, or the ⌊u·len⌋-th value.
fn drawn_choice(domain: &Domain, u: f64) -> Choice {
    match domain {
        Domain::Range(r) => Choice::Point(on_scale(r, u)),
        other => {
            let n = super::spec::axis_len(other).unwrap_or(1);
            Choice::Pick(((u * n as f64) as usize).min(n - 1))
        }
    }
}

/// The value a choice sets.
fn value(domain: &Domain, c: Choice) -> Value {
    match (domain, c) {
        (Domain::Values(v), Choice::Pick(j)) => v[j].clone(),
        (Domain::Family { members, .. }, Choice::Pick(j)) => members[j].graph.clone(),
        (_, Choice::Point(x)) => number(x),
        (Domain::Range(r), Choice::Pick(_)) => number(r.low),
    }
}

/// The table's value of a choice.
fn datum(domain: &Domain, c: Choice) -> Datum {
    match (domain, c) {
        (Domain::Values(v), Choice::Pick(j)) => {
            Datum::from_scalar(&v[j]).unwrap_or(Datum::Int(j as i64))
        }
        (Domain::Family { members, .. }, Choice::Pick(j)) => Datum::Text(members[j].label.clone()),
        (_, Choice::Point(x)) => Datum::Float(x),
        (Domain::Range(r), Choice::Pick(_)) => Datum::Float(r.low),
    }
}

/// A choice for a message: numbers in the one format, a family's graph by its label,
/// objects and arrays shortened.
fn shown(domain: &Domain, c: Choice) -> String {
    match (domain, c) {
        (Domain::Family { members, .. }, Choice::Pick(j)) => members[j].label.clone(),
        (_, Choice::Point(x)) => shortest(x),
        _ => match value(domain, c) {
            Value::Number(n) => json_number(&n),
            v => short(&v),
        },
    }
}

/// The columns of a sweep over `axes` from `base` (see [`Expansion::columns`]) and their
/// types ([`Expansion::column_types`]).
fn columns(axes: &[CheckedAxis], base: &Value) -> Vec<(String, ColumnType)> {
    let mut ids: Vec<String> = Vec::new();
    let mut add = |graph: &Value| {
        for id in follower_ids(graph).unwrap_or_default() {
            if !ids.contains(&id) {
                ids.push(id);
            }
        }
    };
    add(&base["graph"]);
    for axis in axes.iter().filter(|a| a.path.first() == Some("graph")) {
        let values: Vec<&Value> = match &axis.domain {
            Domain::Values(v) => v.iter().collect(),
            Domain::Family { members, .. } => members.iter().map(|m| &m.graph).collect(),
            Domain::Range(_) => Vec::new(),
        };
        for v in values {
            let mut json = base.clone();
            if axis.path.set(&mut json, v.clone()).is_ok() {
                add(&json["graph"]);
            }
        }
    }
    let leading = [ColumnType::Int, ColumnType::Text, ColumnType::Text];
    super::row::LEADING
        .iter()
        .map(|c| c.to_string())
        .zip(leading)
        .chain(
            axes.iter()
                .map(|a| (format!("param.{}", a.path), param_type(&a.domain))),
        )
        .chain(super::row::summary_columns(&ids))
        .collect()
}

/// The type of an axis's column: that of every value it can take.
fn param_type(domain: &Domain) -> ColumnType {
    let data: Vec<Datum> = match domain {
        Domain::Range(_) => return ColumnType::Float,
        Domain::Values(v) => (0..v.len())
            .map(|j| datum(domain, Choice::Pick(j)))
            .collect(),
        Domain::Family { .. } => return ColumnType::Text,
    };
    ColumnType::of(&data)
}

/// Every column name can name a column: unique (two follower ids could make the same name)
/// and without a NUL (a ZIP reader ends an `.npz` member's name there, so that 31 columns of
/// one follower collapsed into one).
fn check_column_names(columns: &[String]) -> Result<(), SweepError> {
    let refuse = |problem: String| SweepError::Spec {
        field: "graph".into(),
        problem,
    };
    if let Some(c) = columns.iter().find(|c| c.contains('\0')) {
        return Err(refuse(format!(
            "the column {c:?} has a NUL character (from a follower id): a column name cannot \
             hold one; rename the follower"
        )));
    }
    let mut seen = std::collections::HashSet::new();
    match columns.iter().find(|c| !seen.insert(c.as_str())) {
        Some(c) => Err(refuse(format!(
            "two columns are named {c:?} (follower ids that differ only where the dotted \
             column names join them); rename a follower"
        ))),
        None => Ok(()),
    }
}

/// The follower ids of a graph in either format, `None` if it is not one.
fn follower_ids(graph: &Value) -> Option<Vec<String>> {
    let graph = ScenarioGraph::from_value(graph).ok()?;
    Some(graph.follower_ids().map(str::to_string).collect())
}

/// A scenario error at a position inside the spec's `base`, moved to its position in the
/// spec file.
fn shifted(e: ScenarioError, origin: Option<Origin<'_>>) -> ScenarioError {
    match (e, origin) {
        (
            ScenarioError::Input(InputError::Json {
                file,
                line,
                column,
                message,
            }),
            Some(o),
        ) => ScenarioError::Input(InputError::Json {
            file,
            line: o.line + line - 1,
            column: match line {
                1 => o.column + column - 1,
                _ => column,
            },
            message,
        }),
        (e, _) => e,
    }
}

/// low + t·(high − low) on the range's scale; (1 − t)·low + t·high where high − low
/// overflows (a range across most of the doubles), so every point is finite and in the range.
fn on_scale(r: &Range, t: f64) -> f64 {
    match r.scale {
        Scale::Linear if (r.high - r.low).is_infinite() => (1.0 - t) * r.low + t * r.high,
        Scale::Linear => r.low + t * (r.high - r.low),
        Scale::Log => (r.low.ln() + t * (r.high.ln() - r.low.ln())).exp(),
    }
}

/// A finite range point as JSON (ranges are checked finite).
fn number(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

/// A value for a message: objects and arrays shortened.
fn short(v: &Value) -> String {
    let text = v.to_string();
    match text.chars().count() > 40 {
        true => format!("{}…", text.chars().take(40).collect::<String>()),
        false => text,
    }
}
