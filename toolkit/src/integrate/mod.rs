//! Time integrators for the continuous mode: fixed-step classical RK4 ([`rk4`]), the
//! adaptive embedded Dormand–Prince pairs 5(4) ([`dopri5`]) and 8(5,3) ([`dop853`]) with
//! error control, diffsol's stiff implicit BDF and ESDIRK3(4) methods ([`implicit`]), and
//! DOP853 followed by BDF from a given time ([`switched`]).

pub mod dop853;
pub mod dopri5;
pub mod implicit;
pub mod rk4;
pub mod switched;

/// Tolerances and limits of an adaptive integration (every adaptive method takes them:
/// [`dopri5`], [`dop853`], [`implicit`], [`switched`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Upper bound on the number of accepted plus rejected steps.
    #[serde(default = "default_max_steps")]
    pub max_steps: usize,
}

pub(crate) fn default_max_steps() -> usize {
    10_000_000
}

/// An ODE y' = f(t, y). `rhs` takes `&mut self` so systems can keep scratch buffers.
pub trait OdeSystem {
    /// The length of y.
    fn dim(&self) -> usize;
    /// Writes f(t, y) into `dy`.
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]);
}

/// Work done by an integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (adaptive methods).
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: usize,
}

/// Why an integration stopped early.
#[derive(Debug, thiserror::Error)]
pub enum IntegrateError<E> {
    /// The per-step callback asked to stop (e.g. a diverging state).
    #[error(transparent)]
    Stopped(E),
    /// The adaptive step size fell below the smallest representable step at time `t`.
    #[error("step size underflow at t = {t} s (the solution is not smooth enough here)")]
    StepSizeUnderflow {
        /// Where it happened (s).
        t: f64,
    },
    /// More than the allowed number of steps were needed.
    #[error("more than {max_steps} steps needed (stopped at t = {t} s)")]
    TooManySteps {
        /// The limit.
        max_steps: usize,
        /// Where it stopped (s).
        t: f64,
    },
    /// The implicit solver (diffsol) reported a failure.
    #[error("implicit solver failed at t = {t} s: {message}")]
    Implicit {
        /// The solver time when it failed (s).
        t: f64,
        /// diffsol's message.
        message: String,
    },
}

/// The step an adaptive method tries from `t`: `h`, shortened to land on `t1`.
///
/// # Errors
/// [`IntegrateError::TooManySteps`] once `stats` has used up `max_steps` (accepted plus
/// rejected), [`IntegrateError::StepSizeUnderflow`] when the step is below rounding level at `t`.
pub(crate) fn next_step<E>(
    t: f64,
    h: f64,
    t1: f64,
    stats: &Stats,
    max_steps: usize,
) -> Result<f64, IntegrateError<E>> {
    if stats.steps + stats.rejected >= max_steps {
        return Err(IntegrateError::TooManySteps { max_steps, t });
    }
    let h = if t + h > t1 { t1 - t } else { h };
    if h <= 1e-14 * t.abs().max(1.0) {
        return Err(IntegrateError::StepSizeUnderflow { t });
    }
    Ok(h)
}

/// out ← y + h Σⱼ aⱼ kⱼ over the stages kⱼ of an explicit Runge–Kutta step (zero aⱼ skipped).
pub(crate) fn combine(out: &mut [f64], y: &[f64], h: f64, a: &[f64], k: &[Vec<f64>]) {
    out.copy_from_slice(y);
    for (aj, kj) in a.iter().zip(k) {
        if *aj != 0.0 {
            axpy(out, h * aj, kj);
        }
    }
}

/// y ← y + a·x.
pub(crate) fn axpy(y: &mut [f64], a: f64, x: &[f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}
