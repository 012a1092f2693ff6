//! Arithmetic on the two-component vectors of a two-link arm ([f64; 2]): one spelling of
//! each operation, with the same floating-point operations as written out by hand (those the
//! controller uses are the follower crate's).

pub use elsync_follower::vec2::{add, add_scaled, sub};

/// ‖a‖² = a₁² + a₂².
#[must_use]
pub fn norm_sq(a: &[f64; 2]) -> f64 {
    a[0] * a[0] + a[1] * a[1]
}

/// ‖a − b‖ (by `hypot`, without overflow).
#[must_use]
pub fn dist(a: &[f64; 2], b: &[f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}
