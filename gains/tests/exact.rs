//! Hand-derived values for small graphs, and the κ that minimises the bound.

use elsync_gains::bounds::{self, kappa_part, Constants};
use elsync_gains::spectra;
use elsync_gains::{Extra, GraphAnalysis, Topology};

fn analyse(t: &Topology, optimal: bool) -> GraphAnalysis {
    let extra = Extra {
        corrected: true,
        optimal,
    };
    GraphAnalysis::with_extra(&t.validate().unwrap(), extra).unwrap()
}

/// Relative agreement to 1e-12: dense eigen/SVD of tiny matrices is backward stable to a
/// few ulps of ‖A‖ (≤ 5 here), far below this.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1.0)
}

#[test]
fn paper_graph_h_is_4_5_7_6_exactly() {
    // (L+B) h = 1: h2 = 1 + h1, h4 = 1 + h2, h3 = 1 + h4, 2 h1 − h3 = 1 ⇒ h1 = 4.
    // Every intermediate of the LU is a small dyadic rational, so the result is exact.
    let a = analyse(&Topology::paper(), false);
    assert_eq!(a.h, vec![4.0, 5.0, 7.0, 6.0]);
    assert_eq!(a.lemma2.p, vec![0.25, 0.2, 1.0 / 7.0, 1.0 / 6.0]);
    assert_eq!(a.lemma2.lambda_max_p, 0.25);
}

#[test]
fn paper_graph_q_is_symmetric_and_matches_hand_entries() {
    let a = analyse(&Topology::paper(), false);
    let q = a.matrices.q(&a.lemma2.p).to_dense();
    for i in 0..4 {
        for j in 0..4 {
            assert_eq!(q[(i, j)], q[(j, i)], "Q must be exactly symmetric");
        }
    }
    // Q_11 = 2 p_1 (L+B)_11 = 2·¼·2 = 1; Q_13 = p_1·(−1) + p_3·0 = −¼; Q_12 = 0 + p_2·(−1) = −⅕.
    assert_eq!((q[(0, 0)], q[(0, 2)], q[(0, 1)]), (1.0, -0.25, -0.2));
}

#[test]
fn directed_path_of_two() {
    // L+B = [[1,0],[−1,1]], h = (1,2), P = diag(1, ½), Q = [[2, −½], [−½, 1]]:
    // eigenvalues (3 ± √2)/2; σ̄(L+B) = golden ratio.
    let a = analyse(&Topology::numbered(2, &[(0, 1), (1, 2)]), false);
    assert_eq!(a.h, vec![1.0, 2.0]);
    let spectrum = a.lemma2.q_spectrum.unwrap();
    assert!(
        close(spectrum[0], (3.0 - 2f64.sqrt()) / 2.0),
        "{spectrum:?}"
    );
    assert!(
        close(spectrum[1], (3.0 + 2f64.sqrt()) / 2.0),
        "{spectrum:?}"
    );
    assert!(
        close(a.sigma_max, (1.0 + 5f64.sqrt()) / 2.0),
        "{}",
        a.sigma_max
    );
}

#[test]
fn directed_path_h_is_the_depth() {
    let n = 7;
    let edges: Vec<(i64, i64)> = (0..n).map(|k| (k, k + 1)).collect();
    let a = analyse(&Topology::numbered(n, &edges), false);
    assert_eq!(a.h, (1..=n).map(|k| k as f64).collect::<Vec<_>>());
}

#[test]
fn star_gives_identity_and_the_sdp_cannot_beat_ratio_two() {
    // L+B = I: h = 1, P = I, Q = 2I, σ̄ = 1. For any diagonal P, Q = 2P and
    // λ_min(Q)/λ̄_P = 2 p_min/p_max ≤ 2, so the SDP optimum is exactly 2.
    let a = analyse(
        &Topology::numbered(5, &[(0, 1), (0, 2), (0, 3), (0, 4), (0, 5)]),
        true,
    );
    assert_eq!(a.h, vec![1.0; 5]);
    assert_eq!(a.lemma2.q_spectrum.clone().unwrap(), vec![2.0; 5]);
    assert!(close(a.sigma_max, 1.0));
    let optimal = a.optimal.unwrap();
    // clarabel's default relative gap tolerance is 1e-8; 1e-7 allows for it.
    let ratio = optimal.ratio.unwrap();
    assert!((ratio - 2.0).abs() <= 1e-7, "{ratio}");
    assert!(optimal.ratio >= a.lemma2.ratio);
}

