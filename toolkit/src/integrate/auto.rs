//! `"kind": "auto"`: an explicit method while the loop is not stiff, the BDF once it is,
//! judged by an estimate of stiffness at the start and again during the explicit phase.
//!
//! The test compares
//! - ρ, the spectral radius of J = ∂f/∂y, by 30 steps of the power iteration on the sparse J
//!   ([`SparseJacobian::jacobian`]) from a fixed start vector: ρ ≈ (‖J³⁰v‖/‖v‖)^{1/30}
//!   (this converges to ρ for complex dominant pairs too; the factor c^{1/30} of the start
//!   vector's weight c is the estimate's error),
//! - with β, the explicit method's stability interval on the negative real axis: 6.1 for
//!   DOP853 (the constant of Hairer's `dop853.f` stiffness test, used for rtol < 1e-6) and 3.3
//!   for DoPri5 (otherwise).
//!
//! At t₀ ([`decide`]) the step is h_tol, the step the explicit method would take for the
//! tolerance: Hairer's starting-step estimate (Hairer, Nørsett, Wanner, *Solving ODEs I*,
//! II.4) for the method's order p, h = min(100 h₀, (0.01/max(‖f‖, ‖f′‖))^{1/(p+1)}) in the
//! scaled norm of the tolerances, capped at the horizon. When ρ·h_tol > β the explicit method
//! would be held by stability from the start and the BDF runs the whole horizon.
//!
//! Otherwise the explicit method starts, and every [`CHECK_STEPS`] accepted steps ρ is
//! estimated again at the current state and compared with the mean accepted step h̄ of those
//! steps: when ρ·h̄ > [`HELD`]·β at [`STRIKES`] checks in a row, the explicit steps are held
//! by stability (an explicit method at its stability limit takes ρh ≈ β, with step-size
//! rejections), and the BDF takes over from there to t₁ at the same tolerances. On the
//! paper's loop (tanh, ε = 0.01) at rtol = 1e-6, atol = 1e-8 this happens once the sliding
//! variables are inside their boundary layer: sampled every 250 DoPri5 steps, ρh is 1.6 at
//! t = 0.7 s and 2.1–3.4 from 1.2 s on (ρ ≈ 710–760 s⁻¹), so the BDF takes over at ≈ 1.5 s and
//! the 20 s run needs 5,958 evaluations instead of DoPri5's 30,943. A directed ring of 100
//! followers at rtol = atol = 1e-6 reaches ρh ≈ 3.4–3.8 from t ≈ 5 s. A loop that is not
//! stiff pays only the checks (one Jacobian and 30 products J·v every [`CHECK_STEPS`] steps,
//! counted in [`Stats::jacobian_evaluations`]).
//!
//! An explicit step that falls below rounding level hands over too: a transient faster than
//! the explicit method can follow (a pinning weight of 1e8 on one follower: ρ ≈ 6.5e8 s⁻¹,
//! h_tol ≈ 7.5e-13 s, so the test at t₀ picks DoPri5 by accuracy, whose step then underflows
//! at t₀) is the BDF's from there.
//!
//! The BDF is diffsol's on dense matrices ([`implicit::integrate_analytic`]) for at most
//! [`DENSE_BDF_STATES`] states, the sparse one ([`super::sparse_bdf`]) above, both on the
//! system's analytic Jacobian. The BDF's step budget is what the explicit phase left of
//! `max_steps`.

use super::implicit::{self, Method};
use super::jacobian::{Pattern, SparseJacobian};
use super::ode::{IntegrateError, Reached, Stats, Tolerances};
use super::{dop853, dopri5, sparse_bdf};

/// Accepted explicit steps between two stiffness checks.
pub const CHECK_STEPS: usize = 50;

/// The fraction of β above which ρ·h̄ counts as held by stability.
pub const HELD: f64 = 0.6;

/// Consecutive checks held by stability before the BDF takes over.
pub const STRIKES: usize = 2;

/// Up to this many states the BDF is the dense one, above it the sparse one. Measured on
/// directed rings (paper's gains, rtol = atol = 1e-6, 20 s, median of 5 runs of `bench sim`,
/// both BDFs with the same reuse intervals): 5 followers (46 states) dense 0.036 s against
/// sparse 0.065 s, 7 followers (64 states) 0.081 s against 0.110 s, 11 followers (100 states)
/// 0.31 s against 0.15 s, 20 followers 1.70 s against 0.50 s; a ring of 4 (37 states,
/// atol = 1e-8) 0.025 s against 0.057 s. Those dense runs assembled J from differences (the
/// `bdf` kind); `auto`'s dense BDF takes the analytic J, which saves the n + 1 evaluations of
/// each assembly, so the dense side can only be faster than measured.
pub const DENSE_BDF_STATES: usize = 64;

/// Power-iteration steps of the spectral-radius estimate.
const POWER_STEPS: usize = 30;

