//! The longest step to the boundary of the PSD cone: for X = LLᵀ ≻ 0 and a symmetric
//! direction Δ, X + αΔ ⪰ 0 iff α ≤ −1/λ_min(L⁻¹ΔL⁻ᵀ) (or any α if λ_min ≥ 0). λ_min is
//! estimated by a short Lanczos run (two triangular solves and one product with Δ per step,
//! O(n²)), instead of a dense eigendecomposition (O(n³)). A Ritz value is never below λ_min,
//! so the estimate can overshoot the true step; the interior-point method therefore
//! confirms every accepted step by a Cholesky factorisation and backtracks if it fails.

use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{MatMut, MatRef, Par, Side};

use crate::lanczos::Lanczos;

/// Lanczos steps at most (the extreme eigenvalue of a spread spectrum converges first).
const STEPS: usize = 30;

/// The largest α with X + αΔ ⪰ 0 (estimated), `f64::INFINITY` if Δ ⪰ 0 (estimated);
/// `l` is the lower Cholesky factor of X and `delta` applies Δ to a vector.
pub fn max_step(l: MatRef<'_, f64>, mut delta: impl FnMut(&[f64], &mut [f64])) -> f64 {
    let n = l.nrows();
    let mut x = vec![0.0; n];
    let lanczos = Lanczos::run_full(n, STEPS.min(n), |v, w| {
        x.copy_from_slice(v);
        solve(l.transpose(), &mut x, Side::Upper);
        delta(&x, w);
        solve(l, w, Side::Lower);
    });
    // The smallest Ritz value.
    let lambda = lanczos
        .tridiagonal()
        .self_adjoint_eigenvalues(Side::Lower)
        .map_or(f64::NEG_INFINITY, |s| s[0]);
    match lambda < 0.0 {
        true => -1.0 / lambda,
        false => f64::INFINITY,
    }
}

/// Solves T x = b in place for a triangular T (lower or upper as `side` says).
fn solve(t: MatRef<'_, f64>, b: &mut [f64], side: Side) {
    let n = b.len();
    let rhs: MatMut<'_, f64> = MatMut::from_column_major_slice_mut(b, n, 1);
    match side {
        Side::Lower => solve_lower_triangular_in_place(t, rhs, Par::Seq),
        Side::Upper => solve_upper_triangular_in_place(t, rhs, Par::Seq),
    }
}
