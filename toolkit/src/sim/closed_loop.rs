//! The closed loop: n follower arms (eq. (equ01)) with their controllers, the leader, the
//! network, in the continuous or the sampled-data mode; the run loop that records a summary
//! and a time series and stops with a clear error on divergence.
//!
//! State layout of the continuous ODE, per follower i (in graph order), [`STRIDE`] entries:
//! q (2), q̇ (2) — the plant —; x̂ (2), ẑ (2) — the controller's observer —; P (1) — the
//! continuous position sensor's path integral (see [`crate::sim::measurement`]). One more entry
//! at the end holds the leader's own path integral P₀ (the leader knows its trajectory).

use crate::sim::controller::{
    ControlOutput, Controller, ControllerState, Message, NeighbourMessages, Sensed,
};
use crate::integrate::{dopri5, implicit, rk4, IntegrateError, OdeSystem, Stats};
use crate::sim::leader::{Kinematics, LeaderTrajectory};
use crate::sim::measurement::{Measurement, PositionSensor};
use crate::model::{generated, ModelParams};
use crate::sim::network::Network;
use crate::sim::observer::{observer_rate, ObserverState};
use crate::sim::plant::{Plant, PlantState};
use crate::sim::scenario::{Checked, Initial, Integrator, Mode, Scenario, ScenarioError};
use crate::sim::summary::{Recorder, Summary};
use crate::sim::theorem::{self, LyapunovTracker};
use crate::sim::x_map::{self, X2Map};

/// ODE entries per follower.
pub const STRIDE: usize = 9;
const Q: usize = 0;
const QD: usize = 2;
const XHAT: usize = 4;
const ZHAT: usize = 6;
const PATH: usize = 8;

/// Largest magnitude of a state entry before a run is declared divergent.
pub const BLOW_UP: f64 = 1e8;

/// The leader: its arm, trajectory and x₂ map.
#[derive(Debug, Clone)]
pub struct Leader {
    /// Its model.
    pub model: ModelParams,
    /// q₀(t).
    pub trajectory: LeaderTrajectory,
    x2_map: X2Map,
}

/// The leader's state at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeaderState {
    /// q₀, q̇₀.
    pub plant: PlantState,
    /// x₀ (errata eq. (15)).
    pub x: [f64; 2],
    /// z₀ = T(q₀) q̇₀.
    pub z: [f64; 2],
    /// dP₀/dt = M₁₁(q₀₂) q̇₀₁.
    pub path_rate: f64,
}

/// The leader's quantities at time `t` that do not depend on its path integral P₀.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LeaderAt {
    t: f64,
    plant: PlantState,
    /// ∫₀^{q₀₂} M₁₂, so that x₀₁ = P₀ + int_m12.
    int_m12: f64,
    /// x₀₂.
    x2: f64,
    /// z₀ = T(q₀) q̇₀.
    z: [f64; 2],
    /// dP₀/dt = M₁₁(q₀₂) q̇₀₁.
    path_rate: f64,
}

impl LeaderAt {
    /// The leader's state with path integral `path`.
    fn state(&self, path: f64) -> LeaderState {
        LeaderState {
            plant: self.plant,
            x: x_map::x_from_parts(path, self.int_m12, self.x2),
            z: self.z,
            path_rate: self.path_rate,
        }
    }
}

impl LeaderState {
    /// What the leader sends its out-neighbours: (x₀, z₀).
    #[must_use]
    pub fn message(&self) -> Message {
        Message {
            x: self.x,
            zhat: self.z,
        }
    }
}

impl Leader {
    /// A leader with `model` following `trajectory`.
    #[must_use]
    pub fn new(model: ModelParams, trajectory: LeaderTrajectory) -> Self {
        Self {
            x2_map: X2Map::new(&model),
            model,
            trajectory,
        }
    }

    /// Its state at `t` given its path integral P₀(t).
    #[must_use]
    pub fn state(&self, t: f64, path: f64) -> LeaderState {
        self.at(t).state(path)
    }

