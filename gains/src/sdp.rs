//! The best positive diagonal P by a semidefinite program (clarabel).
//!
//! maximise t  subject to  P(L+B) + (L+B)ᵀP ⪰ t I,  ε ≤ p_i ≤ 1,  P = diag(p).
//!
//! The k_c2 bound depends on P only through λ̄_P/λ_min(Q) and both scale linearly with P,
//! so it is enough to maximise r(P) = λ_min(Q)/λ̄_P. Any feasible P with r(P) = r scaled
//! to λ̄_P = 1 is SDP-feasible (if its p_min/p_max ≥ ε) with t = r, so t* ≥ r; conversely
//! the SDP optimum has λ̄_P ≤ 1, so r(P*) ≥ t*. Hence P* maximises r among positive
//! diagonal P with p_min/p_max ≥ ε. ε is chosen below Lemma 2's h_min/h_max so that
//! Lemma 2's P is feasible and the optimum can never be worse than it.
//!
//! clarabel carries the PSD block densely (time about n⁶, memory n⁴), so this is the
//! reference for small n; `elsync gains --p optimal` uses the eigopt module.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{NonnegativeConeT, PSDTriangleConeT};
use serde::Serialize;

use crate::conic;
use crate::error::ComputeError;
use crate::matrices::GraphMatrices;

/// Largest number of followers for which the SDP is attempted (its PSD cone has
/// n(n+1)/2 entries).
pub const SDP_LIMIT: usize = 100;

/// What the solver did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SdpSolve {
    /// The optimal diagonal of P (normalised to max p_i = 1 by the constraints).
    pub p: Vec<f64>,
    /// The optimal t the solver claims (λ_min(Q) for its P).
    pub t_solver: f64,
    /// The floor ε on p_i.
    pub epsilon: f64,
    /// clarabel's status, e.g. `Solved`.
    pub status: String,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Solver wall time in seconds.
    pub solve_time_s: f64,
}

/// Solves the SDP for the graph with floor `epsilon` on p_i (the bundle method's
/// [`crate::eigopt::floor`], so that the two solve the same problem). This is the dense
/// reference for [`crate::eigopt`], sensible for n ≤ [`SDP_LIMIT`].
///
/// # Errors
/// [`ComputeError::Sdp`] if clarabel rejects the problem or does not report `Solved`
/// or `AlmostSolved`.
pub fn optimal_p(m: &GraphMatrices, epsilon: f64) -> Result<SdpSolve, ComputeError> {
    let n = m.len();
    let a = constraint_matrix(m);
    let nvec = n * (n + 1) / 2;
    let mut b = vec![0.0; nvec];
    b.extend(std::iter::repeat_n(1.0, n));
    b.extend(std::iter::repeat_n(-epsilon, n));
    let mut c = vec![0.0; n + 1];
    c[n] = -1.0;
    let cones = [PSDTriangleConeT(n), NonnegativeConeT(2 * n)];
    let sol = conic::solve(&CscMatrix::zeros((n + 1, n + 1)), &c, &a, &b, &cones)
        .map_err(|detail| ComputeError::Sdp { detail })?;
    Ok(SdpSolve {
        p: sol.x[..n].to_vec(),
        t_solver: sol.x[n],
        epsilon,
        status: format!("{:?}", sol.status),
        iterations: sol.iterations,
        solve_time_s: sol.solve_time,
    })
}

/// A in clarabel's form A x + s = b, x = (p, t): first the PSD slack
/// s = svec(Q(p) − tI) (upper triangle by columns, off-diagonal entries × √2), then
/// 1 − p_i ≥ 0, then p_i − ε ≥ 0.
fn constraint_matrix(m: &GraphMatrices) -> CscMatrix<f64> {
    let n = m.len();
    let svec = |i: usize, j: usize| j * (j + 1) / 2 + i;
    let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
    let mut push = |r: usize, c: usize, v: f64| {
        rows.push(r);
        cols.push(c);
        vals.push(v);
    };
    let lb = m.l_plus_b().as_ref();
    let (ptr, idx, val) = (lb.symbolic().col_ptr(), lb.symbolic().row_idx(), lb.val());
    for j in 0..n {
        for k in ptr[j]..ptr[j + 1] {
            // m_ij contributes p_i m_ij to Q_ij and to Q_ji.
            let (i, w) = (idx[k], val[k]);
            match i == j {
                true => push(svec(i, i), i, -2.0 * w),
                false => push(svec(i.min(j), i.max(j)), i, -std::f64::consts::SQRT_2 * w),
            }
        }
    }
    let nvec = n * (n + 1) / 2;
    for i in 0..n {
        push(svec(i, i), n, 1.0);
        push(nvec + i, i, 1.0);
        push(nvec + n + i, i, -1.0);
    }
    CscMatrix::new_from_triplets(nvec + 2 * n, n + 1, rows, cols, vals)
}
