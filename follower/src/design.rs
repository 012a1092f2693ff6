//! The designs a follower can run, one variant each of [`Design`]: the paper's law; the
//! repaired design (`docs/repaired_design.md`, labels rp-NN) whose correction w_i makes the
//! positions converge for identical arms; and the heterogeneous design
//! (`docs/heterogeneous_design.md`, labels hd-NN) that adds a leader observer and the
//! mismatch feed-forward, so that they converge for arms that differ. Everything a design adds
//! to the paper's law is a method here: [`Design::correction_rate`] is ẇ_i (zero for the
//! paper's design), which the law reads through x' = x − w (rp-01) and ẑ' = ẑ − ẇ (rp-04);
//! [`Design::leader_observer_rate`] is η̇_i (hd-02); [`Design::virtual_leader`] is the one
//! sender the law and ẇ_i see in the local position loop (hd-11).

use crate::exosystem::{ExoState, Exosystem, MAX_STATES};
use crate::feedforward;
use crate::message::Message;
use crate::model::Model;
use crate::vec2;
use crate::virtual_leader::LeaderKnowledge;
use crate::x2::X2Series;

/// Which control law the follower runs. A caller-owned `#[repr(C)]` value for the C interface
/// (no allocation in `no_std`), so the heterogeneous variant is held inline, not boxed.
#[allow(clippy::large_enum_variant)]
#[repr(C, u32)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Design {
    /// The paper's law (cd-02)…(eq_r2_in), no extra state.
    Paper,
    /// The paper's law on corrected signals (rp-01)…(rp-04).
    Repaired(Correction),
    /// The repaired design with the leader observer (hd-02) and the feed-forward (hd-03),
    /// (hd-04).
    Heterogeneous(Heterogeneous),
}

/// The correction law of the repaired and heterogeneous designs.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Correction {
    /// γ > 0 of (rp-02).
    pub gamma: f64,
    /// c > 0 of (rp-12) (rad); `f64::INFINITY` for no saturation (clamping to ±∞ is the
    /// identity).
    pub saturation: f64,
    /// β of the integral term (rp-10) (1/s); 0 for none.
    pub beta: f64,
}

/// The heterogeneous design's constants.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Heterogeneous {
    /// The correction law.
    pub correction: Correction,
    /// μ > 0 of the leader observer (hd-02).
    pub mu: f64,
    /// O₀: the leader's model (an assumption of the design: every follower knows it).
    pub leader: [f64; 5],
    /// The leader's exosystem (an assumption: every follower knows its class).
    pub exosystem: Exosystem,
    /// k_{o,3} of the extended-state observer (hd-09) (1/s³); 0 for none.
    pub ko3: f64,
    /// Whom the law and ẇ_i compare the follower with (hd-12).
    pub position_loop: PositionLoop,
    /// x₂⁰ of the leader's arm (the virtual leader's x̂₀₂ in the local loop, hd-11).
    pub leader_x2: X2Series,
}

/// The senders of the law (eq_r2_in) and of ẇ_i, σ̇_i (rp-02, rp-10, hd-03, hd-04) in the
/// heterogeneous design; the leader observer (hd-02) reads the real graph in both.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PositionLoop {
    /// The in-neighbours' and the leader's messages with the graph's weights: a consensus
    /// over the graph.
    Graph,
    /// eq. (hd-12): the follower's virtual leader (hd-11) alone, with b = 1: one agent
    /// pinned to its own estimate of the leader, local gains independent of the graph.
    Local,
}

/// The heterogeneous design's states: σ_i of the integral term (rp-10), η_i of the leader
/// observer (hd-02) and d̂_i of the extended-state observer (hd-09); zero in the other
/// designs.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Tracking {
    /// σ_i (rad).
    pub sigma: [f64; 2],
    /// η_i.
    pub eta: ExoState,
    /// d̂_i, the estimate of what the model misses in ż (rad/s²).
    pub disturbance: [f64; 2],
    /// P̂₀ᵢ, the leader's path integral along the estimate η_i (hd-10): the local position
    /// loop only.
    pub leader_path: f64,
}

/// The rates of a follower's correction states at one instant.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CorrectionRate {
    /// ẇ_i (rp-02), with the feed-forward ẇ_ff (hd-03) in the heterogeneous design.
    pub w: [f64; 2],
    /// σ̇_i of the integral term (rp-10), zero without it.
    pub sigma: [f64; 2],
    /// ẅ_ff (hd-04), which the law adds to v; zero without the feed-forward.
    pub feedforward_rate: [f64; 2],
}

impl Design {
    /// The correction law, `None` in the paper's design.
    #[must_use]
    pub fn correction(&self) -> Option<&Correction> {
        match self {
            Self::Paper => None,
            Self::Repaired(c) => Some(c),
            Self::Heterogeneous(h) => Some(&h.correction),
        }
    }

