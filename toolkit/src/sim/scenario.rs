//! The scenario file: everything a simulation needs, as JSON (schema:
//! `schemas/scenario.schema.json`, example: `examples/paper_scenario.json`).
//! Every field has a default, and the defaults are the paper's Section V example, so `{}` is
//! that example.
//!
//! Choices the paper leaves open, documented here:
//! - gains: [`elsync_gains::Gains::default`], the paper's k_o1 = 3, k_o2 = 5, k_c1 = 5,
//!   k_c2 = 6, k_c3 = 3, and for κ (the paper gives none) the gains crate's κ* ≈ 1.287 that
//!   minimises the theorem's k_{c,2} bound (it is the same for every graph and every P).
//! - switching: tanh(s/ε) with ε = 0.01 (k_{c,3}/ε = 300, the stiff case of the issue).
//! - initial state, paper style ([`Initial::RandomX`]): x_i(0) = scale·U[−1, 1]² (MATLAB's
//!   `rands`) drawn per follower in graph order from a ChaCha8 generator seeded by `seed`;
//!   q̇_i(0) = 0, so z_i(0) = 0; q_i(0) solves x(q) = x_i(0) for the errata's maps at rest with
//!   the path convention of [`crate::sim::x_map::path_from_rest`] (Newton on x₂ for q₂, then x₁ is
//!   linear in q₁); ẑ_i(0) = 0 as the paper says, and x̂_i(0) = 0, the zero initial state of
//!   an observer (the paper does not say; with x̂_i(0) = x_i(0) and q̇_i(0) = 0 the observer
//!   would start exact and stay exact, and its Fig. 4 shows non-trivial observation errors).
//!
//! Prepare once, run many: [`Scenario::prepare`] checks every field and parses the graph and
//! its analysis once ([`Prepared`]); [`Prepared::vary`] changes other fields (a sweep's gains,
//! seed, horizon or integrator) and re-checks them while reusing the graph's.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use std::sync::Arc;

use elsync_gains::Gains;

use crate::error::short_number as short;
use crate::integrate::switched::Switched;
use crate::integrate::Tolerances;
use crate::model::{ModelParams, RobotParams};
use crate::sim::controller::Switching;
use crate::sim::correction::{Correction, Design, GammaSpec};
use crate::sim::exosystem::{self, Exosystem};
use crate::sim::leader::LeaderTrajectory;
use crate::sim::limits::{
    INITIAL_LIMIT, IN_DEGREE_LIMIT, MAGNITUDE_LIMIT, MAX_CSV_ROWS, MAX_DENSE_JACOBIAN_ENTRIES,
    MAX_SERIES_VALUES, MAX_STATE_STEPS, MAX_STEPS, MIN_HORIZON, MIN_RTOL, MIN_STEP,
    SERIES_VALUES_PER_FOLLOWER, SWITCHING_STIFFNESS_LIMIT,
};
use crate::sim::link::spec::NetworkSpec;
use crate::sim::model_error::ModelError;
use crate::sim::network::Network;
use crate::sim::theorem::ProofP;

/// A complete simulation scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// Physical parameters of every arm unless overridden in `robots`.
    pub robot: RobotParams,
    /// Per-follower overrides, keyed by follower id (robots may differ).
    pub robots: BTreeMap<String, RobotParams>,
    /// What a follower's controller takes its arm to be, keyed by follower id (default: its
    /// true arm, from `robots` or `robot`): a model error when they differ. Not written when
    /// empty.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub controller_robots: BTreeMap<String, RobotParams>,
    /// A relative error per physical parameter of the controllers' models, as a default and
    /// per follower, on top of `controller_robots` ([`crate::sim::model_error`]). Not
    /// written when empty.
    #[serde(skip_serializing_if = "ModelError::is_empty")]
    pub model_error: ModelError,
    /// The communication graph, in the format of `elsync gains`.
    pub graph: serde_json::Value,
    /// The leader.
    pub leader: LeaderSpec,
    /// Observer and controller gains (κ defaults to the gains crate's κ*).
    pub gains: Gains,
    /// Switching function of (eq_r2_in).
    pub switching: Switching,
    /// The paper's law (default), the repaired design or the heterogeneous design (not written
    /// when it is the paper's, so the paper's scenarios serialise as before).
    #[serde(skip_serializing_if = "Design::is_paper")]
    pub design: Design,
    /// Initial conditions.
    pub initial: Initial,
    /// Simulated time span (s).
    pub horizon: f64,
    /// Continuous or sampled-data execution.
    pub mode: Mode,
    /// Delays, losses, quantisation and switching of the messages (sampled mode only;
    /// `sim::link`); without it every message arrives at once. Not written when
    /// absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub network: Option<NetworkSpec>,
    /// Output options.
    pub output: OutputSpec,
}

/// The leader's arm and trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LeaderSpec {
    /// Its physical parameters (default: the scenario's `robot`).
    pub robot: Option<RobotParams>,
    /// q₀(t).
    pub trajectory: LeaderTrajectory,
}

impl Default for LeaderSpec {
    fn default() -> Self {
        Self {
            robot: None,
            trajectory: LeaderTrajectory::paper(),
        }
    }
}

/// Initial conditions of the followers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Initial {
    /// The paper's x_i(0) = scale·rands(2,1), ẑ_i(0) = 0 (see the module docs).
    RandomX {
        /// Half-width of the uniform distribution (the paper's 3).
        scale: f64,
        /// RNG seed.
        seed: u64,
    },
    /// Explicit states per follower id; every follower must be listed.
    Explicit {
        /// Follower id → its initial state.
        agents: BTreeMap<String, AgentInitial>,
    },
}

