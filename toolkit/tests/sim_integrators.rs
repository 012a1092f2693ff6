//! The stiff implicit integrators (diffsol's BDF and ESDIRK3(4)): a linear stiff ODE with a
//! known solution, and agreement with DoPri5 on the paper's closed loop.

use elsync::integrate::dopri5::{self, Tolerances};
use elsync::integrate::implicit::{self, Method};
use elsync::integrate::OdeSystem;
use elsync::scenario::{Integrator, Mode, Scenario};
use elsync::simulate;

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
    simulate::run(&s).unwrap().final_state
}

/// On the paper's closed loop (tanh, ε = 0.01) over 2 s, BDF and ESDIRK3(4) at
/// rtol = atol = 1e-12 reach DoPri5's final state at 1e-13 to 1e-6 (the bound of the
/// DoPri5-vs-RK4 test in sim_modes.rs; measured: 6e-8 and 2e-7 — the implicit methods' global
/// error on this loop is 1e4–1e5 × their tolerance), and tightening the tolerance from 1e-10
/// to 1e-12 shrinks the difference at least tenfold (measured: 3.5e-6 → 6e-8 for BDF), so the
/// agreement is convergence, not coincidence.
#[test]
fn stiff_methods_agree_with_dopri5_on_the_paper_loop() {
    let reference = paper_2s(Integrator::Dopri5(tol(1e-13)));
    let methods: [(&str, MakeIntegrator); 2] =
        [("bdf", Integrator::Bdf), ("esdirk34", Integrator::Esdirk34)];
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
        let err = s.check().unwrap_err().to_string();
        assert!(err.contains("mode.integrator.rtol"), "{err}");
    }
}
