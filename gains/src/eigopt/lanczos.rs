//! The Lanczos process the eigenvalue estimates share: full reorthogonalisation (two
//! Gram–Schmidt passes), O(n·k) per step after the operator, from a start vector with no
//! special structure; it stops early when the Krylov space is invariant.

use faer::Mat;

use crate::matrices::dot;

/// An orthonormal Krylov basis q_1..q_k of a symmetric operator A and the tridiagonal
/// T = QᵀAQ (diagonal `alpha`, off-diagonal `beta`: the first k − 1 entries are used).
pub(super) struct Krylov {
    /// The unit basis vectors q_1..q_k.
    pub basis: Vec<Vec<f64>>,
    /// T's diagonal, αⱼ = qⱼᵀ A qⱼ.
    pub alpha: Vec<f64>,
    /// T's off-diagonal, βⱼ = ‖A qⱼ − Σ (…) qᵢ‖.
    pub beta: Vec<f64>,
}

impl Krylov {
    /// Runs at most `steps` Lanczos steps in dimension n; `apply(v, w)` writes A v into w.
    pub(super) fn run(n: usize, steps: usize, mut apply: impl FnMut(&[f64], &mut [f64])) -> Self {
        let mut basis: Vec<Vec<f64>> = Vec::with_capacity(steps);
        let (mut alpha, mut beta) = (Vec::with_capacity(steps), Vec::with_capacity(steps));
        let mut v = weyl(n);
        let mut w = vec![0.0; n];
        for _ in 0..steps {
            apply(&v, &mut w);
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
        Krylov { basis, alpha, beta }
    }

    /// The tridiagonal T = QᵀAQ as a dense k × k matrix.
    pub(super) fn tridiagonal(&self) -> Mat<f64> {
        let k = self.alpha.len();
        Mat::from_fn(k, k, |i, j| match i.abs_diff(j) {
            0 => self.alpha[i],
            1 => self.beta[i.min(j)],
            _ => 0.0,
        })
    }
}

/// A unit vector with no special structure (a Weyl sequence), so that it is not orthogonal
/// to the extreme eigenvectors of a structured matrix.
fn weyl(n: usize) -> Vec<f64> {
    let golden = 0.618_033_988_749_894_9;
    let v: Vec<f64> = (0..n)
        .map(|i| 1.0 + (((i + 1) as f64 * golden).fract() - 0.5))
        .collect();
    let norm = dot(&v, &v).sqrt();
    v.into_iter().map(|x| x / norm).collect()
}
