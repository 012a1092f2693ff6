//! The stiff implicit integrators (diffsol's BDF and ESDIRK3(4)) and the DOP853-then-BDF
//! combination: a linear stiff ODE with a known solution, and agreement with DoPri5 on the
//! paper's closed loop.

use elsync::integrate::implicit::{self, Method};
use elsync::integrate::switched::{self, Switched};
use elsync::integrate::{dop853, OdeSystem};
use elsync::integrate::{dopri5, Tolerances};
use elsync::sim::run;
use elsync::sim::scenario::{Integrator, Mode, Scenario};

const METHODS: [Method; 2] = [Method::Bdf, Method::Esdirk34];

fn tol(t: f64) -> Tolerances {
    Tolerances {
        rtol: t,
        atol: t,
        max_steps: 1_000_000,
    }
}

/// A stiff integrator kind from its tolerances.
type MakeIntegrator = fn(Tolerances) -> Integrator;

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// y' = A y, A = [[−1000, 1], [0, −1]] (eigenvalues −1000 and −1, stiffness ratio 1000).
struct Stiff;

impl OdeSystem for Stiff {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = -1000.0 * y[0] + y[1];
        dy[1] = -y[1];
    }
}

/// The exact solution from y(0) = (1, 1): y₂ = e^{−t}, y₁ = (1 − c) e^{−1000t} + c e^{−t},
/// c = 1/999.
fn exact(t: f64) -> [f64; 2] {
    let c = 1.0 / 999.0;
    [(1.0 - c) * (-1000.0 * t).exp() + c * (-t).exp(), (-t).exp()]
}

/// At rtol = atol = 1e-10 over 10 s both methods are within 1e-7 of the exact solution (the
/// tolerance bounds the local error per step; 1000× allows for its accumulation over the
/// steps), and, unlike the explicit pair (whose step is bounded by stability to ~3.3e-3, so
/// ≥ 3000 steps of 6 evaluations), need fewer right-hand-side evaluations than DoPri5.
#[test]
fn linear_stiff_ode_matches_the_exact_solution() {
    let t1 = 10.0;
    let mut explicit = [1.0, 1.0];
    let dopri = dopri5::integrate(
        &mut Stiff,
        &mut explicit,
        0.0,
        t1,
        &tol(1e-10),
        |_, _, _| Ok::<(), ()>(()),
    )
    .unwrap();
    for method in METHODS {
        let mut y = [1.0, 1.0];
        let mut last_t = 0.0;
        let stats = implicit::integrate(
            &mut Stiff,
            &mut y,
            0.0,
            t1,
            &tol(1e-10),
            method,
            |_, t, _| {
                last_t = t;
                Ok::<(), ()>(())
            },
        )
        .unwrap();
        assert_eq!(last_t, t1, "{method:?} must stop on t1");
        let err = max_diff(&y, &exact(t1));
        assert!(err < 1e-7, "{method:?}: error {err:e}");
        assert!(
            stats.rhs_evaluations < dopri.rhs_evaluations,
            "{method:?}: {} evaluations vs DoPri5's {}",
            stats.rhs_evaluations,
            dopri.rhs_evaluations
        );
    }
}

fn paper_2s(integrator: Integrator) -> Vec<f64> {
    let s = Scenario {
        horizon: 2.0,
        mode: Mode::Continuous { integrator },
        ..Default::default()
    };
    run::run_scenario(&s).unwrap().final_state
}

/// DOP853 for the first second, BDF after it.
fn switched_at_1s(t: Tolerances) -> Integrator {
    Integrator::Dop853Bdf(Switched {
        rtol: t.rtol,
        atol: t.atol,
        max_steps: t.max_steps,
        switch_at: 1.0,
    })
}

