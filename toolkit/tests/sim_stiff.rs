//! The sparse stiff integrator: diffsol's BDF on a [`SparseJacobian`] with faer's
//! sparse LU, the closed loop's Jacobian pattern from the graph (checked by coloured finite
//! differences), its analytic values against coloured ones in a whole run, and
//! `"kind": "auto"`.

use elsync::integrate::auto::{self, Choice};
use elsync::integrate::colouring::ColouredDifference;
use elsync::integrate::implicit::{self, Method, BDF_JACOBIAN_STEPS};
use elsync::integrate::jacobian::{Pattern, SparseJacobian};
use elsync::integrate::{dop853, dopri5, sparse_bdf, OdeSystem, Stats, Tolerances};
use elsync::sim::closed_loop::ClosedLoop;
use elsync::sim::correction::{Auto, Design, GammaSpec};
use elsync::sim::run;
use elsync::sim::scenario::{Integrator, Mode, Scenario, ScenarioGraph};
use rand::{Rng, SeedableRng};

fn tol(t: f64) -> Tolerances {
    Tolerances {
        rtol: t,
        atol: t,
        max_steps: 1_000_000,
    }
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// 20 uncoupled pairs y₁' = −λ_b y₁ + y₂, y₂' = −y₂ with λ_b = 10^{1 + 3b/19} (10 to 10⁴):
/// eigenvalues −λ_b and −1, stiffness ratio up to 10⁴; its exact Jacobian on a block pattern.
struct Pairs;

const PAIRS: usize = 20;

fn lambda(b: usize) -> f64 {
    10f64.powf(1.0 + 3.0 * b as f64 / (PAIRS - 1) as f64)
}

impl OdeSystem for Pairs {
    fn dim(&self) -> usize {
        2 * PAIRS
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        for b in 0..PAIRS {
            dy[2 * b] = -lambda(b) * y[2 * b] + y[2 * b + 1];
            dy[2 * b + 1] = -y[2 * b + 1];
        }
    }
}

impl SparseJacobian for Pairs {
    fn pattern(&self) -> Pattern {
        let mut row_starts = vec![0];
        let mut columns = Vec::new();
        for b in 0..PAIRS {
            columns.extend([2 * b, 2 * b + 1, 2 * b + 1]);
            row_starts.extend([columns.len() - 1, columns.len()]);
        }
        Pattern {
            row_starts,
            columns,
        }
    }
    fn jacobian(&mut self, _t: f64, _y: &[f64], values: &mut [f64]) {
        for b in 0..PAIRS {
            values[3 * b..3 * b + 3].copy_from_slice(&[-lambda(b), 1.0, -1.0]);
        }
    }
}

/// y(t) from y(0) = (1, 1, …): y₂ = e^{−t}, y₁ = (1 − c) e^{−λt} + c e^{−t}, c = 1/(λ − 1).
fn pairs_exact(t: f64) -> Vec<f64> {
    (0..PAIRS)
        .flat_map(|b| {
            let l = lambda(b);
            let c = 1.0 / (l - 1.0);
            [(1.0 - c) * (-l * t).exp() + c * (-t).exp(), (-t).exp()]
        })
        .collect()
}

/// [`Pairs`] counting its Jacobian evaluations.
struct CountedPairs(usize);

impl OdeSystem for CountedPairs {
    fn dim(&self) -> usize {
        Pairs.dim()
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        Pairs.rhs(t, y, dy);
    }
}

impl SparseJacobian for CountedPairs {
    fn pattern(&self) -> Pattern {
        Pairs.pattern()
    }
    fn jacobian(&mut self, t: f64, y: &[f64], values: &mut [f64]) {
        self.0 += 1;
        Pairs.jacobian(t, y, values);
    }
}

/// The sparse BDF's statistics count every Jacobian evaluation (the system's own count) and
/// at least one factorisation per Jacobian (each new J is factored into I − hγJ), J is
/// re-evaluated on the dense BDF's schedule, and the summary JSON shows both counts.
#[test]
fn sparse_bdf_counts_jacobians_and_factorisations() {
    let mut sys = CountedPairs(0);
    let mut y = vec![1.0; 2 * PAIRS];
    let stats = sparse_bdf::integrate(&mut sys, &mut y, 0.0, 10.0, &tol(1e-8), |_, _, _| {
        Ok::<(), ()>(())
    })
    .unwrap();
    assert!(sys.0 > 0, "{stats:?}");
    // No Newton failure on a linear system: J is re-evaluated on the BDF's schedule only,
    // once at the start and every BDF_JACOBIAN_STEPS steps (3 in 553 steps; CVODE's 50
    // would make it 12).
    assert!(
        stats.jacobian_evaluations <= 1 + stats.steps / BDF_JACOBIAN_STEPS,
        "{stats:?}"
    );
    assert_eq!(stats.jacobian_evaluations, sys.0, "{stats:?}");
    assert!(
        stats.factorisations >= stats.jacobian_evaluations,
        "{stats:?}"
    );
    let json = serde_json::to_value(stats).unwrap();
    assert_eq!(json["jacobian_evaluations"], sys.0, "{json}");
    assert_eq!(json["factorisations"], stats.factorisations, "{json}");
}

/// Over 10 s the sparse BDF's final error follows the tolerance: ≤ 100 × tol at rtol = atol =
/// 1e-6, 1e-8, 1e-10 (the global error is the local tolerance accumulated over the steps;
/// 100× allows for that accumulation), shrinking at least tenfold per two decades, and it
/// needs fewer evaluations than DoPri5, whose step stability holds to ≤ 3.3e-4 (λ = 10⁴).
#[test]
fn linear_stiff_ode_error_follows_the_tolerance() {
    let t1 = 10.0;
    let mut last = f64::INFINITY;
    for t in [1e-6, 1e-8, 1e-10] {
        let mut y = vec![1.0; 2 * PAIRS];
        let stats = sparse_bdf::integrate(&mut Pairs, &mut y, 0.0, t1, &tol(t), |_, _, _| {
            Ok::<(), ()>(())
        })
        .unwrap();
        let err = max_diff(&y, &pairs_exact(t1));
        assert!(err <= 100.0 * t, "tol {t:e}: error {err:e}");
        assert!(err < last / 10.0, "tol {t:e}: error {err:e} after {last:e}");
        last = err;
        let mut explicit = vec![1.0; 2 * PAIRS];
        let dopri = dopri5::integrate(&mut Pairs, &mut explicit, 0.0, t1, &tol(t), |_, _, _| {
            Ok::<(), ()>(())
        })
        .unwrap();
        assert!(
            stats.rhs_evaluations < dopri.rhs_evaluations,
            "tol {t:e}: {} evaluations against DoPri5's {}",
            stats.rhs_evaluations,
            dopri.rhs_evaluations
        );
    }
}

/// `"auto"` on the pairs: from y(0) = (1, 1, …) the fast modes are excited, DOP853's
/// tolerance step at rtol = 1e-8 resolves them (measured h = 4.5e-4, ρh = 4.2 < 6.1) and
/// the explicit method is chosen; from the slow solution (y₁ = c_b, y₂ = 1: no fast
/// component) the tolerance step is long and stability would hold it, so the sparse BDF is
/// chosen. ρ is λ_max = 10⁴ (triangular blocks); 30 power steps land within 20 % (measured
/// 9,205).
#[test]
fn auto_picks_the_implicit_method_for_a_stiff_system() {
    let excited = vec![1.0; 2 * PAIRS];
    let d = auto::decide(&mut Pairs, 0.0, &excited, 10.0, &tol(1e-8));
    assert_eq!(d.choice, Choice::Dop853, "{d:?}");
    assert!(
        (d.spectral_radius / 1e4 - 1.0).abs() < 0.2,
        "ρ estimate {}",
        d.spectral_radius
    );
    let slow: Vec<f64> = (0..PAIRS)
        .flat_map(|b| [1.0 / (lambda(b) - 1.0), 1.0])
        .collect();
    let d = auto::decide(&mut Pairs, 0.0, &slow, 10.0, &tol(1e-8));
    assert_eq!(d.choice, Choice::Implicit, "{d:?}");
}

/// `"auto"` on the pairs from y(0) = (1, 1, …) at rtol = atol = 1e-7: DOP853 starts (the
/// fast modes are excited: ρh = 4.2 < 6.1 at t = 0), they decay within ≈ 0.5 s, DOP853's step
/// then grows to its stability limit 6.1/10⁴ and the checks hand over to the BDF. So the BDF
/// ran (it factorised), the run needs under a tenth of DOP853's evaluations (measured 1,543
/// against 187,855), and its final error against the exact solution is below atol = 1e-7
/// (measured 1.6e-8; the state is ≈ 4.5e-5 at t = 10, so atol is what the tolerance
/// controls there).
#[test]
fn auto_hands_over_to_the_bdf_once_the_explicit_steps_are_held_by_stability() {
    let t1 = 10.0;
    let start = auto::decide(&mut Pairs, 0.0, &[1.0; 2 * PAIRS], t1, &tol(1e-7));
    assert_eq!(start.choice, Choice::Dop853, "{start:?}");
    let run = |explicit_only: bool| {
        let mut y = vec![1.0; 2 * PAIRS];
        let mut times = Vec::new();
        let record = |_: &mut Pairs, t: f64, _: &[f64]| {
            times.push(t);
            Ok::<(), ()>(())
        };
        let stats = if explicit_only {
            dop853::integrate(&mut Pairs, &mut y, 0.0, t1, &tol(1e-7), record)
        } else {
            auto::integrate(&mut Pairs, &mut y, 0.0, t1, &tol(1e-7), record)
        }
        .unwrap();
        (stats, max_diff(&y, &pairs_exact(t1)), times)
    };
    let (explicit, _, _) = run(true);
    let (stats, err, times) = run(false);
    assert!(stats.factorisations > 0, "the BDF never ran: {stats:?}");
    // after_step saw every accepted step of both phases once, in order, ending on t1.
    assert_eq!(times.len(), stats.steps, "{stats:?}");
    assert!(
        times.windows(2).all(|w| w[0] < w[1]),
        "times not increasing"
    );
    assert_eq!(times.last().copied(), Some(t1));
    assert!(
        stats.rhs_evaluations < explicit.rhs_evaluations / 10,
        "auto {stats:?} against DOP853 {explicit:?}"
    );
    assert!(err <= 1e-7, "error {err:e}");
}

/// y₁' = y₂, y₂' = −y₁ (ρ = 1): DoPri5's steps at rtol = 1e-6 are ≈ 0.1, far inside its
/// stability interval, so `"auto"` never hands over and is DoPri5 step for step: the same
/// steps and the same final state, bit for bit, plus its checks' own work.
#[test]
fn auto_never_hands_over_a_loop_that_is_not_stiff() {
    struct Oscillator;
    impl OdeSystem for Oscillator {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy.copy_from_slice(&[y[1], -y[0]]);
        }
    }
    impl SparseJacobian for Oscillator {
        fn pattern(&self) -> Pattern {
            Pattern {
                row_starts: vec![0, 1, 2],
                columns: vec![1, 0],
            }
        }
        fn jacobian(&mut self, _t: f64, _y: &[f64], values: &mut [f64]) {
            values.copy_from_slice(&[1.0, -1.0]);
        }
    }
    let ok = |_: &mut Oscillator, _: f64, _: &[f64]| Ok::<(), ()>(());
    let (mut a, mut b) = (vec![1.0, 0.0], vec![1.0, 0.0]);
    let by_auto = auto::integrate(&mut Oscillator, &mut a, 0.0, 50.0, &tol(1e-6), ok).unwrap();
    let by_dopri5 = dopri5::integrate(&mut Oscillator, &mut b, 0.0, 50.0, &tol(1e-6), ok).unwrap();
    assert!(by_auto.steps > 2 * auto::CHECK_STEPS, "{by_auto:?}");
    assert_eq!(by_auto.factorisations, 0, "{by_auto:?}");
    assert_eq!(
        (by_auto.steps, by_auto.rejected),
        (by_dopri5.steps, by_dopri5.rejected)
    );
    // auto's own work: the test at t₀ (2 evaluations, 1 Jacobian) and a Jacobian per check.
    assert_eq!(by_auto.rhs_evaluations, by_dopri5.rhs_evaluations + 2);
    assert_eq!(
        by_auto.jacobian_evaluations,
        1 + by_auto.steps / auto::CHECK_STEPS
    );
    assert_eq!(a, b);
}

