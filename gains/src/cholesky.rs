//! Sparse Cholesky factors of a shifted symmetric matrix A − σI (for shift-and-invert),
//! built only when their fill-in is affordable.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, LltRef, SymbolicCholesky};
use faer::sparse::SparseColMatRef;
use faer::{Conj, MatMut, Par, Side};

use faer::sparse::SparseColMat;

/// A sparse matrix in compressed columns (the same type as the matrices module's `Sparse`;
/// named here so that this module needs nothing of the modules that use it).
type Sparse = SparseColMat<usize, f64>;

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
    /// A must store every diagonal entry. [`low_fill`] is asked first, so that a graph
    /// whose factor would fill in is refused before the ordering and the symbolic
    /// factorisation, whose cost grows with the fill, are attempted.
    pub fn new(a: Sparse) -> Option<Self> {
        if !low_fill(&a) {
            return None;
        }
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

/// Whether the symmetric pattern A (both triangles stored) has a Cholesky factor with at
/// most [`FILL_LIMIT`] times A's entries under some elimination order, decided cheaply
/// and conservatively: nodes of degree ≤ 2 are eliminated while there are any (a leaf
/// creates no fill, a node of degree 2 at most one entry, joining its two neighbours),
/// and the rest, the core, is counted as a dense block. Trees, paths, stars and rings
/// reduce to nothing in O(n); a random digraph has no node of degree ≤ 2 and is refused
/// at once, where AMD itself would spend seconds (at n = 100,000: ≈ 15 s) working out
/// its fill.
pub(crate) fn low_fill(a: &Sparse) -> bool {
    let n = a.nrows();
    let limit = FILL_LIMIT * a.compute_nnz();
    let (ptr, rows) = (a.symbolic().col_ptr(), a.symbolic().row_idx());
    let degree = |j: usize| rows[ptr[j]..ptr[j + 1]].iter().filter(|&&i| i != j).count();
    if n + n * (n + 1) / 2 > limit && (0..n).all(|j| degree(j) > 2) {
        return false;
    }
    let mut adjacent: Vec<std::collections::BTreeSet<usize>> = (0..n)
        .map(|j| {
            rows[ptr[j]..ptr[j + 1]]
                .iter()
                .copied()
                .filter(|&i| i != j)
                .collect()
        })
        .collect();
    let mut pending: Vec<usize> = (0..n).filter(|&j| adjacent[j].len() <= 2).collect();
    let (mut eliminated, mut fill) = (vec![false; n], n);
    while let Some(j) = pending.pop() {
        if eliminated[j] || adjacent[j].len() > 2 {
            continue;
        }
        eliminated[j] = true;
        let neighbours: Vec<usize> = std::mem::take(&mut adjacent[j]).into_iter().collect();
        fill += neighbours.len();
        for &k in &neighbours {
            adjacent[k].remove(&j);
        }
        if let [u, v] = neighbours[..] {
            adjacent[u].insert(v);
            adjacent[v].insert(u);
        }
        pending.extend(neighbours.into_iter().filter(|&k| adjacent[k].len() <= 2));
    }
    let core = eliminated.iter().filter(|&&e| !e).count();
    fill + core * (core + 1) / 2 <= limit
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
