//! The heterogeneous design (`docs/heterogeneous_design.md`, hd-01…hd-08) in the closed loop:
//! positions converge for arms that differ, on the paper's example and on seeded random cases;
//! the design is the repaired one bit for bit when every arm equals the leader's; the leader
//! observer converges; a model error and the integral term that removes its offset; the
//! sampled mode; and the scenario checks.
//!
//! The default tests run a few of the seeded random cases; the full set (50 cases) is the
//! `#[ignore]`d `*_full` test, run by `scripts/design-evidence heterogeneous`, which commits its
//! printed figures to `reports/heterogeneous/random_cases.txt`.
//!
//! Thresholds: the tanh(s/ε) boundary layer (ε = 0.01) leaves a residual ~1e-2 rad below which
//! the position error stops decaying (`docs/repaired_design.md` §5b): the criterion,
//! ≤ 2e-2 rad over the last 3 s of 30 s, is stated against it.

mod common;

use common::random_case::{
    dopri5, paper_example_differing_arms, position_tails, random_case, varied_arm,
};
use elsync::integrate::{Stats, Tolerances};
use elsync::sim::controller::{
    Controller, ControllerState, CorrectionRate, ExoState, NeighbourMessages, Sensed,
};
use elsync::sim::correction::{Auto, Design, GammaSpec, PositionLoop};
use elsync::sim::run::{self, Run};
use elsync::sim::scenario::{Integrator, Mode, Scenario};
use elsync_gains::Gains;
use rand::SeedableRng;

const AUTO: GammaSpec = GammaSpec::Auto(Auto::Auto);

/// The heterogeneous design with γ and μ proposed (rp-09, hd-08), saturation 0.5 rad (rp-12)
/// and the integral term (rp-10) when `beta`.
fn heterogeneous(beta: Option<GammaSpec>) -> Design {
    Design::Heterogeneous {
        gamma: AUTO,
        mu: AUTO,
        beta,
        saturation: Some(0.5),
        ko3: None,
        position_loop: PositionLoop::Graph,
    }
}

fn repaired() -> Design {
    Design::Repaired {
        gamma: AUTO,
        saturation: Some(0.5),
    }
}

fn worst(v: &[f64]) -> f64 {
    v.iter().copied().fold(0.0, f64::max)
}

/// On the paper's example with arms that differ by up to ±25 %, every follower's position
/// tail is ≤ 2e-2 rad with the heterogeneous design, and above it with the repaired design
/// (the forcing of rp-11), on the same arms and initial states.
#[test]
fn paper_example_with_differing_arms_converges() {
    let het = run::run_scenario(&paper_example_differing_arms(heterogeneous(None))).unwrap();
    let rep = run::run_scenario(&paper_example_differing_arms(repaired())).unwrap();
    let (het, rep) = (position_tails(&het), position_tails(&rep));
    println!("paper example, arms ±25 %: heterogeneous tails {het:?}, repaired tails {rep:?}");
    assert!(worst(&het) <= 2e-2, "{het:?}");
    assert!(worst(&rep) > 2e-2, "{rep:?}");
}

/// One random case's figures: its worst follower's position tail (rad) and fitted decay rate
/// (1/s), the outer loop's min Re λ(L+B), max_i h_i (h = (L+B)⁻¹1, the depth that scales the
/// tanh floor, `docs/repaired_design.md` §5b), and the worst tail of the leader observer's
/// error ‖C η_i − q₀‖ (rad).
#[derive(Debug, Clone, Copy)]
struct Case {
    seed: u64,
    followers: usize,
    tail: f64,
    fitted_rate: Option<f64>,
    min_re: f64,
    max_h: f64,
    observer_tail: f64,
}

/// The seeded random case 2000 + k: arms within ±25 % of the paper's per parameter and
/// follower, a random digraph of 3–10 followers (Assumption 2), random q(0), q̇(0), 30 s.
fn heterogeneous_case(k: u64, design: Design) -> Scenario {
    Scenario {
        horizon: 30.0,
        ..random_case(2000 + k, Some(0.25), design)
    }
}

