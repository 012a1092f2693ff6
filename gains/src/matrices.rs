//! L, B, L+B, H and Q of Lemma 2 (eqs. (eq_lem2), (eq_lem2_1)), stored sparse.

use faer::prelude::*;
use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat, Triplet};
use faer::Mat;

use crate::error::ComputeError;
use crate::grouping::group_by_key;
use crate::topology::Graph;

/// Largest n for which H of a graph with cycles is computed by a sparse LU at once; above
/// it BiCGSTAB is tried first (an LU of a random expander-like digraph fills in
/// catastrophically) and the LU is its fallback.
pub const DIRECT_LIMIT: usize = 1000;

/// Normwise backward error at which BiCGSTAB stops (a few hundred ulps): h then has
/// relative error at most about cond(L+B) times this.
const ITERATIVE_TOL: f64 = 1e-13;

/// BiCGSTAB iterations before the sparse LU takes over (it needs 16 on the benchmark's
/// random digraph at n = 100,000; a long ring would need thousands).
const ITERATIVE_MAX_STEPS: usize = 300;

/// Independent partial sums in [`dot`]: enough to hide the latency of floating-point
/// addition and to let the compiler use SIMD (a single running sum cannot be reordered).
const LANES: usize = 8;

/// aᵀb, accumulated in [`LANES`] interleaved partial sums (a fixed order, so deterministic).
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let (a_chunks, b_chunks) = (a.chunks_exact(LANES), b.chunks_exact(LANES));
    let tail: f64 = a_chunks
        .remainder()
        .iter()
        .zip(b_chunks.remainder())
        .map(|(x, y)| x * y)
        .sum();
    let mut acc = [0.0; LANES];
    for (x, y) in a_chunks.zip(b_chunks) {
        for l in 0..LANES {
            acc[l] += x[l] * y[l];
        }
    }
    acc.iter().sum::<f64>() + tail
}

/// v/‖v‖.
pub(crate) fn normalised(v: Vec<f64>) -> Vec<f64> {
    let norm = dot(&v, &v).sqrt();
    v.into_iter().map(|x| x / norm).collect()
}

/// y += a x.
pub(crate) fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}

/// A sparse square matrix in faer's compressed-column form.
pub type Sparse = SparseColMat<usize, f64>;

/// y = Mᵀx for M in compressed columns: y_j is the dot product of column j with x, in
/// increasing row order (every write sequential, every read of x a gather).
fn gather(m: SparseColMatRef<'_, usize, f64>, x: &[f64], y: &mut [f64]) {
    let (ptr, rows, vals) = (m.symbolic().col_ptr(), m.symbolic().row_idx(), m.val());
    for (j, yj) in y.iter_mut().enumerate() {
        let range = ptr[j]..ptr[j + 1];
        *yj = rows[range.clone()]
            .iter()
            .zip(&vals[range])
            .fold(0.0, |acc, (&i, v)| acc + v * x[i]);
    }
}

/// The transpose of the n×n matrix with compressed columns (ptr, idx, val), by counting
/// sort in O(n + nnz). Column j of the result is row j of the input with its entries in
/// increasing column order, whether or not the input's columns were sorted.
fn transpose(n: usize, ptr: &[usize], idx: &[usize], val: &[f64]) -> Sparse {
    let col: Vec<usize> = (0..n)
        .flat_map(|j| std::iter::repeat_n(j, ptr[j + 1] - ptr[j]))
        .collect();
    let (t_ptr, t_idx, t_val) = compress(n, idx, &col, val);
    Sparse::new(
        SymbolicSparseColMat::new_checked(n, n, t_ptr, None, t_idx),
        t_val,
    )
}

/// The entries (`key`ₑ, `other`ₑ, `val`ₑ) of an n×n matrix compressed along `key`:
/// (ptr, idx, val) with group g = ptr[g]..ptr[g + 1] holding the entries of key g in input
/// order, by their `other` index.
fn compress(
    n: usize,
    key: &[usize],
    other: &[usize],
    val: &[f64],
) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
    let g = group_by_key(n, key);
    let idx = g.order.iter().map(|&e| other[e]).collect();
    let vals = g.order.iter().map(|&e| val[e]).collect();
    (g.start, idx, vals)
}