/// Runs `s` with `"auto"` and with DoPri5 at rtol = 1e-6, atol = 1e-8 (the report's
/// tolerances) and DoPri5 at 1e-12: auto hands over to the BDF (its run factorises), needs
/// fewer evaluations than DoPri5, and its final state is as close to DoPri5 at 1e-12 as
/// DoPri5's own at 1e-6, within 2× (the loop's neutral modes carry the global error of both).
fn auto_as_accurate_as_dopri5_with_fewer_evaluations(s: &Scenario) {
    let run_with = |integrator| {
        let s = Scenario {
            mode: Mode::Continuous { integrator },
            ..s.clone()
        };
        let r = run::run_scenario(&s).unwrap();
        (r.stats, r.final_state)
    };
    let loose = Tolerances {
        rtol: 1e-6,
        atol: 1e-8,
        max_steps: 1_000_000,
    };
    let (_, reference) = run_with(Integrator::Dopri5(tol(1e-12)));
    let (explicit, by_dopri5) = run_with(Integrator::Dopri5(loose));
    let (stats, by_auto) = run_with(Integrator::Auto(loose));
    assert!(stats.factorisations > 0, "no hand-over: {stats:?}");
    assert!(
        stats.rhs_evaluations < explicit.rhs_evaluations,
        "auto {stats:?} against DoPri5 {explicit:?}"
    );
    let (err, explicit_err) = (
        max_diff(&by_auto, &reference),
        max_diff(&by_dopri5, &reference),
    );
    assert!(
        err <= 2.0 * explicit_err,
        "auto {err:e}, DoPri5 {explicit_err:e}"
    );
}

