//! The Dormand–Prince 5(4) embedded pair (FSAL) with a standard error controller:
//! the mixed error norm ‖e‖ = RMS(eᵢ / (atol + rtol·max(|yᵢ|, |ŷᵢ|))), accept when ‖e‖ ≤ 1,
//! h ← h·clamp(0.9‖e‖^{−1/5}, 0.2, 5) (Hairer, Nørsett, Wanner, *Solving ODEs I*, II.4).

use super::ode::{IntegrateError, OdeSystem, Reached, Stats, Tolerances};
use super::step::{self, Control, Pair, Solution};

/// The pair: its last stage's row holds the fifth-order weights (first same as last).
const PAIR: Pair<7> = Pair {
    c: C,
    a: A,
    solution: Solution::LastStage,
    error_norm,
    control: Control {
        order: 5.0,
        shrink: 0.2,
        grow: 5.0,
        hold_after_reject: false,
    },
};

/// Nodes c_i of the 7 stages.
const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
/// Stage coefficients a_ij (row i = stage, j < i); row 6 holds the fifth-order weights.
const A: [[f64; 7]; 7] = [
    [0.0; 7],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
        0.0,
    ],
];
/// Fifth-order weights minus the embedded fourth-order weights.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Integrates `sys` from `t0` to `t1` with error control, calling `after_step(sys, t, y)` after
/// every accepted step (the last one lands on t1).
///
/// # Errors
/// [`IntegrateError::Stopped`] from the callback, [`IntegrateError::StepSizeUnderflow`],
/// [`IntegrateError::TooManySteps`].
pub fn integrate<S: OdeSystem, E>(
    sys: &mut S,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    tol: &Tolerances,
    after_step: impl FnMut(&mut S, f64, &[f64]) -> Result<(), E>,
) -> Result<Stats, IntegrateError<E>> {
    step::integrate(&PAIR, sys, y, t0, t1, tol, after_step)
}

/// As [`integrate`], but stops early after the first accepted step at which
/// `stop(sys, t, y)` (asked after `after_step`) is true, or where the step falls below
/// rounding level; returns the counts and where it ended, with y the state there.
///
/// # Errors
/// As [`integrate`], except a step size underflow ([`Reached::Underflow`]).
pub fn integrate_until<S: OdeSystem, E>(
    sys: &mut S,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    tol: &Tolerances,
    after_step: impl FnMut(&mut S, f64, &[f64]) -> Result<(), E>,
    stop: impl FnMut(&mut S, f64, &[f64]) -> bool,
) -> Result<(Stats, Reached), IntegrateError<E>> {
    step::integrate_until(&PAIR, sys, y, t0, t1, tol, after_step, stop)
}

/// The scaled RMS norm of the embedded error estimate h Σ Eⱼ kⱼ.
fn error_norm(y: &[f64], ynew: &[f64], k: &[Vec<f64>; 7], h: f64, tol: &Tolerances) -> f64 {
    let mut sum = 0.0;
    for i in 0..y.len() {
        let e: f64 = h * (0..7).map(|j| E[j] * k[j][i]).sum::<f64>();
        let scale = tol.atol + tol.rtol * y[i].abs().max(ynew[i].abs());
        sum += (e / scale).powi(2);
    }
    (sum / y.len().max(1) as f64).sqrt()
}
