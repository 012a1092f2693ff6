//! The agents of a closed loop, shared by both modes: follower arms (eq. (equ01)) and their
//! controllers, the leader and the network ([`Agents`]), and one instant's exchange of
//! messages between the controllers ([`exchange`]), which the continuous loop's rhs, its
//! Jacobian and the sampled mode all make.

use std::collections::HashMap;

use crate::sim::controller::{
    ControlOutput, Controller, ControllerState, CorrectionRate, LeaderTracking, Message,
    NeighbourMessages, PositionLoop, Sensed, Tracking,
};
use crate::sim::layout::{self, Blocks};
use crate::sim::leader::{Leader, LeaderState};
use crate::sim::measurement::Measurement;
use crate::sim::network::Network;
use crate::sim::observer::ObserverState;
use crate::sim::plant::{Plant, PlantState};
use crate::sim::scenario::{Initial, Prepared};
use crate::sim::snapshot::{AgentSnapshot, TrackingSnapshot};
use crate::sim::x_map::{self, X2Map};

/// Followers (plants and controllers), the leader and the graph: the parts of a closed loop
/// that both modes share.
#[derive(Debug, Clone)]
pub struct Agents {
    /// Follower arms, in graph order.
    pub plants: Vec<Plant>,
    /// Their controllers.
    pub controllers: Vec<Controller>,
    /// Who receives whom.
    pub network: Network,
    /// The leader.
    pub leader: Leader,
    /// The blocks the design adds to the ODE state: the correction block (repaired and
    /// heterogeneous designs) and the tracking block (heterogeneous design).
    pub blocks: Blocks,
}

