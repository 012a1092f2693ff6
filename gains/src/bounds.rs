//! The gain conditions of eq. (eq_r2_them) and the constants α₁…α₄ of the proof of
//! Theorem 1 (after eq. (eq_r2_08)).
//!
//! With c = |k_c1 − k_o2|, the bound is
//! k_c2 > (λ̄_P / λ_Q) (g(κ) + c σ̄(L+B)),  g(κ) = 3κ + κ² + κ²/(2(κ−1)).
//! Only g depends on κ, so the minimising κ is the same for every graph and every P.

use serde::Serialize;

use crate::error::GainError;

/// The three numbers of a choice of P that the bounds use.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Constants {
    /// λ̄_P, the largest p_i.
    pub lambda_max_p: f64,
    /// λ_min(Q), Q = P(L+B) + (L+B)ᵀP.
    pub lambda_min_q: f64,
    /// σ̄(L+B), the largest singular value (independent of P).
    pub sigma_max: f64,
}

/// A complete gain set of the observer (ob-03), (ob-08) and control law (eq_r2_in).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Gains {
    /// κ > 1 of eq. (cd-02).
    pub kappa: f64,
    /// k_c1 > 0.
    pub kc1: f64,
    /// k_c2 > 0.
    pub kc2: f64,
    /// k_c3 > 0.
    pub kc3: f64,
    /// k_o1 > 0 (any positive value works).
    pub ko1: f64,
    /// k_o2 > 0 (any positive value works; enters through |k_c1 − k_o2|).
    pub ko2: f64,
}

impl Gains {
    /// The paper's simulation gains (Sec. V) with the given κ (the paper does not state κ).
    pub fn paper(kappa: f64) -> Self {
        Gains {
            kappa,
            kc1: 5.0,
            kc2: 6.0,
            kc3: 3.0,
            ko1: 3.0,
            ko2: 5.0,
        }
    }

    /// Checks κ > 1 and every gain positive and finite.
    ///
    /// # Errors
    /// The first [`GainError`] found.
    pub fn validate(&self) -> Result<(), GainError> {
        check_kappa(self.kappa)?;
        for (name, value) in [
            ("k_c1", self.kc1),
            ("k_c2", self.kc2),
            ("k_c3", self.kc3),
            ("k_o1", self.ko1),
            ("k_o2", self.ko2),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(GainError::NotPositive { name, value });
            }
        }
        Ok(())
    }
}

/// Checks κ > 1 and finite.
///
/// # Errors
/// [`GainError::KappaNotAboveOne`].
pub fn check_kappa(kappa: f64) -> Result<(), GainError> {
    match kappa.is_finite() && kappa > 1.0 {
        true => Ok(()),
        false => Err(GainError::KappaNotAboveOne { kappa }),
    }
}

/// g(κ) = 3κ + κ² + κ²/(2(κ−1)), the κ-dependent factor of eq. (eq_r2_them).
pub fn kappa_part(kappa: f64) -> f64 {
    3.0 * kappa + kappa * kappa + kappa * kappa / (2.0 * (kappa - 1.0))
}

/// The κ > 1 minimising g(κ). With u = κ − 1, g′(κ) = (4u³ + 11u² − 1)/(2u²), whose
/// numerator is increasing and convex on u > 0 with exactly one root; Newton's method from
/// u = 1 decreases monotonically to it and is run until it stops decreasing, i.e. to
/// machine precision.
pub fn optimal_kappa() -> f64 {
    let mut u: f64 = 1.0;
    loop {
        let next = u - (4.0 * u.powi(3) + 11.0 * u * u - 1.0) / (12.0 * u * u + 22.0 * u);
        if next >= u {
            return 1.0 + u;
        }
        u = next;
    }
}

/// The lower bound on k_c2 of eq. (eq_r2_them).
pub fn kc2_bound(c: &Constants, kappa: f64, kc1: f64, ko2: f64) -> f64 {
    c.lambda_max_p / c.lambda_min_q * (kappa_part(kappa) + (kc1 - ko2).abs() * c.sigma_max)
}

/// α₁…α₄ of the proof of Theorem 1 (after eq. (eq_r2_08)).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Alphas {
    /// α₁ = ½(k_c2 λ_Q − 3κλ̄_P − κ²λ̄_P − ϖ − |k_c1−k_o2| λ̄_P σ̄).
    pub alpha1: f64,
    /// α₂ = ϖκ − ϖ − κ²λ̄_P/2.
    pub alpha2: f64,
    /// α₃ = κλ̄_P/2 + ϖ/2.
    pub alpha3: f64,
    /// α₄ = |k_c1−k_o2| λ̄_P σ̄/2.
    pub alpha4: f64,
}

/// α₁…α₄ for a gain set and a choice of ϖ.
pub fn alphas(c: &Constants, g: &Gains, varpi: f64) -> Alphas {
    let (k, lp) = (g.kappa, c.lambda_max_p);
    let coupling = (g.kc1 - g.ko2).abs() * lp * c.sigma_max;
    Alphas {
        alpha1: 0.5 * (alpha1_room(c, g) - varpi),
        alpha2: varpi * k - varpi - k * k * lp / 2.0,
        alpha3: k * lp / 2.0 + varpi / 2.0,
        alpha4: coupling / 2.0,
    }
}

/// k_c2 λ_Q − 3κλ̄_P − κ²λ̄_P − |k_c1−k_o2|λ̄_Pσ̄: α₁ > 0 iff ϖ is below it.
fn alpha1_room(c: &Constants, g: &Gains) -> f64 {
    let (k, lp) = (g.kappa, c.lambda_max_p);
    g.kc2 * c.lambda_min_q - 3.0 * k * lp - k * k * lp - (g.kc1 - g.ko2).abs() * lp * c.sigma_max
}

/// The open interval of ϖ with α₁ > 0 and α₂ > 0 (the constraint after eq. (eq_r2_001)),
/// or `None` if it is empty, which happens exactly when k_c2 ≤ [`kc2_bound`].
pub fn varpi_interval(c: &Constants, g: &Gains) -> Option<(f64, f64)> {
    let k = g.kappa;
    let low = k * k * c.lambda_max_p / (2.0 * (k - 1.0));
    let high = alpha1_room(c, g);
    (low < high).then_some((low, high))
}

/// The ϖ maximising ᾱ = 2 min(α₁, α₂)/max(λ̄_P, ϖ): where α₁ = α₂, i.e.
/// ϖ* = (room + κ²λ̄_P)/(2κ − 1). On ϖ ≤ λ̄_P the denominator is constant and
/// min(α₁, α₂) peaks where the decreasing α₁ meets the increasing α₂; on ϖ ≥ λ̄_P,
/// α₂/ϖ increases and α₁/ϖ decreases, so the peak is again at the crossing. `None` if the
/// admissible interval is empty.
pub fn best_varpi(c: &Constants, g: &Gains) -> Option<f64> {
    varpi_interval(c, g)?;
    let k = g.kappa;
    Some((alpha1_room(c, g) + k * k * c.lambda_max_p) / (2.0 * k - 1.0))
}

/// ᾱ = 2 min(α₁, α₂)/λ̄_{P̄}, λ̄_{P̄} = max(λ̄_P, ϖ): the guaranteed decay rate of V_c in
/// eq. (eq_r2_16) apart from the observer-error inputs.
pub fn decay_constant(c: &Constants, a: &Alphas, varpi: f64) -> f64 {
    2.0 * a.alpha1.min(a.alpha2) / c.lambda_max_p.max(varpi)
}
