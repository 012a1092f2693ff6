//! The sampled-data mode: at t_k = k h every controller samples its positions (through a
//! [`PositionSensor`]), accumulates P, exchanges messages, computes u and τ, and advances its
//! observer over [t_k, t_k + h] by one RK4 step with x, u and q₂ held; the plant is
//! integrated by RK4 with step `dt` under the held τ (zero-order hold). With each follower's
//! own period h_i and jitter ([`Clock`]) the loop is event-driven on the merged instants of
//! every follower: at an event only the followers whose instant it is sample and step (each
//! advancing its observer over its h_i), the others' torques and newest messages held. Every controller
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
use crate::sim::link::clock::{Clock, Events};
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
    /// Each follower's sample instants (`None`: every follower at k h).
    clocks: Option<Vec<Clock>>,
    /// How messages reach the controllers (`None`: every message arrives at once).
    delivery: D,
}

/// What the controllers received and gave at one event t (in the plain mode the sample t_k
/// of every follower): each follower's newest sample, its message stamped as the follower
/// crate stamps it (sender index, its sample number, its sample time): enough to replay any
/// follower's `elsync_follower::step` on the records of its own instants (those where its
/// message's send time is t).
#[derive(Debug, Clone, PartialEq)]
pub struct SampleRecord {
    /// t_k (s).
    pub t: f64,
    /// The leader's message.
    pub leader: Message,
    /// Each follower's newest measured angles (rad).
    pub measured: Vec<[f64; 2]>,
    /// Each follower's newest message.
    pub messages: Vec<Message>,
    /// Each follower's held torque (N m).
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
            clocks: None,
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
            clocks: self.clocks,
            delivery,
        }
    }

    /// How messages reach the controllers (a network's statistics so far).
    #[must_use]
    pub fn delivery(&self) -> &D {
        &self.delivery
    }

    /// The same loop with each follower sampling at its own instants ([`Clock`], in follower
    /// order) instead of k h.
    #[must_use]
    pub fn with_clocks(mut self, clocks: Vec<Clock>) -> Self {
        self.clocks = Some(clocks);
        self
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

    /// The step of the controllers `who` at their sample time `t` (event k of the run):
    /// sense, exchange (the others' newest messages held), compute the torques to hold,
    /// advance each one's observer over `periods[i]` and its correction by periods[i] ẇ_k.
    fn sample(&mut self, k: u64, t: f64, y: &[f64], who: &[usize], periods: &[f64]) {
        let agents = self.agents;
        let n = agents.len();
        let mut measured = vec![None; n];
        for &i in who {
            let st = &mut self.states[i];
            let q = self.sensor.sample(layout::plant_state(y, i).q);
            let path = st.accumulate_path(&agents.controllers[i].model().o, q);
            measured[i] = Some(Measurement { q, path });
        }
        let leader = agents.leader.state(t, y[layout::leader_path_index(n)]);
        let leader = agents.leader_message(t, &leader);
        self.delivery.begin(k, t);
        let mut scratch = Scratch {
            sensed: &mut self.sensed,
            messages: &mut self.messages,
            rates: &mut self.rates,
        };
        let states = &self.states;
        let mut outs = Vec::with_capacity(who.len());
        exchange_via(
            agents,
            &mut scratch,
            &mut self.delivery,
            |i| measured[i].is_some(),
            |i| ControllerState {
                observer: states[i].observer,
                correction: states[i].correction,
                tracking: states[i].tracking,
            },
            |i| {
                measured[i].unwrap_or(Measurement {
                    q: [0.0; 2],
                    path: 0.0,
                })
            },
            &leader,
            |i, out| outs.push((i, *out)),
        );
        self.delivery.commit(&leader, &self.messages);
        for (i, out) in &outs {
            let (i, c, h) = (*i, &agents.controllers[*i], periods[*i]);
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
        if let Some(log) = &mut self.log {
            log.push(SampleRecord {
                t,
                leader: leader.stamped(LEADER, k, t),
                measured: self.states.iter().map(|st| st.last_q).collect(),
                messages: (0..n)
                    .map(|i| {
                        let st = &self.states[i];
                        let k = st.samples.saturating_sub(1);
                        self.messages[i].stamped(i as u32, k, st.last_time)
                    })
                    .collect(),
                taus: self.held.clone(),
            });
        }
    }

    /// Runs from 0 to `horizon` with plant step `dt`, every follower sampling at its
    /// [`Clock`]'s instants (default: every period `h`), calling `hook(t, y, held torques)`
    /// after every plant step. The plant runs between consecutive events of the merged
    /// instants, in steps of dt where the interval is a whole number of them, else in equal
    /// steps as near dt as divide it. A follower advances its observer over its period, or
    /// up to the horizon if that comes first; the last interval ends at the horizon if the
    /// next instant would pass it, so nothing runs past the horizon.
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
        let n = self.agents.len();
        let blocks = self.agents.blocks;
        let clocks = self
            .clocks
            .clone()
            .unwrap_or_else(|| vec![Clock::regular(h); n]);
        let mut events = Events::new(&clocks, horizon);
        let late = |t: f64| t > horizon * (1.0 + 1e-9);
        let mut stepper = Rk4::new(layout::dim(n, blocks));
        let mut stats = Stats::default();
        let mut who = Vec::with_capacity(n);
        let mut periods = vec![0.0; n];
        let mut k = 0;
        while let Some(t) = events.next(&mut who) {
            for &i in &who {
                let h_i = clocks[i].period;
                periods[i] = if late(t + h_i) { horizon - t } else { h_i };
            }
            self.sample(k, t, y, &who, &periods);
            k += 1;
            let next = events.end();
            let (end, cut) = if late(next) {
                (horizon, true)
            } else {
                (next, false)
            };
            let (steps, step) = plant_steps(end - t, dt, cut);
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
                        if !(cut || events.due(i, end)) {
                            continue;
                        }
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

/// The plant's steps over an interval between events: steps of `dt` when it is a whole
/// number of them (to 10⁻⁹ relative) and not cut by the horizon, else equal steps as near
/// dt as divide it.
fn plant_steps(interval: f64, dt: f64, cut: bool) -> (usize, f64) {
    let ratio = interval / dt;
    let steps = ratio.round().max(1.0);
    match !cut && (ratio - ratio.round()).abs() <= 1e-9 * ratio {
        true => (steps as usize, dt),
        false => (steps as usize, interval / steps),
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