/// The scenario `text` run with `integrator`: its counts and final state, or the error.
fn run_text(text: &str, integrator: Integrator) -> Result<(Stats, Vec<f64>), String> {
    let base = Scenario::parse(text, std::path::Path::new("scenario.json")).unwrap();
    let s = Scenario {
        mode: Mode::Continuous { integrator },
        ..base
    };
    run::run_scenario(&s)
        .map(|r| (r.stats, r.final_state))
        .map_err(|e| e.to_string())
}

/// `auto` at `budget` on the scenario `text` hands over to the BDF and ends as close to the
/// sparse BDF at 1e-10 as the sparse BDF at `budget`, within 2×.
fn auto_is_as_close_as_the_sparse_bdf(text: &str, budget: Tolerances) {
    let (stats, by_auto) = run_text(text, Integrator::Auto(budget)).unwrap();
    assert!(stats.factorisations > 0, "no hand-over: {stats:?}");
    let (_, by_sparse) = run_text(text, Integrator::BdfSparse(budget)).unwrap();
    let (_, reference) = run_text(text, Integrator::BdfSparse(tol(1e-10))).unwrap();
    let (err, sparse_err) = (
        max_diff(&by_auto, &reference),
        max_diff(&by_sparse, &reference),
    );
    assert!(
        err <= 2.0 * sparse_err,
        "auto {err:e}, sparse BDF {sparse_err:e}"
    );
}

