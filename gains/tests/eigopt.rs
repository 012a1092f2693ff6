//! The optimal diagonal P by both methods (the interior-point method, the spectral bundle
//! method) against the clarabel SDP (the reference) on small graphs of several shapes, and
//! their certificates.

use elsync_gains::eigopt::{self, EigOptSolve, Method, Settings, Stop};
use elsync_gains::generate::{
    complete_digraph, random_sparse_digraph, spanning_tree_digraph, Family,
};
use elsync_gains::matrices::GraphMatrices;
use elsync_gains::{sdp, spectra, Topology};

/// The matrices, h and the warm start diag(y_i/h_i) of a graph.
fn setup(t: &Topology) -> (GraphMatrices, Vec<f64>, Vec<f64>) {
    let m = GraphMatrices::new(&t.validate().unwrap());
    let h = m.h().unwrap();
    let y = m.left_h().unwrap();
    let warm: Vec<f64> = y.iter().zip(&h).map(|(y, h)| y / h).collect();
    (m, h, warm)
}

/// Solves with `method` at relative gap 1e-8, and the SDP with the same floor ε.
fn solve(method: Method, m: &GraphMatrices, h: &[f64], warm: &[f64]) -> EigOptSolve {
    let settings = Settings {
        gap_tolerance: 1e-8,
        max_iterations: 500,
        max_seconds: 60.0,
    };
    let solve = eigopt::optimal_p_by(method, m, h, warm, settings, |_| {}).unwrap();
    assert_eq!(solve.method, method);
    // The reported value is λ_min(Q) of the reported P, recomputed independently.
    let check = spectra::spectrum(m, &solve.p).unwrap().lambda_min;
    assert!((check - solve.value).abs() <= 1e-12 * check.abs().max(1.0));
    solve
}

/// Both methods' values agree with clarabel's t to 1e-6 relative (the cross-check against the reference;
/// clarabel's own tolerances are 1e-8), they stop on their own (not at a limit; the
/// interior-point method at the gap), each value is at least the warm start's, each bound
/// is a bound (at least clarabel's t up to clarabel's accuracy, 1e-7 relative) and at
/// least the value up to rounding (1e-12 relative: the value is a dense eigenvalue of an
/// O(1) matrix, the bound a sum of n products), and the reported gap is (bound − value)/value.
/// The bundle method's gap itself is not asserted small: its bound converges only like
/// ‖p − p*‖ (see reports/bench); the interior-point method's is at most 1e-8.
fn agrees(t: &Topology) {
    let (m, h, warm) = setup(t);
    let ipm = solve(Method::InteriorPoint, &m, &h, &warm);
    let bundle = solve(Method::Bundle, &m, &h, &warm);
    assert_eq!(ipm.stop, Stop::Gap);
    assert!(ipm.gap <= 1e-8, "interior-point gap {}", ipm.gap);
    let reference = sdp::optimal_p(&m, ipm.epsilon).unwrap().t_solver;
    for s in [ipm, bundle] {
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
        assert!(s.gap >= -1e-12, "negative gap {}", s.gap);
        assert!(s.value >= s.warm_start_value);
        assert!(s.p.iter().all(|&p| p >= s.epsilon && p <= 1.0));
    }
}

#[test]
fn paper_graph() {
    agrees(&Topology::paper());
}