impl Agents {
    /// The agents of a prepared scenario.
    #[must_use]
    pub fn new(prepared: &Prepared) -> Self {
        let (scenario, checked) = (prepared.scenario(), prepared.checked());
        // One x₂ map per distinct robot (keyed by the bits of O and g).
        let mut maps: HashMap<[u64; 6], X2Map> = HashMap::new();
        let tracking = prepared.tracking();
        let leader = Leader::new(checked.leader_model, scenario.leader.trajectory.clone());
        let controllers = checked
            .controller_models
            .iter()
            .map(|m| {
                let key = [m.o[0], m.o[1], m.o[2], m.o[3], m.o[4], m.g].map(f64::to_bits);
                let map = maps.entry(key).or_insert_with(|| X2Map::new(m)).clone();
                let c = Controller::with_map(*m, map, scenario.gains, scenario.switching);
                let c = match prepared.correction() {
                    Some(correction) => c.with_correction(correction),
                    None => c,
                };
                match tracking {
                    Some(t) => c.with_tracking(LeaderTracking {
                        exosystem: t.exosystem,
                        mu: t.mu,
                        leader_model: checked.leader_model,
                        ko3: t.ko3.unwrap_or(0.0),
                        position_loop: t.position_loop,
                        leader_x2: *leader.x2_map().series(),
                    }),
                    None => c,
                }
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
            leader,
            blocks: match tracking {
                Some(t) => Blocks::heterogeneous(
                    t.exosystem.dim(),
                    t.ko3.is_some(),
                    t.position_loop == PositionLoop::Local,
                ),
                None => Blocks {
                    corrected: prepared.correction().is_some(),
                    ..Blocks::default()
                },
            },
        }
    }

    /// What the leader sends at `t` from its `state`: (x₀, z₀, q₀) and, in the heterogeneous
    /// design, its exosystem state η₀(t) (hd-01).
    #[must_use]
    pub fn leader_message(&self, t: f64, state: &LeaderState) -> Message {
        let mut message = state.message();
        if self.blocks.tracking > 0 {
            message.eta = crate::sim::exosystem::leader_state(&self.leader.trajectory, t);
        }
        message
    }

    /// Writes follower i's correction and tracking rates from its output into `dy` (nothing
    /// in the paper's design).
    pub fn correction_rates(&self, dy: &mut [f64], i: usize, out: &ControlOutput) {
        let n = self.len();
        if self.blocks.corrected {
            layout::set_correction(dy, n, i, &out.correction_rate.w);
        }
        if self.blocks.tracking > 0 {
            let rates = Tracking {
                sigma: out.correction_rate.sigma,
                eta: out.eta_rate,
                disturbance: out.disturbance_rate,
                leader_path: out.leader_path_rate,
            };
            layout::set_tracking(dy, n, i, self.blocks, &rates);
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

    /// Follower i's inbox: the leader's message if b_i > 0 and its in-neighbours' messages.
    #[must_use]
    pub fn inbox<'a>(
        &'a self,
        i: usize,
        leader: &'a Message,
        messages: &'a [Message],
    ) -> NeighbourMessages<'a> {
        let b = self.network.leader_weight(i);
        NeighbourMessages {
            leader: (b > 0.0).then_some((b, leader)),
            edges: self.network.in_edges(i),
            messages,
        }
    }

    /// Writes follower i's rates into `dy`: the plant under torque `tau`, the observer's
    /// rate `obs` (zero when the observer is not part of the ODE) and dP/dt = M̂₁₁(q₂) q̇₁ of
    /// the controller's model of its arm (the plant's own when the controller knows it
    /// exactly).
    pub fn follower_rates(
        &self,
        y: &[f64],
        dy: &mut [f64],
        i: usize,
        tau: &[f64; 2],
        obs: &ObserverState,
    ) {
        let ps = layout::plant_state(y, i);
        let r = self.plants[i].rates(&ps, tau);
        let model = self.controllers[i].model();
        let path_rate = match *model == self.plants[i].model {
            true => r.path_rate,
            false => x_map::m11(ps.q[1], model) * ps.qd[0],
        };
        layout::set_follower(
            dy,
            i,
            &PlantState {
                q: ps.qd,
                qd: r.qdd,
            },
            obs,
            path_rate,
        );
    }

    /// The initial ODE state of a prepared scenario (see [`crate::sim::scenario`] for the
    /// conventions).
    #[must_use]
    pub fn initial_state(&self, prepared: &Prepared) -> Vec<f64> {
        let (scenario, ids) = (prepared.scenario(), &prepared.checked().ids);
        let n = self.len();
        let mut y = vec![0.0; layout::dim(n, self.blocks)];
        let draws = random_x_draws(&scenario.initial, ids);
        for (i, c) in self.controllers.iter().enumerate() {
            let (q, qd, observer) = match &scenario.initial {
                Initial::RandomX { scale, .. } => {
                    let x0 = [scale * draws[i][0], scale * draws[i][1]];
                    let q = x_map::q_from_x(x0, c.x2_map(), c.model());
                    (q, [0.0; 2], ObserverState::default())
                }
                Initial::Explicit { agents } => {
                    let a = &agents[&ids[i]];
                    let path = x_map::path_from_rest(a.q, c.model());
                    let x = x_map::x_of(a.q, path, c.x2_map(), c.model());
                    let xhat = a.xhat.unwrap_or(x);
                    (a.q, a.qd, ObserverState { xhat, zhat: a.zhat })
                }
            };
            let path = x_map::path_from_rest(q, c.model());
            layout::set_follower(&mut y, i, &PlantState { q, qd }, &observer, path);
        }
        y[layout::leader_path_index(n)] = self.leader.initial_path();
        y
    }

    /// The leader's and every follower's true quantities at (t, y) under torques `taus`.
    #[must_use]
    pub fn snapshot(
        &self,
        t: f64,
        y: &[f64],
        taus: &[[f64; 2]],
    ) -> (LeaderState, Vec<AgentSnapshot>) {
        let n = self.len();
        let leader = self.leader.state(t, y[layout::leader_path_index(n)]);
        let agents = (0..n)
            .map(|i| {
                let plant = layout::plant_state(y, i);
                let c = &self.controllers[i];
                let tracking = c.tracking().map(|t| {
                    let state = layout::tracking(y, n, i, self.blocks);
                    TrackingSnapshot {
                        sigma: state.sigma,
                        leader_estimate: t.exosystem.motion(&state.eta).q,
                    }
                });
                AgentSnapshot {
                    plant,
                    x: x_map::x_of(plant.q, layout::path(y, i), c.x2_map(), c.model()),
                    z: Plant { model: *c.model() }.z(&plant),
                    observer: layout::observer_state(y, i),
                    tau: taus[i],
                    correction: layout::correction(y, n, i),
                    tracking,
                }
            })
            .collect();
        (leader, agents)
    }
}

/// Two uniform draws on [−1, 1] (MATLAB's `rands`) per follower from the initial condition's
/// seed, taken in the followers' id order (integer ids by value, then the others by text), not
/// in the order the graph lists them: a follower's random initial x does not depend on how the
/// followers are listed. (The paper's example lists its followers in id order.)
fn random_x_draws(initial: &Initial, ids: &[String]) -> Vec<[f64; 2]> {
    use rand::{Rng, SeedableRng};
    let seed = match initial {
        Initial::RandomX { seed, .. } => *seed,
        Initial::Explicit { .. } => return vec![[0.0; 2]; ids.len()],
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut order: Vec<usize> = (0..ids.len()).collect();
    order.sort_by_cached_key(|&i| {
        (
            ids[i].parse::<u64>().map_err(|_| ids[i].clone()),
            ids[i].clone(),
        )
    });
    let mut draws = vec![[0.0; 2]; ids.len()];
    for i in order {
        draws[i] = [rng.random_range(-1.0..=1.0), rng.random_range(-1.0..=1.0)];
    }
    draws
}

/// The per-instant buffers of one evaluation of every controller.
pub(crate) struct Scratch<'a> {
    /// What each controller sensed.
    pub(crate) sensed: &'a mut [Sensed],
    /// What each sends.
    pub(crate) messages: &'a mut [Message],
    /// Each follower's correction rates (ẇ_i of rp-02 and what goes with it).
    pub(crate) rates: &'a mut [CorrectionRate],
}

/// How the messages of one instant reach their receivers. [`AtOnce`]: every receiver reads
/// every sender's message of this instant (the paper's assumption, both modes); the sampled
/// mode's network layer (`sim::link::Links`) delivers delayed, lost and quantised
/// copies instead. The sampled loop calls, at every sample k, `begin`, then the exchange
/// calls `update` twice and `inbox` per receiver, then the loop calls `commit`.
pub trait Delivery {
    /// Sample k at t_k (s) begins.
    fn begin(&mut self, _k: u64, _t: f64) {}