/// On the paper's closed loop (tanh, ε = 0.01) over 2 s, BDF, ESDIRK3(4) and DOP853-then-BDF
/// (hand-over at 1 s) at rtol = atol = 1e-12 reach DoPri5's final state at 1e-13 to 1e-6 (the
/// bound of the DoPri5-vs-RK4 test in sim_modes.rs; measured: 7e-8, 2e-7 and 1e-9 — the
/// implicit methods' global error on this loop is 1e3–1e5 × their tolerance), and tightening
/// the tolerance from 1e-10 to 1e-12 shrinks the difference at least tenfold (measured:
/// 2.9e-6 → 7e-8 for BDF, 5.6e-5 → 1e-9 for DOP853-then-BDF, whose BDF phase at 1e-10
/// starts in the transient's last switching layer), so the agreement is convergence, not
/// coincidence.
#[test]
fn stiff_methods_agree_with_dopri5_on_the_paper_loop() {
    let reference = paper_2s(Integrator::Dopri5(tol(1e-13)));
    let methods: [(&str, MakeIntegrator); 3] = [
        ("bdf", Integrator::Bdf),
        ("esdirk34", Integrator::Esdirk34),
        ("dop853_bdf", switched_at_1s),
    ];
    for (name, make) in methods {
        let loose = max_diff(&paper_2s(make(tol(1e-10))), &reference);
        let tight = max_diff(&paper_2s(make(tol(1e-12))), &reference);
        assert!(tight < 1e-6, "{name}: final-state difference {tight:e}");
        assert!(
            tight < loose / 10.0,
            "{name}: {loose:e} at 1e-10, {tight:e} at 1e-12"
        );
    }
}

/// The scenario accepts the new kinds and checks their tolerances like DoPri5's.
#[test]
fn scenario_selects_the_stiff_methods() {
    for kind in ["bdf", "esdirk34"] {
        let json = serde_json::json!({"kind": kind, "rtol": 1e-8, "atol": 1e-9});
        let parsed: Integrator = serde_json::from_value(json).unwrap();
        let t = Tolerances {
            rtol: 1e-8,
            atol: 1e-9,
            max_steps: 10_000_000,
        };
        let expected = if kind == "bdf" {
            Integrator::Bdf(t)
        } else {
            Integrator::Esdirk34(t)
        };
        assert_eq!(parsed, expected);
        let bad = serde_json::json!({"kind": kind, "rtol": -1.0, "atol": 1e-9});
        let s = Scenario {
            mode: Mode::Continuous {
                integrator: serde_json::from_value(bad).unwrap(),
            },
            ..Default::default()
        };
        let err = s.prepare().unwrap_err().to_string();
        assert!(err.contains("mode.integrator.rtol"), "{err}");
    }
}

