//! The certificate's upper bound: for a trace-one W ⪰ 0 with g_i = ⟨A_i, W⟩,
//! f* ≤ max over the box ε ≤ p_i ≤ 1 of ⟨g, p⟩; and the subspace the interior-point method
//! takes W from at every iterate: the eigenvectors of the smallest eigenvalues of Q(p), by
//! shift-invert Lanczos with the Cholesky factor of S = Q(p) − tI ≻ 0 it already has.

use faer::linalg::solvers::{Llt, Solve};
use faer::{Mat, MatMut, Side};

use crate::matrices::dot;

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
    let steps = LANCZOS_STEPS.min(n);
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(steps);
    let (mut alpha, mut beta) = (Vec::with_capacity(steps), Vec::with_capacity(steps));
    let mut v = weyl(n);
    for _ in 0..steps {
        let mut w = v.clone();
        s.solve_in_place(MatMut::from_column_major_slice_mut(&mut w, n, 1));
        alpha.push(dot(&v, &w));
        basis.push(v);
        for _ in 0..2 {
            for q in &basis {
                let c = dot(&w, q);
                w.iter_mut().zip(q).for_each(|(wi, qi)| *wi -= c * qi);
            }
        }
        let b = dot(&w, &w).sqrt();
        if b <= 1e-12 * alpha.iter().fold(0.0_f64, |m, a| m.max(a.abs())) {
            break;
        }
        beta.push(b);
        v = w.iter().map(|x| x / b).collect();
    }
    let k = alpha.len();
    let t = Mat::from_fn(k, k, |i, j| match i.abs_diff(j) {
        0 => alpha[i],
        1 => beta[i.min(j)],
        _ => 0.0,
    });
    let Ok(evd) = t.self_adjoint_eigen(Side::Lower) else {
        return vec![basis.swap_remove(0)];
    };
    let u = evd.U();
    // Ascending Ritz values of S⁻¹: the largest (smallest eigenvalues of S) are last.
    (0..k)
        .rev()
        .take(count)
        .map(|j| {
            let mut x = vec![0.0; n];
            for (a, q) in basis.iter().enumerate() {
                let c = u[(a, j)];
                x.iter_mut().zip(q).for_each(|(xi, qi)| *xi += c * qi);
            }
            x
        })
        .collect()
}

/// A unit vector with no special structure (a Weyl sequence), so that it is not orthogonal
/// to the eigenvectors of a structured matrix.
fn weyl(n: usize) -> Vec<f64> {
    let golden = 0.618_033_988_749_894_9;
    let v: Vec<f64> = (0..n)
        .map(|i| 1.0 + (((i + 1) as f64 * golden).fract() - 0.5))
        .collect();
    let norm = dot(&v, &v).sqrt();
    v.into_iter().map(|x| x / norm).collect()
}
