//! The velocity observers of follower i: eq. (ob-03) for (x₁, z₁) and eq. (ob-08) for
//! (x₂, z₂). They use only the measured x (from positions), the applied u and q₂.

/// Observer state (x̂ᵢ, ẑᵢ).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ObserverState {
    /// x̂ᵢ.
    pub xhat: [f64; 2],
    /// ẑᵢ.
    pub zhat: [f64; 2],
}

/// Observer gains k_{o,1}, k_{o,2} > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverGains {
    /// k_{o,1}.
    pub ko1: f64,
    /// k_{o,2}.
    pub ko2: f64,
}

impl From<&elsync_gains::Gains> for ObserverGains {
    /// The observer part of a gain set.
    fn from(g: &elsync_gains::Gains) -> Self {
        ObserverGains {
            ko1: g.ko1,
            ko2: g.ko2,
        }
    }
}

/// The model terms the observer needs at q₂: δ(q₂) of eq. (equ2a-1) and the second row
/// (D₂₁, D₂₂) of D(q) of eq. (equ14). The controller evaluates them at its measured q₂
/// together with its other model terms.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ObserverTerms {
    /// δ(q₂).
    pub delta: f64,
    /// D₂₁(q₂).
    pub d21: f64,
    /// D₂₂(q₂).
    pub d22: f64,
}

/// The observer's time derivative (d x̂/dt, d ẑ/dt):
/// eq. (ob-03): dx̂₁ = −k_{o,1}(x̂₁ − x₁) + ẑ₁, dẑ₁ = −k_{o,2}(x̂₁ − x₁) + u₁;
/// eq. (ob-08): dx̂₂ = −k_{o,1}(x̂₂ − x₂) + ẑ₂,
/// dẑ₂ = −k_{o,2}(x̂₂ − x₂) + δ(q₂) ẑ₁² + D₂₁ u₁ + D₂₂ u₂.
#[must_use]
pub fn observer_rate(
    state: &ObserverState,
    x: &[f64; 2],
    u: &[f64; 2],
    terms: &ObserverTerms,
    gains: &ObserverGains,
) -> ObserverState {
    let xt = crate::sim::vec2::sub(&state.xhat, x);
    ObserverState {
        xhat: [
            -gains.ko1 * xt[0] + state.zhat[0],
            -gains.ko1 * xt[1] + state.zhat[1],
        ],
        zhat: [
            -gains.ko2 * xt[0] + u[0],
            -gains.ko2 * xt[1]
                + terms.delta * state.zhat[0] * state.zhat[0]
                + terms.d21 * u[0]
                + terms.d22 * u[1],
        ],
    }
}
