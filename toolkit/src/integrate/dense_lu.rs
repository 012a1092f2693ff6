//! The dense LU of the implicit methods' Newton matrix, as diffsol's `NalgebraLU` computes
//! it (the same partial pivoting and elimination steps, so the same factors to the bit),
//! but interruptible: before each of its n elimination steps it looks at the cancel flag of
//! the integration running on this thread ([`Cancellation::watch`]) and leaves by unwinding
//! with [`Interrupt`]. The LU is O(n³): 2,700 states (300 followers) took 30 s on a busy
//! machine, past a sweep cell's budget of 1 s, inside one step.

use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use diffsol::matrix::MatrixCommon;
use diffsol::{LaError, LaLinearOp, Matrix, NalgebraContext, NalgebraMat, NalgebraVec, Vector};
use diffsol_la::LinearSolver;
use nalgebra::linalg::{gauss_step, gauss_step_swap};

/// The unwinding payload of a cancelled integration: where the step being attempted started
/// (`f64::NAN` where the LU does not know it).
pub(super) struct Interrupt {
    pub(super) t: f64,
}

thread_local! {
    /// The cancel flag of the integration running on this thread.
    static WATCHED: RefCell<Option<Arc<AtomicBool>>> = const { RefCell::new(None) };
}

/// While alive, the LUs on this thread watch `flag`.
pub(super) struct Cancellation {
    previous: Option<Arc<AtomicBool>>,
}

impl Cancellation {
    /// Watches `flag` (none: never cancelled) until dropped.
    pub(super) fn watch(flag: Option<Arc<AtomicBool>>) -> Self {
        let previous = WATCHED.with(|w| w.replace(flag));
        Self { previous }
    }
}

impl Drop for Cancellation {
    fn drop(&mut self) {
        WATCHED.with(|w| *w.borrow_mut() = self.previous.take());
    }
}

/// Unwinds with [`Interrupt`] if the watched flag is set.
fn stop_if_cancelled() {
    let cancelled = WATCHED.with(|w| {
        w.borrow()
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
    });
    if cancelled {
        std::panic::resume_unwind(Box::new(Interrupt { t: f64::NAN }));
    }
}

/// A factorised matrix: L and U in place of A, and the row swaps.
struct Factors {
    a: NalgebraMat<f64>,
    swaps: Vec<(usize, usize)>,
}

/// The interruptible LU (module doc).
#[derive(Default)]
pub struct InterruptibleLu {
    factors: Option<Factors>,
}

impl Factors {
    /// Gaussian elimination with partial pivoting, in place (the body of
    /// `nalgebra::linalg::LU::new`, as diffsol's `NalgebraLU` runs it).
    fn factor(&mut self) {
        self.swaps.clear();
        let a = self.a.inner_mut();
        for i in 0..a.ncols() {
            stop_if_cancelled();
            let p = a.view_range(i.., i).icamax() + i;
            let diag = a[(p, i)];
            if diag == 0.0 {
                continue;
            }
            if p != i {
                self.swaps.push((i, p));
                a.columns_range_mut(..i).swap_rows(i, p);
                gauss_step_swap(a, diag, i, p);
            } else {
                gauss_step(a, diag, i);
            }
        }
    }
}

fn not_ready() -> LaError {
    LaError::Other("the LU is used before its matrix is set".into())
}

fn zero_pivot() -> LaError {
    LaError::Other("the LU solve failed: a zero pivot".into())
}

impl LinearSolver<NalgebraMat<f64>> for InterruptibleLu {
    fn set_linearisation<
        C: LaLinearOp<T = f64, V = NalgebraVec<f64>, M = NalgebraMat<f64>, C = NalgebraContext>,
    >(
        &mut self,
        op: &C,
    ) {
        let factors = self.factors.as_mut().expect("set_sparsity comes first");
        op.matrix_inplace(&mut factors.a);
        factors.factor();
    }

