//! The closed loop of the continuous mode: the [`Agents`] (n follower arms (eq. (equ01)) with
//! their controllers, the leader and the network) as one ODE (state layout:
//! [`crate::sim::layout`]), with the scratch space to evaluate every controller inside the
//! ODE's right-hand side and its analytic Jacobian ([`LoopJacobian`]).

use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use crate::integrate::jacobian::{Pattern, SparseJacobian};
use crate::integrate::OdeSystem;
use crate::sim::agents::{exchange, Agents, Scratch};
use crate::sim::controller::{ControlOutput, CorrectionRate, Message, Sensed};
use crate::sim::jacobian::PatternJacobian;
use crate::sim::layout;
use crate::sim::leader::{LeaderAt, LeaderState};
use crate::sim::scenario::Prepared;
use crate::sim::sparsity;

/// The continuous-mode closed loop: the agents and the scratch space of one evaluation of
/// every controller.
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    /// The agents.
    pub agents: Agents,
    /// The leader's quantities at the time of the last evaluation, reused when the next one
    /// is at the same time (RK4's two midpoint stages, DoPri5's last stage and the next
    /// step's first): only P₀ differs between them.
    leader_at: Option<LeaderAt>,
    messages: Vec<Message>,
    /// What each controller sensed at the instant being evaluated (a scratch buffer).
    sensed: Vec<Sensed>,
    /// Each controller's correction rates at the instant being evaluated (a scratch buffer).
    rates: Vec<CorrectionRate>,
    /// The analytic Jacobian in the pattern's order, made at its first use (only the stiff
    /// methods ask for it).
    jacobian: Option<Box<PatternJacobian>>,
    /// Set by another thread to stop the integration ([`OdeSystem::cancel_flag`]).
    cancel: Arc<AtomicBool>,
}

impl ClosedLoop {
    /// The closed loop of a prepared scenario.
    #[must_use]
    pub fn new(prepared: &Prepared) -> Self {
        Self::from_agents(Agents::new(prepared))
    }

    /// The closed loop of `agents`.
    #[must_use]
    pub fn from_agents(agents: Agents) -> Self {
        let n = agents.len();
        Self {
            agents,
            leader_at: None,
            messages: vec![Message::default(); n],
            sensed: vec![Sensed::default(); n],
            rates: vec![CorrectionRate::default(); n],
            jacobian: None,
            cancel: Arc::default(),
        }
    }

    /// This loop, its integration stopped once `cancel` is set (inside a step's work where
    /// the method looks at [`OdeSystem::cancel_flag`]).
    #[must_use]
    pub fn cancellable(self, cancel: Arc<AtomicBool>) -> Self {
        Self { cancel, ..self }
    }

    /// Number of followers.
    #[must_use]
    pub fn len(&self) -> usize {
        self.agents.len()
    }

    /// True without followers.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.agents.is_empty()
    }

    /// The leader's state at (t, y), through the `leader_at` memo.
    fn leader_state(&mut self, t: f64, y: &[f64]) -> LeaderState {
        let at = match self.leader_at {
            Some(at) if at.t == t => at,
            _ => *self.leader_at.insert(self.agents.leader.at(t)),
        };
        at.state(y[layout::leader_path_index(self.len())])
    }

    /// The torque applied to each follower at (t, y).
    pub fn torques(&mut self, t: f64, y: &[f64]) -> Vec<[f64; 2]> {
        let leader = self.leader_state(t, y);
        let leader = self.agents.leader_message(t, &leader);
        let mut taus = vec![[0.0; 2]; self.len()];
        let Self {
            agents,
            messages,
            sensed,
            rates,
            ..
        } = self;
        let mut scratch = Scratch {
            sensed,
            messages,
            rates,
        };
        outputs(agents, &mut scratch, y, &leader, |i, out| taus[i] = out.tau);
        taus
    }
}

impl OdeSystem for ClosedLoop {
    fn dim(&self) -> usize {
        layout::dim(self.len(), self.agents.blocks)
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let leader = self.leader_state(t, y);
        let Self {
            agents,
            messages,
            sensed,
            rates,
            ..
        } = self;
        let mut scratch = Scratch {
            sensed,
            messages,
            rates,
        };
        let message = agents.leader_message(t, &leader);
        outputs(agents, &mut scratch, y, &message, |i, out| {
            agents.follower_rates(y, dy, i, &out.tau, &out.observer_rate);
            agents.correction_rates(dy, i, out);
        });
        dy[layout::leader_path_index(agents.len())] = leader.path_rate;
    }

    fn cancel_flag(&self) -> Option<Arc<AtomicBool>> {
        Some(self.cancel.clone())
    }
}

/// The pattern from the graph ([`sparsity`]); the values from the analytic Jacobian
/// ([`PatternJacobian`]: the emitted per-follower blocks assembled by the chain rule, no
/// evaluation of f). It covers every closed loop of the continuous mode: the paper's, the
/// repaired and the heterogeneous design, with or without a model error, each with tanh, sat
/// and sign switching (the sampled mode is no ODE of this kind).
impl SparseJacobian for ClosedLoop {
    fn pattern(&self) -> Pattern {
        sparsity::pattern(&self.agents.network, self.agents.blocks)
    }

    fn jacobian(&mut self, t: f64, y: &[f64], values: &mut [f64]) {
        let Self {
            agents, jacobian, ..
        } = self;
        jacobian
            .get_or_insert_with(|| {
                let pattern = sparsity::pattern(&agents.network, agents.blocks);
                Box::new(PatternJacobian::new(agents, pattern))
            })
            .values(agents, t, y, values);
    }
}

/// Every controller's output at y of the continuous mode, given the leader's message.
fn outputs(
    agents: &Agents,
    scratch: &mut Scratch,
    y: &[f64],
    leader: &Message,
    each: impl FnMut(usize, &ControlOutput),
) {
    let n = agents.len();
    let states = |i| layout::controller_state(y, n, i, agents.blocks);
    let measure = |i| layout::continuous_measurement(y, i);
    exchange(agents, scratch, states, measure, leader, each);
}
