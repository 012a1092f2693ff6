//! The heterogeneous design's mismatch feed-forward (`docs/heterogeneous_design.md`).
//!
//! On the consensus set q_i ≡ q₀, follower i's x'_i = x_i − w_i stays equal to x₀ only if
//! ẇ_i = ẋ_i − ẋ₀ = z_i − z₀ = (T_i − T₀)(q₀) q̇₀ (z = T(q) q̇, eq. (equ02)); its ẑ'_i = ẑ_i − ẇ_i
//! then equals z₀, and ż'_i = ż₀ asks v_i to supply ẅ_i on top of the identical-arm case.
//! The follower evaluates both at its own estimate of the leader's motion (its leader
//! observer, hd-02), never at the leader's true state.

use crate::exosystem::Motion;
use crate::generated;
use crate::vec2;

/// eq. (hd-03): ẇ_ff = z_i(q̂₀, q̂̇₀) − z₀(q̂₀, q̂̇₀), and eq. (hd-04): its rate along the
/// estimated motion, ẅ_ff = ż_i(q̂₀, q̂̇₀, q̂̈₀) − ż₀(q̂₀, q̂̇₀, q̂̈₀), with z and ż of `own` (O of
/// follower i's model) and of `leader` (O₀), from the generated `z_from_qd` and `z_dot`. Both
/// are exactly zero when the two are equal (hd-06).
#[must_use]
pub fn mismatch(own: &[f64; 5], leader: &[f64; 5], estimate: &Motion) -> ([f64; 2], [f64; 2]) {
    let Motion { q, qd, qdd } = estimate;
    let z = |o: &[f64; 5]| generated::z_from_qd(q[1], qd, o);
    let z_rate = |o: &[f64; 5]| generated::z_dot(q[1], qd, qdd, o);
    (
        vec2::sub(&z(own), &z(leader)),
        vec2::sub(&z_rate(own), &z_rate(leader)),
    )
}
