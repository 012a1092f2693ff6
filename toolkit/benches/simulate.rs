//! Criterion benchmarks of the simulator. Run with
//! `cargo bench -p elsync --bench simulate`. Throughput is reported in agent-steps
//! (followers × integrator steps) per second.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use elsync::integrate::Stats;
use elsync::integrate::Tolerances;
use elsync::sim::closed_loop::ClosedLoop;
use elsync::sim::run;
use elsync::sim::scenario::{Integrator, Scenario, ScenarioGraph};

/// Integrates `scenario` without recording; returns (final state, integrator work).
fn integrate(scenario: &Scenario, integrator: Integrator) -> (Vec<f64>, Stats) {
    let prepared = scenario.prepare().unwrap();
    let mut sys = ClosedLoop::new(&prepared);
    let mut y = sys.agents.initial_state(&prepared);
    let stats =
        run::integrate_continuous(&mut sys, &mut y, scenario.horizon, integrator, |_, _, _| {
            Ok(())
        })
        .unwrap();
    (y, stats)
}

/// A stiff integrator kind from its tolerances.
type MakeIntegrator = fn(Tolerances) -> Integrator;

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The paper's scenario (4 followers, 20 s, tanh): RK4 with dt = 1e-4, and DoPri5 at the
/// loosest tolerance whose final state is within 1e-8 of a tight reference (RK4, dt = 2.5e-5).
fn paper(c: &mut Criterion) {
    let scenario = Scenario::default();
    let mut g = c.benchmark_group("paper_20s");
    g.sample_size(10);
    g.throughput(Throughput::Elements(4 * 200_000));
    g.bench_function("rk4_dt1e-4", |b| {
        b.iter(|| integrate(&scenario, Integrator::Rk4 { dt: 1e-4 }))
    });
    let (reference, _) = integrate(&scenario, Integrator::Rk4 { dt: 2.5e-5 });
    for tol in [1e-9, 1e-10, 1e-11] {
        let integrator = Integrator::Dopri5(Tolerances {
            rtol: tol,
            atol: tol,
            max_steps: 10_000_000,
        });
        let (y, Stats { steps, .. }) = integrate(&scenario, integrator);
        eprintln!(
            "dopri5 tol {tol:e}: {steps} steps, final-state error {:e}",
            max_diff(&y, &reference)
        );
        g.throughput(Throughput::Elements(4 * steps as u64));
        g.bench_with_input(BenchmarkId::new("dopri5", tol), &integrator, |b, i| {
            b.iter(|| integrate(&scenario, *i))
        });
    }
    g.finish();
}

/// The same scenario with diffsol's stiff BDF and ESDIRK3(4) (finite-difference Jacobian) at
/// the tolerances around the loosest reaching a final-state error ≤ 1e-8 against DoPri5 at
/// rtol = atol = 1e-13 (the reference of benches/run.py): measured, BDF 1.0e-8 at 1e-12 and
/// 6.4e-9 at 5e-13 (38,000 RHS evaluations); ESDIRK3(4) 2.0e-8 and 1.2e-8. Throughput is
/// agent-RHS-evaluations.
fn paper_stiff(c: &mut Criterion) {
    let scenario = Scenario::default();
    let mut g = c.benchmark_group("paper_20s_stiff");
    g.sample_size(10);
    let (reference, _) = integrate(&scenario, Integrator::Dopri5(tolerances(1e-13)));
    let methods: [(&str, MakeIntegrator); 2] =
        [("bdf", Integrator::Bdf), ("esdirk34", Integrator::Esdirk34)];
    for (name, make) in methods {
        for tol in STIFF_TOLERANCES {
            let integrator = make(tolerances(tol));
            let (y, stats) = integrate(&scenario, integrator);
            eprintln!(
                "{name} tol {tol:e}: {} steps, {} rejected, {} RHS evaluations, final-state error {:e}",
                stats.steps,
                stats.rejected,
                stats.rhs_evaluations,
                max_diff(&y, &reference)
            );
            g.throughput(Throughput::Elements(4 * stats.rhs_evaluations as u64));
            g.bench_with_input(BenchmarkId::new(name, tol), &integrator, |b, i| {
                b.iter(|| integrate(&scenario, *i))
            });
        }
    }
    g.finish();
}

/// Tolerances of the stiff entries (see `paper_stiff`).
const STIFF_TOLERANCES: [f64; 2] = [1e-12, 5e-13];

fn tolerances(tol: f64) -> Tolerances {
    Tolerances {
        rtol: tol,
        atol: tol,
        max_steps: 10_000_000,
    }
}

/// A directed ring of 10,000 followers (leader → 1, i → i+1, n → 1), 1 s, RK4 dt = 1e-3.
fn ring(c: &mut Criterion) {
    let n = 10_000;
    let mut edges = vec![serde_json::json!({"from": 0, "to": 1})];
    edges.extend((1..=n).map(|i| serde_json::json!({"from": i, "to": i % n + 1})));
    let scenario = Scenario {
        graph: ScenarioGraph::from_value(&serde_json::json!({"leader": 0, "followers": (1..=n).collect::<Vec<_>>(), "edges": edges})).unwrap(),
        horizon: 1.0,
        ..Default::default()
    };
    let mut g = c.benchmark_group("ring_10000_1s");
    g.sample_size(10);
    g.throughput(Throughput::Elements(n as u64 * 1000));
    g.bench_function("rk4_dt1e-3", |b| {
        b.iter(|| integrate(&scenario, Integrator::Rk4 { dt: 1e-3 }))
    });
    g.finish();
}

criterion_group!(benches, paper, paper_stiff, ring);
criterion_main!(benches);