#[test]
fn cycle_with_one_leader_edge() {
    // 0→1, 1→2→3→4→1: h_i = h_{i−1} + 1 and 2h_1 − h_4 = 1 ⇒ h = (4, 5, 6, 7).
    let a = analyse(
        &Topology::numbered(4, &[(0, 1), (1, 2), (2, 3), (3, 4), (4, 1)]),
        false,
    );
    assert_eq!(a.h, vec![4.0, 5.0, 6.0, 7.0]);
}

#[test]
fn optimal_kappa_is_a_root_of_the_derivative() {
    let k = bounds::optimal_kappa();
    let u = k - 1.0;
    // The cubic's terms are O(1); a residual of a few ulps is machine precision.
    assert!((4.0 * u.powi(3) + 11.0 * u * u - 1.0).abs() <= 4.0 * f64::EPSILON);
    // g′(κ) by a central difference, step 1e-5: truncation O(h² g‴) ≈ 1e-8, rounding
    // O(ε g / h) ≈ 1e-10, so |g′| ≤ 1e-7 is a meaningful zero test.
    let h = 1e-5;
    let derivative = (kappa_part(k + h) - kappa_part(k - h)) / (2.0 * h);
    assert!(derivative.abs() <= 1e-7, "{derivative}");
    assert!((0.28..0.29).contains(&u), "{u}");
}

#[test]
fn optimal_kappa_minimises_the_bound_for_any_coupling() {
    // The σ̄ term does not depend on κ, so κ* minimises the bound whatever |k_c1 − k_o2|.
    let a = analyse(&Topology::paper(), false);
    let c: Constants = a.lemma2.constants.unwrap();
    let k = bounds::optimal_kappa();
    for (kc1, ko2) in [(5.0, 5.0), (1.0, 9.0), (20.0, 0.5)] {
        let best = bounds::kc2_bound(&c, k, kc1, ko2);
        for kappa in [1.01, 1.1, 1.2, k - 1e-3, k + 1e-3, 1.5, 2.0, 5.0] {
            assert!(bounds::kc2_bound(&c, kappa, kc1, ko2) > best, "κ = {kappa}");
        }
    }
}

#[test]
fn lanczos_agrees_with_dense_on_a_random_graph() {
    let t = elsync_gains::generate::spanning_tree_digraph(60, 4, 7);
    let a = analyse(&t, true);
    let optimal = a.optimal.unwrap();
    // Lanczos stops at relative residual 1e-12; allow 1e-10 for rounding in the
    // Cholesky solves.
    let l = spectra::lambda_min_lanczos(&a.matrices, &optimal.p).unwrap();
    let dense = optimal.lambda_min_q;
    assert!((l - dense).abs() <= 1e-10 * l, "{l} vs {dense}");
    let s = spectra::sigma_max_lanczos(&a.matrices).unwrap();
    assert!((s - a.sigma_max).abs() <= 1e-10 * s, "{s}");
}

#[test]
fn lanczos_agrees_with_dense_over_many_steps() {
    // At n = 800 Lanczos takes tens of steps, so partial reorthogonalisation does its
    // occasional full passes; the dense values are those of the analysis (n ≤ 1000).
    let t = elsync_gains::generate::spanning_tree_digraph(800, 5, 2);
    let a = analyse(&t, false);
    for pa in [&a.lemma2, a.corrected.as_ref().unwrap()] {
        let l = spectra::lambda_min_lanczos(&a.matrices, &pa.p).unwrap();
        let dense = pa.lambda_min_q;
        assert!((l - dense).abs() <= 1e-10 * dense.abs(), "{l} vs {dense}");
    }
    let s = spectra::sigma_max_lanczos(&a.matrices).unwrap();
    assert!(
        (s - a.sigma_max).abs() <= 1e-10 * s,
        "{s} vs {}",
        a.sigma_max
    );
}

