//! The heterogeneous design's local position loop (`"position_loop": "local"`,
//! `docs/heterogeneous_design.md` §6, hd-10…hd-12): each follower's law and correction rate
//! see one sender, its virtual leader (its own estimate η_i of the leader with P̂₀ᵢ, b = 1);
//! the leader observer (hd-02) still runs on the graph.
//!
//! Checked here: with an exact estimate the local law is the graph law of one follower pinned
//! to the leader; the local loop reads only the neighbours' η_j; on a directed ring of 30
//! followers with differing arms the local loop converges in 20 s where the graph loop does
//! not; the sampled mode runs it; bad input names the field; and the seeded random cases of
//! `sim_heterogeneous.rs` (8 by default, all 50 in the `#[ignore]`d `*_full` test, run by
//! `scripts/design-evidence heterogeneous-local`, which commits its printed figures to
//! `reports/heterogeneous/local_random_cases.txt`).

mod common;

use std::collections::BTreeMap;

use common::random_case::{
    paper_example, paper_example_differing_arms, position_tails, varied_arm,
};
use elsync::model::RobotParams;
use elsync::sim::agents::Agents;
use elsync::sim::controller::{ControllerState, Message, NeighbourMessages, Tracking};
use elsync::sim::correction::{Auto, Design, GammaSpec, PositionLoop};
use elsync::sim::exosystem::leader_state;
use elsync::sim::measurement::Measurement;
use elsync::sim::observer::ObserverState;
use elsync::sim::run;
use elsync::sim::scenario::{Mode, Scenario, ScenarioGraph};
use rand::SeedableRng;

/// The heterogeneous design (γ auto, saturation 0.5 rad) with `position_loop` and μ.
fn design(position_loop: PositionLoop, mu: GammaSpec) -> Design {
    Design::Heterogeneous {
        gamma: GammaSpec::Auto(Auto::Auto),
        mu,
        beta: None,
        saturation: Some(0.5),
        ko3: None,
        position_loop,
    }
}

fn local(mu: f64) -> Design {
    design(PositionLoop::Local, GammaSpec::Value(mu))
}

fn graph_loop() -> Design {
    design(PositionLoop::Graph, GammaSpec::Auto(Auto::Auto))
}

fn worst(v: &[f64]) -> f64 {
    v.iter().copied().fold(0.0, f64::max)
}

/// `n` followers with the given edges (weight 1) and arms within ±25 % of the paper's per
/// parameter (seed 5); the paper's gains with k_c2 = 40, tanh ε = 0.01, DoPri5, `horizon`.
fn network(n: usize, edges: &[(usize, usize)], design: Design, horizon: f64) -> Scenario {
    let graph = ScenarioGraph::from_value(&serde_json::json!({
        "leader": "0",
        "followers": (1..=n).map(|k| k.to_string()).collect::<Vec<_>>(),
        "edges": edges.iter().map(|&(f, t)| serde_json::json!(
            {"from": f.to_string(), "to": t.to_string(), "weight": 1.0})).collect::<Vec<_>>(),
    }))
    .unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let robots: BTreeMap<String, RobotParams> = (1..=n)
        .map(|k| {
            let arm = varied_arm(&mut rng, &RobotParams::paper(), 0.25);
            (k.to_string(), arm)
        })
        .collect();
    Scenario {
        graph,
        robots,
        horizon,
        ..paper_example(design)
    }
}

/// The pinned directed ring leader → 1, i → i + 1, n → 1.
fn ring(n: usize, design: Design, horizon: f64) -> Scenario {
    let edges: Vec<(usize, usize)> = [(0, 1)]
        .into_iter()
        .chain((1..=n).map(|k| (k, k % n + 1)))
        .collect();
    network(n, &edges, design, horizon)
}

fn relative_diff(a: &[f64; 2], b: &[f64; 2]) -> f64 {
    (0..2)
        .map(|k| (a[k] - b[k]).abs() / (1.0 + a[k].abs().max(b[k].abs())))
        .fold(0.0, f64::max)
}