/// One follower's explicit initial state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AgentInitial {
    /// q_i(0) (rad).
    pub q: [f64; 2],
    /// q̇_i(0) (rad/s), default 0.
    #[serde(default)]
    pub qd: [f64; 2],
    /// x̂_i(0), default x_i(0).
    #[serde(default)]
    pub xhat: Option<[f64; 2]>,
    /// ẑ_i(0), default 0.
    #[serde(default)]
    pub zhat: [f64; 2],
}

/// How the closed loop is executed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Mode {
    /// Controller states integrated together with the plant.
    Continuous {
        /// The integrator; an object without `kind` is `auto`.
        #[serde(deserialize_with = "integrator_auto_by_default")]
        integrator: Integrator,
    },
    /// The controller runs every `h` seconds on sampled positions; τ is held (zero-order
    /// hold) and the plant is integrated by RK4 with step `dt` in between.
    Sampled {
        /// Sampling period (s).
        h: f64,
        /// Plant RK4 step (s); h must be an integer multiple of it.
        dt: f64,
        /// Standard deviation of the Gaussian position noise (rad), 0 for none.
        #[serde(default)]
        noise_std: f64,
        /// Quantisation step of the positions (rad), 0 for none.
        #[serde(default)]
        quantum: f64,
        /// Noise seed.
        #[serde(default)]
        seed: u64,
    },
}

/// Reads an integrator whose `kind` defaults to `"auto"`: `{"rtol": 1e-6, "atol": 1e-8}` is
/// `Integrator::Auto` at those tolerances, the adaptive run a user who names no method gets.
/// An object with a key only another kind has (`dt` of `rk4`, `switch_at` of `dop853_bdf`)
/// gets no default and is refused for its missing `kind`. Errors inside the object keep the
/// position serde gives them for any `kind`: the end of the internally tagged `mode` object
/// that holds it.
fn integrator_auto_by_default<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> Result<Integrator, D::Error> {
    let mut given = serde_json::Value::deserialize(d)?;
    if let serde_json::Value::Object(map) = &mut given {
        if !["dt", "switch_at"].iter().any(|k| map.contains_key(*k)) {
            map.entry("kind").or_insert_with(|| "auto".into());
        }
    }
    Integrator::deserialize(given).map_err(serde::de::Error::custom)
}

/// The integrator of the continuous mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Integrator {
    /// Classical RK4 with a fixed step `dt` (s).
    Rk4 {
        /// Step (s).
        dt: f64,
    },
    /// Dormand–Prince 5(4) with error control.
    Dopri5(Tolerances),
    /// diffsol's variable-order BDF (stiff, implicit) with error control.
    Bdf(Tolerances),
    /// diffsol's ESDIRK3(4) (stiff, implicit) with error control.
    Esdirk34(Tolerances),
    /// diffsol's variable-order BDF on the loop's sparse Jacobian (pattern from the graph,
    /// sparse LU): [`crate::integrate::sparse_bdf`].
    BdfSparse(Tolerances),
    /// DoPri5/DOP853 while the loop is not stiff, the BDF once a stiffness estimate (at t = 0
    /// and during the explicit phase) says it is: [`crate::integrate::auto`].
    Auto(Tolerances),
    /// DOP853 (explicit, order 8) up to `switch_at`, diffsol's BDF after it, both with error
    /// control at the same tolerances.
    Dop853Bdf(Switched),
}

/// Output options.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// Time between CSV rows (s).
    pub csv_interval: f64,
    /// An error counts as converged when it stays below this over the last tenth of the
    /// horizon.
    pub converged_threshold: f64,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            csv_interval: 0.01,
            converged_threshold: 1e-3,
        }
    }
}

impl Default for Scenario {
    fn default() -> Self {
        Self {
            robot: RobotParams::paper(),
            robots: BTreeMap::new(),
            controller_robots: BTreeMap::new(),
            model_error: ModelError::default(),
            graph: paper_graph(),
            leader: LeaderSpec::default(),
            gains: Gains::default(),
            switching: Switching::Tanh { epsilon: 0.01 },
            design: Design::Paper,
            initial: Initial::RandomX {
                scale: 3.0,
                seed: 1,
            },
            horizon: 20.0,
            mode: Mode::Continuous {
                integrator: Integrator::Rk4 { dt: 1e-4 },
            },
            network: None,
            output: OutputSpec::default(),
        }
    }
}

/// The paper's Fig. 1 graph: leader 0; edges 0→1, 1→2, 3→1, 2→4, 4→3 (the gains crate's).
///
/// # Panics
/// Never: the gains crate's `Topology` serialises to JSON.
#[must_use]
pub fn paper_graph() -> serde_json::Value {
    serde_json::to_value(elsync_gains::Topology::paper()).expect("a Topology serialises")
}

/// A scenario that cannot be used: always the input's fault ([`crate::error::ErrorKind::Input`]).
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read or is not valid JSON of the scenario's shape.
    #[error(transparent)]
    Input(#[from] crate::input::InputError),
    /// A field has a value outside its domain.
    #[error("scenario field `{field}`: {problem}")]
    Invalid {
        /// Dotted path of the field, e.g. `gains.kappa`.
        field: String,
        /// What is wrong with it.
        problem: String,
    },
}