    /// Follower i's inbox, given every sender's message of this instant as it stands
    /// (`messages`: after [`Delivery::update`]) and the leader's.
    fn inbox<'a>(
        &'a self,
        agents: &'a Agents,
        i: usize,
        leader: &'a Message,
        messages: &'a [Message],
    ) -> NeighbourMessages<'a>;

    /// The senders' messages of this instant have changed: called once their angles are
    /// set, and once they are complete.
    fn update(&mut self, _leader: &Message, _messages: &[Message]) {}

    /// The sample's messages are complete and its controllers have run.
    fn commit(&mut self, _leader: &Message, _messages: &[Message]) {}
}

/// Every message arrives at the instant it is sent, unchanged.
#[derive(Debug, Clone, Copy, Default)]
pub struct AtOnce;

impl Delivery for AtOnce {
    fn inbox<'a>(
        &'a self,
        agents: &'a Agents,
        i: usize,
        leader: &'a Message,
        messages: &'a [Message],
    ) -> NeighbourMessages<'a> {
        agents.inbox(i, leader, messages)
    }
}

/// The messages of one instant, for controllers in `states`, delivered at once
/// ([`send_messages_via`] with [`AtOnce`]).
pub(crate) fn send_messages(
    agents: &Agents,
    scratch: &mut Scratch,
    states: &impl Fn(usize) -> ControllerState,
    measure: impl Fn(usize) -> Measurement,
    leader: &Message,
) {
    send_messages_via(
        agents,
        scratch,
        &mut AtOnce,
        |_| true,
        states,
        measure,
        leader,
    );
}

/// The messages of one instant, for controllers in `states`: every controller senses
/// (`measure(i)`) and sends its angles; every controller computes ẇ_i from the received
/// angles (rp-03); every controller sends (x', ẑ', q) (rp-01, rp-04). `scratch` then holds
/// what each sensed, its ẇ_i and its message; `delivery` says what each receiver reads.
/// Only the controllers for which `active(i)` holds take part; the others' entries of
/// `scratch` (their newest message) are left as they were.
pub(crate) fn send_messages_via(
    agents: &Agents,
    scratch: &mut Scratch,
    delivery: &mut impl Delivery,
    active: impl Fn(usize) -> bool + Copy,
    states: &impl Fn(usize) -> ControllerState,
    measure: impl Fn(usize) -> Measurement,
    leader: &Message,
) {
    let Scratch {
        sensed,
        messages,
        rates,
    } = scratch;
    let taking_part = || {
        agents
            .controllers
            .iter()
            .enumerate()
            .filter(move |(i, _)| active(*i))
    };
    for (i, c) in taking_part() {
        sensed[i] = c.sense(&measure(i));
        messages[i].q = sensed[i].q;
    }
    delivery.update(leader, messages);
    for (i, c) in taking_part() {
        let inbox = delivery.inbox(agents, i, leader, messages);
        rates[i] = c.correction_rate(&states(i), &sensed[i], &inbox);
    }
    for (i, c) in taking_part() {
        messages[i] = c.message(&states(i), &sensed[i], &rates[i].w);
    }
    delivery.update(leader, messages);
}

/// The exchange of one instant ([`send_messages`]); then `each` receives every controller's
/// output in graph order.
pub(crate) fn exchange(
    agents: &Agents,
    scratch: &mut Scratch,
    states: impl Fn(usize) -> ControllerState,
    measure: impl Fn(usize) -> Measurement,
    leader: &Message,
    each: impl FnMut(usize, &ControlOutput),
) {
    exchange_via(
        agents,
        scratch,
        &mut AtOnce,
        |_| true,
        states,
        measure,
        leader,
        each,
    );
}

/// The exchange of one instant through `delivery` among the controllers for which
/// `active(i)` holds ([`send_messages_via`]); then `each` receives each of their outputs in
/// graph order.
#[allow(clippy::too_many_arguments)]
pub(crate) fn exchange_via(
    agents: &Agents,
    scratch: &mut Scratch,
    delivery: &mut impl Delivery,
    active: impl Fn(usize) -> bool + Copy,
    states: impl Fn(usize) -> ControllerState,
    measure: impl Fn(usize) -> Measurement,
    leader: &Message,
    mut each: impl FnMut(usize, &ControlOutput),
) {
    send_messages_via(agents, scratch, delivery, active, &states, measure, leader);
    for (i, c) in agents
        .controllers
        .iter()
        .enumerate()
        .filter(|(i, _)| active(*i))
    {
        let inbox = delivery.inbox(agents, i, leader, scratch.messages);
        let out = c.output(&states(i), &scratch.sensed[i], &scratch.rates[i], &inbox);
        each(i, &out);
    }
}
