//! The errata's x-maps: the spectral ∫₀^{q₂} T₂₂ against adaptive quadrature, its inverse,
//! and the path convention that recovers q from x at rest.

use elsync::model::{generated, ModelParams, RobotParams};
use elsync::sim::x_map::{self, X2Map};

fn paper() -> ModelParams {
    RobotParams::paper().model().unwrap()
}

/// Adaptive Simpson with Richardson correction, tolerance `tol`.
fn simpson(f: &dyn Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> f64 {
    /// One panel: ends and midpoint as (abscissa, value), and its Simpson estimate.
    fn rec(f: &dyn Fn(f64) -> f64, p: [(f64, f64); 3], whole: f64, tol: f64, depth: u32) -> f64 {
        let [(a, fa), (m, fm), (b, fb)] = p;
        let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
        let (flm, frm) = (f(lm), f(rm));
        let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
        let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
        let delta = left + right - whole;
        if depth == 0 || delta.abs() <= 15.0 * tol {
            left + right + delta / 15.0
        } else {
            rec(f, [(a, fa), (lm, flm), (m, fm)], left, tol / 2.0, depth - 1)
                + rec(
                    f,
                    [(m, fm), (rm, frm), (b, fb)],
                    right,
                    tol / 2.0,
                    depth - 1,
                )
        }
    }
    let m = 0.5 * (a + b);
    let (fa, fm, fb) = (f(a), f(m), f(b));
    rec(
        f,
        [(a, fa), (m, fm), (b, fb)],
        (b - a) / 6.0 * (fa + 4.0 * fm + fb),
        tol,
        40,
    )
}

/// The quadrature reference is summed over unit panels, each to 1e-15, so its own error is
/// below ~1e-14 on |q₂| ≤ 20; the spectral map must agree to 1e-12 absolute.
#[test]
fn x2_matches_adaptive_quadrature_to_1e_12() {
    let model = paper();
    let map = X2Map::new(&model);
    let t22 = |s: f64| generated::t22(s, &model.o);
    let mut worst: f64 = 0.0;
    for k in -40..=40 {
        let q2 = 0.5 * k as f64 + 0.123;
        let panels = q2.abs().ceil() as usize;
        let reference: f64 = (0..panels)
            .map(|p| {
                let (a, b) = (
                    q2 * p as f64 / panels as f64,
                    q2 * (p + 1) as f64 / panels as f64,
                );
                simpson(&t22, a, b, 1e-15)
            })
            .sum();
        worst = worst.max((map.x2(q2) - reference).abs());
    }
    assert!(worst <= 1e-12, "worst |x2 - quadrature| = {worst:e}");
}

/// T₂₂ has complex singularities at Im q₂ ≈ ±0.85, so the coefficients fall like e^{−0.85k}
/// and 128 points are converged: doubling them changes x₂ by < 1e-13 (rounding of a sum of
/// ~45 terms of size ≤ 0.1 at |q₂| ≤ 20 is ~1e-15).
#[test]
fn x2_with_128_points_is_converged() {
    let model = paper();
    let (a, b) = (
        X2Map::with_points(&model, 128),
        X2Map::with_points(&model, 256),
    );
    let worst = (-200..=200)
        .map(|k| 0.1 * k as f64)
        .map(|q| (a.x2(q) - b.x2(q)).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-13, "{worst:e}");
    // A too-coarse grid is visibly wrong, so the test can fail.
    let coarse = X2Map::with_points(&model, 8);
    assert!((coarse.x2(1.0) - b.x2(1.0)).abs() > 1e-8);
}

/// dx₂/dq₂ = T₂₂: a central difference with step 1e-5 has error ~1e-11 (h² f‴ + ε/h).
#[test]
fn x2_derivative_is_t22() {
    let model = paper();
    let map = X2Map::new(&model);
    for k in 0..50 {
        let q = -7.0 + 0.29 * k as f64;
        let h = 1e-5;
        let d = (map.x2(q + h) - map.x2(q - h)) / (2.0 * h);
        assert!((d - generated::t22(q, &model.o)).abs() < 1e-9, "q = {q}");
    }
}

/// q_from_x inverts x_of at rest to rounding (x₂ is strictly increasing).
#[test]
fn q_from_x_inverts_the_at_rest_map() {
    let model = paper();
    let map = X2Map::new(&model);
    for k in 0..100 {
        let x = [
            3.0 * ((k as f64) * 0.37).sin(),
            3.0 * ((k as f64) * 0.71).cos(),
        ];
        let q = x_map::q_from_x(x, &map, &model);
        let back = x_map::x_of(q, x_map::path_from_rest(q, &model), &map, &model);
        assert!(
            (back[0] - x[0]).abs() < 1e-13 && (back[1] - x[1]).abs() < 1e-13,
            "{x:?} -> {q:?} -> {back:?}"
        );
    }
}
