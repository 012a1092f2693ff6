//! The repaired design (`docs/repaired_design.md`, rp-01…rp-12) in the closed
//! loop: convergence of q_i → q₀ on the paper's example, the outer loop's rate (rp-07), seeded
//! random graphs, the paper's design unchanged, the sampled mode, and the scenario checks.
//!
//! The default tests run a few of the seeded random cases; the full sets (50 identical-arm and
//! 20 heterogeneous cases) are the `#[ignore]`d `*_full` tests, run by `scripts/design-evidence repair`,
//! which commits their printed figures to `reports/repair/random_cases.txt`.
//!
//! The tanh(s/ε) boundary layer (ε = 0.01) leaves a residual ~1e-2 rad below which the position
//! error stops decaying (design doc §5): the convergence thresholds below are stated against it.

use elsync::sim::controller::{
    Controller, ControllerState, CorrectionRate, NeighbourMessages, Sensed,
};
use elsync::sim::correction::{Auto, Design, GammaSpec};
use elsync::sim::run::{self, Run};
use elsync::sim::scenario::{Mode, Scenario};

/// The repaired design with the proposed γ (rp-09) and saturation 0.5 rad (rp-12).
fn repaired() -> Design {
    Design::Repaired {
        gamma: GammaSpec::Auto(Auto::Auto),
        saturation: Some(0.5),
    }
}

mod common;

use common::random_case::{paper_example, position_tails};

fn peak_torque(r: &Run) -> f64 {
    r.summary
        .agents
        .iter()
        .map(|a| a.peak_torque)
        .fold(0.0, f64::max)
}

/// (a) Every follower's position error over the last tenth ≤ 1e-2 rad, the design's target with
/// ε = 0.01 (prototype: 0.0050–0.0091); and (b) on the same run, the measured decay rate of
/// max_i |q_i1 − q_01| is within a factor 2 of the predicted γ·min Re λ(L+B) (rp-07; prototype:
/// 0.91 against 1.03). The fit is least squares on ln e over [2 s, first time e < 5e-2]: after
/// the initial transient, above 5× the tanh floor.
#[test]
fn paper_example_positions_converge_at_the_predicted_rate() {
    let prepared = paper_example(repaired()).prepare().unwrap();
    let gamma = prepared.correction().unwrap().gamma;
    let m = elsync_gains::matrices::GraphMatrices::new(&prepared.checked().graph);
    let min_re = elsync_gains::repair::outer_spectrum(&m).unwrap().min_re;
    let predicted = gamma * min_re;
    let r = run::run(&prepared).unwrap();
    let tails = position_tails(&r);
    println!(
        "repaired: position tails {tails:?}, peak torque {}",
        peak_torque(&r)
    );
    assert!(tails.iter().all(|&e| e <= 1e-2), "{tails:?}");
    let s = &r.series;
    let e: Vec<(f64, f64)> =
        s.t.values
            .iter()
            .enumerate()
            .map(|(k, &t)| {
                let q01 = s.leader.q.values[k][0];
                let worst = s
                    .followers
                    .iter()
                    .map(|f| (f.q.values[k][0] - q01).abs())
                    .fold(0.0, f64::max);
                (t, worst)
            })
            .collect();
    let window: Vec<(f64, f64)> = e
        .iter()
        .filter(|&&(t, _)| t >= 2.0)
        .take_while(|&&(_, v)| v >= 5e-2)
        .map(|&(t, v)| (t, v.ln()))
        .collect();
    assert!(window.len() > 100, "window too short: {}", window.len());
    let measured = -slope(&window);
    println!(
        "gamma {gamma}, predicted rate {predicted}, measured {measured} over [{}, {}] s",
        window[0].0,
        window.last().unwrap().0
    );
    let ratio = measured / predicted;
    assert!((0.5..=2.0).contains(&ratio), "ratio {ratio}");
}

/// Least-squares slope of y over t.
fn slope(p: &[(f64, f64)]) -> f64 {
    let n = p.len() as f64;
    let (mt, my) = p
        .iter()
        .fold((0.0, 0.0), |(a, b), &(t, y)| (a + t / n, b + y / n));
    let (sty, stt) = p.iter().fold((0.0, 0.0), |(a, b), &(t, y)| {
        (a + (t - mt) * (y - my), b + (t - mt) * (t - mt))
    });
    sty / stt
}

