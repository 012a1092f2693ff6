//! The closed loop's analytic Jacobian (`elsync::sim::jacobian`): the emitted
//! per-follower rhs against `ClosedLoop::rhs`, and the assembled Jacobian against central
//! differences of `ClosedLoop::rhs`, at seeded random states, on the paper's graph (paper
//! design; tanh, sat and sign), on a directed ring of 20 with the repaired design
//! (heterogeneous arms, so that a receiver's and a sender's x₂ maps differ), and with the
//! heterogeneous design (leader observer, feed-forward, integral term) and model errors
//! (`controller_robots`) on rings and random digraphs.

use elsync::integrate::colouring::ColouredDifference;
use elsync::integrate::jacobian::SparseJacobian;
use elsync::integrate::OdeSystem;
use elsync::model::RobotParams;
use elsync::sim::closed_loop::ClosedLoop;
use elsync::sim::controller::Switching;
use elsync::sim::correction::{Auto, Design, GammaSpec, PositionLoop};
use elsync::sim::jacobian::LoopJacobian;
use elsync::sim::layout;
use elsync::sim::scenario::{Scenario, ScenarioGraph};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The emitted rhs and `ClosedLoop::rhs` compute the same formulas, except that the received
/// messages enter as the sums d_i x'_i − Σ a_ij x'_j instead of Σ a_ij (x'_i − x'_j) (and the
/// same for ẑ', q₁, X₂): a reordering whose rounding is a few ε times the terms (|x'|, |ẑ'| ≲ 20
/// here, times gains ≲ 40 / ε_tanh = 4000), against rates of size ~10²–10⁵. 1e-12 of the
/// entry (floored at 1e-12 of the block's largest entry, for entries that cancel) is ~5000 ε:
/// far above that rounding, far below any wrong term or operand.
const RHS_TOLERANCE: f64 = 1e-12;

/// Central differences with step h_k = ε^{1/3} max(1, |y_k|) ≈ 6e-6 err by the truncation
/// h²/6 |∂³f| plus the rounding ε |f| / h. The rates are sums of terms up to
/// k_c3/ε_tanh ≈ 10³–10⁴ times O(1) quantities, so both are ~1e-6 of the row's largest
/// entry at worst (tanh(s/ε) has ∂³ ~ 1/ε³, for ε = 0.01 a factor 10⁶ on h² ≈ 4e-11). An
/// entry passes when |analytic − fd| ≤ 1e-5 (|analytic| + 1e-3 · row max); the smallest
/// blocks that the chain rule adds (two-hop, leader, x₂-map columns) are checked to lie far
/// above that floor in `every_block_of_the_chain_rule_is_above_the_tolerance`, so a missing
/// or wrong block fails.
const FD_RELATIVE: f64 = 1e-5;
/// The floor of the FD tolerance, relative to the row's largest entry.
const FD_ROW_FLOOR: f64 = 1e-3;

fn paper(switching: Switching) -> Scenario {
    Scenario {
        switching,
        ..Default::default()
    }
}

/// A directed ring 1 → 2 → … → n → 1 with the leader pinning follower 1, the repaired
/// design (γ auto, saturation `saturation`) and arms whose parameters vary by ±20 %.
fn ring(n: usize, saturation: Option<f64>) -> Scenario {
    let design = Design::Repaired {
        gamma: GammaSpec::Auto(Auto::Auto),
        saturation,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(20);
    let edges = (0..n).map(|k| (k, (k + 1) % n)).collect();
    network(n, edges, &[0], design, &mut rng)
}

/// The heterogeneous design (γ, μ auto, saturation 0.5), with the integral term (β auto) when
/// `integral`.
fn heterogeneous(integral: bool) -> Design {
    Design::Heterogeneous {
        gamma: GammaSpec::Auto(Auto::Auto),
        mu: GammaSpec::Auto(Auto::Auto),
        beta: integral.then_some(GammaSpec::Auto(Auto::Auto)),
        saturation: Some(0.5),
        ko3: None,
        position_loop: PositionLoop::Graph,
    }
}

/// `s` with every other follower's controller taking its arm to be the true one with each
/// parameter off by a factor in [0.9, 1.1] (a model error).
fn with_model_error(mut s: Scenario, seed: u64) -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let ids: Vec<String> = s.robots.keys().cloned().collect();
    for id in ids.iter().step_by(2) {
        let factors = std::array::from_fn(|_| rng.random_range(0.9..1.1));
        let model = s.robots[id].scaled(&factors);
        s.controller_robots.insert(id.clone(), model);
    }
    s
}

