//! The designs the followers can run and the correction w of the repaired design
//! (`docs/repaired_design.md`, labels rp-NN) and of the heterogeneous design
//! (`docs/heterogeneous_design.md`, labels hd-NN): follower i keeps a correction w_i ∈ R² and
//! uses x' = x − w (rp-01) and ẑ' = ẑ − ẇ (rp-04) wherever the paper uses x and ẑ; the
//! feedback part of ẇ_i is computed from measured and received **angles** only (rp-02),
//! (rp-03), (rp-12), with an integral σ_i (rp-10) when β > 0; the heterogeneous design adds
//! the feed-forward (hd-03) from its leader observer. The paper's design is w ≡ 0.

use serde::{Deserialize, Serialize};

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
        /// k_{o,3} of the extended-state observer (hd-09) (1/s³): 0 < k_{o,3} < k_{o,1} k_{o,2};
        /// omitted or null = none.
        #[serde(default)]
        ko3: Option<f64>,
        /// Whom the law and ẇ_i compare follower i with: `"graph"` (default) or `"local"`
        /// (hd-12: its own estimate of the leader; `docs/heterogeneous_design.md` §6).
        #[serde(default, skip_serializing_if = "PositionLoop::is_graph")]
        position_loop: PositionLoop,
    },
}

/// The heterogeneous design's position loop (hd-12).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PositionLoop {
    /// The law and ẇ_i read the in-neighbours' and the leader's messages: a consensus over
    /// the graph.
    #[default]
    Graph,
    /// The law and ẇ_i read the follower's virtual leader alone (its own estimate η_i of the
    /// leader, with P̂₀ᵢ), b = 1; the leader observer still reads the graph.
    Local,
}

impl PositionLoop {
    /// True for the default, the graph.
    #[must_use]
    pub fn is_graph(&self) -> bool {
        *self == Self::Graph
    }
}

impl From<PositionLoop> for elsync_follower::PositionLoop {
    fn from(p: PositionLoop) -> Self {
        match p {
            PositionLoop::Graph => Self::Graph,
            PositionLoop::Local => Self::Local,
        }
    }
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

/// The resolved correction law of one follower (γ known); the follower crate computes ẇ_i
/// from it ([`elsync_follower::Correction::rate`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Correction {
    /// γ > 0 of (rp-02).
    pub gamma: f64,
    /// c > 0 of (rp-12), `None` for no saturation.
    pub saturation: Option<f64>,
    /// β > 0 of the integral term (rp-10), `None` for none (the repaired design).
    pub beta: Option<f64>,
}
