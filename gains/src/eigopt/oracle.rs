//! The eigen-oracle of the bundle method: the r smallest eigenpairs of Q(p) = P(L+B) +
//! (L+B)ᵀP, dense for n ≤ [`DENSE_EIGEN_LIMIT`], else Lanczos on Q x with full
//! reorthogonalisation from a warm start. This one function is the only eigen-solver call of
//! the bundle method, so a better sparse solver can replace it in one place.

use faer::{Mat, Side};

use crate::error::ComputeError;
use crate::matrices::{dot, GraphMatrices};

/// Largest n for which Q is formed densely and fully decomposed.
pub const DENSE_EIGEN_LIMIT: usize = 1000;

/// Lanczos steps at most (memory: this many vectors of length n).
const LANCZOS_MAX_STEPS: usize = 400;

/// Steps between convergence checks.
const LANCZOS_CHECK_EVERY: usize = 10;

/// Ritz pairs count as converged when their residual ‖Q y − θ y‖ = |β_k s_k| is at most this
/// times the largest |Ritz value| (then θ is within residual²/gap of an eigenvalue).
const LANCZOS_RESIDUAL: f64 = 1e-9;

/// Which solver the oracle uses for n followers.
pub fn solver_name(n: usize) -> &'static str {
    match n <= DENSE_EIGEN_LIMIT {
        true => "dense",
        false => "lanczos",
    }
}

/// The smallest eigenvalues (nondecreasing) with unit eigenvectors.
pub struct Eigenpairs {
    /// Eigenvalues (Ritz values for Lanczos), nondecreasing.
    pub values: Vec<f64>,
    /// Unit eigenvectors, one per value.
    pub vectors: Vec<Vec<f64>>,
    /// False if Lanczos stopped at its step limit with a residual above tolerance.
    pub converged: bool,
}

/// The `r` smallest eigenpairs of Q(p); `start` seeds Lanczos (ignored by the dense solver).
///
/// # Errors
/// [`ComputeError::NoConvergence`] if a dense or tridiagonal eigenproblem fails.
pub fn smallest(
    m: &GraphMatrices,
    p: &[f64],
    r: usize,
    start: &[f64],
) -> Result<Eigenpairs, ComputeError> {
    match m.len() <= DENSE_EIGEN_LIMIT {
        true => dense(m, p, r),
        false => lanczos(m, p, r, start),
    }
}

fn dense(m: &GraphMatrices, p: &[f64], r: usize) -> Result<Eigenpairs, ComputeError> {
    let n = m.len();
    let evd = m
        .q(p)
        .to_dense()
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| no_convergence("dense eigendecomposition of Q", e))?;
    let (s, u) = (evd.S().column_vector(), evd.U());
    let r = r.min(n);
    Ok(Eigenpairs {
        values: (0..r).map(|j| s[j]).collect(),
        vectors: (0..r)
            .map(|j| (0..n).map(|i| u[(i, j)]).collect())
            .collect(),
        converged: true,
    })
}

/// Lanczos with full reorthogonalisation (two Gram–Schmidt passes against the whole basis at
/// every step: O(k n) per step, affordable for k ≤ [`LANCZOS_MAX_STEPS`]) from `start`.
fn lanczos(
    m: &GraphMatrices,
    p: &[f64],
    r: usize,
    start: &[f64],
) -> Result<Eigenpairs, ComputeError> {
    let n = m.len();
    let steps = LANCZOS_MAX_STEPS.min(n);
    let mut basis = vec![normalised(start.to_vec())];
    let (mut alpha, mut beta): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    let mut w = vec![0.0; n];
    for k in 0..steps {
        m.q_apply_into(p, &basis[k], &mut w);
        if k > 0 {
            axpy(-beta[k - 1], &basis[k - 1], &mut w);
        }
        let a = dot(&w, &basis[k]);
        alpha.push(a);
        for _ in 0..2 {
            for v in &basis {
                axpy(-dot(&w, v), v, &mut w);
            }
        }
        let b = dot(&w, &w).sqrt();
        let last = k + 1 == steps;
        if (k + 1) % LANCZOS_CHECK_EVERY == 0 || last || b == 0.0 {
            let (theta, s) = tridiagonal_eigen(&alpha, &beta)?;
            let scale = theta.iter().fold(0.0_f64, |x, t| x.max(t.abs()));
            let want = r.min(k + 1);
            let converged = (0..want).all(|j| (b * s[(k, j)]).abs() <= LANCZOS_RESIDUAL * scale);
            if converged || last || b <= f64::EPSILON * scale {
                return Ok(ritz_pairs(&basis, &theta, &s, want, converged || b == 0.0));
            }
        }
        beta.push(b);
        basis.push(w.iter().map(|x| x / b).collect());
    }
    unreachable!("the loop returns at its last step")
}

fn ritz_pairs(
    basis: &[Vec<f64>],
    theta: &[f64],
    s: &Mat<f64>,
    r: usize,
    converged: bool,
) -> Eigenpairs {
    let n = basis[0].len();
    let vectors = (0..r)
        .map(|j| {
            let mut y = vec![0.0; n];
            for (i, q) in basis.iter().enumerate().take(s.nrows()) {
                axpy(s[(i, j)], q, &mut y);
            }
            normalised(y)
        })
        .collect();
    Eigenpairs {
        values: theta[..r].to_vec(),
        vectors,
        converged,
    }
}

/// Eigenvalues (ascending) and eigenvectors of the Lanczos tridiagonal matrix.
fn tridiagonal_eigen(alpha: &[f64], beta: &[f64]) -> Result<(Vec<f64>, Mat<f64>), ComputeError> {
    let k = alpha.len();
    let t = Mat::from_fn(k, k, |i, j| match i.abs_diff(j) {
        0 => alpha[i],
        1 => beta[i.min(j)],
        _ => 0.0,
    });
    let evd = t
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| no_convergence("tridiagonal eigenproblem", e))?;
    let s = evd.S().column_vector();
    Ok(((0..k).map(|j| s[j]).collect(), evd.U().to_owned()))
}

fn no_convergence(what: &'static str, e: impl std::fmt::Debug) -> ComputeError {
    ComputeError::NoConvergence {
        what,
        detail: format!("{e:?}"),
    }
}

/// v/‖v‖.
pub fn normalised(v: Vec<f64>) -> Vec<f64> {
    let norm = dot(&v, &v).sqrt();
    v.into_iter().map(|x| x / norm).collect()
}

/// y += a x.
pub fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::spanning_tree_digraph;

    /// Lanczos's four smallest Ritz values equal the dense eigenvalues: residual ≤ 1e-9 ‖Q‖
    /// gives eigenvalue errors of about residual²/gap, far below the 1e-8 ‖Q‖ allowed.
    #[test]
    fn lanczos_matches_dense_on_a_random_digraph() {
        let graph = spanning_tree_digraph(300, 5, 3).validate().unwrap();
        let m = GraphMatrices::new(&graph);
        let p: Vec<f64> = (0..300)
            .map(|i| 0.5 + 0.5 * ((i * 7) % 11) as f64 / 11.0)
            .collect();
        let d = dense(&m, &p, 4).unwrap();
        let l = lanczos(&m, &p, 4, &vec![1.0; 300]).unwrap();
        assert!(l.converged);
        let norm = d
            .values
            .iter()
            .fold(0.0_f64, |x, v| x.max(v.abs()))
            .max(1.0);
        for (a, b) in d.values.iter().zip(&l.values) {
            assert!((a - b).abs() <= 1e-8 * norm, "{a} vs {b}");
        }
    }
}