/// The checked, derived parts of a scenario that the simulator needs, computed once.
#[derive(Debug, Clone)]
pub struct Checked {
    /// Follower ids in graph order.
    pub ids: Vec<String>,
    /// The validated graph.
    pub graph: elsync_gains::Graph,
    /// The graph as the simulator uses it.
    pub network: Network,
    /// Each follower's model (its true arm), in graph order.
    pub models: Vec<ModelParams>,
    /// Each follower's controller's model of its arm, in graph order (`models` unless
    /// `controller_robots` says otherwise).
    pub controller_models: Vec<ModelParams>,
    /// The leader's model.
    pub leader_model: ModelParams,
    /// The P of the theorem's check for this graph (see [`ProofP::choose`]).
    pub proof_p: Option<ProofP>,
}

/// A checked scenario with its parsed graph, models and graph analysis: prepare once, run
/// many.
#[derive(Debug, Clone)]
pub struct Prepared {
    scenario: Scenario,
    checked: Arc<Checked>,
    correction: Option<Correction>,
    tracking: Option<TrackingDesign>,
}

/// The heterogeneous design's leader observer, resolved: the leader's exosystem (hd-01) and
/// μ of (hd-02).
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingDesign {
    /// The exosystem of the leader's trajectory.
    pub exosystem: Exosystem,
    /// μ > 0.
    pub mu: f64,
    /// k_{o,3} of the extended-state observer (hd-09), `None` for none.
    pub ko3: Option<f64>,
}

impl Prepared {
    /// The scenario.
    #[must_use]
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// What was derived from it.
    #[must_use]
    pub fn checked(&self) -> &Checked {
        &self.checked
    }

    /// The repaired design's correction with γ resolved, `None` for the paper's design.
    #[must_use]
    pub fn correction(&self) -> Option<Correction> {
        self.correction
    }

    /// The heterogeneous design's leader observer, `None` in the other designs and when it
    /// reduces to the repaired design (every controller's model equals the leader's and no
    /// integral term: the feed-forward is then identically zero, hd-06).
    #[must_use]
    pub fn tracking(&self) -> Option<&TrackingDesign> {
        self.tracking.as_ref()
    }

    /// The scenario changed by `change`, checked again. The parsed graph, the models and the
    /// graph analysis are reused when `change` leaves `graph`, `robot`, `robots` and
    /// `leader.robot` as they were (else everything is prepared again).
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the first invalid field.
    pub fn vary(&self, change: impl FnOnce(&mut Scenario)) -> Result<Prepared, ScenarioError> {
        let mut scenario = self.scenario.clone();
        change(&mut scenario);
        let old = &self.scenario;
        let same_parts = scenario.graph == old.graph
            && scenario.robot == old.robot
            && scenario.robots == old.robots
            && scenario.controller_robots == old.controller_robots
            && scenario.model_error == old.model_error
            && scenario.leader.robot == old.leader.robot;
        if !same_parts {
            return scenario.prepare();
        }
        scenario.check_fields(&self.checked.ids)?;
        scenario.check_network(&self.checked.graph)?;
        let (correction, tracking) = scenario.resolve_design(&self.checked)?;
        scenario.bound_adaptive_steps(self.checked.ids.len());
        Ok(Prepared {
            scenario,
            checked: Arc::clone(&self.checked),
            correction,
            tracking,
        })
    }
}

fn invalid(field: impl Into<String>, problem: impl Into<String>) -> ScenarioError {
    ScenarioError::Invalid {
        field: field.into(),
        problem: problem.into(),
    }
}

/// A number the scenario's fields determine (γ of `"auto"`, a follower's in-degree) under
/// the rule of the given ones: finite and at most `limit` in magnitude ([`MAGNITUDE_LIMIT`]
/// for what the controllers use as a gain); the error names the field it comes from and
/// `what` it is.
fn derived(field: &str, what: &str, v: f64, limit: f64) -> Result<f64, ScenarioError> {
    match v.is_finite() && v.abs() <= limit {
        true => Ok(v),
        false => Err(invalid(
            field,
            format!("{what} = {}, more than the limit {limit:e}", short(v)),
        )),
    }
}

/// `v` must be finite and > 0.
/// Every follower's weighted in-degree d_i + b_i (the diagonal of L + B), in graph order.
fn in_degrees(graph: &elsync_gains::Graph) -> Vec<f64> {
    let mut degree = graph.pinning.clone();
    for link in &graph.links {
        degree[link.to] += link.weight;
    }
    degree
}

fn positive(field: &str, v: f64) -> Result<(), ScenarioError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("must be finite and > 0, got {}", short(v)),
        ))
    }
}

/// An adaptive integrator's rtol and atol must be finite and > 0, and rtol at least
/// [`MIN_RTOL`] and below 1.
fn check_tolerances(tol: &Tolerances) -> Result<(), ScenarioError> {
    positive("mode.integrator.rtol", tol.rtol)?;
    if tol.rtol >= 1.0 {
        // At rtol ≥ 1 a step may be as wrong as the state; measured: at 50 the explicit
        // methods stop with a step underflow, at 1e3 a 0.2 s run did not end in 60 s.
        return Err(invalid(
            "mode.integrator.rtol",
            format!(
                "{} must be below 1 (a relative error of 100 %)",
                short(tol.rtol)
            ),
        ));
    }
    if tol.rtol < MIN_RTOL {
        return Err(invalid(
            "mode.integrator.rtol",
            format!(
                "{} is below {} (10 × the f64 epsilon): no step can meet it",
                short(tol.rtol),
                short(MIN_RTOL)
            ),
        ));
    }
    positive("mode.integrator.atol", tol.atol)?;
    match tol.max_steps {
        0 => Err(invalid("mode.integrator.max_steps", "must be ≥ 1, got 0")),
        _ => Ok(()),
    }
}

