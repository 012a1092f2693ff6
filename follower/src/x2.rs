//! The map q₂ ↦ x₂ = ∫₀^{q₂} T₂₂(s) ds of the errata's eq. (15) as a truncated sine series
//! a₀ q₂ + Σₖ bₖ sin(k q₂), in a fixed-size array (the toolkit computes the coefficients of a
//! robot once, by the trapezoid rule on T₂₂'s cosine series; see `elsync::sim::x_map`).

use crate::math;

/// The most coefficients bₖ a series holds: 4 × [`MAX_GROUPS`] = 128, every coefficient the
/// trapezoid rule gives on up to 258 points (the toolkit uses 128, and the paper's robot keeps
/// 33 above rounding level).
pub const MAX_COEFFICIENTS: usize = 4 * MAX_GROUPS;

/// The number of groups of four coefficients of [`X2Series`].
pub const MAX_GROUPS: usize = 32;

/// x₂(q₂) = a₀ q₂ + Σₖ bₖ sin(k q₂), k = 1 … 4·`groups`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct X2Series {
    /// a₀, the mean value of T₂₂ over a period.
    pub a0: f64,
    /// bₖ for k = 1, 2, … in groups of four, [b₄ₘ₊₁, b₄ₘ₊₂, b₄ₘ₊₃, b₄ₘ₊₄] for m = 0, 1, …,
    /// the last used group padded with zeros, the rest zero.
    pub coefficients: [[f64; 4]; MAX_GROUPS],
    /// How many groups of `coefficients` are used.
    pub groups: u32,
    /// Zero (explicit padding, so that the C layout has no hidden bytes).
    pub reserved: u32,
}

/// More coefficients than [`MAX_COEFFICIENTS`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TooManyCoefficients {
    /// How many were given.
    pub given: usize,
}

impl X2Series {
    /// The series a₀ q₂ + Σₖ bₖ sin(k q₂) with `b` = [b₁, b₂, …].
    ///
    /// # Errors
    /// More than [`MAX_COEFFICIENTS`] coefficients.
    pub fn new(a0: f64, b: &[f64]) -> Result<Self, TooManyCoefficients> {
        if b.len() > MAX_COEFFICIENTS {
            return Err(TooManyCoefficients { given: b.len() });
        }
        let mut coefficients = [[0.0; 4]; MAX_GROUPS];
        for (k, bk) in b.iter().enumerate() {
            coefficients[k / 4][k % 4] = *bk;
        }
        Ok(Self {
            a0,
            coefficients,
            groups: b.len().div_ceil(4) as u32,
            reserved: 0,
        })
    }

    /// The used groups of four coefficients.
    #[must_use]
    pub fn used(&self) -> &[[f64; 4]] {
        &self.coefficients[..self.groups as usize]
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
        let (s1, c1) = math::sin_cos(q2);
        let s2 = 2.0 * s1 * c1;
        let c2 = (c1 - s1) * (c1 + s1);
        let s3 = s1 * (3.0 - 4.0 * s1 * s1);
        let s4 = 2.0 * s2 * c2;
        let alpha = 2.0 * ((c2 - s2) * (c2 + s2));
        // After the loop, beta0 = β₀ and beta1 = β₁ of each of the four series.
        let (mut beta0, mut beta1) = ([0.0; 4], [0.0; 4]);
        for b in self.used().iter().rev() {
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
}