fn run_case(k: u64) -> Case {
    let s = heterogeneous_case(k, heterogeneous(None));
    let prepared = s.prepare().unwrap();
    let m = elsync_gains::matrices::GraphMatrices::new(&prepared.checked().graph);
    let min_re = elsync_gains::repair::outer_spectrum(&m).unwrap().min_re;
    let max_h = m.h().unwrap().iter().copied().fold(0.0, f64::max);
    let r = run::run(&prepared).unwrap();
    let e = r
        .summary
        .agents
        .iter()
        .map(|a| a.errors["position"])
        .max_by(|a, b| a.tail_max.total_cmp(&b.tail_max))
        .unwrap();
    Case {
        seed: 2000 + k,
        followers: r.summary.agents.len(),
        tail: e.tail_max,
        fitted_rate: e.decay_rate,
        min_re,
        max_h,
        observer_tail: leader_observer_tail(&r),
    }
}

/// max over followers and the last tenth of the horizon of ‖C η_i − q₀‖ (rad), from the series.
fn leader_observer_tail(r: &Run) -> f64 {
    let s = &r.series;
    let start =
        s.t.values
            .iter()
            .position(|&t| t >= 0.9 * r.summary.horizon)
            .unwrap();
    let mut worst = 0.0_f64;
    for f in &s.followers {
        let [_, estimate] = f
            .tracking
            .as_ref()
            .expect("the heterogeneous design's series");
        for k in start..s.t.values.len() {
            let (e, q0) = (estimate.values[k], s.leader.q.values[k]);
            worst = worst.max((e[0] - q0[0]).hypot(e[1] - q0[1]));
        }
    }
    worst
}

/// `cases` seeded random cases: every follower's position tail ≤ 2e-2 rad except the pinned
/// [`KNOWN_ABOVE`]; every case above is printed with its measured figures.
fn differing_arms_converge(cases: u64) {
    let results = common::random_case::on_two_threads(cases, run_case);
    let above: Vec<u64> = (0..cases)
        .filter(|&k| results[k as usize].tail > 2e-2)
        .collect();
    let tails: Vec<f64> = results.iter().map(|c| c.tail).collect();
    println!(
        "heterogeneous design, arms ±25 %: {cases} cases (seeds 2000..{}), {} with every tail ≤ 2e-2, above: {above:?}, worst tail {}, tails {tails:?}",
        2000 + cases - 1,
        cases as usize - above.len(),
        worst(&tails),
    );
    for c in &results {
        println!(
            "heterogeneous case: seed {}, {} followers, worst position tail {:.3e} rad, fitted rate {}, min Re λ(L+B) {:.4}, max h {:.2}, leader observer tail {:.1e} rad",
            c.seed,
            c.followers,
            c.tail,
            c.fitted_rate.map_or("none".to_string(), |r| format!("{r:.3} 1/s")),
            c.min_re,
            c.max_h,
            c.observer_tail,
        );
    }
    for &k in &above {
        explain_case(k);
    }
    let known: Vec<u64> = KNOWN_ABOVE.iter().copied().filter(|&k| k < cases).collect();
    assert_eq!(above, known, "{results:?}");
}

/// The measured cause of a case above 2e-2: its tail with ε halved (the tanh floor halves if
/// the floor is the cause), with the horizon doubled (a slow decay would go on falling), and
/// with the repaired design (the forcing of rp-11 it leaves).
fn explain_case(k: u64) {
    let tail_of = |s: Scenario| worst(&position_tails(&run::run_scenario(&s).unwrap()));
    let base = heterogeneous_case(k, heterogeneous(None));
    let half_eps = Scenario {
        switching: elsync::sim::controller::Switching::Tanh { epsilon: 0.005 },
        ..base.clone()
    };
    let longer = Scenario {
        horizon: 60.0,
        ..base.clone()
    };
    println!(
        "heterogeneous case above 2e-2: seed {}: tail {}, with ε = 0.005: {}, over 60 s: {}, repaired design: {}",
        2000 + k,
        tail_of(base.clone()),
        tail_of(half_eps),
        tail_of(longer),
        tail_of(heterogeneous_case(k, repaired())),
    );
}