#[test]
fn paths_and_stars() {
    for n in [2, 20] {
        agrees(&Family::Path.topology(n, 0));
        agrees(&Family::Star.topology(n, 0));
    }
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
    for n in [5, 15, 30] {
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
    for (n, seed) in [(20, 4), (30, 5), (40, 6)] {
        agrees(&random_sparse_digraph(n, 4, seed));
    }
}

#[test]
fn an_early_stop_is_certified_and_no_worse_than_the_warm_start() {
    let t = spanning_tree_digraph(25, 5, 7);
    let (m, h, warm) = setup(&t);
    let settings = Settings {
        gap_tolerance: 1e-12,
        max_iterations: 3,
        max_seconds: 60.0,
    };
    let reference = sdp::optimal_p(&m, eigopt::floor(&h, &warm))
        .unwrap()
        .t_solver;
    for method in [Method::InteriorPoint, Method::Bundle, Method::Ascent] {
        let mut seen = Vec::new();
        let s = eigopt::optimal_p_by(method, &m, &h, &warm, settings, |p| seen.push(*p)).unwrap();
        assert_eq!(s.iterations, 3);
        assert_eq!(seen.len(), 3);
        assert_eq!(s.stop, Stop::IterationLimit);
        assert!(s.value >= s.warm_start_value && s.value > 0.0);
        assert!(s.value <= reference * (1.0 + 1e-7) && s.bound >= reference * (1.0 - 1e-7));
        assert!((s.gap - (s.bound - s.value) / s.value).abs() <= 1e-12);
        // Progress reports certified numbers too: each value ≤ f* ≤ each bound.
        assert!(seen
            .iter()
            .all(|p| p.value <= reference * (1.0 + 1e-7) && p.bound >= reference * (1.0 - 1e-7)));
    }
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
    let s =
        eigopt::optimal_p_by(Method::Bundle, &m, &h, &warm, Settings::default(), |_| {}).unwrap();
    assert!(s.value >= s.warm_start_value && s.value > 0.0);
    // The bound is certified up to the eigensolver's rounding (dense, relative 1e-12).
    assert!(s.bound >= s.value * (1.0 - 1e-12));
    let check = spectra::spectrum(&m, &s.p).unwrap().lambda_min;
    assert!((check - s.value).abs() <= 1e-12 * check.abs().max(1.0));
}

/// The large-n method (the L-BFGS ascent with Noda's oracle) against the interior-point
/// method on a sparse graph of a few hundred followers: the ascent reaches the relative gap
/// 1e-4 (the target) on its own; its value is at most its bound; each method's
/// value is at most the other's bound (both bounds are certified upper bounds on f*, both
/// values λ_min of a feasible P; allowance 1e-12 relative for the rounding of a bound, a
/// sum of n products of O(1) numbers); and the values agree to the two gaps. The
/// interior-point method runs to gap 1e-6 or 200 steps (on rings it converges slowly;
/// whatever it reaches is certified, so the comparison holds).
fn ascent_agrees_with_the_interior_point_method(t: &Topology) {
    let (m, h, warm) = setup(t);
    let reference = Settings {
        gap_tolerance: 1e-6,
        max_iterations: 200,
        max_seconds: 30.0,
    };
    let ipm =
        eigopt::optimal_p_by(Method::InteriorPoint, &m, &h, &warm, reference, |_| {}).unwrap();
    let settings = Settings {
        gap_tolerance: 1e-4,
        max_iterations: 1000,
        max_seconds: 60.0,
    };
    let s = eigopt::optimal_p_by(Method::Ascent, &m, &h, &warm, settings, |_| {}).unwrap();
    assert_eq!(s.method, Method::Ascent);
    assert_eq!(s.stop, Stop::Gap, "gap {}", s.gap);
    assert!(s.gap <= 1e-4 && s.gap >= -1e-12, "gap {}", s.gap);
    assert!(s.value >= s.warm_start_value && s.value > 0.0);
    assert!(s.p.iter().all(|&p| p >= s.epsilon && p <= 1.0));
    // The value is that of the reported P: recomputed by a dense eigensolver, the
    // ascent's (Noda's lower end, 1e-8 relative) is never above it.
    let check = spectra::spectrum(&m, &s.p).unwrap().lambda_min;
    assert!(s.value <= check * (1.0 + 1e-12) && s.value >= check * (1.0 - 1e-7));
    assert!(
        s.value <= ipm.bound * (1.0 + 1e-12),
        "{} > {}",
        s.value,
        ipm.bound
    );
    assert!(
        ipm.value <= s.bound * (1.0 + 1e-12),
        "{} > {}",
        ipm.value,
        s.bound
    );
    assert!((s.value - ipm.value).abs() <= (1e-4 + ipm.gap.max(0.0)) * ipm.value);
}

#[test]
fn ascent_on_the_benchmark_family() {
    ascent_agrees_with_the_interior_point_method(&spanning_tree_digraph(300, 5, 1));
}

#[test]
fn ascent_on_a_directed_ring() {
    ascent_agrees_with_the_interior_point_method(&Family::Ring.topology(300, 0));
}

#[test]
fn ascent_on_a_random_sparse_digraph() {
    ascent_agrees_with_the_interior_point_method(&random_sparse_digraph(300, 4, 1));
}

#[test]
fn ascent_on_a_directed_path() {
    ascent_agrees_with_the_interior_point_method(&Family::Path.topology(200, 0));
}
