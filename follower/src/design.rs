//! The designs a follower can run, one variant each of [`Design`]: the paper's law, and the
//! repaired design (`docs/repaired_design.md`, labels rp-NN) whose correction w_i makes the
//! positions converge. Everything a design adds to the paper's law is a method here:
//! [`Design::correction_rate`] is ẇ_i (zero for the paper's design), which the law reads
//! through x' = x − w (rp-01) and ẑ' = ẑ − ẇ (rp-04).

use crate::model::Model;

/// Which control law the follower runs.
#[repr(C, u32)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Design {
    /// The paper's law (cd-02)…(eq_r2_in), no extra state.
    Paper,
    /// The paper's law on corrected signals (rp-01)…(rp-04).
    Repaired(Correction),
}

/// The correction law of the repaired design.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Correction {
    /// γ > 0 of (rp-02).
    pub gamma: f64,
    /// c > 0 of (rp-12) (rad); `f64::INFINITY` for no saturation (clamping to ±∞ is the
    /// identity).
    pub saturation: f64,
}

impl Design {
    /// ẇ_i of (rp-02)/(rp-03)/(rp-12) from the measured q_i and the weighted received angles
    /// `senders` (a_ij, q_j), then (b_i, q₀); zero in the paper's design.
    #[must_use]
    pub fn correction_rate(
        &self,
        model: &Model,
        q: &[f64; 2],
        senders: impl Iterator<Item = (f64, [f64; 2])>,
    ) -> [f64; 2] {
        match self {
            Self::Paper => [0.0; 2],
            Self::Repaired(c) => c.rate(model, q, senders),
        }
    }
}

impl Correction {
    /// eq. (rp-02), (rp-03), (rp-12): ẇ_i = −γ [M₁₁(q_i2) sat_c(e_ir1), T₂₂(q_i2)
    /// sat_c(ζ_ir / T₂₂(q_i2))] with e_ir1 = Σ a_ij (q_i1 − q_j1) + b_i (q_i1 − q₀1) and
    /// ζ_ir = Σ a_ij (X₂ᵢ(q_i2) − X₂ᵢ(q_j2)) + b_i (X₂ᵢ(q_i2) − X₂ᵢ(q₀2)), X₂ᵢ = follower
    /// i's own x₂ map applied to the received angles: the measured and received angles,
    /// nothing else, so no velocity can enter.
    #[must_use]
    pub fn rate(
        &self,
        model: &Model,
        q: &[f64; 2],
        senders: impl Iterator<Item = (f64, [f64; 2])>,
    ) -> [f64; 2] {
        let (m11, t22) = (model.m11(q[1]), crate::generated::t22(q[1], &model.o));
        let own_x2 = model.x2.x2(q[1]);
        let mut e1 = 0.0;
        let mut zeta = 0.0;
        for (a, qj) in senders {
            e1 += a * (q[0] - qj[0]);
            zeta += a * (own_x2 - model.x2.x2(qj[1]));
        }
        let c = self.saturation;
        [
            -self.gamma * m11 * e1.clamp(-c, c),
            -self.gamma * t22 * (zeta / t22).clamp(-c, c),
        ]
    }
}
