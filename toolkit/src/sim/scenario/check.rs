//! The scenario's checks, one `validate` per part that has its own rules (the initial state,
//! the mode, the output, the leader's trajectory), each error naming the field; the
//! scenario's [`Scenario::check_fields`] runs them in a fixed order, so the first invalid
//! field is always the one named. Limits: [`crate::sim::limits`].

use elsync_gains::number::shortest as short;
use elsync_gains::Gains;

use super::error::{invalid, ScenarioError};
use super::types::{Initial, Integrator, LeaderSpec, Mode, OutputSpec, Scenario};
use crate::integrate::Tolerances;
use crate::sim::controller::Switching;
use crate::sim::limits::{
    INITIAL_LIMIT, IN_DEGREE_LIMIT, MAGNITUDE_LIMIT, MAX_CSV_ROWS, MAX_DENSE_STATES,
    MAX_SERIES_VALUES, MAX_STATE_STEPS, MAX_STEPS, MIN_HORIZON, MIN_RTOL, MIN_STEP,
    SERIES_VALUES_PER_FOLLOWER, SWITCHING_STIFFNESS_LIMIT,
};

impl Scenario {
    /// Checks the fields that do not depend on the graph's analysis, for followers `ids`.
    pub(super) fn check_fields(&self, ids: &[String]) -> Result<(), ScenarioError> {
        self.leader.validate_coefficients()?;
        check_gains(&self.gains, self.switching)?;
        self.initial.validate(ids)?;
        check_horizon(self.horizon)?;
        check_magnitudes(&written(self)?, "")?;
        self.mode.validate(self.horizon)?;
        self.check_work(ids.len())?;
        self.check_dense_states(ids.len())?;
        self.leader.validate_peak(self.horizon)?;
        self.output.validate(self.horizon, ids.len())
    }

    /// `what` has no analytic Jacobian: `auto` and `bdf_sparse` are refused, naming `field`
    /// and the integrators that can run it.
    pub(super) fn explicit_or_difference_jacobian(
        &self,
        field: &str,
        what: &str,
    ) -> Result<(), ScenarioError> {
        match self.mode {
            Mode::Continuous {
                integrator: Integrator::Auto(_) | Integrator::BdfSparse(_),
            } => Err(invalid(
                field,
                format!(
                    "{what} has no analytic Jacobian, which \"auto\" and \"bdf_sparse\" need: \
                     use \"dopri5\", \"rk4\", \"bdf\", \"esdirk34\" or \"dop853_bdf\""
                ),
            )),
            _ => Ok(()),
        }
    }