/// The directed ring of [`ring`] with `design`.
fn ring_with(n: usize, design: Design, seed: u64) -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let edges = (0..n).map(|k| (k, (k + 1) % n)).collect();
    network(n, edges, &[0], design, &mut rng)
}

/// A seeded random digraph of `n` followers: follower k > 0 hears one of 0..k (so that every
/// follower is reachable from the leader, which pins followers 0 and, if it is not 0, one
/// more), and each follower hears one more random follower with probability 1/2; heterogeneous
/// arms as in [`ring`].
fn random_digraph(n: usize, design: Design, seed: u64) -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut edges = Vec::new();
    for k in 1..n {
        edges.push((rng.random_range(0..k), k));
    }
    for k in 0..n {
        let j = rng.random_range(0..n);
        if rng.random_bool(0.5) && j != k && !edges.contains(&(j, k)) {
            edges.push((j, k));
        }
    }
    let pinned = [0, rng.random_range(0..n)];
    let pinned = if pinned[1] == 0 {
        &pinned[..1]
    } else {
        &pinned[..]
    };
    network(n, edges, pinned, design, &mut rng)
}

/// A scenario of `n` followers (ids "1", …), the edges (from, to) between them with random
/// weights in [0.5, 2], the leader "0" pinning `pinned` with weight 1, arms whose parameters
/// vary by ±20 %.
fn network(
    n: usize,
    edges: Vec<(usize, usize)>,
    pinned: &[usize],
    design: Design,
    rng: &mut ChaCha8Rng,
) -> Scenario {
    let ids: Vec<String> = (1..=n).map(|k| k.to_string()).collect();
    let mut links: Vec<_> = pinned
        .iter()
        .map(|&k| serde_json::json!({"from": "0", "to": ids[k], "weight": 1.0}))
        .collect();
    for (from, to) in edges {
        let weight = rng.random_range(0.5..2.0);
        links.push(serde_json::json!({"from": ids[from], "to": ids[to], "weight": weight}));
    }
    let robots = ids
        .iter()
        .map(|id| {
            let mut r = RobotParams::paper();
            for v in [
                &mut r.m1, &mut r.m2, &mut r.l1, &mut r.lc1, &mut r.lc2, &mut r.j2,
            ] {
                *v *= rng.random_range(0.8..1.2);
            }
            (id.clone(), r)
        })
        .collect();
    Scenario {
        graph: ScenarioGraph::from_value(
            &serde_json::json!({"leader": "0", "followers": ids, "edges": links}),
        )
        .unwrap(),
        robots,
        design,
        ..Default::default()
    }
}

/// A random state of the closed loop: angles in [−π, π], velocities and observer states of
/// size ≲ 2, path integrals ≲ 5, corrections ≲ 0.5, σ and η ≲ 2, and a random time in
/// [0, 20].
fn random_state(sys: &ClosedLoop, rng: &mut ChaCha8Rng) -> (f64, Vec<f64>) {
    let n = sys.len();
    let mut y = vec![0.0; sys.dim()];
    let pi = std::f64::consts::PI;
    for i in 0..n {
        let b = i * layout::STRIDE;
        for k in 0..layout::STRIDE {
            y[b + k] = match k {
                0 | 1 => rng.random_range(-pi..pi),
                layout::PATH => rng.random_range(-5.0..5.0),
                _ => rng.random_range(-2.0..2.0),
            };
        }
    }
    y[layout::leader_path_index(n)] = rng.random_range(-5.0..5.0);
    let tracking = layout::tracking_index(n, 0, sys.agents.blocks);
    for (k, v) in y
        .iter_mut()
        .enumerate()
        .skip(layout::leader_path_index(n) + 1)
    {
        // σ and η (the tracking block): of the size of the leader's [2t, 2, sin t, cos t].
        let size = if k < tracking { 0.5 } else { 2.0 };
        *v = rng.random_range(-size..size);
    }
    (rng.random_range(0.0..20.0), y)
}

