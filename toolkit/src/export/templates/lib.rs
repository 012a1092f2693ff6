//! Follower `@ID@`'s controller, exported by `elsync export` (see README.md): the follower
//! crate's step (in `follower/`, the code elsync's simulator runs) with this follower's
//! constants ([`params`]), and a C interface ([`ffi`], include/elsync_follower.h).

#![no_std]

pub mod ffi;
pub mod params;

pub use elsync_follower::message::{self, Message};
pub use elsync_follower::step::{FIRST_SAMPLE, STALE_LEADER, STALE_NEIGHBOUR};
pub use elsync_follower::{Output, State, StepError, MAX_STATES};
pub use params::{INITIAL, IN_DEGREE, PARAMS};

/// The state before the first sample (the observer as the simulator starts it).
#[must_use]
pub fn initial_state() -> State {
    State::new(INITIAL)
}

/// The step at the sample time `t_k` (s): `q` the measured joint angles (rad), `inbox[j]` the
/// latest message of in-neighbour `PARAMS.neighbours[j]`, `leader` the leader's latest (read
/// when b_i > 0). Returns the torque (N m) to hold until the next sample and the message to
/// send.
///
/// # Errors
/// [`StepError`]; the state is then unchanged.
pub fn step(
    state: &mut State,
    t_k: f64,
    q: [f64; 2],
    inbox: &[Message; IN_DEGREE],
    leader: &Message,
) -> Result<Output, StepError> {
    elsync_follower::step(state, &PARAMS, t_k, q, inbox, leader)
}