/// `v` must be finite and ≥ 0.
fn non_negative(field: &str, v: f64) -> Result<(), ScenarioError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("must be finite and ≥ 0, got {}", short(v)),
        ))
    }
}

/// Every entry of `v` must be finite.
fn finite(field: &str, v: &[f64]) -> Result<(), ScenarioError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(invalid(field, format!("must be finite, got {}", shorts(v))))
    }
}

/// `v` for a message, each entry shortened.
fn shorts(v: &[f64]) -> String {
    let entries: Vec<String> = v.iter().map(|x| short(*x)).collect();
    format!("[{}]", entries.join(", "))
}

/// `given` (the file's JSON) against `kept` (the parsed scenario written back): where
/// `kept` has an object, `given` must have one, and every key of it must be kept.
fn same_shape(
    given: &serde_json::Value,
    kept: &serde_json::Value,
    path: &str,
) -> Result<(), ScenarioError> {
    use serde_json::Value;
    let name = |key: &str| match path {
        "" => key.to_string(),
        _ => format!("{path}.{key}"),
    };
    match (given, kept) {
        (Value::Object(g), Value::Object(k)) => {
            for (key, value) in g {
                match k.get(key) {
                    Some(kept_value) => same_shape(value, kept_value, &name(key))?,
                    None => return Err(invalid(name(key), "unknown field for this kind")),
                }
            }
            Ok(())
        }
        (_, Value::Object(_)) => Err(invalid(
            if path.is_empty() { "(scenario)" } else { path },
            format!("expected an object, got {given}"),
        )),
        _ => Ok(()),
    }
}

/// The steps or rows `span / step` would need must stay within `limit`.
fn within(field: &str, what: &str, span: f64, step: f64, limit: f64) -> Result<(), ScenarioError> {
    let count = (span / step).ceil();
    if count <= limit {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!(
                "{} s / {} s needs {count:e} {what}, more than the limit {limit:e}",
                short(span),
                short(step)
            ),
        ))
    }
}

/// Every entry of `v` must be at most [`INITIAL_LIMIT`] in magnitude.
fn bounded(field: &str, v: &[f64]) -> Result<(), ScenarioError> {
    finite(field, v)?;
    match v.iter().any(|x| x.abs() > INITIAL_LIMIT) {
        true => Err(invalid(
            field,
            format!(
                "entries must be at most {INITIAL_LIMIT:e} in magnitude, got {}",
                shorts(v)
            ),
        )),
        false => Ok(()),
    }
}

/// Every number in `value` (the scenario written as JSON) must be at most
/// [`MAGNITUDE_LIMIT`] in magnitude, except under the keys of [`UNLIMITED`]; the error
/// names the field path.
fn check_magnitudes(value: &serde_json::Value, path: &str) -> Result<(), ScenarioError> {
    use serde_json::Value;
    let child = |key: &str| match path {
        "" => key.to_string(),
        _ => format!("{path}.{key}"),
    };
    match value {
        Value::Number(n) => match n.as_f64() {
            Some(v) if v.abs() > MAGNITUDE_LIMIT => Err(invalid(
                path,
                format!(
                    "must be at most {MAGNITUDE_LIMIT:e} in magnitude, got {}",
                    short(v)
                ),
            )),
            _ => Ok(()),
        },
        Value::Array(items) => items
            .iter()
            .enumerate()
            .try_for_each(|(k, v)| check_magnitudes(v, &format!("{path}[{k}]"))),
        Value::Object(map) => map
            .iter()
            .filter(|(key, _)| !(path.is_empty() && UNLIMITED.contains(&key.as_str())))
            .filter(|(key, _)| !matches!(key.as_str(), "seed" | "max_steps"))
            .try_for_each(|(key, v)| check_magnitudes(v, &child(key))),
        _ => Ok(()),
    }
}

/// Top-level keys whose numbers have their own limits: the graph's ids and weights
/// (checked by the gains crate) and the horizon (checked by the step and row limits).
const UNLIMITED: [&str; 2] = ["graph", "horizon"];

/// The most steps an adaptive integrator may take for this many followers: the work limit
/// [`MAX_STATE_STEPS`] over followers × state entries.
fn adaptive_step_limit(followers: usize) -> usize {
    let per_step = (followers.max(1) * crate::sim::layout::STRIDE) as f64;
    (MAX_STATE_STEPS / per_step).floor() as usize
}

/// Upper bounds of |q₀|, |q̇₀| and |q̈₀| of one leader joint over [0, `horizon`], from the
/// absolute values of its coefficients.
fn joint_peak(joint: &crate::sim::leader::JointTrajectory, horizon: f64) -> [f64; 3] {
    let mut peak = [0.0; 3];
    for (k, c) in joint.polynomial.iter().enumerate() {
        let (kf, c) = (k as f64, c.abs());
        peak[0] += c * horizon.powi(k as i32);
        if k >= 1 {
            peak[1] += kf * c * horizon.powi(k as i32 - 1);
        }
        if k >= 2 {
            peak[2] += kf * (kf - 1.0) * c * horizon.powi(k as i32 - 2);
        }
    }
    for s in &joint.sinusoids {
        let (a, w) = (s.amplitude.abs(), s.omega.abs());
        peak[0] += a;
        peak[1] += a * w;
        peak[2] += a * w * w;
    }
    peak
}

impl Scenario {
    /// Reads a scenario file.
    ///
    /// # Errors
    /// [`ScenarioError::Input`] with file, line and column.
    pub fn read(file: &std::path::Path) -> Result<Self, ScenarioError> {
        Self::parse(&crate::input::read_text(file)?, file)
    }

