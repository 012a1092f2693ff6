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