/// DOP853-then-BDF on the linear stiff ODE, hand-over at 0.05 s (when the e^{−1000t} mode has
/// decayed): within 1e-7 of the exact solution at 1e-10 like the implicit methods, fewer
/// evaluations than DoPri5, every step reported once and in order, and the counts are the
/// sums of the two phases run by themselves.
#[test]
fn switched_is_dop853_then_bdf() {
    let (t1, switch_at) = (10.0, 0.05);
    let opts = Switched {
        rtol: 1e-10,
        atol: 1e-10,
        max_steps: 1_000_000,
        switch_at,
    };
    let mut y = [1.0, 1.0];
    let mut times = Vec::new();
    let stats = switched::integrate(&mut Stiff, &mut y, 0.0, t1, &opts, |_, t, _| {
        times.push(t);
        Ok::<(), ()>(())
    })
    .unwrap();
    assert_eq!(times.last(), Some(&t1));
    assert!(times.contains(&switch_at), "a step lands on the hand-over");
    assert!(times.windows(2).all(|w| w[0] < w[1]), "steps in order");
    assert_eq!(times.len(), stats.steps);
    let err = max_diff(&y, &exact(t1));
    assert!(err < 1e-7, "error {err:e}");

    let mut first = [1.0, 1.0];
    let explicit = dop853::integrate(
        &mut Stiff,
        &mut first,
        0.0,
        switch_at,
        &tol(1e-10),
        |_, _, _| Ok::<(), ()>(()),
    )
    .unwrap();
    let stiff = implicit::integrate(
        &mut Stiff,
        &mut first,
        switch_at,
        t1,
        &tol(1e-10),
        Method::Bdf,
        |_, _, _| Ok::<(), ()>(()),
    )
    .unwrap();
    assert_eq!(first, y);
    assert_eq!(
        stats.rhs_evaluations,
        explicit.rhs_evaluations + stiff.rhs_evaluations
    );
    let mut yd = [1.0, 1.0];
    let dopri = dopri5::integrate(&mut Stiff, &mut yd, 0.0, t1, &tol(1e-10), |_, _, _| {
        Ok::<(), ()>(())
    })
    .unwrap();
    assert!(stats.rhs_evaluations < dopri.rhs_evaluations);

    // A hand-over at or after t1 is DOP853 alone; at t0, BDF alone; within rounding level of
    // either end, at that end (before: the BDF refused a phase starting at its stop time, and
    // DOP853 underflowed on a phase of 1e-15 s).
    let just_before_t1 = f64::from_bits(t1.to_bits() - 1);
    for (at, expected) in [
        (t1, None),
        (20.0, None),
        (just_before_t1, None),
        (0.0, Some(Method::Bdf)),
        (1e-15, Some(Method::Bdf)),
        (5e-324, Some(Method::Bdf)),
    ] {
        let mut a = [1.0, 1.0];
        let sa = switched::integrate(
            &mut Stiff,
            &mut a,
            0.0,
            t1,
            &Switched {
                switch_at: at,
                ..opts
            },
            |_, _, _| Ok::<(), ()>(()),
        )
        .unwrap();
        let mut b = [1.0, 1.0];
        let sb = match expected {
            None => dop853::integrate(&mut Stiff, &mut b, 0.0, t1, &tol(1e-10), |_, _, _| {
                Ok::<(), ()>(())
            }),
            Some(m) => {
                implicit::integrate(&mut Stiff, &mut b, 0.0, t1, &tol(1e-10), m, |_, _, _| {
                    Ok::<(), ()>(())
                })
            }
        }
        .unwrap();
        assert_eq!((a, sa), (b, sb), "switch_at = {at}");
    }
}

/// `max_steps` bounds both phases together, as the schema says (before, each phase had its
/// own, and a budget of 1,500 steps let a cell take 2,103): the limit is a fraction of the
/// run's steps, so one of the phases must stop at it, and the error names the whole run's
/// limit.
#[test]
fn switched_max_steps_is_the_total_of_both_phases() {
    let opts = Switched {
        rtol: 1e-10,
        atol: 1e-10,
        max_steps: 1_000_000,
        switch_at: 0.05,
    };
    let free = switched::integrate(&mut Stiff, &mut [1.0, 1.0], 0.0, 10.0, &opts, |_, _, _| {
        Ok::<(), ()>(())
    })
    .unwrap();
    let mut first = [1.0, 1.0];
    let explicit = dop853::integrate(&mut Stiff, &mut first, 0.0, 0.05, &tol(1e-10), |_, _, _| {
        Ok::<(), ()>(())
    })
    .unwrap();
    let explicit_steps = explicit.steps + explicit.rejected;
    let bdf_steps = free.steps + free.rejected - explicit_steps;
    assert!(
        explicit_steps > 10 && bdf_steps > 10,
        "{explicit_steps} + {bdf_steps}"
    );
    // Below the total but above either phase's own count: the two phases together exceed it.
    let limit = explicit_steps.max(bdf_steps) + 1;
    assert!(limit < explicit_steps + bdf_steps);
    let mut taken = 0;
    let err = switched::integrate(
        &mut Stiff,
        &mut [1.0, 1.0],
        0.0,
        10.0,
        &Switched {
            max_steps: limit,
            ..opts
        },
        |_, _, _| {
            taken += 1;
            Ok::<(), ()>(())
        },
    )
    .unwrap_err();
    assert!(
        matches!(err, elsync::integrate::IntegrateError::TooManySteps { max_steps, .. } if max_steps == limit),
        "{err:?}"
    );
    assert!(taken <= limit, "{taken} accepted steps > the limit {limit}");
}

