//! Extreme eigenvalues and singular values: dense faer for n ≤ [`DENSE_LIMIT`], Lanczos
//! with partial reorthogonalisation (Simon 1984) above it.

use faer::{Mat, Side};

use crate::error::ComputeError;
use crate::matrices::{dot, GraphMatrices};

/// Largest n for which dense decompositions (and the whole spectrum of Q) are computed.
pub const DENSE_LIMIT: usize = 1000;

/// Relative accuracy of Lanczos Ritz values: stop when the residual bound |β_k y_k| is at
/// most this times the Ritz value (the Ritz value is then within that relative distance
/// of an eigenvalue).
const LANCZOS_TOL: f64 = 1e-12;

/// Lanczos steps before giving up (memory: this many vectors of length n).
const LANCZOS_MAX_STEPS: usize = 600;

/// Steps between convergence checks (each solves the k×k tridiagonal eigenproblem).
const LANCZOS_CHECK_EVERY: usize = 5;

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

/// Eigenvalues of Q = P(L+B) + (L+B)ᵀP, P = diag(p): all of them densely for small n,
/// else λ_min(Q) by Lanczos.
///
/// # Errors
/// [`ComputeError::NoConvergence`] if an eigensolver fails.
pub fn spectrum(m: &GraphMatrices, p: &[f64]) -> Result<Spectrum, ComputeError> {
    if m.len() <= DENSE_LIMIT {
        let all = m
            .q(p)
            .to_dense()
            .self_adjoint_eigenvalues(Side::Lower)
            .map_err(|e| no_convergence("dense eigenvalues of Q", e))?;
        return Ok(Spectrum {
            lambda_min: all[0],
            all: Some(all),
        });
    }
    Ok(Spectrum {
        lambda_min: lambda_min_lanczos(m, p)?,
        all: None,
    })
}

/// λ_min(Q) of Q = P(L+B) + (L+B)ᵀP by Lanczos on Q x (formed row by row,
/// [`GraphMatrices::q_apply_into`]); the smallest Ritz value needs no factorisation, so it
/// also works, and tells the sign, when Q is indefinite.
///
/// # Errors
/// [`ComputeError::NoConvergence`] if Lanczos does not converge.
pub fn lambda_min_lanczos(m: &GraphMatrices, p: &[f64]) -> Result<f64, ComputeError> {
    let apply = |x: &[f64], y: &mut [f64]| m.q_apply_into(p, x, y);
    lanczos(m.len(), apply, Extreme::Smallest, "Lanczos for λ_min(Q)")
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
    let gram = |x: &[f64], y: &mut [f64]| m.gram_into(x, y);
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

/// An extreme eigenvalue of the symmetric operator `op` (`op(x, y)` sets y = A x) by
/// Lanczos with partial reorthogonalisation (H. D. Simon, "The Lanczos algorithm with
/// partial reorthogonalization", Math. Comp. 42 (1984), 115–142), from a fixed
/// pseudo-random start vector; convergence is checked every [`LANCZOS_CHECK_EVERY`] steps.
///
/// Each step subtracts β_{k−1}q_{k−1} from A q_k and projects out q_k twice (the
/// three-term recurrence with local reorthogonalisation). Simon's recurrence then
/// estimates ω_j ≈ q_{k+1}ᵀq_j for the older vectors, with a rounding term ε₁‖A‖ of the
/// sign that increases |ω_j|, ε₁ = √n ε/2 and ‖A‖ estimated by max |α_k| + β_k + β_{k−1}
/// (the choices of PROPACK and SLEPc). When some |ω_j| exceeds δ = √(ε/steps), q_{k+1}
/// and then q_{k+2} are orthogonalised against the whole basis (modified Gram–Schmidt,
/// a second pass if the first removed more than 1 − 1/√2 of the norm: the criterion of
/// Daniel, Gragg, Kaufman and Stewart). The basis so stays semi-orthogonal
/// (|q_iᵀq_j| ≤ δ ≤ √(ε/k)), and Simon proves that then the tridiagonal matrix is, up to
/// O(ε‖A‖), the projection of A onto an orthonormal basis of the Krylov space: its Ritz
/// values and residual bounds are as good as with full reorthogonalisation, which costs
/// O(k n) at every step instead of only at the few steps where ω_j reaches δ. If β_k gets
/// so small that the estimates mean nothing (δβ_k < ε₁‖A‖), every later step is
/// orthogonalised against the whole basis.
fn lanczos(
    n: usize,
    mut op: impl FnMut(&[f64], &mut [f64]),
    which: Extreme,
    what: &'static str,
) -> Result<f64, ComputeError> {
    let steps = LANCZOS_MAX_STEPS.min(n);
    let eps1 = (n as f64).sqrt() * f64::EPSILON / 2.0;
    let delta = (f64::EPSILON / steps as f64).sqrt();
    let mut basis: Vec<Vec<f64>> = vec![normalised(start_vector(n))];
    let (mut alpha, mut beta) = (Vec::new(), Vec::new());
    // ω estimates for the current vector q_k (ω[k] = 1) and for q_{k−1}.
    let (mut omega, mut omega_prev) = (vec![1.0], Vec::new());
    let mut a_norm: f64 = 0.0;
    let (mut again, mut full) = (false, false);
    for k in 0..steps {
        let mut w = vec![0.0; n];
        op(&basis[k], &mut w);
        let b_prev = match k {
            0 => 0.0,
            _ => beta[k - 1],
        };
        if k > 0 {
            axpy(-b_prev, &basis[k - 1], &mut w);
        }
        let mut a = 0.0;
        for _ in 0..2 {
            let c = dot(&w, &basis[k]);
            axpy(-c, &basis[k], &mut w);
            a += c;
        }
        alpha.push(a);
        let mut b = dot(&w, &w).sqrt();
        a_norm = a_norm.max(a.abs() + b + b_prev);
        full |= delta * b < eps1 * a_norm;
        let rounding = eps1 * a_norm;
        let mut next = vec![0.0; k + 2];
        if b > 0.0 {
            for j in 0..k {
                let mut t =
                    beta[j] * omega[j + 1] + (alpha[j] - a) * omega[j] - b_prev * omega_prev[j];
                if j > 0 {
                    t += beta[j - 1] * omega[j - 1];
                }
                next[j] = (t + rounding.copysign(t)) / b;
            }
            next[k] = rounding / b;
        }
        next[k + 1] = 1.0;
        if full || again || next[..k].iter().any(|x| x.abs() > delta) {
            // The next vector too: q_{k+1}'s remaining components of size ε would
            // otherwise grow back at once through the recurrence.
            again = !again && !full;
            for _ in 0..2 {
                for v in &basis {
                    axpy(-dot(&w, v), v, &mut w);
                }
                let before = b;
                b = dot(&w, &w).sqrt();
                if b >= before * std::f64::consts::FRAC_1_SQRT_2 {
                    break;
                }
            }
            next[..=k].fill(eps1);
        }
        if (k + 1) % LANCZOS_CHECK_EVERY == 0 || k + 1 == steps || b == 0.0 {
            let (theta, last) = extreme_ritz(&alpha, &beta, which)?;
            if (b * last).abs() <= LANCZOS_TOL * theta.abs() || k + 1 == n || b == 0.0 {
                return Ok(theta);
            }
        }
        beta.push(b);
        w.iter_mut().for_each(|x| *x /= b);
        basis.push(w);
        omega_prev = std::mem::replace(&mut omega, next);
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

fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}
