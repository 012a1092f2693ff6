//! elsync's side of `scripts/bench` (see `benches/README.md`): times the library calls a
//! user would make and prints one JSON object on stdout. Not a test, not part of the CLI.
//!
//! ```text
//! bench scenario                         the built-in (paper's Section V) scenario
//! bench problem  SCENARIO                 the resolved closed loop for the Python peers
//! bench sim      SCENARIO INTEGRATOR REPS  integrate the continuous mode (INTEGRATOR: the
//!                                          scenario's `integrator` JSON with its `kind`),
//!                                          median wall time
//! bench gains    N SEED REPS GRAPH_OUT    every quantity of the gains crate (Lemma 2's P)
//! bench sdp      N SEED REPS GRAPH_OUT    the SDP for the optimal diagonal P
//! ```
//! Wall times exclude reading the scenario and building the closed loop, as the peers'
//! exclude building their right-hand sides.

use std::path::Path;
use std::time::Instant;

use elsync::sim::closed_loop::ClosedLoop;
use elsync::sim::run::integrate_continuous;
use elsync::sim::scenario::{Integrator, Scenario};
use elsync_gains::generate::spanning_tree_digraph;
use elsync_gains::matrices::GraphMatrices;
use elsync_gains::{eigopt, sdp, GraphAnalysis};
use serde_json::{json, Value};

/// In-degree of the benchmark digraphs (the gains issue's "about 5 in-edges per node").
const IN_DEGREE: usize = 5;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["scenario"] => serde_json::to_value(Scenario::default()).expect("serialises"),
        ["problem", scenario] => problem(&read_scenario(scenario)),
        ["sim", scenario, integrator, reps] => sim(
            &read_scenario(scenario),
            serde_json::from_str(integrator).unwrap_or_else(|e| usage(&format!("integrator: {e}"))),
            parse(reps),
        ),
        ["gains", n, seed, reps, graph_out] => {
            gains(parse(n), parse(seed), parse(reps), graph_out, false)
        }
        ["sdp", n, seed, reps, graph_out] => {
            gains(parse(n), parse(seed), parse(reps), graph_out, true)
        }
        _ => usage("unknown command"),
    };
    println!("{out}");
}

fn usage(why: &str) -> ! {
    eprintln!("bench: {why}; see the doc comment of toolkit/examples/bench.rs");
    std::process::exit(2)
}

fn parse<T: std::str::FromStr>(s: &str) -> T {
    s.parse()
        .unwrap_or_else(|_| usage(&format!("not a number: {s}")))
}

fn read_scenario(file: &str) -> Scenario {
    Scenario::read(Path::new(file)).unwrap_or_else(|e| usage(&e.to_string()))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The closed loop as the peers need it: initial ODE state (elsync's layout, see
/// `elsync::sim::closed_loop`), every arm's O and g, the in-edges, b_i, leader trajectory, gains.
fn problem(scenario: &Scenario) -> Value {
    let prepared = scenario.prepare().unwrap_or_else(|e| usage(&e.to_string()));
    let checked = prepared.checked();
    let sys = ClosedLoop::new(&prepared);
    let followers: Vec<Value> = (0..sys.len())
        .map(|i| {
            json!({
                "o": checked.models[i].o,
                "g": checked.models[i].g,
                "in_edges": checked.network.in_edges(i),
                "b": checked.network.leader_weight(i),
            })
        })
        .collect();
    json!({
        "y0": sys.agents.initial_state(&prepared),
        "horizon": scenario.horizon,
        "followers": followers,
        "leader": {"o": checked.leader_model.o, "g": checked.leader_model.g,
                   "trajectory": scenario.leader.trajectory},
        "gains": scenario.gains,
        "switching": scenario.switching,
        "stride": elsync::sim::layout::STRIDE,
    })
}

fn sim(scenario: &Scenario, integrator: Integrator, reps: usize) -> Value {
    let prepared = scenario.prepare().unwrap_or_else(|e| usage(&e.to_string()));
    let mut times = Vec::with_capacity(reps);
    let mut last = None;
    for _ in 0..reps.max(1) {
        let mut sys = ClosedLoop::new(&prepared);
        let mut y = sys.agents.initial_state(&prepared);
        let start = Instant::now();
        let stats =
            integrate_continuous(&mut sys, &mut y, scenario.horizon, integrator, |_, _, _| {
                Ok(())
            })
            .unwrap_or_else(|e| {
                eprintln!("bench: {e}");
                std::process::exit(1)
            });
        times.push(start.elapsed().as_secs_f64());
        last = Some((stats, y));
    }
    let (stats, y) = last.expect("at least one repetition");
    json!({
        "median_s": median(times.clone()), "times_s": times,
        "rhs_evaluations": stats.rhs_evaluations, "steps": stats.steps,
        "jacobian_evaluations": stats.jacobian_evaluations,
        "factorisations": stats.factorisations,
        "final_state": y,
    })
}

fn gains(n: usize, seed: u64, reps: usize, graph_out: &str, sdp_only: bool) -> Value {
    let topology = spanning_tree_digraph(n, IN_DEGREE, seed);
    std::fs::write(
        graph_out,
        serde_json::to_string(&topology).expect("serialises"),
    )
    .unwrap_or_else(|e| usage(&format!("{graph_out}: {e}")));
    let graph = topology
        .validate()
        .unwrap_or_else(|e| usage(&e.to_string()));
    let mut times = Vec::with_capacity(reps);
    let mut result = Value::Null;
    for _ in 0..reps.max(1) {
        let start = Instant::now();
        result = if sdp_only {
            let m = GraphMatrices::new(&graph);
            let h = m.h().unwrap_or_else(|e| fail(&e));
            let y = m.left_h().unwrap_or_else(|e| fail(&e));
            let warm: Vec<f64> = y.iter().zip(&h).map(|(y, h)| y / h).collect();
            let s = sdp::optimal_p(&m, eigopt::floor(&h, &warm)).unwrap_or_else(|e| fail(&e));
            json!({"t": s.t_solver, "iterations": s.iterations, "epsilon": s.epsilon})
        } else {
            let a = GraphAnalysis::new(&graph, false).unwrap_or_else(|e| fail(&e));
            json!({
                "h_min": a.h.iter().copied().fold(f64::INFINITY, f64::min),
                "h_max": a.h.iter().copied().fold(0.0, f64::max),
                "lambda_max_p": a.lemma2.lambda_max_p,
                "lambda_min_q": a.lemma2.lambda_min_q,
                "sigma_max": a.sigma_max,
            })
        };
        times.push(start.elapsed().as_secs_f64());
    }
    json!({"median_s": median(times.clone()), "times_s": times, "result": result})
}

fn fail(e: &elsync_gains::ComputeError) -> ! {
    eprintln!("bench: {e}");
    std::process::exit(1)
}