/// A stiffly coupled small loop (leader → 1, leader → 2, 1 → 3, every weight 1e5; 28 states,
/// so `auto` hands over to the dense BDF): within 20,000 steps `auto`, whose dense BDF takes
/// the loop's analytic Jacobian, reaches 0.2 s as close to a tight reference as the sparse BDF
/// (the same Jacobian) at the same tolerance, within 2× (measured 4.3e-3 against 6.0e-3),
/// while the dense BDF on differences stalls at ≈ 1 ms (`auto` used that one before and ran
/// > 60 s without `max_steps`).
#[test]
fn auto_crosses_a_stiffly_coupled_loop_on_the_analytic_jacobian() {
    let text = r#"{"horizon": 0.2,
        "graph": {"leader": 0, "followers": [1, 2, 3], "edges": [
            {"from": 0, "to": 1, "weight": 1e5}, {"from": 0, "to": 2, "weight": 1e5},
            {"from": 1, "to": 3, "weight": 1e5}]}}"#;
    let budget = Tolerances {
        rtol: 1e-6,
        atol: 1e-8,
        max_steps: 20_000,
    };
    auto_is_as_close_as_the_sparse_bdf(text, budget);
    let stalled = run_text(text, Integrator::Bdf(budget)).unwrap_err();
    assert!(
        stalled.contains("more than 20000 steps needed"),
        "{stalled}"
    );
}