    /// ẇ_i of (rp-02)/(rp-03)/(rp-12) from the measured q_i and the weighted received angles
    /// `senders` (a_ij, q_j), then (b_i, q₀), with σ̇_i (rp-10) and, in the heterogeneous
    /// design, the feed-forward of (hd-03), (hd-04) at the follower's own estimate η_i of the
    /// leader's motion; zero in the paper's design.
    #[must_use]
    pub fn correction_rate(
        &self,
        model: &Model,
        q: &[f64; 2],
        senders: impl Iterator<Item = (f64, [f64; 2])>,
        tracking: &Tracking,
    ) -> CorrectionRate {
        let Some(correction) = self.correction() else {
            return CorrectionRate::default();
        };
        let mut rate = match self.virtual_leader(tracking) {
            Some(leader) => {
                correction.rate(model, q, core::iter::once((1.0, leader.q)), &tracking.sigma)
            }
            None => correction.rate(model, q, senders, &tracking.sigma),
        };
        if let Self::Heterogeneous(h) = self {
            let estimate = h.exosystem.motion(&tracking.eta);
            let (wd, wdd) = feedforward::mismatch(&model.o, &h.leader, &estimate);
            rate.w = vec2::add(&rate.w, &wd);
            rate.feedforward_rate = wdd;
        }
        rate
    }

    /// η̇_i of the leader observer (hd-02) from its own η_i and the weighted received η_j,
    /// then η₀; zero outside the heterogeneous design.
    #[must_use]
    pub fn leader_observer_rate<'a>(
        &self,
        eta: &ExoState,
        senders: impl Iterator<Item = (f64, &'a ExoState)>,
    ) -> ExoState {
        match self {
            Self::Heterogeneous(h) => h.exosystem.observer_rate(h.mu, eta, senders),
            _ => [0.0; MAX_STATES],
        }
    }

    /// The message of follower i's virtual leader (hd-11) at its own η_i and P̂₀ᵢ in the
    /// local position loop (the one sender of its law and ẇ_i, with b = 1), `None` otherwise.
    #[must_use]
    pub fn virtual_leader(&self, tracking: &Tracking) -> Option<Message> {
        self.leader_knowledge()
            .map(|k| k.message(tracking.leader_path, &tracking.eta))
    }

    /// dP̂₀/dt (hd-10) at η_i in the local position loop, 0 otherwise.
    #[must_use]
    pub fn leader_path_rate(&self, eta: &ExoState) -> f64 {
        self.leader_knowledge().map_or(0.0, |k| k.path_rate(eta))
    }

    /// P̂₀ after η_i moved from `tracking.eta` to `next_eta` over one sample in the local
    /// position loop (unchanged otherwise).
    #[must_use]
    pub fn leader_path_after(&self, tracking: &Tracking, next_eta: &ExoState) -> f64 {
        self.leader_knowledge().map_or(tracking.leader_path, |k| {
            k.path_after(tracking.leader_path, &tracking.eta, next_eta)
        })
    }

    /// What the local position loop knows of the leader, `None` in every other design.
    fn leader_knowledge(&self) -> Option<LeaderKnowledge<'_>> {
        match self {
            Self::Heterogeneous(h) if h.position_loop == PositionLoop::Local => {
                Some(LeaderKnowledge {
                    o: &h.leader,
                    x2: &h.leader_x2,
                    exosystem: &h.exosystem,
                })
            }
            _ => None,
        }
    }

    /// True for the heterogeneous design (its law adds ẅ_ff to v, its state has σ and η).
    #[must_use]
    pub fn tracks_leader(&self) -> bool {
        matches!(self, Self::Heterogeneous(_))
    }

    /// k_{o,3} of the extended-state observer (hd-09), `None` without one.
    #[must_use]
    pub fn extended_state_gain(&self) -> Option<f64> {
        match self {
            Self::Heterogeneous(h) if h.ko3 > 0.0 => Some(h.ko3),
            _ => None,
        }
    }
}

impl Correction {
    /// eq. (rp-02), (rp-03), (rp-12): ẇ_i = −γ [M₁₁(q_i2) sat_c(e_ir1), T₂₂(q_i2)
    /// sat_c(ζ_ir / T₂₂(q_i2))] with e_ir1 = Σ a_ij (q_i1 − q_j1) + b_i (q_i1 − q₀1) and
    /// ζ_ir = Σ a_ij (X₂ᵢ(q_i2) − X₂ᵢ(q_j2)) + b_i (X₂ᵢ(q_i2) − X₂ᵢ(q₀2)), X₂ᵢ = follower
    /// i's own x₂ map applied to the received angles: the measured and received angles,
    /// nothing else, so no velocity can enter. With the integral term (rp-10, β > 0) the
    /// clamped disagreement d of each joint is added to σ_i in ẇ_i, and σ̇_i = β d.
    #[must_use]
    pub fn rate(
        &self,
        model: &Model,
        q: &[f64; 2],
        senders: impl Iterator<Item = (f64, [f64; 2])>,
        sigma: &[f64; 2],
    ) -> CorrectionRate {
        let (m11, t22) = (model.m11(q[1]), crate::generated::t22(q[1], &model.o));
        let own_x2 = model.x2.x2(q[1]);
        let mut e1 = 0.0;
        let mut zeta = 0.0;
        for (a, qj) in senders {
            e1 += a * (q[0] - qj[0]);
            zeta += a * (own_x2 - model.x2.x2(qj[1]));
        }
        let c = self.saturation;
        let d = [e1.clamp(-c, c), (zeta / t22).clamp(-c, c)];
        let (w, sigma_rate) = match self.beta > 0.0 {
            false => (d, [0.0; 2]),
            true => (vec2::add(&d, sigma), [self.beta * d[0], self.beta * d[1]]),
        };
        CorrectionRate {
            w: [-self.gamma * m11 * w[0], -self.gamma * t22 * w[1]],
            sigma: sigma_rate,
            feedforward_rate: [0.0; 2],
        }
    }
}
