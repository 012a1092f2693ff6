//! The sampled-data mode: at t_k = k h every controller samples its positions (through a
//! [`PositionSensor`]), accumulates P, exchanges messages, computes u and τ, and advances its
//! observer over [t_k, t_k + h] by one RK4 step with x, u and q₂ held; the plant is
//! integrated by RK4 with step `dt` under the held τ (zero-order hold).
//!
//! With the repaired design ẇ_k is computed from the sampled angles and held: w is advanced
//! by h ẇ_k over the sample, and ẑ' = ẑ − ẇ_k is used at the sample (design doc §4). The
//! heterogeneous design's σ is advanced by h σ̇_k the same way, and its leader observer η by
//! one RK4 step of (hd-02) with the received η_j, η₀ held over the sample.
//!
//! [`SampledLoop`] owns the controllers' states, what they sensed and sent, and the held
//! torques; in the ODE state the observer (and correction) entries are frozen between
//! samples and written back at each sample's end, so the summary and the time series read
//! them as in the continuous mode.

use crate::integrate::rk4::Rk4;
use crate::integrate::{OdeSystem, Stats};
use crate::sim::agents::{exchange, Agents, Scratch};
use crate::sim::controller::{Controller, ControllerState, Message, NeighbourMessages, Sensed};
use crate::sim::correction::CorrectionRate;
use crate::sim::exosystem::{ExoState, MAX_STATES};
use crate::sim::layout;
use crate::sim::measurement::PositionSensor;
use crate::sim::observer::{observer_rate, ObserverGains, ObserverState};
use crate::sim::{vec2, x_map};

/// The sampled-data closed loop: the agents and the controllers' own state between samples.
#[derive(Debug, Clone)]
pub struct SampledLoop<'a> {
    agents: &'a Agents,
    sensor: PositionSensor,
    /// Each controller's state (observer, accumulated P).
    states: Vec<ControllerState>,
    messages: Vec<Message>,
    sensed: Vec<Sensed>,
    rates: Vec<CorrectionRate>,
    /// The torques held since the last sample.
    held: Vec<[f64; 2]>,
}

impl<'a> SampledLoop<'a> {
    /// The sampled loop of `agents` from the ODE state `y` (the observers' initial states).
    #[must_use]
    pub fn new(agents: &'a Agents, y: &[f64], sensor: PositionSensor) -> Self {
        let n = agents.len();
        Self {
            agents,
            sensor,
            states: (0..n)
                .map(|i| layout::controller_state(y, n, i, agents.blocks))
                .collect(),
            messages: vec![Message::default(); n],
            sensed: vec![Sensed::default(); n],
            rates: vec![CorrectionRate::default(); n],
            held: vec![[0.0; 2]; n],
        }
    }

    /// The controllers' step at the sample time `t`: sense, exchange, compute the torques to
    /// hold, advance every observer over `h` and every correction by h ẇ_k.
    fn sample(&mut self, t: f64, y: &[f64], h: f64) {
        let agents = self.agents;
        let mut measured = Vec::with_capacity(agents.len());
        for (i, st) in self.states.iter_mut().enumerate() {
            let m = self.sensor.sample(layout::plant_state(y, i).q);
            let c = &agents.controllers[i];
            match st.sampled_path {
                None => st.sampled_path = Some((x_map::path_from_rest(m.q, c.model()), m.q)),
                Some(_) => c.accumulate_path(st, &m),
            }
            measured.push(m);
        }
        let n = agents.len();
        let leader = agents.leader.state(t, y[layout::leader_path_index(n)]);
        let leader = agents.leader_message(t, &leader);
        let mut scratch = Scratch {
            sensed: &mut self.sensed,
            messages: &mut self.messages,
            rates: &mut self.rates,
        };
        let states = &self.states;
        let mut outs = Vec::with_capacity(n);
        exchange(
            agents,
            &mut scratch,
            |i| states[i],
            |i| measured[i],
            &leader,
            |_, out| outs.push(*out),
        );
        for (i, (c, out)) in agents.controllers.iter().zip(&outs).enumerate() {
            self.held[i] = out.tau;
            let inbox = agents.inbox(i, &leader, &self.messages);
            let st = &mut self.states[i];
            st.observer = advance_observer(c, &st.observer, &self.sensed[i], &out.u, h);
            st.correction = vec2::add_scaled(&st.correction, h, &out.correction_rate.w);
            if c.tracking().is_some() {
                st.sigma = vec2::add_scaled(&st.sigma, h, &out.correction_rate.sigma);
                st.eta = advance_leader_observer(c, st, &inbox, h);
            }
        }
    }

