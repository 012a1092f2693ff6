//! Extreme eigenvalues and singular values: dense faer for n ≤ [`DENSE_LIMIT`], Lanczos
//! with full reorthogonalisation above it.

use faer::{Mat, Side};

use crate::error::ComputeError;
use crate::matrices::{GraphMatrices, Sparse};

/// Largest n for which dense decompositions (and the whole spectrum of Q) are computed.
pub const DENSE_LIMIT: usize = 1000;

/// Relative accuracy of Lanczos Ritz values: stop when the residual bound |β_k y_k| is at
/// most this times the Ritz value (the Ritz value is then within that relative distance
/// of an eigenvalue).
const LANCZOS_TOL: f64 = 1e-12;

/// Lanczos steps before giving up (memory: this many vectors of length n).
const LANCZOS_MAX_STEPS: usize = 600;

/// Steps between convergence checks (each solves the k×k tridiagonal eigenproblem).
const LANCZOS_CHECK_EVERY: usize = 10;

/// The spectrum of a symmetric matrix Q, as far as computed.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Smallest eigenvalue.
    pub lambda_min: f64,
    /// All eigenvalues in nondecreasing order, for n ≤ [`DENSE_LIMIT`].
    pub all: Option<Vec<f64>>,
}

impl Spectrum {
    /// λ_min(Q) if Q is positive definite.
    pub fn positive_definite(&self) -> Option<f64> {
        (self.lambda_min > 0.0).then_some(self.lambda_min)
    }
}

/// Eigenvalues of the symmetric matrix Q: all of them densely for small n, else λ_min(Q)
/// by Lanczos.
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
            lambda_min: all[0],
            all: Some(all),
        });
    }
    Ok(Spectrum {
        lambda_min: lambda_min_lanczos(q)?,
        all: None,
    })
}

/// λ_min(Q) of a symmetric Q by Lanczos (smallest Ritz value; needs no factorisation, so
/// it also works, and tells the sign, when Q is indefinite).
///
/// # Errors
/// [`ComputeError::NoConvergence`] if Lanczos does not converge.
pub fn lambda_min_lanczos(q: &Sparse) -> Result<f64, ComputeError> {
    let m = q.as_ref();
    let (ptr, rows, vals) = (m.symbolic().col_ptr(), m.symbolic().row_idx(), m.val());
    let apply = |x: &[f64]| {
        let mut y = vec![0.0; x.len()];
        for j in 0..x.len() {
            for k in ptr[j]..ptr[j + 1] {
                y[rows[k]] += vals[k] * x[j];
            }
        }
        y
    };
    lanczos(q.nrows(), apply, Extreme::Smallest, "Lanczos for λ_min(Q)")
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
    Ok(lanczos(m.len(), gram, Extreme::Largest, "Lanczos for σ̄(L+B)")?.sqrt())
}

fn no_convergence(what: &'static str, e: impl std::fmt::Debug) -> ComputeError {
    ComputeError::NoConvergence {
        what,
        detail: format!("{e:?}"),
    }
}

/// Which end of the spectrum.
#[derive(Clone, Copy)]
enum Extreme {
    Smallest,
    Largest,
}

/// An extreme eigenvalue of the symmetric operator `op` by Lanczos with full
/// reorthogonalisation, from a fixed pseudo-random start vector. Convergence is checked
/// every [`LANCZOS_CHECK_EVERY`] steps.
fn lanczos(
    n: usize,
    mut op: impl FnMut(&[f64]) -> Vec<f64>,
    which: Extreme,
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
        if (k + 1) % LANCZOS_CHECK_EVERY == 0 || k + 1 == steps || b == 0.0 {
            let (theta, last) = extreme_ritz(&alpha, &beta, which)?;
            if (b * last).abs() <= LANCZOS_TOL * theta.abs() || k + 1 == n || b == 0.0 {
                return Ok(theta);
            }
        }
        beta.push(b);
        basis.push(w.iter().map(|x| x / b).collect());
    }
    Err(ComputeError::NoConvergence {
        what,
        detail: format!("no convergence in {steps} steps"),
    })
}

/// The extreme eigenvalue of the Lanczos tridiagonal matrix and the last component of its
/// eigenvector.
fn extreme_ritz(alpha: &[f64], beta: &[f64], which: Extreme) -> Result<(f64, f64), ComputeError> {
    let k = alpha.len();
    let t = Mat::from_fn(k, k, |i, j| match i.abs_diff(j) {
        0 => alpha[i],
        1 => beta[i.min(j)],
        _ => 0.0,
    });
    let evd = t
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| no_convergence("tridiagonal eigenproblem", e))?;
    let index = match which {
        Extreme::Smallest => 0,
        Extreme::Largest => k - 1,
    };
    Ok((evd.S().column_vector()[index], evd.U()[(k - 1, index)]))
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