fn closed_loop(s: &Scenario) -> ClosedLoop {
    ClosedLoop::new(&s.prepare().expect("a valid scenario"))
}

/// The worst error of the emitted rhs against `ClosedLoop::rhs` over `states` random states,
/// relative to max(|entry|, 1e-12 · block max) as `RHS_TOLERANCE` says.
fn rhs_error(s: &Scenario, states: usize, seed: u64) -> f64 {
    let mut sys = closed_loop(s);
    let mut jac = LoopJacobian::new(&sys.agents);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (n, corrected) = (sys.len(), sys.agents.blocks.corrected);
    let mut worst: f64 = 0.0;
    for _ in 0..states {
        let (t, y) = random_state(&sys, &mut rng);
        let mut dy = vec![0.0; sys.dim()];
        sys.rhs(t, &y, &mut dy);
        let points = jac.points(&sys.agents, t, &y).to_vec();
        for (i, p) in points.iter().enumerate() {
            let emitted = jac.follower_rhs(i, p);
            let mut expected: Vec<f64> = dy[i * layout::STRIDE..(i + 1) * layout::STRIDE].to_vec();
            let w = layout::correction(&dy, n, i);
            expected.extend(if corrected { w } else { [0.0; 2] });
            if emitted.len() > expected.len() {
                // The tracking functions' σ̇ (zero without the tracking block).
                expected.extend(layout::tracking(&dy, n, i, sys.agents.blocks).sigma);
            }
            assert_eq!(emitted.len(), expected.len(), "follower {i}");
            let block_max = expected.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            for (k, (a, b)) in emitted.iter().zip(&expected).enumerate() {
                let err = (a - b).abs() / b.abs().max(1e-12 * block_max).max(f64::MIN_POSITIVE);
                assert!(a.is_finite(), "follower {i} entry {k}: {a}");
                worst = worst.max(err);
            }
        }
    }
    worst
}

/// The cases of the rhs and central-difference comparisons: the paper's graph and design
/// with each switching function, the repaired ring of 20 with and without saturation, and
/// [`heterogeneous_cases`].
fn cases() -> Vec<(&'static str, Scenario)> {
    let mut cases = vec![
        ("paper, tanh", paper(Switching::Tanh { epsilon: 0.01 })),
        ("paper, sat", paper(Switching::Sat { epsilon: 0.5 })),
        ("paper, sign", paper(Switching::Sign)),
        ("ring 20 repaired, c = 0.5", ring(20, Some(0.5))),
        ("ring 20 repaired, no saturation", ring(20, None)),
    ];
    cases.extend(heterogeneous_cases());
    cases
}

/// Seeded random cases of the heterogeneous design (arms ±20 %, so the feed-forward is
/// nonzero) and of model errors: a ring of 20 with and without the integral term, a random
/// digraph of 12 with each switching function, and model errors in the paper's, the repaired
/// and the heterogeneous design.
fn heterogeneous_cases() -> Vec<(&'static str, Scenario)> {
    let digraph = |switching, seed| Scenario {
        switching,
        ..random_digraph(12, heterogeneous(true), seed)
    };
    vec![
        (
            "ring 20 heterogeneous",
            ring_with(20, heterogeneous(false), 21),
        ),
        (
            "ring 20 heterogeneous, β",
            ring_with(20, heterogeneous(true), 22),
        ),
        (
            "digraph 12 heterogeneous, β, tanh",
            digraph(Switching::Tanh { epsilon: 0.01 }, 23),
        ),
        (
            "digraph 12 heterogeneous, β, sat",
            digraph(Switching::Sat { epsilon: 0.5 }, 24),
        ),
        (
            "digraph 12 heterogeneous, β, sign",
            digraph(Switching::Sign, 25),
        ),
        (
            "ring 20 paper, model error",
            with_model_error(ring_with(20, Design::Paper, 26), 1),
        ),
        (
            "ring 20 repaired, model error",
            with_model_error(ring(20, Some(0.5)), 2),
        ),
        (
            "digraph 12 heterogeneous, β, model error",
            with_model_error(random_digraph(12, heterogeneous(true), 27), 3),
        ),
    ]
}