    /// What its state at `t` does not take from P₀, from one evaluation of q₀(t).
    fn at(&self, t: f64) -> LeaderAt {
        let k = self.trajectory.eval(t);
        LeaderAt {
            t,
            plant: PlantState { q: k.q, qd: k.qd },
            int_m12: generated::int_m12(k.q[1], &self.model.o),
            x2: self.x2_map.x2(k.q[1]),
            z: generated::z_from_qd(k.q[1], &k.qd, &self.model.o),
            path_rate: self.path_rate_of(&k),
        }
    }

    /// dP₀/dt = M₁₁(q₀₂) q̇₀₁ at `t` (alone, for the sampled mode's plant steps).
    #[must_use]
    pub fn path_rate(&self, t: f64) -> f64 {
        self.path_rate_of(&self.trajectory.eval(t))
    }

    fn path_rate_of(&self, k: &Kinematics<[f64; 2]>) -> f64 {
        x_map::m11(k.q[1], &self.model) * k.qd[0]
    }

    /// P₀(0) with the path convention of [`x_map::path_from_rest`].
    #[must_use]
    pub fn initial_path(&self) -> f64 {
        x_map::path_from_rest(self.trajectory.eval(0.0).q, &self.model)
    }
}

/// Followers, their controllers, the leader and the graph.
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    /// Follower arms, in graph order.
    pub plants: Vec<Plant>,
    /// Their controllers.
    pub controllers: Vec<Controller>,
    /// Who receives whom.
    pub network: Network,
    /// The leader (private: `leader_at` memoises it).
    leader: Leader,
    /// The leader's quantities at the time of the last evaluation, reused when the next one
    /// is at the same time (RK4's two midpoint stages, DoPri5's last stage and the next
    /// step's first): only P₀ differs between them.
    leader_at: Option<LeaderAt>,
    messages: Vec<Message>,
    /// What each controller sensed at the instant being evaluated (a scratch buffer).
    sensed: Vec<Sensed>,
    /// Sampled mode: the torques held between samples (then the observer is frozen in the
    /// ODE and advanced by the controller at the samples).
    held_torques: Option<Vec<[f64; 2]>>,
}

/// Follower i's true plant state in the ODE state `y`.
#[must_use]
pub fn plant_state(y: &[f64], i: usize) -> PlantState {
    let b = i * STRIDE;
    PlantState {
        q: [y[b + Q], y[b + Q + 1]],
        qd: [y[b + QD], y[b + QD + 1]],
    }
}

/// Follower i's observer state in `y`.
#[must_use]
pub fn observer_state(y: &[f64], i: usize) -> ObserverState {
    let b = i * STRIDE;
    ObserverState {
        xhat: [y[b + XHAT], y[b + XHAT + 1]],
        zhat: [y[b + ZHAT], y[b + ZHAT + 1]],
    }
}

/// Follower i's true path integral P in `y` (the continuous sensor's value).
#[must_use]
pub fn path(y: &[f64], i: usize) -> f64 {
    y[i * STRIDE + PATH]
}

/// What the continuous sensor of follower i delivers: q and P, nothing else.
fn continuous_measurement(y: &[f64], i: usize) -> Measurement {
    let b = i * STRIDE;
    Measurement {
        q: [y[b + Q], y[b + Q + 1]],
        path: Some(y[b + PATH]),
    }
}

impl ClosedLoop {
    /// The closed loop of a checked scenario.
    #[must_use]
    pub fn new(scenario: &Scenario, checked: &Checked) -> Self {
        // One x₂ map per distinct robot (keyed by the bits of O and g).
        let mut maps: std::collections::HashMap<[u64; 6], X2Map> = std::collections::HashMap::new();
        let controllers = checked
            .models
            .iter()
            .map(|m| {
                let key = [m.o[0], m.o[1], m.o[2], m.o[3], m.o[4], m.g].map(f64::to_bits);
                let map = maps.entry(key).or_insert_with(|| X2Map::new(m)).clone();
                Controller::with_map(*m, map, scenario.gains, scenario.switching)
            })
            .collect();
        Self {
            plants: checked
                .models
                .iter()
                .map(|&model| Plant { model })
                .collect(),
            controllers,
            network: checked.network.clone(),
            leader: Leader::new(checked.leader_model, scenario.leader.trajectory.clone()),
            leader_at: None,
            messages: vec![Message::default(); checked.models.len()],
            sensed: vec![Sensed::default(); checked.models.len()],
            held_torques: None,
        }
    }

