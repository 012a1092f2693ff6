//! Extreme eigenvalues and singular values: dense faer for n ≤ [`DENSE_LIMIT`], Lanczos
//! with full reorthogonalisation above it.

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};

use crate::error::ComputeError;
use crate::matrices::{GraphMatrices, Sparse};

/// Largest n for which dense decompositions (and the whole spectrum of Q) are computed.
pub const DENSE_LIMIT: usize = 1000;

/// Relative accuracy of Lanczos Ritz values: stop when the residual bound |β_k y_k| is at
/// most this times the Ritz value (the Ritz value is then within that relative distance
/// of an eigenvalue).
const LANCZOS_TOL: f64 = 1e-12;

/// Lanczos steps before giving up.
const LANCZOS_MAX_STEPS: usize = 300;

/// The spectrum of a symmetric matrix Q, as far as computed.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Smallest eigenvalue; `None` if Q is not positive definite and n is too large for
    /// the dense method (the sparse Cholesky failed, so its sign is known but not its value).
    pub lambda_min: Option<f64>,
    /// All eigenvalues in nondecreasing order, for n ≤ [`DENSE_LIMIT`].
    pub all: Option<Vec<f64>>,
}

impl Spectrum {
    /// λ_min(Q) if Q is positive definite.
    pub fn positive_definite(&self) -> Option<f64> {
        self.lambda_min.filter(|l| *l > 0.0)
    }
}

/// Eigenvalues of the symmetric matrix Q: dense for small n, else λ_min(Q) by Lanczos on
/// Q⁻¹ (through a sparse Cholesky factorisation, whose failure shows Q is not ≻ 0).
///
/// # Errors
/// [`ComputeError::NoConvergence`] if an eigensolver fails.
pub fn spectrum(q: &Sparse) -> Result<Spectrum, ComputeError> {
    if q.nrows() <= DENSE_LIMIT {
        let all = q
            .to_dense()
            .self_adjoint_eigenvalues(Side::Lower)
            .map_err(|e| no_convergence("dense eigenvalues of Q", e))?;
        return Ok(Spectrum {
            lambda_min: Some(all[0]),
            all: Some(all),
        });
    }
    match lambda_min_lanczos(q) {
        Ok(l) => Ok(Spectrum {
            lambda_min: Some(l),
            all: None,
        }),
        Err(ComputeError::NotPositiveDefinite { .. }) => Ok(Spectrum {
            lambda_min: None,
            all: None,
        }),
        Err(e) => Err(e),
    }
}

/// λ_min(Q) of a symmetric positive definite Q by Lanczos on Q⁻¹, applied through a sparse
/// Cholesky factorisation (whose success also proves Q ≻ 0).
///
/// # Errors
/// [`ComputeError::NotPositiveDefinite`] if the factorisation fails,
/// [`ComputeError::NoConvergence`] if Lanczos does not converge.
pub fn lambda_min_lanczos(q: &Sparse) -> Result<f64, ComputeError> {
    let n = q.nrows();
    let llt = q
        .sp_cholesky(Side::Lower)
        .map_err(|e| ComputeError::NotPositiveDefinite {
            matrix: "Q",
            detail: format!("sparse Cholesky failed: {e:?}"),
        })?;
    let inverse = |x: &[f64]| {
        let mut y = Mat::from_fn(n, 1, |i, _| x[i]);
        llt.solve_in_place(y.as_mut());
        (0..n).map(|i| y[(i, 0)]).collect()
    };
    Ok(1.0 / lanczos_largest(n, inverse, "Lanczos for λ_min(Q)")?)
}

/// σ̄(L+B), the largest singular value: dense SVD for small n, else Lanczos on (L+B)ᵀ(L+B).
///
/// # Errors
/// [`ComputeError::NoConvergence`] if the solver fails.
pub fn sigma_max(m: &GraphMatrices) -> Result<f64, ComputeError> {
    let n = m.len();
    if n <= DENSE_LIMIT {
        let s = m
            .l_plus_b()
            .to_dense()
            .singular_values()
            .map_err(|e| no_convergence("dense SVD of L+B", e))?;
        Ok(s[0])
    } else {
        sigma_max_lanczos(m)
    }
}

/// σ̄(L+B) by Lanczos on (L+B)ᵀ(L+B).
///
/// # Errors
/// [`ComputeError::NoConvergence`] if Lanczos does not converge.
pub fn sigma_max_lanczos(m: &GraphMatrices) -> Result<f64, ComputeError> {
    let gram = |x: &[f64]| m.apply(&m.apply(x, false), true);
    Ok(lanczos_largest(m.len(), gram, "Lanczos for σ̄(L+B)")?.sqrt())
}

fn no_convergence(what: &'static str, e: impl std::fmt::Debug) -> ComputeError {
    ComputeError::NoConvergence {
        what,
        detail: format!("{e:?}"),
    }
}

/// Largest eigenvalue of the symmetric positive semidefinite operator `op` by Lanczos with
/// full reorthogonalisation, from a fixed pseudo-random start vector.
fn lanczos_largest(
    n: usize,
    mut op: impl FnMut(&[f64]) -> Vec<f64>,
    what: &'static str,
) -> Result<f64, ComputeError> {
    let mut basis: Vec<Vec<f64>> = vec![normalised(start_vector(n))];
    let (mut alpha, mut beta) = (Vec::new(), Vec::new());
    let steps = LANCZOS_MAX_STEPS.min(n);
    for k in 0..steps {
        let mut w = op(&basis[k]);
        alpha.push(dot(&w, &basis[k]));
        for _ in 0..2 {
            for v in &basis {
                axpy(-dot(&w, v), v, &mut w);
            }
        }
        let b = dot(&w, &w).sqrt();
        let (theta, last) = largest_ritz(&alpha, &beta)?;
        if (b * last).abs() <= LANCZOS_TOL * theta.abs() || k + 1 == n {
            return Ok(theta);
        }
        beta.push(b);
        basis.push(w.iter().map(|x| x / b).collect());
    }
    Err(ComputeError::NoConvergence {
        what,
        detail: format!("no convergence in {steps} steps"),
    })
}

/// Largest eigenvalue of the Lanczos tridiagonal matrix and the last component of its
/// eigenvector.
fn largest_ritz(alpha: &[f64], beta: &[f64]) -> Result<(f64, f64), ComputeError> {
    let k = alpha.len();
    let t = Mat::from_fn(k, k, |i, j| match i.abs_diff(j) {
        0 => alpha[i],
        1 => beta[i.min(j)],
        _ => 0.0,
    });
    let evd = t
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| no_convergence("tridiagonal eigenproblem", e))?;
    Ok((evd.S().column_vector()[k - 1], evd.U()[(k - 1, k - 1)]))
}

/// A deterministic start vector with no special structure (a fixed linear congruential
/// sequence in [0.5, 1.5)), so it is not orthogonal to any eigenvector in practice.
fn start_vector(n: usize) -> Vec<f64> {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    (0..n)
        .map(|_| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            0.5 + (state >> 11) as f64 / (1u64 << 53) as f64
        })
        .collect()
}

fn normalised(v: Vec<f64>) -> Vec<f64> {
    let norm = dot(&v, &v).sqrt();
    v.into_iter().map(|x| x / norm).collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}
