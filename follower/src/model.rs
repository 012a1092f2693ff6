//! What a follower's controller knows of its own arm (exact knowledge, the paper's Remark 3):
//! O, g and the x₂ series, and the model terms it evaluates from them (all from the generated
//! model functions).

use crate::generated;
use crate::x2::X2Series;

/// The arm's model as the controller uses it.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Model {
    /// O = [O₁, …, O₅] of the paper (Sec. II-A).
    pub o: [f64; 5],
    /// Gravitational acceleration (m/s²).
    pub g: f64,
    /// x₂ = ∫₀^{q₂} T₂₂ of the errata's eq. (15).
    pub x2: X2Series,
}

impl Model {
    /// M₁₁(q₂) of eq. (equ01).
    #[must_use]
    pub fn m11(&self, q2: f64) -> f64 {
        m11(q2, &self.o)
    }
}

/// M₁₁(q₂) of eq. (equ01) for the arm with `o`.
#[must_use]
pub fn m11(q2: f64, o: &[f64; 5]) -> f64 {
    generated::mass_matrix(q2, o)[0]
}

/// The path integral P = ∫ M₁₁(q₂) dq₁ at a configuration reached from q = 0 by first moving
/// q₂ and then q₁: P = M₁₁(q₂) q₁ (the convention that fixes the constant of integration).
#[must_use]
pub fn path_from_rest(q: [f64; 2], o: &[f64; 5]) -> f64 {
    m11(q[1], o) * q[0]
}

/// The trapezoidal Stieltjes increment ½(M₁₁(q₂ₖ) + M₁₁(q₂ₖ₊₁))(q₁ₖ₊₁ − q₁ₖ) of P between
/// two successive position samples (sampled-data mode).
#[must_use]
pub fn path_increment(previous: [f64; 2], next: [f64; 2], o: &[f64; 5]) -> f64 {
    0.5 * (m11(previous[1], o) + m11(next[1], o)) * (next[0] - previous[0])
}
