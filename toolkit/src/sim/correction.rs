//! The correction w of the repaired design (`docs/repaired_design.md`, labels rp-NN) and of
//! the heterogeneous design (`docs/heterogeneous_design.md`, labels hd-NN): follower i keeps a
//! correction w_i ∈ R² and uses x' = x − w (rp-01) and ẑ' = ẑ − ẇ (rp-04) wherever the paper
//! uses x and ẑ; the feedback part of ẇ_i is computed from measured and received **angles**
//! only (rp-02), (rp-03), (rp-12), with an integral σ_i of the disagreement (rp-10) when
//! β > 0. The heterogeneous design adds the feed-forward (hd-03) from its leader observer.
//! The paper's design is w ≡ 0.

use serde::{Deserialize, Serialize};

use crate::sim::x_map::X2Map;

/// Which control law the followers run.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Design {
    /// The paper's law (cd-02)…(eq_r2_in), no extra state.
    #[default]
    Paper,
    /// The paper's law on corrected signals (rp-01)…(rp-04).
    Repaired {
        /// γ of (rp-02): a number > 0 or `"auto"`, the proposal (rp-09).
        gamma: GammaSpec,
        /// c of (rp-12) (rad): the disagreements are clamped at ±c; omitted or null = none.
        #[serde(default)]
        saturation: Option<f64>,
    },
    /// The repaired design with the mismatch feed-forward (hd-03), (hd-04) from a distributed
    /// observer of the leader's exosystem (hd-02), and the integral term (rp-10): positions
    /// converge for arms that differ (`docs/heterogeneous_design.md`).
    Heterogeneous {
        /// γ of (rp-02): a number > 0 or `"auto"` (rp-09).
        gamma: GammaSpec,
        /// μ of the leader observer (hd-02): a number > 0 or `"auto"` (hd-08: μ = 2γ).
        mu: GammaSpec,
        /// β of the integral term (rp-10): a number > 0 or `"auto"` (γ min Re λ(L+B) / 4);
        /// omitted or null = no integral term.
        #[serde(default)]
        beta: Option<GammaSpec>,
        /// c of (rp-12) (rad), as in the repaired design; omitted or null = none.
        #[serde(default)]
        saturation: Option<f64>,
    },
}

impl Design {
    /// True for the paper's design.
    #[must_use]
    pub fn is_paper(&self) -> bool {
        matches!(self, Self::Paper)
    }
}

/// γ (or μ, β) as the scenario gives it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum GammaSpec {
    /// `"auto"`: `elsync_gains::repair::propose` for the scenario's graph and κ.
    Auto(Auto),
    /// An explicit γ > 0.
    Value(f64),
}

/// A number or `"auto"`, with a message that says so (serde's untagged enums name the Rust
/// type instead).
impl<'de> Deserialize<'de> for GammaSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Spec;
        impl serde::de::Visitor<'_> for Spec {
            type Value = GammaSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a number > 0 or \"auto\"")
            }
            fn visit_f64<E>(self, v: f64) -> Result<GammaSpec, E> {
                Ok(GammaSpec::Value(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<GammaSpec, E> {
                Ok(GammaSpec::Value(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<GammaSpec, E> {
                Ok(GammaSpec::Value(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<GammaSpec, E> {
                match v {
                    "auto" => Ok(GammaSpec::Auto(Auto::Auto)),
                    _ => Err(E::invalid_value(serde::de::Unexpected::Str(v), &self)),
                }
            }
        }
        d.deserialize_any(Spec)
    }
}

/// The string `"auto"`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Auto {
    /// `"auto"`.
    Auto,
}

/// The resolved correction law of one follower (γ known).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Correction {
    /// γ > 0 of (rp-02).
    pub gamma: f64,
    /// c > 0 of (rp-12), `None` for no saturation.
    pub saturation: Option<f64>,
    /// β > 0 of the integral term (rp-10), `None` for none (the repaired design).
    pub beta: Option<f64>,
}

/// The rates of a follower's correction states at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CorrectionRate {
    /// ẇ_i (rp-02), with the feed-forward ẇ_ff (hd-03) in the heterogeneous design.
    pub w: [f64; 2],
    /// σ̇_i of the integral term (rp-10), zero without it.
    pub sigma: [f64; 2],
    /// ẅ_ff (hd-04), the feed-forward's own rate, which the law adds to v; zero without the
    /// feed-forward.
    pub feedforward_rate: [f64; 2],
}

impl Correction {
    /// eq. (rp-02), (rp-03), (rp-12): ẇ_i = −γ [M₁₁(q_i2) sat_c(e_ir1), T₂₂(q_i2)
    /// sat_c(ζ_ir / T₂₂(q_i2))] with e_ir1 = Σ a_ij (q_i1 − q_j1) + b_i (q_i1 − q₀1) and
    /// ζ_ir = Σ a_ij (X₂ᵢ(q_i2) − X₂ᵢ(q_j2)) + b_i (X₂ᵢ(q_i2) − X₂ᵢ(q₀2)), X₂ᵢ = `x2_map`
    /// (follower i's own map applied to the received angles). `m11` and `t22` are M₁₁(q_i2)
    /// and T₂₂(q_i2) of follower i's model at its measured q_i2; `senders` are the weighted
    /// received angles (a_ij, q_j) and (b_i, q₀): the measured and received angles, nothing
    /// else, so no velocity can enter. With the integral term (rp-10) the disagreement d of
    /// each joint (sat_c(e_ir1) and sat_c(ζ_ir / T₂₂)) is added to σ_i in ẇ_i, and σ̇_i = β d.
    #[must_use]
    pub fn rate(
        &self,
        q: &[f64; 2],
        m11: f64,
        t22: f64,
        x2_map: &X2Map,
        senders: impl Iterator<Item = (f64, [f64; 2])>,
        sigma: &[f64; 2],
    ) -> CorrectionRate {
        let own_x2 = x2_map.x2(q[1]);
        let mut e1 = 0.0;
        let mut zeta = 0.0;
        for (a, qj) in senders {
            e1 += a * (q[0] - qj[0]);
            zeta += a * (own_x2 - x2_map.x2(qj[1]));
        }
        let sat = |v: f64| self.saturation.map_or(v, |c| v.clamp(-c, c));
        let d = [sat(e1), sat(zeta / t22)];
        let (w, sigma_rate) = match self.beta {
            None => (d, [0.0; 2]),
            Some(beta) => ([d[0] + sigma[0], d[1] + sigma[1]], [beta * d[0], beta * d[1]]),
        };
        CorrectionRate {
            w: [-self.gamma * m11 * w[0], -self.gamma * t22 * w[1]],
            sigma: sigma_rate,
            feedforward_rate: [0.0; 2],
        }
    }
}
