//! L, B, L+B, H and Q of Lemma 2 (eqs. (eq_lem2), (eq_lem2_1)), stored sparse.

use faer::prelude::*;
use faer::sparse::{SparseColMat, Triplet};
use faer::Mat;

use crate::error::ComputeError;
use crate::topology::Graph;

/// Largest n for which H is computed by a sparse LU; above it, by BiCGSTAB.
pub const DIRECT_LIMIT: usize = 1000;

/// Normwise backward error at which BiCGSTAB stops (a few hundred ulps): h then has
/// relative error at most about cond(L+B) times this.
const ITERATIVE_TOL: f64 = 1e-13;

/// BiCGSTAB iterations before giving up.
const ITERATIVE_MAX_STEPS: usize = 5000;

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// A sparse square matrix in faer's compressed-column form.
pub type Sparse = SparseColMat<usize, f64>;

/// The graph matrices: L (Laplacian of the follower digraph) and B = diag(b_i).
#[derive(Debug, Clone)]
pub struct GraphMatrices {
    /// b_i.
    pinning: Vec<f64>,
    /// The entries of L+B: -a_ij off the diagonal, d_i + b_i on it.
    l_plus_b: Sparse,
}

impl GraphMatrices {
    /// Builds L+B from a validated graph: (L+B)_ii = Σ_j a_ij + b_i, (L+B)_ij = -a_ij.
    pub fn new(graph: &Graph) -> Self {
        let n = graph.len();
        let mut diag = graph.pinning.clone();
        let mut entries = Vec::with_capacity(graph.links.len() + n);
        for link in &graph.links {
            diag[link.to] += link.weight;
            entries.push(Triplet::new(link.to, link.from, -link.weight));
        }
        entries.extend(diag.iter().enumerate().map(|(i, &d)| Triplet::new(i, i, d)));
        let l_plus_b = Sparse::try_new_from_triplets(n, n, &entries)
            .expect("indices are in range and each (i, j) occurs once");
        GraphMatrices {
            pinning: graph.pinning.clone(),
            l_plus_b,
        }
    }

    /// Number of followers n.
    pub fn len(&self) -> usize {
        self.pinning.len()
    }

    /// Always false: a graph has followers.
    pub fn is_empty(&self) -> bool {
        self.pinning.is_empty()
    }

    /// b_i, the diagonal of B.
    pub fn pinning(&self) -> &[f64] {
        &self.pinning
    }

    /// L+B, sparse.
    pub fn l_plus_b(&self) -> &Sparse {
        &self.l_plus_b
    }

    /// L = (L+B) - B, dense (for display of small graphs).
    pub fn laplacian_dense(&self) -> Mat<f64> {
        let mut l = self.l_plus_b.to_dense();
        for (i, b) in self.pinning.iter().enumerate() {
            l[(i, i)] -= b;
        }
        l
    }

    /// y = (L+B) x if `transpose` is false, else y = (L+B)ᵀ x.
    pub fn apply(&self, x: &[f64], transpose: bool) -> Vec<f64> {
        let m = self.l_plus_b.as_ref();
        let (ptr, rows, vals) = (m.symbolic().col_ptr(), m.symbolic().row_idx(), m.val());
        let mut y = vec![0.0; x.len()];
        for j in 0..x.len() {
            for k in ptr[j]..ptr[j + 1] {
                match transpose {
                    false => y[rows[k]] += vals[k] * x[j],
                    true => y[j] += vals[k] * x[rows[k]],
                }
            }
        }
        y
    }