/// The graph matrices: L (Laplacian of the follower digraph) and B = diag(b_i).
#[derive(Debug, Clone)]
pub struct GraphMatrices {
    /// b_i.
    pinning: Vec<f64>,
    /// The entries of L+B: -a_ij off the diagonal, d_i + b_i on it.
    l_plus_b: Sparse,
    /// (L+B)ᵀ in compressed columns (i.e. L+B by rows), for (L+B) x by [`gather`].
    transpose: Sparse,
}

impl GraphMatrices {
    /// Builds L+B from a validated graph: (L+B)_ii = Σ_j a_ij + b_i, (L+B)_ij = -a_ij.
    /// The links are bucketed by row (the columns of (L+B)ᵀ, unsorted), and two
    /// counting-sort transposes give both compressed forms sorted, all in O(n + links).
    pub fn new(graph: &Graph) -> Self {
        let n = graph.len();
        let mut diag = graph.pinning.clone();
        for link in &graph.links {
            diag[link.to] += link.weight;
        }
        // The diagonal, then the links: by row, (L+B)ᵀ in compressed columns, unsorted.
        let rows: Vec<usize> = (0..n).chain(graph.links.iter().map(|l| l.to)).collect();
        let cols: Vec<usize> = (0..n).chain(graph.links.iter().map(|l| l.from)).collect();
        let vals: Vec<f64> = diag
            .iter()
            .copied()
            .chain(graph.links.iter().map(|l| -l.weight))
            .collect();
        let (ptr, idx, by_row) = compress(n, &rows, &cols, &vals);
        let l_plus_b = transpose(n, &ptr, &idx, &by_row);
        let (ptr, idx) = (l_plus_b.symbolic().col_ptr(), l_plus_b.symbolic().row_idx());
        GraphMatrices {
            pinning: graph.pinning.clone(),
            transpose: transpose(n, ptr, idx, l_plus_b.val()),
            l_plus_b,
        }
    }

    /// The power of two c with c·max_i (L+B)_ii in [1, 2) (clamped to f64's normal
    /// range), by which [`GraphMatrices::scaled`] makes the numerics independent of the
    /// weights' overall size: multiplying by a power of two is exact, so results on
    /// ordinary weights are bit-identical, and on extreme ones nothing under- or overflows.
    pub fn normalising_scale(&self) -> f64 {
        let top = self.diagonal().into_iter().fold(0.0, f64::max);
        let exponent = (top.log2().floor() as i32).clamp(-1022, 1022);
        2f64.powi(-exponent)
    }

