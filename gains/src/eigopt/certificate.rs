//! The certificate's upper bound: for a trace-one W ⪰ 0 with g_i = ⟨A_i, W⟩,
//! f* ≤ max over the box ε ≤ p_i ≤ 1 of ⟨g, p⟩; and the subspace the interior-point method
//! takes W from at every iterate: the eigenvectors of the smallest eigenvalues of Q(p), by
//! shift-invert Lanczos with the Cholesky factor of S = Q(p) − tI ≻ 0 it already has.

use faer::linalg::solvers::{Llt, Solve};
use faer::{MatMut, Side};

use crate::lanczos::Lanczos;

/// The primal value and the upper bound certified at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Certificate {
    /// λ_min(Q(p)) estimated by the smallest Rayleigh quotient of the subspace (at least
    /// λ_min(Q(p)); the interior-point driver recomputes the final one densely).
    pub value: f64,
    /// An upper bound on f* from a trace-one W ⪰ 0 on the subspace.
    pub bound: f64,
}

/// max over the box of ⟨g, p⟩: Σ_i max(g_i, ε g_i).
pub(super) fn box_max(g: &[f64], epsilon: f64) -> f64 {
    g.iter().map(|&x| x.max(epsilon * x)).sum()
}

/// Lanczos steps on S⁻¹ at most: S⁻¹'s top eigenvalues 1/(λ_k − t) are the better separated
/// the closer t is to λ_min, so a few dozen steps resolve the cluster the dual needs.
const LANCZOS_STEPS: usize = 60;

/// Up to `count` unit eigenvectors of the smallest eigenvalues of S = LLᵀ (the Ritz vectors
/// of S⁻¹ = L⁻ᵀL⁻¹ for its largest Ritz values), most significant first. Lanczos with full
/// reorthogonalisation (two Gram–Schmidt passes), O(n²) per step; it stops early when the
/// Krylov space is invariant (a complete digraph's Q has three distinct eigenvalues).
pub(super) fn smallest_vectors(s: &Llt<f64>, count: usize) -> Vec<Vec<f64>> {
    let n = s.L().nrows();
    let mut lanczos = Lanczos::run_full(n, LANCZOS_STEPS.min(n), |v, w| {
        w.copy_from_slice(v);
        s.solve_in_place(MatMut::from_column_major_slice_mut(w, n, 1));
    });
    let Ok(evd) = lanczos.tridiagonal().self_adjoint_eigen(Side::Lower) else {
        return vec![lanczos.basis.swap_remove(0)];
    };
    let u = evd.U();
    // Ascending Ritz values of S⁻¹: the largest (smallest eigenvalues of S) are last.
    (0..lanczos.len())
        .rev()
        .take(count)
        .map(|j| lanczos.ritz_vector(|a| u[(a, j)]))
        .collect()
}
