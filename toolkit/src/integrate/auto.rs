//! `"kind": "auto"`: an explicit or the sparse implicit method, chosen at the start by an
//! estimate of stiffness.
//!
//! At (t₀, y₀) it estimates
//! - ρ, the spectral radius of J = ∂f/∂y, by 30 steps of the power iteration on the sparse J
//!   ([`SparseJacobian::jacobian`]) from a fixed start vector: ρ ≈ (‖J³⁰v‖/‖v‖)^{1/30}
//!   (this converges to ρ for complex dominant pairs too; the factor c^{1/30} of the start
//!   vector's weight c is the estimate's error);
//! - h_tol, the step the explicit method would take for the tolerance: Hairer's starting-step
//!   estimate (Hairer, Nørsett, Wanner, *Solving ODEs I*, II.4) for the method's order p,
//!   h = min(100 h₀, (0.01/max(‖f‖, ‖f′‖))^{1/(p+1)}) in the scaled norm of the tolerances,
//!   capped at the horizon.
//!
//! The explicit method is DOP853 for rtol < 1e-6 and DoPri5 otherwise; its stability interval
//! on the negative real axis is β = 6.1 (DOP853, the constant of Hairer's `dop853.f`
//! stiffness test) or 3.3 (DoPri5). When ρ·h_tol > β, the explicit method would already be
//! held by stability rather than by the tolerance, and the sparse BDF
//! ([`super::sparse_bdf`]) is chosen. The test is made once, at t₀: a loop whose stiffness
//! appears later (the paper's loop once the sliding variables reach their boundary layer) is
//! judged by its start.

use super::jacobian::SparseJacobian;
use super::ode::{IntegrateError, Stats, Tolerances};
use super::{dop853, dopri5, sparse_bdf};

/// Power-iteration steps of the spectral-radius estimate.
const POWER_STEPS: usize = 30;

/// What the stiffness test chose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Choice {
    /// DoPri5 (rtol ≥ 1e-6).
    Dopri5,
    /// DOP853 (rtol < 1e-6).
    Dop853,
    /// The sparse BDF.
    SparseBdf,
}

/// The stiffness test's figures and its choice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision {
    /// The estimate of ρ(J) at (t₀, y₀) (1/s).
    pub spectral_radius: f64,
    /// The explicit method's tolerance step h_tol (s).
    pub explicit_step: f64,
    /// Its stability interval β.
    pub stability_interval: f64,
    /// What was chosen.
    pub choice: Choice,
}

/// The stiffness test of the module doc at (t0, y) for the horizon t1 − t0.
pub fn decide<S: SparseJacobian>(
    sys: &mut S,
    t0: f64,
    y: &[f64],
    t1: f64,
    tol: &Tolerances,
) -> Decision {
    let (explicit, order, beta) = if tol.rtol < 1e-6 {
        (Choice::Dop853, 8, 6.1)
    } else {
        (Choice::Dopri5, 5, 3.3)
    };
    let rho = spectral_radius(sys, t0, y);
    let h = explicit_step(sys, t0, y, tol, order, t1 - t0);
    let choice = if rho * h > beta {
        Choice::SparseBdf
    } else {
        explicit
    };
    Decision {
        spectral_radius: rho,
        explicit_step: h,
        stability_interval: beta,
        choice,
    }
}

/// Integrates with the method [`decide`] picks, calling `after_step` after every accepted
/// step.
///
/// # Errors
/// Those of the chosen method.
pub fn integrate<S: SparseJacobian, E>(
    sys: &mut S,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    tol: &Tolerances,
    after_step: impl FnMut(&mut S, f64, &[f64]) -> Result<(), E>,
) -> Result<Stats, IntegrateError<E>> {
    match decide(sys, t0, y, t1, tol).choice {
        Choice::Dopri5 => dopri5::integrate(sys, y, t0, t1, tol, after_step),
        Choice::Dop853 => dop853::integrate(sys, y, t0, t1, tol, after_step),
        Choice::SparseBdf => sparse_bdf::integrate(sys, y, t0, t1, tol, after_step),
    }
}

/// (‖J^k v‖/‖v‖)^{1/k} for k = [`POWER_STEPS`], v = (1, −1/2, 1/3, …) (fixed, with every
/// entry nonzero).
fn spectral_radius<S: SparseJacobian>(sys: &mut S, t: f64, y: &[f64]) -> f64 {
    let pattern = sys.pattern();
    let mut values = vec![0.0; pattern.columns.len()];
    sys.jacobian(t, y, &mut values);
    let mut v: Vec<f64> = (0..y.len())
        .map(|i| (if i % 2 == 0 { 1.0 } else { -1.0 }) / (1 + i % 7) as f64)
        .collect();
    let mut log_growth = 0.0;
    let mut next = vec![0.0; y.len()];
    for _ in 0..POWER_STEPS {
        let before = norm(&v);
        pattern.multiply(&values, &v, &mut next);
        let after = norm(&next);
        if !(after > 0.0 && after.is_finite()) {
            return if after == 0.0 { 0.0 } else { f64::INFINITY };
        }
        log_growth += (after / before).ln();
        for (vi, ni) in v.iter_mut().zip(&next) {
            *vi = ni / after;
        }
    }
    (log_growth / POWER_STEPS as f64).exp()
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Hairer's starting step for order `order` at (t, y), capped at `span`.
fn explicit_step<S: SparseJacobian>(
    sys: &mut S,
    t: f64,
    y: &[f64],
    tol: &Tolerances,
    order: i32,
    span: f64,
) -> f64 {
    let n = y.len();
    let scale: Vec<f64> = y.iter().map(|v| tol.atol + tol.rtol * v.abs()).collect();
    let rms = |v: &[f64]| {
        (v.iter()
            .zip(&scale)
            .map(|(x, s)| (x / s).powi(2))
            .sum::<f64>()
            / n.max(1) as f64)
            .sqrt()
    };
    let mut f0 = vec![0.0; n];
    sys.rhs(t, y, &mut f0);
    let (d0, d1) = (rms(y), rms(&f0));
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    }
    .min(span);
    let y1: Vec<f64> = y.iter().zip(&f0).map(|(a, b)| a + h0 * b).collect();
    let mut f1 = vec![0.0; n];
    sys.rhs(t + h0, &y1, &mut f1);
    let diff: Vec<f64> = f1.iter().zip(&f0).map(|(a, b)| (a - b) / h0).collect();
    let d2 = rms(&diff);
    let h1 = if d1.max(d2) <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(1.0 / f64::from(order + 1))
    };
    (100.0 * h0).min(h1).min(span)
}
