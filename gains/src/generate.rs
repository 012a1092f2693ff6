//! Deterministic random digraphs for benchmarks and tests (no external RNG: a fixed
//! SplitMix64 sequence from the seed).

use crate::topology::{Edge, NodeId, Topology};

/// SplitMix64: a small, well-mixed deterministic generator.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in 0..bound.
    fn below(&mut self, bound: usize) -> usize {
        (self.next() % bound as u64) as usize
    }
}

/// n followers 1..=n and leader 0: follower k first receives from a uniformly chosen
/// earlier node (the leader for k = 1), which makes a spanning tree rooted at the leader;
/// then every follower receives from further distinct random followers until it has
/// `in_degree` in-edges (or n − 1 of them). Unit weights.
pub fn spanning_tree_digraph(n: usize, in_degree: usize, seed: u64) -> Topology {
    let mut rng = SplitMix(seed);
    let mut edges = Vec::with_capacity(n * in_degree);
    for to in 1..=n {
        let mut sources = vec![rng.below(to)];
        while sources.len() < in_degree.min(n - 1) {
            let from = 1 + rng.below(n);
            if from != to && !sources.contains(&from) {
                sources.push(from);
            }
        }
        edges.extend(sources.into_iter().map(|from| Edge {
            from: NodeId::from(from as i64),
            to: NodeId::from(to as i64),
            weight: 1.0,
        }));
    }
    Topology {
        leader: NodeId::from(0),
        followers: (1..=n as i64).map(NodeId::from).collect(),
        edges,
    }
}

fn unit_edge(from: usize, to: usize, weight: f64) -> Edge {
    Edge {
        from: NodeId::from(from as i64),
        to: NodeId::from(to as i64),
        weight,
    }
}

fn topology(n: usize, edges: Vec<Edge>) -> Topology {
    Topology {
        leader: NodeId::from(0),
        followers: (1..=n as i64).map(NodeId::from).collect(),
        edges,
    }
}

/// The directed ring 1 → 2 → … → n → 1 with the leader pinning follower 1. Unit weights.
pub fn directed_ring(n: usize) -> Topology {
    let ring = (1..=n).map(|k| unit_edge(k, k % n + 1, 1.0));
    topology(
        n,
        std::iter::once(unit_edge(0, 1, 1.0)).chain(ring).collect(),
    )
}

/// Every ordered pair of followers linked, the leader pinning follower 1. Unit weights.
pub fn complete_digraph(n: usize) -> Topology {
    let links = (1..=n).flat_map(|i| {
        (1..=n)
            .filter(move |&j| j != i)
            .map(move |j| unit_edge(j, i, 1.0))
    });
    topology(
        n,
        std::iter::once(unit_edge(0, 1, 1.0)).chain(links).collect(),
    )
}

/// A random sparse weighted digraph: follower k receives from a uniformly chosen earlier
/// node (a spanning tree from the leader), then each ordered follower pair is linked with
/// probability about `mean_degree`/n (drawn as `mean_degree` random sources per follower,
/// repeats and self-loops skipped); weights uniform in [0.5, 2).
pub fn random_sparse_digraph(n: usize, mean_degree: usize, seed: u64) -> Topology {
    let mut rng = SplitMix(seed);
    let weight = |rng: &mut SplitMix| 0.5 + 1.5 * (rng.next() >> 11) as f64 / (1u64 << 53) as f64;
    let mut edges = Vec::with_capacity(n * (mean_degree + 1));
    for to in 1..=n {
        let mut sources = vec![rng.below(to)];
        for _ in 0..mean_degree {
            let from = 1 + rng.below(n);
            if from != to && !sources.contains(&from) {
                sources.push(from);
            }
        }
        for from in sources {
            let w = weight(&mut rng);
            edges.push(unit_edge(from, to, w));
        }
    }
    topology(n, edges)
}
