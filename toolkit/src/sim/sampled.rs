//! The sampled-data mode: at t_k = k h every controller samples its positions (through a
//! [`PositionSensor`]), accumulates P, exchanges messages, computes u and τ, and advances its
//! observer over [t_k, t_k + h] by one RK4 step with x, u and q₂ held; the plant is
//! integrated by RK4 with step `dt` under the held τ (zero-order hold). Every controller
//! step is the follower crate's code ([`elsync_follower`]: its [`State`], its `Law`'s phases
//! in the order of `elsync_follower::step`, each phase for every follower before the next).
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

use elsync_follower::message::LEADER;
use elsync_follower::State;

use crate::integrate::rk4::Rk4;
use crate::integrate::{OdeSystem, Stats};
use crate::sim::agents::{exchange_via, Agents, Delivery, Scratch};
use crate::sim::controller::{ControlOutput, ControllerState, CorrectionRate, Message, Sensed};
use crate::sim::layout;
use crate::sim::link::Links;
use crate::sim::measurement::{Measurement, PositionSensor};
use crate::sim::observer::ObserverState;

/// The sampled-data closed loop: the agents and the controllers' own state between samples,
/// and how messages reach the controllers (`D`: a [`Links`] network or at once).
#[derive(Debug, Clone)]
pub struct SampledLoop<'a, D = Option<Links>> {
    agents: &'a Agents,
    sensor: PositionSensor,
    /// Each controller's state (observer, correction, accumulated P).
    states: Vec<State>,
    messages: Vec<Message>,
    sensed: Vec<Sensed>,
    rates: Vec<CorrectionRate>,
    /// The torques held since the last sample.
    held: Vec<[f64; 2]>,
    /// Every sample's controller inputs and outputs, when recording.
    log: Option<Vec<SampleRecord>>,
    /// How messages reach the controllers (`None`: every message arrives at once).
    delivery: D,
}

/// What the controllers received and gave at one sample t_k, messages stamped as the follower
/// crate stamps them (sender index, sample number k, t_k): enough to replay any follower's
/// `elsync_follower::step` on it.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleRecord {
    /// t_k (s).
    pub t: f64,
    /// The leader's message.
    pub leader: Message,
    /// Each follower's measured angles (rad).
    pub measured: Vec<[f64; 2]>,
    /// Each follower's message.
    pub messages: Vec<Message>,
    /// Each follower's torque (N m).
    pub taus: Vec<[f64; 2]>,
}

impl<'a> SampledLoop<'a> {
    /// The sampled loop of `agents` from the ODE state `y` (the observers' initial states),
    /// every message arriving at once.
    #[must_use]
    pub fn new(agents: &'a Agents, y: &[f64], sensor: PositionSensor) -> Self {
        let n = agents.len();
        Self {
            agents,
            sensor,
            states: (0..n)
                .map(|i| {
                    let c = layout::controller_state(y, n, i, agents.blocks);
                    State {
                        correction: c.correction,
                        tracking: c.tracking,
                        ..State::new(c.observer)
                    }
                })
                .collect(),
            messages: vec![Message::default(); n],
            sensed: vec![Sensed::default(); n],
            rates: vec![CorrectionRate::default(); n],
            held: vec![[0.0; 2]; n],
            log: None,
            delivery: None,
        }
    }

    /// The same loop with the messages carried by `links` ([`crate::sim::link`]).
    #[must_use]
    pub fn with_links(self, links: Links) -> Self {
        self.with_delivery(Some(links))
    }
}

impl<'a, D: Delivery> SampledLoop<'a, D> {
    /// The same loop with its messages delivered by `delivery`.
    #[must_use]
    pub fn with_delivery<E: Delivery>(self, delivery: E) -> SampledLoop<'a, E> {
        SampledLoop {
            agents: self.agents,
            sensor: self.sensor,
            states: self.states,
            messages: self.messages,
            sensed: self.sensed,
            rates: self.rates,
            held: self.held,
            log: self.log,
            delivery,
        }
    }

    /// How messages reach the controllers (a network's statistics so far).
    #[must_use]
    pub fn delivery(&self) -> &D {
        &self.delivery
    }

    /// The same loop keeping a [`SampleRecord`] of every sample ([`SampledLoop::records`]).
    #[must_use]
    pub fn recording(mut self) -> Self {
        self.log = Some(Vec::new());
        self
    }

    /// The samples recorded so far (empty unless [`SampledLoop::recording`]).
    #[must_use]
    pub fn records(&self) -> &[SampleRecord] {
        self.log.as_deref().unwrap_or_default()
    }

    /// The controllers' step at the sample time `t`: sense, exchange, compute the torques to
    /// hold, advance every observer over `h` and every correction by h ẇ_k.
    fn sample(&mut self, t: f64, y: &[f64], h: f64) {
        let agents = self.agents;
        let measured: Vec<Measurement> = self
            .states
            .iter_mut()
            .enumerate()
            .map(|(i, st)| {
                let q = self.sensor.sample(layout::plant_state(y, i).q);
                let path = st.accumulate_path(&agents.controllers[i].model().o, q);
                Measurement { q, path }
            })
            .collect();
        let n = agents.len();
        let leader = agents.leader.state(t, y[layout::leader_path_index(n)]);
        let leader = agents.leader_message(t, &leader);
        let k = self.states.first().map_or(0, |st| st.samples);
        self.delivery.begin(k, t);
        let mut scratch = Scratch {
            sensed: &mut self.sensed,
            messages: &mut self.messages,
            rates: &mut self.rates,
        };
        let states = &self.states;
        let mut outs = Vec::with_capacity(n);
        exchange_via(
            agents,
            &mut scratch,
            &mut self.delivery,
            |i| ControllerState {
                observer: states[i].observer,
                correction: states[i].correction,
                tracking: states[i].tracking,
            },
            |i| measured[i],
            &leader,
            |_, out| outs.push(*out),
        );
        self.delivery.commit(&leader, &self.messages);
        if let Some(log) = &mut self.log {
            log.push(SampleRecord {
                t,
                leader: leader.stamped(LEADER, k, t),
                measured: measured.iter().map(|m| m.q).collect(),
                messages: (0..n)
                    .map(|i| self.messages[i].stamped(i as u32, k, t))
                    .collect(),
                taus: outs.iter().map(|o| o.tau).collect(),
            });
        }
        for (i, (c, out)) in agents.controllers.iter().zip(&outs).enumerate() {
            self.held[i] = out.tau;
            let st = &mut self.states[i];
            if c.tracking().is_some() {
                let inbox = self.delivery.inbox(agents, i, &leader, &self.messages);
                st.tracking = c
                    .law()
                    .advance_tracking(&st.tracking, out, inbox.senders(), h);
            }
            (st.observer, st.correction) =
                c.law()
                    .advance(&st.observer, &st.correction, &self.sensed[i], out, h);
            st.last_time = t;
            st.samples += 1;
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
                            layout::set_tracking(y, n, i, blocks, &st.tracking);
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
            self.agents
                .correction_rates(dy, i, &ControlOutput::frozen(tau));
        }
        dy[layout::leader_path_index(self.agents.len())] = self.agents.leader.path_rate(t);
    }
}
