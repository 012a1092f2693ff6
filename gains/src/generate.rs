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
        edges.extend(sources.into_iter().map(|from| weighted_edge(from, to, 1.0)));
    }
    topology(n, edges)
}

/// The graph families of the scale tests and benchmarks (leader 0, followers 1..=n).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// The leader sends to every follower: L+B = I.
    Star,
    /// 0 → 1 → 2 → … → n: h_k = k.
    Path,
    /// 0 → 1, and follower k receives from ⌊k/2⌋: h_k = ⌊log₂ k⌋ + 1.
    BinaryTree,
    /// The directed ring 1 → 2 → … → n → 1, the leader pinning follower 1: h_k = n + k − 1.
    Ring,
    /// [`spanning_tree_digraph`] with 5 in-edges per follower.
    Random,
}

impl Family {
    /// Every family, in a fixed order.
    pub const ALL: [Family; 5] = [
        Family::Star,
        Family::Path,
        Family::BinaryTree,
        Family::Ring,
        Family::Random,
    ];

    /// The family's name in benchmark ids and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Family::Star => "star",
            Family::Path => "path",
            Family::BinaryTree => "binary-tree",
            Family::Ring => "ring",
            Family::Random => "random",
        }
    }

    /// The family's graph with n followers and unit weights (`seed` only matters for
    /// [`Family::Random`]).
    pub fn topology(self, n: usize, seed: u64) -> Topology {
        let senders: Vec<(usize, usize)> = match self {
            Family::Star => (1..=n).map(|k| (0, k)).collect(),
            Family::Path => (1..=n).map(|k| (k - 1, k)).collect(),
            Family::BinaryTree => (1..=n).map(|k| (k / 2, k)).collect(),
            Family::Ring => (1..=n).map(|k| (k - 1, k)).chain([(n, 1)]).collect(),
            Family::Random => return spanning_tree_digraph(n, 5, seed),
        };
        let edges = senders
            .into_iter()
            .filter(|(from, to)| from != to)
            .map(|(from, to)| weighted_edge(from, to, 1.0))
            .collect();
        topology(n, edges)
    }
}

/// The same graph with each weight replaced by 10^u, u uniform in [0, `decades`) from a
/// fixed sequence (`decades` = 6 spreads the weights over six orders of magnitude).
pub fn with_random_weights(mut t: Topology, decades: f64, seed: u64) -> Topology {
    let mut rng = SplitMix(seed);
    for edge in &mut t.edges {
        let u = (rng.next() >> 11) as f64 / (1u64 << 53) as f64;
        edge.weight = 10f64.powf(decades * u);
    }
    t
}

/// The edge `from → to` with this weight.
fn weighted_edge(from: usize, to: usize, weight: f64) -> Edge {
    Edge {
        from: NodeId::from(from as i64),
        to: NodeId::from(to as i64),
        weight,
    }
}

/// Leader 0, followers 1..=n, these edges.
fn topology(n: usize, edges: Vec<Edge>) -> Topology {
    Topology {
        leader: NodeId::from(0),
        followers: (1..=n as i64).map(NodeId::from).collect(),
        edges,
    }
}

/// Every ordered pair of followers linked, the leader pinning follower 1. Unit weights.
pub fn complete_digraph(n: usize) -> Topology {
    let links = (1..=n).flat_map(|i| {
        (1..=n)
            .filter(move |&j| j != i)
            .map(move |j| weighted_edge(j, i, 1.0))
    });
    topology(
        n,
        std::iter::once(weighted_edge(0, 1, 1.0))
            .chain(links)
            .collect(),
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
            edges.push(weighted_edge(from, to, w));
        }
    }
    topology(n, edges)
}