/// Cases above 2e-2 rad, pinned so that a change is noticed. Both have the deepest graphs of
/// the 50 (max_i h_i = 14.4 and 9.3, h = (L+B)⁻¹1; min Re λ(L+B) = 0.076 and 0.128), the
/// tanh layer's floor ∝ ε max h of `docs/repaired_design.md` §5b; their measured causes
/// (`explain_case`: ε halved, horizon doubled) are printed by the full run and recorded in
/// `reports/heterogeneous/random_cases.txt`.
const KNOWN_ABOVE: &[u64] = &[24, 37];

/// The first 8 random cases (seeds 2000–2007).
#[test]
fn random_differing_arms_converge() {
    differing_arms_converge(8);
}

/// All 50 random cases (`scripts/design-evidence heterogeneous`).
#[test]
#[ignore = "the full evidence, 50 runs: scripts/design-evidence heterogeneous"]
fn random_differing_arms_converge_full() {
    differing_arms_converge(50);
}

/// Every arm equal to the leader's and no integral term: the feed-forward is identically zero
/// (hd-06), the leader observer is left out, and the run is the repaired design's bit for bit
/// (every state at the horizon and the summary's errors), continuous and sampled.
#[test]
fn identical_arms_give_the_repaired_design_bit_for_bit() {
    let sampled = Mode::Sampled {
        h: 1e-3,
        dt: 1e-4,
        noise_std: 0.0,
        quantum: 0.0,
        seed: 0,
    };
    for mode in [dopri5(), sampled] {
        let run_with = |design| {
            let s = Scenario {
                gains: Gains {
                    kc2: 40.0,
                    ..Gains::default()
                },
                horizon: 2.0,
                design,
                mode,
                ..Default::default()
            };
            run::run_scenario(&s).unwrap()
        };
        let (het, rep) = (run_with(heterogeneous(None)), run_with(repaired()));
        assert_eq!(het.final_state, rep.final_state);
        assert_eq!(het.summary.agents, rep.summary.agents);
        assert_eq!(het.series.to_csv(), rep.series.to_csv());
    }
}

/// The leader observer (hd-02) converges on the paper's example with differing arms: every
/// follower's estimate C η_i of q₀ is within 1e-9 rad over the last tenth (its error decays
/// like e^{−μ min Re λ t}, μ min Re λ = 2γ min Re λ ≈ 2.06/s here, from an error of ~1 at
/// t = 0: e^{−55} by 27 s, so the bound is the integration's, not the observer's).
#[test]
fn the_leader_observer_converges() {
    let r = run::run_scenario(&paper_example_differing_arms(heterogeneous(None))).unwrap();
    let tail = leader_observer_tail(&r);
    assert!(tail < 1e-9, "{tail}");
}

/// Output feedback: the correction rates and the leader observer's rate are functions of the
/// controller's own state, what it sensed (positions and P) and the messages only (in both
/// position loops; `sim_local_loop.rs` checks that the local loop reads only the neighbours'
/// η_j of their messages).
#[test]
fn the_design_takes_only_measurements_own_state_and_messages() {
    let _: fn(&Controller, &ControllerState, &Sensed, &NeighbourMessages) -> CorrectionRate =
        Controller::correction_rate;
    let _: fn(&Controller, &ControllerState, &NeighbourMessages) -> ExoState =
        Controller::leader_observer_rate;
}

/// The paper's example with differing arms (as above) whose controllers each know their arm
/// only to within ±5 % per parameter (`controller_robots`, seed 11), run 60 s.
fn with_model_error(design: Design) -> Scenario {
    let base = paper_example_differing_arms(design);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let controller_robots = base
        .robots
        .iter()
        .map(|(id, arm)| (id.clone(), varied_arm(&mut rng, arm, 0.05)))
        .collect();
    Scenario {
        controller_robots,
        horizon: 60.0,
        ..base
    }
}

