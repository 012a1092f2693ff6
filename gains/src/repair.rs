//! The outer-loop gain γ of the repaired design (`docs/repaired_design.md`).
//!
//! The repair adds to each follower a correction ẇ_i = −γ [M₁₁(q_i2) e_ir1, ζ_ir] (rp-02);
//! on the inner loop's sliding set its position offsets obey ė = −γ (L+B) e (rp-07, rp-08,
//! proven identities of `verify`), so the predicted decay rate is γ · min Re λ(L+B).
//! This module computes that spectral quantity and the proposed γ (rp-09):
//!
//! - n ≤ [`DENSE_LIMIT`]: every eigenvalue of the nonsymmetric L+B (dense faer), hence
//!   min Re λ and max |λ| exactly (to rounding);
//! - larger n: proven bounds instead. For the nonsingular M-matrix A = L+B with A h = 1,
//!   h > 0, the similar matrix D⁻¹AD, D = diag(h), has row sums 1/h_i and non-positive
//!   off-diagonal entries, so Gershgorin's discs (centre a_ii, radius a_ii − 1/h_i) give
//!   Re λ ≥ 1/max h_i; and |λ| ≤ max_i Σ_j |a_ij| = max_i 2d_i + b_i (Gershgorin on A).
//!   Both make γ smaller than the dense value would (safe direction), never larger.
//!
//! The rule's constants ([`RATE_FRACTION`], [`FAST_MODE_LIMIT`]) are **observed**, not
//! proven: they come from the prototype runs reported in `docs/repaired_design.md`.

use faer::Mat;

use crate::error::ComputeError;
use crate::matrices::GraphMatrices;
use crate::spectra::DENSE_LIMIT;

/// γ · min Re λ(L+B) is proposed as this fraction of κ (the inner loop's rate on its sliding
/// set, (rp-06)). Observed on the paper's example (prototype, 30 s, tanh ε = 0.01): γ = 2.85
/// (fraction 0.4) leaves tail errors up to 1.3e-2, γ = 6 (fraction 0.84) at most 8.8e-3; 0.8
/// gives γ = 5.69 there.
pub const RATE_FRACTION: f64 = 0.8;

/// γ · max |λ(L+B)| (the fastest outer mode) is kept at most this multiple of κ. Observed:
/// γ = 6 on the paper's graph (γ max |λ| = 14.3 = 11.1κ) still converges.
pub const FAST_MODE_LIMIT: f64 = 12.0;

/// μ of the heterogeneous design's leader observer (hd-08) is this multiple of γ: for every
/// eigenvalue λ of L+B its error mode −μλ (hd-02) is then this many times faster than the
/// outer loop's mode −γλ (rp-07), so the feed-forward it feeds settles first. A rule, not a
/// bound: the cascade needs the observer to converge, which it does for every μ > 0.
pub const OBSERVER_SPEEDUP: f64 = 2.0;

/// β of the integral term (rp-10) is this fraction of γ · min Re λ(L+B): per eigenvalue the
/// reduced outer loop μ² + γλμ + γβλ = 0 is then critically damped for the slowest real λ.
pub const INTEGRAL_FRACTION: f64 = 0.25;

/// μ = [`OBSERVER_SPEEDUP`] γ (hd-08).
#[must_use]
pub fn leader_observer_gain(gamma: f64) -> f64 {
    OBSERVER_SPEEDUP * gamma
}

/// β = [`INTEGRAL_FRACTION`] γ min Re λ(L+B) (rp-10), with the spectrum of [`outer_spectrum`]
/// (its lower bound on min Re λ above the dense limit, so β is then smaller: the safe side).
#[must_use]
pub fn integral_gain(gamma: f64, spectrum: &OuterSpectrum) -> f64 {
    INTEGRAL_FRACTION * gamma * spectrum.min_re
}

/// What the repair's gain rule uses of L+B, and whether it is exact or a bound.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OuterSpectrum {
    /// min Re λ(L+B) (exact), or the lower bound 1/max h_i (n > [`DENSE_LIMIT`]).
    pub min_re: f64,
    /// max |λ(L+B)| (exact), or the upper bound max_i (2d_i + b_i).
    pub max_abs: f64,
    /// True when both come from the dense eigenvalues, false when they are the bounds.
    pub exact: bool,
}

