//! The Jacobian ∂f/∂y of an [`OdeSystem`] together with its sparsity: what a stiff integrator
//! factors (I − hγJ) when the state is too large for a dense matrix.

use super::ode::OdeSystem;

/// The sparsity pattern of a square Jacobian in compressed sparse row form: the columns of row
/// `r` are `columns[row_starts[r]..row_starts[r + 1]]`, strictly increasing, the diagonal
/// always included (the Newton matrix I − hγJ needs it).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Pattern {
    /// Where each row starts in `columns`; `row_starts.len()` is the dimension plus one.
    pub row_starts: Vec<usize>,
    /// The column of every entry that can be nonzero, row by row.
    pub columns: Vec<usize>,
}

impl Pattern {
    /// out ← J v for the J whose entries in this pattern are `values`.
    pub fn multiply(&self, values: &[f64], v: &[f64], out: &mut [f64]) {
        for (r, o) in out.iter_mut().enumerate() {
            let range = self.row_starts[r]..self.row_starts[r + 1];
            *o = self.columns[range.clone()]
                .iter()
                .zip(&values[range])
                .map(|(&c, a)| a * v[c])
                .sum();
        }
    }
}

/// An ODE whose Jacobian's sparsity is known and whose Jacobian can be evaluated.
pub trait SparseJacobian: OdeSystem {
    /// Every entry of ∂f/∂y that can be nonzero at some (t, y).
    fn pattern(&self) -> Pattern;
    /// Writes ∂f/∂y at (t, y) into `values`, one value per entry of `pattern().columns`, in
    /// that order.
    fn jacobian(&mut self, t: f64, y: &[f64], values: &mut [f64]);
}

/// `pattern` by columns: where each column starts and, column after column, its entries as
/// (row, position in `pattern.columns`) in increasing row order (compressed sparse column
/// order).
#[must_use]
pub fn by_columns(pattern: &Pattern) -> (Vec<usize>, Vec<(usize, usize)>) {
    let n = pattern.row_starts.len() - 1;
    let mut starts = vec![0usize; n + 1];
    for &c in &pattern.columns {
        starts[c + 1] += 1;
    }
    for j in 0..n {
        starts[j + 1] += starts[j];
    }
    let mut next = starts.clone();
    let mut entries = vec![(0, 0); pattern.columns.len()];
    for row in 0..n {
        for k in pattern.row_starts[row]..pattern.row_starts[row + 1] {
            let c = pattern.columns[k];
            entries[next[c]] = (row, k);
            next[c] += 1;
        }
    }
    (starts, entries)
}

/// Checks that `pattern` is a valid pattern of dimension `n`: n + 1 nondecreasing row starts
/// from 0 to the number of entries, columns below n and strictly increasing in each row, the
/// diagonal present.
///
/// # Errors
/// A message naming the first row that breaks a rule.
pub fn check(pattern: &Pattern, n: usize) -> Result<(), String> {
    let starts = &pattern.row_starts;
    if starts.len() != n + 1 || starts[0] != 0 || starts[n] != pattern.columns.len() {
        return Err(format!(
            "the pattern's row starts do not describe {n} rows of {} entries",
            pattern.columns.len()
        ));
    }
    for r in 0..n {
        if starts[r] > starts[r + 1] {
            return Err(format!("row {r} of the pattern ends before it starts"));
        }
        let row = &pattern.columns[starts[r]..starts[r + 1]];
        if row.windows(2).any(|w| w[0] >= w[1]) || row.last().is_some_and(|&c| c >= n) {
            return Err(format!(
                "row {r} of the pattern: columns not strictly increasing below {n}"
            ));
        }
        if row.binary_search(&r).is_err() {
            return Err(format!("row {r} of the pattern lacks the diagonal"));
        }
    }
    Ok(())
}