/// A model error of ±5 % (measured): every design's positions then miss the 2e-2 target by far
/// (heterogeneous design: worst tail 2.38 rad over the last 6 s of 60 s). The cause is the
/// observer: (ob-03)/(ob-08) predict ż from the controller's model, so the model's error Δ
/// in ż biases ẑ by z̃ ≈ −(k_o1/k_o2) Δ, and the inner loop holds x' − x₀ ≈ −z̃/κ. Δ is not
/// constant: it turns with the leader's joint 1 (q₀₁ = 2t, gravity's error ∝ cos q₁), so the
/// integral term (rp-10), which removes a constant offset, barely changes it, while a
/// faster observer (k_o1 = 2ω, k_o2 = ω², ω = 10) shrinks it (measured: 2.38 → 0.54 rad;
/// ω = 30: 0.21). Pinned: above 2e-2 without and with β; β changes the worst tail by less
/// than 20 %; the faster observer divides it by at least 3.
#[test]
fn a_model_error_is_reduced_by_the_observer_not_by_the_integral_term() {
    let tail = |beta, observer: Option<(f64, f64)>| {
        let mut s = with_model_error(heterogeneous(beta));
        if let Some((ko1, ko2)) = observer {
            (s.gains.ko1, s.gains.ko2) = (ko1, ko2);
        }
        worst(&position_tails(&run::run_scenario(&s).unwrap()))
    };
    let (plain, integral, fast) = (
        tail(None, None),
        tail(Some(AUTO), None),
        tail(None, Some((20.0, 100.0))),
    );
    println!(
        "model error ±5 %: worst tail {plain} rad, with β auto {integral}, with k_o1 = 20, k_o2 = 100: {fast}"
    );
    assert!(plain > 2e-2 && integral > 2e-2, "{plain} {integral}");
    assert!((integral / plain - 1.0).abs() < 0.2, "{plain} {integral}");
    assert!(fast * 3.0 <= plain, "{plain} {fast}");
}

/// The extended-state observer (hd-09) on the ±5 % model error above, with the bandwidth
/// parameterisation k_o1 = 3ω, k_o2 = 3ω², k_o3 = ω³ (the three observer poles at −ω). It
/// estimates what the model misses in ż and the law cancels it, so the observer's bias of ẑ
/// goes (measured worst tails, without → with k_o3: ω = 10: 0.29 → 0.10 rad, ω = 20: 0.16 →
/// 0.033, ω = 40: 0.11 → 0.011). Pinned: at every ω the extended state at least halves the
/// worst tail of the same observer without it, and at ω = 40 it meets the 2e-2 target that the
/// observer without it misses.
#[test]
fn a_model_error_is_removed_by_the_extended_state_observer() {
    let tail = |omega: f64, extended: bool| {
        let mut s = with_model_error(Design::Heterogeneous {
            gamma: AUTO,
            mu: AUTO,
            beta: None,
            saturation: Some(0.5),
            ko3: extended.then_some(omega.powi(3)),
            position_loop: PositionLoop::Graph,
        });
        (s.gains.ko1, s.gains.ko2) = (3.0 * omega, 3.0 * omega * omega);
        worst(&position_tails(&run::run_scenario(&s).unwrap()))
    };
    for omega in [10.0, 20.0, 40.0] {
        let (without, with) = (tail(omega, false), tail(omega, true));
        println!("model error ±5 %, observer poles at −{omega}: worst tail {without} rad, with the extended state {with} rad");
        assert!(with * 2.0 <= without, "ω = {omega}: {without} {with}");
        if omega == 40.0 {
            assert!(with <= 2e-2 && without > 2e-2, "{without} {with}");
        }
    }
}