    /// Parses the scenario text of `file`, strictly: besides serde's checks (unknown keys,
    /// types, nulls where a number is due), an array where an object is due and a key that
    /// the scenario does not keep (such as an `epsilon` of `{"kind": "sign"}`) are refused.
    /// A robot given as `{"urdf": PATH}` is read from that file (relative to `file`'s folder;
    /// [`crate::sim::robot_source`]).
    ///
    /// # Errors
    /// [`ScenarioError::Input`] with line and column, or [`ScenarioError::Invalid`] naming
    /// the field.
    pub fn parse(text: &str, file: &std::path::Path) -> Result<Self, ScenarioError> {
        let mut given: serde_json::Value = crate::input::parse_json(text, file)?;
        let from_urdf = crate::sim::robot_source::resolve(&mut given, file)
            .map_err(|e| invalid(e.field, e.problem))?;
        let scenario: Scenario = if from_urdf {
            // a robot was replaced: the text's positions no longer apply, name the field
            serde_json::from_value(given.clone())
                .map_err(|e| invalid("(scenario)", e.to_string()))?
        } else {
            crate::input::parse_json(text, file)?
        };
        let mut kept = serde_json::to_value(&scenario)
            .map_err(|e| invalid("(scenario)", format!("cannot be serialised: {e}")))?;
        // The paper's design is not written back; compare against it all the same, so that
        // a key it lacks (`design.gamma` of `{"kind": "paper"}`) is named by its path.
        if let (serde_json::Value::Object(map), Ok(design)) =
            (&mut kept, serde_json::to_value(scenario.design))
        {
            map.entry("design").or_insert(design);
        }
        same_shape(&given, &kept, "")?;
        Ok(scenario)
    }

    /// The graph, parsed and validated by the gains crate (the format of `elsync gains`):
    /// the one place a scenario's graph is parsed.
    fn parse_graph(&self) -> Result<elsync_gains::Graph, ScenarioError> {
        let file: elsync_gains::GraphFile = serde_json::from_value(self.graph.clone())
            .map_err(|e| invalid("graph", e.to_string()))?;
        file.into_topology()
            .and_then(|t| t.validate())
            .map_err(|e| invalid("graph", e.to_string()))
    }

    /// The weighted in-degree of every follower, d_i + b_i (the diagonal of L + B, the
    /// coupling every controller multiplies its errors by), finite and within
    /// [`IN_DEGREE_LIMIT`]: weights of 1e300 passed the ratio check and the gains crate, and
    /// the run was NaN from its first step.
    fn check_in_degrees(graph: &elsync_gains::Graph) -> Result<(), ScenarioError> {
        for (id, d) in graph.followers.iter().zip(in_degrees(graph)) {
            let what = format!("follower {id}'s in-degree (the sum of its edges' weights)");
            derived("graph", &what, d, IN_DEGREE_LIMIT)?;
        }
        Ok(())
    }

    /// The switching layer's stiffness, a follower's in-degree d_i + b_i over ε of tanh/sat,
    /// below [`SWITCHING_STIFFNESS_LIMIT`] when `auto` or `bdf_sparse` integrates the run:
    /// beyond it their Newton iterations fail inside the layer (measured; refused before the
    /// run, naming the follower and the numbers).
    fn check_switching_stiffness(&self, graph: &elsync_gains::Graph) -> Result<(), ScenarioError> {
        let (
            Mode::Continuous {
                integrator: Integrator::Auto(_) | Integrator::BdfSparse(_),
            },
            Switching::Tanh { epsilon } | Switching::Sat { epsilon },
        ) = (self.mode, self.switching)
        else {
            return Ok(());
        };
        let Some((id, d)) = graph
            .followers
            .iter()
            .zip(in_degrees(graph))
            .max_by(|a, b| a.1.total_cmp(&b.1))
        else {
            return Ok(());
        };
        match d / epsilon < SWITCHING_STIFFNESS_LIMIT {
            true => Ok(()),
            false => Err(invalid(
                "mode.integrator.kind",
                format!(
                    "follower {id}'s in-degree {} over switching.epsilon = {} is {}, at or above \
                     {SWITCHING_STIFFNESS_LIMIT:e}, where the Newton iterations of \"auto\" and \
                     \"bdf_sparse\" fail inside the switching layer (measured): use a larger \
                     epsilon or smaller weights",
                    short(d),
                    short(epsilon),
                    short(d / epsilon)
                ),
            )),
        }
    }

