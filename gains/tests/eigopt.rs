//! The spectral bundle method against the clarabel SDP (the reference) on small graphs of
//! several shapes, and its certificate.

use elsync_gains::eigopt::{self, EigOptSolve, Settings, Stop};
use elsync_gains::generate::{
    complete_digraph, random_sparse_digraph, spanning_tree_digraph, Family,
};
use elsync_gains::matrices::GraphMatrices;
use elsync_gains::{sdp, spectra, Topology};

/// Solves with the bundle method at relative gap 1e-8, and the SDP with the same floor ε.
fn both(t: &Topology) -> (EigOptSolve, f64) {
    let m = GraphMatrices::new(&t.validate().unwrap());
    let h = m.h().unwrap();
    let y = m.left_h().unwrap();
    let warm: Vec<f64> = y.iter().zip(&h).map(|(y, h)| y / h).collect();
    let settings = Settings {
        gap_tolerance: 1e-8,
        max_iterations: 500,
        max_seconds: 60.0,
    };
    let solve = eigopt::optimal_p(&m, &h, &warm, settings, |_| {}).unwrap();
    let reference = sdp::optimal_p(&m, solve.epsilon).unwrap().t_solver;
    // The reported value is λ_min(Q) of the reported P, recomputed independently.
    let check = spectra::spectrum(&m, &solve.p).unwrap().lambda_min;
    assert!((check - solve.value).abs() <= 1e-12 * check.abs().max(1.0));
    (solve, reference)
}

/// The bundle method's value agrees with clarabel's t to 1e-6 relative (the issue's
/// cross-check; clarabel's own tolerances are 1e-8), it stops on its own (not at a limit),
/// the value is at least the warm start's, the bound is a bound (at least clarabel's t up
/// to clarabel's accuracy) and the reported gap is (bound − value)/value. The gap itself is
/// not asserted small: the bound converges only like ‖p − p*‖ (see reports/bench).
fn agrees(t: &Topology) {
    let (s, reference) = both(t);
    assert!(
        s.stop != Stop::TimeLimit && s.stop != Stop::IterationLimit,
        "{:?}",
        s.stop
    );
    let rel = |x: f64| (x - reference).abs() / reference.abs();
    assert!(rel(s.value) <= 1e-6, "value {} vs SDP {reference}", s.value);
    assert!((s.gap - (s.bound - s.value) / s.value).abs() <= 1e-12);
    assert!(
        s.bound >= reference * (1.0 - 1e-7),
        "bound {} below SDP {reference}",
        s.bound
    );
    assert!(s.value >= s.warm_start_value);
    assert!(s.p.iter().all(|&p| p >= s.epsilon && p <= 1.0));
}

#[test]
fn paper_graph() {
    agrees(&Topology::paper());
}

#[test]
fn directed_rings() {
    for n in [3, 10, 20] {
        agrees(&Family::Ring.topology(n, 0));
    }
}

#[test]
fn complete_digraphs() {
    // Highly multiple λ_min at the optimum (the followers other than 1 are symmetric).
    for n in [5, 15] {
        agrees(&complete_digraph(n));
    }
}

#[test]
fn benchmark_family() {
    for (n, seed) in [(10, 1), (30, 2)] {
        agrees(&spanning_tree_digraph(n, 5, seed));
    }
}

#[test]
fn random_weighted_sparse_digraphs() {
    for (n, seed) in [(20, 4), (30, 5)] {
        agrees(&random_sparse_digraph(n, 4, seed));
    }
}

#[test]
fn an_early_stop_is_certified_and_no_worse_than_the_warm_start() {
    let t = spanning_tree_digraph(25, 5, 7);
    let m = GraphMatrices::new(&t.validate().unwrap());
    let h = m.h().unwrap();
    let y = m.left_h().unwrap();
    let warm: Vec<f64> = y.iter().zip(&h).map(|(y, h)| y / h).collect();
    let settings = Settings {
        gap_tolerance: 1e-12,
        max_iterations: 3,
        max_seconds: 60.0,
    };
    let mut seen = Vec::new();
    let s = eigopt::optimal_p(&m, &h, &warm, settings, |p| seen.push(*p)).unwrap();
    assert_eq!(s.iterations, 3);
    assert_eq!(seen.len(), 3);
    assert_eq!(s.stop, Stop::IterationLimit);
    assert!(s.value >= s.warm_start_value && s.value > 0.0);
    let reference = sdp::optimal_p(&m, s.epsilon).unwrap().t_solver;
    assert!(s.value <= reference * (1.0 + 1e-7) && s.bound >= reference * (1.0 - 1e-7));
    assert!((s.gap - (s.bound - s.value) / s.value).abs() <= 1e-12);
}

/// A directed ring of 1,000 followers (leader → 1): clarabel fails on the first bundle
/// subproblem here (found by a hostile-input run: `elsync gains` exited 1 on this valid
/// graph). The search must still return a certified answer no worse than the warm start.
#[test]
fn a_failing_subproblem_still_returns_a_certified_point() {
    let t = Family::Ring.topology(1000, 0);
    let m = GraphMatrices::new(&t.validate().unwrap());
    let h = m.h().unwrap();
    let y = m.left_h().unwrap();
    let warm: Vec<f64> = y.iter().zip(&h).map(|(y, h)| y / h).collect();
    let s = eigopt::optimal_p(&m, &h, &warm, Settings::default(), |_| {}).unwrap();
    assert!(s.value >= s.warm_start_value && s.value > 0.0);
    // The bound is certified up to the eigensolver's rounding (dense, relative 1e-12).
    assert!(s.bound >= s.value * (1.0 - 1e-12));
    let check = spectra::spectrum(&m, &s.p).unwrap().lambda_min;
    assert!((check - s.value).abs() <= 1e-12 * check.abs().max(1.0));
}
