//! Seeded random closed-loop cases for the designs' evidence (`sim_repair.rs`,
//! `sim_heterogeneous.rs`): a random digraph satisfying Assumption 2, random initial states,
//! and arms that are identical or differ per physical parameter.

use std::collections::BTreeMap;

use elsync::integrate::Tolerances;
use elsync::model::RobotParams;
use elsync::sim::correction::Design;
use elsync::sim::run::Run;
use elsync::sim::scenario::{AgentInitial, Initial, Integrator, Mode, Scenario, ScenarioGraph};
use elsync_gains::Gains;
use rand::{Rng, SeedableRng};

/// DoPri5 at rtol 1e-6: the closed loop's error control (the tail errors are ~1e-2, far above
/// the integration error).
pub fn dopri5() -> Mode {
    Mode::Continuous {
        integrator: Integrator::Dopri5(Tolerances {
            rtol: 1e-6,
            atol: 1e-8,
            max_steps: 10_000_000,
        }),
    }
}

/// The paper's example with k_c2 = 40, tanh ε = 0.01 (the default), 30 s, DoPri5.
pub fn paper_example(design: Design) -> Scenario {
    Scenario {
        gains: Gains {
            kc2: 40.0,
            ..Gains::default()
        },
        horizon: 30.0,
        design,
        mode: dopri5(),
        ..Default::default()
    }
}

/// The paper's example (its graph, leader, k_c2 = 40, tanh ε = 0.01, 30 s) with every
/// follower's arm drawn within ±25 % of the paper's per parameter (seed 7).
pub fn paper_example_differing_arms(design: Design) -> Scenario {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let robots = ["1", "2", "3", "4"]
        .map(|id| {
            (
                id.to_string(),
                varied_arm(&mut rng, &RobotParams::paper(), 0.25),
            )
        })
        .into();
    Scenario {
        robots,
        ..paper_example(design)
    }
}

/// Per follower, max over the last tenth of ‖q_i − q₀‖ (rad).
pub fn position_tails(r: &Run) -> Vec<f64> {
    r.summary
        .agents
        .iter()
        .map(|a| a.errors["position"].tail_max)
        .collect()
}

/// The paper's arm with each of m1, m2, l1, l2, lc1, lc2, J1, J2 multiplied by a factor drawn
/// from U[1 − spread, 1 + spread] (g kept).
pub fn varied_arm(rng: &mut impl Rng, base: &RobotParams, spread: f64) -> RobotParams {
    base.scaled(&std::array::from_fn(|_| {
        rng.random_range(1.0 - spread..1.0 + spread)
    }))
}

/// A seeded random case: `n` followers (3–10), a random spanning tree from the leader plus
/// extra edges (probability 0.15), q(0) ∈ U[−π, π]², q̇(0) ∈ U[−1, 1]², x̂(0) = ẑ(0) = 0;
/// arms identical (`spread` = None) or each physical parameter within ±spread of the paper's
/// arm per follower (the leader keeps the paper's arm); k_c2 = 40, tanh ε = 0.01, DoPri5.
pub fn random_case(seed: u64, spread: Option<f64>, design: Design) -> Scenario {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let n = rng.random_range(3..=10usize);
    let mut edges = Vec::new();
    for k in 1..=n {
        let parent = rng.random_range(0..k);
        edges.push((parent, k));
    }
    for from in 1..=n {
        for to in 1..=n {
            if from != to && !edges.contains(&(from, to)) && rng.random_bool(0.15) {
                edges.push((from, to));
            }
        }
    }
    let graph = ScenarioGraph::from_value(&serde_json::json!({
        "leader": "0",
        "followers": (1..=n).map(|k| k.to_string()).collect::<Vec<_>>(),
        "edges": edges.iter().map(|&(f, t)| serde_json::json!(
            {"from": f.to_string(), "to": t.to_string(), "weight": 1.0})).collect::<Vec<_>>(),
    }))
    .unwrap();
    let pi = std::f64::consts::PI;
    let mut agents = BTreeMap::new();
    let mut robots = BTreeMap::new();
    for k in 1..=n {
        let q = [rng.random_range(-pi..pi), rng.random_range(-pi..pi)];
        let qd = [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
        let initial = AgentInitial {
            q,
            qd,
            xhat: Some([0.0; 2]),
            zhat: [0.0; 2],
        };
        agents.insert(k.to_string(), initial);
        if let Some(spread) = spread {
            robots.insert(
                k.to_string(),
                varied_arm(&mut rng, &RobotParams::paper(), spread),
            );
        }
    }
    Scenario {
        graph,
        robots,
        initial: Initial::Explicit { agents },
        gains: Gains {
            kc2: 40.0,
            ..Gains::default()
        },
        design,
        mode: dopri5(),
        ..Default::default()
    }
}

/// `run(k)` for the cases k = 0..`cases` on two threads (even k on this one, odd on another),
/// the results in case order.
pub fn on_two_threads<T: Copy + Send + 'static>(
    cases: u64,
    run: impl Fn(u64) -> T + Copy + Send + 'static,
) -> Vec<T> {
    let (even, odd): (Vec<u64>, Vec<u64>) = (0..cases).partition(|k| k % 2 == 0);
    let other = std::thread::spawn(move || odd.into_iter().map(run).collect::<Vec<_>>());
    let even: Vec<T> = even.into_iter().map(run).collect();
    let odd = other.join().unwrap();
    (0..cases as usize)
        .map(|k| if k % 2 == 0 { even[k / 2] } else { odd[k / 2] })
        .collect()
}