    fn set_sparsity<
        C: LaLinearOp<T = f64, V = NalgebraVec<f64>, M = NalgebraMat<f64>, C = NalgebraContext>,
    >(
        &mut self,
        op: &C,
    ) {
        let a =
            NalgebraMat::new_from_sparsity(op.nrows(), op.ncols(), op.sparsity(), *op.context());
        self.factors = Some(Factors {
            a,
            swaps: Vec::new(),
        });
    }

    fn solve_in_place(&self, b: &mut NalgebraVec<f64>) -> Result<(), LaError> {
        let f = self.factors.as_ref().ok_or_else(not_ready)?;
        let (lu, b) = (f.a.inner(), b.inner_mut());
        for &(i, p) in &f.swaps {
            b.swap_rows(i, p);
        }
        let _ = lu.solve_lower_triangular_with_diag_mut(b, 1.0);
        match lu.solve_upper_triangular_mut(b) {
            true => Ok(()),
            false => Err(zero_pivot()),
        }
    }

    fn solve_transpose_in_place(&self, b: &mut NalgebraVec<f64>) -> Result<(), LaError> {
        let f = self.factors.as_ref().ok_or_else(not_ready)?;
        let (lu, b) = (f.a.inner(), b.inner_mut());
        if !lu.tr_solve_upper_triangular_mut(b) {
            return Err(zero_pivot());
        }
        // L has a unit diagonal, which nalgebra's transposed solves cannot assume.
        for i in (0..lu.ncols().saturating_sub(1)).rev() {
            let s = lu.view_range(i + 1.., i).dot(&b.view_range(i + 1.., 0));
            b[i] -= s;
        }
        for &(i, p) in f.swaps.iter().rev() {
            b.swap_rows(i, p);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use diffsol::vector::VectorCommon;

    /// A 4×4 matrix whose elimination pivots (a zero at (0, 0)).
    const ROWS: [[f64; 4]; 4] = [
        [0.0, 2.0, 1.0, -1.0],
        [3.0, 1.0, 0.5, 2.0],
        [1.0, -4.0, 2.0, 0.0],
        [2.0, 0.0, -1.0, 5.0],
    ];

    fn factors() -> Factors {
        let mut a = NalgebraMat::<f64>::new_from_sparsity(4, 4, None, NalgebraContext::default());
        for (i, row) in ROWS.iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                a[(i, j)] = v;
            }
        }
        Factors {
            a,
            swaps: Vec::new(),
        }
    }

    /// The same elimination as nalgebra's LU: the same solution to the bit, and Aᵀ x = b too.
    #[test]
    fn solves_as_nalgebras_lu_does() {
        let mut f = factors();
        f.factor();
        let lu = InterruptibleLu { factors: Some(f) };
        let m = nalgebra::DMatrix::from_fn(4, 4, |i, j| ROWS[i][j]);
        let b = nalgebra::DVector::from_vec(vec![1.0, -2.0, 0.5, 3.0]);
        let mut x = NalgebraVec::from_vec(b.as_slice().to_vec(), NalgebraContext::default());
        lu.solve_in_place(&mut x).unwrap();
        let expected = m.clone().lu().solve(&b).unwrap();
        assert_eq!(x.inner().as_slice(), expected.as_slice());
        let mut y = NalgebraVec::from_vec(b.as_slice().to_vec(), NalgebraContext::default());
        lu.solve_transpose_in_place(&mut y).unwrap();
        // Aᵀ y = b to rounding (entries of size ≤ 5, a condition number ≈ 10: 1e-12).
        let residual = m.transpose() * y.inner() - &b;
        assert!(residual.amax() < 1e-12, "{residual}");
    }

    /// With the watched flag set the factorisation stops at its first step by unwinding with
    /// an [`Interrupt`]; once the watch ends, it runs.
    #[test]
    fn a_set_flag_interrupts_the_factorisation() {
        let flag = Arc::new(AtomicBool::new(true));
        let watch = Cancellation::watch(Some(flag));
        let stopped = std::panic::catch_unwind(|| factors().factor());
        assert!(stopped.is_err_and(|p| p.is::<Interrupt>()));
        drop(watch);
        let mut f = factors();
        f.factor();
        assert!(!f.swaps.is_empty());
    }
}
