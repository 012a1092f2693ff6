//! Criterion benchmark of the closed loop's analytic Jacobian: one assembled
//! Jacobian (`LoopJacobian::triplets`) against one `ClosedLoop::rhs`, on the paper's scenario
//! (4 followers, paper design, tanh) and on directed rings of 20 and 1,000 followers with the
//! repaired design, and on the ring of 1,000 with the heterogeneous design (arms ±25 %), where
//! the feed-forward's central differences (`tracking::feedforward_jacobian`, once per
//! follower and evaluation) are timed alone too. Run with
//! `cargo bench -p elsync --bench jacobian`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use elsync::integrate::OdeSystem;
use elsync::model::RobotParams;
use elsync::sim::closed_loop::ClosedLoop;
use elsync::sim::correction::{Auto, Design, GammaSpec, PositionLoop};
use elsync::sim::jacobian::{tracking, LoopJacobian};
use elsync::sim::scenario::{Scenario, ScenarioGraph};

/// A directed ring 1 → 2 → … → n → 1, the leader pinning follower 1, the repaired design.
fn ring(n: usize) -> Scenario {
    ring_with(
        n,
        Design::Repaired {
            gamma: GammaSpec::Auto(Auto::Auto),
            saturation: Some(0.5),
        },
    )
}

/// The ring of [`ring`] with the heterogeneous design and every arm's parameters scaled by
/// factors in [0.75, 1.25] (a fixed low-discrepancy sequence, no random source needed).
fn heterogeneous_ring(n: usize) -> Scenario {
    let design = Design::Heterogeneous {
        gamma: GammaSpec::Auto(Auto::Auto),
        mu: GammaSpec::Auto(Auto::Auto),
        beta: None,
        saturation: Some(0.5),
        ko3: None,
        position_loop: PositionLoop::Graph,
    };
    let robots = (1..=n)
        .map(|k| {
            let factor = |p: usize| 0.75 + 0.5 * ((k * 8 + p) as f64 * 0.618_034).fract();
            (
                k.to_string(),
                RobotParams::paper().scaled(&std::array::from_fn(factor)),
            )
        })
        .collect();
    Scenario {
        robots,
        ..ring_with(n, design)
    }
}

/// A directed ring with `design`.
fn ring_with(n: usize, design: Design) -> Scenario {
    let ids: Vec<String> = (1..=n).map(|k| k.to_string()).collect();
    let mut edges = vec![serde_json::json!({"from": "0", "to": "1", "weight": 1.0})];
    for k in 0..n {
        edges.push(serde_json::json!({"from": ids[k], "to": ids[(k + 1) % n], "weight": 1.0}));
    }
    Scenario {
        graph: ScenarioGraph::from_value(
            &serde_json::json!({"leader": "0", "followers": ids, "edges": edges}),
        )
        .unwrap(),
        design,
        ..Default::default()
    }
}

fn jacobian(c: &mut Criterion) {
    let mut g = c.benchmark_group("jacobian");
    for (name, scenario) in [
        ("paper_4", Scenario::default()),
        ("ring_20_repaired", ring(20)),
        ("ring_1000_repaired", ring(1000)),
        ("ring_1000_heterogeneous", heterogeneous_ring(1000)),
    ] {
        let prepared = scenario.prepare().unwrap();
        let mut sys = ClosedLoop::new(&prepared);
        let y = sys.agents.initial_state(&prepared);
        let mut dy = vec![0.0; sys.dim()];
        let mut jac = LoopJacobian::new(&sys.agents);
        let mut entries = Vec::new();
        jac.triplets(&sys.agents, 0.5, &y, &mut entries);
        eprintln!("{name}: dim {}, {} triplets", sys.dim(), entries.len());
        g.bench_function(BenchmarkId::new("rhs", name), |b| {
            b.iter(|| sys.rhs(0.5, &y, &mut dy))
        });
        g.bench_function(BenchmarkId::new("jacobian_triplets", name), |b| {
            b.iter(|| jac.triplets(&sys.agents, 0.5, &y, &mut entries))
        });
        if let Some(h) = sys.agents.controllers[0].tracking() {
            let (controllers, eta) = (&sys.agents.controllers, [0.5; elsync_follower::MAX_STATES]);
            g.bench_function(BenchmarkId::new("feedforward_differences", name), |b| {
                b.iter(|| {
                    controllers
                        .iter()
                        .map(|c| tracking::feedforward_jacobian(h, &c.model().o, &eta)[0][0])
                        .sum::<f64>()
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, jacobian);
criterion_main!(benches);
