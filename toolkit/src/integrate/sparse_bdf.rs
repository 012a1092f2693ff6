//! The stiff variable-order BDF for large systems: diffsol's BDF (orders 1–5, error control)
//! on faer sparse matrices, with the Jacobian and its pattern given explicitly by a
//! [`SparseJacobian`] and the Newton matrix I − hγJ factored by faer's sparse LU.
//!
//! Why diffsol and not a method of our own: diffsol 0.19 takes a user-defined system whose
//! Jacobian is written straight into a `FaerSparseMat` of a given pattern
//! (`NonLinearOpJacobian::jacobian_inplace`, `jacobian_sparsity`), and its `FaerSparseLU`
//! does faer's symbolic factorisation once per pattern and only numeric refactorisations
//! afterwards. Its BDF is the quasi-constant-step form (the backward differences are
//! interpolated to the new step when h changes, as in Shampine and Reichelt's `ode15s` and
//! scipy's `BDF`), so the Newton matrix depends on h only through γ, as in CVODE's
//! fixed-leading-coefficient form. Its reuse rules are CVODE's with the dense BDF's two
//! intervals ([`super::implicit::BDF_NEWTON_MATRIX_STEPS`],
//! [`super::implicit::BDF_JACOBIAN_STEPS`]): the Newton matrix is refactorised every 100 steps (CVODE's MSBP: 20), when γ changed by more than 30 % since the
//! last factorisation (DGMAX), and after an error-test or convergence failure; J is
//! re-evaluated every 200 steps (MSBJ: 50) and on a convergence failure with a current
//! factorisation. Measured against CVODE's 20 and 50 (`target/release/examples/bench sim
//! reports/bench/inputs/ring_100_20s.json '{"kind":"bdf_sparse","rtol":1e-6,"atol":1e-6}' 1`,
//! the 100-follower ring at the theorem's gains): 551 → 404 factorisations, 1.8–2.5 → 1.3 s;
//! on the paper's scenario at rtol = atol = 1e-9 the final error against DoPri5 at 1e-13 is
//! 2.28e-6, the dense BDF's 2.29e-6, with 367 factorisations against 573 before. diffsol's
//! own sparsity detection (a probe vector per column) and colouring are O(n²) and are never
//! used here: the pattern comes from [`SparseJacobian::pattern`].
//!
//! [`Stats::rhs_evaluations`] counts the evaluations of f the method makes; those a system
//! makes inside [`SparseJacobian::jacobian`] are its own (none for the closed loop's analytic
//! Jacobian, 1 + groups for a coloured difference) and are not included.
//! [`Stats::jacobian_evaluations`] counts the calls of [`SparseJacobian::jacobian`] (for a
//! Newton matrix or a product J·v), [`Stats::factorisations`] diffsol's numeric
//! refactorisations of I − hγJ.

use std::cell::{Cell, RefCell};

use diffsol::{
    ConstantOp, FaerContext, FaerSparseLU, FaerSparseMat, FaerVec, Matrix, NonLinearOp,
    NonLinearOpJacobian, OdeBuilder, OdeEquations, OdeEquationsRef, Op, UnitCallable, Vector,
};
use faer::sparse::SymbolicSparseColMat;

use super::implicit::{drive, set_bdf_reuse};
use super::jacobian::{by_columns, check, Pattern, SparseJacobian};
use super::ode::{IntegrateError, Stats, Tolerances};

type Mat = FaerSparseMat<f64>;
type Vec64 = FaerVec<f64>;

/// The system as diffsol sees it: f, its Jacobian in faer's column-compressed order, y₀.
struct Equations<'s, S> {
    sys: RefCell<&'s mut S>,
    /// Evaluations of f made by diffsol.
    evaluations: Cell<usize>,
    /// Evaluations of J.
    jacobians: Cell<usize>,
    sparsity: SymbolicSparseColMat<usize>,
    /// Entry k of the row-wise pattern is entry `to_columns[k]` of the column-wise values.
    to_columns: Vec<usize>,
    /// The row-wise pattern (for J·v).
    pattern: Pattern,
    /// Scratch: the Jacobian's values in row-wise order.
    values: RefCell<Vec<f64>>,
    y0: Vec<f64>,
    ctx: FaerContext,
}

impl<'s, S: SparseJacobian> Equations<'s, S> {
    fn new(sys: &'s mut S, y0: &[f64]) -> Result<Self, String> {
        let pattern = sys.pattern();
        let n = sys.dim();
        check(&pattern, n)?;
        let (col_ptr, entries) = by_columns(&pattern);
        let row_idx = entries.iter().map(|&(row, _)| row).collect();
        let sparsity = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        let mut to_columns = vec![0; entries.len()];
        for (position, &(_, k)) in entries.iter().enumerate() {
            to_columns[k] = position;
        }
        let ctx = FaerContext::default();
        Ok(Self {
            sys: RefCell::new(sys),
            evaluations: Cell::new(0),
            jacobians: Cell::new(0),
            values: RefCell::new(vec![0.0; pattern.columns.len()]),
            sparsity,
            to_columns,
            pattern,
            y0: y0.to_vec(),
            ctx,
        })
    }

    fn rhs(&self, t: f64, x: &Vec64, y: &mut Vec64) {
        self.evaluations.set(self.evaluations.get() + 1);
        let mut sys = self.sys.borrow_mut();
        y.for_each_batch_host([x], |dy, [x], _| sys.rhs(t, x, dy));
    }

