//! The distributed controller of follower i, exactly as the paper writes it: x from measured
//! positions (errata eq. (15)), the observers (ob-03)/(ob-08), ξ, x_ir, z_ir, s_i
//! (cd-02 … cd-05), the law (eq_r2_in) and τ = u + G(q). The arithmetic is the follower
//! crate's ([`elsync_follower::Law`], the code `elsync export` deploys); this module gives it
//! the simulator's types: the scenario's [`Switching`] and [`Correction`], a [`Measurement`]
//! and [`NeighbourMessages`] indexed over the whole network.
//!
//! Its inputs are a [`Measurement`], its own [`ControllerState`] and [`NeighbourMessages`]:
//! nothing here can read q̇ or a true z. With the repaired design ([`Correction`]) the same
//! law runs on x' = x − w and ẑ' = ẑ − ẇ (rp-01), (rp-04); the heterogeneous design
//! ([`LeaderTracking`]) adds a leader observer (hd-02) and the mismatch feed-forward (hd-03),
//! (hd-04), read from the controller's own observer of the leader, never from the leader's
//! true state.

use serde::{Deserialize, Serialize};

use elsync_follower::{design, law, Law, Model};
use elsync_gains::Gains;

pub use elsync_follower::{
    ControlOutput, CorrectionRate, ExoState, Exosystem, Message, PositionLoop, Sensed, Tracking,
    X2Series,
};

use crate::model::ModelParams;
use crate::sim::correction::Correction;
use crate::sim::measurement::Measurement;
use crate::sim::observer::ObserverState;
use crate::sim::x_map::X2Map;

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

impl From<Switching> for law::Switching {
    fn from(s: Switching) -> Self {
        match s {
            Switching::Sign => Self::Sign,
            Switching::Tanh { epsilon } => Self::Tanh(epsilon),
            Switching::Sat { epsilon } => Self::Sat(epsilon),
        }
    }
}

impl Switching {
    /// The function's value at `s`.
    #[must_use]
    pub fn apply(&self, s: f64) -> f64 {
        law::Switching::from(*self).apply(s)
    }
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

impl<'a> NeighbourMessages<'a> {
    /// The weighted messages (a_ij, m_j) of the in-neighbours in order, then (b_i, m₀).
    pub fn senders(&self) -> impl Iterator<Item = (f64, &'a Message)> + Clone + 'a {
        let messages = self.messages;
        self.edges
            .iter()
            .map(move |&(j, a)| (a, &messages[j]))
            .chain(self.leader)
    }
}

/// The controller's own state: the observer, the correction w and the heterogeneous design's
/// σ and η.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerState {
    /// (x̂ᵢ, ẑᵢ).
    pub observer: ObserverState,
    /// w_i of (rp-01), zero in the paper's design.
    pub correction: [f64; 2],
    /// σ_i (rp-10) and η_i (hd-02), zero outside the heterogeneous design.
    pub tracking: Tracking,
}

/// The heterogeneous design's part of a controller: its observer of the leader's exosystem
/// (hd-02) and what it needs for the mismatch feed-forward (hd-03), (hd-04).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeaderTracking {
    /// The leader's exosystem (S, C): an assumption of the design is that every follower
    /// knows the class of the leader's trajectory (the toolkit builds it in `sim::exosystem`).
    pub exosystem: Exosystem,
    /// μ > 0 of (hd-02).
    pub mu: f64,
    /// O₀: an assumption of the design is that every follower knows the leader's model.
    pub leader_model: ModelParams,
    /// k_{o,3} of the extended-state observer (hd-09); 0 for none.
    pub ko3: f64,
    /// The position loop's senders: the graph, or the follower's virtual leader (hd-12).
    pub position_loop: PositionLoop,
    /// x₂⁰ of the leader's arm (the virtual leader's, hd-11).
    pub leader_x2: X2Series,
}

