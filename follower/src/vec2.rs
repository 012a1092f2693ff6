//! Arithmetic on the two-component vectors of a two-link arm ([f64; 2]): one spelling of
//! each operation, with the same floating-point operations as written out by hand.

/// a − b.
#[must_use]
pub fn sub(a: &[f64; 2], b: &[f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// a + b.
#[must_use]
pub fn add(a: &[f64; 2], b: &[f64; 2]) -> [f64; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

/// a + c b.
#[must_use]
pub fn add_scaled(a: &[f64; 2], c: f64, b: &[f64; 2]) -> [f64; 2] {
    [a[0] + c * b[0], a[1] + c * b[1]]
}

/// c a.
#[must_use]
pub fn scale(c: f64, a: &[f64; 2]) -> [f64; 2] {
    [c * a[0], c * a[1]]
}