/// A pinning weight of 1e8 (ρ ≈ 6.5e8 s⁻¹): the test at t₀ picks DoPri5 by accuracy (its
/// tolerance step ≈ 7.5e-13 s), whose step then underflows at t₀; `auto` hands over to the
/// BDF there (before: "step size underflow at t = 0 s", while `bdf_sparse` ran) and ends as
/// close to a tight reference as the sparse BDF at the same tolerance, within 2×. The tanh
/// layer is ε = 2 (stiffness 1e8 / 2 = 5e7, below `SWITCHING_STIFFNESS_LIMIT`, which refuses
/// the default ε = 0.01 at this weight).
#[test]
fn auto_hands_over_where_the_explicit_step_underflows() {
    let text = r#"{"horizon": 0.05, "graph": {"leader": 0, "followers": [1],
        "edges": [{"from": 0, "to": 1, "weight": 1e8}]},
        "switching": {"kind": "tanh", "epsilon": 2}}"#;
    let budget = Tolerances {
        rtol: 1e-6,
        atol: 1e-8,
        max_steps: 100_000,
    };
    let underflow = run_text(text, Integrator::Dopri5(budget)).unwrap_err();
    assert!(
        underflow.contains("step size underflow at t = 0 s"),
        "{underflow}"
    );
    auto_is_as_close_as_the_sparse_bdf(text, budget);
}

/// A step budget spent across the hand-over: the BDF gets what DoPri5 left, and the failure is
/// the step limit of the whole run, worded as every integrator's (what a sweep counts as
/// "over budget"; the paper's scenario hands over at ≈ 1.5 s after ≈ 600 steps; 700 steps do
/// not reach 3 s).
#[test]
fn auto_reports_a_step_budget_spent_after_the_hand_over() {
    let s = Scenario {
        horizon: 3.0,
        mode: Mode::Continuous {
            integrator: Integrator::Auto(Tolerances {
                rtol: 1e-6,
                atol: 1e-8,
                max_steps: 700,
            }),
        },
        ..Default::default()
    };
    let err = run::run_scenario(&s).unwrap_err();
    let run::SimulateError::Integrator(message) = &err else {
        panic!("{err:?}");
    };
    assert!(
        message.starts_with("more than 700 steps needed (stopped at t = "),
        "{message}"
    );
    assert!(
        elsync::sweep::budget::stopped_by_steps(message, 700),
        "{message}"
    );
}

/// The paper's scenario over 4 s (37 states: the dense BDF takes over; measured errors 7.4e-4
/// for auto, 7.9e-4 for DoPri5).
#[test]
fn auto_on_the_paper_scenario_is_as_accurate_as_dopri5_with_fewer_evaluations() {
    auto_as_accurate_as_dopri5_with_fewer_evaluations(&Scenario {
        horizon: 4.0,
        ..Default::default()
    });
}

/// A directed ring of 8 followers over 6 s (73 states, above [`auto::DENSE_BDF_STATES`]: the
/// sparse BDF takes over).
#[test]
fn auto_hands_a_ring_over_to_the_sparse_bdf() {
    let s = Scenario {
        graph: ring(8),
        horizon: 6.0,
        ..Default::default()
    };
    assert!(ClosedLoop::new(&s.prepare().unwrap()).dim() > auto::DENSE_BDF_STATES);
    auto_as_accurate_as_dopri5_with_fewer_evaluations(&s);
}

/// The paper's scenario (Fig. 1 graph, tanh ε = 0.01) over 2 s: the sparse BDF at
/// rtol = atol = 1e-12 ends within 1e-6 of DoPri5 at 1e-13 (the bound the dense BDF meets in
/// sim_integrators.rs), and tightening from 1e-10 to 1e-12 shrinks the difference at least
/// tenfold, so the agreement is convergence.
#[test]
fn paper_scenario_agrees_with_dopri5_at_tight_tolerance() {
    let run_with = |integrator| {
        let s = Scenario {
            horizon: 2.0,
            mode: Mode::Continuous { integrator },
            ..Default::default()
        };
        run::run_scenario(&s).unwrap().final_state
    };
    let reference = run_with(Integrator::Dopri5(tol(1e-13)));
    let loose = max_diff(&run_with(Integrator::BdfSparse(tol(1e-10))), &reference);
    let tight = max_diff(&run_with(Integrator::BdfSparse(tol(1e-12))), &reference);
    assert!(tight < 1e-6, "final-state difference {tight:e}");
    assert!(
        tight < loose / 10.0,
        "{loose:e} at 1e-10, {tight:e} at 1e-12"
    );
}