/// Follower i's controller: its robot model (exact knowledge, Remark 3), gains and switching.
#[derive(Debug, Clone, PartialEq)]
pub struct Controller {
    model: ModelParams,
    x2_map: X2Map,
    gains: Gains,
    switching: Switching,
    correction: Option<Correction>,
    law: Law,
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
        let law = Law {
            model: Model {
                o: model.o,
                g: model.g,
                x2: *x2_map.series(),
            },
            gains: law::Gains {
                ko1: gains.ko1,
                ko2: gains.ko2,
                kc1: gains.kc1,
                kc2: gains.kc2,
                kc3: gains.kc3,
                kappa: gains.kappa,
            },
            switching: switching.into(),
            design: design::Design::Paper,
        };
        Self {
            x2_map,
            model,
            gains,
            switching,
            correction: None,
            law,
        }
    }

    /// The same controller running the repaired design with `correction` (rp-01…rp-04).
    #[must_use]
    pub fn with_correction(mut self, correction: Correction) -> Self {
        self.correction = Some(correction);
        self.law.design = design::Design::Repaired(design::Correction {
            gamma: correction.gamma,
            saturation: correction.saturation.unwrap_or(f64::INFINITY),
            beta: correction.beta.unwrap_or(0.0),
        });
        self
    }

    /// The same controller running the heterogeneous design's leader observer and
    /// feed-forward with `tracking` (hd-02)…(hd-04), on its correction (set first).
    ///
    /// # Panics
    /// Without a correction (a wiring error of the simulator).
    #[must_use]
    pub fn with_tracking(mut self, tracking: LeaderTracking) -> Self {
        let correction = *self
            .law
            .design
            .correction()
            .expect("the heterogeneous design runs on a correction");
        self.law.design = design::Design::Heterogeneous(design::Heterogeneous {
            correction,
            mu: tracking.mu,
            leader: tracking.leader_model.o,
            exosystem: tracking.exosystem,
            ko3: tracking.ko3,
            position_loop: tracking.position_loop,
            leader_x2: tracking.leader_x2,
        });
        self
    }

    /// Its leader observer's constants (the heterogeneous design), `None` otherwise.
    #[must_use]
    pub fn tracking(&self) -> Option<&design::Heterogeneous> {
        match &self.law.design {
            design::Design::Heterogeneous(h) => Some(h),
            _ => None,
        }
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

    /// The follower crate's law this controller runs (what `elsync export` writes out).
    #[must_use]
    pub fn law(&self) -> &Law {
        &self.law
    }

    /// x_i from measured positions, errata eq. (15), and the model terms at the measured q
    /// (the observer's terms among them).
    #[must_use]
    pub fn sense(&self, meas: &Measurement) -> Sensed {
        self.law.sense(meas.path, meas.q)
    }

    /// ẇ_i of (rp-02)/(rp-03)/(rp-12) from the measured q_i and the angles q_j, q₀ of the
    /// inbox (nothing else of the messages), with σ̇_i of (rp-10) and, in the heterogeneous
    /// design, the feed-forward of (hd-03), (hd-04) from the controller's own η_i; zero in the
    /// paper's design (in the local position loop the virtual leader's q̂₀ replaces the
    /// inbox, hd-12). Only the `q` fields of `inbox.messages` are read, so they may be filled
    /// before the rest of the messages.
    #[must_use]
    pub fn correction_rate(
        &self,
        state: &ControllerState,
        sensed: &Sensed,
        inbox: &NeighbourMessages,
    ) -> CorrectionRate {
        let angles = inbox.senders().map(|(w, m)| (w, m.q));
        self.law.correction_rate(sensed, angles, &state.tracking)
    }

    /// η̇_i of the leader observer (hd-02) from its own η_i and the η_j, η₀ of the inbox; zero
    /// outside the heterogeneous design.
    #[must_use]
    pub fn leader_observer_rate(
        &self,
        state: &ControllerState,
        inbox: &NeighbourMessages,
    ) -> ExoState {
        let estimates = inbox.senders().map(|(a, m)| (a, &m.eta));
        self.law
            .design
            .leader_observer_rate(&state.tracking.eta, estimates)
    }

    /// The message (x'_i, ẑ'_i, q_i, η_i) sent to out-neighbours, eqs. (rp-01), (rp-04),
    /// (hd-02), with ẇ_i = `correction_rate` (x' = x and ẑ' = ẑ exactly in the paper's
    /// design, w = ẇ = 0).
    #[must_use]
    pub fn message(
        &self,
        state: &ControllerState,
        sensed: &Sensed,
        correction_rate: &[f64; 2],
    ) -> Message {
        self.law.message(
            &state.observer,
            &state.correction,
            sensed,
            correction_rate,
            &state.tracking.eta,
        )
    }

    /// u_i, τ_i and the observer rates, from what the controller sensed this instant, its
    /// correction rates and its inbox. The sliding variable uses (x', ẑ'); x̃ and f(q, ẑ) of
    /// the law and the observer use the uncorrected x and ẑ (rp-04).
    #[must_use]
    pub fn output(
        &self,
        state: &ControllerState,
        sensed: &Sensed,
        correction_rate: &CorrectionRate,
        inbox: &NeighbourMessages,
    ) -> ControlOutput {
        let own = self.message(state, sensed, &correction_rate.w);
        self.law.output(
            &state.observer,
            sensed,
            &own,
            correction_rate,
            &state.tracking,
            inbox.senders(),
        )
    }
}
