//! The velocity observers of follower i: eq. (ob-03) for (x₁, z₁) and eq. (ob-08) for
//! (x₂, z₂). They use only the measured x (from positions), the applied u and q₂; at a sample
//! the observer is advanced over the period by one RK4 step with x, u and q₂ held.

use crate::vec2;

/// Observer state (x̂ᵢ, ẑᵢ).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ObserverState {
    /// x̂ᵢ.
    pub xhat: [f64; 2],
    /// ẑᵢ.
    pub zhat: [f64; 2],
}

/// Observer gains k_{o,1}, k_{o,2} > 0.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverGains {
    /// k_{o,1}.
    pub ko1: f64,
    /// k_{o,2}.
    pub ko2: f64,
}

/// The model terms the observer needs at q₂: δ(q₂) of eq. (equ2a-1) and the second row
/// (D₂₁, D₂₂) of D(q) of eq. (equ14). The controller evaluates them at its measured q₂
/// together with its other model terms.
#[repr(C)]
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
    let xt = vec2::sub(&state.xhat, x);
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

/// One classical RK4 step of [`observer_rate`] over `h` with x, u and the terms held:
/// k₁ = f(y), k₂ = f(y + h/2 k₁), k₃ = f(y + h/2 k₂), k₄ = f(y + h k₃),
/// y + h/6 (k₁ + 2(k₂ + k₃) + k₄) (the toolkit's plant stepper's operations, in its order).
#[must_use]
pub fn advance(
    state: &ObserverState,
    x: &[f64; 2],
    u: &[f64; 2],
    terms: &ObserverTerms,
    gains: &ObserverGains,
    h: f64,
) -> ObserverState {
    let f = |y: &[f64; 4]| {
        let o = ObserverState {
            xhat: [y[0], y[1]],
            zhat: [y[2], y[3]],
        };
        let r = observer_rate(&o, x, u, terms, gains);
        [r.xhat[0], r.xhat[1], r.zhat[0], r.zhat[1]]
    };
    let y = [state.xhat[0], state.xhat[1], state.zhat[0], state.zhat[1]];
    let y = crate::rk4::step(&y, h, f);
    ObserverState {
        xhat: [y[0], y[1]],
        zhat: [y[2], y[3]],
    }
}