    /// c·(L+B) and c·B.
    pub fn scaled(&self, c: f64) -> GraphMatrices {
        let scale = |m: &Sparse| {
            let mut m = m.clone();
            m.val_mut().iter_mut().for_each(|v| *v *= c);
            m
        };
        GraphMatrices {
            pinning: self.pinning.iter().map(|b| c * b).collect(),
            l_plus_b: scale(&self.l_plus_b),
            transpose: scale(&self.transpose),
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
        let mut y = vec![0.0; x.len()];
        self.apply_into(x, transpose, &mut y);
        y
    }

    /// [`GraphMatrices::apply`] into `y`, without allocating.
    pub fn apply_into(&self, x: &[f64], transpose: bool, y: &mut [f64]) {
        match transpose {
            false => gather(self.transpose.as_ref(), x, y),
            true => gather(self.l_plus_b.as_ref(), x, y),
        }
    }

    /// y = (L+B)ᵀ(L+B) x in one sweep over the rows of L+B: row i gives
    /// u_i = Σ_j m_ij x_j and adds m_ij u_i to y_j. Each y_j receives its terms in
    /// increasing i, so y equals `apply(&apply(x, false), true)` exactly, but L+B is read
    /// once instead of twice.
    pub fn gram_into(&self, x: &[f64], y: &mut [f64]) {
        self.sweep_rows(x, y, |_, u| (u, 0.0));
    }

    /// y = Q x for Q = P(L+B) + (L+B)ᵀP, P = diag(p) (eq. (eq_lem2_1)), without forming Q:
    /// one sweep over the rows of L+B, in which row i adds p_i Σ_j m_ij x_j to y_i and
    /// m_ij p_i x_i to each y_j.
    pub fn q_apply_into(&self, p: &[f64], x: &[f64], y: &mut [f64]) {
        self.sweep_rows(x, y, |i, u| (p[i] * x[i], p[i] * u));
    }

    /// y = 0, then one pass over the rows of L+B: for row i, with u_i = Σ_j m_ij x_j,
    /// `row_terms(i, u_i)` = (a_i, d_i) adds a_i m_ij to each y_j and then d_i to y_i.
    fn sweep_rows(&self, x: &[f64], y: &mut [f64], row_terms: impl Fn(usize, f64) -> (f64, f64)) {
        let m = self.transpose.as_ref();
        let (ptr, cols, vals) = (m.symbolic().col_ptr(), m.symbolic().row_idx(), m.val());
        y.fill(0.0);
        for i in 0..x.len() {
            let range = ptr[i]..ptr[i + 1];
            let row = cols[range.clone()].iter().zip(&vals[range]);
            let u = row.clone().fold(0.0, |acc, (&j, v)| acc + v * x[j]);
            let (a, d) = row_terms(i, u);
            for (&j, v) in row {
                y[j] += v * a;
            }
            y[i] += d;
        }
    }

    /// H = (L+B)⁻¹ 1 (eq. (eq_lem2)). If the follower digraph has no cycle (stars, paths,
    /// trees), L+B is triangular in a topological order and substitution gives h with
    /// only sums of positive terms (h_i = (1 + Σ_j a_ij h_j)/(L+B)_ii), so to a few ulps
    /// whatever its conditioning. Otherwise by a sparse LU for n ≤ [`DIRECT_LIMIT`], and
    /// above it by BiCGSTAB with the sparse LU as the fallback. All h_i > 0 certifies
    /// that the Z-matrix L+B is a nonsingular M-matrix (a Z-matrix A with A x > 0 for
    /// some x > 0 is one).
    ///
    /// # Errors
    /// [`ComputeError::Singular`], [`ComputeError::NoConvergence`] or
    /// [`ComputeError::NotMMatrix`].
    pub fn h(&self) -> Result<Vec<f64>, ComputeError> {
        self.solve_ones(false)
    }

    /// Y = (L+B)⁻ᵀ 1, for the P = diag(y_i/h_i) that always makes Q ≻ 0 (see the crate
    /// docs). Same methods and errors as [`GraphMatrices::h`].
    ///
    /// # Errors
    /// As [`GraphMatrices::h`].
    pub fn left_h(&self) -> Result<Vec<f64>, ComputeError> {
        self.solve_ones(true)
    }

    /// Solves (L+B) x = 1 or (L+B)ᵀ x = 1 and checks x > 0.
    fn solve_ones(&self, transpose: bool) -> Result<Vec<f64>, ComputeError> {
        let h = match self.topological_order() {
            Some(order) if transpose => self.substitute(self.l_plus_b.as_ref(), order.rev()),
            Some(order) => self.substitute(self.transpose.as_ref(), order),
            None if self.len() <= DIRECT_LIMIT || self.sparse_fill() => {
                self.solve_direct(transpose)?
            }
            None => match self.solve_iterative(transpose) {
                Ok(h) => h,
                Err(iterative) => {
                    self.solve_direct(transpose)
                        .map_err(|lu| ComputeError::NoConvergence {
                            what: "(L+B)^-1 1 or (L+B)^-T 1",
                            detail: format!("{iterative}, and then {lu}"),
                        })?
                }
            },
        };
        match h.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
            Some(index) => Err(ComputeError::NotMMatrix {
                index: index + 1,
                value: h[index],
            }),
            None => Ok(h),
        }
    }

