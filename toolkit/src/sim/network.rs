//! Who receives whom: follower i's in-neighbours j with weights a_ij, and the leader weight
//! b_i, in compressed rows (one slice of in-edges per follower).

/// The communication graph as the simulator uses it (followers indexed 0..n).
#[derive(Debug, Clone, PartialEq)]
pub struct Network {
    offsets: Vec<usize>,
    edges: Vec<(usize, f64)>,
    leader_weights: Vec<f64>,
}

impl Network {
    /// From per-follower in-edge lists `(j, a_ij)` and leader weights `b_i`
    /// (both of length n; the caller has validated the graph).
    #[must_use]
    pub fn new(in_edges: &[Vec<(usize, f64)>], leader_weights: Vec<f64>) -> Self {
        let mut offsets = Vec::with_capacity(in_edges.len() + 1);
        offsets.push(0);
        let mut edges = Vec::new();
        for row in in_edges {
            edges.extend_from_slice(row);
            offsets.push(edges.len());
        }
        Self {
            offsets,
            edges,
            leader_weights,
        }
    }

    /// From the gains crate's validated graph.
    #[must_use]
    pub fn from_graph(graph: &elsync_gains::Graph) -> Self {
        let mut in_edges = vec![Vec::new(); graph.len()];
        for link in &graph.links {
            in_edges[link.to].push((link.from, link.weight));
        }
        Self::new(&in_edges, graph.pinning.clone())
    }

    /// Number of followers n.
    #[must_use]
    pub fn len(&self) -> usize {
        self.leader_weights.len()
    }

    /// True when there are no followers.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.leader_weights.is_empty()
    }

    /// Follower i's in-edges (j, a_ij).
    #[must_use]
    pub fn in_edges(&self, i: usize) -> &[(usize, f64)] {
        &self.edges[self.offsets[i]..self.offsets[i + 1]]
    }

    /// b_i.
    #[must_use]
    pub fn leader_weight(&self, i: usize) -> f64 {
        self.leader_weights[i]
    }

    /// ((L + B) ⊗ I₂) v for one 2-vector per follower: row i is
    /// Σ_j a_ij (v_i − v_j) + b_i v_i.
    #[must_use]
    pub fn apply_l_plus_b(&self, v: &[[f64; 2]]) -> Vec<[f64; 2]> {
        (0..self.len())
            .map(|i| {
                let mut r = [
                    self.leader_weight(i) * v[i][0],
                    self.leader_weight(i) * v[i][1],
                ];
                for &(j, a) in self.in_edges(i) {
                    r[0] += a * (v[i][0] - v[j][0]);
                    r[1] += a * (v[i][1] - v[j][1]);
                }
                r
            })
            .collect()
    }
}
