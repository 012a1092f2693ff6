//! One classical RK4 step of a small fixed-size ODE ẏ = f(y) (autonomous over the step: its
//! inputs are held), as the observer (ob-03)/(ob-08) and the leader observer (hd-02) advance
//! over a sampling period.

/// y + h/6 (k₁ + 2(k₂ + k₃) + k₄), the stages of `f` at y, y + h/2 k₁, y + h/2 k₂, y + h k₃.
#[must_use]
pub fn step<const N: usize>(y: &[f64; N], h: f64, f: impl Fn(&[f64; N]) -> [f64; N]) -> [f64; N] {
    let stage = |a: f64, k: &[f64; N]| -> [f64; N] { core::array::from_fn(|i| y[i] + a * k[i]) };
    let k1 = f(y);
    let k2 = f(&stage(0.5 * h, &k1));
    let k3 = f(&stage(0.5 * h, &k2));
    let k4 = f(&stage(h, &k3));
    core::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]))
}