#[test]
fn the_emitted_rhs_is_the_closed_loop_rhs() {
    for (name, s) in cases() {
        let worst = rhs_error(&s, 20, 7);
        println!("{name}: worst relative rhs difference {worst:e}");
        assert!(worst <= RHS_TOLERANCE, "{name}: {worst:e}");
    }
}

/// Central differences of `ClosedLoop::rhs` at (t, y), dense row-major.
fn central_differences(sys: &mut ClosedLoop, t: f64, y: &[f64]) -> Vec<f64> {
    let dim = sys.dim();
    let mut j = vec![0.0; dim * dim];
    let (mut plus, mut minus) = (vec![0.0; dim], vec![0.0; dim]);
    let mut z = y.to_vec();
    for c in 0..dim {
        let h = f64::EPSILON.cbrt() * y[c].abs().max(1.0);
        z[c] = y[c] + h;
        sys.rhs(t, &z, &mut plus);
        z[c] = y[c] - h;
        sys.rhs(t, &z, &mut minus);
        z[c] = y[c];
        for r in 0..dim {
            j[r * dim + c] = (plus[r] - minus[r]) / (2.0 * h);
        }
    }
    j
}

/// The worst ratio |analytic − fd| / tolerance over `states` random states (≤ 1 passes).
fn jacobian_error(s: &Scenario, states: usize, seed: u64) -> f64 {
    let mut sys = closed_loop(s);
    let mut jac = LoopJacobian::new(&sys.agents);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let dim = sys.dim();
    let mut worst: f64 = 0.0;
    for _ in 0..states {
        let (t, y) = random_state(&sys, &mut rng);
        let analytic = jac.dense(&sys.agents, t, &y);
        let fd = central_differences(&mut sys, t, &y);
        for r in 0..dim {
            let row = &analytic[r * dim..(r + 1) * dim];
            let row_max = row.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            for c in 0..dim {
                let (a, f) = (row[c], fd[r * dim + c]);
                let tol = FD_RELATIVE * (a.abs() + FD_ROW_FLOOR * row_max);
                let ratio = if tol > 0.0 {
                    (a - f).abs() / tol
                } else if a == f {
                    0.0
                } else {
                    f64::INFINITY
                };
                assert!(
                    ratio <= 1.0,
                    "entry ({r}, {c}) = {:?}/{:?}: analytic {a:e}, fd {f:e}",
                    layout::describe(r, &ids(sys.len()), sys.agents.blocks),
                    layout::describe(c, &ids(sys.len()), sys.agents.blocks)
                );
                worst = worst.max(ratio);
            }
        }
    }
    worst
}

fn ids(n: usize) -> Vec<String> {
    (0..n).map(|i| format!("#{i}")).collect()
}

#[test]
fn the_assembled_jacobian_matches_central_differences() {
    for (name, s) in cases() {
        let worst = jacobian_error(&s, 3, 11);
        println!("{name}: worst |analytic - fd| / tolerance {worst:e}");
    }
}

/// Each block that the heterogeneous design adds, on its ring of 20 with the integral term
/// (in-neighbour of follower i: i − 1): its largest entry exceeds the FD tolerance that an
/// absent block would be held to by more than 10×, as in
/// [`every_block_of_the_chain_rule_is_above_the_tolerance`].
#[test]
fn every_block_of_the_heterogeneous_design_is_above_the_tolerance() {
    let s = ring_with(20, heterogeneous(true), 22);
    let sys = closed_loop(&s);
    let mut jac = LoopJacobian::new(&sys.agents);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let (t, y) = random_state(&sys, &mut rng);
    let (n, dim, blocks) = (sys.len(), sys.dim(), sys.agents.blocks);
    let j = jac.dense(&sys.agents, t, &y);
    let sigma = move |i: usize| {
        let k = layout::tracking_index(n, i, blocks);
        vec![k, k + 1]
    };
    let eta = move |i: usize| {
        let k = layout::tracking_index(n, i, blocks) + 2;
        (k..k + blocks.eta_len()).collect::<Vec<_>>()
    };
    let follower_rows = move |i: usize| {
        let w = layout::correction_index(n, i);
        let mut rows: Vec<usize> = (0..layout::STRIDE)
            .map(|k| i * layout::STRIDE + k)
            .collect();
        rows.extend([w, w + 1]);
        rows
    };
    let before = move |i: usize| (i + n - 1) % n;
    type Indices = Box<dyn Fn(usize) -> Vec<usize>>;
    let cases: [(&str, Indices, Indices); 5] = [
        ("own σ", Box::new(follower_rows), Box::new(sigma)),
        (
            "own η (feed-forward)",
            Box::new(follower_rows),
            Box::new(eta),
        ),
        (
            "in-neighbour's σ",
            Box::new(follower_rows),
            Box::new(move |i| sigma(before(i))),
        ),
        (
            "in-neighbour's η (its feed-forward in ẑ')",
            Box::new(follower_rows),
            Box::new(move |i| eta(before(i))),
        ),
        (
            "leader observer, in-neighbour's η",
            Box::new(eta),
            Box::new(move |i| eta(before(i))),
        ),
    ];
    for (name, rows, columns) in cases {
        let mut margin: f64 = 0.0;
        for i in 0..n {
            for r in rows(i) {
                let row = &j[r * dim..(r + 1) * dim];
                let floor =
                    FD_RELATIVE * FD_ROW_FLOOR * row.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                for &c in &columns(i) {
                    margin = margin.max(row[c].abs() / floor);
                }
            }
        }
        println!("{name}: largest entry / absent-block tolerance = {margin:e}");
        assert!(margin > 10.0, "{name}: {margin:e}");
    }
}

