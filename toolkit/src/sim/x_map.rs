//! The errata's x-maps, eq. (15) of the errata (replacing eq. (equ3-14)):
//! x₁ = ∫ M₁₁(q₂) dq₁ + ∫₀^{q₂} M₁₂(s) ds and x₂ = ∫₀^{q₂} T₂₂(s) ds.
//!
//! **x₂.** T₂₂ (eq. (equ12)) is smooth, even and 2π-periodic in q₂, so it has a cosine
//! series T₂₂(θ) = a₀ + Σₖ aₖ cos kθ whose coefficients decay geometrically (|M| has complex
//! zeros at Im q₂ ≈ ±0.85 for the paper's robot, so |aₖ| ~ e^{−0.85k}). The coefficients are
//! computed once per robot by the trapezoid rule on N equispaced points (spectrally accurate
//! for periodic integrands), and
//! ∫₀^{q₂} T₂₂ = a₀ q₂ + Σₖ aₖ sin(k q₂)/k,
//! evaluated with one `sin_cos` and Clenshaw's recurrence (see [`X2Map::x2`]).
//!
//! **x₁.** The symbolic verification found that the errata's x₁ satisfies ẋ₁ = z₁ only when
//! ∫ M₁₁(q₂) dq₁ is read as a path (Stieltjes) integral along the trajectory,
//! P(t) = P(0) + ∫₀ᵗ M₁₁(q₂(τ)) q̇₁(τ) dτ. We define it from the reference configuration
//! q = 0 along the path that first moves q₂ (with q₁ = 0, contributing nothing) and then q₁,
//! so that at a configuration q reached this way P = M₁₁(q₂) q₁ ([`path_from_rest`]).
//! How P is obtained without reading q̇ is the measurement layer's business.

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
    /// Mean value a₀ of T₂₂ over a period.
    a0: f64,
    /// bₖ = aₖ / k for k = 1, 2, … in groups of four, [b₄ₘ₊₁, b₄ₘ₊₂, b₄ₘ₊₃, b₄ₘ₊₄] for
    /// m = 0, 1, …, the last group padded with zeros (see [`X2Map::x2`]).
    sine_coefficients: Vec<[f64; 4]>,
}

impl X2Map {
    /// Cosine coefficients of T₂₂ by the trapezoid rule on [`FOURIER_POINTS`] points.
    #[must_use]
    pub fn new(model: &ModelParams) -> Self {
        Self::with_points(model, FOURIER_POINTS)
    }

    /// As [`X2Map::new`] with `n` points (n ≥ 4); for convergence studies.
    #[must_use]
    pub fn with_points(model: &ModelParams, n: usize) -> Self {
        let n = n.max(4);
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
            a0,
            sine_coefficients: sine_coefficients
                .chunks(4)
                .map(|c| std::array::from_fn(|r| c.get(r).copied().unwrap_or(0.0)))
                .collect(),
        }
    }

    /// x₂ = ∫₀^{q₂} T₂₂(s) ds, errata eq. (15). The sine series Σ bₖ sin kq₂ is split by
    /// k mod 4 into four series Σₘ b₄ₘ₊ᵣ φₘ, r = 1…4, with φₘ = sin((4m + r)q₂), which obeys
    /// the three-term recurrence φₘ₊₁ = α φₘ − φₘ₋₁, α = 2cos 4q₂. Each is summed by Clenshaw's
    /// algorithm, βₘ = b₄ₘ₊ᵣ + α βₘ₊₁ − βₘ₊₂ (added as (b₄ₘ₊ᵣ − βₘ₊₂) + α βₘ₊₁, so that a
    /// step waits for one product and one sum), Sᵣ = φ₀β₀ − φ₋₁β₁ with φ₋₁ = −sin((4 − r)q₂):
    /// four independent dependency chains of a quarter of the series' length, from one
    /// `sin_cos` (the multiple angles by the double- and triple-angle formulas).
    #[must_use]
    pub fn x2(&self, q2: f64) -> f64 {
        let (s1, c1) = q2.sin_cos();
        let s2 = 2.0 * s1 * c1;
        let c2 = (c1 - s1) * (c1 + s1);
        let s3 = s1 * (3.0 - 4.0 * s1 * s1);
        let s4 = 2.0 * s2 * c2;
        let alpha = 2.0 * ((c2 - s2) * (c2 + s2));
        // After the loop, beta0 = β₀ and beta1 = β₁ of each of the four series.
        let (mut beta0, mut beta1) = ([0.0; 4], [0.0; 4]);
        for b in self.sine_coefficients.iter().rev() {
            for r in 0..4 {
                (beta0[r], beta1[r]) = ((b[r] - beta1[r]) + alpha * beta0[r], beta0[r]);
            }
        }
        let series = (s1 * beta0[0] + s3 * beta1[0])
            + s2 * (beta0[1] + beta1[1])
            + (s3 * beta0[2] + s1 * beta1[2])
            + s4 * beta0[3];
        self.a0 * q2 + series
    }

    /// The q₂ with x₂(q₂) = `x2`. x₂ is strictly increasing (T₂₂ > 0 for a positive definite
    /// M), so Newton from the linear guess x₂/a₀, safeguarded by bisection, converges.
    #[must_use]
    pub fn inverse(&self, x2: f64, model: &ModelParams) -> f64 {
        let period_gain = self.a0 * std::f64::consts::TAU;
        // x₂(q + 2π) = x₂(q) + 2π a₀, and |x₂(q) − a₀q| ≤ Σ|bₖ|, which brackets the root.
        let wobble: f64 = self
            .sine_coefficients
            .iter()
            .flatten()
            .map(|b| b.abs())
            .sum();
        let (mut lo, mut hi) = ((x2 - wobble) / self.a0, (x2 + wobble) / self.a0);
        let mut q = x2 / self.a0;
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
    generated::mass_matrix(q2, &model.o)[0]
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
    m11(q[1], model) * q[0]
}

/// The trapezoidal Stieltjes increment ½(M₁₁(q₂ₖ) + M₁₁(q₂ₖ₊₁))(q₁ₖ₊₁ − q₁ₖ) of P between
/// two successive position samples (sampled-data mode).
#[must_use]
pub fn path_increment(previous: [f64; 2], next: [f64; 2], model: &ModelParams) -> f64 {
    0.5 * (m11(previous[1], model) + m11(next[1], model)) * (next[0] - previous[0])
}

/// The errata's x = [x₁, x₂] at a configuration `q` with path integral `path`.
#[must_use]
pub fn x_of(q: [f64; 2], path: f64, map: &X2Map, model: &ModelParams) -> [f64; 2] {
    [x1(path, q[1], model), map.x2(q[1])]
}

/// [`x_of`] from its parts: the path integral P, ∫₀^{q₂} M₁₂ and x₂(q₂) already evaluated (the
/// controller takes ∫₀^{q₂} M₁₂ from the generated `controller_terms`).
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
        let b: Vec<f64> = map.sine_coefficients.iter().flatten().copied().collect();
        let mut worst: f64 = 0.0;
        for j in -2000..=2000 {
            let q2 = 0.01 * j as f64 + 1.2345e-3;
            let plain = map.a0 * q2
                + b.iter()
                    .enumerate()
                    .map(|(k, bk)| bk * ((k + 1) as f64 * q2).sin())
                    .sum::<f64>();
            worst = worst.max((map.x2(q2) - plain).abs());
        }
        assert!(worst < 2e-15, "worst |x2 - plain sum| = {worst:e}");
    }
}