    /// Checks every field, parses the graph and computes what the simulator needs.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the first invalid field.
    pub fn prepare(&self) -> Result<Prepared, ScenarioError> {
        let graph = self.parse_graph()?;
        Self::check_in_degrees(&graph)?;
        let ids: Vec<String> = graph.followers.iter().map(|id| id.0.clone()).collect();
        self.check_fields(&ids)?;
        self.check_switching_stiffness(&graph)?;
        self.check_network(&graph)?;
        let network = Network::from_graph(&graph);
        let model_of =
            |field: &str, r: &RobotParams| r.model().map_err(|e| invalid(field, e.to_string()));
        let default_model = model_of("robot", &self.robot)?;
        if let Some(id) = self.robots.keys().find(|id| !ids.contains(id)) {
            return Err(invalid(
                format!("robots.{id}"),
                "not a follower of the graph",
            ));
        }
        let models = ids
            .iter()
            .map(|id| match self.robots.get(id) {
                Some(r) => model_of(&format!("robots.{id}"), r),
                None => Ok(default_model),
            })
            .collect::<Result<Vec<_>, _>>()?;
        if let Some(id) = self.controller_robots.keys().find(|id| !ids.contains(id)) {
            return Err(invalid(
                format!("controller_robots.{id}"),
                "not a follower of the graph",
            ));
        }
        self.model_error
            .check(&ids)
            .map_err(|e| invalid(e.field, e.problem))?;
        let controller_models = ids
            .iter()
            .zip(&models)
            .map(|(id, true_model)| {
                let given = self.controller_robots.get(id);
                let arm = given.or(self.robots.get(id)).unwrap_or(&self.robot);
                match (self.model_error.apply(id, arm), given) {
                    (Some(r), _) => model_of(&format!("model_error (follower {id})"), &r),
                    (None, Some(r)) => model_of(&format!("controller_robots.{id}"), r),
                    (None, None) => Ok(*true_model),
                }
            })
            .collect::<Result<Vec<_>, _>>()?;
        let leader_model = match &self.leader.robot {
            Some(r) => model_of("leader.robot", r)?,
            None => default_model,
        };
        let proof_p = ProofP::choose(&graph).map_err(|e| invalid("graph", e.to_string()))?;
        let checked = Checked {
            ids,
            graph,
            network,
            models,
            controller_models,
            leader_model,
            proof_p,
        };
        let (correction, tracking) = self.resolve_design(&checked)?;
        let mut scenario = self.clone();
        scenario.bound_adaptive_steps(checked.ids.len());
        Ok(Prepared {
            scenario,
            correction,
            tracking,
            checked: Arc::new(checked),
        })
    }

    /// Checks the fields that do not depend on the graph's analysis, for followers `ids`.
    fn check_fields(&self, ids: &[String]) -> Result<(), ScenarioError> {
        if !(self.leader.trajectory.q1.is_finite() && self.leader.trajectory.q2.is_finite()) {
            return Err(invalid(
                "leader.trajectory",
                "every coefficient must be finite",
            ));
        }
        self.check_gains()?;
        self.check_initial(ids)?;
        positive("horizon", self.horizon)?;
        if self.horizon < MIN_HORIZON {
            return Err(invalid(
                "horizon",
                format!(
                    "must be at least {MIN_HORIZON:e} s, got {}",
                    short(self.horizon)
                ),
            ));
        }
        let written = serde_json::to_value(self)
            .map_err(|e| invalid("(scenario)", format!("cannot be serialised: {e}")))?;
        check_magnitudes(&written, "")?;
        self.check_mode()?;
        self.check_work(ids.len())?;
        self.check_dense_jacobian(ids.len())?;
        self.check_leader_peak()?;
        positive("output.csv_interval", self.output.csv_interval)?;
        within(
            "output.csv_interval",
            "CSV rows",
            self.horizon,
            self.output.csv_interval,
            MAX_CSV_ROWS,
        )?;
        let rows = (self.horizon / self.output.csv_interval).ceil() + 1.0;
        let values = rows * ids.len() as f64 * SERIES_VALUES_PER_FOLLOWER;
        if values > MAX_SERIES_VALUES {
            return Err(invalid(
                "output.csv_interval",
                format!(
                    "{} rows × {} followers × {SERIES_VALUES_PER_FOLLOWER} values need {values:e} numbers in memory, more than the limit {MAX_SERIES_VALUES:e}",
                    short(rows),
                    ids.len()
                ),
            ));
        }
        positive(
            "output.converged_threshold",
            self.output.converged_threshold,
        )
    }

    /// The `network` block, in the sampled mode only (its delivery is at the samples),
    /// checked against the graph by [`crate::sim::link::schedule::check`].
    fn check_network(&self, graph: &elsync_gains::Graph) -> Result<(), ScenarioError> {
        let Some(network) = &self.network else {
            return Ok(());
        };
        let Mode::Sampled { h, .. } = self.mode else {
            return Err(invalid(
                "network",
                "needs the sampled mode (`mode.kind` = \"sampled\"): messages are delivered at the samples",
            ));
        };
        crate::sim::link::schedule::check(network, graph, h, self.horizon)
            .map_err(|e| invalid(e.field, e.problem))
    }

    /// The design's correction and leader observer: γ checked (finite, > 0) or proposed for
    /// the graph and κ by (rp-09), the saturation checked (finite, > 0); for the
    /// heterogeneous design also μ (hd-08) and β (rp-10) and the leader's exosystem (hd-01).
    fn resolve_design(
        &self,
        checked: &Checked,
    ) -> Result<(Option<Correction>, Option<TrackingDesign>), ScenarioError> {
        let (gamma, saturation) = match self.design {
            Design::Paper => return Ok((None, None)),
            Design::Repaired { gamma, saturation }
            | Design::Heterogeneous {
                gamma, saturation, ..
            } => (gamma, saturation),
        };
        if let Some(c) = saturation {
            positive("design.saturation", c)?;
        }
        let gamma = match gamma {
            GammaSpec::Value(g) => {
                positive("design.gamma", g)?;
                g
            }
            GammaSpec::Auto(_) => {
                let m = elsync_gains::matrices::GraphMatrices::new(&checked.graph);
                let gamma = elsync_gains::repair::propose(&m, self.gains.kappa)
                    .map_err(|e| invalid("design.gamma", e.to_string()))?
                    .gamma;
                derived("design.gamma", "\"auto\" gives γ", gamma, MAGNITUDE_LIMIT)?
            }
        };
        let Design::Heterogeneous { mu, beta, ko3, .. } = self.design else {
            let correction = Correction {
                gamma,
                saturation,
                beta: None,
            };
            return Ok((Some(correction), None));
        };
        let beta = match beta {
            None => None,
            Some(GammaSpec::Value(b)) => {
                positive("design.beta", b)?;
                Some(b)
            }
            Some(GammaSpec::Auto(_)) => {
                let m = elsync_gains::matrices::GraphMatrices::new(&checked.graph);
                let spectrum = elsync_gains::repair::outer_spectrum(&m)
                    .map_err(|e| invalid("design.beta", e.to_string()))?;
                let beta = elsync_gains::repair::integral_gain(gamma, &spectrum);
                Some(derived(
                    "design.beta",
                    "\"auto\" gives β",
                    beta,
                    MAGNITUDE_LIMIT,
                )?)
            }
        };
        let mu = match mu {
            GammaSpec::Value(m) => {
                positive("design.mu", m)?;
                m
            }
            GammaSpec::Auto(_) => {
                let mu = elsync_gains::repair::leader_observer_gain(gamma);
                derived("design.mu", "\"auto\" gives μ", mu, MAGNITUDE_LIMIT)?
            }
        };
        let correction = Correction {
            gamma,
            saturation,
            beta,
        };
        let feedforward_vanishes = checked
            .controller_models
            .iter()
            .all(|m| *m == checked.leader_model);
        if let Some(k) = ko3 {
            self.extended_state_gain(k)?;
        }
        if feedforward_vanishes && beta.is_none() && ko3.is_none() {
            return Ok((Some(correction), None));
        }
        let exosystem = exosystem::of(&self.leader.trajectory).map_err(|e| {
            invalid(
                "leader.trajectory",
                format!("the heterogeneous design's leader observer {e}"),
            )
        })?;
        Ok((
            Some(correction),
            Some(TrackingDesign { exosystem, mu, ko3 }),
        ))
    }