/// Each block that the chain rule adds beyond a follower's own block, on the ring of 20
/// (in-neighbour of follower i: i − 1; two hops: i − 2): its largest entry exceeds the FD
/// tolerance that an absent block would be held to (FD_RELATIVE · FD_ROW_FLOOR · row max) by
/// more than 10×, so that the comparison with central differences fails without it.
#[test]
fn every_block_of_the_chain_rule_is_above_the_tolerance() {
    let s = ring(20, Some(0.5));
    let sys = closed_loop(&s);
    let mut jac = LoopJacobian::new(&sys.agents);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let (t, y) = random_state(&sys, &mut rng);
    let (n, dim) = (sys.len(), sys.dim());
    let j = jac.dense(&sys.agents, t, &y);
    let w = move |i: usize, k: usize| layout::leader_path_index(n) + 1 + 2 * i + k;
    let q = |i: usize, k: usize| i * layout::STRIDE + k;
    let rows = |i: usize| {
        (0..layout::STRIDE)
            .map(move |k| q(i, k))
            .chain([w(i, 0), w(i, 1)])
    };
    type Columns = Box<dyn Fn(usize) -> Vec<usize>>;
    let blocks: [(&str, Columns); 5] = [
        (
            "in-neighbour's q2 (x₂ map)",
            Box::new(move |i| vec![q((i + n - 1) % n, 1)]),
        ),
        (
            "in-neighbour's P",
            Box::new(move |i| vec![q((i + n - 1) % n, layout::PATH)]),
        ),
        (
            "in-neighbour's w",
            Box::new(move |i| vec![w((i + n - 1) % n, 0), w((i + n - 1) % n, 1)]),
        ),
        (
            "two hops' q",
            Box::new(move |i| vec![q((i + n - 2) % n, 0), q((i + n - 2) % n, 1)]),
        ),
        (
            "leader's P0",
            Box::new(move |_| vec![layout::leader_path_index(n)]),
        ),
    ];
    for (name, columns) in blocks {
        let mut margin: f64 = 0.0;
        let followers = if name == "leader's P0" { 0..1 } else { 0..n };
        for i in followers {
            for r in rows(i) {
                let row = &j[r * dim..(r + 1) * dim];
                let floor =
                    FD_RELATIVE * FD_ROW_FLOOR * row.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                for &c in &columns(i) {
                    margin = margin.max(row[c].abs() / floor);
                }
            }
        }
        println!("{name}: largest entry / absent-block tolerance = {margin:e}");
        assert!(margin > 10.0, "{name}: {margin:e}");
    }
}