/// A directed ring 0 → 1 → 2 → … → n → 1 of `n` followers (leader 0 pins follower 1).
fn ring(n: usize) -> ScenarioGraph {
    let mut edges = vec![serde_json::json!({"from": 0, "to": 1})];
    edges.extend((1..=n).map(|k| serde_json::json!({"from": k, "to": k % n + 1})));
    let graph =
        serde_json::json!({"leader": 0, "followers": (1..=n).collect::<Vec<_>>(), "edges": edges});
    ScenarioGraph::from_value(&graph).unwrap()
}

/// On a directed ring of `n` followers over 0.05 s at rtol = atol = 1e-10 the sparse and the
/// dense BDF (diffsol's, dense finite-difference Jacobian and LU) end within 1e-6 of each
/// other (the bound of the paper-loop comparisons; at 1e-8 they differed by 1.6e-6 on 20
/// followers: their Jacobians differ, finite differences against the analytic one, so do
/// their step sequences, and on this loop each one's error is 1e2–1e4 × its tolerance), and
/// the pattern's coloured difference takes `groups` evaluations, not one per state.
fn sparse_and_dense_bdf_agree_on_a_ring(n: usize) {
    let s = Scenario {
        graph: ring(n),
        horizon: 0.05,
        ..Default::default()
    };
    let prepared = s.prepare().unwrap();
    let final_state = |sparse: bool| {
        let mut sys = ClosedLoop::new(&prepared);
        let mut y = sys.agents.initial_state(&prepared);
        let hook = |_: &mut ClosedLoop, _, _: &[f64]| Ok::<(), ()>(());
        if sparse {
            sparse_bdf::integrate(&mut sys, &mut y, 0.0, s.horizon, &tol(1e-10), hook).unwrap();
        } else {
            implicit::integrate(
                &mut sys,
                &mut y,
                0.0,
                s.horizon,
                &tol(1e-10),
                Method::Bdf,
                hook,
            )
            .unwrap();
        }
        y
    };
    let d = max_diff(&final_state(true), &final_state(false));
    assert!(
        d < 1e-6,
        "ring of {n}: sparse and dense BDF differ by {d:e}"
    );
    let sys = ClosedLoop::new(&prepared);
    let groups = ColouredDifference::new(&sys.pattern()).groups();
    assert!(groups <= 27, "ring of {n}: {groups} groups");
}

/// The ring comparison on 20 followers (181 states).
#[test]
fn ring_of_20_sparse_and_dense_bdf_agree() {
    sparse_and_dense_bdf_agree_on_a_ring(20);
}

/// The ring comparison on 200 followers (1,801 states): slow, because the dense BDF's
/// Jacobian takes 1,802 evaluations and its LU ≈ 4e9 flops each time.
#[test]
#[ignore = "slow: the dense BDF on 1,801 states"]
fn ring_of_200_sparse_and_dense_bdf_agree() {
    sparse_and_dense_bdf_agree_on_a_ring(200);
}

/// The dense forward-difference Jacobian, column by column with the coloured difference's
/// step δⱼ = √ε·max(|yⱼ|, 1).
fn dense_difference(sys: &mut ClosedLoop, t: f64, y: &[f64]) -> Vec<Vec<f64>> {
    let n = y.len();
    let mut f0 = vec![0.0; n];
    sys.rhs(t, y, &mut f0);
    let mut jac = vec![vec![0.0; n]; n];
    let mut shifted = y.to_vec();
    let mut f1 = vec![0.0; n];
    for j in 0..n {
        shifted[j] = y[j] + f64::EPSILON.sqrt() * y[j].abs().max(1.0);
        let delta = shifted[j] - y[j];
        sys.rhs(t, &shifted, &mut f1);
        for r in 0..n {
            jac[r][j] = (f1[r] - f0[r]) / delta;
        }
        shifted[j] = y[j];
    }
    jac
}