    /// H = (L+B)⁻¹ 1 (eq. (eq_lem2)): by a sparse LU for n ≤ [`DIRECT_LIMIT`], else by
    /// Jacobi-preconditioned BiCGSTAB (an LU of a random expander-like digraph fills in
    /// catastrophically). All h_i > 0 certifies that the Z-matrix L+B is a nonsingular
    /// M-matrix (a Z-matrix A with A x > 0 for some x > 0 is one).
    ///
    /// # Errors
    /// [`ComputeError::Singular`], [`ComputeError::NoConvergence`] or
    /// [`ComputeError::NotMMatrix`].
    pub fn h(&self) -> Result<Vec<f64>, ComputeError> {
        let h = match self.len() <= DIRECT_LIMIT {
            true => self.solve_direct()?,
            false => self.solve_iterative()?,
        };
        match h.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
            Some(index) => Err(ComputeError::NotMMatrix {
                index,
                value: h[index],
            }),
            None => Ok(h),
        }
    }

    fn solve_direct(&self) -> Result<Vec<f64>, ComputeError> {
        let lu = self.l_plus_b.sp_lu().map_err(|e| ComputeError::Singular {
            detail: format!("{e:?}"),
        })?;
        let mut rhs = Mat::<f64>::ones(self.len(), 1);
        lu.solve_in_place(rhs.as_mut());
        Ok((0..self.len()).map(|i| rhs[(i, 0)]).collect())
    }

    /// BiCGSTAB for (L+B) h = 1, right-preconditioned by the diagonal plus a coarse
    /// correction on the constant vector (the near-null vector of L+B when few followers
    /// see the leader: 1ᵀ(L+B)1 = Σ b_i), until the normwise backward error
    /// ‖1 − (L+B)h‖ / (‖L+B‖_∞‖h‖ + ‖1‖) of the recomputed true residual is at most
    /// [`ITERATIVE_TOL`].
    fn solve_iterative(&self) -> Result<Vec<f64>, ComputeError> {
        let n = self.len();
        let diag = self.diagonal();
        let coarse = 1.0 / self.pinning.iter().sum::<f64>();
        let precond = |v: &[f64]| {
            let c = coarse * v.iter().sum::<f64>();
            v.iter()
                .zip(&diag)
                .map(|(x, d)| x / d + c)
                .collect::<Vec<_>>()
        };
        let b_norm = (n as f64).sqrt();
        // ‖L+B‖_∞ = max_i 2(d_i + b_i) − b_i ≤ 2 max diagonal.
        let a_norm = 2.0 * diag.iter().copied().fold(0.0, f64::max);
        let mut x = vec![0.0; n];
        let mut r = vec![1.0; n];
        let r_hat = r.clone();
        let (mut rho, mut alpha, mut omega) = (1.0, 1.0, 1.0);
        let (mut v, mut p) = (vec![0.0; n], vec![0.0; n]);
        for _ in 0..ITERATIVE_MAX_STEPS {
            let rho_new = dot(&r_hat, &r);
            let beta = (rho_new / rho) * (alpha / omega);
            for i in 0..n {
                p[i] = r[i] + beta * (p[i] - omega * v[i]);
            }
            let y = precond(&p);
            v = self.apply(&y, false);
            alpha = rho_new / dot(&r_hat, &v);
            let s: Vec<f64> = r.iter().zip(&v).map(|(r, v)| r - alpha * v).collect();
            let z = precond(&s);
            let t = self.apply(&z, false);
            omega = dot(&t, &s) / dot(&t, &t);
            for i in 0..n {
                x[i] += alpha * y[i] + omega * z[i];
                r[i] = s[i] - omega * t[i];
            }
            rho = rho_new;
            let scale = a_norm * dot(&x, &x).sqrt() + b_norm;
            if dot(&r, &r).sqrt() <= ITERATIVE_TOL * scale {
                let ax = self.apply(&x, false);
                let true_residual: f64 = ax.iter().map(|v| (1.0 - v).powi(2)).sum::<f64>().sqrt();
                if true_residual <= ITERATIVE_TOL * scale {
                    return Ok(x);
                }
                r = ax.iter().map(|v| 1.0 - v).collect();
            }
            if !(omega.is_finite() && alpha.is_finite()) || omega == 0.0 {
                break;
            }
        }
        Err(ComputeError::NoConvergence {
            what: "BiCGSTAB for H = (L+B)^-1 1",
            detail: format!(
                "backward error above {ITERATIVE_TOL:e} after at most {ITERATIVE_MAX_STEPS} steps"
            ),
        })
    }

    /// The diagonal of L+B, d_i + b_i > 0.
    fn diagonal(&self) -> Vec<f64> {
        let m = self.l_plus_b.as_ref();
        let (ptr, rows, vals) = (m.symbolic().col_ptr(), m.symbolic().row_idx(), m.val());
        (0..self.len())
            .map(|j| {
                (ptr[j]..ptr[j + 1])
                    .filter(|&k| rows[k] == j)
                    .map(|k| vals[k])
                    .sum()
            })
            .collect()
    }

    /// Q = P(L+B) + (L+B)ᵀP for P = diag(p) (eq. (eq_lem2_1)). Each off-diagonal entry is
    /// the sum of the same two products p_i m_ij and p_j m_ji in either triangle, so Q is
    /// exactly symmetric.
    pub fn q(&self, p: &[f64]) -> Sparse {
        let m = self.l_plus_b.as_ref();
        let (ptr, rows, vals) = (m.symbolic().col_ptr(), m.symbolic().row_idx(), m.val());
        let mut entries = Vec::with_capacity(2 * vals.len());
        for j in 0..self.len() {
            for k in ptr[j]..ptr[j + 1] {
                let (i, w) = (rows[k], p[rows[k]] * vals[k]);
                entries.push(Triplet::new(i, j, w));
                entries.push(Triplet::new(j, i, w));
            }
        }
        Sparse::try_new_from_triplets(self.len(), self.len(), &entries)
            .expect("indices are in range")
    }
}