/// What the stiffness test chose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Choice {
    /// DoPri5 (rtol ≥ 1e-6).
    Dopri5,
    /// DOP853 (rtol < 1e-6).
    Dop853,
    /// The BDF from the start (dense or sparse by size).
    Implicit,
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
    let rho = SpectralRadius::new(sys).at(sys, t0, y);
    let h = explicit_step(sys, t0, y, tol, order, t1 - t0);
    let choice = if rho * h > beta {
        Choice::Implicit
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

/// Integrates with the method [`decide`] picks at t₀, handing an explicit run over to the
/// BDF once it is held by stability or its step underflows (module doc), calling
/// `after_step` after every accepted step of either phase. The counts are the sums over both
/// phases.
///
/// # Errors
/// Those of the methods run.
pub fn integrate<S: SparseJacobian, E>(
    sys: &mut S,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    tol: &Tolerances,
    mut after_step: impl FnMut(&mut S, f64, &[f64]) -> Result<(), E>,
) -> Result<Stats, IntegrateError<E>> {
    let decision = decide(sys, t0, y, t1, tol);
    let mut monitor = Monitor::new(t0, decision.stability_interval);
    let stop = |sys: &mut S, t: f64, y: &[f64]| monitor.held(sys, t, y);
    let (mut stats, reached) = match decision.choice {
        Choice::Implicit => (Stats::default(), Reached::Stopped(t0)),
        Choice::Dopri5 => dopri5::integrate_until(sys, y, t0, t1, tol, &mut after_step, stop)?,
        Choice::Dop853 => dop853::integrate_until(sys, y, t0, t1, tol, &mut after_step, stop)?,
    };
    let t = match reached {
        Reached::End => t1,
        Reached::Stopped(t) | Reached::Underflow(t) => t,
    };
    // The test at t₀: two evaluations of f and one Jacobian; the checks: one Jacobian each.
    stats += Stats {
        rhs_evaluations: 2,
        jacobian_evaluations: 1 + monitor.checks,
        ..Stats::default()
    };
    if t < t1 {
        let used = stats.steps + stats.rejected;
        let left = Tolerances {
            max_steps: tol.max_steps.saturating_sub(used),
            ..*tol
        };
        stats += bdf(sys, y, t, t1, &left, after_step).map_err(|e| match e {
            // The whole run's limit: the explicit phase's steps and the BDF's add up to it.
            IntegrateError::TooManySteps { t: at, .. } => IntegrateError::TooManySteps {
                max_steps: tol.max_steps,
                t: at,
            },
            IntegrateError::Implicit { t: at, message } => IntegrateError::Implicit {
                t: at,
                message: format!(
                    "{message} (the BDF took over at t = {t} s with {} of max_steps = {} left)",
                    left.max_steps, tol.max_steps
                ),
            },
            other => other,
        })?;
    }
    Ok(stats)
}

/// The BDF from t to t1: dense up to [`DENSE_BDF_STATES`] states, sparse above.
fn bdf<S: SparseJacobian, E>(
    sys: &mut S,
    y: &mut [f64],
    t: f64,
    t1: f64,
    tol: &Tolerances,
    after_step: impl FnMut(&mut S, f64, &[f64]) -> Result<(), E>,
) -> Result<Stats, IntegrateError<E>> {
    if y.len() <= DENSE_BDF_STATES {
        implicit::integrate_analytic(sys, y, t, t1, tol, Method::Bdf, after_step)
    } else {
        sparse_bdf::integrate(sys, y, t, t1, tol, after_step)
    }
}

/// The stiffness checks of the explicit phase (module doc).
struct Monitor {
    /// β of the explicit method.
    beta: f64,
    /// Accepted steps since the last check.
    steps: usize,
    /// The time of the last check.
    since: f64,
    /// Consecutive checks held by stability.
    strikes: usize,
    /// Checks made.
    checks: usize,
    /// The estimate, made at the first check.
    radius: Option<SpectralRadius>,
}

impl Monitor {
    fn new(t0: f64, beta: f64) -> Self {
        Self {
            beta,
            steps: 0,
            since: t0,
            strikes: 0,
            checks: 0,
            radius: None,
        }
    }

    /// Counts an accepted step ending at (t, y); true when the BDF should take over.
    fn held<S: SparseJacobian>(&mut self, sys: &mut S, t: f64, y: &[f64]) -> bool {
        self.steps += 1;
        if self.steps < CHECK_STEPS {
            return false;
        }
        let mean_step = (t - self.since) / self.steps as f64;
        (self.steps, self.since) = (0, t);
        self.checks += 1;
        let radius = self.radius.get_or_insert_with(|| SpectralRadius::new(sys));
        if radius.at(sys, t, y) * mean_step > HELD * self.beta {
            self.strikes += 1;
        } else {
            self.strikes = 0;
        }
        self.strikes >= STRIKES
    }
}

/// The spectral-radius estimate of one system: its Jacobian's pattern (made once: it is the
/// graph's, the same at every state) and a buffer for the Jacobian's values.
struct SpectralRadius {
    pattern: Pattern,
    values: Vec<f64>,
}

impl SpectralRadius {
    fn new<S: SparseJacobian>(sys: &S) -> Self {
        let pattern = sys.pattern();
        let values = vec![0.0; pattern.columns.len()];
        Self { pattern, values }
    }

    /// (‖J^k v‖/‖v‖)^{1/k} for J = J(t, y), k = [`POWER_STEPS`], v = (1, −1/2, 1/3, …)
    /// (fixed, with every entry nonzero).
    fn at<S: SparseJacobian>(&mut self, sys: &mut S, t: f64, y: &[f64]) -> f64 {
        let Self { pattern, values } = self;
        sys.jacobian(t, y, values);
        power_iteration(pattern, values, y.len())
    }
}

/// The growth rate of [`POWER_STEPS`] products J·v from the fixed start vector (see
/// [`SpectralRadius::at`]).
fn power_iteration(pattern: &Pattern, values: &[f64], n: usize) -> f64 {
    let mut v: Vec<f64> = (0..n)
        .map(|i| (if i % 2 == 0 { 1.0 } else { -1.0 }) / (1 + i % 7) as f64)
        .collect();
    let mut log_growth = 0.0;
    let mut next = vec![0.0; n];
    for _ in 0..POWER_STEPS {
        let before = norm(&v);
        pattern.multiply(values, &v, &mut next);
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
