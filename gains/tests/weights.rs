//! Extreme weights: verdicts do not depend on the weights' overall
//! scale, bad weights and overflowing weight sums are named at their edge, and every
//! reported number is finite.

use elsync_gains::generate::Family;
use elsync_gains::{ComputeError, Edge, Extra, GraphAnalysis, Topology, TopologyError};

fn scaled(t: &Topology, c: f64) -> Topology {
    let mut t = t.clone();
    t.edges.iter_mut().for_each(|e| e.weight *= c);
    t
}

fn analyse(t: &Topology) -> Result<GraphAnalysis, ComputeError> {
    let extra = Extra {
        corrected: true,
        optimal: false,
    };
    GraphAnalysis::with_extra(&t.validate().unwrap(), extra)
}

/// The Lemma 2 counterexample of the crate docs (Q indefinite) and the paper's graph
/// (Q ≻ 0), densely; a ring and a path above the dense limit, by Noda's iteration.
fn graphs() -> Vec<Topology> {
    let edge = |from: i64, to: i64| Edge {
        from: from.into(),
        to: to.into(),
        weight: 1.0,
    };
    let counterexample = Topology {
        leader: 0.into(),
        followers: (1..=3).map(Into::into).collect(),
        edges: [(0, 1), (2, 1), (3, 1), (1, 2), (3, 2), (2, 3)]
            .map(|(f, t)| edge(f, t))
            .to_vec(),
    };
    vec![
        counterexample,
        Topology::paper(),
        Family::Ring.topology(1_500, 0),
        Family::Path.topology(1_500, 0),
    ]
}

#[test]
fn scaling_every_weight_changes_no_verdict_and_scales_every_number() {
    for t in graphs() {
        let unit = analyse(&t).unwrap();
        for c in [1e-150, 1e-100, 1e100, 1e150] {
            let a = analyse(&scaled(&t, c)).unwrap();
            for (u, s) in [
                (&unit.lemma2, &a.lemma2),
                (
                    unit.corrected.as_ref().unwrap(),
                    a.corrected.as_ref().unwrap(),
                ),
            ] {
                assert_eq!(
                    u.constants.is_some(),
                    s.constants.is_some(),
                    "verdict at c = {c:e}"
                );
                // Lemma 2's Q scales by c² (h by 1/c, P by c), the corrected one by c.
                let power = match u.choice {
                    elsync_gains::PChoice::Lemma2 => 2,
                    _ => 1,
                };
                let expected = u.lambda_min_q * c.powi(power);
                // The scaled graph's weights are c·w rounded: relative 1e-9 allows for
                // that rounding amplified by the conditioning of λ_min (and Noda's 1e-10).
                assert!(
                    (s.lambda_min_q - expected).abs() <= 1e-9 * expected.abs(),
                    "c = {c:e}: {} vs {expected}",
                    s.lambda_min_q
                );
            }
            assert!((a.sigma_max / c - unit.sigma_max).abs() <= 1e-9 * unit.sigma_max);
        }
    }
}

#[test]
fn weights_beyond_f64_are_reported_for_a_scaled_p_never_a_flipped_verdict() {
    // Lemma 2's λ_min(Q) of the star with weights w = 1e-200 is 2w² = 2e-400: not a double.
    // It is reported for p_scale·P, p_scale = c the normalising power of two (c·w ∈ [1, 2)),
    // whose Q is c times P's; the verdict and λ_min(Q)/λ̄_P = 2w are those of P itself.
    let w = 1e-200;
    let t = scaled(&Family::Star.topology(5, 0), w);
    let a = analyse(&t).unwrap();
    let c = a.matrices.normalising_scale();
    assert_eq!(c.log2().fract(), 0.0, "a power of two");
    assert_eq!(a.lemma2.p_scale, c);
    assert!(a.lemma2.constants.is_some(), "Q = 2w²I ≻ 0");
    // P = wI exactly (h = 1/w by substitution); Q's λ_min is Noda's lower bound, within
    // its rounding allowance (8ε relative, as for the unit star of families.rs).
    let ratio = a.lemma2.ratio.unwrap();
    assert!(
        (ratio - 2.0 * w).abs() <= 8.0 * f64::EPSILON * 2.0 * w,
        "{ratio:e}"
    );
    assert_eq!(
        a.corrected.as_ref().unwrap().p_scale,
        1.0,
        "representable as it is"
    );
    // The corrected P is scale-free, its Q scales by 1e-200: representable, and ≻ 0.
    let t = scaled(&Family::Path.topology(1_200, 0), 1e-200);
    let m = elsync_gains::matrices::GraphMatrices::new(&t.validate().unwrap());
    let c = m.normalising_scale();
    assert_eq!(c.log2().fract(), 0.0, "a power of two");
    assert!(m.scaled(c).h().unwrap().iter().all(|h| h.is_finite()));
}

#[test]
fn a_weight_sum_beyond_f64_names_the_edge() {
    let mut t = Family::Star.topology(2, 0);
    t.edges.push(Edge {
        from: 2.into(),
        to: 1.into(),
        weight: 1.0,
    });
    t.edges.iter_mut().for_each(|e| e.weight = 1e308);
    assert_eq!(
        t.validate().unwrap_err(),
        TopologyError::WeightSumOverflow {
            from: 2.into(),
            to: 1.into()
        }
    );
    assert_eq!(
        t.validate().unwrap_err().to_string(),
        "edge 2 -> 1: the weights into 1 sum beyond the largest finite number"
    );
    // One weight of 1e308 per follower is valid and gives finite h, or a named error.
    let t = scaled(&Family::Path.topology(3, 0), 1e308);
    match analyse(&t) {
        Ok(a) => assert!(a.h.iter().all(|h| h.is_finite() && *h > 0.0)),
        Err(e) => assert!(matches!(e, ComputeError::OutOfRange { .. }), "{e}"),
    }
}