    /// The followers in an order in which every sender comes before its receivers
    /// (Kahn's algorithm on the links), or `None` if the links have a cycle.
    fn topological_order(&self) -> Option<std::vec::IntoIter<usize>> {
        let n = self.len();
        let by_row = self.transpose.as_ref();
        let (row_ptr, cols) = (by_row.symbolic().col_ptr(), by_row.symbolic().row_idx());
        let mut senders: Vec<usize> = (0..n)
            .map(|i| {
                cols[row_ptr[i]..row_ptr[i + 1]]
                    .iter()
                    .filter(|&&j| j != i)
                    .count()
            })
            .collect();
        let by_col = self.l_plus_b.symbolic();
        let (col_ptr, rows) = (by_col.col_ptr(), by_col.row_idx());
        let mut order: Vec<usize> = (0..n).filter(|&i| senders[i] == 0).collect();
        let mut next = 0;
        while next < order.len() {
            let j = order[next];
            next += 1;
            for &i in &rows[col_ptr[j]..col_ptr[j + 1]] {
                if i != j {
                    senders[i] -= 1;
                    if senders[i] == 0 {
                        order.push(i);
                    }
                }
            }
        }
        (order.len() == n).then(|| order.into_iter())
    }

    /// x with Σ_k m_ik x_k = 1 for each line i of `lines` (compressed: line i holds the
    /// entries m_ik), visiting lines in `order`, in which every line's off-diagonal
    /// entries refer to lines already visited.
    fn substitute(
        &self,
        lines: SparseColMatRef<'_, usize, f64>,
        order: impl Iterator<Item = usize>,
    ) -> Vec<f64> {
        let (ptr, idx, vals) = (
            lines.symbolic().col_ptr(),
            lines.symbolic().row_idx(),
            lines.val(),
        );
        let mut x = vec![0.0; self.len()];
        for i in order {
            let (mut diagonal, mut rhs) = (0.0, 1.0);
            for k in ptr[i]..ptr[i + 1] {
                match idx[k] == i {
                    true => diagonal += vals[k],
                    false => rhs -= vals[k] * x[idx[k]],
                }
            }
            x[i] = rhs / diagonal;
        }
        x
    }

    /// Whether the symmetrised pattern of L+B (that of Q) can be eliminated with little
    /// fill ([`crate::cholesky::low_fill`]: rings, trees with a few extra links), so that
    /// a sparse LU is cheap and exact where BiCGSTAB would need thousands of steps.
    fn sparse_fill(&self) -> bool {
        crate::cholesky::low_fill(&self.q(&vec![1.0; self.len()]))
    }

    fn solve_direct(&self, transpose: bool) -> Result<Vec<f64>, ComputeError> {
        let lu = self.l_plus_b.sp_lu().map_err(|e| ComputeError::Singular {
            detail: format!("{e:?}"),
        })?;
        let mut rhs = Mat::<f64>::ones(self.len(), 1);
        match transpose {
            false => lu.solve_in_place(rhs.as_mut()),
            true => lu.solve_transpose_in_place(rhs.as_mut()),
        }
        Ok((0..self.len()).map(|i| rhs[(i, 0)]).collect())
    }

