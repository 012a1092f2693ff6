//! One follower's whole step at a sample t_k: [`step`] takes the measured angles, the latest
//! message of each in-neighbour and of the leader, returns the torque to hold until the next
//! sample and the message to send, and advances the follower's [`State`] by one period.

use crate::controller::Law;
use crate::design::Tracking;
use crate::message::{Message, LEADER};
use crate::model;
use crate::observer::ObserverState;

/// Flag of [`Output::flags`]: this was the first sample (P initialised from rest, the
/// observer as initialised).
pub const FIRST_SAMPLE: u32 = 1;
/// Flag: some in-neighbour's message was sent more than [`Params::max_age`] before t_k (its
/// last values were used all the same).
pub const STALE_NEIGHBOUR: u32 = 2;
/// Flag: the leader's message was sent more than [`Params::max_age`] before t_k (used all the
/// same), with b_i > 0.
pub const STALE_LEADER: u32 = 4;

/// Follower i's constants: its law, who it listens to with which weights, its period.
/// `N` is its in-degree (the number of in-neighbours among the followers).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params<const N: usize> {
    /// The model, gains, switching and design.
    pub law: Law,
    /// Its own index (the `sender` of its messages).
    pub id: u32,
    /// The sender index of each in-neighbour, in the order of `weights` and of the inbox.
    pub neighbours: [u32; N],
    /// a_ij of each in-neighbour (cd-03).
    pub weights: [f64; N],
    /// b_i; the leader's message is read only when b_i > 0.
    pub leader_weight: f64,
    /// The sampling period h (s): the observer and w are advanced over h at every step.
    pub period: f64,
    /// A received message older than this at t_k (s) raises a stale flag.
    pub max_age: f64,
}

/// The follower's state between samples (caller-allocated; [`State::new`] before the first
/// step).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// (x̂ᵢ, ẑᵢ) of (ob-03)/(ob-08).
    pub observer: ObserverState,
    /// w_i of (rp-01), zero in the paper's design.
    pub correction: [f64; 2],
    /// σ_i and η_i of the heterogeneous design, zero in the others.
    pub tracking: Tracking,
    /// The accumulated path integral P = ∫ M₁₁(q₂) dq₁.
    pub path: f64,
    /// The previous sample's q (rad).
    pub last_q: [f64; 2],
    /// The previous sample's time (s).
    pub last_time: f64,
    /// The number of samples taken.
    pub samples: u64,
}

impl State {
    /// The state before the first sample, with the observer's initial value.
    #[must_use]
    pub fn new(observer: ObserverState) -> Self {
        Self {
            observer,
            correction: [0.0; 2],
            tracking: Tracking::default(),
            path: 0.0,
            last_q: [0.0; 2],
            last_time: 0.0,
            samples: 0,
        }
    }

    /// P at the sample q: P = M₁₁(q₂) q₁ at the first sample (the path from rest), then
    /// P ← P + ½(M₁₁(q₂ₖ₋₁) + M₁₁(q₂ₖ))(q₁ₖ − q₁ₖ₋₁) (see `elsync::sim::measurement`).
    pub fn accumulate_path(&mut self, o: &[f64; 5], q: [f64; 2]) -> f64 {
        self.path = match self.samples {
            0 => model::path_from_rest(q, o),
            _ => self.path + model::path_increment(self.last_q, q, o),
        };
        self.last_q = q;
        self.path
    }

    fn is_finite(&self) -> bool {
        let o = &self.observer;
        [
            o.xhat,
            o.zhat,
            self.correction,
            self.last_q,
            self.tracking.sigma,
            self.tracking.disturbance,
        ]
        .iter()
        .flatten()
        .chain(&self.tracking.eta)
        .chain([self.tracking.leader_path, self.path, self.last_time].iter())
        .all(|v| v.is_finite())
    }
}

/// What one step gives the robot.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Output {
    /// τ_i (N m) to apply and hold until the next sample.
    pub tau: [f64; 2],
    /// The message to send to the out-neighbours, stamped (id, sample number, t_k).
    pub message: Message,
    /// [`FIRST_SAMPLE`], [`STALE_NEIGHBOUR`], [`STALE_LEADER`], or-ed.
    pub flags: u32,
}

