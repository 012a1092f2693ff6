//! The Lanczos process, the one implementation every eigenvalue estimate of the crate uses
//! (the spectra's extreme eigenvalues, the bundle method's eigen-oracle, the interior-point
//! method's step to the boundary and its certificate's subspace).
//!
//! [`Lanczos`] holds the orthonormal Krylov basis q_1..q_k of a symmetric operator A and the
//! tridiagonal T = QᵀAQ; the caller owns the loop: [`Lanczos::step`] applies A to the newest
//! basis vector and orthogonalises the result, returning β_k, the caller decides (from T and
//! β_k) whether to stop, else [`Lanczos::extend`] appends q_{k+1}. Two reorthogonalisations:
//! full (two Gram–Schmidt passes against the whole basis at every step, O(k n) per step) and
//! partial ([`Lanczos::partial`], Simon's semi-orthogonality, for long runs on large n).

use faer::Mat;

use crate::matrices::{axpy, dot, normalised};

/// An orthonormal Krylov basis of a symmetric operator A and the tridiagonal T = QᵀAQ
/// (diagonal `alpha`, off-diagonal `beta`), grown one step at a time.
pub(crate) struct Lanczos {
    /// The unit basis vectors q_1..q_k.
    pub basis: Vec<Vec<f64>>,
    /// T's diagonal, αⱼ = qⱼᵀ A qⱼ.
    pub alpha: Vec<f64>,
    /// T's off-diagonal, βⱼ = ‖A qⱼ − Σ (…) qᵢ‖ (one fewer than `alpha` between steps).
    pub beta: Vec<f64>,
    /// The last step's remainder A q_k − Σ (…) qᵢ, not yet normalised.
    remainder: Vec<f64>,
    /// `None` for full reorthogonalisation.
    partial: Option<Partial>,
}

impl Lanczos {
    /// A run with full reorthogonalisation from `start` (normalised here).
    pub(crate) fn full(start: Vec<f64>) -> Self {
        Lanczos {
            basis: vec![normalised(start)],
            alpha: Vec::new(),
            beta: Vec::new(),
            remainder: Vec::new(),
            partial: None,
        }
    }

    /// A run with partial reorthogonalisation from `start` (normalised here), for at most
    /// `steps` steps (the semi-orthogonality level δ = √(ε/steps) depends on it).
    pub(crate) fn partial(start: Vec<f64>, steps: usize) -> Self {
        let n = start.len();
        Lanczos {
            partial: Some(Partial::new(n, steps)),
            ..Lanczos::full(start)
        }
    }

    /// Runs at most `steps` steps with full reorthogonalisation from the Weyl start vector,
    /// stopping early when the Krylov space is invariant (β_k ≤ 1e-12 max |αⱼ|);
    /// `apply(v, w)` writes A v into w.
    pub(crate) fn run_full(
        n: usize,
        steps: usize,
        mut apply: impl FnMut(&[f64], &mut [f64]),
    ) -> Self {
        let mut lanczos = Lanczos::full(weyl(n));
        for k in 0..steps {
            let b = lanczos.step(&mut apply);
            let invariant = b <= 1e-12 * lanczos.alpha.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
            if invariant || k + 1 == steps {
                break;
            }
            lanczos.extend(b);
        }
        lanczos
    }

    /// The number of steps taken (the order of T).
    pub(crate) fn len(&self) -> usize {
        self.alpha.len()
    }

    /// One step: w = A q_k (`apply(v, w)` writes A v into w) orthogonalised against the
    /// basis, α_k appended to T; returns β_k = ‖w‖ (appended by [`Lanczos::extend`]).
    pub(crate) fn step(&mut self, apply: impl FnMut(&[f64], &mut [f64])) -> f64 {
        match self.partial.take() {
            None => self.step_full(apply),
            Some(mut partial) => {
                let b = self.step_partial(&mut partial, apply);
                self.partial = Some(partial);
                b
            }
        }
    }

