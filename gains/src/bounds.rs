//! The gain conditions of eq. (eq_r2_them) and the constants α₁…α₄ of the proof of
//! Theorem 1 (after eq. (eq_r2_08)).
//!
//! With c = |k_c1 − k_o2|, the bound is
//! k_c2 > (λ̄_P / λ_Q) (g(κ) + c σ̄(L+B)),  g(κ) = 3κ + κ² + κ²/(2(κ−1)).
//! Only g depends on κ, so the minimising κ is the same for every graph and every P.

use serde::{Deserialize, Serialize};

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

/// A complete gain set of the observer (ob-03), (ob-08) and control law (eq_r2_in): the one
/// gain type of the workspace (the scenario file's `gains`, the simulator's controllers,
/// `elsync gains` and the Python bindings all use it).
///
/// [`Gains::default`] is the paper's Sec. V set, k_o1 = 3, k_o2 = 5, k_c1 = 5, k_c2 = 6,
/// k_c3 = 3, with κ = [`optimal_kappa`] ≈ 1.287 (the paper does not state κ; this κ minimises
/// the k_c2 bound for every graph and every P). In JSON every field is required except
/// `kappa`, which defaults to [`optimal_kappa`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gains {
    /// k_o1 > 0 of (ob-03)/(ob-08) (any positive value works).
    pub ko1: f64,
    /// k_o2 > 0 of (ob-03)/(ob-08) (any positive value works; enters through |k_c1 − k_o2|).
    pub ko2: f64,
    /// k_c1 > 0 of (eq_r2_in).
    pub kc1: f64,
    /// k_c2 > 0 of (eq_r2_in), checked against the bound of eq. (eq_r2_them).
    pub kc2: f64,
    /// k_c3 > 0 of (eq_r2_in), checked against z̄₀.
    pub kc3: f64,
    /// κ > 1 of eq. (cd-02).
    #[serde(default = "optimal_kappa")]
    pub kappa: f64,
}

impl Default for Gains {
    /// The paper's simulation gains (Sec. V) with κ = [`optimal_kappa`].
    fn default() -> Self {
        Gains {
            ko1: 3.0,
            ko2: 5.0,
            kc1: 5.0,
            kc2: 6.0,
            kc3: 3.0,
            kappa: optimal_kappa(),
        }
    }
}

/// The gains that must be positive: (serde field, name in messages, value).
fn positive_gains(g: &Gains) -> [(&'static str, &'static str, f64); 5] {
    [
        ("kc1", "k_c1", g.kc1),
        ("kc2", "k_c2", g.kc2),
        ("kc3", "k_c3", g.kc3),
        ("ko1", "k_o1", g.ko1),
        ("ko2", "k_o2", g.ko2),
    ]
}

impl Gains {
    /// Checks κ > 1 and every gain positive and finite: the one validator of a gain set.
    ///
    /// # Errors
    /// The first [`GainError`] found (κ first, then k_c1 … k_o2).
    pub fn validate(&self) -> Result<(), GainError> {
        check_kappa(self.kappa)?;
        for (_, name, value) in positive_gains(self) {
            if !(value.is_finite() && value > 0.0) {
                return Err(GainError::NotPositive { name, value });
            }
        }
        Ok(())
    }
}

impl GainError {
    /// The [`Gains`] field the error is about (its serde name, e.g. `kc2`), so that a caller
    /// can name the field path in its own input (`gains.kc2` of a scenario); `None` for z̄₀,
    /// which is not a gain.
    #[must_use]
    pub fn field(&self) -> Option<&'static str> {
        match self {
            GainError::KappaNotAboveOne { .. } => Some("kappa"),
            GainError::NotPositive { name, .. } => positive_gains(&Gains::default())
                .into_iter()
                .find(|(_, label, _)| label == name)
                .map(|(field, _, _)| field),
            GainError::NegativeZbar0 { .. } => None,
        }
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
