//! The errata's x-maps, eq. (15) of the errata (replacing eq. (equ3-14)):
//! x₁ = ∫ M₁₁(q₂) dq₁ + ∫₀^{q₂} M₁₂(s) ds and x₂ = ∫₀^{q₂} T₂₂(s) ds.
//!
//! **x₂.** T₂₂ (eq. (equ12)) is smooth, even and 2π-periodic in q₂, so it has a cosine
//! series T₂₂(θ) = a₀ + Σₖ aₖ cos kθ whose coefficients decay geometrically (|M| has complex
//! zeros at Im q₂ ≈ ±0.85 for the paper's robot, so |aₖ| ~ e^{−0.85k}). The coefficients are
//! computed once per robot by the trapezoid rule on N equispaced points (spectrally accurate
//! for periodic integrands), and
//! ∫₀^{q₂} T₂₂ = a₀ q₂ + Σₖ aₖ sin(k q₂)/k,
//! evaluated with one `sin_cos` and Clenshaw's recurrence by the follower crate's
//! [`X2Series`] (the controller's copy of the map).
//!
//! **x₁.** The symbolic verification found that the errata's x₁ satisfies ẋ₁ = z₁ only when
//! ∫ M₁₁(q₂) dq₁ is read as a path (Stieltjes) integral along the trajectory,
//! P(t) = P(0) + ∫₀ᵗ M₁₁(q₂(τ)) q̇₁(τ) dτ. We define it from the reference configuration
//! q = 0 along the path that first moves q₂ (with q₁ = 0, contributing nothing) and then q₁,
//! so that at a configuration q reached this way P = M₁₁(q₂) q₁ ([`path_from_rest`]).
//! How P is obtained without reading q̇ is the measurement layer's business.

use elsync_follower::{model, X2Series};

use crate::model::{generated, ModelParams};

/// Number of equispaced points for the cosine coefficients of T₂₂. With the paper's robot the
/// series has converged to below 1e-16·a₀ by k ≈ 33, so 128 points are far more than enough
/// (tested against adaptive quadrature in `tests/sim_x_map.rs`).
pub const FOURIER_POINTS: usize = 128;

/// Trailing coefficients below this fraction of a₀ are dropped: they are at the trapezoid
/// rule's rounding level, and with their geometric decay the dropped tail sums to below
/// ~1e-16·a₀ (for the paper's robot 33 of 63 coefficients remain).
const TRUNCATION: f64 = 1e-16;

/// The map q₂ ↦ x₂ = ∫₀^{q₂} T₂₂(s) ds of one robot, errata eq. (15).
#[derive(Debug, Clone, PartialEq)]
pub struct X2Map {
    /// a₀ and bₖ = aₖ / k for k = 1, 2, …, the mean value and the sine coefficients of T₂₂'s
    /// integral.
    series: X2Series,
}

impl X2Map {
    /// Cosine coefficients of T₂₂ by the trapezoid rule on [`FOURIER_POINTS`] points.
    #[must_use]
    pub fn new(model: &ModelParams) -> Self {
        Self::with_points(model, FOURIER_POINTS)
    }

    /// As [`X2Map::new`] with `n` points, clamped to [4, 258] (258 points give the
    /// [`elsync_follower::x2::MAX_COEFFICIENTS`] the controller holds); for convergence
    /// studies.
    #[must_use]
    pub fn with_points(model: &ModelParams, n: usize) -> Self {
        let n = n.clamp(4, 2 * elsync_follower::x2::MAX_COEFFICIENTS + 2);
        let samples: Vec<f64> = (0..n)
            .map(|j| generated::t22(std::f64::consts::TAU * j as f64 / n as f64, &model.o))
            .collect();
        let a0 = samples.iter().sum::<f64>() / n as f64;
        let mut sine_coefficients: Vec<f64> = (1..n / 2)
            .map(|k| {
                let ak = samples
                    .iter()
                    .enumerate()
                    .map(|(j, t)| t * (std::f64::consts::TAU * (k * j % n) as f64 / n as f64).cos())
                    .sum::<f64>()
                    * 2.0
                    / n as f64;
                ak / k as f64
            })
            .collect();
        while sine_coefficients
            .last()
            .is_some_and(|b| b.abs() < TRUNCATION * a0.abs())
        {
            sine_coefficients.pop();
        }
        Self {
            series: X2Series::new(a0, &sine_coefficients)
                .expect("n ≤ 258 points give at most MAX_COEFFICIENTS coefficients"),
        }
    }

    /// The map as the follower crate's series (what the controller evaluates).
    #[must_use]
    pub fn series(&self) -> &X2Series {
        &self.series
    }

