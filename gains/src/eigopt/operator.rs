//! A matrix with the sparsity of L+B as the left factor of dense products, stored densely
//! (faer's blocked matrix product) when it is well filled and sparsely otherwise, so that a
//! product with an n×n dense matrix costs O(n³) on a complete digraph but O(nnz·n) on a
//! ring.

use faer::linalg::matmul::matmul;
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::sparse::Triplet;
use faer::{get_global_parallelism, Accum, Mat, MatRef};

use crate::matrices::{GraphMatrices, Sparse};

/// Above this fraction of nonzeros a matrix is stored densely (the dense product is several
/// times faster per entry than the sparse one).
const DENSE_FILL: f64 = 0.05;

/// A square matrix, dense or sparse by its fill.
pub enum Operator {
    /// Stored densely.
    Dense(Mat<f64>),
    /// Stored in compressed columns.
    Sparse(Sparse),
}

impl Operator {
    /// Wraps `a`, dense if more than [`DENSE_FILL`] of its entries are nonzero.
    pub fn new(a: Sparse) -> Self {
        let n = a.nrows() as f64;
        match a.compute_nnz() as f64 > DENSE_FILL * n * n {
            true => Operator::Dense(a.to_dense()),
            false => Operator::Sparse(a),
        }
    }

    /// self · x.
    pub fn times(&self, x: MatRef<'_, f64>) -> Mat<f64> {
        let par = get_global_parallelism();
        match self {
            Operator::Dense(a) => {
                let mut out = Mat::zeros(a.nrows(), x.ncols());
                matmul(out.as_mut(), Accum::Replace, a.as_ref(), x, 1.0, par);
                out
            }
            Operator::Sparse(a) => {
                let mut out = Mat::zeros(a.nrows(), x.ncols());
                sparse_dense_matmul(out.as_mut(), Accum::Replace, a.as_ref(), x, 1.0, par);
                out
            }
        }
    }

    /// y = self · x for one vector.
    pub fn apply(&self, x: &[f64], y: &mut [f64]) {
        let x = MatRef::from_column_major_slice(x, x.len(), 1);
        let out = self.times(x);
        y.copy_from_slice(out.col_as_slice(0));
    }
}

/// Calls `f(i, k, a_ik)` for every stored entry of L+B.
pub fn for_each_entry(m: &GraphMatrices, mut f: impl FnMut(usize, usize, f64)) {
    let a = m.l_plus_b().as_ref();
    let (ptr, rows, vals) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    for k in 0..m.len() {
        for idx in ptr[k]..ptr[k + 1] {
            f(rows[idx], k, vals[idx]);
        }
    }
}

/// Q(p) − tI = P(L+B) + (L+B)ᵀP − tI (eq. (eq_lem2_1) shifted), dense.
pub fn slack_dense(m: &GraphMatrices, p: &[f64], t: f64) -> Mat<f64> {
    let n = m.len();
    let mut s = Mat::zeros(n, n);
    for_each_entry(m, |i, k, a| {
        s[(i, k)] += p[i] * a;
        s[(k, i)] += p[i] * a;
    });
    for i in 0..n {
        s[(i, i)] -= t;
    }
    s
}

impl Operator {
    /// Q(p) − tI stored like `self` (dense or sparse).
    pub fn slack_like(&self, m: &GraphMatrices, p: &[f64], t: f64) -> Operator {
        match self {
            Operator::Dense(_) => Operator::Dense(slack_dense(m, p, t)),
            Operator::Sparse(_) => {
                let mut entries = Vec::with_capacity(2 * m.l_plus_b().compute_nnz() + m.len());
                for_each_entry(m, |i, k, a| {
                    entries.push(Triplet::new(i, k, p[i] * a));
                    entries.push(Triplet::new(k, i, p[i] * a));
                });
                entries.extend((0..m.len()).map(|i| Triplet::new(i, i, -t)));
                Operator::Sparse(
                    Sparse::try_new_from_triplets(m.len(), m.len(), &entries)
                        .expect("indices are in range"),
                )
            }
        }
    }
}
