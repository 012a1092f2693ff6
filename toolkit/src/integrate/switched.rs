//! An explicit start and a stiff finish: DOP853 ([`super::dop853`]) from t₀ to a given
//! hand-over time, diffsol's BDF ([`super::implicit`]) from there to t₁, both at the same
//! tolerances.
//!
//! Meant for loops with a non-stiff transient followed by a stiff steady phase. On the
//! paper's loop (tanh, ε = 0.01) the first second is a transient with sharp switching layers
//! and Jacobian eigenvalues of real part up to +30: both methods are limited by accuracy, and
//! order 8 takes much longer steps than BDF's order 5 (at rtol = atol = 5e-12: 1.24 ms
//! against 0.16 ms over 0.5–1 s, 1.2 against 0.44 ms over 1–1.5 s). Once the sliding
//! variables are inside the boundary layer the spectrum reaches −727 and −372 ± 280i while
//! the solution is smooth, and BDF's steps are the longer ones (10 ms against 1.75 ms over
//! 5–20 s) at ≈ 1.55 evaluations each (Jacobians included) against DOP853's 12. The
//! hand-over time is the caller's: the method does not detect the change itself (Hairer's
//! stiffness test, h·ρ > 6.1 for DOP853, never fires on that loop: h·ρ stays below 2 at
//! rtol = atol = 1e-11).

use super::dop853;
use super::implicit::{self, Method};
use super::ode::{default_max_steps, IntegrateError, OdeSystem, Stats, Tolerances};
use super::step::below_rounding;

/// Tolerances of both phases and the hand-over time.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Switched {
    /// Relative tolerance of both phases.
    pub rtol: f64,
    /// Absolute tolerance of both phases.
    pub atol: f64,
    /// Upper bound on the steps of the whole run, both phases together (as
    /// [`Tolerances::max_steps`]).
    #[serde(default = "default_max_steps")]
    pub max_steps: usize,
    /// When DOP853 hands over to BDF (s, on the integration's own clock).
    pub switch_at: f64,
}

impl Switched {
    /// Both phases' tolerances.
    #[must_use]
    pub fn tolerances(&self) -> Tolerances {
        Tolerances {
            rtol: self.rtol,
            atol: self.atol,
            max_steps: self.max_steps,
        }
    }
}

/// Integrates `sys` from `t0` to `t1`: DOP853 up to `opts.switch_at` (clamped to [t0, t1];
/// within rounding level of an end, at that end), BDF after it, calling
/// `after_step(sys, t, y)` after every accepted step of either (the last one lands on t1).
/// The returned counts are the sums over both phases, and `opts.max_steps` bounds their sum:
/// the BDF may take what the DOP853 left.
///
/// # Errors
/// Those of [`dop853::integrate`] and [`implicit::integrate`]; a step limit is the run's
/// ([`IntegrateError::TooManySteps`] with `opts.max_steps`).
pub fn integrate<S: OdeSystem, E>(
    sys: &mut S,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    opts: &Switched,
    mut after_step: impl FnMut(&mut S, f64, &[f64]) -> Result<(), E>,
) -> Result<Stats, IntegrateError<E>> {
    let tol = opts.tolerances();
    // A phase below rounding level is none (diffsol refuses to start at its stop time).
    let switch = match opts.switch_at.clamp(t0, t1) {
        s if below_rounding(t1 - s, t1) => t1,
        s if below_rounding(s - t0, t0) => t0,
        s => s,
    };
    let mut stats = Stats::default();
    if switch > t0 {
        stats = dop853::integrate(sys, y, t0, switch, &tol, &mut after_step)?;
    }
    if t1 > switch {
        let too_many = |t| IntegrateError::TooManySteps {
            max_steps: tol.max_steps,
            t,
        };
        let left = match tol.max_steps.checked_sub(stats.steps + stats.rejected) {
            Some(left) if left > 0 => left,
            _ => return Err(too_many(switch)),
        };
        let bdf = Tolerances {
            max_steps: left,
            ..tol
        };
        stats += implicit::integrate(sys, y, switch, t1, &bdf, Method::Bdf, &mut after_step)
            .map_err(|e| match e {
                IntegrateError::TooManySteps { t, .. } => too_many(t),
                e => e,
            })?;
    }
    Ok(stats)
}
