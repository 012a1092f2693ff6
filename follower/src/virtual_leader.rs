//! The virtual leader of follower i in the heterogeneous design's local position loop
//! (`docs/heterogeneous_design.md` §6, labels hd-NN): the leader as follower i's own states
//! estimate it. Its leader observer η_i (hd-02) gives q̂₀ = C η_i and q̂̇₀ = C S η_i; the
//! follower integrates the leader's path integral along that estimate (P̂₀, hd-10) and forms
//! the message the leader would send at that state (hd-11). Nothing here reads a received
//! message: the virtual leader is a function of the follower's own states and of what the
//! design assumes it knows of the leader (its model O₀ and x₂ map, its exosystem).

use crate::exosystem::{ExoState, Exosystem};
use crate::generated;
use crate::message::Message;
use crate::model;
use crate::x2::X2Series;

/// What follower i knows of the leader: its model O₀ (with its x₂ map) and its exosystem.
#[derive(Debug, Clone, Copy)]
pub struct LeaderKnowledge<'a> {
    /// O₀.
    pub o: &'a [f64; 5],
    /// x₂⁰ = ∫₀^{q₂} T₂₂⁰ of the leader's arm.
    pub x2: &'a X2Series,
    /// (S, C) of the leader's trajectory.
    pub exosystem: &'a Exosystem,
}

impl LeaderKnowledge<'_> {
    /// eq. (hd-10): dP̂₀/dt = M₁₁⁰(q̂₀₂) q̂̇₀₁ at the estimate η_i (the leader's own dP₀/dt
    /// along the estimated motion). P̂₀(0) = M₁₁⁰(q̂₀₂(0)) q̂₀₁(0) = 0, since η_i(0) = 0.
    #[must_use]
    pub fn path_rate(&self, eta: &ExoState) -> f64 {
        let m = self.exosystem.motion(eta);
        model::m11(m.q[1], self.o) * m.qd[0]
    }

    /// P̂₀ after the estimate moved from η_k to η_{k+1} over one sample (sampled mode): the
    /// trapezoidal increment between the two estimated configurations, as a follower
    /// accumulates its own P from position samples.
    #[must_use]
    pub fn path_after(&self, path: f64, eta: &ExoState, next_eta: &ExoState) -> f64 {
        let (from, to) = (
            self.exosystem.motion(eta).q,
            self.exosystem.motion(next_eta).q,
        );
        path + model::path_increment(from, to, self.o)
    }

    /// eq. (hd-11): the message the leader would send at the estimate: x̂₀ = (P̂₀ +
    /// ∫₀^{q̂₀₂} M₁₂⁰, x₂⁰(q̂₀₂)), ẑ₀ = T₀(q̂₀) q̂̇₀ and q̂₀ (η is not part of it: the law reads
    /// x, ẑ and q only).
    #[must_use]
    pub fn message(&self, path: f64, eta: &ExoState) -> Message {
        let m = self.exosystem.motion(eta);
        let x = [
            path + generated::int_m12(m.q[1], self.o),
            self.x2.x2(m.q[1]),
        ];
        Message::new(x, generated::z_from_qd(m.q[1], &m.qd, self.o), m.q)
    }
}
