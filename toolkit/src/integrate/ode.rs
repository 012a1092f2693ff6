//! What every integrator shares: the ODE interface [`OdeSystem`], the [`Tolerances`] of the
//! adaptive methods, the work done ([`Stats`]) and why an integration stopped
//! ([`IntegrateError`]).

/// Tolerances and limits of an adaptive integration (every adaptive method takes them).
use elsync_gains::number::shortest as short_number;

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
    /// The flag by which the caller stops the integration (set from another thread), if
    /// any. The methods whose one step can take long (the dense implicit ones: a Jacobian of
    /// n products and an LU of O(n³)) look at it inside that work and stop with
    /// [`IntegrateError::Cancelled`]; every method's step callback can stop it between
    /// steps. Default: none.
    fn cancel_flag(&self) -> Option<std::sync::Arc<std::sync::atomic::AtomicBool>> {
        None
    }
}

/// Work done by an integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (adaptive methods).
    pub rejected: usize,
    /// Right-hand-side evaluations (those of a finite-difference Jacobian included).
    pub rhs_evaluations: usize,
    /// Jacobian evaluations of the implicit methods (absent from the JSON when zero: the
    /// explicit methods make none).
    #[serde(skip_serializing_if = "is_zero")]
    pub jacobian_evaluations: usize,
    /// Factorisations of the Newton matrix I − hγJ by the implicit methods (diffsol's linear
    /// solver setups, CVODE's `nsetups`; absent from the JSON when zero).
    #[serde(skip_serializing_if = "is_zero")]
    pub factorisations: usize,
}

impl std::ops::AddAssign for Stats {
    /// The counts of two phases of one integration, summed.
    fn add_assign(&mut self, other: Self) {
        self.steps += other.steps;
        self.rejected += other.rejected;
        self.rhs_evaluations += other.rhs_evaluations;
        self.jacobian_evaluations += other.jacobian_evaluations;
        self.factorisations += other.factorisations;
    }
}

/// True for 0 (a count the method does not make).
#[allow(clippy::trivially_copy_pass_by_ref)] // serde passes the field by reference
fn is_zero(count: &usize) -> bool {
    *count == 0
}

/// Where an explicit run that may end early (`integrate_until` of DoPri5 and DOP853) ended,
/// with y the state there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reached {
    /// t₁.
    End,
    /// The caller's `stop` held after the step ending at this time.
    Stopped(f64),
    /// The step fell below rounding level at this time (y is the last accepted state): the
    /// explicit method cannot go on, another may ([`IntegrateError::StepSizeUnderflow`] for a
    /// caller without one).
    Underflow(f64),
}

/// Why an integration stopped early.
#[derive(Debug, thiserror::Error)]
pub enum IntegrateError<E> {
    /// The per-step callback asked to stop (e.g. a diverging state).
    #[error(transparent)]
    Stopped(E),
    /// [`OdeSystem::cancelled`] held inside a step's work, at time `t` (the state of the
    /// step being attempted, not an accepted one).
    #[error("stopped at t = {} s at the caller's request", short_number(*t))]
    Cancelled {
        /// Where the step being attempted started (s).
        t: f64,
    },
    /// The adaptive step size fell below the smallest representable step at time `t`.
    #[error("step size underflow at t = {} s (the solution is not smooth enough here)", short_number(*t))]
    StepSizeUnderflow {
        /// Where it happened (s).
        t: f64,
    },
    /// More than the allowed number of steps were needed.
    #[error("more than {max_steps} steps needed (stopped at t = {} s)", short_number(*t))]
    TooManySteps {
        /// The limit.
        max_steps: usize,
        /// Where it stopped (s).
        t: f64,
    },
    /// The implicit solver (diffsol) reported a failure.
    #[error("implicit solver failed at t = {} s: {message}", short_number(*t))]
    Implicit {
        /// The solver time when it failed (s).
        t: f64,
        /// diffsol's message.
        message: String,
    },
}
