//! The bundle subproblem (Helmberg–Rendl's spectral bundle with a box):
//!
//! maximise t − (u/2)‖p − p̂‖²  subject to  Vᵀ Q(p) V ⪰ t I_k,  ⟨ḡ, p⟩ ≥ t,  ε ≤ p_i ≤ 1,
//!
//! with V the n×k bundle (orthonormal columns) and ḡ_i = ⟨A_i, W̄⟩ the aggregate of the
//! discarded part of earlier models (A_i = e_i a_iᵀ + a_i e_iᵀ, a_i row i of L+B). Its
//! optimal dual (Z ⪰ 0 on the k×k block, α ≥ 0 on the aggregate, tr Z + α = 1) gives the
//! new aggregate W = V Z Vᵀ + α W̄. A small SDP with an r×r cone, solved by clarabel.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{NonnegativeConeT, PSDTriangleConeT};
use faer::Mat;

use crate::conic;
use crate::error::ComputeError;

/// The cutting-plane model: the bundle and the aggregate.
pub struct Model<'a> {
    /// Bundle vectors v_1 … v_k (orthonormal), each of length n.
    pub v: &'a [Vec<f64>],
    /// (L+B) v_j for each bundle vector.
    pub av: &'a [Vec<f64>],
    /// ḡ, if there is an aggregate.
    pub aggregate: Option<&'a [f64]>,
}

/// The subproblem's solution.
pub struct Step {
    /// The trial point.
    pub p: Vec<f64>,
    /// The model's value t at the trial point.
    pub model_value: f64,
    /// The dual Z on the bundle block (k×k, symmetric).
    pub z: Mat<f64>,
    /// The dual α on the aggregate (0 without one).
    pub alpha: f64,
}

/// Solves the subproblem around `centre` with proximal weight `u` and floor `epsilon`.
///
/// # Errors
/// [`ComputeError::Sdp`] if clarabel fails or does not report `Solved`/`AlmostSolved`.
pub fn solve(model: &Model, centre: &[f64], u: f64, epsilon: f64) -> Result<Step, ComputeError> {
    let n = centre.len();
    let k = model.v.len();
    let agg = usize::from(model.aggregate.is_some());
    let nvec = k * (k + 1) / 2;
    let psd_row = agg + 2 * n;
    let svec = |a: usize, b: usize| psd_row + b * (b + 1) / 2 + a;
    let (mut colptr, mut rows, mut vals) = (vec![0], Vec::new(), Vec::new());
    for i in 0..n {
        if let Some(g) = model.aggregate {
            rows.push(0);
            vals.push(-g[i]);
        }
        rows.extend([agg + i, agg + n + i]);
        vals.extend([1.0, -1.0]);
        // M_i = Vᵀ A_i V = x cᵀ + c xᵀ with x = row i of V, c = row i of (L+B)V.
        for b in 0..k {
            for a in 0..=b {
                let (xa, xb) = (model.v[a][i], model.v[b][i]);
                let (ca, cb) = (model.av[a][i], model.av[b][i]);
                let entry = xa * cb + ca * xb;
                rows.push(svec(a, b));
                vals.push(
                    -entry
                        * if a == b {
                            1.0
                        } else {
                            std::f64::consts::SQRT_2
                        },
                );
            }
        }
        colptr.push(rows.len());
    }
    if agg == 1 {
        rows.push(0);
        vals.push(1.0);
    }
    for b in 0..k {
        rows.push(svec(b, b));
        vals.push(1.0);
    }
    colptr.push(rows.len());
    let a_mat = CscMatrix::new(psd_row + nvec, n + 1, colptr, rows, vals);
    let p_mat = CscMatrix::new(
        n + 1,
        n + 1,
        (0..=n).chain([n]).collect(),
        (0..n).collect(),
        vec![u; n],
    );
    let mut q: Vec<f64> = centre.iter().map(|c| -u * c).collect();
    q.push(-1.0);
    let mut b = vec![0.0; agg];
    b.extend(std::iter::repeat_n(1.0, n));
    b.extend(std::iter::repeat_n(-epsilon, n));
    b.extend(std::iter::repeat_n(0.0, nvec));
    let cones = [NonnegativeConeT(agg + 2 * n), PSDTriangleConeT(k)];
    let sol = conic::solve(&p_mat, &q, &a_mat, &b, &cones).map_err(|detail| ComputeError::Sdp {
        detail: format!("bundle subproblem: {detail}"),
    })?;
    let z = Mat::from_fn(k, k, |a, b| {
        let (lo, hi) = (a.min(b), a.max(b));
        let scale = if a == b {
            1.0
        } else {
            std::f64::consts::FRAC_1_SQRT_2
        };
        sol.z[svec(lo, hi)] * scale
    });
    Ok(Step {
        p: sol.x[..n].to_vec(),
        model_value: sol.x[n],
        z,
        alpha: if agg == 1 { sol.z[0] } else { 0.0 },
    })
}
