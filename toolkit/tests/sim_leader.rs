//! The leader's trajectory and z̄₀ = sup ‖ż₀‖.

use elsync::model::RobotParams;
use elsync::sim::leader::{golden_max, paper_zbar0, zbar0_with_grid, LeaderTrajectory};

/// The refined maximum must not depend on the grid: a 10× finer grid gives the same value to
/// 1e-12 relative (golden section stops at a bracket of 1e-12, where a smooth maximum is
/// exact to ~1e-24), far inside the required 1e-9.
#[test]
fn zbar0_refinement_is_grid_independent() {
    let model = RobotParams::paper().model().unwrap();
    let traj = LeaderTrajectory::paper();
    let tau = std::f64::consts::TAU;
    let coarse = zbar0_with_grid(&traj, &model, 0.0, tau, 200);
    let fine = zbar0_with_grid(&traj, &model, 0.0, tau, 2000);
    let finest = zbar0_with_grid(&traj, &model, 0.0, tau, 20000);
    assert!(
        ((coarse - finest) / finest).abs() < 1e-12,
        "{coarse} vs {finest}"
    );
    assert!(((fine - finest) / finest).abs() < 1e-12);
    assert!((paper_zbar0() - fine).abs() <= 1e-12 * fine);
}

/// At the maximiser the derivative of ‖ż₀‖ vanishes: the central difference with step 1e-4
/// is below 1e-6 (its truncation error is ~h²·f‴ ≈ 1e-9; a point 1e-3 away from the maximum
/// would give a slope ~1e-3·f″ ≫ 1e-6).
#[test]
fn zbar0_is_a_stationary_point() {
    let model = RobotParams::paper().model().unwrap();
    let traj = LeaderTrajectory::paper();
    let f = |t: f64| traj.zdot_norm(t, &model);
    let tau = std::f64::consts::TAU;
    let n = 400;
    let (k, _) = (0..n)
        .map(|k| (k, f(tau * k as f64 / n as f64)))
        .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
    let h = tau / n as f64;
    let (t, v) = golden_max(
        &f,
        tau * k as f64 / n as f64 - h,
        tau * k as f64 / n as f64 + h,
    );
    let slope = (f(t + 1e-4) - f(t - 1e-4)) / 2e-4;
    assert!(slope.abs() < 1e-6, "slope {slope:e} at t = {t}");
    assert!((v - paper_zbar0()).abs() <= 1e-12 * v);
    // ż₀ is 2π-periodic for q₀ = [2t, sin t]:
    assert!((f(t + tau) - v).abs() <= 1e-12 * v);
}

/// Polynomial and sinusoid derivatives against central differences (step 1e-5, error ~1e-9).
#[test]
fn trajectory_derivatives_are_consistent() {
    let traj: LeaderTrajectory = serde_json::from_str(
        r#"{"q1": {"polynomial": [0.5, -1, 0.25, 0.1]},
            "q2": {"polynomial": [0.2], "sinusoids": [{"amplitude": 0.7, "omega": 2.0, "phase": 0.3}]}}"#,
    )
    .unwrap();
    for k in 0..20 {
        let t = 0.37 * k as f64;
        let h = 1e-5;
        let (a, m, b) = (traj.eval(t - h), traj.eval(t), traj.eval(t + h));
        for j in 0..2 {
            assert!(((b.q[j] - a.q[j]) / (2.0 * h) - m.qd[j]).abs() < 1e-8 * (1.0 + m.qd[j].abs()));
            assert!(
                ((b.qd[j] - a.qd[j]) / (2.0 * h) - m.qdd[j]).abs() < 1e-8 * (1.0 + m.qdd[j].abs())
            );
        }
    }
}