    /// k_{o,3} of the extended-state observer (hd-09): finite, > 0 and below k_{o,1} k_{o,2},
    /// where s³ + k_{o,1} s² + k_{o,2} s + k_{o,3} (its error's characteristic polynomial) is
    /// Hurwitz; an integrator that can run it (the analytic Jacobian has no d̂ rows, so `auto`
    /// and `bdf_sparse` are refused).
    fn extended_state_gain(&self, ko3: f64) -> Result<(), ScenarioError> {
        positive("design.ko3", ko3)?;
        let bound = self.gains.ko1 * self.gains.ko2;
        if ko3 >= bound {
            return Err(invalid(
                "design.ko3",
                format!(
                    "must be below k_o1 k_o2 = {} for the extended-state observer to be \
                     stable (s³ + k_o1 s² + k_o2 s + k_o3 Hurwitz), got {}",
                    short(bound),
                    short(ko3)
                ),
            ));
        }
        match self.mode {
            Mode::Continuous {
                integrator: Integrator::Auto(_) | Integrator::BdfSparse(_),
            } => Err(invalid(
                "mode.integrator.kind",
                "the extended-state observer (design.ko3) has no analytic Jacobian, which \
                 \"auto\" and \"bdf_sparse\" need: use \"dopri5\", \"rk4\", \"bdf\", \
                 \"esdirk34\" or \"dop853_bdf\"",
            )),
            _ => Ok(()),
        }
    }

