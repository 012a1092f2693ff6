//! The scale families (stars, directed paths, binary trees, directed rings, random sparse
//! digraphs, random weights over six decades) above the dense limit, against closed forms
//! and against the dense answers.

use elsync_gains::generate::{with_random_weights, Family};
use elsync_gains::matrices::GraphMatrices;
use elsync_gains::spectra::{self, DENSE_LIMIT};
use elsync_gains::{Extra, GraphAnalysis, Topology};
use faer::Side;

fn analyse(t: &Topology) -> GraphAnalysis {
    let extra = Extra {
        corrected: true,
        optimal: false,
    };
    GraphAnalysis::with_extra(&t.validate().unwrap(), extra).unwrap()
}

/// max_k |a_k − b_k| / |b_k|.
fn max_relative(a: &[f64], b: impl IntoIterator<Item = f64>) -> f64 {
    a.iter()
        .zip(b)
        .map(|(a, b)| (a - b).abs() / b.abs())
        .fold(0.0, f64::max)
}

#[test]
fn h_of_stars_paths_trees_and_rings_is_the_closed_form() {
    let n = 5_000;
    // Triangular substitution adds positive terms only: h is exact for integer h.
    let star = analyse(&Family::Star.topology(n, 0));
    assert!(star.h.iter().all(|&h| h == 1.0));
    // L+B = I, P = I, Q = 2I: Noda's lower bound is 2 less its rounding allowance
    // (row length + 2)ε·2 = 6ε.
    let lambda = star.lemma2.lambda_min_q;
    assert!(
        lambda <= 2.0 && 2.0 - lambda <= 8.0 * f64::EPSILON,
        "{lambda}"
    );
    let path = analyse(&Family::Path.topology(n, 0));
    assert!(path.h.iter().enumerate().all(|(i, &h)| h == (i + 1) as f64));
    let tree = analyse(&Family::BinaryTree.topology(n, 0));
    for (i, &h) in tree.h.iter().enumerate() {
        assert_eq!(h, f64::from((i + 1).ilog2() + 1), "follower {}", i + 1);
    }
    // The ring is solved by BiCGSTAB or the LU: relative error at most
    // cond(L+B) (≈ n² = 4e8) times a few ulps, so 1e-6 is a real check.
    let ring = analyse(&Family::Ring.topology(n, 0));
    let exact = (1..=n).map(|k| (n + k - 1) as f64);
    let error = max_relative(&ring.h, exact);
    assert!(error <= 1e-6, "{error}");
    for a in [&star, &path, &tree, &ring] {
        let corrected = a.corrected.as_ref().unwrap();
        assert!(corrected.lambda_min_q > 0.0, "diag(y/h) gives Q ≻ 0");
    }
}

#[test]
fn h_of_long_rings_is_the_closed_form_by_the_sparse_lu() {
    // A ring's symmetrised pattern eliminates without fill, so h and y come from the
    // sparse LU at once (BiCGSTAB would need thousands of steps): relative error at most
    // cond(L+B) (≈ n² = 4e10 for the ring's h growing from n to 2n − 1, far less in
    // practice) times a few ulps; 1e-6 is a real check of the closed form.
    for n in [1_001, 200_000] {
        let m = GraphMatrices::new(&Family::Ring.topology(n, 0).validate().unwrap());
        let exact = (1..=n).map(|k| (n + k - 1) as f64);
        let error = max_relative(&m.h().unwrap(), exact);
        assert!(error <= 1e-6, "n = {n}: {error}");
        // y = (L+B)⁻ᵀ1 by its normwise backward error ‖1 − (L+B)ᵀy‖∞ / (‖L+B‖∞‖y‖∞),
        // ‖L+B‖∞ ≤ 2: a backward-stable LU gives a few ulps; 1e-13 is ≈ 500 ulps.
        let y = m.left_h().unwrap();
        let residual = m
            .apply(&y, true)
            .iter()
            .map(|r| (r - 1.0).abs())
            .fold(0.0, f64::max);
        let scale = 2.0 * y.iter().copied().fold(0.0, f64::max);
        assert!(
            residual <= 1e-13 * scale,
            "n = {n}: ‖1 − (L+B)ᵀy‖∞ = {residual}"
        );
    }
}

