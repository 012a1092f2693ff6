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

    /// L + B as a dense row-major n×n matrix (for small n: Lyapunov checks).
    #[must_use]
    pub fn l_plus_b(&self) -> Vec<Vec<f64>> {
        let n = self.len();
        let mut m = vec![vec![0.0; n]; n];
        for (i, row) in m.iter_mut().enumerate() {
            row[i] = self.leader_weight(i);
            for &(j, a) in self.in_edges(i) {
                row[i] += a;
                row[j] -= a;
            }
        }
        m
    }
}
