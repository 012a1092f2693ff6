//! Stiff implicit integrators from the `diffsol` crate: variable-order BDF and the ESDIRK3(4)
//! singly diagonally implicit Runge–Kutta pair, both with error control, dense nalgebra
//! matrices and an LU linear solver.
//!
//! The Jacobian–vector product diffsol asks for (it assembles the dense Jacobian from it, one
//! column per product) comes from the system's own Jacobian in [`integrate_analytic`] (what
//! `auto` uses: one [`SparseJacobian::jacobian`] per assembled matrix, no evaluation of f),
//! and in [`integrate`] (the `bdf` and `esdirk34` kinds) is a forward difference of the same
//! right-hand side, J v ≈
//! (f(y + δv) − f(y))/δ with δ = √ε·(1 + ‖y‖∞)/‖v‖∞; f(y) is cached for the columns of one
//! Jacobian. Every evaluation, the difference ones included, counts in
//! [`Stats::rhs_evaluations`]; a Jacobian (one new base point) counts in
//! [`Stats::jacobian_evaluations`].
//!
//! A Jacobian therefore costs n + 1 evaluations (38 on the paper's loop, where a BDF step
//! needs ≈ 1.25 Newton iterations of one evaluation each), and a dense LU of the Newton
//! matrix I − hγJ about as many instructions as 9 evaluations there. BDF re-evaluates the
//! Jacobian every [`BDF_JACOBIAN_STEPS`] steps instead of diffsol's default 50 (CVODE's
//! MSBJ) and refactorises the Newton matrix every [`BDF_NEWTON_MATRIX_STEPS`] steps instead
//! of 20 (CVODE's MSBP); diffsol still does both when Newton fails to converge, and
//! refactorises after error-test failures and step-size changes over 30 %.
//!
//! A dense Jacobian of a large loop is long work inside one step (n products, then an LU of
//! O(n³)): each product and each elimination step of the LU ([`super::dense_lu`]) first
//! looks at the system's [`OdeSystem::cancel_flag`], and a cancelled run leaves diffsol's
//! step by unwinding (with a payload of its own, without the panic hook: no message) to
//! [`run`], which returns [`IntegrateError::Cancelled`].

use std::cell::{Cell, RefCell};

use diffsol::error::{DiffsolError, OdeSolverError};
use diffsol::{
    NalgebraMat, OdeBuilder, OdeEquations, OdeSolverMethod, OdeSolverOptions, OdeSolverStopReason,
    Vector,
};

use super::dense_lu::{Cancellation, Interrupt, InterruptibleLu};
use super::jacobian::{check, Pattern, SparseJacobian};
use super::ode::{IntegrateError, OdeSystem, Stats, Tolerances};

/// Steps between BDF's scheduled Jacobian re-evaluations. On the paper's loop (tanh,
/// ε = 0.01, 20 s, rtol = atol = 1e-12) diffsol's default of 50 spends 13,110 of 34,290
/// evaluations on 345 Jacobians; at 200 (Newton matrix still refactorised every 20 steps) the
/// run takes 24,876 evaluations (86 Jacobians) with the same final error (1.10e-8 against 1.02e-8) and Newton iterations per step (1.26
/// against 1.23). Not applied to ESDIRK3(4), whose stage iterations then fail to converge and
/// shrink the step: at rtol = atol = 1e-10 its 140,554 evaluations become 154,336 at 200 and
/// 469,363 with no scheduled re-evaluation at all.
pub const BDF_JACOBIAN_STEPS: usize = 200;

/// Steps between BDF's scheduled refactorisations of the Newton matrix. On the paper's loop
/// at rtol = atol = 5e-13 (with [`BDF_JACOBIAN_STEPS`]) the default of 20 executes 712 M
/// instructions, 100 executes 645 M for 27,433 instead of 27,709 evaluations and a final error
/// of 7.3e-9 instead of 6.4e-9.
pub const BDF_NEWTON_MATRIX_STEPS: usize = 100;

/// The BDF's reuse intervals, [`BDF_JACOBIAN_STEPS`] and [`BDF_NEWTON_MATRIX_STEPS`], in
/// diffsol's options (the dense and the sparse BDF alike).
pub(super) fn set_bdf_reuse(options: &mut OdeSolverOptions<f64>) {
    options.update_rhs_jacobian_after_steps = BDF_JACOBIAN_STEPS;
    options.update_jacobian_after_steps = BDF_NEWTON_MATRIX_STEPS;
}

