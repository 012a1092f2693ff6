//! The scenario's schema: the types a scenario file is read into (`schemas/scenario.schema.json`,
//! example: `examples/paper_scenario.json`). Every field has a default, and the defaults are
//! the paper's Section V example, so `{}` is that example.

use std::collections::BTreeMap;

use elsync_gains::Gains;
use serde::{Deserialize, Serialize};

use super::graph::ScenarioGraph;
use crate::integrate::switched::Switched;
use crate::integrate::Tolerances;
use crate::model::RobotParams;
use crate::sim::controller::Switching;
use crate::sim::correction::Design;
use crate::sim::leader::LeaderTrajectory;
use crate::sim::link::spec::NetworkSpec;
use crate::sim::model_error::ModelError;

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
    pub graph: ScenarioGraph,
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

impl Integrator {
    /// An adaptive integrator's tolerances (both phases' for `dop853_bdf`), `None` for RK4.
    #[must_use]
    pub fn tolerances(&self) -> Option<Tolerances> {
        match *self {
            Integrator::Rk4 { .. } => None,
            Integrator::Dopri5(tol)
            | Integrator::Bdf(tol)
            | Integrator::Esdirk34(tol)
            | Integrator::BdfSparse(tol)
            | Integrator::Auto(tol) => Some(tol),
            Integrator::Dop853Bdf(opts) => Some(opts.tolerances()),
        }
    }

    /// An adaptive integrator's step limit, to change it; `None` for RK4.
    pub fn max_steps_mut(&mut self) -> Option<&mut usize> {
        match self {
            Integrator::Rk4 { .. } => None,
            Integrator::Dopri5(tol)
            | Integrator::Bdf(tol)
            | Integrator::Esdirk34(tol)
            | Integrator::BdfSparse(tol)
            | Integrator::Auto(tol) => Some(&mut tol.max_steps),
            Integrator::Dop853Bdf(opts) => Some(&mut opts.max_steps),
        }
    }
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
            graph: ScenarioGraph::paper(),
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