    /// Number of followers.
    #[must_use]
    pub fn len(&self) -> usize {
        self.controllers.len()
    }

    /// True without followers.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.controllers.is_empty()
    }

    /// The leader's state at (t, y), through the `leader_at` memo.
    fn leader_state(&mut self, t: f64, y: &[f64]) -> LeaderState {
        let at = match self.leader_at {
            Some(at) if at.t == t => at,
            _ => *self.leader_at.insert(self.leader.at(t)),
        };
        at.state(y[self.len() * STRIDE])
    }

    fn inbox<'a>(&'a self, i: usize, leader: &'a Message) -> NeighbourMessages<'a> {
        let b = self.network.leader_weight(i);
        NeighbourMessages {
            leader: (b > 0.0).then_some((b, leader)),
            edges: self.network.in_edges(i),
            messages: &self.messages,
        }
    }

    /// Continuous mode: every controller's output at y, given the leader's message. Every
    /// controller senses and fills the message buffer first.
    fn continuous_outputs(
        &mut self,
        y: &[f64],
        leader: &Message,
        mut each: impl FnMut(usize, &ControlOutput),
    ) {
        let state = |i| ControllerState {
            observer: observer_state(y, i),
            sampled_path: None,
        };
        for (i, c) in self.controllers.iter().enumerate() {
            self.sensed[i] = c.sense(&state(i), &continuous_measurement(y, i));
            self.messages[i] = c.message(&state(i), &self.sensed[i]);
        }
        for (i, c) in self.controllers.iter().enumerate() {
            each(
                i,
                &c.output(&state(i), &self.sensed[i], &self.inbox(i, leader)),
            );
        }
    }

    /// The torque applied to each follower at (t, y) (the held torque in sampled mode).
    pub fn torques(&mut self, t: f64, y: &[f64]) -> Vec<[f64; 2]> {
        if let Some(h) = &self.held_torques {
            return h.clone();
        }
        let leader = self.leader_state(t, y).message();
        let mut taus = vec![[0.0; 2]; self.len()];
        self.continuous_outputs(y, &leader, |i, out| taus[i] = out.tau);
        taus
    }

    /// The initial ODE state of a scenario (see [`crate::sim::scenario`] for the conventions).
    #[must_use]
    pub fn initial_state(&self, scenario: &Scenario, ids: &[String]) -> Vec<f64> {
        let n = self.len();
        let mut y = vec![0.0; n * STRIDE + 1];
        let mut draw = uniform_draws(&scenario.initial);
        for i in 0..n {
            let c = &self.controllers[i];
            let (q, qd, xhat, zhat) = match &scenario.initial {
                Initial::RandomX { scale, .. } => {
                    let x0 = [scale * draw(), scale * draw()];
                    (
                        x_map::q_from_x(x0, c.x2_map(), c.model()),
                        [0.0; 2],
                        [0.0; 2],
                        [0.0; 2],
                    )
                }
                Initial::Explicit { agents } => {
                    let a = &agents[&ids[i]];
                    let path = x_map::path_from_rest(a.q, c.model());
                    let x = x_map::x_of(a.q, path, c.x2_map(), c.model());
                    (a.q, a.qd, a.xhat.unwrap_or(x), a.zhat)
                }
            };
            let b = i * STRIDE;
            y[b + Q..b + Q + 2].copy_from_slice(&q);
            y[b + QD..b + QD + 2].copy_from_slice(&qd);
            y[b + XHAT..b + XHAT + 2].copy_from_slice(&xhat);
            y[b + ZHAT..b + ZHAT + 2].copy_from_slice(&zhat);
            y[b + PATH] = x_map::path_from_rest(q, c.model());
        }
        y[n * STRIDE] = self.leader.initial_path();
        y
    }
}

