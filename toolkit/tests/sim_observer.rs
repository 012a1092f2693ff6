//! The observer error of sub-system 1 obeys the linear ODE (ob-05) exactly, whatever the
//! controller does; sub-system 2's decays at the same rate (ob-12).

use elsync::model::generated;
use elsync::sim::closed_loop::ClosedLoop;
use elsync::sim::layout;
use elsync::sim::run;
use elsync::sim::scenario::{Integrator, Scenario};
use elsync::sim::x_map;

/// e^{Ãt} for Ã = [[−k₁, 1], [−k₂, 0]] of (ob-05), by the 2×2 formula
/// e^{At} = e^{μt}(c(t) I + s(t)(A − μI)), μ = tr/2, d² = μ² − det.
fn expm(k1: f64, k2: f64, t: f64) -> [[f64; 2]; 2] {
    let mu = -k1 / 2.0;
    let d2 = mu * mu - k2;
    let (c, s) = if d2 < 0.0 {
        let w = (-d2).sqrt();
        ((w * t).cos(), (w * t).sin() / w)
    } else {
        let w = d2.sqrt();
        ((w * t).cosh(), (w * t).sinh() / w)
    };
    let e = (mu * t).exp();
    [
        [e * (c + s * (-k1 - mu)), e * s],
        [e * (-k2 * s), e * (c - s * mu)],
    ]
}

/// Along the paper's closed loop (tanh, RK4 dt = 1e-4, 6 s) the true (x̃₁, z̃₁) equals
/// e^{Ãt}(x̃₁(0), z̃₁(0)) to 1e-8 absolute (measured: 3e-7 at dt = 1e-3, the stiff tanh
/// loop limiting RK4's accuracy; RK4's h⁴ scaling gives ~3e-11 at dt = 1e-4; the initial
/// error is of size 3).
#[test]
fn subsystem_one_error_is_exactly_linear() {
    let scenario = Scenario {
        horizon: 6.0,
        ..Default::default()
    };
    let prepared = scenario.prepare().unwrap();
    let mut sys = ClosedLoop::new(&prepared);
    let mut y = sys.agents.initial_state(&prepared);
    let (k1, k2) = (scenario.gains.ko1, scenario.gains.ko2);
    let error = |sys: &ClosedLoop, y: &[f64], i: usize| {
        let p = layout::plant_state(y, i);
        let o = layout::observer_state(y, i);
        let model = sys.agents.controllers[i].model();
        let x1 = x_map::x1(layout::path(y, i), p.q[1], model);
        let z1 = generated::z_from_qd(p.q[1], &p.qd, &model.o)[0];
        [o.xhat[0] - x1, o.zhat[0] - z1]
    };
    let e0: Vec<[f64; 2]> = (0..4).map(|i| error(&sys, &y, i)).collect();
    assert!(
        e0.iter().any(|e| e[0].abs() > 0.5),
        "non-trivial initial errors"
    );
    let mut worst: f64 = 0.0;
    run::integrate_continuous(
        &mut sys,
        &mut y,
        6.0,
        Integrator::Rk4 { dt: 1e-4 },
        |sys, t, y| {
            let m = expm(k1, k2, t);
            for (i, e) in e0.iter().enumerate() {
                let expect = [
                    m[0][0] * e[0] + m[0][1] * e[1],
                    m[1][0] * e[0] + m[1][1] * e[1],
                ];
                let got = error(sys, y, i);
                worst = worst
                    .max((got[0] - expect[0]).abs())
                    .max((got[1] - expect[1]).abs());
            }
            Ok(())
        },
    )
    .unwrap();
    assert!(worst < 1e-8, "worst deviation from e^(Ãt) {worst:e}");
}

/// ob-05's eigenvalues for k_o1 = 3, k_o2 = 5 are −1.5 ± 1.66i. The summary's fitted decay
/// rate of ‖x̂ − x‖ and ‖ẑ − z‖ (envelope fit, both sub-systems) must lie in [1.3, 1.6]:
/// sub-system 2 is driven by h_i z̃₁ (ob-12) with the same eigenvalues, which adds a factor
/// t e^{−1.5t} whose log-slope over the fitted window is somewhat below 1.5.
#[test]
fn observer_errors_decay_at_the_ob05_rate() {
    let run = run::run_scenario(&Scenario::default()).unwrap();
    for a in &run.summary.agents {
        for name in ["x_observer", "z_observer"] {
            let e = &a.errors[name];
            let rate = e
                .decay_rate
                .unwrap_or_else(|| panic!("{} {name}: no exponential fit", a.id));
            assert!((1.3..=1.6).contains(&rate), "{} {name}: rate {rate}", a.id);
            assert!(e.converged);
        }
    }
}