/// A span shorter than rounding level (1e-15 s from t = 0, and the last ulp before t = 10) is
/// one step to its end for both explicit methods, not a step size underflow: the interval,
/// not the solution, makes the step that short.
#[test]
fn explicit_methods_cross_a_span_below_rounding_level() {
    for (t0, t1) in [(0.0, 1e-15), (f64::from_bits(10f64.to_bits() - 1), 10.0)] {
        let (mut a, mut b) = ([1.0, 1.0], [1.0, 1.0]);
        let done = |_: &mut Stiff, _: f64, _: &[f64]| Ok::<(), ()>(());
        let by5 = dopri5::integrate(&mut Stiff, &mut a, t0, t1, &tol(1e-10), done).unwrap();
        let by8 = dop853::integrate(&mut Stiff, &mut b, t0, t1, &tol(1e-10), done).unwrap();
        assert_eq!((by5.steps, by8.steps), (1, 1), "[{t0}, {t1}]");
        assert!(max_diff(&a, &[1.0, 1.0]) < 1e-11 && max_diff(&b, &[1.0, 1.0]) < 1e-11);
    }
}

/// The benchmark configuration on the paper's loop over the full 20 s: DOP853 to 1 s, then
/// BDF, at rtol = atol = 5e-12, ends within 1e-8 of DoPri5 at 1e-13 (measured 4.9e-9; 4.9e-9
/// to 5.9e-9 under 1-ulp perturbations of the initial state, 3.4e-9 to 6.9e-9 with hand-overs
/// at 0.9 and 1.1 s) with fewer evaluations than BDF alone needs for that (rtol = atol =
/// 5e-13; measured 19,367 against 27,433).
#[test]
fn switched_reaches_1e_8_on_the_paper_loop() {
    let run = |integrator| {
        let s = Scenario {
            mode: Mode::Continuous { integrator },
            ..Default::default()
        };
        run::run_scenario(&s).unwrap()
    };
    let reference = run(Integrator::Dopri5(tol(1e-13)));
    let switched = run(switched_at_1s(tol(5e-12)));
    let bdf = run(Integrator::Bdf(tol(5e-13)));
    let err = max_diff(&switched.final_state, &reference.final_state);
    assert!(err <= 1e-8, "error {err:e}");
    assert!(switched.stats.rhs_evaluations < bdf.stats.rhs_evaluations);
}

/// The scenario parses the combination, requires its hand-over time and rejects a negative
/// one.
#[test]
fn scenario_selects_dop853_bdf() {
    let json =
        serde_json::json!({"kind": "dop853_bdf", "rtol": 1e-8, "atol": 1e-9, "switch_at": 1.5});
    let parsed: Integrator = serde_json::from_value(json).unwrap();
    assert_eq!(
        parsed,
        Integrator::Dop853Bdf(Switched {
            rtol: 1e-8,
            atol: 1e-9,
            max_steps: 10_000_000,
            switch_at: 1.5,
        })
    );
    let missing = serde_json::json!({"kind": "dop853_bdf", "rtol": 1e-8, "atol": 1e-9});
    assert!(serde_json::from_value::<Integrator>(missing).is_err());
    let bad =
        serde_json::json!({"kind": "dop853_bdf", "rtol": 1e-8, "atol": 1e-9, "switch_at": -1.0});
    let s = Scenario {
        mode: Mode::Continuous {
            integrator: serde_json::from_value(bad).unwrap(),
        },
        ..Default::default()
    };
    let err = s.prepare().unwrap_err().to_string();
    assert!(err.contains("mode.integrator.switch_at"), "{err}");
}