/// hd-12 with an exact estimate: on the one-follower graph pinned to the leader (b = 1), a
/// follower whose η_i = η₀(t) and P̂₀ᵢ = P₀ computes with the local loop the same ẇ_i, σ̇_i,
/// ẅ_ff, u_i, τ_i, observer rate and η̇_i as with the graph loop reading the leader's real
/// message, at seeded random states and times (within 1e-12 relative: the virtual leader's
/// message is the follower crate's evaluation of the leader's x₀, z₀, the real one the
/// simulator's). So the consensus q_i ≡ q₀ is a solution of the local loop for every O_i
/// whenever it is one of the graph loop (hd-03).
#[test]
fn with_an_exact_estimate_the_local_law_is_the_one_follower_graph_law() {
    let one = |d| network(1, &[(0, 1)], d, 1.0).prepare().unwrap();
    let (local, graph) = (
        Agents::new(&one(local(3.0))),
        Agents::new(&one(graph_loop())),
    );
    let leader = &graph.leader;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    use rand::Rng;
    let mut draw = |s: f64| rng.random_range(-s..s);
    for _ in 0..50 {
        let t = draw(10.0).abs();
        let p0 = draw(3.0);
        let state = ControllerState {
            observer: ObserverState {
                xhat: [draw(2.0), draw(2.0)],
                zhat: [draw(2.0), draw(2.0)],
            },
            correction: [draw(1.0), draw(1.0)],
            tracking: Tracking {
                sigma: [draw(0.1), draw(0.1)],
                eta: leader_state(&leader.trajectory, t),
                leader_path: p0,
                ..Tracking::default()
            },
        };
        let meas = Measurement {
            q: [draw(3.0), draw(3.0)],
            path: draw(3.0),
        };
        let message = local.leader_message(t, &leader.state(t, p0));
        let inbox = NeighbourMessages {
            leader: Some((1.0, &message)),
            edges: &[],
            messages: &[],
        };
        let run = |agents: &Agents| {
            let c = &agents.controllers[0];
            let sensed = c.sense(&meas);
            let rate = c.correction_rate(&state, &sensed, &inbox);
            (rate, c.output(&state, &sensed, &rate, &inbox))
        };
        let ((lr, lo), (gr, go)) = (run(&local), run(&graph));
        let pairs = [
            (lr.w, gr.w),
            (lr.sigma, gr.sigma),
            (lr.feedforward_rate, gr.feedforward_rate),
            (lo.u, go.u),
            (lo.tau, go.tau),
            (lo.observer_rate.xhat, go.observer_rate.xhat),
            (lo.observer_rate.zhat, go.observer_rate.zhat),
        ];
        for (k, (a, b)) in pairs.iter().enumerate() {
            assert!(
                relative_diff(a, b) <= 1e-12,
                "t = {t}, quantity {k}: {a:?} {b:?}"
            );
        }
        assert_eq!(lo.eta_rate, go.eta_rate);
        let expected = elsync::sim::x_map::m11(leader.trajectory.eval(t).q[1], &leader.model)
            * leader.trajectory.eval(t).qd[0];
        let got = lo.leader_path_rate;
        assert!(
            (got - expected).abs() <= 1e-12 * (1.0 + expected.abs()),
            "{got} {expected}"
        );
    }
}

/// Output feedback in the local loop: the law and the correction rate read no neighbour's
/// x', ẑ' or q (changing them changes nothing), the leader observer reads their η_j (changing
/// one changes η̇_i and nothing of the law); the signatures are those of
/// `the_design_takes_only_measurements_own_state_and_messages` (`sim_heterogeneous.rs`).
#[test]
fn the_local_loop_reads_only_the_neighbours_eta() {
    let s = ring(3, local(20.0), 1.0).prepare().unwrap();
    let agents = Agents::new(&s);
    let c = &agents.controllers[1];
    let state = ControllerState {
        observer: ObserverState {
            xhat: [0.3, -0.2],
            zhat: [0.1, 0.4],
        },
        correction: [0.05, -0.02],
        tracking: Tracking {
            eta: leader_state(&agents.leader.trajectory, 0.7),
            leader_path: 0.9,
            ..Tracking::default()
        },
    };
    let sensed = c.sense(&Measurement {
        q: [1.1, -0.4],
        path: 0.8,
    });
    let leader = Message::new([0.0; 2], [0.0; 2], [0.0; 2]);
    let outputs = |messages: &[Message]| {
        let inbox = agents.inbox(1, &leader, messages);
        let rate = c.correction_rate(&state, &sensed, &inbox);
        (rate, c.output(&state, &sensed, &rate, &inbox))
    };
    let mut messages = vec![Message::new([0.2, 0.1], [0.3, -0.1], [0.5, 0.2]); 3];
    messages[0].eta = leader_state(&agents.leader.trajectory, 0.6);
    let (rate, out) = outputs(&messages);
    let mut other = messages.clone();
    other[0].x = [5.0, -3.0];
    other[0].zhat = [7.0, 2.0];
    other[0].q = [-2.0, 1.5];
    let (other_rate, other_out) = outputs(&other);
    assert_eq!(rate, other_rate);
    assert_eq!(out, other_out);
    other[0].eta[0] += 1.0;
    let (eta_rate, eta_out) = outputs(&other);
    assert_eq!(eta_rate, rate);
    assert_eq!((eta_out.u, eta_out.tau), (out.u, out.tau));
    assert_ne!(eta_out.eta_rate, out.eta_rate);
}

