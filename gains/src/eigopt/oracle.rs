//! The eigen-oracle of the bundle method: the r smallest eigenpairs of Q(p) = P(L+B) +
//! (L+B)ᵀP, dense for n ≤ [`DENSE_EIGEN_LIMIT`], else Lanczos on Q x with full
//! reorthogonalisation from a warm start (the crate's one [`Lanczos`]). This one function is the only eigen-solver call of
//! the bundle method, so a better sparse solver can replace it in one place.

use faer::Side;

use crate::error::ComputeError;
use crate::lanczos::Lanczos;
use crate::matrices::{normalised, GraphMatrices};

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

/// Lanczos with full reorthogonalisation ([`Lanczos::full`], affordable for
/// k ≤ [`LANCZOS_MAX_STEPS`]) from `start`.
fn lanczos(
    m: &GraphMatrices,
    p: &[f64],
    r: usize,
    start: &[f64],
) -> Result<Eigenpairs, ComputeError> {
    let steps = LANCZOS_MAX_STEPS.min(m.len());
    let mut lanczos = Lanczos::full(start.to_vec());
    for k in 0..steps {
        let b = lanczos.step(|v, w| m.q_apply_into(p, v, w));
        let last = k + 1 == steps;
        if (k + 1) % LANCZOS_CHECK_EVERY == 0 || last || b == 0.0 {
            let evd = lanczos
                .tridiagonal()
                .self_adjoint_eigen(Side::Lower)
                .map_err(|e| no_convergence("tridiagonal eigenproblem", e))?;
            let (theta, s) = (evd.S().column_vector(), evd.U());
            let scale = (0..=k).fold(0.0_f64, |x, j| x.max(theta[j].abs()));
            let want = r.min(k + 1);
            let converged = (0..want).all(|j| (b * s[(k, j)]).abs() <= LANCZOS_RESIDUAL * scale);
            if converged || last || b <= f64::EPSILON * scale {
                return Ok(Eigenpairs {
                    values: (0..want).map(|j| theta[j]).collect(),
                    vectors: (0..want)
                        .map(|j| normalised(lanczos.ritz_vector(|i| s[(i, j)])))
                        .collect(),
                    converged: converged || b == 0.0,
                });
            }
        }
        lanczos.extend(b);
    }
    unreachable!("the loop returns at its last step")
}

fn no_convergence(what: &'static str, e: impl std::fmt::Debug) -> ComputeError {
    ComputeError::NoConvergence {
        what,
        detail: format!("{e:?}"),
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