    /// The checks of the parts that depend on the validated `graph`: the switching layer's
    /// stiffness for the integrator and the `network` block.
    pub(super) fn check_on_graph(&self, graph: &elsync_gains::Graph) -> Result<(), ScenarioError> {
        self.check_switching_stiffness(graph)?;
        self.check_network(graph)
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

    /// The `network` block, in the sampled mode only (its delivery is at the samples),
    /// checked against the graph by [`crate::sim::link::schedule::check`].
    fn check_network(&self, graph: &elsync_gains::Graph) -> Result<(), ScenarioError> {
        let Some(network) = &self.network else {
            return Ok(());
        };
        let Mode::Sampled { h, dt, .. } = self.mode else {
            return Err(invalid(
                "network",
                "needs the sampled mode (`mode.kind` = \"sampled\"): messages are delivered at the samples",
            ));
        };
        crate::sim::link::schedule::check(network, graph, (h, dt), self.horizon)
            .map_err(|e| invalid(e.field, e.problem))
    }

    /// An adaptive integrator's `max_steps` lowered to [`adaptive_step_limit`] for this many
    /// followers, so that its work (followers × state entries × steps) stays within the
    /// limit of a fixed-step run however stiff the run turns out to be: a run that would
    /// need more steps stops with the integrator's "more than N steps needed" instead of
    /// running on.
    pub(super) fn bound_adaptive_steps(&mut self, followers: usize) {
        let limit = adaptive_step_limit(followers);
        if let Mode::Continuous { integrator } = &mut self.mode {
            if let Some(max_steps) = integrator.max_steps_mut() {
                *max_steps = (*max_steps).min(limit);
            }
        }
    }

    /// A fixed-step run's work, followers × state entries × steps, stays within
    /// [`MAX_STATE_STEPS`] (refused before the run, with the numbers).
    pub(super) fn check_work(&self, followers: usize) -> Result<(), ScenarioError> {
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

    /// A dense implicit method (`bdf`, `esdirk34`, `dop853_bdf`) runs at most
    /// [`MAX_DENSE_STATES`] states, followers × state entries (refused before the run, with
    /// the numbers; `bdf_sparse` and `auto` have no such limit).
    pub(super) fn check_dense_states(&self, followers: usize) -> Result<(), ScenarioError> {
        let Mode::Continuous {
            integrator: Integrator::Bdf(_) | Integrator::Esdirk34(_) | Integrator::Dop853Bdf(_),
        } = self.mode
        else {
            return Ok(());
        };
        let states = followers * crate::sim::layout::STRIDE;
        match states <= MAX_DENSE_STATES {
            true => Ok(()),
            false => Err(invalid(
                "mode.integrator.kind",
                format!(
                    "a dense implicit method on {states} states ({followers} followers) is more \
                     than the limit of {MAX_DENSE_STATES} states (measured: its dense Jacobian \
                     and LU of O(n³) per step make a stiff run of a few hundred followers take \
                     hours); use \"bdf_sparse\" (the same BDF on the sparse Jacobian) or \"auto\""
                ),
            )),
        }
    }
}

impl LeaderSpec {
    /// Every coefficient of the trajectory is finite.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming `leader.trajectory`.
    pub fn validate_coefficients(&self) -> Result<(), ScenarioError> {
        match self.trajectory.q1.is_finite() && self.trajectory.q2.is_finite() {
            true => Ok(()),
            false => Err(invalid(
                "leader.trajectory",
                "every coefficient must be finite",
            )),
        }
    }

    /// Its position, velocity and acceleration stay within [`MAGNITUDE_LIMIT`] over
    /// `horizon` (a bound from the coefficients; a polynomial of high degree can pass the
    /// per-coefficient limit and still reach 1e19 rad at 20 s).
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the joint.
    pub fn validate_peak(&self, horizon: f64) -> Result<(), ScenarioError> {
        let t = &self.trajectory;
        for (name, joint) in [("q1", &t.q1), ("q2", &t.q2)] {
            let peak = joint_peak(joint, horizon);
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
                        short(horizon)
                    ),
                ));
            }
        }
        Ok(())
    }
}