/// (d) The paper's design on the same scenario keeps its q₁ offsets (the defect being
/// repaired: some follower ends ≥ 0.1 rad away; 10 s suffice, the offsets are constant once x
/// and z have converged, observed 0.5–5.6 rad), and `{"kind": "paper"}` is bit for bit the
/// default.
#[test]
fn paper_design_unchanged_keeps_offsets() {
    let s = Scenario {
        horizon: 10.0,
        ..paper_example(Design::Paper)
    };
    let r = run::run_scenario(&s).unwrap();
    let tails = position_tails(&r);
    println!(
        "paper: position tails {tails:?}, peak torque {}",
        peak_torque(&r)
    );
    assert!(tails.iter().any(|&e| e >= 0.1), "{tails:?}");
    let explicit: Scenario = serde_json::from_str(r#"{"design": {"kind": "paper"}}"#).unwrap();
    let short = |s: Scenario| {
        run::run_scenario(&Scenario { horizon: 0.5, ..s })
            .unwrap()
            .final_state
    };
    assert_eq!(short(explicit), short(Scenario::default()));
}

/// (e) The sampled mode (h = 1e-3, plant RK4 step 1e-4) with the repair: observed tails
/// 0.042–0.072 rad over 30 s, NOT the continuous run's ≤ 1e-2 (with ε = 0.01,
/// h·k_c3/ε·λ(L+B) ~ 1, see `sim_modes.rs`: the sampled tanh layer, not the correction, is the
/// suspect; not analysed). Pinned: every tail < 0.1 rad, far below the paper's design's
/// offsets (≥ 0.2 rad). 15 s: at the predicted rate ~1/s the initial ~3 rad error is below
/// 1e-5 of itself by 12 s, so the last tenth is on the floor (observed 0.020–0.036 rad).
#[test]
fn sampled_repaired_converges() {
    let s = Scenario {
        horizon: 15.0,
        mode: Mode::Sampled {
            h: 1e-3,
            dt: 1e-4,
            noise_std: 0.0,
            quantum: 0.0,
            seed: 0,
        },
        ..paper_example(repaired())
    };
    let r = run::run_scenario(&s).unwrap();
    let tails = position_tails(&r);
    println!("sampled repaired: position tails {tails:?}");
    assert!(tails.iter().all(|&e| e < 0.1), "{tails:?}");
}

/// (f) Output feedback: the correction rate is a function of what the controller sensed (from
/// a `Measurement`: positions and P) and of the messages only.
#[test]
fn correction_takes_only_measurements_and_messages() {
    let _: fn(&Controller, &ControllerState, &Sensed, &NeighbourMessages) -> CorrectionRate =
        Controller::correction_rate;
}

/// A seeded random case of [`common::random_case`] with the repaired design: arms identical or
/// ±20 % per physical parameter; the horizon of [`horizon_for`].
fn random_case(seed: u64, heterogeneous: bool) -> Scenario {
    let spread = heterogeneous.then_some(0.2);
    let mut s = common::random_case::random_case(seed, spread, repaired());
    s.horizon = horizon_for(&s);
    s
}

/// max(20 s, 12 / (γ min Re λ(L+B))): long enough for the predicted outer-loop decay (rp-07)
/// to reach e^{−12} of the initial error (the rule rp-09 gives a rate 0.8κ ≈ 1.03/s unless
/// its fast-mode limit 12κ/max|λ| binds, on dense graphs).
fn horizon_for(s: &Scenario) -> f64 {
    (12.0 / predicted_rate(s)).max(20.0)
}

/// γ min Re λ(L+B) (rp-07) of the scenario's graph, with γ of (rp-09).
fn predicted_rate(s: &Scenario) -> f64 {
    let prepared = s.prepare().unwrap();
    let m = elsync_gains::matrices::GraphMatrices::new(&prepared.checked().graph);
    elsync_gains::repair::propose(&m, s.gains.kappa)
        .unwrap()
        .predicted_rate
}

/// One random case's worst follower (largest position tail).
#[derive(Debug, Clone, Copy)]
struct Worst {
    /// Its position tail (rad).
    tail: f64,
    /// The summary's fitted decay rate of its position error (1/s), `None` where the fit is
    /// not an exponential decay.
    fitted_rate: Option<f64>,
}

/// The worst follower of each of `cases` random cases (seeds 1000 + k), in the order of k.
fn random_worst(cases: u64, heterogeneous: bool) -> Vec<Worst> {
    let run_one = move |k: u64| {
        let r = run::run_scenario(&random_case(1000 + k, heterogeneous)).unwrap();
        let e = r
            .summary
            .agents
            .iter()
            .map(|a| a.errors["position"])
            .max_by(|a, b| a.tail_max.total_cmp(&b.tail_max))
            .unwrap();
        Worst {
            tail: e.tail_max,
            fitted_rate: e.decay_rate,
        }
    };
    common::random_case::on_two_threads(cases, run_one)
}

/// (c) `cases` seeded random cases with identical arms: every follower's position error over
/// the last tenth of the horizon ([`horizon_for`]) ≤ 2e-2 rad except the pinned
/// [`KNOWN_ABOVE`] (twice the tanh floor ~1e-2, which oscillates between ~1e-3 and ~1e-2; the
/// prototype's worst identical case ended at 1.01e-2). Each case above is printed with its
/// predicted rate, e-foldings over the horizon and fitted rate (slow or stuck).
fn identical_arms_converge(cases: u64) {
    let worst_followers = random_worst(cases, false);
    let tails: Vec<f64> = worst_followers.iter().map(|w| w.tail).collect();
    let worst = tails.iter().copied().fold(0.0, f64::max);
    let above: Vec<u64> = (0..cases).filter(|&k| tails[k as usize] > 2e-2).collect();
    println!(
        "identical arms: {cases} cases (seeds 1000..{}), {} with tail ≤ 2e-2, above: {above:?}, worst tail {worst}, tails {tails:?}",
        1000 + cases - 1,
        cases as usize - above.len()
    );
    for &k in &above {
        let s = random_case(1000 + k, false);
        let rate = predicted_rate(&s);
        let w = worst_followers[k as usize];
        println!(
            "identical arms: above 2e-2: case {k} (seed {}), tail {}, predicted rate γ·min Re λ {rate} 1/s, {} e-foldings over the {} s horizon, fitted rate {} 1/s",
            1000 + k,
            w.tail,
            rate * s.horizon,
            s.horizon,
            w.fitted_rate
                .map_or("none (no decay to fit)".to_string(), |r| r.to_string())
        );
    }
    let known: Vec<u64> = KNOWN_ABOVE.iter().copied().filter(|&k| k < cases).collect();
    assert_eq!(above, known, "{tails:?}");
}

/// (c) The first 12 random identical-arm cases (seeds 1000–1011).
#[test]
fn random_identical_arms_converge() {
    identical_arms_converge(12);
}

/// (c) All 50 random identical-arm cases (`scripts/design-evidence repair`).
#[test]
#[ignore = "the full evidence, ~50 runs: scripts/design-evidence repair"]
fn random_identical_arms_converge_full() {
    identical_arms_converge(50);
}

/// Seed 1000 + 22 ends at 2.6e-2 rad (2.4e-2 with a 20 s horizon), above the 2e-2 threshold:
/// a residual floor, not a slow decay (observed: its error decays at 0.39/s, predicted 0.415/s,
/// over 2–12 s, then oscillates between 0.7e-2 and 2.6e-2 from 15 s to 90 s, the same tail
/// at 90 s). Its graph has the largest max_i h_i, h = (L+B)⁻¹1, of the 50 (12.8; min Re λ =
/// 0.092), and over the 50 cases ln tail correlates with ln max h_i (r = 0.94, tail/max h
/// 1.2e-3–3.5e-3); within the case each follower's tail is (1.94–2.05)e-3·h_i: a common
/// residual in the local disagreements, mapped through (L+B)⁻¹, so the tanh floor grows with
/// the graph's depth (ε = 0.005 halves it: worst tail 1.38e-2). Pinned so that any change is
/// noticed. (Earlier pinned as "11": its
/// index in a list that held the even cases first, then the odd ones.)
const KNOWN_ABOVE: &[u64] = &[22];

/// (c) Heterogeneous arms (±20 %) are known not to converge with this design (rp-11: a forcing
/// ∝ the leader's velocity). Pinned verdict, so that a fix is noticed: every run completes
/// (the simulator stops a diverging run with an error) with a bounded residual (< 100 rad; the
/// q₁ error is not wrapped, observed up to 14 rad) and every case ends above 1e-2 (observed:
/// 20 of 20, 0.19–14 rad).
fn heterogeneous_arms_pinned_verdict(cases: u64) {
    let tails: Vec<f64> = random_worst(cases, true).iter().map(|w| w.tail).collect();
    let above = tails.iter().filter(|&&e| e > 1e-2).count();
    println!(
        "heterogeneous arms: {above} of {} above 1e-2, tails {tails:?}",
        tails.len()
    );
    assert!(tails.iter().all(|&e| e < 100.0), "{tails:?}");
    assert_eq!(above, tails.len(), "{tails:?}");
}

/// (c) The first 4 heterogeneous cases.
#[test]
fn random_heterogeneous_arms_pinned_verdict() {
    heterogeneous_arms_pinned_verdict(4);
}

/// (c) All 20 heterogeneous cases (`scripts/design-evidence repair`).
#[test]
#[ignore = "the full evidence, 20 runs: scripts/design-evidence repair"]
fn random_heterogeneous_arms_pinned_verdict_full() {
    heterogeneous_arms_pinned_verdict(20);
}

/// Bad designs are rejected naming the field.
#[test]
fn bad_design_fields_are_named() {
    let err = |json: &str| {
        let s: Scenario = serde_json::from_str(json).unwrap();
        s.prepare().unwrap_err().to_string()
    };
    let g = err(r#"{"design": {"kind": "repaired", "gamma": -1.0, "saturation": 0.5}}"#);
    assert!(g.contains("design.gamma"), "{g}");
    let c = err(r#"{"design": {"kind": "repaired", "gamma": 2.0, "saturation": 0.0}}"#);
    assert!(c.contains("design.saturation"), "{c}");
    let unknown = serde_json::from_str::<Scenario>(
        r#"{"design": {"kind": "repaired", "gamma": 2.0, "beta": 1.0}}"#,
    );
    assert!(unknown.is_err());
    let word =
        serde_json::from_str::<Scenario>(r#"{"design": {"kind": "repaired", "gamma": "fast"}}"#);
    assert!(word.is_err());
}