    /// BiCGSTAB for (L+B) h = 1 (or its transpose), right-preconditioned by the diagonal plus a coarse
    /// correction on the constant vector (the near-null vector of L+B when few followers
    /// see the leader: 1ᵀ(L+B)1 = 1ᵀ(L+B)ᵀ1 = Σ b_i), until the normwise backward error
    /// ‖1 − (L+B)h‖ / (‖L+B‖_∞‖h‖ + ‖1‖) of the recomputed true residual is at most
    /// [`ITERATIVE_TOL`].
    fn solve_iterative(&self, transpose: bool) -> Result<Vec<f64>, ComputeError> {
        let n = self.len();
        let diag = self.diagonal();
        let coarse = 1.0 / self.pinning.iter().sum::<f64>();
        let precond = |v: &[f64], out: &mut [f64]| {
            let c = coarse * v.iter().sum::<f64>();
            for ((o, x), d) in out.iter_mut().zip(v).zip(&diag) {
                *o = x / d + c;
            }
        };
        let b_norm = (n as f64).sqrt();
        let a_norm = self.norm_bound();
        let mut x = vec![0.0; n];
        let mut r = vec![1.0; n];
        let r_hat = r.clone();
        let (mut rho, mut alpha, mut omega) = (1.0, 1.0, 1.0);
        let [mut v, mut p, mut y, mut s, mut z, mut t] = std::array::from_fn(|_| vec![0.0; n]);
        for _ in 0..ITERATIVE_MAX_STEPS {
            let rho_new = dot(&r_hat, &r);
            let beta = (rho_new / rho) * (alpha / omega);
            for i in 0..n {
                p[i] = r[i] + beta * (p[i] - omega * v[i]);
            }
            precond(&p, &mut y);
            self.apply_into(&y, transpose, &mut v);
            alpha = rho_new / dot(&r_hat, &v);
            for i in 0..n {
                s[i] = r[i] - alpha * v[i];
            }
            precond(&s, &mut z);
            self.apply_into(&z, transpose, &mut t);
            omega = dot(&t, &s) / dot(&t, &t);
            for i in 0..n {
                x[i] += alpha * y[i] + omega * z[i];
                r[i] = s[i] - omega * t[i];
            }
            rho = rho_new;
            let scale = a_norm * dot(&x, &x).sqrt() + b_norm;
            if dot(&r, &r).sqrt() <= ITERATIVE_TOL * scale {
                // The recurrence's r drifts from 1 − (L+B)x; decide on the true residual.
                self.apply_into(&x, transpose, &mut t);
                for (ri, ax) in r.iter_mut().zip(&t) {
                    *ri = 1.0 - ax;
                }
                if dot(&r, &r).sqrt() <= ITERATIVE_TOL * scale {
                    return Ok(x);
                }
            }
            if !(omega.is_finite() && alpha.is_finite()) || omega == 0.0 {
                break;
            }
        }
        Err(ComputeError::NoConvergence {
            what: "BiCGSTAB for (L+B)^-1 1 or (L+B)^-T 1",
            detail: format!(
                "backward error above {ITERATIVE_TOL:e} after at most {ITERATIVE_MAX_STEPS} steps"
            ),
        })
    }

    /// max(‖L+B‖₁, ‖L+B‖_∞), a bound on the norm of L+B and of its transpose.
    fn norm_bound(&self) -> f64 {
        let (one, inf) = self.norms();
        one.max(inf)
    }

    /// ‖L+B‖₁‖L+B‖_∞, an upper bound on σ̄(L+B)².
    pub(crate) fn norm_product_bound(&self) -> f64 {
        let (one, inf) = self.norms();
        one * inf
    }