/// Why a step was refused (the state is left as it was).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepError {
    /// t_k or a measured angle is NaN or infinite.
    NonFiniteMeasurement,
    /// t_k is not after the previous sample's time.
    TimeNotIncreasing,
    /// Inbox slot `slot` (N for the leader) holds a non-finite number.
    NonFiniteMessage {
        /// The slot.
        slot: u32,
    },
    /// Inbox slot `slot` (N for the leader) is from another sender than `Params::neighbours`
    /// (or [`LEADER`]) says.
    WrongSender {
        /// The slot.
        slot: u32,
    },
    /// The torque or the next state would not be finite (the loop has diverged).
    NonFiniteOutput,
}

impl StepError {
    /// A negative integer per kind, for the C interface (−1 … −5, in declaration order).
    #[must_use]
    pub fn code(&self) -> i32 {
        match self {
            Self::NonFiniteMeasurement => -1,
            Self::TimeNotIncreasing => -2,
            Self::NonFiniteMessage { .. } => -3,
            Self::WrongSender { .. } => -4,
            Self::NonFiniteOutput => -5,
        }
    }
}

/// Follower i's step at the sample t_k (s): `q` its measured angles (rad), `inbox[j]` the
/// latest message of in-neighbour `params.neighbours[j]`, `leader` the leader's (read when
/// b_i > 0). Senses x, accumulates P, computes ẇ_i, its message, u_i and τ_i = u_i + G(q)
/// (eq_r2_in), then advances the observer by one RK4 step over h and w by h ẇ_i. In the
/// heterogeneous design's local position loop the law and ẇ_i read the follower's virtual
/// leader instead of the messages (hd-12), which then feed only its leader observer.
///
/// # Errors
/// [`StepError`]: a non-finite input, a time that does not increase, a message from the wrong
/// sender, a non-finite result; `state` is then unchanged.
pub fn step<const N: usize>(
    state: &mut State,
    params: &Params<N>,
    t_k: f64,
    q: [f64; 2],
    inbox: &[Message; N],
    leader: &Message,
) -> Result<Output, StepError> {
    check_inputs(state, params, t_k, q, inbox, leader)?;
    let law = &params.law;
    let leader = (params.leader_weight > 0.0).then_some((params.leader_weight, leader));
    let senders = || params.weights.iter().copied().zip(inbox).chain(leader);
    let mut next = *state;
    let sensed = law.sense(next.accumulate_path(&law.model.o, q), q);
    let rate = law.correction_rate(&sensed, senders().map(|(w, m)| (w, m.q)), &next.tracking);
    let message = law
        .message(
            &next.observer,
            &next.correction,
            &sensed,
            &rate.w,
            &next.tracking.eta,
        )
        .stamped(params.id, state.samples, t_k);
    let out = law.output(
        &next.observer,
        &sensed,
        &message,
        &rate,
        &next.tracking,
        senders(),
    );
    if law.design.tracks_leader() {
        next.tracking = law.advance_tracking(&next.tracking, &out, senders(), params.period);
    }
    (next.observer, next.correction) = law.advance(
        &next.observer,
        &next.correction,
        &sensed,
        &out,
        params.period,
    );
    next.last_time = t_k;
    next.samples += 1;
    if !(out.tau.iter().all(|v| v.is_finite()) && next.is_finite()) {
        return Err(StepError::NonFiniteOutput);
    }
    let stale = |m: &Message| m.send_time < t_k - params.max_age;
    let flags = [
        (state.samples == 0, FIRST_SAMPLE),
        (inbox.iter().any(stale), STALE_NEIGHBOUR),
        (leader.is_some_and(|(_, m)| stale(m)), STALE_LEADER),
    ]
    .iter()
    .filter(|(on, _)| *on)
    .fold(0, |f, (_, bit)| f | bit);
    *state = next;
    Ok(Output {
        tau: out.tau,
        message,
        flags,
    })
}

fn check_inputs<const N: usize>(
    state: &State,
    params: &Params<N>,
    t_k: f64,
    q: [f64; 2],
    inbox: &[Message; N],
    leader: &Message,
) -> Result<(), StepError> {
    if !(t_k.is_finite() && q.iter().all(|v| v.is_finite())) {
        return Err(StepError::NonFiniteMeasurement);
    }
    if state.samples > 0 && t_k <= state.last_time {
        return Err(StepError::TimeNotIncreasing);
    }
    let expected = params.neighbours.iter().copied().chain([LEADER]);
    let read = inbox
        .iter()
        .chain((params.leader_weight > 0.0).then_some(leader));
    for (slot, (m, sender)) in read.zip(expected).enumerate() {
        let slot = slot as u32;
        if m.sender != sender {
            return Err(StepError::WrongSender { slot });
        }
        if !m.is_finite() {
            return Err(StepError::NonFiniteMessage { slot });
        }
    }
    Ok(())
}