/// Which diffsol method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Variable-order (1–5) backward differentiation formulae.
    Bdf,
    /// ESDIRK3(4), an L-stable singly diagonally implicit Runge–Kutta pair.
    Esdirk34,
}

/// Where the products J·v diffsol assembles its dense Jacobian from come from.
enum Products<S> {
    /// Forward differences of f; `base` caches f at the base point.
    Differences,
    /// The system's own Jacobian ([`SparseJacobian::jacobian`]), evaluated once per base
    /// point into `values` (`base`'s third entry) in the order of `pattern`.
    Analytic {
        jacobian: fn(&mut S, f64, &[f64], &mut [f64]),
        pattern: Pattern,
    },
}

/// The right-hand side shared by the solver's closures: the system, the evaluation counts and
/// the cached base point (t, y, and f(t, y) for differences or J(t, y)'s values).
struct Shared<'s, S> {
    sys: RefCell<&'s mut S>,
    evaluations: Cell<usize>,
    /// New base points: the Jacobians assembled from the products.
    jacobians: Cell<usize>,
    base: RefCell<(f64, Vec<f64>, Vec<f64>)>,
    products: Products<S>,
    /// The system's cancel flag.
    cancel: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
}

impl<'s, S: OdeSystem> Shared<'s, S> {
    fn new(sys: &'s mut S, products: Products<S>) -> Self {
        let n = sys.dim();
        let cached = match &products {
            Products::Differences => n,
            Products::Analytic { pattern, .. } => pattern.columns.len(),
        };
        Self {
            cancel: sys.cancel_flag(),
            sys: RefCell::new(sys),
            evaluations: Cell::new(0),
            jacobians: Cell::new(0),
            base: RefCell::new((f64::NAN, vec![0.0; n], vec![0.0; cached])),
            products,
        }
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.evaluations.set(self.evaluations.get() + 1);
        self.sys.borrow_mut().rhs(t, y, dy);
    }

    /// J(t, y)·v, by a forward difference or from the system's Jacobian; leaves the step by
    /// unwinding with [`Interrupt`] if the system is cancelled.
    fn jac_mul(&self, t: f64, y: &[f64], v: &[f64], jv: &mut [f64]) {
        let cancelled = self.cancel.as_ref();
        if cancelled.is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed)) {
            std::panic::resume_unwind(Box::new(Interrupt { t }));
        }
        let vmax = v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        if vmax == 0.0 {
            jv.fill(0.0);
            return;
        }
        let mut base = self.base.borrow_mut();
        if base.0 != t || base.1 != y {
            self.jacobians.set(self.jacobians.get() + 1);
            base.0 = t;
            base.1.copy_from_slice(y);
            let mut cached = std::mem::take(&mut base.2);
            match &self.products {
                Products::Differences => self.rhs(t, y, &mut cached),
                Products::Analytic { jacobian, .. } => {
                    jacobian(&mut self.sys.borrow_mut(), t, y, &mut cached);
                }
            }
            base.2 = cached;
        }
        if let Products::Analytic { pattern, .. } = &self.products {
            pattern.multiply(&base.2, v, jv);
            return;
        }
        let ymax = y.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let delta = f64::EPSILON.sqrt() * (1.0 + ymax) / vmax;
        let shifted: Vec<f64> = y.iter().zip(v).map(|(yi, vi)| yi + delta * vi).collect();
        self.rhs(t, &shifted, jv);
        for (o, f0) in jv.iter_mut().zip(&base.2) {
            *o = (*o - f0) / delta;
        }
    }
}

/// Integrates `sys` from `t0` to `t1` with `method`, calling `after_step(sys, t, y)` after
/// every accepted step (the last one lands on t1). `tol.max_steps` bounds the accepted steps
/// (diffsol's `max_number_timesteps`).
///
/// # Errors
/// [`IntegrateError::Stopped`] from the callback, [`IntegrateError::Implicit`] when diffsol
/// fails (including more than `tol.max_steps` steps).
pub fn integrate<S: OdeSystem, E>(
    sys: &mut S,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    tol: &Tolerances,
    method: Method,
    after_step: impl FnMut(&mut S, f64, &[f64]) -> Result<(), E>,
) -> Result<Stats, IntegrateError<E>> {
    let shared = Shared::new(sys, Products::Differences);
    run(shared, y, t0, t1, tol, method, after_step)
}