/// Uniform draws on [−1, 1] (MATLAB's `rands`) from the initial condition's seed.
fn uniform_draws(initial: &Initial) -> impl FnMut() -> f64 {
    use rand::{Rng, SeedableRng};
    let seed = match initial {
        Initial::RandomX { seed, .. } => *seed,
        Initial::Explicit { .. } => 0,
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    move || rng.random_range(-1.0..=1.0)
}

impl OdeSystem for ClosedLoop {
    fn dim(&self) -> usize {
        self.len() * STRIDE + 1
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let n = self.len();
        let mut rate = |i: usize, tau: &[f64; 2], obs: Option<&ObserverState>, plants: &[Plant]| {
            let b = i * STRIDE;
            let ps = plant_state(y, i);
            let r = plants[i].rates(&ps, tau);
            dy[b + Q..b + Q + 2].copy_from_slice(&ps.qd);
            dy[b + QD..b + QD + 2].copy_from_slice(&r.qdd);
            let o = obs.copied().unwrap_or_default();
            dy[b + XHAT..b + XHAT + 2].copy_from_slice(&o.xhat);
            dy[b + ZHAT..b + ZHAT + 2].copy_from_slice(&o.zhat);
            dy[b + PATH] = r.path_rate;
        };
        if let Some(held) = self.held_torques.take() {
            for (i, tau) in held.iter().enumerate() {
                rate(i, tau, None, &self.plants);
            }
            self.held_torques = Some(held);
            dy[n * STRIDE] = self.leader.path_rate(t);
        } else {
            let leader = self.leader_state(t, y);
            let plants = std::mem::take(&mut self.plants);
            self.continuous_outputs(y, &leader.message(), |i, out| {
                rate(i, &out.tau, Some(&out.observer_rate), &plants)
            });
            self.plants = plants;
            dy[n * STRIDE] = leader.path_rate;
        }
    }
}

/// A run that could not be completed.
#[derive(Debug, thiserror::Error)]
pub enum SimulateError {
    /// The scenario is invalid (exit code 2).
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The state of a follower became non-finite or exceeded [`BLOW_UP`].
    #[error("simulation diverged at t = {t:.6} s: follower `{agent}` has {what}")]
    Diverged {
        /// Time (s).
        t: f64,
        /// Follower id.
        agent: String,
        /// What was found (a NaN, an infinity or a blow-up, and where).
        what: String,
    },
    /// The adaptive integrator failed.
    #[error("integrator failed: {0}")]
    Integrator(String),
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct Run {
    /// The summary.
    pub summary: Summary,
    /// The decimated time series as CSV text (header first).
    pub csv: String,
    /// Integrator work.
    pub stats: Stats,
    /// The final ODE state.
    pub final_state: Vec<f64>,
}

/// Runs a scenario end to end.
///
/// # Errors
/// [`SimulateError::Scenario`] for invalid input, [`SimulateError::Diverged`] naming time and
/// follower, [`SimulateError::Integrator`].
pub fn run(scenario: &Scenario) -> Result<Run, SimulateError> {
    let checked = scenario.check()?;
    let mut sys = ClosedLoop::new(scenario, &checked);
    let mut y = sys.initial_state(scenario, &checked.ids);
    let (theorem, p) = theorem::assess(scenario, &checked)?;
    let tracker = LyapunovTracker::new(&theorem, p, checked.network.clone(), scenario.gains.kappa);
    let mut rec = Recorder::new(scenario, &checked, tracker);
    let snap = |sys: &mut ClosedLoop, t: f64, y: &[f64], rec: &mut Recorder| {
        check_finite(t, y, &checked.ids)?;
        let taus = sys.torques(t, y);
        let (leader, agents) = snapshot(sys, t, y, &taus);
        rec.record(t, &leader, &agents);
        Ok(())
    };
    snap(&mut sys, 0.0, &y, &mut rec)?;
    let stats = match scenario.mode {
        Mode::Continuous { integrator } => integrate_continuous(
            &mut sys,
            &mut y,
            scenario.horizon,
            integrator,
            |sys, t, y| snap(sys, t, y, &mut rec),
        )?,
        Mode::Sampled {
            h,
            dt,
            noise_std,
            quantum,
            seed,
        } => {
            let sensor = PositionSensor::new(noise_std, quantum, seed);
            run_sampled(
                &mut sys,
                &mut y,
                scenario.horizon,
                h,
                dt,
                sensor,
                |sys, t, y| snap(sys, t, y, &mut rec),
            )?
        }
    };
    let (summary, csv) = rec.finish(scenario, stats, theorem);
    Ok(Run {
        summary,
        csv,
        stats,
        final_state: y,
    })
}

/// The continuous mode with the chosen integrator; `hook` after every step.
///
/// # Errors
/// The hook's error, or [`SimulateError::Integrator`].
pub fn integrate_continuous(
    sys: &mut ClosedLoop,
    y: &mut [f64],
    horizon: f64,
    integrator: Integrator,
    hook: impl FnMut(&mut ClosedLoop, f64, &[f64]) -> Result<(), SimulateError>,
) -> Result<Stats, SimulateError> {
    let result = match integrator {
        Integrator::Rk4 { dt } => rk4::integrate(sys, y, 0.0, horizon, dt, hook),
        Integrator::Dopri5(tol) => dopri5::integrate(sys, y, 0.0, horizon, &tol, hook),
        Integrator::Bdf(tol) => {
            implicit::integrate(sys, y, 0.0, horizon, &tol, implicit::Method::Bdf, hook)
        }
        Integrator::Esdirk34(tol) => {
            implicit::integrate(sys, y, 0.0, horizon, &tol, implicit::Method::Esdirk34, hook)
        }
        Integrator::Dop853Bdf(opts) => {
            crate::integrate::switched::integrate(sys, y, 0.0, horizon, &opts, hook)
        }
    };
    result.map_err(|e| match e {
        IntegrateError::Stopped(e) => e,
        other => SimulateError::Integrator(other.to_string()),
    })
}

/// The sampled-data mode: at t_k = k h every controller samples its positions (through
/// `sensor`), accumulates P, exchanges messages, computes u and τ, and advances its observer
/// over [t_k, t_k + h] by one RK4 step with x, u and q₂ held; the plant is integrated by RK4
/// with step `dt` under the held τ (zero-order hold). `hook` after every plant step.
///
/// # Errors
/// The hook's error.
pub fn run_sampled(
    sys: &mut ClosedLoop,
    y: &mut [f64],
    horizon: f64,
    h: f64,
    dt: f64,
    mut sensor: PositionSensor,
    mut hook: impl FnMut(&mut ClosedLoop, f64, &[f64]) -> Result<(), SimulateError>,
) -> Result<Stats, SimulateError> {
    let n = sys.len();
    let samples = ((horizon / h) - 1e-9).ceil().max(1.0) as usize;
    let substeps = (h / dt).round().max(1.0) as usize;
    let mut states: Vec<ControllerState> = (0..n)
        .map(|i| ControllerState {
            observer: observer_state(y, i),
            sampled_path: None,
        })
        .collect();
    let mut stepper = rk4::Rk4::new(sys.dim());
    let mut stats = Stats::default();
    for k in 0..samples {
        let t = h * k as f64;
        for (i, st) in states.iter_mut().enumerate() {
            let m = sensor.sample(plant_state(y, i).q);
            let c = &sys.controllers[i];
            match st.sampled_path {
                None => st.sampled_path = Some((x_map::path_from_rest(m.q, c.model()), m.q)),
                Some(_) => c.accumulate_path(st, &m),
            }
            sys.sensed[i] = c.sense(st, &m);
            sys.messages[i] = c.message(st, &sys.sensed[i]);
        }
        sys.held_torques = None;
        let leader = sys.leader_state(t, y).message();
        let mut taus = vec![[0.0; 2]; n];
        for i in 0..n {
            let c = &sys.controllers[i];
            let sensed = &sys.sensed[i];
            let out = c.output(&states[i], sensed, &sys.inbox(i, &leader));
            taus[i] = out.tau;
            states[i].observer = advance_observer(c, &states[i].observer, sensed, &out.u, h);
        }
        sys.held_torques = Some(taus);
        for j in 0..substeps {
            stepper.step(sys, t + dt * j as f64, y, dt);
            stats.steps += 1;
            stats.rhs_evaluations += 4;
            if j + 1 == substeps {
                for (i, st) in states.iter().enumerate() {
                    let b = i * STRIDE;
                    y[b + XHAT..b + XHAT + 2].copy_from_slice(&st.observer.xhat);
                    y[b + ZHAT..b + ZHAT + 2].copy_from_slice(&st.observer.zhat);
                }
            }
            hook(sys, t + dt * (j + 1) as f64, y)?;
        }
    }
    sys.held_torques = None;
    Ok(stats)
}

/// One RK4 step of the observer ODE (ob-03)/(ob-08) over `h` with x, u and the model terms
/// at q₂ held (as sensed at the sample).
fn advance_observer(
    c: &Controller,
    obs: &ObserverState,
    sensed: &Sensed,
    u: &[f64; 2],
    h: f64,
) -> ObserverState {
    let gains = c.gains().observer();
    let f = |o: &ObserverState| observer_rate(o, &sensed.x, u, &sensed.terms, &gains);
    let add = |o: &ObserverState, d: &ObserverState, a: f64| ObserverState {
        xhat: [o.xhat[0] + a * d.xhat[0], o.xhat[1] + a * d.xhat[1]],
        zhat: [o.zhat[0] + a * d.zhat[0], o.zhat[1] + a * d.zhat[1]],
    };
    let k1 = f(obs);
    let k2 = f(&add(obs, &k1, 0.5 * h));
    let k3 = f(&add(obs, &k2, 0.5 * h));
    let k4 = f(&add(obs, &k3, h));
    let sum = add(&add(&add(&k1, &k2, 2.0), &k3, 2.0), &k4, 1.0);
    add(obs, &sum, h / 6.0)
}

/// Stops a run whose state is non-finite or beyond [`BLOW_UP`], naming time and follower.
fn check_finite(t: f64, y: &[f64], ids: &[String]) -> Result<(), SimulateError> {
    const NAMES: [&str; STRIDE] = [
        "q1", "q2", "qd1", "qd2", "xhat1", "xhat2", "zhat1", "zhat2", "P",
    ];
    for (k, v) in y.iter().enumerate() {
        if !v.is_finite() || v.abs() > BLOW_UP {
            let (agent, what) = match ids.get(k / STRIDE) {
                Some(id) => (id.clone(), NAMES[k % STRIDE]),
                None => ("leader".to_string(), "P0"),
            };
            let kind = if v.is_nan() {
                "NaN".to_string()
            } else {
                format!("|value| > {BLOW_UP:e}")
            };
            return Err(SimulateError::Diverged {
                t,
                agent,
                what: format!("{kind} in {what}"),
            });
        }
    }
    Ok(())
}

/// The true quantities of one follower at one instant (for the summary and the CSV).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AgentSnapshot {
    /// True plant state.
    pub plant: PlantState,
    /// True x (errata eq. (15), with the true path integral).
    pub x: [f64; 2],
    /// True z = T q̇.
    pub z: [f64; 2],
    /// Observer state.
    pub observer: ObserverState,
    /// Applied torque.
    pub tau: [f64; 2],
}

/// The leader's and every follower's true quantities at (t, y).
#[must_use]
pub fn snapshot(
    sys: &ClosedLoop,
    t: f64,
    y: &[f64],
    taus: &[[f64; 2]],
) -> (LeaderState, Vec<AgentSnapshot>) {
    let n = sys.len();
    let leader = sys.leader.state(t, y[n * STRIDE]);
    let agents = (0..n)
        .map(|i| {
            let plant = plant_state(y, i);
            let c = &sys.controllers[i];
            AgentSnapshot {
                plant,
                x: x_map::x_of(plant.q, y[i * STRIDE + PATH], c.x2_map(), c.model()),
                z: sys.plants[i].z(&plant),
                observer: observer_state(y, i),
                tau: taus[i],
            }
        })
        .collect();
    (leader, agents)
}