/// The seeded random case 2000 + k (as [`heterogeneous_case`]) whose controllers each know their
/// arm only to within ±5 % per parameter (seed 3000 + k), with the extended-state observer's
/// poles at −40 (k_o1 = 120, k_o2 = 4,800, k_o3 = 64,000) or, with `extended` false, the same
/// observer gains without d̂.
fn model_error_case(k: u64, extended: bool) -> Scenario {
    let omega: f64 = 40.0;
    let mut s = heterogeneous_case(
        k,
        Design::Heterogeneous {
            gamma: AUTO,
            mu: AUTO,
            beta: None,
            saturation: Some(0.5),
            ko3: extended.then_some(omega.powi(3)),
            position_loop: PositionLoop::Graph,
        },
    );
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3000 + k);
    s.controller_robots = s
        .robots
        .iter()
        .map(|(id, arm)| (id.clone(), varied_arm(&mut rng, arm, 0.05)))
        .collect();
    (s.gains.ko1, s.gains.ko2) = (3.0 * omega, 3.0 * omega * omega);
    s
}

/// `cases` seeded random cases with a ±5 % model error: every follower's position tail with the
/// extended-state observer ≤ 2e-2 rad except the pinned [`MODEL_ERROR_KNOWN_ABOVE`], and below
/// the tail of the same observer gains without d̂ in every case (measured over 50: 48 ≤ 2e-2
/// with d̂, typical 0.006–0.016 rad; 0 of 50 without, 0.024–0.15 rad).
fn model_error_is_removed(cases: u64) {
    let results = common::random_case::on_two_threads(cases, |k| {
        let tail_of = |s: Scenario| worst(&position_tails(&run::run_scenario(&s).unwrap()));
        (
            tail_of(model_error_case(k, true)),
            tail_of(model_error_case(k, false)),
        )
    });
    let above: Vec<u64> = (0..cases)
        .filter(|&k| results[k as usize].0 > 2e-2)
        .collect();
    println!(
        "model error ±5 %, extended-state observer (poles at −40): {cases} cases (seeds 2000..{}), {} with every tail ≤ 2e-2, above: {above:?}",
        2000 + cases - 1,
        cases as usize - above.len(),
    );
    for (k, (with, without)) in results.iter().enumerate() {
        println!(
            "model error case: seed {}, worst position tail {with:.3e} rad with d̂, {without:.3e} rad without",
            2000 + k
        );
    }
    let known: Vec<u64> = MODEL_ERROR_KNOWN_ABOVE
        .iter()
        .copied()
        .filter(|&k| k < cases)
        .collect();
    assert_eq!(above, known, "{results:?}");
    assert!(
        results.iter().all(|(with, without)| with < without),
        "{results:?}"
    );
}

/// Model-error cases above 2e-2 rad with the extended-state observer, pinned: the two deepest
/// graphs of the 50, the same two as without a model error ([`KNOWN_ABOVE`], the tanh floor).
const MODEL_ERROR_KNOWN_ABOVE: &[u64] = &[24, 37];

/// The first 4 model-error cases (seeds 2000–2003).
#[test]
fn random_model_error_is_removed() {
    model_error_is_removed(4);
}

/// All 50 model-error cases (`scripts/design-evidence heterogeneous`).
#[test]
#[ignore = "the full evidence, 50 runs: scripts/design-evidence heterogeneous"]
fn random_model_error_is_removed_full() {
    model_error_is_removed(50);
}

/// The extended-state observer in the sampled mode (h = 1e-3 s, d̂ advanced by one Euler step
/// per sample, ωh = 0.02): with the poles at −20 it at least halves the worst tail of the
/// ±5 % model error, as in the continuous mode.
#[test]
fn sampled_extended_state_observer_reduces_a_model_error() {
    let omega: f64 = 20.0;
    let tail = |ko3| {
        let mut s = with_model_error(Design::Heterogeneous {
            gamma: AUTO,
            mu: AUTO,
            beta: None,
            saturation: Some(0.5),
            ko3,
            position_loop: PositionLoop::Graph,
        });
        (s.gains.ko1, s.gains.ko2) = (3.0 * omega, 3.0 * omega * omega);
        s.mode = Mode::Sampled {
            h: 1e-3,
            dt: 1e-4,
            noise_std: 0.0,
            quantum: 0.0,
            seed: 0,
        };
        worst(&position_tails(&run::run_scenario(&s).unwrap()))
    };
    let (without, with) = (tail(None), tail(Some(omega.powi(3))));
    println!("sampled, model error ±5 %, poles at −{omega}: worst tail {without} rad, with the extended state {with} rad");
    assert!(with * 2.0 <= without, "{without} {with}");
}