/// The repair's proposal for a graph and κ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RepairGain {
    /// The spectral quantities used.
    pub spectrum: OuterSpectrum,
    /// γ = min(RATE_FRACTION κ / min Re λ, FAST_MODE_LIMIT κ / max |λ|) (rp-09).
    pub gamma: f64,
    /// The predicted decay rate γ · min Re λ(L+B) of ‖q_i − q₀‖ (rp-07); a lower bound on the
    /// reduced model's rate when `spectrum.exact` is false.
    pub predicted_rate: f64,
}

/// min Re λ and max |λ| of L+B: dense for n ≤ [`DENSE_LIMIT`], else the proven bounds.
///
/// # Errors
/// [`ComputeError::NoConvergence`] if the dense eigenvalue solver fails; the errors of
/// [`GraphMatrices::h`] for the bound.
pub fn outer_spectrum(m: &GraphMatrices) -> Result<OuterSpectrum, ComputeError> {
    if m.len() <= DENSE_LIMIT {
        return dense_spectrum(&m.l_plus_b().to_dense());
    }
    let h = m.h()?;
    let max_h = h.iter().copied().fold(0.0, f64::max);
    Ok(OuterSpectrum {
        min_re: 1.0 / max_h,
        max_abs: gershgorin_radius(m),
        exact: false,
    })
}

/// min Re λ and max |λ| from all eigenvalues of a dense matrix.
fn dense_spectrum(a: &Mat<f64>) -> Result<OuterSpectrum, ComputeError> {
    let eig = a.eigenvalues().map_err(|e| ComputeError::NoConvergence {
        what: "dense eigenvalues of L+B",
        detail: format!("{e:?}"),
    })?;
    let min_re = eig.iter().map(|l| l.re).fold(f64::INFINITY, f64::min);
    let max_abs = eig.iter().map(|l| l.norm()).fold(0.0, f64::max);
    Ok(OuterSpectrum {
        min_re,
        max_abs,
        exact: true,
    })
}

/// max_i Σ_j |(L+B)_ij| = max_i (2d_i + b_i), which bounds every |λ| (Gershgorin).
fn gershgorin_radius(m: &GraphMatrices) -> f64 {
    let a = m.l_plus_b();
    let mut row_sums = vec![0.0; m.len()];
    for (&i, v) in a.symbolic().row_idx().iter().zip(a.val()) {
        row_sums[i] += v.abs();
    }
    row_sums.into_iter().fold(0.0, f64::max)
}

