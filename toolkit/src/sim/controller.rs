//! The distributed controller of follower i, exactly as the paper writes it: x from measured
//! positions (errata eq. (15)), the observers (ob-03)/(ob-08), ξ, x_ir, z_ir, s_i
//! (cd-02 … cd-05), the law (eq_r2_in) and τ = u + G(q).
//!
//! Its inputs are a [`Measurement`], its own [`ControllerState`] and [`NeighbourMessages`]:
//! nothing here can read q̇ or a true z. With the repaired design ([`Correction`]) the same
//! law runs on x' = x − w and ẑ' = ẑ − ẇ (rp-01), (rp-04); the heterogeneous design
//! ([`LeaderTracking`]) adds a leader observer (hd-02) and the mismatch feed-forward (hd-03),
//! (hd-04), read from the controller's own observer of the leader, never from the leader's
//! true state.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use elsync_gains::Gains;

use crate::model::{generated, ModelParams};
use crate::sim::correction::{Correction, CorrectionRate};
use crate::sim::exosystem::{ExoState, Exosystem, MAX_STATES};
use crate::sim::feedforward;
use crate::sim::measurement::Measurement;
use crate::sim::observer::{observer_rate, ObserverGains, ObserverState, ObserverTerms};
use crate::sim::vec2;
use crate::sim::x_map::{self, X2Map};

/// The switching function applied to each component of s_i in (eq_r2_in).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Switching {
    /// sign(s), the paper's law (sign 0 = 0).
    Sign,
    /// tanh(s/ε), the paper's remark on chattering.
    Tanh {
        /// ε > 0.
        epsilon: f64,
    },
    /// sat(s/ε) = clamp(s/ε, −1, 1), the paper's remark on chattering.
    Sat {
        /// ε > 0.
        epsilon: f64,
    },
}

impl Switching {
    /// The function's value at `s`.
    #[must_use]
    pub fn apply(&self, s: f64) -> f64 {
        match *self {
            Self::Sign => {
                if s == 0.0 {
                    0.0
                } else {
                    s.signum()
                }
            }
            Self::Tanh { epsilon } => (s / epsilon).tanh(),
            Self::Sat { epsilon } => (s / epsilon).clamp(-1.0, 1.0),
        }
    }
}

/// What follower j sends to its out-neighbours, and what the leader sends (x₀, z₀, q₀).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Message {
    /// x'_j = x_j − w_j (rp-01; x_j in the paper's design, x₀ from the leader).
    pub x: [f64; 2],
    /// ẑ'_j = ẑ_j − ẇ_j (rp-04; ẑ_j in the paper's design, z₀ from the leader).
    pub zhat: [f64; 2],
    /// q_j as measured (q₀ from the leader): only the correction (rp-03) reads it.
    pub q: [f64; 2],
    /// η_j, follower j's estimate of the leader's exosystem state (hd-02) (η₀(t) from the
    /// leader); zero, and read by nobody, outside the heterogeneous design.
    pub eta: ExoState,
}

/// Follower i's inbox: the leader's message weighted by b_i (when b_i > 0) and the messages of
/// its in-neighbours j weighted by a_ij.
#[derive(Debug, Clone, Copy)]
pub struct NeighbourMessages<'a> {
    /// (b_i, (x₀, z₀)) when the leader is an in-neighbour.
    pub leader: Option<(f64, &'a Message)>,
    /// (j, a_ij) for every in-neighbour j.
    pub edges: &'a [(usize, f64)],
    /// Every follower's message this instant, indexed by j.
    pub messages: &'a [Message],
}

/// The controller's own state: the observer, the correction w and, in the sampled mode, the
/// accumulated path integral P with the previous position sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerState {
    /// (x̂ᵢ, ẑᵢ).
    pub observer: ObserverState,
    /// w_i of (rp-01), zero in the paper's design.
    pub correction: [f64; 2],
    /// σ_i of the integral term (rp-10), zero without it.
    pub sigma: [f64; 2],
    /// η_i of the leader observer (hd-02), zero outside the heterogeneous design.
    pub eta: ExoState,
    /// Sampled mode only: (P, previous sample q).
    pub sampled_path: Option<(f64, [f64; 2])>,
}