/// The sampled mode (h = 1e-3, plant RK4 step 1e-4) on the paper's example with differing
/// arms, 15 s: the sampled tanh layer leaves a larger floor than the continuous run (the
/// repaired design's sampled runs on identical arms end at 0.02–0.07 rad, `sim_repair.rs`);
/// pinned: every tail below 0.1 rad, and below the sampled repaired design's worst tail on the
/// same arms.
#[test]
fn sampled_differing_arms_converge() {
    let sampled = |design| Scenario {
        horizon: 15.0,
        mode: Mode::Sampled {
            h: 1e-3,
            dt: 1e-4,
            noise_std: 0.0,
            quantum: 0.0,
            seed: 0,
        },
        ..paper_example_differing_arms(design)
    };
    let het = position_tails(&run::run_scenario(&sampled(heterogeneous(None))).unwrap());
    let rep = position_tails(&run::run_scenario(&sampled(repaired())).unwrap());
    println!("sampled, arms ±25 %: heterogeneous tails {het:?}, repaired tails {rep:?}");
    assert!(worst(&het) < 0.1, "{het:?}");
    assert!(worst(&het) < worst(&rep), "{het:?} {rep:?}");
}

/// Bad design input is refused naming the field and the condition, before any run.
#[test]
fn bad_heterogeneous_input_names_the_field() {
    let err = |json: &str| {
        let s: Scenario = serde_json::from_str(json).unwrap();
        s.prepare().unwrap_err().to_string()
    };
    let design = r#""design": {"kind": "heterogeneous", "gamma": "auto", "mu": "auto"}"#;
    let arm = r#"{"m1": 0.6, "m2": 0.4, "l1": 0.4, "l2": 0.3, "lc1": 0.2, "lc2": 0.15, "j1": 0.0067, "j2": 0.003, "g": 9.8}"#;
    let bad_arm = arm.replace("0.6", "-0.6");
    let sine = r#"{"amplitude": 0.1, "omega": 1.0}"#;
    let nine_sines = format!("[{}]", [sine; 9].join(", "));
    let cases = [
        (
            r#"{"design": {"kind": "heterogeneous", "gamma": "auto", "mu": 0}}"#.to_string(),
            "design.mu",
        ),
        (
            r#"{"design": {"kind": "heterogeneous", "gamma": "auto", "mu": "auto", "beta": -1}}"#
                .to_string(),
            "design.beta",
        ),
        (
            r#"{"design": {"kind": "heterogeneous", "gamma": -2, "mu": "auto"}}"#.to_string(),
            "design.gamma",
        ),
        (
            format!(
                r#"{{{design}, "robots": {{"1": {arm}}}, "leader": {{"trajectory": {{"q1": {{}}, "q2": {{"sinusoids": {nine_sines}}}}}}}}}"#
            ),
            "leader.trajectory",
        ),
        (
            format!(r#"{{{design}, "controller_robots": {{"9": {arm}}}}}"#),
            "controller_robots.9",
        ),
        (
            format!(r#"{{{design}, "controller_robots": {{"1": {bad_arm}}}}}"#),
            "controller_robots.1",
        ),
    ];
    for (json, field) in cases {
        let message = err(&json);
        assert!(
            message.contains(&format!("`{field}`")),
            "{field}: {message}"
        );
    }
}

/// Max over the entries of |a − b|.
fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// `s` run with `integrator`: its counts and final state.
fn final_state(s: &Scenario, integrator: Integrator) -> (Stats, Vec<f64>) {
    let s = Scenario {
        mode: Mode::Continuous { integrator },
        ..s.clone()
    };
    let r = run::run_scenario(&s).unwrap();
    (r.stats, r.final_state)
}

fn tolerances(rtol: f64, atol: f64) -> Tolerances {
    Tolerances {
        rtol,
        atol,
        max_steps: 10_000_000,
    }
}

/// The sparse BDF on the analytic Jacobian of the heterogeneous design (leader observer,
/// feed-forward, integral term) on the paper's example with differing arms over 2 s: at
/// rtol = atol = 1e-12 it ends within 1e-6 of DoPri5 at 1e-13 (the bound of the paper loop's
/// comparison in sim_stiff.rs), and tightening from 1e-10 shrinks the difference at least
/// tenfold, so the agreement is convergence.
#[test]
fn the_sparse_bdf_agrees_with_dopri5_at_tight_tolerance() {
    let s = Scenario {
        horizon: 2.0,
        ..paper_example_differing_arms(heterogeneous(Some(AUTO)))
    };
    let (_, reference) = final_state(&s, Integrator::Dopri5(tolerances(1e-13, 1e-13)));
    let by = |t| final_state(&s, Integrator::BdfSparse(tolerances(t, t)));
    let ((loose_stats, loose), (_, tight)) = (by(1e-10), by(1e-12));
    assert!(loose_stats.factorisations > 0, "{loose_stats:?}");
    let (loose, tight) = (max_diff(&loose, &reference), max_diff(&tight, &reference));
    println!("sparse BDF against DoPri5 1e-13: {loose:e} at 1e-10, {tight:e} at 1e-12");
    assert!(tight < 1e-6, "final-state difference {tight:e}");
    assert!(
        tight < loose / 10.0,
        "{loose:e} at 1e-10, {tight:e} at 1e-12"
    );
}

/// `auto` at rtol = 1e-6, atol = 1e-8 on `s` hands over to the BDF (it factorises) on the
/// heterogeneous design's analytic Jacobian and ends as close to DoPri5 at 1e-12 as DoPri5 at
/// its own tolerance, within 2× (the loop's neutral modes carry the global error of both).
fn auto_as_accurate_as_dopri5(name: &str, s: &Scenario) {
    let loose = tolerances(1e-6, 1e-8);
    let (_, reference) = final_state(s, Integrator::Dopri5(tolerances(1e-12, 1e-12)));
    let (explicit, by_dopri5) = final_state(s, Integrator::Dopri5(loose));
    let (stats, by_auto) = final_state(s, Integrator::Auto(loose));
    let (err, explicit_err) = (
        max_diff(&by_auto, &reference),
        max_diff(&by_dopri5, &reference),
    );
    println!(
        "{name}: auto {err:e} ({} evaluations, {} factorisations), DoPri5 {explicit_err:e} ({} evaluations)",
        stats.rhs_evaluations, stats.factorisations, explicit.rhs_evaluations
    );
    assert!(stats.factorisations > 0, "{name}: no hand-over: {stats:?}");
    assert!(
        err <= 2.0 * explicit_err,
        "{name}: auto {err:e}, DoPri5 {explicit_err:e}"
    );
}

/// `auto` on the heterogeneous design with the integral term over 4 s: the paper's example
/// with differing arms (69 states: the sparse BDF takes over), and three of its followers in
/// a chain (52 states: the dense BDF on the same analytic Jacobian).
#[test]
fn auto_runs_the_heterogeneous_design_on_its_analytic_jacobian() {
    let four = Scenario {
        horizon: 4.0,
        ..paper_example_differing_arms(heterogeneous(Some(AUTO)))
    };
    let three = Scenario {
        graph: elsync::sim::scenario::ScenarioGraph::from_value(
            &serde_json::json!({"leader": "0", "followers": ["1", "2", "3"], "edges": [
            {"from": "0", "to": "1"}, {"from": "1", "to": "2"}, {"from": "2", "to": "3"}]}),
        )
        .unwrap(),
        robots: four
            .robots
            .iter()
            .take(3)
            .map(|(k, v)| (k.clone(), *v))
            .collect(),
        ..four.clone()
    };
    auto_as_accurate_as_dopri5("paper example, 4 followers", &four);
    auto_as_accurate_as_dopri5("chain of 3", &three);
}
