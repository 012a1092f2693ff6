//! Cells from a spec, deterministically: cell index → the axes' values → the scenario →
//! [`Prepared`] (through [`Prepared::vary`] of the base, or of the first cell with the same
//! graph, so a graph is parsed and analysed once per sweep).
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
use super::spec::{CheckedAxis, Domain, Range, Sampling, Scale, SweepSpec};
use crate::sim::scenario::{Prepared, Scenario, ScenarioError};

/// A spec with its base scenario prepared: expands any cell on demand.
#[derive(Debug)]
pub struct Expansion {
    spec: SweepSpec,
    axes: Vec<CheckedAxis>,
    cells: usize,
    base_json: Value,
    base: Prepared,
    strata: Vec<Vec<u32>>,
    by_graph: Mutex<HashMap<String, Prepared>>,
}

/// One cell, ready to run.
#[derive(Debug, Clone)]
pub struct Cell {
    /// Its index (0-based).
    pub index: usize,
    /// The value of each axis, in the spec's order.
    pub params: Vec<Value>,
    /// Its scenario, checked.
    pub prepared: Prepared,
}

impl Expansion {
    /// Checks the spec and prepares its base scenario (`file` names the spec in messages).
    ///
    /// # Errors
    /// [`SweepError::Spec`] for a bad axis or sampling, [`SweepError::Base`] for a bad base
    /// scenario.
    pub fn new(spec: SweepSpec, file: &Path) -> Result<Self, SweepError> {
        let (axes, cells) = spec.check()?;
        let base = Scenario::parse(&spec.base.to_string(), file)
            .and_then(|s| s.prepare())
            .map_err(SweepError::Base)?;
        let base_json = serde_json::to_value(base.scenario())
            .map_err(|e| SweepError::Internal(format!("the base scenario: {e}")))?;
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
        })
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
        let mut rng = cell_rng(self.spec.seed, index);
        match self.spec.sampling {
            Sampling::Grid => {
                let mut rest = index;
                let mut params: Vec<Value> = self
                    .axes
                    .iter()
                    .rev()
                    .map(|a| {
                        let n = super::spec::axis_len(&a.domain).unwrap_or(1);
                        let (j, r) = (rest % n, rest / n);
                        rest = r;
                        grid_value(&a.domain, j, n)
                    })
                    .collect();
                params.reverse();
                params
            }
            Sampling::List => self
                .axes
                .iter()
                .map(|a| grid_value(&a.domain, index, self.cells))
                .collect(),
            Sampling::Random { .. } => self
                .axes
                .iter()
                .map(|a| drawn_value(&a.domain, rng.random::<f64>()))
                .collect(),
            Sampling::LatinHypercube { .. } => self
                .axes
                .iter()
                .zip(&self.strata)
                .map(|(a, perm)| {
                    let u = (f64::from(perm[index]) + rng.random::<f64>()) / self.cells as f64;
                    drawn_value(&a.domain, u.min(1.0 - f64::EPSILON / 2.0))
                })
                .collect(),
        }
    }

    /// The parameter columns of a cell: name, value, and the value's index for a values axis.
    #[must_use]
    pub fn param_columns(&self, cell: &Cell) -> Vec<super::row::Param> {
        self.axes
            .iter()
            .zip(&cell.params)
            .map(|(a, v)| {
                let position = match &a.domain {
                    Domain::Values(values) => values.iter().position(|x| x == v),
                    Domain::Range(_) => None,
                };
                (a.path.to_string(), v.clone(), position)
            })
            .collect()
    }

    /// `params` as `path = value` pairs, for messages.
    fn describe(&self, params: &[Value]) -> String {
        self.axes
            .iter()
            .zip(params)
            .map(|(a, v)| format!("{} = {}", a.path, short(v)))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The scenario JSON of cell `index` with its `params`.
    fn cell_json(&self, index: usize, params: &[Value]) -> Result<Value, SweepError> {
        let mut json = self.base_json.clone();
        if self.spec.per_cell_seeds {
            self.seed_cell(index, &mut json);
        }
        for (axis, value) in self.axes.iter().zip(params) {
            axis.path.set(&mut json, value.clone()).map_err(|problem| {
                self.cell_error(index, params, axis.path.to_string(), problem)
            })?;
        }
        Ok(json)
    }

    /// Per-cell seeds, drawn after the axes' draws of the cell's stream.
    fn seed_cell(&self, index: usize, json: &mut Value) {
        let mut rng = cell_rng(self.spec.seed, index);
        for _ in 0..self.axes.len() {
            let _ = rng.random::<f64>();
        }
        let (initial, noise) = (rng.next_u64(), rng.next_u64());
        if json["initial"]["kind"] == "random_x" {
            json["initial"]["seed"] = initial.into();
        }
        if json["mode"]["kind"] == "sampled" {
            json["mode"]["seed"] = noise.into();
        }
    }

    fn cell_error(
        &self,
        index: usize,
        params: &[Value],
        field: String,
        problem: String,
    ) -> SweepError {
        SweepError::Cell {
            index,
            params: self.describe(params),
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
                    || Scenario::parse(&json.to_string(), Path::new("")).is_err()
            })
            .map_or_else(|| "(scenario)".to_string(), |(a, _)| a.path.to_string())
    }

    /// Cell `index` (< [`Self::len`]), checked.
    ///
    /// # Errors
    /// [`SweepError::Cell`] naming the index, its parameters and the field.
    pub fn cell(&self, index: usize) -> Result<Cell, SweepError> {
        let params = self.params(index);
        let json = self.cell_json(index, &params)?;
        let scenario = Scenario::parse(&json.to_string(), Path::new("")).map_err(|e| {
            let problem = match e {
                ScenarioError::Input(crate::input::InputError::Json { message, .. }) => message,
                other => other.to_string(),
            };
            self.cell_error(index, &params, self.culprit(&params), problem)
        })?;
        let prepared = self.prepare(scenario).map_err(|e| match e {
            ScenarioError::Invalid { field, problem } => {
                self.cell_error(index, &params, field, problem)
            }
            other => self.cell_error(index, &params, "(scenario)".into(), other.to_string()),
        })?;
        Ok(Cell {
            index,
            params,
            prepared,
        })
    }

    /// Prepares `scenario` by varying the base, or the first prepared scenario with its graph.
    fn prepare(&self, scenario: Scenario) -> Result<Prepared, ScenarioError> {
        if scenario.graph == self.base.scenario().graph {
            return self.base.vary(|s| *s = scenario);
        }
        let key = scenario.graph.to_string();
        let known = self.lock().get(&key).cloned();
        match known {
            Some(p) => p.vary(|s| *s = scenario),
            None => {
                let prepared = scenario.prepare()?;
                self.lock().entry(key).or_insert_with(|| prepared.clone());
                Ok(prepared)
            }
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, HashMap<String, Prepared>> {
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

/// A cell's random stream.
fn cell_rng(seed: u64, index: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index as u64);
    rng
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

/// Point `j` of `n` of a domain: the j-th value, or the j-th of n equally spaced points of
/// a range (its ends exactly).
fn grid_value(domain: &Domain, j: usize, n: usize) -> Value {
    match domain {
        Domain::Values(v) => v[j].clone(),
        Domain::Range(r) if j == 0 => number(r.low),
        Domain::Range(r) if j + 1 == n => number(r.high),
        Domain::Range(r) => number(on_scale(r, j as f64 / (n.max(2) - 1) as f64)),
    }
}

/// The value at `u` ∈ [0, 1) of a domain: on a range's scale, or the ⌊u·len⌋-th value.
fn drawn_value(domain: &Domain, u: f64) -> Value {
    match domain {
        Domain::Values(v) => v[((u * v.len() as f64) as usize).min(v.len() - 1)].clone(),
        Domain::Range(r) => number(on_scale(r, u)),
    }
}

/// low + t·(high − low) on the range's scale.
fn on_scale(r: &Range, t: f64) -> f64 {
    match r.scale {
        Scale::Linear => r.low + t * (r.high - r.low),
        Scale::Log => (r.low.ln() + t * (r.high.ln() - r.low.ln())).exp(),
    }
}

/// A finite range point as JSON (ranges are checked finite).
fn number(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

/// A value for a message: scalars as they are, objects and arrays shortened.
fn short(v: &Value) -> String {
    let text = v.to_string();
    match text.chars().count() > 40 {
        true => format!("{}…", text.chars().take(40).collect::<String>()),
        false => text,
    }
}