/// What the controller derives from one measurement: x_i and the model terms at the measured
/// q, from one evaluation of the generated `controller_terms` (whose sine and cosine of q₂
/// the x₂ map shares once inlined).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sensed {
    /// q_i as measured.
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
    /// u_i of (eq_r2_in).
    pub u: [f64; 2],
    /// τ_i = u_i + G_i(q_i) at the measured q.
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
}

impl ControlOutput {
    /// The output of a controller whose states are frozen (between samples of the sampled
    /// mode): torque `tau` held, every controller rate zero.
    #[must_use]
    pub fn frozen(tau: &[f64; 2]) -> Self {
        Self {
            u: [0.0; 2],
            tau: *tau,
            observer_rate: ObserverState::default(),
            s: [0.0; 2],
            correction_rate: CorrectionRate::default(),
            eta_rate: [0.0; MAX_STATES],
        }
    }
}

/// The heterogeneous design's part of a controller: its observer of the leader's exosystem
/// (hd-02) and what it needs for the mismatch feed-forward (hd-03), (hd-04).
#[derive(Debug, Clone, PartialEq)]
pub struct LeaderTracking {
    /// The leader's exosystem (S, C): an assumption of the design is that every follower
    /// knows the class of the leader's trajectory (module [`crate::sim::exosystem`]).
    pub exosystem: Arc<Exosystem>,
    /// μ > 0 of (hd-02).
    pub mu: f64,
    /// O₀: an assumption of the design is that every follower knows the leader's model.
    pub leader_model: ModelParams,
}

/// Follower i's controller: its robot model (exact knowledge, Remark 3), gains and switching.
#[derive(Debug, Clone, PartialEq)]
pub struct Controller {
    model: ModelParams,
    x2_map: X2Map,
    gains: Gains,
    switching: Switching,
    correction: Option<Correction>,
    tracking: Option<LeaderTracking>,
}

impl Controller {
    /// A controller for a robot with `model`.
    #[must_use]
    pub fn new(model: ModelParams, gains: Gains, switching: Switching) -> Self {
        Self::with_map(model, X2Map::new(&model), gains, switching)
    }

    /// As [`Controller::new`] with the robot's x₂ map already computed (`x2_map` must be
    /// `X2Map::new(&model)`; many identical robots share one computation).
    #[must_use]
    pub fn with_map(model: ModelParams, x2_map: X2Map, gains: Gains, switching: Switching) -> Self {
        Self {
            x2_map,
            model,
            gains,
            switching,
            correction: None,
            tracking: None,
        }
    }

    /// The same controller running the repaired design with `correction` (rp-01…rp-04).
    #[must_use]
    pub fn with_correction(mut self, correction: Correction) -> Self {
        self.correction = Some(correction);
        self
    }

    /// The same controller running the heterogeneous design's leader observer and
    /// feed-forward with `tracking` (hd-02)…(hd-04); it needs a correction too.
    #[must_use]
    pub fn with_tracking(mut self, tracking: LeaderTracking) -> Self {
        self.tracking = Some(tracking);
        self
    }

    /// The robot model the controller uses.
    #[must_use]
    pub fn model(&self) -> &ModelParams {
        &self.model
    }

    /// Its gains.
    #[must_use]
    pub fn gains(&self) -> &Gains {
        &self.gains
    }

    /// The x₂ map of its robot.
    #[must_use]
    pub fn x2_map(&self) -> &X2Map {
        &self.x2_map
    }

    /// Its switching function.
    #[must_use]
    pub fn switching(&self) -> Switching {
        self.switching
    }

    /// Its correction law (the repaired design), `None` in the paper's design.
    #[must_use]
    pub fn correction(&self) -> Option<Correction> {
        self.correction
    }

    /// Its leader observer and feed-forward (the heterogeneous design), `None` otherwise.
    #[must_use]
    pub fn tracking(&self) -> Option<&LeaderTracking> {
        self.tracking.as_ref()
    }

