//! L, B, L+B, H and Q of Lemma 2 (eqs. (eq_lem2), (eq_lem2_1)), stored sparse.

use faer::prelude::*;
use faer::sparse::{SparseColMat, Triplet};
use faer::Mat;

use crate::error::ComputeError;
use crate::topology::Graph;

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

    /// H = (L+B)⁻¹ 1 (eq. (eq_lem2)) by a sparse LU; all h_i > 0 certifies that the
    /// Z-matrix L+B is a nonsingular M-matrix (a Z-matrix A with A x > 0 for some x > 0 is one).
    ///
    /// # Errors
    /// [`ComputeError::Singular`] or [`ComputeError::NotMMatrix`].
    pub fn h(&self) -> Result<Vec<f64>, ComputeError> {
        let lu = self.l_plus_b.sp_lu().map_err(|e| ComputeError::Singular {
            detail: format!("{e:?}"),
        })?;
        let mut rhs = Mat::<f64>::ones(self.len(), 1);
        lu.solve_in_place(rhs.as_mut());
        let h: Vec<f64> = (0..self.len()).map(|i| rhs[(i, 0)]).collect();
        match h.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
            Some(index) => Err(ComputeError::NotMMatrix {
                index,
                value: h[index],
            }),
            None => Ok(h),
        }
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