    /// The leader's position, velocity and acceleration stay within [`MAGNITUDE_LIMIT`] over
    /// the horizon (a bound from the coefficients; a polynomial of high degree can pass the
    /// per-coefficient limit and still reach 1e19 rad at 20 s).
    fn check_leader_peak(&self) -> Result<(), ScenarioError> {
        let t = &self.leader.trajectory;
        for (name, joint) in [("q1", &t.q1), ("q2", &t.q2)] {
            let peak = joint_peak(joint, self.horizon);
            if let Some((what, p)) = ["position", "velocity", "acceleration"]
                .into_iter()
                .zip(peak)
                .find(|(_, p)| *p > MAGNITUDE_LIMIT)
            {
                return Err(invalid(
                    format!("leader.trajectory.{name}"),
                    format!(
                        "its {what} can reach {} over the horizon of {} s, more than the limit {MAGNITUDE_LIMIT:e}",
                        short(p),
                        short(self.horizon)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// An adaptive integrator's `max_steps` lowered to [`adaptive_step_limit`] for this many
    /// followers, so that its work (followers × state entries × steps) stays within the
    /// limit of a fixed-step run however stiff the run turns out to be: a run that would
    /// need more steps stops with the integrator's "more than N steps needed" instead of
    /// running on.
    fn bound_adaptive_steps(&mut self, followers: usize) {
        let limit = adaptive_step_limit(followers);
        match &mut self.mode {
            Mode::Continuous {
                integrator:
                    Integrator::Dopri5(tol)
                    | Integrator::Bdf(tol)
                    | Integrator::Esdirk34(tol)
                    | Integrator::BdfSparse(tol)
                    | Integrator::Auto(tol),
            } => tol.max_steps = tol.max_steps.min(limit),
            Mode::Continuous {
                integrator: Integrator::Dop853Bdf(opts),
            } => opts.max_steps = opts.max_steps.min(limit),
            Mode::Continuous {
                integrator: Integrator::Rk4 { .. },
            }
            | Mode::Sampled { .. } => {}
        }
    }

    /// A fixed-step run's work, followers × state entries × steps, stays within
    /// [`MAX_STATE_STEPS`] (refused before the run, with the numbers).
    fn check_work(&self, followers: usize) -> Result<(), ScenarioError> {
        let (field, dt) = match self.mode {
            Mode::Continuous {
                integrator: Integrator::Rk4 { dt },
            } => ("mode.integrator.dt", dt),
            Mode::Sampled { dt, .. } => ("mode.dt", dt),
            Mode::Continuous { .. } => return Ok(()),
        };
        let steps = (self.horizon / dt).ceil();
        let stride = crate::sim::layout::STRIDE;
        let work = steps * followers as f64 * stride as f64;
        match work <= MAX_STATE_STEPS {
            true => Ok(()),
            false => Err(invalid(
                field,
                format!(
                    "{} steps × {followers} followers × {stride} state entries need {work:e} updates, more than the limit {MAX_STATE_STEPS:e}; use fewer steps or followers",
                    short(steps)
                ),
            )),
        }
    }

    /// A dense implicit method (`bdf`, `esdirk34`, `dop853_bdf`) holds the Jacobian of
    /// followers × state entries as a dense matrix: at most [`MAX_DENSE_JACOBIAN_ENTRIES`]
    /// (refused before the run, with the numbers; `bdf_sparse` and `auto` have no limit).
    fn check_dense_jacobian(&self, followers: usize) -> Result<(), ScenarioError> {
        let Mode::Continuous {
            integrator: Integrator::Bdf(_) | Integrator::Esdirk34(_) | Integrator::Dop853Bdf(_),
        } = self.mode
        else {
            return Ok(());
        };
        let states = followers * crate::sim::layout::STRIDE;
        let entries = (states as f64).powi(2);
        match entries <= MAX_DENSE_JACOBIAN_ENTRIES {
            true => Ok(()),
            false => Err(invalid(
                "mode.integrator.kind",
                format!(
                    "a dense Jacobian of {states} × {states} states ({followers} followers) has \
                     {entries:e} entries, more than the limit {MAX_DENSE_JACOBIAN_ENTRIES:e}; \
                     use \"bdf_sparse\" or \"auto\""
                ),
            )),
        }
    }

    fn check_gains(&self) -> Result<(), ScenarioError> {
        self.gains.validate().map_err(|e| {
            invalid(
                format!("gains.{}", e.field().unwrap_or("kappa")),
                e.to_string(),
            )
        })?;
        match self.switching {
            Switching::Sign => Ok(()),
            Switching::Tanh { epsilon } | Switching::Sat { epsilon } => {
                positive("switching.epsilon", epsilon)
            }
        }
    }

    fn check_initial(&self, ids: &[String]) -> Result<(), ScenarioError> {
        match &self.initial {
            Initial::RandomX { scale, .. } => {
                non_negative("initial.scale", *scale)?;
                bounded("initial.scale", &[*scale])
            }
            Initial::Explicit { agents } => {
                if let Some(id) = agents.keys().find(|id| !ids.contains(id)) {
                    return Err(invalid(
                        format!("initial.agents.{id}"),
                        "not a follower of the graph",
                    ));
                }
                for id in ids {
                    let a = agents.get(id).ok_or_else(|| {
                        invalid(format!("initial.agents.{id}"), "missing initial state")
                    })?;
                    let f = |name: &str| format!("initial.agents.{id}.{name}");
                    bounded(&f("q"), &a.q)?;
                    bounded(&f("qd"), &a.qd)?;
                    bounded(&f("xhat"), &a.xhat.unwrap_or_default())?;
                    bounded(&f("zhat"), &a.zhat)?;
                }
                Ok(())
            }
        }
    }

    /// A fixed step `dt` is finite, at least [`MIN_STEP`] and at most the horizon.
    fn check_step(&self, field: &str, dt: f64) -> Result<(), ScenarioError> {
        positive(field, dt)?;
        if dt < MIN_STEP {
            return Err(invalid(
                field,
                format!("must be at least {MIN_STEP:e} s, got {}", short(dt)),
            ));
        }
        match dt <= self.horizon {
            true => Ok(()),
            false => Err(invalid(
                field,
                format!(
                    "dt = {} must not exceed the horizon {}",
                    short(dt),
                    short(self.horizon)
                ),
            )),
        }
    }

    fn check_mode(&self) -> Result<(), ScenarioError> {
        match self.mode {
            Mode::Continuous {
                integrator: Integrator::Rk4 { dt },
            } => {
                self.check_step("mode.integrator.dt", dt)?;
                within("mode.integrator.dt", "steps", self.horizon, dt, MAX_STEPS)
            }
            Mode::Continuous {
                integrator:
                    Integrator::Dopri5(tol)
                    | Integrator::Bdf(tol)
                    | Integrator::Esdirk34(tol)
                    | Integrator::BdfSparse(tol)
                    | Integrator::Auto(tol),
            } => check_tolerances(&tol),
            Mode::Continuous {
                integrator: Integrator::Dop853Bdf(opts),
            } => {
                check_tolerances(&opts.tolerances())?;
                non_negative("mode.integrator.switch_at", opts.switch_at)
            }
            Mode::Sampled {
                h,
                dt,
                noise_std,
                quantum,
                ..
            } => {
                positive("mode.h", h)?;
                self.check_step("mode.dt", dt)?;
                if h > self.horizon {
                    return Err(invalid(
                        "mode.h",
                        format!(
                            "h = {} must not exceed the horizon {}",
                            short(h),
                            short(self.horizon)
                        ),
                    ));
                }
                within("mode.dt", "steps", self.horizon, dt, MAX_STEPS)?;
                let ratio = h / dt;
                if (ratio - ratio.round()).abs() > 1e-9 * ratio || ratio.round() < 1.0 {
                    return Err(invalid(
                        "mode.dt",
                        format!(
                            "h = {} must be an integer multiple of dt = {}",
                            short(h),
                            short(dt)
                        ),
                    ));
                }
                non_negative("mode.noise_std", noise_std)?;
                non_negative("mode.quantum", quantum)
            }
        }
    }
}