#[test]
fn matrix_free_products_match_the_matrices() {
    let t = elsync_gains::generate::spanning_tree_digraph(300, 4, 5);
    let a = analyse(&t, false);
    let m = &a.matrices;
    let x: Vec<f64> = (0..m.len()).map(|i| (i as f64 * 0.7).sin() + 0.1).collect();
    // (L+B)ᵀ(L+B)x adds the same products in the same order as two separate products.
    let mut gram = vec![0.0; m.len()];
    m.gram_into(&x, &mut gram);
    assert_eq!(gram, m.apply(&m.apply(&x, false), true));
    // Q x without Q sums the same products in another order: equal to rounding.
    let p = &a.lemma2.p;
    let mut qx = vec![0.0; m.len()];
    m.q_apply_into(p, &x, &mut qx);
    let q = m.q(p).to_dense();
    for (i, v) in qx.iter().enumerate() {
        let exact: f64 = (0..m.len()).map(|j| q[(i, j)] * x[j]).sum();
        let scale: f64 = (0..m.len()).map(|j| (q[(i, j)] * x[j]).abs()).sum();
        assert!(
            (v - exact).abs() <= 1e-14 * scale,
            "row {i}: {v} vs {exact}"
        );
    }
}

#[test]
fn lemma2_counterexample() {
    // L+B = [[3,−1,−1],[−1,2,−1],[0,−1,1]], h = (6, 8, 9); 72·Q has determinant −144
    // (computed by hand in the crate docs), so Q has a negative eigenvalue.
    let t = Topology::numbered(3, &[(0, 1), (2, 1), (3, 1), (1, 2), (3, 2), (2, 3)]);
    let a = analyse(&t, true);
    // The LU pivots through thirds here, so h is exact only to rounding: 1e-14 relative
    // is a few ulps times the condition number (≈ 30) of L+B.
    for (h, exact) in a.h.iter().zip([6.0, 8.0, 9.0]) {
        assert!((h - exact).abs() <= 1e-14 * exact, "{h}");
    }
    // 72·Q is an integer matrix up to that rounding, so rounding recovers it exactly.
    let q = a.matrices.q(&a.lemma2.p).to_dense();
    let m = |i, j| (72.0 * q[(i, j)]).round() as i64;
    let det = m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1))
        - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0))
        + m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
    assert_eq!(det, -144);
    assert!(a.lemma2.lambda_min_q < 0.0);
    assert!(
        a.lemma2.constants.is_none(),
        "no bound from a P with Q not ≻ 0"
    );
    assert!(
        a.corrected.unwrap().lambda_min_q > 0.0,
        "diag(y_i/h_i) makes Q ≻ 0"
    );
    assert!(
        a.optimal.unwrap().ratio.unwrap() > 0.0,
        "the SDP finds a P with Q ≻ 0"
    );
}

#[test]
fn iterative_h_solves_the_system_above_the_direct_limit() {
    let n = elsync_gains::matrices::DIRECT_LIMIT + 200;
    let t = elsync_gains::generate::spanning_tree_digraph(n, 5, 3);
    let m = elsync_gains::matrices::GraphMatrices::new(&t.validate().unwrap());
    let h = m.h().unwrap();
    assert!(h.iter().all(|v| *v > 0.0));
    // The solver stops at normwise backward error 1e-13; ‖L+B‖_∞ ≤ 2·(max in-degree + 1)
    // and ‖h‖ ≤ √n·h_max, so each residual entry is far below 1e-6 relative to 1.
    let residual = m
        .apply(&h, false)
        .iter()
        .map(|v| (v - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(residual <= 1e-6, "{residual}");
}
