//! One follower listening to the leader, checked against an independent, flat
//! implementation of the paper's equations (its own state layout, its own RK4 loop).

use elsync::model::{generated, ModelParams, RobotParams};
use elsync::sim::run;
use elsync::sim::scenario::{AgentInitial, Initial, Scenario, ScenarioGraph};
use elsync::sim::x_map::{self, X2Map};

fn scenario() -> Scenario {
    Scenario {
        graph: ScenarioGraph::from_value(&serde_json::json!({"leader": 0, "followers": [1], "edges": [{"from": 0, "to": 1, "weight": 1.5}]})).unwrap(),
        horizon: 3.0,
        initial: Initial::Explicit {
            agents: [(
                "1".to_string(),
                AgentInitial {
                    q: [0.7, -1.2],
                    qd: [0.3, 0.1],
                    xhat: Some([0.2, -0.4]),
                    zhat: [0.1, 0.0],
                },
            )]
            .into_iter()
            .collect(),
        },
        ..Default::default()
    }
}

/// y = [q1, q2, qd1, qd2, xh1, xh2, zh1, zh2, P, P0]; the law written out for n = 1:
/// s = b(ẑ − z₀) + κ b(x − x₀), u = D⁻¹(k_c1(x̂ − x) − k_c2 s − k_c3 tanh(s/ε) − f(q, ẑ)).
fn flat_rhs(t: f64, y: &[f64; 10], m: &ModelParams, map: &X2Map, s: &Scenario) -> [f64; 10] {
    let g = &s.gains;
    let b = 1.5;
    let eps = 0.01;
    let (q, qd) = ([y[0], y[1]], [y[2], y[3]]);
    let x = [y[8] + generated::int_m12(q[1], &m.o), map.x2(q[1])];
    let l = s.leader.trajectory.eval(t);
    let x0 = [y[9] + generated::int_m12(l.q[1], &m.o), map.x2(l.q[1])];
    let z0 = generated::z_from_qd(l.q[1], &l.qd, &m.o);
    let zh = [y[6], y[7]];
    let xh = [y[4], y[5]];
    let sv = [0, 1].map(|k| b * (zh[k] - z0[k]) + g.kappa * b * (x[k] - x0[k]));
    let f = generated::f_vector(q[1], &zh, &m.o);
    let v = [0, 1]
        .map(|k| g.kc1 * (xh[k] - x[k]) - g.kc2 * sv[k] - g.kc3 * (sv[k] / eps).tanh() - f[k]);
    let di = generated::d_matrix_inv(q[1], &m.o);
    let u = [di[0] * v[0] + di[2] * v[1], di[1] * v[0] + di[3] * v[1]];
    let gr = generated::gravity(&q, &m.o, m.g);
    let qdd = generated::forward_dynamics(&q, &qd, &[u[0] + gr[0], u[1] + gr[1]], &m.o, m.g);
    let d = generated::d_matrix(q[1], &m.o);
    let delta = generated::delta(q[1], &m.o);
    let m11 = |q2: f64| generated::mass_matrix(q2, &m.o)[0];
    [
        qd[0],
        qd[1],
        qdd[0],
        qdd[1],
        -g.ko1 * (xh[0] - x[0]) + zh[0],
        -g.ko1 * (xh[1] - x[1]) + zh[1],
        -g.ko2 * (xh[0] - x[0]) + u[0],
        -g.ko2 * (xh[1] - x[1]) + delta * zh[0] * zh[0] + d[1] * u[0] + d[3] * u[1],
        m11(q[1]) * qd[0],
        m11(l.q[1]) * l.qd[0],
    ]
}

/// Same equations, different code: the final states agree to 1e-10 (both are RK4 with
/// dt = 1e-4 on the same ODE; only the order of floating-point operations differs, and the
/// loop is contracting, so rounding differences stay ~1e-13).
#[test]
fn one_follower_matches_an_independent_implementation() {
    let s = scenario();
    let m = RobotParams::paper().model().unwrap();
    let map = X2Map::new(&m);
    let run = run::run_scenario(&s).unwrap();
    let l0 = s.leader.trajectory.eval(0.0);
    let q = [0.7, -1.2];
    let mut y = [
        q[0],
        q[1],
        0.3,
        0.1,
        0.2,
        -0.4,
        0.1,
        0.0,
        x_map::path_from_rest(q, &m),
        x_map::path_from_rest(l0.q, &m),
    ];
    let dt = 1e-4;
    for k in 0..30000 {
        let t = k as f64 * dt;
        let k1 = flat_rhs(t, &y, &m, &map, &s);
        let a = |c: &[f64; 10], h: f64| std::array::from_fn::<f64, 10, _>(|j| y[j] + h * c[j]);
        let k2 = flat_rhs(t + dt / 2.0, &a(&k1, dt / 2.0), &m, &map, &s);
        let k3 = flat_rhs(t + dt / 2.0, &a(&k2, dt / 2.0), &m, &map, &s);
        let k4 = flat_rhs(t + dt, &a(&k3, dt), &m, &map, &s);
        y = std::array::from_fn(|j| y[j] + dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
    }
    for (j, (a, b)) in run.final_state.iter().zip(&y).enumerate() {
        assert!((a - b).abs() < 1e-10, "entry {j}: {a} vs {b}");
    }
    // The loop did something: the q₂ error (1.2 at t = 0) has at least halved by t = 3.
    let lq2 = 3.0_f64.sin();
    assert!((y[1] - lq2).abs() < 0.6, "q2 = {}, leader {}", y[1], lq2);
}
