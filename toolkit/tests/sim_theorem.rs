//! Theorem 1 along simulated trajectories.

use elsync::sim::run;
use elsync::sim::scenario::Scenario;

/// The paper's k_c2 = 6 is below the theorem's bound (≈ 39.1 on its graph with κ*), so no
/// V_c check is made — and the run still completes.
#[test]
fn the_papers_gains_do_not_satisfy_the_theorem() {
    let s = Scenario {
        horizon: 1.0,
        ..Default::default()
    };
    let t = run::run_scenario(&s).unwrap().summary.theorem;
    let a = t.assessment.unwrap();
    assert_eq!(a.satisfied, Some(false));
    assert!(a.kc2_bound > 6.0);
    assert!(t.lyapunov.is_none());
}

/// With k_c2 = 40 (> the bound) and tanh switching, V_c must fall by more than six orders
/// over 10 s and obey (eq_r2_16) on at least 99% of the step intervals; the remaining
/// violations are the tanh residual near s = 0 (the proof assumes sign), so their excess must
/// be negligible against V_c(0): ≤ 1e-6·V_c(0). (Measured: 402 of 100,000 intervals, worst
/// excess 2e-9 with V_c(0) ≈ 31.)
#[test]
fn v_c_obeys_the_proofs_inequality_when_the_gains_satisfy_it() {
    let mut s = Scenario {
        horizon: 10.0,
        ..Default::default()
    };
    s.gains.kc2 = 40.0;
    let t = run::run_scenario(&s).unwrap().summary.theorem;
    assert_eq!(t.assessment.unwrap().satisfied, Some(true));
    let l = t.lyapunov.expect("checked when satisfied");
    assert!(l.final_value < 1e-6 * l.initial, "{l:?}");
    assert!(l.violations * 100 <= l.intervals, "{l:?}");
    assert!(l.worst_excess <= 1e-6 * l.initial, "{l:?}");
}