/// On a pinned directed ring of 30 followers with arms within ±25 % (seed 5), 20 s: the graph
/// loop's position consensus travels hop by hop at rate ≈ γ (γ min Re λ(L+B) = 7.4 × 0.0232
/// ≈ 0.17/s) and no follower ends within 2e-2 rad (measured worst tail 6.8 rad); the local loop
/// at μ = 20 (μ min Re λ(L+B) = 0.46/s, the leader observer's slowest rate) brings every
/// follower within 2e-2 rad over the summary's tail window, the last 2 s (measured worst
/// 1.3e-2 rad: the tanh layer's floor, ε = 0.01).
#[test]
fn on_a_ring_the_local_loop_converges_where_the_graph_loop_does_not() {
    let tails = |d| position_tails(&run::run_scenario(&ring(30, d, 20.0)).unwrap());
    let (graph, local) = (tails(graph_loop()), tails(local(20.0)));
    println!(
        "ring of 30, 20 s: graph loop worst tail {:.3e}, local loop (μ = 20) worst {:.3e}",
        worst(&graph),
        worst(&local)
    );
    assert!(graph.iter().all(|&t| t > 2e-2), "{graph:?}");
    assert!(worst(&local) <= 2e-2, "{local:?}");
}

/// The sampled mode runs the local loop (the follower crate's `step` phases, P̂₀ by the
/// trapezoidal increment along η_i): on the paper's example (its graph) with every arm within
/// ±25 % (seed 7, the arms of `sim_heterogeneous.rs`'s sampled test), 15 s, h = 1e-3 s, every
/// tail below 0.1 rad, the bound of the graph loop's sampled test on the same arms.
#[test]
fn sampled_mode_runs_the_local_loop() {
    let s = Scenario {
        horizon: 15.0,
        mode: Mode::Sampled {
            h: 1e-3,
            dt: 1e-4,
            noise_std: 0.0,
            quantum: 0.0,
            seed: 0,
        },
        ..paper_example_differing_arms(local(20.0))
    };
    let tails = position_tails(&run::run_scenario(&s).unwrap());
    println!("sampled local loop, paper example, arms ±25 %: tails {tails:?}");
    assert!(worst(&tails) < 0.1, "{tails:?}");
}