/// The largest mismatch between a sparse Jacobian (`pattern`, `values`) and the dense one,
/// relative: |J_rc − D_rc| / (|D_rc| + 1e-6 max_c |D_rc|) over every entry, in or out of
/// the pattern.
fn mismatch(pattern: &Pattern, values: &[f64], dense: &[Vec<f64>]) -> f64 {
    let mut worst: f64 = 0.0;
    for (r, row) in dense.iter().enumerate() {
        let mut sparse = vec![0.0; row.len()];
        for k in pattern.row_starts[r]..pattern.row_starts[r + 1] {
            sparse[pattern.columns[k]] = values[k];
        }
        let scale = row.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for (c, d) in row.iter().enumerate() {
            let e = (sparse[c] - d).abs();
            if e > 0.0 {
                worst = worst.max(e / (d.abs() + 1e-6 * scale));
            }
        }
    }
    worst
}

/// A random state near the initial one (seeded): every entry moved by up to ±0.3 (the
/// observer and correction entries too, so that no term of the law is at rest).
fn random_state(sys: &ClosedLoop, y0: &[f64], seed: u64) -> Vec<f64> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    assert_eq!(y0.len(), sys.dim());
    y0.iter()
        .map(|v| v + rng.random_range(-0.3..=0.3))
        .collect()
}

/// The pattern is complete: on a random state of the paper graph (paper's design) and of a
/// 12-follower ring with the repaired design (correction states, two-hop coupling), the
/// coloured difference equals the dense difference to 1e-6 relative on every entry (both use
/// the same step per column, so only a missing entry can differ), and dropping the first
/// entry that couples two followers from the pattern is detected (the check can fail). The
/// repaired design runs without saturation so that every coupling term is active.
#[test]
fn coloured_difference_equals_the_dense_one() {
    let repaired = Design::Repaired {
        gamma: GammaSpec::Auto(Auto::Auto),
        saturation: None,
    };
    let cases = [
        ("paper graph", Scenario::default()),
        (
            "repaired ring of 12",
            Scenario {
                graph: ring(12),
                design: repaired,
                ..Default::default()
            },
        ),
    ];
    for (name, s) in cases {
        let prepared = s.prepare().unwrap();
        let mut sys = ClosedLoop::new(&prepared);
        let y0 = sys.agents.initial_state(&prepared);
        let y = random_state(&sys, &y0, 13);
        let pattern = sys.pattern();
        let mut values = vec![0.0; pattern.columns.len()];
        ColouredDifference::new(&pattern).jacobian(&mut sys, 0.7, &y, &mut values);
        let dense = dense_difference(&mut sys, 0.7, &y);
        let worst = mismatch(&pattern, &values, &dense);
        assert!(worst <= 1e-6, "{name}: relative mismatch {worst:e}");
        // Every entry the dense difference finds nonzero in row r must be in the pattern;
        // drop the first off-diagonal entry that couples two followers and see it missed.
        let stride = elsync::sim::layout::STRIDE;
        let (r, k) = (0..dense.len())
            .flat_map(|r| (pattern.row_starts[r]..pattern.row_starts[r + 1]).map(move |k| (r, k)))
            .find(|&(r, k)| {
                let c = pattern.columns[k];
                c / stride != r / stride && c < dense.len() - 1 && dense[r][c] != 0.0
            })
            .expect("a coupling entry");
        let mut reduced = pattern.clone();
        reduced.columns.remove(k);
        for s in &mut reduced.row_starts[r + 1..] {
            *s -= 1;
        }
        let mut reduced_values = vec![0.0; reduced.columns.len()];
        ColouredDifference::new(&reduced).jacobian(&mut sys, 0.7, &y, &mut reduced_values);
        let worst = mismatch(&reduced, &reduced_values, &dense);
        assert!(
            worst > 1e-3,
            "{name}: a dropped entry went unnoticed ({worst:e})"
        );
    }
}