    /// x_i from measured positions, errata eq. (15) (P from the continuous sensor or from the
    /// sampled accumulation), and the model terms at the measured q (the observer's
    /// [`ObserverTerms`] among them).
    ///
    /// # Panics
    /// If neither the measurement nor the state carries P (a wiring error of the simulator).
    #[must_use]
    pub fn sense(&self, state: &ControllerState, meas: &Measurement) -> Sensed {
        let path = meas
            .path
            .or(state.sampled_path.map(|(p, _)| p))
            .expect("either the sensor or the sampled accumulator provides P");
        let [int_m12, delta, d21, d22, g1, g2] =
            generated::controller_terms(&meas.q, &self.model.o, self.model.g);
        Sensed {
            q: meas.q,
            x: x_map::x_from_parts(path, int_m12, self.x2_map.x2(meas.q[1])),
            terms: ObserverTerms { delta, d21, d22 },
            gravity: [g1, g2],
        }
    }

    /// Sampled mode: adds the trapezoidal Stieltjes increment of P from the previous sample to
    /// `meas` (see [`crate::sim::measurement`]).
    pub fn accumulate_path(&self, state: &mut ControllerState, meas: &Measurement) {
        if let Some((p, last)) = &mut state.sampled_path {
            *p += x_map::path_increment(*last, meas.q, &self.model);
            *last = meas.q;
        }
    }

    /// ẇ_i of (rp-02)/(rp-03)/(rp-12) from the measured q_i and the angles q_j, q₀ of the
    /// inbox (nothing else of the messages), with σ̇_i of (rp-10) and, in the heterogeneous
    /// design, the feed-forward ẇ_ff, ẅ_ff of (hd-03), (hd-04) from the controller's own η_i;
    /// zero in the paper's design. Only the `q` fields of `inbox.messages` are read, so they
    /// may be filled before the rest of the messages.
    #[must_use]
    pub fn correction_rate(
        &self,
        state: &ControllerState,
        sensed: &Sensed,
        inbox: &NeighbourMessages,
    ) -> CorrectionRate {
        let Some(correction) = &self.correction else {
            return CorrectionRate::default();
        };
        let q2 = sensed.q[1];
        let senders = inbox
            .edges
            .iter()
            .map(|&(j, a)| (a, inbox.messages[j].q))
            .chain(inbox.leader.map(|(b, m)| (b, m.q)));
        let mut rate = correction.rate(
            &sensed.q,
            x_map::m11(q2, &self.model),
            generated::t22(q2, &self.model.o),
            &self.x2_map,
            senders,
            &state.sigma,
        );
        if let Some(tracking) = &self.tracking {
            let leader = tracking.exosystem.kinematics(&state.eta);
            let (wd, wdd) = feedforward::mismatch(&self.model, &tracking.leader_model, &leader);
            rate.w = vec2::add(&rate.w, &wd);
            rate.feedforward_rate = wdd;
        }
        rate
    }

    /// η̇_i of the leader observer (hd-02) from its own η_i and the η_j, η₀ of the inbox; zero
    /// outside the heterogeneous design.
    #[must_use]
    pub fn leader_observer_rate(
        &self,
        state: &ControllerState,
        inbox: &NeighbourMessages,
    ) -> ExoState {
        let Some(tracking) = &self.tracking else {
            return [0.0; MAX_STATES];
        };
        let senders = inbox
            .edges
            .iter()
            .map(|&(j, a)| (a, &inbox.messages[j].eta))
            .chain(inbox.leader.map(|(b, m)| (b, &m.eta)));
        tracking
            .exosystem
            .observer_rate(tracking.mu, &state.eta, senders)
    }

    /// The message (x'_i, ẑ'_i, q_i, η_i) sent to out-neighbours, eqs. (rp-01), (rp-04),
    /// (hd-02), with ẇ_i = `correction_rate` (x' = x and ẑ' = ẑ exactly in the paper's design,
    /// w = ẇ = 0).
    #[must_use]
    pub fn message(
        &self,
        state: &ControllerState,
        sensed: &Sensed,
        correction_rate: &[f64; 2],
    ) -> Message {
        Message {
            x: vec2::sub(&sensed.x, &state.correction),
            zhat: vec2::sub(&state.observer.zhat, correction_rate),
            q: sensed.q,
            eta: state.eta,
        }
    }

