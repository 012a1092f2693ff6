//! Follower i's controller at one instant, in the order its data arrive: [`Law::sense`] (x of
//! the errata's eq. (15) and the model terms at the measured q), [`Law::correction_rate`]
//! (ẇ_i from received angles), [`Law::message`] (what it sends), [`Law::output`] (u_i and τ_i
//! from the received messages) and [`Law::advance`] (the observer and w over one period).
//! The crate's `step` runs them in this order for one follower; the simulator runs each
//! phase for every follower before the next, which is the same computation when every
//! message of a sample is received before the law runs.

use crate::design::{CorrectionRate, Design, Tracking};
use crate::exosystem::{ExoState, MAX_STATES};
use crate::generated;
use crate::law::{self, Gains, Switching};
use crate::message::Message;
use crate::model::Model;
use crate::observer::{self, ObserverGains, ObserverState, ObserverTerms};
use crate::vec2;

/// Everything of follower i's controller that is not its graph: its arm's model, its gains,
/// its switching function and its design.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Law {
    /// The arm's model (exact knowledge, Remark 3).
    pub model: Model,
    /// Gains of the observer and the law.
    pub gains: Gains,
    /// The switching function of (eq_r2_in).
    pub switching: Switching,
    /// The design (the paper's, or the repaired one with its correction).
    pub design: Design,
}

/// What the controller derives from one position sample: x_i and the model terms at the
/// measured q, from one evaluation of the generated `controller_terms`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sensed {
    /// q_i as measured (rad).
    pub q: [f64; 2],
    /// x_i, errata eq. (15).
    pub x: [f64; 2],
    /// δ, D₂₁, D₂₂ at the measured q₂ (the observer's and the law's).
    pub terms: ObserverTerms,
    /// G_i(q_i) at the measured q, eq. (equ01).
    pub gravity: [f64; 2],
}

/// The controller's output at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// u_i of (eq_r2_in), less the extended-state observer's cancellation D⁻¹ d̂_i (hd-09).
    pub u: [f64; 2],
    /// The u the observer's model of ż is driven with: u_i of (eq_r2_in) before the
    /// cancellation, so that the observer predicts ż = f + D u + d̂ (hd-09); u itself without
    /// an extended state.
    pub observer_input: [f64; 2],
    /// τ_i = u_i + G_i(q_i) at the measured q (N m).
    pub tau: [f64; 2],
    /// The observer's time derivative (ob-03)/(ob-08).
    pub observer_rate: ObserverState,
    /// s_i of (cd-04) (s'_i with the repaired design).
    pub s: [f64; 2],
    /// ẇ_i of (rp-02) (with the feed-forward of (hd-03)), σ̇_i and ẅ_ff; zero in the paper's
    /// design.
    pub correction_rate: CorrectionRate,
    /// η̇_i of the leader observer (hd-02), zero outside the heterogeneous design.
    pub eta_rate: ExoState,
    /// d̂̇_i = −k_{o,3}(x̂_i − x_i) of the extended-state observer (hd-09), zero without it.
    pub disturbance_rate: [f64; 2],
    /// dP̂₀/dt of the virtual leader (hd-10), zero outside the local position loop.
    pub leader_path_rate: f64,
}

impl ControlOutput {
    /// The output of a controller whose states are frozen (between samples): torque `tau`
    /// held, every rate zero.
    #[must_use]
    pub fn frozen(tau: &[f64; 2]) -> Self {
        Self {
            u: [0.0; 2],
            observer_input: [0.0; 2],
            tau: *tau,
            observer_rate: ObserverState::default(),
            s: [0.0; 2],
            correction_rate: CorrectionRate::default(),
            eta_rate: [0.0; MAX_STATES],
            disturbance_rate: [0.0; 2],
            leader_path_rate: 0.0,
        }
    }
}

impl Law {
    /// The observer part of the gains.
    #[must_use]
    pub fn observer_gains(&self) -> ObserverGains {
        ObserverGains {
            ko1: self.gains.ko1,
            ko2: self.gains.ko2,
        }
    }

    /// x_i = [P + ∫₀^{q₂} M₁₂, x₂(q₂)] (errata eq. (15)) from the path integral P and the
    /// measured q, and the model terms at q.
    #[must_use]
    pub fn sense(&self, path: f64, q: [f64; 2]) -> Sensed {
        let m = &self.model;
        let [int_m12, delta, d21, d22, g1, g2] = generated::controller_terms(&q, &m.o, m.g);
        Sensed {
            q,
            x: [path + int_m12, m.x2.x2(q[1])],
            terms: ObserverTerms { delta, d21, d22 },
            gravity: [g1, g2],
        }
    }

    /// ẇ_i of the design from the measured q_i, the weighted received angles `senders` and
    /// the follower's own tracking states (see [`Design::correction_rate`]; in the local
    /// position loop the virtual leader's q̂₀ replaces `senders`, hd-12).
    #[must_use]
    pub fn correction_rate(
        &self,
        sensed: &Sensed,
        senders: impl Iterator<Item = (f64, [f64; 2])>,
        tracking: &Tracking,
    ) -> CorrectionRate {
        self.design
            .correction_rate(&self.model, &sensed.q, senders, tracking)
    }