    /// Fills `values` (row-wise) with J(t, x).
    fn evaluate_jacobian(&self, t: f64, x: &Vec64) {
        self.jacobians.set(self.jacobians.get() + 1);
        let x = x.clone_as_vec();
        let mut values = self.values.borrow_mut();
        self.sys.borrow_mut().jacobian(t, &x, &mut values);
    }
}

/// f as a diffsol operator.
struct Rhs<'a, 's, S>(&'a Equations<'s, S>);
/// y₀ as a diffsol operator.
struct Init<'a, 's, S>(&'a Equations<'s, S>);

macro_rules! op_of_equations {
    ($t:ident) => {
        impl<S: SparseJacobian> Op for $t<'_, '_, S> {
            type T = f64;
            type V = Vec64;
            type M = Mat;
            type C = FaerContext;
            fn context(&self) -> &FaerContext {
                &self.0.ctx
            }
            fn nstates(&self) -> usize {
                self.0.y0.len()
            }
            fn nout(&self) -> usize {
                self.0.y0.len()
            }
            fn nparams(&self) -> usize {
                0
            }
        }
    };
}
op_of_equations!(Rhs);
op_of_equations!(Init);

impl<S: SparseJacobian> NonLinearOp for Rhs<'_, '_, S> {
    fn call_inplace(&self, x: &Vec64, t: f64, y: &mut Vec64) {
        self.0.rhs(t, x, y);
    }
}

impl<S: SparseJacobian> NonLinearOpJacobian for Rhs<'_, '_, S> {
    fn jac_mul_inplace(&self, x: &Vec64, t: f64, v: &Vec64, y: &mut Vec64) {
        self.0.evaluate_jacobian(t, x);
        let values = self.0.values.borrow();
        let p = &self.0.pattern;
        y.for_each_batch_host([v], |jv, [v], _| p.multiply(&values, v, jv));
    }

    fn jacobian_inplace(&self, x: &Vec64, t: f64, y: &mut Mat) {
        self.0.evaluate_jacobian(t, x);
        let values = self.0.values.borrow();
        for block in y.inner_mut() {
            let out = block.val_mut();
            for (v, &k) in values.iter().zip(&self.0.to_columns) {
                out[k] = *v;
            }
        }
    }

    fn jacobian_sparsity(&self) -> Option<SymbolicSparseColMat<usize>> {
        Some(self.0.sparsity.clone())
    }
}

impl<S: SparseJacobian> ConstantOp for Init<'_, '_, S> {
    fn call_inplace(&self, _t: f64, y: &mut Vec64) {
        y.copy_from(&Vec64::from_slice(&self.0.y0, self.0.ctx));
    }
}

impl<S: SparseJacobian> Op for Equations<'_, S> {
    type T = f64;
    type V = Vec64;
    type M = Mat;
    type C = FaerContext;
    fn context(&self) -> &FaerContext {
        &self.ctx
    }
    fn nstates(&self) -> usize {
        self.y0.len()
    }
    fn nout(&self) -> usize {
        self.y0.len()
    }
    fn nparams(&self) -> usize {
        0
    }
}

impl<'a, 's, S: SparseJacobian> OdeEquationsRef<'a> for Equations<'s, S> {
    type Mass = UnitCallable<Mat>;
    type Rhs = Rhs<'a, 's, S>;
    type Root = UnitCallable<Mat>;
    type Init = Init<'a, 's, S>;
    type Out = UnitCallable<Mat>;
    type Reset = UnitCallable<Mat>;
}

impl<'s, S: SparseJacobian> OdeEquations for Equations<'s, S> {
    fn rhs(&self) -> Rhs<'_, 's, S> {
        Rhs(self)
    }
    fn mass(&self) -> Option<UnitCallable<Mat>> {
        None
    }
    fn init(&self) -> Init<'_, 's, S> {
        Init(self)
    }
    fn set_params(&mut self, _p: &Vec64) {}
    fn get_params(&self, _p: &mut Vec64) {}
}

/// Integrates `sys` from `t0` to `t1` with the sparse BDF, calling `after_step(sys, t, y)`
/// after every accepted step (the last one lands on t1). `tol.max_steps` bounds the accepted
/// steps.
///
/// # Errors
/// [`IntegrateError::Stopped`] from the callback, [`IntegrateError::Implicit`] when diffsol
/// fails (more than `tol.max_steps` steps included) or the pattern does not fit the system.
pub fn integrate<S: SparseJacobian, E>(
    sys: &mut S,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    tol: &Tolerances,
    mut after_step: impl FnMut(&mut S, f64, &[f64]) -> Result<(), E>,
) -> Result<Stats, IntegrateError<E>> {
    let failed = |message: String| IntegrateError::Implicit { t: t0, message };
    let eqn = Equations::new(sys, y).map_err(failed)?;
    let mut problem = OdeBuilder::<Mat>::new()
        .t0(t0)
        .rtol(tol.rtol)
        .atol([tol.atol])
        .build_from_eqn(eqn)
        .map_err(|e| failed(e.to_string()))?;
    problem.ode_options.max_number_timesteps = tol.max_steps;
    set_bdf_reuse(&mut problem.ode_options);
    let mut hook = |t: f64, state: &[f64]| -> Result<(), E> {
        let mut sys = problem.eqn.sys.borrow_mut();
        after_step(&mut sys, t, state)
    };
    let solver = problem
        .bdf::<FaerSparseLU<f64>>()
        .map_err(|e| failed(e.to_string()))?;
    let steps = drive(solver, t1, y, &mut hook)?;
    Ok(Stats {
        rhs_evaluations: problem.eqn.evaluations.get(),
        jacobian_evaluations: problem.eqn.jacobians.get(),
        ..steps
    })
}