    /// (‖L+B‖₁, ‖L+B‖_∞): the largest absolute column and row sums.
    fn norms(&self) -> (f64, f64) {
        let m = self.l_plus_b.as_ref();
        let (ptr, rows, vals) = (m.symbolic().col_ptr(), m.symbolic().row_idx(), m.val());
        let mut row_sums = vec![0.0; self.len()];
        let mut max_col: f64 = 0.0;
        for j in 0..self.len() {
            let mut col = 0.0;
            for k in ptr[j]..ptr[j + 1] {
                row_sums[rows[k]] += vals[k].abs();
                col += vals[k].abs();
            }
            max_col = max_col.max(col);
        }
        (max_col, row_sums.into_iter().fold(0.0, f64::max))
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

    /// Q = P(L+B) + (L+B)ᵀP for P = diag(p) (eq. (eq_lem2_1)), by merging, column by
    /// column, column j of P(L+B) (entries p_i m_ij) with row j of L+B times p_j (entries
    /// m_jk p_j of (L+B)ᵀP), both sorted by row, in O(n + links) without a sort. Each
    /// off-diagonal entry is the sum of the same two products p_i m_ij and p_j m_ji in
    /// either triangle (floating-point addition is commutative), so Q is exactly symmetric.
    pub fn q(&self, p: &[f64]) -> Sparse {
        let n = self.len();
        let (by_col, by_row) = (self.l_plus_b.as_ref(), self.transpose.as_ref());
        let col = |j: usize| {
            let range = by_col.symbolic().col_ptr()[j]..by_col.symbolic().col_ptr()[j + 1];
            let rows = &by_col.symbolic().row_idx()[range.clone()];
            rows.iter()
                .zip(&by_col.val()[range])
                .map(|(&i, v)| (i, p[i] * v))
        };
        let row = |j: usize| {
            let range = by_row.symbolic().col_ptr()[j]..by_row.symbolic().col_ptr()[j + 1];
            let cols = &by_row.symbolic().row_idx()[range.clone()];
            cols.iter()
                .zip(&by_row.val()[range])
                .map(move |(&k, v)| (k, v * p[j]))
        };
        let capacity = 2 * by_col.val().len();
        let (mut ptr, mut idx, mut val) = (
            vec![0],
            Vec::with_capacity(capacity),
            Vec::with_capacity(capacity),
        );
        for j in 0..n {
            let (mut a, mut b) = (col(j).peekable(), row(j).peekable());
            loop {
                let next = match (a.peek(), b.peek()) {
                    (Some(&(i, x)), Some(&(k, y))) if i == k => {
                        a.next();
                        b.next();
                        (i, x + y)
                    }
                    (Some(&(i, _)), Some(&(k, _))) if k < i => b.next().expect("peeked"),
                    (Some(_), _) => a.next().expect("peeked"),
                    (None, Some(_)) => b.next().expect("peeked"),
                    (None, None) => break,
                };
                idx.push(next.0);
                val.push(next.1);
            }
            ptr.push(idx.len());
        }
        Sparse::new(SymbolicSparseColMat::new_checked(n, n, ptr, None, idx), val)
    }

    /// −|L+B|ᵀ|L+B| (|·| entrywise), both triangles stored: a symmetric Z-matrix whose
    /// −λ_min is σ̄(|L+B|)² ≥ σ̄(L+B)². Row i of L+B adds |m_ij m_ik| to entry (j, k).
    /// `None` if that would be more than 4n entries (a row of r entries adds r²; every
    /// row of a star, path, tree or ring has r ≤ 2), which a random digraph's five
    /// in-links per follower exceed at once: such a matrix is not wanted (its Cholesky
    /// factor fills in) and would cost a few hundred MB of triplets at n = 200,000.
    pub fn negated_abs_gram(&self) -> Option<Sparse> {
        let m = self.transpose.as_ref();
        let (ptr, cols, vals) = (m.symbolic().col_ptr(), m.symbolic().row_idx(), m.val());
        let count: usize = (0..self.len()).map(|i| (ptr[i + 1] - ptr[i]).pow(2)).sum();
        if count > 4 * self.len() {
            return None;
        }
        let mut entries = Vec::with_capacity(count);
        for i in 0..self.len() {
            for a in ptr[i]..ptr[i + 1] {
                for b in ptr[i]..ptr[i + 1] {
                    let w = -(vals[a] * vals[b]).abs();
                    entries.push(Triplet::new(cols[a], cols[b], w));
                }
            }
        }
        Some(
            Sparse::try_new_from_triplets(self.len(), self.len(), &entries)
                .expect("indices are in range"),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cholesky::low_fill;
    use crate::generate::{complete_digraph, spanning_tree_digraph, Family};

    /// The pattern of Q for unit P (that of sym(L+B)), which `low_fill` is asked about.
    fn pattern(t: crate::topology::Topology) -> Sparse {
        let m = GraphMatrices::new(&t.validate().unwrap());
        m.q(&vec![1.0; m.len()])
    }

    /// Stars, paths, trees and rings eliminate with no fill beyond one entry per node;
    /// a random digraph with five in-edges per follower has no node of degree ≤ 2.
    #[test]
    fn low_fill_accepts_tree_like_graphs_and_refuses_random_ones() {
        for family in [Family::Star, Family::Path, Family::BinaryTree, Family::Ring] {
            assert!(low_fill(&pattern(family.topology(3_000, 0))), "{family:?}");
        }
        assert!(!low_fill(&pattern(spanning_tree_digraph(3_000, 5, 1))));
        // A small dense core is affordable: the complete digraph on 30 followers has
        // 900 stored entries and a dense factor of 465 ≤ 8·900.
        assert!(low_fill(&pattern(complete_digraph(30))));
    }
}
