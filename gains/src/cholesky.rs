//! Sparse Cholesky factors of a shifted symmetric matrix A − σI (for shift-and-invert),
//! built only when their fill-in is affordable.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, LltRef, SymbolicCholesky};
use faer::sparse::SparseColMatRef;
use faer::{Conj, MatMut, Par, Side};

use crate::matrices::Sparse;

/// A factor is built only if it has at most this many entries per stored entry of A: the
/// graphs with a tree-like symmetric pattern (stars, paths, trees, rings) need about one
/// (minimum-degree ordering, no fill), while random digraphs fill in to dense blocks
/// whose factor would not fit in memory at n = 100,000.
const FILL_LIMIT: usize = 8;

/// A symmetric sparse A (both triangles stored) with the symbolic analysis of its
/// Cholesky factor under the approximate-minimum-degree ordering.
pub(crate) struct ShiftedCholesky {
    a: Sparse,
    /// Position of each diagonal entry in `a.val()`.
    diagonal: Vec<usize>,
    symbolic: SymbolicCholesky<usize>,
}

/// The numeric factor L Lᵀ = A − σI of one shift.
pub(crate) struct Factor<'a> {
    symbolic: &'a SymbolicCholesky<usize>,
    values: Vec<f64>,
}

impl ShiftedCholesky {
    /// The symbolic analysis of A, or `None` if its factor would have more than
    /// [`FILL_LIMIT`] times the entries of A (or the analysis fails for lack of memory).
    /// A must store every diagonal entry.
    pub fn new(a: Sparse) -> Option<Self> {
        let symbolic = factorize_symbolic_cholesky(
            a.symbolic(),
            Side::Lower,
            Default::default(),
            Default::default(),
        )
        .ok()?;
        if symbolic.len_val() > FILL_LIMIT * a.compute_nnz() {
            return None;
        }
        let (ptr, rows) = (a.symbolic().col_ptr(), a.symbolic().row_idx());
        let diagonal = (0..a.ncols())
            .map(|j| (ptr[j]..ptr[j + 1]).find(|&k| rows[k] == j))
            .collect::<Option<Vec<_>>>()?;
        Some(ShiftedCholesky {
            a,
            diagonal,
            symbolic,
        })
    }

    /// L Lᵀ = A − σI, or `None` if A − σI is not numerically positive definite.
    pub fn factor(&self, sigma: f64) -> Option<Factor<'_>> {
        let mut shifted = self.a.val().to_vec();
        for &k in &self.diagonal {
            shifted[k] -= sigma;
        }
        let a = SparseColMatRef::new(self.a.symbolic(), &shifted);
        let mut values = vec![0.0; self.symbolic.len_val()];
        let scratch = self
            .symbolic
            .factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default());
        self.symbolic
            .factorize_numeric_llt(
                &mut values,
                a,
                Side::Lower,
                LltRegularization::default(),
                Par::Seq,
                MemStack::new(&mut MemBuffer::new(scratch)),
                Default::default(),
            )
            .ok()?;
        Some(Factor {
            symbolic: &self.symbolic,
            values,
        })
    }
}

impl Factor<'_> {
    /// x ← (A − σI)⁻¹ x.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let n = x.len();
        let scratch = self.symbolic.solve_in_place_scratch::<f64>(1, Par::Seq);
        LltRef::new(self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(x, n, 1),
            Par::Seq,
            MemStack::new(&mut MemBuffer::new(scratch)),
        );
    }
}