    /// Runs from 0 to `horizon` with sampling period `h` and plant step `dt`, calling
    /// `hook(t, y, held torques)` after every plant step. A horizon that is no multiple of h
    /// ends with a shorter last period (its plant steps as near dt as divide it), so nothing
    /// runs past the horizon.
    ///
    /// # Errors
    /// The hook's error.
    pub fn run<E>(
        &mut self,
        y: &mut [f64],
        horizon: f64,
        h: f64,
        dt: f64,
        mut hook: impl FnMut(f64, &[f64], &[[f64; 2]]) -> Result<(), E>,
    ) -> Result<Stats, E> {
        let samples = ((horizon / h) - 1e-9).ceil().max(1.0) as usize;
        let substeps = (h / dt).round().max(1.0) as usize;
        let n = self.agents.len();
        let blocks = self.agents.blocks;
        let mut stepper = Rk4::new(layout::dim(n, blocks));
        let mut stats = Stats::default();
        for k in 0..samples {
            let t = h * k as f64;
            let (period, steps, step) = match t + h > horizon * (1.0 + 1e-9) {
                true => {
                    let period = horizon - t;
                    let steps = (period / dt).round().max(1.0) as usize;
                    (period, steps, period / steps as f64)
                }
                false => (h, substeps, dt),
            };
            self.sample(t, y, period);
            let mut held = HeldTorques {
                agents: self.agents,
                taus: &self.held,
            };
            for j in 0..steps {
                stepper.step(&mut held, t + step * j as f64, y, step);
                stats.steps += 1;
                stats.rhs_evaluations += 4;
                if j + 1 == steps {
                    for (i, st) in self.states.iter().enumerate() {
                        layout::set_observer(y, i, &st.observer);
                        if blocks.corrected {
                            layout::set_correction(y, n, i, &st.correction);
                        }
                        if blocks.tracking > 0 {
                            layout::set_tracking(y, n, i, blocks, &st.sigma, &st.eta);
                        }
                    }
                }
                hook(t + step * (j + 1) as f64, y, &self.held)?;
            }
        }
        Ok(stats)
    }
}

/// The plant ODE between samples: every follower under its held torque, the observers and
/// corrections frozen (zero rate), the true path integrals and the leader's P₀ moving.
struct HeldTorques<'a> {
    agents: &'a Agents,
    taus: &'a [[f64; 2]],
}

impl OdeSystem for HeldTorques<'_> {
    fn dim(&self) -> usize {
        layout::dim(self.agents.len(), self.agents.blocks)
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        
        for (i, tau) in self.taus.iter().enumerate() {
            self.agents
                .follower_rates(y, dy, i, tau, &ObserverState::default());
            let frozen = crate::sim::controller::ControlOutput::frozen(tau);
            self.agents.correction_rates(dy, i, &frozen);
        }
        dy[layout::leader_path_index(self.agents.len())] = self.agents.leader.path_rate(t);
    }
}

/// The observer ODE (ob-03)/(ob-08) with x, u and the model terms at q₂ held, as a system
/// of dimension 4 (x̂, ẑ) for the RK4 stepper.
struct HeldObserver<'a> {
    sensed: &'a Sensed,
    u: &'a [f64; 2],
    gains: ObserverGains,
}

impl OdeSystem for HeldObserver<'_> {
    fn dim(&self) -> usize {
        4
    }

    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        let o = ObserverState {
            xhat: [y[0], y[1]],
            zhat: [y[2], y[3]],
        };
        let r = observer_rate(&o, &self.sensed.x, self.u, &self.sensed.terms, &self.gains);
        dy.copy_from_slice(&[r.xhat[0], r.xhat[1], r.zhat[0], r.zhat[1]]);
    }
}

/// The leader observer (hd-02) of one controller with its inbox's η_j, η₀ held, as a system
/// of dimension [`MAX_STATES`] for the RK4 stepper.
struct HeldLeaderObserver<'a> {
    controller: &'a Controller,
    state: ControllerState,
    inbox: &'a NeighbourMessages<'a>,
}

impl OdeSystem for HeldLeaderObserver<'_> {
    fn dim(&self) -> usize {
        MAX_STATES
    }

    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        self.state.eta.copy_from_slice(y);
        dy.copy_from_slice(&self.controller.leader_observer_rate(&self.state, self.inbox));
    }
}

/// One RK4 step of the leader observer over `h` with the received estimates held.
fn advance_leader_observer(
    controller: &Controller,
    state: &ControllerState,
    inbox: &NeighbourMessages,
    h: f64,
) -> ExoState {
    let mut sys = HeldLeaderObserver {
        controller,
        state: *state,
        inbox,
    };
    let mut eta = state.eta;
    Rk4::new(MAX_STATES).step(&mut sys, 0.0, &mut eta, h);
    eta
}

/// One RK4 step of the observer ODE over `h` (as sensed at the sample).
fn advance_observer(
    c: &Controller,
    obs: &ObserverState,
    sensed: &Sensed,
    u: &[f64; 2],
    h: f64,
) -> ObserverState {
    let mut sys = HeldObserver {
        sensed,
        u,
        gains: ObserverGains::from(c.gains()),
    };
    let mut y = [obs.xhat[0], obs.xhat[1], obs.zhat[0], obs.zhat[1]];
    Rk4::new(4).step(&mut sys, 0.0, &mut y, h);
    ObserverState {
        xhat: [y[0], y[1]],
        zhat: [y[2], y[3]],
    }
}