    /// Appends q_{k+1} = w / β_k and β_k to T (`b` as [`Lanczos::step`] returned it).
    pub(crate) fn extend(&mut self, b: f64) {
        let mut w = std::mem::take(&mut self.remainder);
        w.iter_mut().for_each(|x| *x /= b);
        self.beta.push(b);
        self.basis.push(w);
        if let Some(partial) = &mut self.partial {
            partial.advance();
        }
    }

    /// The tridiagonal T = QᵀAQ as a dense k × k matrix.
    pub(crate) fn tridiagonal(&self) -> Mat<f64> {
        let k = self.alpha.len();
        Mat::from_fn(k, k, |i, j| match i.abs_diff(j) {
            0 => self.alpha[i],
            1 => self.beta[i.min(j)],
            _ => 0.0,
        })
    }

    /// The Ritz vector Σⱼ cⱼ qⱼ of T's eigenvector with components `c(j)`.
    pub(crate) fn ritz_vector(&self, c: impl Fn(usize) -> f64) -> Vec<f64> {
        let mut y = vec![0.0; self.basis[0].len()];
        for (j, q) in self.basis.iter().enumerate().take(self.len()) {
            axpy(c(j), q, &mut y);
        }
        y
    }

    /// Full reorthogonalisation: α_k = q_kᵀ A q_k, then two Gram–Schmidt passes of A q_k
    /// against the whole basis.
    fn step_full(&mut self, mut apply: impl FnMut(&[f64], &mut [f64])) -> f64 {
        let q = &self.basis[self.basis.len() - 1];
        let mut w = vec![0.0; q.len()];
        apply(q, &mut w);
        self.alpha.push(dot(q, &w));
        for _ in 0..2 {
            for v in &self.basis {
                axpy(-dot(&w, v), v, &mut w);
            }
        }
        let b = dot(&w, &w).sqrt();
        self.remainder = w;
        b
    }

    /// Partial reorthogonalisation (H. D. Simon, "The Lanczos algorithm with partial
    /// reorthogonalization", Math. Comp. 42 (1984), 115–142).
    ///
    /// The step subtracts β_{k−1}q_{k−1} from A q_k and projects out q_k twice (the
    /// three-term recurrence with local reorthogonalisation). Simon's recurrence then
    /// estimates ω_j ≈ q_{k+1}ᵀq_j for the older vectors, with a rounding term ε₁‖A‖ of the
    /// sign that increases |ω_j|, ε₁ = √n ε/2 and ‖A‖ estimated by max |α_k| + β_k + β_{k−1}
    /// (the choices of PROPACK and SLEPc). When some |ω_j| exceeds δ = √(ε/steps), q_{k+1}
    /// and then q_{k+2} are orthogonalised against the whole basis (modified Gram–Schmidt,
    /// a second pass if the first removed more than 1 − 1/√2 of the norm: the criterion of
    /// Daniel, Gragg, Kaufman and Stewart). The basis so stays semi-orthogonal
    /// (|q_iᵀq_j| ≤ δ ≤ √(ε/k)), and Simon proves that then the tridiagonal matrix is, up to
    /// O(ε‖A‖), the projection of A onto an orthonormal basis of the Krylov space: its Ritz
    /// values and residual bounds are as good as with full reorthogonalisation, which costs
    /// O(k n) at every step instead of only at the few steps where ω_j reaches δ. If β_k gets
    /// so small that the estimates mean nothing (δβ_k < ε₁‖A‖), every later step is
    /// orthogonalised against the whole basis.
    fn step_partial(&mut self, s: &mut Partial, mut apply: impl FnMut(&[f64], &mut [f64])) -> f64 {
        let k = self.alpha.len();
        let (alpha, beta, basis) = (&mut self.alpha, &self.beta, &self.basis);
        let mut w = vec![0.0; basis[k].len()];
        apply(&basis[k], &mut w);
        let b_prev = match k {
            0 => 0.0,
            _ => beta[k - 1],
        };
        if k > 0 {
            axpy(-b_prev, &basis[k - 1], &mut w);
        }
        let mut a = 0.0;
        for _ in 0..2 {
            let c = dot(&w, &basis[k]);
            axpy(-c, &basis[k], &mut w);
            a += c;
        }
        alpha.push(a);
        let mut b = dot(&w, &w).sqrt();
        s.a_norm = s.a_norm.max(a.abs() + b + b_prev);
        s.full |= s.delta * b < s.eps1 * s.a_norm;
        let rounding = s.eps1 * s.a_norm;
        let (omega, omega_prev) = (&s.omega, &s.omega_prev);
        let mut next = vec![0.0; k + 2];
        if b > 0.0 {
            for j in 0..k {
                let mut t =
                    beta[j] * omega[j + 1] + (alpha[j] - a) * omega[j] - b_prev * omega_prev[j];
                if j > 0 {
                    t += beta[j - 1] * omega[j - 1];
                }
                next[j] = (t + rounding.copysign(t)) / b;
            }
            next[k] = rounding / b;
        }
        next[k + 1] = 1.0;
        if s.full || s.again || next[..k].iter().any(|x| x.abs() > s.delta) {
            // The next vector too: q_{k+1}'s remaining components of size ε would
            // otherwise grow back at once through the recurrence.
            s.again = !s.again && !s.full;
            for _ in 0..2 {
                for v in basis {
                    axpy(-dot(&w, v), v, &mut w);
                }
                let before = b;
                b = dot(&w, &w).sqrt();
                if b >= before * std::f64::consts::FRAC_1_SQRT_2 {
                    break;
                }
            }
            next[..=k].fill(s.eps1);
        }
        s.next = next;
        self.remainder = w;
        b
    }
}