/// As [`integrate`], with diffsol's dense Jacobian assembled from the system's own
/// ([`SparseJacobian::jacobian`]) instead of differences: one Jacobian evaluation and no
/// evaluation of f per assembled matrix, and no difference error. On a stiffly coupled loop
/// (leader → 1, leader → 2, 1 → 3, every weight 1e5, 0.2 s at rtol = 1e-6) the differences'
/// BDF made no progress in 60 s; this one takes 0.08 s, the sparse BDF 0.2 s.
///
/// # Errors
/// As [`integrate`].
pub fn integrate_analytic<S: SparseJacobian, E>(
    sys: &mut S,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    tol: &Tolerances,
    method: Method,
    after_step: impl FnMut(&mut S, f64, &[f64]) -> Result<(), E>,
) -> Result<Stats, IntegrateError<E>> {
    let pattern = sys.pattern();
    check(&pattern, sys.dim()).map_err(|message| IntegrateError::Implicit { t: t0, message })?;
    let products = Products::Analytic {
        jacobian: S::jacobian,
        pattern,
    };
    run(
        Shared::new(sys, products),
        y,
        t0,
        t1,
        tol,
        method,
        after_step,
    )
}

/// Both entry points: diffsol's `method` on `shared`.
fn run<S: OdeSystem, E>(
    shared: Shared<'_, S>,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    tol: &Tolerances,
    method: Method,
    mut after_step: impl FnMut(&mut S, f64, &[f64]) -> Result<(), E>,
) -> Result<Stats, IntegrateError<E>> {
    let n = y.len();
    let y0 = y.to_vec();
    let failed = |e: diffsol::DiffsolError| IntegrateError::Implicit {
        t: t0,
        message: e.to_string(),
    };
    let mut problem = OdeBuilder::<NalgebraMat<f64>>::new()
        .t0(t0)
        .rtol(tol.rtol)
        .atol([tol.atol])
        .rhs_implicit(
            |x, _p, t, dy| shared.rhs(t, x, dy),
            |x, _p, t, v, jv| shared.jac_mul(t, x, v, jv),
        )
        .init(|_p, _t, y| y.copy_from_slice(&y0), n)
        .build()
        .map_err(failed)?;
    problem.ode_options.max_number_timesteps = tol.max_steps;
    if method == Method::Bdf {
        set_bdf_reuse(&mut problem.ode_options);
    }
    let mut hook = |t: f64, state: &[f64]| -> Result<(), E> {
        let mut sys = shared.sys.borrow_mut();
        after_step(&mut sys, t, state)
    };
    let watch = Cancellation::watch(shared.cancel.clone());
    let stepped = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| match method {
        Method::Bdf => drive(
            problem.bdf::<InterruptibleLu>().map_err(failed)?,
            t1,
            y,
            &mut hook,
        ),
        Method::Esdirk34 => drive(
            problem.esdirk34::<InterruptibleLu>().map_err(failed)?,
            t1,
            y,
            &mut hook,
        ),
    }));
    drop(watch);
    let steps = match stepped {
        Ok(steps) => steps?,
        Err(payload) => match payload.downcast::<Interrupt>() {
            Ok(at) => {
                // Inside the LU the time is the Jacobian's (t₀ before the first one).
                let jacobian_t = shared.base.borrow().0;
                let t = [at.t, jacobian_t, t0].into_iter().find(|t| !t.is_nan());
                return Err(IntegrateError::Cancelled { t: t.unwrap_or(t0) });
            }
            Err(other) => std::panic::resume_unwind(other),
        },
    };
    Ok(Stats {
        rhs_evaluations: shared.evaluations.get(),
        jacobian_evaluations: shared.jacobians.get(),
        ..steps
    })
}

