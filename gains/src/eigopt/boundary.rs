//! The longest step to the boundary of the PSD cone: for X = LLᵀ ≻ 0 and a symmetric
//! direction Δ, X + αΔ ⪰ 0 iff α ≤ −1/λ_min(L⁻¹ΔL⁻ᵀ) (or any α if λ_min ≥ 0). λ_min is
//! estimated by a short Lanczos run (two triangular solves and one product with Δ per step,
//! O(n²)), instead of a dense eigendecomposition (O(n³)). A Ritz value is never below λ_min,
//! so the estimate can overshoot the true step; the interior-point method therefore
//! confirms every accepted step by a Cholesky factorisation and backtracks if it fails.

use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, MatMut, MatRef, Par, Side};

use crate::matrices::dot;

/// Lanczos steps at most (the extreme eigenvalue of a spread spectrum converges first).
const STEPS: usize = 30;

/// The largest α with X + αΔ ⪰ 0 (estimated), `f64::INFINITY` if Δ ⪰ 0 (estimated);
/// `l` is the lower Cholesky factor of X and `delta` applies Δ to a vector.
pub fn max_step(l: MatRef<'_, f64>, mut delta: impl FnMut(&[f64], &mut [f64])) -> f64 {
    let n = l.nrows();
    let steps = STEPS.min(n);
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(steps);
    let (mut alpha, mut beta) = (Vec::with_capacity(steps), Vec::with_capacity(steps));
    let mut v = start(n);
    let mut w = vec![0.0; n];
    for _ in 0..steps {
        let mut x = v.clone();
        solve(l.transpose(), &mut x, Side::Upper);
        delta(&x, &mut w);
        solve(l, &mut w, Side::Lower);
        alpha.push(dot(&v, &w));
        basis.push(v);
        for _ in 0..2 {
            for q in &basis {
                let c = dot(&w, q);
                w.iter_mut().zip(q).for_each(|(wi, qi)| *wi -= c * qi);
            }
        }
        let b = dot(&w, &w).sqrt();
        if b <= 1e-12 * alpha.iter().fold(0.0_f64, |m, a| m.max(a.abs())) {
            break;
        }
        beta.push(b);
        v = w.iter().map(|x| x / b).collect();
    }
    let lambda = smallest_ritz(&alpha, &beta);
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

/// A unit start vector with no special structure (a Weyl sequence), so that it is not
/// orthogonal to the extreme eigenvector of a structured matrix.
fn start(n: usize) -> Vec<f64> {
    let golden = 0.618_033_988_749_894_9;
    let v: Vec<f64> = (0..n)
        .map(|i| 1.0 + (((i + 1) as f64 * golden).fract() - 0.5))
        .collect();
    let norm = dot(&v, &v).sqrt();
    v.into_iter().map(|x| x / norm).collect()
}

/// The smallest eigenvalue of the tridiagonal matrix with diagonal `alpha` and
/// off-diagonal `beta` (the first `alpha.len() − 1` entries used).
fn smallest_ritz(alpha: &[f64], beta: &[f64]) -> f64 {
    let k = alpha.len();
    let t = Mat::from_fn(k, k, |i, j| match i.abs_diff(j) {
        0 => alpha[i],
        1 => beta[i.min(j)],
        _ => 0.0,
    });
    t.self_adjoint_eigenvalues(Side::Lower)
        .map_or(f64::NEG_INFINITY, |s| s[0])
}
