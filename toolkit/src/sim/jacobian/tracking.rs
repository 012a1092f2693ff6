//! The heterogeneous design's part of the loop's Jacobian (`docs/heterogeneous_design.md`):
//! the leader observer's rows (hd-02), exact, and the mismatch feed-forward's dependence on
//! the follower's own estimate η_i (hd-03, hd-04), by central differences.
//!
//! The feed-forward ff_i = (ẇ_ff, ẅ_ff)(η_i) is an input of the emitted `follower_tracking_*`
//! functions (their `ff` columns), so ∂f_i/∂η_i = ∂f_i/∂ff · ∂ff_i/∂η_i and, through ẑ'_j of
//! the message, ∂f_i/∂η_j = ∂f_i/∂m_j · ∂m_j/∂ff_j · ∂ff_j/∂η_j. ∂ff/∂η is 4 × dim η of a
//! smooth function of (q̂₀₂, q̂̇₀, q̂̈₀) = (Cη, CSη, CS²η): two evaluations of the generated
//! z and ż of both models per state of η, ≈ 10 % of one Jacobian evaluation (measured on the
//! 1,000-ring, `benches/jacobian.rs`; `docs/heterogeneous_design.md` §2), with an error of
//! ~1e-10 relative, far below what the Newton iteration of a stiff method notices. An
//! emitted derivative would save at most those 10 % of the Jacobian evaluations, which are
//! a few tenths of a per cent of a run's work (one per ≈ 400 evaluations of f).
//!
//! The leader observer η̇_i = S η_i + μ [Σ_j a_ij (η_j − η_i) + b_i (η₀ − η_i)] (hd-02) is
//! linear: ∂η̇_i/∂η_i = S − μ d_i I with d_i = Σ_j a_ij + b_i, ∂η̇_i/∂η_j = μ a_ij I, and η₀
//! depends on t only.

use elsync_follower::{feedforward, ExoState, Heterogeneous, MAX_STATES};

/// One entry (row, column, value) of the Jacobian, as the loop's triplets.
type Entry = (usize, usize, f64);

/// Entries of the feed-forward (ẇ_ff, ẅ_ff).
pub const FEEDFORWARD: usize = 4;

/// ∂ff/∂η: row f, column k of η.
pub type FeedforwardJacobian = [[f64; MAX_STATES]; FEEDFORWARD];

/// (ẇ_ff, ẅ_ff) of (hd-03), (hd-04) at η, for a follower whose model has parameters `own`.
#[must_use]
pub fn feedforward(h: &Heterogeneous, own: &[f64; 5], eta: &ExoState) -> [f64; FEEDFORWARD] {
    let (wd, wdd) = feedforward::mismatch(own, &h.leader, &h.exosystem.motion(eta));
    [wd[0], wd[1], wdd[0], wdd[1]]
}

/// ∂ff/∂η at η by central differences with steps ε^{1/3} max(1, |η_k|) (truncation and
/// rounding both ~1e-11 of the entries' scale).
#[must_use]
pub fn feedforward_jacobian(
    h: &Heterogeneous,
    own: &[f64; 5],
    eta: &ExoState,
) -> FeedforwardJacobian {
    let mut out = [[0.0; MAX_STATES]; FEEDFORWARD];
    let mut at = *eta;
    for k in 0..h.exosystem.dim() {
        let step = f64::EPSILON.cbrt() * eta[k].abs().max(1.0);
        at[k] = eta[k] + step;
        let plus = feedforward(h, own, &at);
        at[k] = eta[k] - step;
        let minus = feedforward(h, own, &at);
        at[k] = eta[k];
        for (row, (p, m)) in out.iter_mut().zip(plus.iter().zip(&minus)) {
            row[k] = (p - m) / (2.0 * step);
        }
    }
    out
}

/// The leader observer's Jacobian rows (hd-02): μ and S's nonzeros.
#[derive(Debug, Clone, PartialEq)]
pub struct LeaderObserver {
    mu: f64,
    dim: usize,
    /// (row, column, value) of S, from S e_k (exact: S is a linear map of 0, ±1 and ±ω).
    s: Vec<Entry>,
}

impl LeaderObserver {
    /// The observer of the design `h`.
    #[must_use]
    pub fn new(h: &Heterogeneous) -> Self {
        let dim = h.exosystem.dim();
        let mut s = Vec::new();
        for k in 0..dim {
            let mut unit = [0.0; MAX_STATES];
            unit[k] = 1.0;
            let column = h.exosystem.rate(&unit);
            s.extend(
                (0..dim)
                    .filter(|&r| column[r] != 0.0)
                    .map(|r| (r, k, column[r])),
            );
        }
        Self { mu: h.mu, dim, s }
    }

    /// The number of states of η.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Follower i's rows of η̇_i as triplets: its η_i starts at ODE index `own`, each
    /// in-neighbour's η_j at `neighbours` (with a_ij), and d_i = `weight`.
    pub fn rows(
        &self,
        own: usize,
        neighbours: impl Iterator<Item = (usize, f64)>,
        weight: f64,
        out: &mut Vec<Entry>,
    ) {
        out.extend(self.s.iter().map(|&(r, c, v)| (own + r, own + c, v)));
        out.extend((0..self.dim).map(|k| (own + k, own + k, -self.mu * weight)));
        for (eta_j, a) in neighbours {
            out.extend((0..self.dim).map(|k| (own + k, eta_j + k, self.mu * a)));
        }
    }
}
