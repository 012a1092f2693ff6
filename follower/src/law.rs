//! The paper's distributed control law at one instant: the local differences x_ir, z_ir
//! (cd-03), the sliding variable s_i (cd-04) and u_i of (eq_r2_in), with its switching function.

use crate::message::Message;
use crate::observer::{ObserverState, ObserverTerms};
use crate::vec2;

/// The gains of the observer (ob-03)/(ob-08) and of the law (cd-02), (eq_r2_in).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// k_{o,1} > 0.
    pub ko1: f64,
    /// k_{o,2} > 0.
    pub ko2: f64,
    /// k_{c,1} > 0.
    pub kc1: f64,
    /// k_{c,2} > 0.
    pub kc2: f64,
    /// k_{c,3} > 0.
    pub kc3: f64,
    /// κ > 1.
    pub kappa: f64,
}

/// The switching function applied to each component of s_i in (eq_r2_in).
#[repr(C, u32)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Switching {
    /// sign(s), the paper's law (sign 0 = 0).
    Sign,
    /// tanh(s/ε), the paper's remark on chattering; ε > 0.
    Tanh(f64),
    /// sat(s/ε) = clamp(s/ε, −1, 1), the paper's remark on chattering; ε > 0.
    Sat(f64),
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
            Self::Tanh(epsilon) => crate::math::tanh(s / epsilon),
            Self::Sat(epsilon) => (s / epsilon).clamp(-1.0, 1.0),
        }
    }
}

/// eq. (cd-03): x_ir = Σ a_ij (x_i − x_j) + b_i (x_i − x₀),
/// z_ir = Σ a_ij (ẑ_i − ẑ_j) + b_i (ẑ_i − z₀), over the weighted received messages `senders`
/// (the in-neighbours in order, then the leader).
#[must_use]
pub fn local_differences<'a>(
    own: &Message,
    senders: impl Iterator<Item = (f64, &'a Message)>,
) -> ([f64; 2], [f64; 2]) {
    let mut x_ir = [0.0; 2];
    let mut z_ir = [0.0; 2];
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

/// eq. (eq_r2_in): u_i = D_i⁻¹(q_i)(k_{c,1} x̃_i − k_{c,2} s_i − k_{c,3} sw(s_i) − f_i(q_i, ẑ_i)),
/// with x̃_i = x̂_i − x_i. It reuses the observer's δ and D row: f = [0, δ ẑ₁²] (equ14) and,
/// D being lower triangular with D₁₁ = 1, D⁻¹ = [[1, 0], [−D₂₁/D₂₂, 1/D₂₂]] (the generated
/// `f_vector` and `d_matrix_inv` compute the same). The heterogeneous design adds ẅ_ff of
/// (hd-04) to v (`feedforward`), so that on the consensus set the switching term has the same
/// leader term to dominate as for identical arms (hd-05).
#[must_use]
pub fn control_law(
    g: &Gains,
    switching: &Switching,
    obs: &ObserverState,
    x: &[f64; 2],
    terms: &ObserverTerms,
    s: &[f64; 2],
    feedforward: Option<&[f64; 2]>,
) -> [f64; 2] {
    let f = [0.0, terms.delta * obs.zhat[0] * obs.zhat[0]];
    let mut v: [f64; 2] = core::array::from_fn(|k| {
        g.kc1 * (obs.xhat[k] - x[k]) - g.kc2 * s[k] - g.kc3 * switching.apply(s[k]) - f[k]
    });
    if let Some(wdd) = feedforward {
        v = vec2::add(&v, wdd);
    }
    d_inverse(terms, &v)
}

/// D⁻¹ v = [v₁, (v₂ − D₂₁ v₁) / D₂₂] (D lower triangular with D₁₁ = 1, equ14).
#[must_use]
pub fn d_inverse(terms: &ObserverTerms, v: &[f64; 2]) -> [f64; 2] {
    [v[0], (v[1] - terms.d21 * v[0]) / terms.d22]
}