/// The forward coloured difference of `ClosedLoop::rhs` (the values the stiff integrator read
/// before the analytic Jacobian was wired in) at the steps δ_k = √ε max(1, |y_k|) ≈ 1.5e-8
/// errs by the truncation δ/2 |∂²f| plus the rounding ε |f| / δ ≈ 1.5e-8 |f|. With tanh at
/// ε = 0.01, ∂² of the k_c3 tanh(s/ε) term is ~ 1/ε² = 10⁴ times its first derivative, so
/// |analytic − coloured| ≲ 1e-4 of the row's largest entry. An entry passes at
/// |analytic − coloured| ≤ 1e-3 (|analytic| + 1e-2 row max); measured worst: 0.074 of that.
/// This catches a value put in the wrong entry or a wrong block of the wiring; the small
/// coupling blocks are held to the sharper central differences in
/// `the_assembled_jacobian_matches_central_differences`, and the wired values must equal the
/// dense analytic Jacobian exactly.
const COLOURED_RELATIVE: f64 = 1e-3;
/// The floor of the coloured-difference tolerance, relative to the row's largest entry.
const COLOURED_ROW_FLOOR: f64 = 1e-2;

/// `ClosedLoop`'s `SparseJacobian::jacobian` (the analytic values in the pattern's order)
/// against the coloured forward difference on the directed ring of 20 and a random digraph of
/// 30 followers, each with the paper's and the repaired design, at seeded random states:
/// within the tolerance of [`COLOURED_RELATIVE`]; and every nonzero of the dense analytic
/// Jacobian lies in the pattern, with the same value (the triplets outside it are zeros).
#[test]
fn the_wired_jacobian_is_the_coloured_difference() {
    let repaired = Design::Repaired {
        gamma: GammaSpec::Auto(Auto::Auto),
        saturation: Some(0.5),
    };
    let mut rng = ChaCha8Rng::seed_from_u64(20);
    let ring_edges = (0..20).map(|k| (k, (k + 1) % 20)).collect::<Vec<_>>();
    let cases = [
        (
            "ring 20, paper",
            network(20, ring_edges.clone(), &[0], Design::Paper, &mut rng),
        ),
        (
            "ring 20, repaired",
            network(20, ring_edges, &[0], repaired, &mut rng),
        ),
        ("digraph 30, paper", random_digraph(30, Design::Paper, 5)),
        ("digraph 30, repaired", random_digraph(30, repaired, 5)),
        (
            "digraph 30, heterogeneous",
            random_digraph(30, heterogeneous(true), 5),
        ),
        (
            "digraph 30, heterogeneous, model error",
            with_model_error(random_digraph(30, heterogeneous(true), 5), 4),
        ),
    ];
    for (name, s) in cases {
        let mut sys = closed_loop(&s);
        let pattern = sys.pattern();
        let mut coloured = ColouredDifference::new(&pattern);
        let mut jac = LoopJacobian::new(&sys.agents);
        let mut state_rng = ChaCha8Rng::seed_from_u64(17);
        let dim = sys.dim();
        let mut worst: f64 = 0.0;
        for _ in 0..3 {
            let (t, y) = random_state(&sys, &mut state_rng);
            let mut wired = vec![0.0; pattern.columns.len()];
            sys.jacobian(t, &y, &mut wired);
            let mut fd = vec![0.0; pattern.columns.len()];
            coloured.jacobian(&mut sys, t, &y, &mut fd);
            let dense = jac.dense(&sys.agents, t, &y);
            for r in 0..dim {
                let range = pattern.row_starts[r]..pattern.row_starts[r + 1];
                let row_max = wired[range.clone()]
                    .iter()
                    .fold(0.0_f64, |m, v| m.max(v.abs()));
                let mut in_pattern = dense[r * dim..(r + 1) * dim].to_vec();
                for k in range {
                    let (c, a, f) = (pattern.columns[k], wired[k], fd[k]);
                    assert_eq!(a, in_pattern[c], "{name}: entry ({r}, {c})");
                    in_pattern[c] = 0.0;
                    let tol = COLOURED_RELATIVE * (a.abs() + COLOURED_ROW_FLOOR * row_max);
                    let ratio = if tol > 0.0 {
                        (a - f).abs() / tol
                    } else {
                        (a - f).abs()
                    };
                    assert!(ratio <= 1.0, "{name}: entry ({r}, {c}): {a:e} vs {f:e}");
                    worst = worst.max(ratio);
                }
                let outside = in_pattern.iter().position(|&v| v != 0.0);
                assert!(outside.is_none(), "{name}: row {r}: nonzero at {outside:?}");
            }
        }
        println!("{name}: worst |wired - coloured| / tolerance {worst:e}");
    }
}