    /// u_i, τ_i and the observer rates, from what the controller sensed this instant, its
    /// correction rates and its inbox. The sliding variable uses (x', ẑ'); x̃ and f(q, ẑ)
    /// of the law and the observer use the uncorrected x and ẑ (rp-04).
    #[must_use]
    pub fn output(
        &self,
        state: &ControllerState,
        sensed: &Sensed,
        correction_rate: &CorrectionRate,
        inbox: &NeighbourMessages,
    ) -> ControlOutput {
        let own = self.message(state, sensed, &correction_rate.w);
        let (x_ir, z_ir) = local_differences(&own, inbox);
        let s = sliding_variable(&x_ir, &z_ir, self.gains.kappa);
        let feedforward = self
            .tracking
            .as_ref()
            .map(|_| &correction_rate.feedforward_rate);
        let u = self.control_law(&state.observer, &sensed.x, &sensed.terms, &s, feedforward);
        let g = sensed.gravity;
        ControlOutput {
            u,
            tau: vec2::add(&u, &g),
            observer_rate: observer_rate(
                &state.observer,
                &sensed.x,
                &u,
                &sensed.terms,
                &ObserverGains::from(&self.gains),
            ),
            s,
            correction_rate: *correction_rate,
            eta_rate: self.leader_observer_rate(state, inbox),
        }
    }

    /// eq. (eq_r2_in): u_i = D_i⁻¹(q_i)(k_{c,1} x̃_i − k_{c,2} s_i − k_{c,3} sw(s_i) − f_i(q_i, ẑ_i)),
    /// with x̃_i = x̂_i − x_i. It reuses the observer's δ and D row: f = [0, δ ẑ₁²] (equ14) and,
    /// D being lower triangular with D₁₁ = 1, D⁻¹ = [[1, 0], [−D₂₁/D₂₂, 1/D₂₂]] (the generated
    /// `f_vector` and `d_matrix_inv` compute the same; `tests/sim_one_follower.rs` uses them).
    /// The heterogeneous design adds ẅ_ff of (hd-04) to v (`feedforward`), so that on the
    /// consensus set the switching term has the same leader term to dominate as for
    /// identical arms (hd-05).
    fn control_law(
        &self,
        obs: &ObserverState,
        x: &[f64; 2],
        terms: &ObserverTerms,
        s: &[f64; 2],
        feedforward: Option<&[f64; 2]>,
    ) -> [f64; 2] {
        let g = &self.gains;
        let f = [0.0, terms.delta * obs.zhat[0] * obs.zhat[0]];
        let mut v: [f64; 2] = std::array::from_fn(|k| {
            g.kc1 * (obs.xhat[k] - x[k]) - g.kc2 * s[k] - g.kc3 * self.switching.apply(s[k]) - f[k]
        });
        if let Some(wdd) = feedforward {
            v = vec2::add(&v, wdd);
        }
        [v[0], (v[1] - terms.d21 * v[0]) / terms.d22]
    }
}

/// eq. (cd-03): x_ir = Σ a_ij (x_i − x_j) + b_i (x_i − x₀),
/// z_ir = Σ a_ij (ẑ_i − ẑ_j) + b_i (ẑ_i − z₀).
#[must_use]
pub fn local_differences(own: &Message, inbox: &NeighbourMessages) -> ([f64; 2], [f64; 2]) {
    let mut x_ir = [0.0; 2];
    let mut z_ir = [0.0; 2];
    let senders = inbox
        .edges
        .iter()
        .map(|&(j, a)| (a, &inbox.messages[j]))
        .chain(inbox.leader);
    for (w, m) in senders {
        for k in 0..2 {
            x_ir[k] += w * (own.x[k] - m.x[k]);
            z_ir[k] += w * (own.zhat[k] - m.zhat[k]);
        }
    }
    (x_ir, z_ir)
}

/// eq. (cd-04): s_i = z_ir + κ x_ir (equivalently s = ((L + B) ⊗ I₂) ξ of (cd-05) with
/// ξ_i = ẑ_i − z₀ + κ (x_i − x₀) of (cd-02)).
#[must_use]
pub fn sliding_variable(x_ir: &[f64; 2], z_ir: &[f64; 2], kappa: f64) -> [f64; 2] {
    vec2::add_scaled(z_ir, kappa, x_ir)
}
