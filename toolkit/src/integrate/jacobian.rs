//! The Jacobian ∂f/∂y of an [`OdeSystem`] together with its sparsity: what a stiff integrator
//! factors (I − hγJ) when the state is too large for a dense matrix (issue 13).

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

/// An ODE whose Jacobian's sparsity is known and whose Jacobian can be evaluated.
pub trait SparseJacobian: OdeSystem {
    /// Every entry of ∂f/∂y that can be nonzero at some (t, y).
    fn pattern(&self) -> Pattern;
    /// Writes ∂f/∂y at (t, y) into `values`, one value per entry of `pattern().columns`, in
    /// that order.
    fn jacobian(&mut self, t: f64, y: &[f64], values: &mut [f64]);
}
