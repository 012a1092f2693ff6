//! Incomplete Cholesky factors IC(0) of a shifted symmetric matrix A − σI: the
//! preconditioner of the conjugate-gradient solves of shift-and-invert when a complete
//! factor would fill in (random digraphs).
//!
//! IC(0) keeps L on the pattern of A's lower triangle and drops every other entry of the
//! elimination. For a nonsingular symmetric M-matrix (as Q − σI is for σ below λ_min(Q) of
//! a symmetric Z-matrix Q) it exists and is stable (J. A. Meijerink, H. A. van der Vorst,
//! "An iterative solution method for linear systems of which the coefficient matrix is a
//! symmetric M-matrix", Math. Comp. 31 (1977), 148–162); in rounding a pivot may still
//! vanish when A − σI is nearly singular, and the factor is then refused.

use faer::sparse::SparseColMat;

/// A sparse matrix in compressed columns (the same type as the matrices module's `Sparse`;
/// named here so that this module needs nothing of the modules that use it).
type Sparse = SparseColMat<usize, f64>;

/// The pattern of IC(0) of a symmetric A (both triangles and every diagonal entry stored,
/// no duplicate entries): the lower triangle by rows, worked out once so that each shift σ
/// costs only the numeric factorisation (Noda's iteration factorises a new shift at every
/// step; building the rows anew each time took more than half of the factorisation's time).
pub(crate) struct IncompletePattern<'a> {
    a: &'a Sparse,
    /// Row i of L: `ptr[i]..ptr[i + 1]`, its strictly lower entries in increasing column
    /// order, then its diagonal entry.
    ptr: Vec<usize>,
    cols: Vec<usize>,
    /// For each entry of L, the position of the same entry of A in `a.val()` (`None` for
    /// a diagonal entry A does not store).
    source: Vec<Option<usize>>,
}

/// L with L Lᵀ ≈ A − σI on the rows of an [`IncompletePattern`].
pub(crate) struct IncompleteCholesky<'p> {
    pattern: &'p IncompletePattern<'p>,
    vals: Vec<f64>,
}

impl<'a> IncompletePattern<'a> {
    /// The rows of L for A. Column i of the symmetric A is its row i: its entries above
    /// row i are row i's strictly lower part.
    pub fn new(a: &'a Sparse) -> Self {
        let n = a.ncols();
        let (a_ptr, a_rows) = (a.symbolic().col_ptr(), a.symbolic().row_idx());
        let (mut ptr, mut cols, mut source) = (vec![0], Vec::new(), Vec::new());
        let mut row: Vec<(usize, usize)> = Vec::new();
        for i in 0..n {
            row.clear();
            row.extend(
                (a_ptr[i]..a_ptr[i + 1])
                    .filter(|&k| a_rows[k] < i)
                    .map(|k| (a_rows[k], k)),
            );
            row.sort_unstable();
            cols.extend(row.iter().map(|&(k, _)| k));
            source.extend(row.iter().map(|&(_, e)| Some(e)));
            cols.push(i);
            source.push((a_ptr[i]..a_ptr[i + 1]).find(|&k| a_rows[k] == i));
            ptr.push(cols.len());
        }
        IncompletePattern {
            a,
            ptr,
            cols,
            source,
        }
    }

    /// IC(0) of A − σI, or `None` if a pivot is not positive and finite.
    pub fn factor(&self, sigma: f64) -> Option<IncompleteCholesky<'_>> {
        let a = self.a.val();
        let mut vals: Vec<f64> = self
            .source
            .iter()
            .map(|e| e.map_or(0.0, |e| a[e]))
            .collect();
        for i in 0..self.ptr.len() - 1 {
            let (start, diagonal) = (self.ptr[i], self.ptr[i + 1] - 1);
            let (done, row) = vals.split_at_mut(start);
            for e in start..diagonal {
                // L_ik = (a_ik − Σ_{m<k} L_im L_km) / L_kk over the shared pattern.
                let k = self.cols[e];
                let above = self.ptr[k]..self.ptr[k + 1] - 1;
                let shared = sparse_dot(
                    &self.cols[start..e],
                    &row[..e - start],
                    &self.cols[above.clone()],
                    &done[above],
                );
                row[e - start] = (row[e - start] - shared) / done[self.ptr[k + 1] - 1];
            }
            let pivot = row[diagonal - start]
                - sigma
                - row[..diagonal - start].iter().map(|l| l * l).sum::<f64>();
            if !(pivot.is_finite() && pivot > 0.0) {
                return None;
            }
            row[diagonal - start] = pivot.sqrt();
        }
        Some(IncompleteCholesky {
            pattern: self,
            vals,
        })
    }
}

