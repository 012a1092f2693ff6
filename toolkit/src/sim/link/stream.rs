//! Each edge's own random stream, counter-based: the draw for purpose `p` at sample k is
//! u = mix(key ⊕ mix(8k + p + φ)) / 2⁶⁴, with `mix` SplitMix64's finaliser (Steele, Lea &
//! Flood 2014) and φ = 0x9e37…7c15, and the edge's key a SplitMix64 hash of the network's
//! seed and the edge's (from, to) ids, each id's bytes after its length. A draw depends
//! on nothing but (seed, from, to, purpose, k): not on the edge's position in any list, the
//! other edges, the thread count or a sweep's chunking; and each purpose (delay, drop,
//! burst state, failure, jitter) has its own draws, so changing an edge's delay leaves its drop
//! pattern as it was.

use elsync_gains::Graph;

use super::spec::graph_edges;

/// The golden-ratio increment of SplitMix64.
const PHI: u64 = 0x9e37_79b9_7f4a_7c15;

/// SplitMix64's output function: a bijection of u64 with full avalanche.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// What a draw is for (each its own sequence of draws).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purpose {
    /// A message's delay (or the random walk's step).
    Delay = 0,
    /// Whether a message is lost.
    Drop = 1,
    /// The Gilbert–Elliott state's transition.
    Burst = 2,
    /// The edge's failure or repair.
    Failure = 3,
    /// A follower's sampling jitter (on the follower's own stream, `sim::link::clock`).
    Jitter = 4,
}

/// One edge's stream.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EdgeStream {
    key: u64,
}

impl EdgeStream {
    /// The stream of edge `from` → `to` under the network's `seed`.
    #[must_use]
    pub fn new(seed: u64, from: &str, to: &str) -> Self {
        let mut key = mix(seed.wrapping_add(PHI));
        for id in [from, to] {
            key = mix(key ^ id.len() as u64);
            for &b in id.as_bytes() {
                key = mix(key.wrapping_add(PHI) ^ u64::from(b));
            }
        }
        Self { key }
    }

    /// The draw for `purpose` at sample `k`, uniform on [0, 1) (53 bits).
    #[must_use]
    pub fn uniform(&self, purpose: Purpose, k: u64) -> f64 {
        let counter = (k << 3 | purpose as u64).wrapping_add(PHI);
        let z = mix(self.key ^ mix(counter));
        (z >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Every slot's stream under `seed`, in the slot order of [`graph_edges`].
#[must_use]
pub fn streams(graph: &Graph, seed: u64) -> Vec<EdgeStream> {
    graph_edges(graph)
        .iter()
        .map(|e| {
            let from = e.from.map_or(&graph.leader, |j| &graph.followers[j]);
            EdgeStream::new(seed, &from.0, &graph.followers[e.to].0)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Different ids, purposes or samples give different draws; the same give the same; and
    /// ("1", "23") is not ("12", "3").
    #[test]
    fn draws_depend_on_ids_purpose_and_sample_only() {
        let a = EdgeStream::new(7, "1", "23");
        assert_eq!(a, EdgeStream::new(7, "1", "23"));
        assert_ne!(a, EdgeStream::new(7, "12", "3"));
        assert_ne!(a, EdgeStream::new(8, "1", "23"));
        let u = a.uniform(Purpose::Drop, 5);
        assert!((0.0..1.0).contains(&u));
        assert_ne!(u, a.uniform(Purpose::Delay, 5));
        assert_ne!(u, a.uniform(Purpose::Drop, 6));
    }

    /// The draws are uniform: the mean of 10⁵ is within 5σ (σ = 1/√(12·10⁵) ≈ 9e-4) of ½ and
    /// each tenth of [0, 1) holds 10 % ± 1 % of them.
    #[test]
    fn draws_are_uniform() {
        let s = EdgeStream::new(1, "0", "1");
        let n = 100_000;
        let draws: Vec<f64> = (0..n).map(|k| s.uniform(Purpose::Drop, k)).collect();
        let mean = draws.iter().sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 5.0 * 9.2e-4, "{mean}");
        for bin in 0..10 {
            let count = draws
                .iter()
                .filter(|u| (**u * 10.0) as usize == bin)
                .count();
            assert!(
                (count as f64 / n as f64 - 0.1).abs() < 0.01,
                "{bin}: {count}"
            );
        }
    }
}