    /// x₂ = ∫₀^{q₂} T₂₂(s) ds, errata eq. (15) ([`X2Series::x2`]).
    #[must_use]
    pub fn x2(&self, q2: f64) -> f64 {
        self.series.x2(q2)
    }

    /// The q₂ with x₂(q₂) = `x2`. x₂ is strictly increasing (T₂₂ > 0 for a positive definite
    /// M), so Newton from the linear guess x₂/a₀, safeguarded by bisection, converges.
    #[must_use]
    pub fn inverse(&self, x2: f64, model: &ModelParams) -> f64 {
        let a0 = self.series.a0;
        let period_gain = a0 * std::f64::consts::TAU;
        // x₂(q + 2π) = x₂(q) + 2π a₀, and |x₂(q) − a₀q| ≤ Σ|bₖ|, which brackets the root.
        let wobble: f64 = self.series.used().iter().flatten().map(|b| b.abs()).sum();
        let (mut lo, mut hi) = ((x2 - wobble) / a0, (x2 + wobble) / a0);
        let mut q = x2 / a0;
        for _ in 0..100 {
            let r = self.x2(q) - x2;
            if r.abs() <= 4.0 * f64::EPSILON * (x2.abs() + period_gain) {
                break;
            }
            if r > 0.0 {
                hi = q;
            } else {
                lo = q;
            }
            let newton = q - r / generated::t22(q, &model.o);
            q = if newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
        }
        q
    }
}

/// M₁₁(q₂) of eq. (equ01).
#[must_use]
pub fn m11(q2: f64, model: &ModelParams) -> f64 {
    model::m11(q2, &model.o)
}

/// x₁ = P + ∫₀^{q₂} M₁₂, errata eq. (15), from the path integral P = ∫ M₁₁(q₂) dq₁.
#[must_use]
pub fn x1(path: f64, q2: f64, model: &ModelParams) -> f64 {
    path + generated::int_m12(q2, &model.o)
}

/// The path integral P = ∫ M₁₁(q₂) dq₁ at a configuration reached from q = 0 by first moving
/// q₂ and then q₁: P = M₁₁(q₂) q₁ (the convention that fixes the constant of integration).
#[must_use]
pub fn path_from_rest(q: [f64; 2], model: &ModelParams) -> f64 {
    model::path_from_rest(q, &model.o)
}

/// The errata's x = [x₁, x₂] at a configuration `q` with path integral `path`.
#[must_use]
pub fn x_of(q: [f64; 2], path: f64, map: &X2Map, model: &ModelParams) -> [f64; 2] {
    [x1(path, q[1], model), map.x2(q[1])]
}

/// [`x_of`] from its parts: the path integral P, ∫₀^{q₂} M₁₂ and x₂(q₂) already evaluated (the
/// leader takes ∫₀^{q₂} M₁₂ from its own evaluation of q₀).
#[must_use]
pub fn x_from_parts(path: f64, int_m12: f64, x2: f64) -> [f64; 2] {
    [path + int_m12, x2]
}

/// The configuration q (with the path convention of [`path_from_rest`]) whose errata x is
/// `x`: q₂ from x₂ by [`X2Map::inverse`], then x₁ = M₁₁(q₂) q₁ + ∫₀^{q₂} M₁₂ is linear in q₁.
#[must_use]
pub fn q_from_x(x: [f64; 2], map: &X2Map, model: &ModelParams) -> [f64; 2] {
    let q2 = map.inverse(x[1], model);
    let q1 = (x[0] - generated::int_m12(q2, &model.o)) / m11(q2, model);
    [q1, q2]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::RobotParams;

    /// Clenshaw's four chains against the plain sum a₀q₂ + Σ bₖ sin kq₂ (whose own rounding is
    /// ~ε·Σ|bₖ| plus ε·|a₀q₂| ≈ 5e-16 here): the recurrence adds no error beyond rounding.
    #[test]
    fn x2_recurrence_equals_the_plain_sine_sum() {
        let model = RobotParams::paper().model().unwrap();
        let map = X2Map::new(&model);
        let b: Vec<f64> = map.series.used().iter().flatten().copied().collect();
        let mut worst: f64 = 0.0;
        for j in -2000..=2000 {
            let q2 = 0.01 * j as f64 + 1.2345e-3;
            let plain = map.series.a0 * q2
                + b.iter()
                    .enumerate()
                    .map(|(k, bk)| bk * ((k + 1) as f64 * q2).sin())
                    .sum::<f64>();
            worst = worst.max((map.x2(q2) - plain).abs());
        }
        assert!(worst < 2e-15, "worst |x2 - plain sum| = {worst:e}");
    }
}