/// The proposed γ (rp-09) and the predicted rate (rp-07) for κ > 0.
///
/// # Errors
/// As [`outer_spectrum`], and [`ComputeError::NoConvergence`] if the computed min Re λ is
/// not positive (rounding on a nearly singular L+B).
pub fn propose(m: &GraphMatrices, kappa: f64) -> Result<RepairGain, ComputeError> {
    let spectrum = outer_spectrum(m)?;
    if !(spectrum.min_re > 0.0 && spectrum.max_abs.is_finite()) {
        return Err(ComputeError::NoConvergence {
            what: "eigenvalues of L+B",
            detail: format!(
                "min Re λ = {} is not positive for a nonsingular M-matrix",
                spectrum.min_re
            ),
        });
    }
    let gamma =
        (RATE_FRACTION * kappa / spectrum.min_re).min(FAST_MODE_LIMIT * kappa / spectrum.max_abs);
    Ok(RepairGain {
        spectrum,
        gamma,
        predicted_rate: gamma * spectrum.min_re,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::topology::Topology;

    fn matrices(n: i64, edges: &[(i64, i64)]) -> GraphMatrices {
        let t = Topology::numbered(n, edges);
        GraphMatrices::new(&t.validate().expect("valid test graph"))
    }

    /// The paper's graph: det(λI − (L+B)) = (2−λ)(1−λ)³ − 1, whose real roots are found here
    /// by bisection on [0, 0.5] and [2, 3] independently of faer (tolerance: bisection to
    /// 1e-14, eigenvalues of a well-conditioned 4×4 to ~1e-14).
    #[test]
    fn paper_graph_matches_its_characteristic_polynomial() {
        let m = matrices(4, &[(0, 1), (1, 2), (3, 1), (2, 4), (4, 3)]);
        let s = outer_spectrum(&m).unwrap();
        let p = |l: f64| (2.0 - l) * (1.0 - l).powi(3) - 1.0;
        let root = |mut lo: f64, mut hi: f64| {
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if p(lo).signum() == p(mid).signum() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        };
        assert!(s.exact);
        assert!((s.min_re - root(0.0, 0.5)).abs() < 1e-12, "{s:?}");
        assert!((s.max_abs - root(2.0, 3.0)).abs() < 1e-12, "{s:?}");
        let g = propose(&m, 1.286915).unwrap();
        assert!((g.gamma - RATE_FRACTION * 1.286915 / s.min_re).abs() < 1e-12);
        assert!((g.predicted_rate - RATE_FRACTION * 1.286915).abs() < 1e-12);
    }

    /// A directed path from the leader: L+B is lower bidiagonal with unit diagonal, so every
    /// eigenvalue is exactly 1 (a Jordan block: the dense solver's error is ~ε^{1/n}, hence
    /// the 1e-2 tolerance at n = 6); the Gershgorin bound is 2·1 + 0 … = 2 ≥ |λ|.
    #[test]
    fn directed_path_has_unit_spectrum() {
        let edges: Vec<(i64, i64)> = (0..6).map(|k| (k, k + 1)).collect();
        let m = matrices(6, &edges);
        let s = outer_spectrum(&m).unwrap();
        assert!((s.min_re - 1.0).abs() < 1e-2, "{s:?}");
        assert!((s.max_abs - 1.0).abs() < 1e-2, "{s:?}");
        assert!(gershgorin_radius(&m) >= s.max_abs);
    }

    /// The M-matrix bound 1/max h_i never exceeds the true min Re λ, and the Gershgorin
    /// radius never falls below max |λ|: star, ring (a cycle pinned once) and dense graphs.
    #[test]
    fn bounds_bracket_the_dense_spectrum() {
        let star: Vec<(i64, i64)> = (1..=5).map(|k| (0, k)).collect();
        let mut ring: Vec<(i64, i64)> = (1..8).map(|k| (k, k + 1)).collect();
        ring.extend([(8, 1), (0, 1)]);
        let mut dense: Vec<(i64, i64)> = vec![(0, 1), (0, 3)];
        for i in 1..=5 {
            for j in 1..=5 {
                if i != j {
                    dense.push((i, j));
                }
            }
        }
        for (n, edges) in [(5, star), (8, ring), (5, dense)] {
            let m = matrices(n, &edges);
            let s = outer_spectrum(&m).unwrap();
            let h = m.h().unwrap();
            let bound = 1.0 / h.iter().copied().fold(0.0, f64::max);
            // Rounding of the eigenvalues: 1e-12 relative slack.
            assert!(
                bound <= s.min_re * (1.0 + 1e-12),
                "n={n}: {bound} > {}",
                s.min_re
            );
            assert!(gershgorin_radius(&m) >= s.max_abs * (1.0 - 1e-12));
            let g = propose(&m, 1.3).unwrap();
            assert!(g.gamma > 0.0 && g.gamma.is_finite());
            assert!(g.gamma * s.max_abs <= FAST_MODE_LIMIT * 1.3 * (1.0 + 1e-12));
        }
    }

    /// A star pinned everywhere: L+B = I, so min Re λ = max |λ| = 1 and h = 1, where the
    /// M-matrix bound is tight.
    #[test]
    fn star_bound_is_tight() {
        let star: Vec<(i64, i64)> = (1..=4).map(|k| (0, k)).collect();
        let m = matrices(4, &star);
        let s = outer_spectrum(&m).unwrap();
        assert!((s.min_re - 1.0).abs() < 1e-14 && (s.max_abs - 1.0).abs() < 1e-14);
        let h = m.h().unwrap();
        assert!(h.iter().all(|x| (x - 1.0).abs() < 1e-14));
    }
}
