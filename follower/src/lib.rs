//! One follower's controller at a sample, as it runs on a robot and in elsync's simulator:
//! `#![no_std]`, allocation-free, every number in caller-owned `#[repr(C)]` structs.
//!
//! **Per sample** call [`step`] with the measured joint angles, the latest message of each
//! in-neighbour and of the leader; it returns the torque to hold until the next sample and
//! the message to send ([`Message`], a fixed 72-byte layout), and advances the [`State`]
//! (observer (ob-03)/(ob-08) by one RK4 step over h, the repaired design's correction w by
//! h ẇ). [`Params`] holds the follower's constants: its [`Law`] (arm model, gains,
//! switching, [`Design`]) and its in-edges.
//!
//! **Modules**, in the order of the data: [`model`] (O, g, the x₂ series [`x2`], the path
//! integral), [`generated`] (the model functions emitted from CasADi, through the [`math`]
//! shim), [`observer`], [`law`] (cd-03), (cd-04), (eq_r2_in), [`design`] (what a design adds
//! to the law; [`exosystem`], [`feedforward`] and [`virtual_leader`], the heterogeneous design's
//! leader observer, mismatch feed-forward and local position loop), [`message`], [`controller`]
//! (one instant's phases), [`step`].
//!
//! **Math.** With the `std` feature (default) every function of a real is std's, so the
//! toolkit's simulation gives the same bits as before this crate existed; without it libm's
//! (`cargo build -p elsync-follower --no-default-features`).
//!
//! **Adding a design**: a variant of [`Design`] with its constants (e.g. the exosystem S of a
//! distributed leader observer), its contribution to the law in the `Design` methods (a new
//! method beside [`Design::correction_rate`], such as a feed-forward term added to u in
//! [`Law::output`]), its state in [`State`] (e.g. η_i) advanced in [`Law::advance`], and, if
//! neighbours must send more (η_j), fields in [`Message`] with a new [`message::LAYOUT`].

#![no_std]

#[cfg(feature = "std")]
extern crate std;

pub mod controller;
pub mod design;
pub mod exosystem;
pub mod feedforward;
pub mod generated;
pub mod law;
pub mod math;
pub mod message;
pub mod model;
pub mod observer;
pub mod rk4;
pub mod step;
pub mod vec2;
pub mod virtual_leader;
pub mod x2;

pub use controller::{ControlOutput, Law, Sensed};
pub use design::{Correction, CorrectionRate, Design, Heterogeneous, PositionLoop, Tracking};
pub use exosystem::{Block, ExoState, Exosystem, Motion, MAX_STATES};
pub use law::{Gains, Switching};
pub use message::Message;
pub use model::Model;
pub use observer::ObserverState;
pub use step::{step, Output, Params, State, StepError};
pub use x2::X2Series;