    /// The message (x'_i, ẑ'_i, q_i, η_i) sent to out-neighbours, eqs. (rp-01), (rp-04),
    /// (hd-02), with ẇ_i = `correction_rate` (x' = x and ẑ' = ẑ exactly in the paper's
    /// design, w = ẇ = 0); unstamped (see [`Message::stamped`]).
    #[must_use]
    pub fn message(
        &self,
        observer: &ObserverState,
        correction: &[f64; 2],
        sensed: &Sensed,
        correction_rate: &[f64; 2],
        eta: &ExoState,
    ) -> Message {
        Message {
            eta: *eta,
            ..Message::new(
                vec2::sub(&sensed.x, correction),
                vec2::sub(&observer.zhat, correction_rate),
                sensed.q,
            )
        }
    }

    /// u_i, τ_i and the observer rates from what the controller sensed, its own message `own`
    /// (which carries its η_i), its `tracking` states (d̂_i of hd-09, zero without an
    /// extended state; η_i and P̂₀ᵢ of the local loop's virtual leader) and the weighted
    /// received messages `senders` (in-neighbours in order, then the leader). The sliding
    /// variable uses (x', ẑ'); x̃ and f(q, ẑ) of the law and the observer use the uncorrected
    /// x and ẑ (rp-04). The law's senders are `senders`, or in the local position loop the
    /// virtual leader alone with b = 1 (hd-12); the leader observer reads `senders` in both.
    #[must_use]
    pub fn output<'a>(
        &self,
        observer: &ObserverState,
        sensed: &Sensed,
        own: &Message,
        correction_rate: &CorrectionRate,
        tracking: &Tracking,
        senders: impl Iterator<Item = (f64, &'a Message)> + Clone,
    ) -> ControlOutput {
        let (x_ir, z_ir) = match self.design.virtual_leader(tracking) {
            Some(leader) => law::local_differences(own, core::iter::once((1.0, &leader))),
            None => law::local_differences(own, senders.clone()),
        };
        let s = law::sliding_variable(&x_ir, &z_ir, self.gains.kappa);
        let feedforward = self
            .design
            .tracks_leader()
            .then_some(&correction_rate.feedforward_rate);
        let nominal = law::control_law(
            &self.gains,
            &self.switching,
            observer,
            &sensed.x,
            &sensed.terms,
            &s,
            feedforward,
        );
        let eta_rate = self
            .design
            .leader_observer_rate(&own.eta, senders.map(|(a, m)| (a, &m.eta)));
        let (u, disturbance_rate) = match self.design.extended_state_gain() {
            None => (nominal, [0.0; 2]),
            Some(ko3) => (
                vec2::sub(
                    &nominal,
                    &law::d_inverse(&sensed.terms, &tracking.disturbance),
                ),
                vec2::scale(-ko3, &vec2::sub(&observer.xhat, &sensed.x)),
            ),
        };
        ControlOutput {
            u,
            observer_input: nominal,
            tau: vec2::add(&u, &sensed.gravity),
            observer_rate: observer::observer_rate(
                observer,
                &sensed.x,
                &nominal,
                &sensed.terms,
                &self.observer_gains(),
            ),
            s,
            correction_rate: *correction_rate,
            eta_rate,
            disturbance_rate,
            leader_path_rate: self.design.leader_path_rate(&tracking.eta),
        }
    }

    /// The leader observer after one RK4 step over `h` of (hd-02) with the received η_j, η₀
    /// of `senders` held, σ after σ ← σ + h σ̇_k, d̂ after d̂ ← d̂ + h d̂̇_k and P̂₀ by the
    /// trapezoidal increment along the estimate (hd-10) (the heterogeneous design's states).
    #[must_use]
    pub fn advance_tracking<'a>(
        &self,
        tracking: &Tracking,
        out: &ControlOutput,
        senders: impl Iterator<Item = (f64, &'a Message)> + Clone,
        h: f64,
    ) -> Tracking {
        let rate = |eta: &ExoState| {
            let etas = senders.clone().map(|(a, m)| (a, &m.eta));
            self.design.leader_observer_rate(eta, etas)
        };
        let eta = crate::rk4::step(&tracking.eta, h, rate);
        Tracking {
            sigma: vec2::add_scaled(&tracking.sigma, h, &out.correction_rate.sigma),
            eta,
            disturbance: vec2::add_scaled(&tracking.disturbance, h, &out.disturbance_rate),
            leader_path: self.design.leader_path_after(tracking, &eta),
        }
    }

    /// The observer after one RK4 step over `h` with x, its input u (before an extended
    /// state's cancellation, hd-09) and q₂ held as sensed, and the correction after
    /// w ← w + h ẇ_k.
    #[must_use]
    pub fn advance(
        &self,
        observer: &ObserverState,
        correction: &[f64; 2],
        sensed: &Sensed,
        out: &ControlOutput,
        h: f64,
    ) -> (ObserverState, [f64; 2]) {
        (
            observer::advance(
                observer,
                &sensed.x,
                &out.observer_input,
                &sensed.terms,
                &self.observer_gains(),
                h,
            ),
            vec2::add_scaled(correction, h, &out.correction_rate.w),
        )
    }
}