#[test]
fn sigma_max_of_a_long_path_is_the_closed_form() {
    // L+B = I − S (S the shift): σ̄ = 2 cos(π/(2n+1)). Its top singular values cluster
    // within 1/n², so the result may be the upper bound ‖L+B‖₁ = ‖L+B‖_∞ = 2, which is
    // 2.5e-9 relative above the truth here; 1e-6 would catch any other answer.
    let n = 20_000;
    let m = GraphMatrices::new(&Family::Path.topology(n, 0).validate().unwrap());
    let exact = 2.0 * (std::f64::consts::PI / (2 * n + 1) as f64).cos();
    let s = spectra::sigma_max(&m).unwrap();
    assert!(s >= exact && s - exact <= 1e-6 * exact, "{s} vs {exact}");
}

/// λ_min(Q) of the analysis (Noda's iteration above the dense limit) against faer's dense
/// symmetric eigensolver on the same Q, for Lemma 2's and the corrected P; σ̄(L+B)
/// (Lanczos, or an upper bound it brackets) against the dense SVD.
fn check_against_dense(t: &Topology) {
    let a = analyse(t);
    assert!(a.matrices.len() > DENSE_LIMIT);
    let dense = a.matrices.l_plus_b().to_dense().singular_values().unwrap()[0];
    // Either a Ritz value whose residual met 1e-12 (relative error ≤ 1e-12 in σ̄², so
    // ≤ 1e-12 in σ̄ with room for the SVD's few ulps), or an upper bound that the Ritz
    // value, a lower bound, is within 1e-4 of (SIGMA_BRACKET_TOL of spectra.rs).
    assert!(
        a.sigma_max >= dense * (1.0 - 1e-12) && a.sigma_max <= dense * (1.0 + 1e-4),
        "σ̄ = {} vs dense {dense}",
        a.sigma_max
    );
    for pa in [&a.lemma2, a.corrected.as_ref().unwrap()] {
        let q = a.matrices.q(&pa.p).to_dense();
        let dense = q.self_adjoint_eigenvalues(Side::Lower).unwrap()[0];
        // The dense solver is backward stable: its λ_min is within a few ulps of ‖Q‖
        // (≤ 4 max Q_ii); Noda's lower bound is within 1e-8 relative plus the rounding of
        // Q x. 1e-12 ‖Q‖ + 2e-8 |λ| covers both.
        let norm = (0..q.nrows()).map(|i| q[(i, i)]).fold(0.0, f64::max) * 4.0;
        let tol = 1e-12 * norm + 2e-8 * dense.abs();
        assert!(
            (pa.lambda_min_q - dense).abs() <= tol,
            "{:?}: {} vs dense {dense}",
            pa.choice,
            pa.lambda_min_q
        );
        assert!(pa.lambda_min_q <= dense + 1e-12 * norm, "a lower bound");
    }
}

#[test]
fn lambda_min_matches_dense_for_every_family_just_above_the_dense_limit() {
    let n = DENSE_LIMIT + 20;
    for family in Family::ALL {
        check_against_dense(&family.topology(n, 3));
    }
}

#[test]
fn lambda_min_matches_dense_with_weights_over_six_decades() {
    let n = DENSE_LIMIT + 10;
    for (k, family) in Family::ALL.into_iter().enumerate() {
        check_against_dense(&with_random_weights(family.topology(n, 4), 6.0, k as u64));
    }
}

#[test]
fn lambda_min_matches_dense_at_one_thousand_and_one() {
    // The smallest n above the dense limit: Noda's iteration with the sparse Cholesky
    // (star, path, tree, ring) or conjugate gradients (random), unit and spread weights.
    for (k, family) in Family::ALL.into_iter().enumerate() {
        check_against_dense(&family.topology(1_001, 7));
        check_against_dense(&with_random_weights(
            family.topology(1_001, 8),
            6.0,
            k as u64,
        ));
    }
}

#[test]
fn every_family_works_at_five_thousand() {
    // 20,000 and more: the scale example (gains/benches/README.md); 5,000 keeps this file
    // near 10 s in release.
    for family in Family::ALL {
        let t = with_random_weights(family.topology(5_000, 5), 6.0, 9);
        let a = analyse(&t);
        assert!(a.h.iter().all(|h| *h > 0.0 && h.is_finite()), "{family:?}");
        let corrected = a.corrected.unwrap();
        assert!(corrected.lambda_min_q > 0.0, "{family:?}");
        assert!(a.sigma_max.is_finite() && a.sigma_max > 0.0);
    }
}
