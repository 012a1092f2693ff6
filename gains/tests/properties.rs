//! Property tests on random digraphs (fixed seed, moderate case count).

use elsync_gains::{Edge, Extra, GraphAnalysis, NodeId, Topology, TopologyError};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn config() -> Config {
    Config {
        cases: 40,
        rng_seed: RngSeed::Fixed(20_260_212),
        failure_persistence: None,
        ..Config::default()
    }
}

/// Random edges among leader 0 and followers 1..=n (no self-loops, no edges into 0,
/// duplicates removed), weights in [0.1, 5).
fn random_edges(n: usize) -> impl Strategy<Value = Vec<(usize, usize, f64)>> {
    prop::collection::vec((0..=n, 1..=n, 0.1f64..5.0), 0..3 * n).prop_map(|raw| {
        let mut seen = std::collections::HashSet::new();
        raw.into_iter()
            .filter(|&(f, t, _)| f != t && seen.insert((f, t)))
            .collect()
    })
}

fn topology(n: usize, edges: &[(usize, usize, f64)]) -> Topology {
    Topology {
        leader: NodeId::from(0),
        followers: (1..=n as i64).map(NodeId::from).collect(),
        edges: edges
            .iter()
            .map(|&(f, t, weight)| Edge {
                from: (f as i64).into(),
                to: (t as i64).into(),
                weight,
            })
            .collect(),
    }
}

/// Random graphs that contain a spanning tree rooted at 0: follower k receives from a
/// random earlier node, plus random extra edges.
fn with_spanning_tree() -> impl Strategy<Value = Topology> {
    (2usize..9).prop_flat_map(|n| {
        let parents = prop::collection::vec(any::<prop::sample::Index>(), n);
        (Just(n), parents, random_edges(n)).prop_map(|(n, parents, extra)| {
            let mut edges: Vec<(usize, usize, f64)> =
                (1..=n).map(|k| (parents[k - 1].index(k), k, 1.0)).collect();
            let tree: Vec<(usize, usize)> = edges.iter().map(|e| (e.0, e.1)).collect();
            edges.extend(extra.into_iter().filter(|e| !tree.contains(&(e.0, e.1))));
            topology(n, &edges)
        })
    })
}

/// Followers not reachable from 0, by Warshall's transitive closure (independent of the
/// crate's breadth-first search).
fn unreachable_by_closure(n: usize, edges: &[(usize, usize, f64)]) -> Vec<NodeId> {
    let mut reach = vec![vec![false; n + 1]; n + 1];
    for &(f, t, _) in edges {
        reach[f][t] = true;
    }
    for k in 0..=n {
        for i in 0..=n {
            for j in 0..=n {
                reach[i][j] |= reach[i][k] && reach[k][j];
            }
        }
    }
    (1..=n)
        .filter(|&i| !reach[0][i])
        .map(|i| NodeId::from(i as i64))
        .collect()
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn spanning_tree_gives_positive_p_q_and_an_optimal_p_no_worse_than_lemma2(t in with_spanning_tree()) {
        let graph = t.validate().unwrap();
        let a = GraphAnalysis::with_extra(&graph, Extra::ALL).unwrap();
        prop_assert!(a.h.iter().all(|h| *h > 0.0));
        prop_assert!(a.lemma2.p.iter().all(|p| *p > 0.0));
        // diag(y_i/h_i) always gives Q ≻ 0 (Lemma 2's diag(1/h_i) need not).
        let corrected = a.corrected.unwrap();
        prop_assert!(corrected.p.iter().all(|p| *p > 0.0));
        prop_assert!(corrected.lambda_min_q > 0.0, "{}", corrected.lambda_min_q);
        let optimal = a.optimal.unwrap();
        let ratio = optimal.ratio.unwrap();
        prop_assert!(ratio > 0.0, "the SDP's Q must be positive definite");
        prop_assert!(Some(ratio) >= a.lemma2.ratio);
        prop_assert!(optimal.p.iter().all(|p| *p > 0.0));
        // Independent check of the solver's t: λ_min(Q) recomputed densely from its P.
        // The oracle is the same dense eigensolver here, so this is rounding only; allow 1e-6.
        let sdp = optimal.sdp.unwrap();
        if !sdp.fell_back_to_lemma2 {
            let lambda = optimal.lambda_min_q;
            prop_assert!((sdp.solve.value - lambda).abs() <= 1e-6, "{} vs {}", sdp.solve.value, lambda);
        }
    }

    #[test]
    fn without_spanning_tree_the_error_names_exactly_the_unreachable(
        (n, edges) in (2usize..9).prop_flat_map(|n| (Just(n), random_edges(n)))
            .prop_filter("needs an edge", |(_, e)| !e.is_empty())
    ) {
        let expected = unreachable_by_closure(n, &edges);
        match topology(n, &edges).validate() {
            Ok(_) => prop_assert!(expected.is_empty()),
            Err(TopologyError::UnreachableFollowers { ids, .. }) => prop_assert_eq!(ids, expected),
            Err(other) => prop_assert!(false, "unexpected {other:?}"),
        }
    }
}