/// Bad input names the field: an unknown value of `design.position_loop`, the field on a
/// design without a leader observer, μ "auto" with the local loop, and `auto` or
/// `bdf_sparse` (no analytic Jacobian of the virtual leader).
#[test]
fn bad_local_loop_input_names_the_field() {
    let prepare = |json: &str| {
        serde_json::from_str::<Scenario>(json)
            .map_err(|e| e.to_string())
            .and_then(|s| s.prepare().map(|_| ()).map_err(|e| e.to_string()))
    };
    let het = r#""kind": "heterogeneous", "gamma": "auto""#;
    let cases = [
        (
            format!(r#"{{"design": {{{het}, "mu": 5, "position_loop": "ring"}}}}"#),
            "unknown variant `ring`, expected `graph` or `local`",
        ),
        (
            r#"{"design": {"kind": "repaired", "gamma": "auto", "position_loop": "local"}}"#
                .to_string(),
            "position_loop",
        ),
        (
            format!(
                r#"{{"design": {{{het}, "mu": "auto", "position_loop": "local"}}, "mode": {{"kind": "continuous", "integrator": {{"kind": "dopri5", "rtol": 1e-6, "atol": 1e-8}}}}}}"#
            ),
            "`design.mu`",
        ),
        (
            format!(
                r#"{{"design": {{{het}, "mu": 5, "position_loop": "local"}}, "mode": {{"kind": "continuous", "integrator": {{"kind": "auto", "rtol": 1e-6, "atol": 1e-8}}}}}}"#
            ),
            "`design.position_loop`",
        ),
        (
            format!(
                r#"{{"design": {{{het}, "mu": 5, "position_loop": "local"}}, "mode": {{"kind": "continuous", "integrator": {{"kind": "bdf_sparse", "rtol": 1e-6, "atol": 1e-8}}}}}}"#
            ),
            "`design.position_loop`",
        ),
    ];
    for (json, field) in cases {
        let message = prepare(&json).unwrap_err();
        assert!(message.contains(field), "{field}: {message}");
    }
    let fine = format!(
        r#"{{"design": {{{het}, "mu": 5, "position_loop": "local"}}, "mode": {{"kind": "continuous", "integrator": {{"kind": "dopri5", "rtol": 1e-6, "atol": 1e-8}}}}}}"#
    );
    assert_eq!(prepare(&fine), Ok(()));
}

/// Random case 2000 + k of `sim_heterogeneous.rs` (arms within ±25 % per parameter, a random
/// digraph of 3–10 followers satisfying Assumption 2, random q(0), q̇(0), k_c2 = 40,
/// ε = 0.01, 30 s) with `design`.
fn random_case(k: u64, design: Design) -> Scenario {
    Scenario {
        horizon: 30.0,
        ..common::random_case::random_case(2000 + k, Some(0.25), design)
    }
}

/// The worst follower's position tail of random case k with the local loop at μ = 20.
fn local_case_tail(k: u64) -> f64 {
    worst(&position_tails(
        &run::run_scenario(&random_case(k, local(20.0))).unwrap(),
    ))
}

/// `cases` seeded random cases with the local loop at μ = 20: every follower's tail ≤ 2e-2
/// rad except the pinned [`KNOWN_ABOVE`]; each case above is printed with its measured cause
/// (its graph's min Re λ(L+B) and depth max h, its tail with ε halved, over 60 s, and with the
/// graph loop).
fn local_loop_random_cases(cases: u64) {
    let tails = common::random_case::on_two_threads(cases, local_case_tail);
    let above: Vec<u64> = (0..cases).filter(|&k| tails[k as usize] > 2e-2).collect();
    println!(
        "local position loop (μ = 20), arms ±25 %: {cases} cases (seeds 2000..{}), {} with every tail ≤ 2e-2, above: {above:?}, worst tail {}, tails {tails:?}",
        2000 + cases - 1,
        cases as usize - above.len(),
        worst(&tails),
    );
    for &k in &above {
        let tail_of = |s: Scenario| worst(&position_tails(&run::run_scenario(&s).unwrap()));
        let base = random_case(k, local(20.0));
        let m =
            elsync_gains::matrices::GraphMatrices::new(&base.prepare().unwrap().checked().graph);
        let min_re = elsync_gains::repair::outer_spectrum(&m).unwrap().min_re;
        let max_h = m.h().unwrap().iter().copied().fold(0.0, f64::max);
        let half_eps = Scenario {
            switching: elsync::sim::controller::Switching::Tanh { epsilon: 0.005 },
            ..base.clone()
        };
        let longer = Scenario {
            horizon: 60.0,
            ..base.clone()
        };
        println!(
            "local position loop case above 2e-2: seed {}: tail {}, min Re λ(L+B) {min_re:.4}, max h {max_h:.2}, with ε = 0.005: {}, over 60 s: {}, graph loop: {}",
            2000 + k,
            tails[k as usize],
            tail_of(half_eps),
            tail_of(longer),
            tail_of(random_case(k, graph_loop())),
        );
    }
    let known: Vec<u64> = KNOWN_ABOVE.iter().copied().filter(|&k| k < cases).collect();
    assert_eq!(above, known, "{tails:?}");
}

/// Cases above 2e-2 rad with the local loop, pinned so that a change is noticed.
const KNOWN_ABOVE: &[u64] = &[];

/// The first 8 random cases (seeds 2000–2007).
#[test]
fn random_cases_converge_with_the_local_loop() {
    local_loop_random_cases(8);
}

/// All 50 random cases (`scripts/design-evidence heterogeneous-local`).
#[test]
#[ignore = "the full evidence, 50 runs: scripts/design-evidence heterogeneous-local"]
fn random_cases_converge_with_the_local_loop_full() {
    local_loop_random_cases(50);
}

/// The default position loop written out (`"position_loop": "graph"`) is the scenario without
/// the key, through the strict parser the CLI, the sweeps and the bindings use (it is not
/// written back, so the shape check must not take it for an unknown field).
#[test]
fn the_default_position_loop_may_be_written_out() {
    let het = r#""kind": "heterogeneous", "gamma": "auto", "mu": 5"#;
    let parse = |json: String| Scenario::parse(&json, std::path::Path::new("s.json"));
    let written = parse(format!(
        r#"{{"design": {{{het}, "position_loop": "graph"}}}}"#
    ))
    .unwrap();
    let left_out = parse(format!(r#"{{"design": {{{het}}}}}"#)).unwrap();
    assert_eq!(written, left_out);
    let paper = parse(r#"{"design": {"kind": "paper", "position_loop": "graph"}}"#.into());
    assert!(paper
        .unwrap_err()
        .to_string()
        .contains("design.position_loop"));
}