impl Initial {
    /// Within its limits, for followers `ids`: every follower listed once when explicit.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the field.
    pub fn validate(&self, ids: &[String]) -> Result<(), ScenarioError> {
        match self {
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
}

impl Mode {
    /// Its steps and tolerances valid for a run of `horizon` seconds.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the field.
    pub fn validate(&self, horizon: f64) -> Result<(), ScenarioError> {
        match *self {
            Mode::Continuous {
                integrator: Integrator::Rk4 { dt },
            } => {
                check_step(horizon, "mode.integrator.dt", dt)?;
                within("mode.integrator.dt", "steps", horizon, dt, MAX_STEPS)
            }
            Mode::Continuous { integrator } => {
                if let Some(tol) = integrator.tolerances() {
                    check_tolerances(&tol)?;
                }
                match integrator {
                    Integrator::Dop853Bdf(opts) => {
                        non_negative("mode.integrator.switch_at", opts.switch_at)
                    }
                    _ => Ok(()),
                }
            }
            Mode::Sampled {
                h,
                dt,
                noise_std,
                quantum,
                ..
            } => {
                positive("mode.h", h)?;
                check_step(horizon, "mode.dt", dt)?;
                if h > horizon {
                    return Err(invalid(
                        "mode.h",
                        format!(
                            "h = {} must not exceed the horizon {}",
                            short(h),
                            short(horizon)
                        ),
                    ));
                }
                within("mode.dt", "steps", horizon, dt, MAX_STEPS)?;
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

impl OutputSpec {
    /// Its CSV rows and the time series of `followers` fit in their limits for a run of
    /// `horizon` seconds.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the field.
    pub fn validate(&self, horizon: f64, followers: usize) -> Result<(), ScenarioError> {
        positive("output.csv_interval", self.csv_interval)?;
        within(
            "output.csv_interval",
            "CSV rows",
            horizon,
            self.csv_interval,
            MAX_CSV_ROWS,
        )?;
        let rows = (horizon / self.csv_interval).ceil() + 1.0;
        let values = rows * followers as f64 * SERIES_VALUES_PER_FOLLOWER;
        if values > MAX_SERIES_VALUES {
            return Err(invalid(
                "output.csv_interval",
                format!(
                    "{} rows × {followers} followers × {SERIES_VALUES_PER_FOLLOWER} values need {values:e} numbers in memory, more than the limit {MAX_SERIES_VALUES:e}",
                    short(rows),
                ),
            ));
        }
        positive("output.converged_threshold", self.converged_threshold)
    }
}

/// The horizon is finite, > 0, at least [`MIN_HORIZON`] and at most [`MAGNITUDE_LIMIT`]
/// seconds (the rule of every time of a scenario; a horizon of 1e20 s was blamed on the
/// step it would need).
pub(super) fn check_horizon(horizon: f64) -> Result<(), ScenarioError> {
    positive("horizon", horizon)?;
    match (MIN_HORIZON..=MAGNITUDE_LIMIT).contains(&horizon) {
        true => Ok(()),
        false => Err(invalid(
            "horizon",
            format!(
                "must be at least {MIN_HORIZON:e} s and at most {MAGNITUDE_LIMIT:e} s, got {}",
                short(horizon)
            ),
        )),
    }
}

/// The gains valid ([`Gains::validate`]) and the switching function's ε finite and > 0.
pub(super) fn check_gains(gains: &Gains, switching: Switching) -> Result<(), ScenarioError> {
    gains.validate().map_err(|e| {
        invalid(
            format!("gains.{}", e.field().unwrap_or("kappa")),
            e.to_string(),
        )
    })?;
    match switching {
        Switching::Sign => Ok(()),
        Switching::Tanh { epsilon } | Switching::Sat { epsilon } => {
            positive("switching.epsilon", epsilon)
        }
    }
}

/// `part` of a scenario as JSON, for [`check_magnitudes`].
pub(super) fn written(part: &impl serde::Serialize) -> Result<serde_json::Value, ScenarioError> {
    serde_json::to_value(part)
        .map_err(|e| invalid("(scenario)", format!("cannot be serialised: {e}")))
}

/// A fixed step `dt` is finite, at least [`MIN_STEP`] and at most the horizon.
fn check_step(horizon: f64, field: &str, dt: f64) -> Result<(), ScenarioError> {
    positive(field, dt)?;
    if dt < MIN_STEP {
        return Err(invalid(
            field,
            format!("must be at least {MIN_STEP:e} s, got {}", short(dt)),
        ));
    }
    match dt <= horizon {
        true => Ok(()),
        false => Err(invalid(
            field,
            format!(
                "dt = {} must not exceed the horizon {}",
                short(dt),
                short(horizon)
            ),
        )),
    }
}

/// The weighted in-degree of every follower, d_i + b_i (the diagonal of L + B, the
/// coupling every controller multiplies its errors by), finite and within
/// [`IN_DEGREE_LIMIT`]: weights of 1e300 passed the ratio check and the gains crate, and
/// the run was NaN from its first step.
pub(super) fn check_in_degrees(graph: &elsync_gains::Graph) -> Result<(), ScenarioError> {
    for (id, d) in graph.followers.iter().zip(in_degrees(graph)) {
        let what = format!("follower {id}'s in-degree (the sum of its edges' weights)");
        derived("graph", &what, d, IN_DEGREE_LIMIT)?;
    }
    Ok(())
}

/// Every follower's weighted in-degree d_i + b_i (the diagonal of L + B), in graph order.
fn in_degrees(graph: &elsync_gains::Graph) -> Vec<f64> {
    let mut degree = graph.pinning.clone();
    for link in &graph.links {
        degree[link.to] += link.weight;
    }
    degree
}

/// A number the scenario's fields determine (γ of `"auto"`, a follower's in-degree) under
/// the rule of the given ones: finite and at most `limit` in magnitude ([`MAGNITUDE_LIMIT`]
/// for what the controllers use as a gain); the error names the field it comes from and
/// `what` it is.
pub(super) fn derived(field: &str, what: &str, v: f64, limit: f64) -> Result<f64, ScenarioError> {
    match v.is_finite() && v.abs() <= limit {
        true => Ok(v),
        false => Err(invalid(
            field,
            format!("{what} = {}, more than the limit {limit:e}", short(v)),
        )),
    }
}

/// `v` must be finite and > 0.
pub(super) fn positive(field: &str, v: f64) -> Result<(), ScenarioError> {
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
pub(super) fn check_magnitudes(value: &serde_json::Value, path: &str) -> Result<(), ScenarioError> {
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
/// (checked by the gains crate) and the horizon ([`check_horizon`]).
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