/// The state of Simon's partial reorthogonalisation.
struct Partial {
    /// ε₁ = √n ε/2, the rounding level of one step relative to ‖A‖.
    eps1: f64,
    /// δ = √(ε/steps), the semi-orthogonality level.
    delta: f64,
    /// ‖A‖ estimated by max |α_k| + β_k + β_{k−1}.
    a_norm: f64,
    /// ω estimates for the current vector q_k (ω[k] = 1) and for q_{k−1}.
    omega: Vec<f64>,
    omega_prev: Vec<f64>,
    /// The estimates for q_{k+1}, computed by the last step.
    next: Vec<f64>,
    /// Whether the next vector is orthogonalised against the whole basis too.
    again: bool,
    /// Whether every step is (the estimates stopped meaning anything).
    full: bool,
}

impl Partial {
    fn new(n: usize, steps: usize) -> Self {
        Partial {
            eps1: (n as f64).sqrt() * f64::EPSILON / 2.0,
            delta: (f64::EPSILON / steps as f64).sqrt(),
            a_norm: 0.0,
            omega: vec![1.0],
            omega_prev: Vec::new(),
            next: Vec::new(),
            again: false,
            full: false,
        }
    }

    /// Moves the estimates on by one basis vector.
    fn advance(&mut self) {
        let next = std::mem::take(&mut self.next);
        self.omega_prev = std::mem::replace(&mut self.omega, next);
    }
}

/// A start vector with no special structure (a Weyl sequence in [0.5, 1.5)), so that it is
/// not orthogonal to the extreme eigenvectors of a structured matrix.
pub(crate) fn weyl(n: usize) -> Vec<f64> {
    let golden = 0.618_033_988_749_894_9;
    (0..n)
        .map(|i| 1.0 + (((i + 1) as f64 * golden).fract() - 0.5))
        .collect()
}

/// A deterministic start vector with no special structure (a fixed linear congruential
/// sequence in [0.5, 1.5)), so it is not orthogonal to any eigenvector in practice.
pub(crate) fn congruential(n: usize) -> Vec<f64> {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    (0..n)
        .map(|_| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            0.5 + (state >> 11) as f64 / (1u64 << 53) as f64
        })
        .collect()
}
