//! What a follower's controller is given: its own joint positions, nothing else of the plant.
//!
//! **The path integral P = ∫ M₁₁(q₂) dq₁ of x₁** (errata eq. (15), see [`crate::sim::x_map`]) is a
//! Stieltjes integral along the trajectory. It cannot be formed from one position sample, and
//! forming it as ∫ M₁₁ q̇₁ dt would read q̇. We therefore obtain it in two documented ways:
//!
//! - *continuous mode*: the measurement layer is an idealised continuous-time sensor that
//!   delivers P(t) alongside q(t) (as an analogue integrator would: it is integrated together
//!   with the plant, P(0) = M₁₁(q₂(0)) q₁(0)). The controller only receives the value; it never
//!   sees q̇. This is the exact continuous-time limit of the sampled accumulation below.
//! - *sampled-data mode*: the controller accumulates P from successive samples only, by the
//!   trapezoidal Stieltjes sum P ← P + ½(M₁₁(q₂ₖ) + M₁₁(q₂ₖ₊₁))(q₁ₖ₊₁ − q₁ₖ), which is
//!   second-order accurate in h and uses nothing but measured positions
//!   ([`elsync_follower::State::accumulate_path`]).
//!
//! Sampled positions may carry seeded Gaussian noise and quantisation ([`PositionSensor`]);
//! the continuous mode is noise-free (a noisy signal is not an ODE right-hand side).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// One follower's measurement at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Measured joint angles q (rad).
    pub q: [f64; 2],
    /// The path integral P: the continuous sensor's (continuous mode), or what the controller
    /// accumulated from successive samples (sampled mode, [`elsync_follower::State`]).
    pub path: f64,
}

/// A sampling position sensor: q + N(0, σ²) per joint, then rounded to a multiple of the
/// quantum (when positive and above the double's resolution at q). Seeded, so every run is
/// reproducible.
#[derive(Debug, Clone)]
pub struct PositionSensor {
    noise: Option<Normal<f64>>,
    quantum: f64,
    rng: ChaCha8Rng,
}

impl PositionSensor {
    /// A sensor with noise standard deviation `noise_std` (rad, 0 for none), quantisation step
    /// `quantum` (rad, 0 for none) and RNG seed `seed`. Callers validate that both are finite
    /// and non-negative (the scenario does).
    #[must_use]
    pub fn new(noise_std: f64, quantum: f64, seed: u64) -> Self {
        Self {
            noise: (noise_std > 0.0).then(|| Normal::new(0.0, noise_std).expect("σ > 0, finite")),
            quantum,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// Samples the true positions `q`.
    pub fn sample(&mut self, q: [f64; 2]) -> [f64; 2] {
        let mut m = q;
        for v in &mut m {
            if let Some(n) = &self.noise {
                *v += n.sample(&mut self.rng);
            }
            if self.quantum > 0.0 {
                // A quantum so small that q/quantum overflows is below the double's
                // resolution at q, where rounding to it leaves q as it is (1e-320 gave inf,
                // then NaN).
                let steps = (*v / self.quantum).round();
                if steps.is_finite() {
                    *v = steps * self.quantum;
                }
            }
        }
        m
    }
}