/// `"kind": "auto"` and `"bdf_sparse"` parse as scenario integrators with the tolerances'
/// checks, and an auto run of the paper's scenario ends on the horizon.
#[test]
fn scenario_selects_auto_and_bdf_sparse() {
    for kind in ["auto", "bdf_sparse"] {
        let json = serde_json::json!({"kind": kind, "rtol": 1e-6, "atol": 1e-8});
        let parsed: Integrator = serde_json::from_value(json).unwrap();
        let s = Scenario {
            horizon: 0.5,
            mode: Mode::Continuous { integrator: parsed },
            ..Default::default()
        };
        let r = run::run_scenario(&s).unwrap();
        assert!(r.final_state.iter().all(|v| v.is_finite()), "{kind}");
        let bad: Integrator =
            serde_json::from_value(serde_json::json!({"kind": kind, "rtol": -1.0, "atol": 1e-8}))
                .unwrap();
        let s = Scenario {
            mode: Mode::Continuous { integrator: bad },
            ..Default::default()
        };
        let err = s.prepare().unwrap_err().to_string();
        assert!(err.contains("rtol"), "{kind}: {err}");
    }
}

/// The closed loop with the coloured forward difference as its Jacobian: the values the sparse
/// BDF read before the analytic Jacobian was wired in.
struct Coloured {
    sys: ClosedLoop,
    difference: ColouredDifference,
}

impl OdeSystem for Coloured {
    fn dim(&self) -> usize {
        self.sys.dim()
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.sys.rhs(t, y, dy);
    }
}

impl SparseJacobian for Coloured {
    fn pattern(&self) -> Pattern {
        self.sys.pattern()
    }
    fn jacobian(&mut self, t: f64, y: &[f64], values: &mut [f64]) {
        self.difference.jacobian(&mut self.sys, t, y, values);
    }
}

/// The state at 1 s from `y0` by the sparse BDF at rtol = atol = 1e-8.
fn bdf_to_1s<S: SparseJacobian>(mut sys: S, y0: &[f64]) -> Vec<f64> {
    let mut y = y0.to_vec();
    sparse_bdf::integrate(&mut sys, &mut y, 0.0, 1.0, &tol(1e-8), |_, _, _| {
        Ok::<(), ()>(())
    })
    .unwrap();
    y
}

/// bdf_sparse's answer does not depend on where the Jacobian's values come from: on the
/// directed ring of 20 (paper's design) and of 12 (repaired, saturation 0.5) over 1 s at
/// rtol = atol = 1e-8, the run with the analytic Jacobian is as close to DoPri5 at 1e-12 as
/// the one with the coloured difference, to a factor 2. The Jacobian only steers Newton's
/// iteration, whose result is held to the tolerance either way, but the step sequences
/// differ once a convergence failure falls differently, and each run's error on this loop is
/// far above its tolerance (see `sparse_and_dense_bdf_agree_on_a_ring`). Measured: paper ring
/// errors 4.64e-4 both, runs 1.6e-7 apart; repaired ring 1.19e-3 (analytic) and 8.9e-4
/// (coloured), 3.0e-4 apart.
#[test]
fn analytic_and_coloured_jacobians_give_the_same_run() {
    let repaired = Design::Repaired {
        gamma: GammaSpec::Auto(Auto::Auto),
        saturation: Some(0.5),
    };
    for (n, design) in [(20, Design::Paper), (12, repaired)] {
        let s = Scenario {
            graph: ring(n),
            design,
            horizon: 1.0,
            ..Default::default()
        };
        let prepared = s.prepare().unwrap();
        let y0 = ClosedLoop::new(&prepared).agents.initial_state(&prepared);
        let analytic = bdf_to_1s(ClosedLoop::new(&prepared), &y0);
        let sys = ClosedLoop::new(&prepared);
        let difference = ColouredDifference::new(&sys.pattern());
        let coloured = bdf_to_1s(Coloured { sys, difference }, &y0);
        let mut reference = y0;
        dopri5::integrate(
            &mut ClosedLoop::new(&prepared),
            &mut reference,
            0.0,
            1.0,
            &tol(1e-12),
            |_, _, _| Ok::<(), ()>(()),
        )
        .unwrap();
        let (e_a, e_c) = (
            max_diff(&analytic, &reference),
            max_diff(&coloured, &reference),
        );
        let d = max_diff(&analytic, &coloured);
        println!("ring of {n}: errors {e_a:e} (analytic), {e_c:e} (coloured); {d:e} apart");
        assert!(e_a <= 2.0 * e_c, "ring of {n}: {e_a:e} against {e_c:e}");
    }
}