impl IncompleteCholesky<'_> {
    /// x ← (L Lᵀ)⁻¹ x: forward substitution by rows of L, then backward by its columns.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let (ptr, cols, vals) = (&self.pattern.ptr, &self.pattern.cols, &self.vals);
        let n = x.len();
        for i in 0..n {
            let (lower, diagonal) = (ptr[i]..ptr[i + 1] - 1, ptr[i + 1] - 1);
            let sum: f64 = lower.map(|k| vals[k] * x[cols[k]]).sum();
            x[i] = (x[i] - sum) / vals[diagonal];
        }
        for i in (0..n).rev() {
            let (lower, diagonal) = (ptr[i]..ptr[i + 1] - 1, ptr[i + 1] - 1);
            x[i] /= vals[diagonal];
            for k in lower {
                x[cols[k]] -= vals[k] * x[i];
            }
        }
    }
}

/// Σ u_m v_m over the indices that both sorted index lists hold.
fn sparse_dot(u_idx: &[usize], u: &[f64], v_idx: &[usize], v: &[f64]) -> f64 {
    let (mut a, mut b, mut sum) = (0, 0, 0.0);
    while a < u_idx.len() && b < v_idx.len() {
        match u_idx[a].cmp(&v_idx[b]) {
            std::cmp::Ordering::Less => a += 1,
            std::cmp::Ordering::Greater => b += 1,
            std::cmp::Ordering::Equal => {
                sum += u[a] * v[b];
                a += 1;
                b += 1;
            }
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::Triplet;

    /// On a tridiagonal matrix IC(0) drops nothing: it is the exact Cholesky factor, so
    /// the solve inverts A − σI to rounding (1e-12 relative is ≈ 5,000 ulps of a matrix of
    /// condition ≈ 4).
    #[test]
    fn ic0_of_a_tridiagonal_matrix_is_its_cholesky_factor() {
        let n = 50;
        let mut entries = Vec::new();
        for i in 0..n {
            entries.push(Triplet::new(i, i, 4.0));
            if i + 1 < n {
                entries.push(Triplet::new(i, i + 1, -1.0));
                entries.push(Triplet::new(i + 1, i, -1.0));
            }
        }
        let a = Sparse::try_new_from_triplets(n, n, &entries).unwrap();
        let sigma = 0.5;
        let pattern = IncompletePattern::new(&a);
        let ic = pattern.factor(sigma).unwrap();
        let b: Vec<f64> = (0..n).map(|i| 1.0 + (i % 7) as f64).collect();
        let mut x = b.clone();
        ic.solve_in_place(&mut x);
        for i in 0..n {
            let mut ax = (4.0 - sigma) * x[i];
            if i > 0 {
                ax -= x[i - 1];
            }
            if i + 1 < n {
                ax -= x[i + 1];
            }
            assert!(
                (ax - b[i]).abs() <= 1e-12 * b[i],
                "row {i}: {ax} vs {}",
                b[i]
            );
        }
    }

    #[test]
    fn a_shift_above_the_spectrum_is_refused() {
        let entries = [Triplet::new(0, 0, 1.0), Triplet::new(1, 1, 1.0)];
        let a = Sparse::try_new_from_triplets(2, 2, &entries).unwrap();
        assert!(IncompletePattern::new(&a).factor(2.0).is_none());
    }
}