/// Steps `solver` to `t1`, copying each accepted state into `y` and handing it to `hook`;
/// returns steps, rejected steps (error-test failures) and factorisations (linear solver
/// setups). diffsol's step limit is [`IntegrateError::TooManySteps`], as for the explicit
/// methods (a sweep counts such a cell "over budget"), any other failure
/// [`IntegrateError::Implicit`].
pub(super) fn drive<'a, Eqn, Sv, E>(
    mut solver: Sv,
    t1: f64,
    y: &mut [f64],
    hook: &mut impl FnMut(f64, &[f64]) -> Result<(), E>,
) -> Result<Stats, IntegrateError<E>>
where
    Eqn: OdeEquations<T = f64> + 'a,
    Sv: OdeSolverMethod<'a, Eqn>,
{
    let failed = |t: f64, e: DiffsolError| match e {
        // diffsol's step limit (`max_number_timesteps`) worded as every integrator's.
        DiffsolError::OdeSolverError(OdeSolverError::TooManyTimesteps { time, num_steps }) => {
            IntegrateError::TooManySteps {
                max_steps: num_steps,
                t: time,
            }
        }
        e => IntegrateError::Implicit {
            t,
            message: e.to_string(),
        },
    };
    solver
        .set_stop_time(t1)
        .map_err(|e| failed(solver.state().t, e))?;
    loop {
        let reason = solver.step().map_err(|e| failed(solver.state().t, e))?;
        let state = solver.state();
        y.copy_from_slice(&state.y.clone_as_vec());
        hook(state.t, y).map_err(IntegrateError::Stopped)?;
        if matches!(reason, OdeSolverStopReason::TstopReached) {
            break;
        }
    }
    let stats = solver.get_statistics();
    Ok(Stats {
        steps: stats.number_of_steps,
        rejected: stats.number_of_error_test_failures,
        factorisations: stats.number_of_linear_solver_setups,
        ..Stats::default()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y' = A y with A = [[-1000, 1], [0, -1]]: eigenvalues −1000 and −1.
    struct Stiff;

    impl OdeSystem for Stiff {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = -1000.0 * y[0] + y[1];
            dy[1] = -y[1];
        }
    }

    #[test]
    fn difference_jacobian_matches_the_matrix() {
        let mut sys = Stiff;
        let shared = Shared::new(&mut sys, Products::Differences);
        let mut jv = [0.0; 2];
        shared.jac_mul(0.0, &[0.3, -0.7], &[1.0, 0.0], &mut jv);
        // Linear f: the difference quotient is exact up to rounding of δ ≈ 1.5e-8 (≈ 1e-5
        // relative on the 1000 entry).
        assert!(
            (jv[0] + 1000.0).abs() < 1e-4 && jv[1].abs() < 1e-9,
            "{jv:?}"
        );
        shared.jac_mul(0.0, &[0.3, -0.7], &[0.0, 1.0], &mut jv);
        assert!(
            (jv[0] - 1.0).abs() < 1e-4 && (jv[1] + 1.0).abs() < 1e-6,
            "{jv:?}"
        );
        // The base f(y) was evaluated once for both columns.
        assert_eq!(shared.evaluations.get(), 3);
    }

    impl SparseJacobian for Stiff {
        fn pattern(&self) -> Pattern {
            Pattern {
                row_starts: vec![0, 2, 3],
                columns: vec![0, 1, 1],
            }
        }
        fn jacobian(&mut self, _t: f64, _y: &[f64], values: &mut [f64]) {
            values.copy_from_slice(&[-1000.0, 1.0, -1.0]);
        }
    }

    #[test]
    fn analytic_products_are_the_jacobians_columns_without_evaluations() {
        let mut sys = Stiff;
        let products = Products::Analytic {
            jacobian: Stiff::jacobian,
            pattern: Stiff.pattern(),
        };
        let shared = Shared::new(&mut sys, products);
        let mut jv = [0.0; 2];
        shared.jac_mul(0.0, &[0.3, -0.7], &[1.0, 0.0], &mut jv);
        assert_eq!(jv, [-1000.0, 0.0]);
        shared.jac_mul(0.0, &[0.3, -0.7], &[0.0, 1.0], &mut jv);
        assert_eq!(jv, [1.0, -1.0]);
        // One Jacobian for the base point, no evaluation of f.
        assert_eq!((shared.jacobians.get(), shared.evaluations.get()), (1, 0));
    }
}
