//! The execution modes agree: sampled-data → continuous as h → 0, and the adaptive pair
//! against fixed-step RK4.

use elsync::integrate::Tolerances;
use elsync::sim::run;
use elsync::sim::scenario::{Integrator, Mode, Scenario};

fn short() -> Scenario {
    Scenario {
        horizon: 2.0,
        ..Default::default()
    }
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// With a zero-order hold the sampled loop is first order in h: halving h must halve the
/// final-state difference to the continuous loop (ratio in [1.6, 2.4]). Run with ε = 0.1:
/// with the paper's ε = 0.01 the loop gain k_c3/ε·λ(L+B) ≈ 600/s makes h·gain ~ 1 at
/// h = 1e-3, outside the asymptotic regime (the differences there are ~1 and not yet
/// halving). The continuous reference's own RK4 error (~1e-8) is far below the differences.
#[test]
fn sampled_mode_converges_to_continuous() {
    let mut base = short();
    base.switching = elsync::sim::controller::Switching::Tanh { epsilon: 0.1 };
    let reference = run::run_scenario(&base).unwrap().final_state;
    let diff = |h: f64| {
        let mut s = base.clone();
        s.mode = Mode::Sampled {
            h,
            dt: 1e-4,
            noise_std: 0.0,
            quantum: 0.0,
            seed: 0,
        };
        max_diff(&run::run_scenario(&s).unwrap().final_state, &reference)
    };
    let (d1, d2, d3) = (diff(2e-3), diff(1e-3), diff(5e-4));
    for ratio in [d1 / d2, d2 / d3] {
        assert!((1.6..=2.4).contains(&ratio), "{d1:e} {d2:e} {d3:e}");
    }
}

/// A horizon of 0.2 s with h = 0.03 s (no multiple of it) ends at 0.2 s: 6 periods of 30 plant
/// steps and a last one of 20 (before: 7 whole periods, to 0.21 s, while the summary said
/// 0.2), so the leader's path integral ends where a continuous run's does.
#[test]
fn a_sampled_run_ends_at_its_horizon() {
    let base = Scenario {
        horizon: 0.2,
        mode: Mode::Continuous {
            integrator: Integrator::Rk4 { dt: 1e-3 },
        },
        ..Default::default()
    };
    let sampled = Scenario {
        mode: Mode::Sampled {
            h: 0.03,
            dt: 1e-3,
            noise_std: 0.0,
            quantum: 0.0,
            seed: 0,
        },
        ..base.clone()
    };
    let (c, s) = (
        run::run_scenario(&base).unwrap(),
        run::run_scenario(&sampled).unwrap(),
    );
    assert_eq!(s.stats.steps, 6 * 30 + 20);
    let path = elsync::sim::layout::leader_path_index(4);
    let (a, b) = (c.final_state[path], s.final_state[path]);
    assert!((a - b).abs() <= 1e-9 * a.abs(), "{a} against {b}");
}

/// A quantum below the double's resolution at the angles (1e-320 rad) leaves them as they are:
/// the run equals the unquantised one (before: q/quantum overflowed, NaN in q1, exit 1).
#[test]
fn a_quantum_below_resolution_is_no_quantisation() {
    let with = |quantum| Scenario {
        horizon: 0.1,
        mode: Mode::Sampled {
            h: 0.01,
            dt: 1e-3,
            noise_std: 0.0,
            quantum,
            seed: 0,
        },
        ..Default::default()
    };
    let tiny = run::run_scenario(&with(1e-320)).unwrap().final_state;
    assert_eq!(tiny, run::run_scenario(&with(0.0)).unwrap().final_state);
}

/// DoPri5 at rtol = atol = 1e-10 and RK4 at dt = 1e-4 reach the same final state to 1e-6 on
/// the stiff tanh loop (RK4's own error at this step is ~1e-8 here; the looser bound allows
/// for error accumulation of the adaptive method over 2 s).
#[test]
fn adaptive_pair_agrees_with_rk4() {
    let reference = run::run_scenario(&short()).unwrap().final_state;
    let mut s = short();
    s.mode = Mode::Continuous {
        integrator: Integrator::Dopri5(Tolerances {
            rtol: 1e-10,
            atol: 1e-10,
            max_steps: 1_000_000,
        }),
    };
    let run = run::run_scenario(&s).unwrap();
    assert!(max_diff(&run.final_state, &reference) < 1e-6);
    assert!(run.stats.rejected < run.stats.steps);
}

/// Noise is seeded: the same seed gives the same run, another seed another one.
#[test]
fn sampled_noise_is_reproducible() {
    let noisy = |seed| {
        let mut s = short();
        s.mode = Mode::Sampled {
            h: 1e-3,
            dt: 1e-4,
            noise_std: 1e-4,
            quantum: 1e-5,
            seed,
        };
        run::run_scenario(&s).unwrap().final_state
    };
    assert_eq!(noisy(7), noisy(7));
    assert!(max_diff(&noisy(7), &noisy(8)) > 0.0);
}
