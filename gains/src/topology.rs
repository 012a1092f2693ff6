//! Communication graphs: node ids, edges, and the checks of Assumption 2.
//!
//! **Direction.** An edge `{"from": j, "to": i}` means that robot *i receives robot j's
//! information*: i listens to j, so a_ij = weight (row i of the adjacency matrix). An edge
//! from the leader to i sets b_i = weight. Picture the paper's Fig. 1: the arrow 0 → 1 means
//! follower 1 sees the leader (b_1 = 1); the arrow 3 → 1 means 1 sees 3 (a_13 = 1), not
//! the other way round; 3 itself only sees 4 (edge 4 → 3, a_34 = 1). Information flows
//! along the arrows, so Assumption 2 asks that every follower be reachable from the leader
//! along them.

use std::collections::{HashMap, HashSet, VecDeque};

use serde::{Deserialize, Serialize};

use crate::error::{TopologyError, WEIGHT_RATIO_LIMIT};
use crate::grouping::group_by_key;
pub use crate::node::NodeId;

/// One directed edge as given: `to` receives `from`'s information with this weight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Edge {
    /// The sender j.
    pub from: NodeId,
    /// The receiver i (a_ij = weight, or b_i = weight if `from` is the leader).
    pub to: NodeId,
    /// Positive finite weight; 1 if absent.
    #[serde(default = "unit_weight")]
    pub weight: f64,
}

fn unit_weight() -> f64 {
    1.0
}

/// A graph as the user wrote it, not yet checked. [`Topology::validate`] turns it into a
/// [`Graph`] or says what is wrong.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Topology {
    /// The leader, robot 0 of the paper.
    pub leader: NodeId,
    /// The followers 1..n, in the order used for the rows of L and B.
    pub followers: Vec<NodeId>,
    /// The edges.
    pub edges: Vec<Edge>,
}

/// A follower-to-follower weight: row `to` of the adjacency matrix, column `from`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// Receiving follower i (0-based).
    pub to: usize,
    /// Sending follower j (0-based).
    pub from: usize,
    /// a_ij > 0.
    pub weight: f64,
}

/// A checked graph satisfying Assumption 2: followers indexed 0..n, weights positive.
#[derive(Debug, Clone, PartialEq)]
pub struct Graph {
    /// The leader's id.
    pub leader: NodeId,
    /// The followers' ids; index k is row k of L and B.
    pub followers: Vec<NodeId>,
    /// The nonzero a_ij (i ≠ j).
    pub links: Vec<Link>,
    /// b_i, the weight of the leader's edge into follower i (0 if none).
    pub pinning: Vec<f64>,
}

impl Graph {
    /// Number of followers n.
    pub fn len(&self) -> usize {
        self.followers.len()
    }

    /// Whether there are no followers (never true for a validated graph).
    pub fn is_empty(&self) -> bool {
        self.followers.is_empty()
    }
}

/// Where an edge endpoint sits in the graph.
#[derive(Clone, Copy)]
enum Slot {
    Leader,
    Follower(usize),
}

impl Topology {
    /// The paper's Fig. 1: leader 0, followers 1..4, edges 0→1, 1→2, 3→1, 2→4, 4→3.
    pub fn paper() -> Self {
        Topology::numbered(4, &[(0, 1), (1, 2), (3, 1), (2, 4), (4, 3)])
    }

    /// Leader 0, followers 1..=`followers`, and the edges (from, to), each of weight 1
    /// (not validated).
    pub fn numbered(followers: i64, edges: &[(i64, i64)]) -> Self {
        Topology {
            leader: 0.into(),
            followers: (1..=followers).map(NodeId::from).collect(),
            edges: edges
                .iter()
                .map(|&(from, to)| Edge {
                    from: from.into(),
                    to: to.into(),
                    weight: 1.0,
                })
                .collect(),
        }
    }

    /// Checks every condition of a usable graph, in this order: followers exist and are
    /// distinct, edges exist, each edge names known distinct nodes, does not enter the
    /// leader, has a positive finite weight, does not make the weights into its receiver
    /// sum beyond f64's range, and is not repeated; finally Assumption 2.
    ///
    /// # Errors
    /// The first [`TopologyError`] found.
    pub fn validate(&self) -> Result<Graph, TopologyError> {
        let index = self.index_nodes()?;
        if self.edges.is_empty() {
            return Err(TopologyError::NoEdges {
                followers: self.followers.len(),
            });
        }
        let n = self.followers.len();
        let mut graph = Graph {
            leader: self.leader.clone(),
            followers: self.followers.clone(),
            links: Vec::new(),
            pinning: vec![0.0; n],
        };
        // Edges by (sender, receiver) slot, the leader as n: the same pairs as by id, since
        // ids and slots correspond one to one, without copying any id.
        let mut seen = HashSet::with_capacity(self.edges.len());
        let mut weight_into = vec![0.0; n];
        for edge in &self.edges {
            let (from, to) = self.check_edge(edge, &index)?;
            weight_into[to] += edge.weight;
            if weight_into[to] == f64::INFINITY {
                return Err(TopologyError::WeightSumOverflow {
                    from: edge.from.clone(),
                    to: edge.to.clone(),
                });
            }
            let sender = match from {
                Slot::Leader => n,
                Slot::Follower(j) => j,
            };
            if !seen.insert((sender, to)) {
                return Err(TopologyError::DuplicateEdge {
                    from: edge.from.clone(),
                    to: edge.to.clone(),
                });
            }
            match from {
                Slot::Leader => graph.pinning[to] = edge.weight,
                Slot::Follower(from) => graph.links.push(Link {
                    to,
                    from,
                    weight: edge.weight,
                }),
            }
        }
        self.check_weight_range()?;
        let unreachable = unreachable_followers(&graph);
        if !unreachable.is_empty() {
            return Err(TopologyError::UnreachableFollowers {
                leader: self.leader.clone(),
                ids: unreachable,
            });
        }
        Ok(graph)
    }

    /// The largest weight must be at most [`WEIGHT_RATIO_LIMIT`] times the smallest (run
    /// after every weight is known to be positive and finite).
    fn check_weight_range(&self) -> Result<(), TopologyError> {
        let by_weight = |a: &&Edge, b: &&Edge| a.weight.total_cmp(&b.weight);
        let (Some(small), Some(large)) = (
            self.edges.iter().min_by(by_weight),
            self.edges.iter().max_by(by_weight),
        ) else {
            return Ok(());
        };
        let ratio = large.weight / small.weight;
        match ratio <= WEIGHT_RATIO_LIMIT {
            true => Ok(()),
            false => Err(TopologyError::WeightRange {
                smallest: format!("{} -> {}", small.from, small.to),
                largest: format!("{} -> {}", large.from, large.to),
                ratio,
            }),
        }
    }

    fn index_nodes(&self) -> Result<HashMap<&NodeId, Slot>, TopologyError> {
        if self.followers.is_empty() {
            return Err(TopologyError::NoFollowers);
        }
        let mut index = HashMap::from([(&self.leader, Slot::Leader)]);
        for (k, id) in self.followers.iter().enumerate() {
            if index.insert(id, Slot::Follower(k)).is_some() {
                return Err(TopologyError::DuplicateNode { id: id.clone() });
            }
        }
        Ok(index)
    }

    /// Returns (sender slot, receiving follower index) of a well-formed edge.
    fn check_edge(
        &self,
        edge: &Edge,
        index: &HashMap<&NodeId, Slot>,
    ) -> Result<(Slot, usize), TopologyError> {
        let slot = |id: &NodeId| {
            index
                .get(id)
                .copied()
                .ok_or_else(|| TopologyError::UnknownNode {
                    from: edge.from.clone(),
                    to: edge.to.clone(),
                    unknown: id.clone(),
                })
        };
        let (from, to) = (slot(&edge.from)?, slot(&edge.to)?);
        if edge.from == edge.to {
            return Err(TopologyError::SelfLoop {
                node: edge.from.clone(),
            });
        }
        let Slot::Follower(to) = to else {
            return Err(TopologyError::EdgeIntoLeader {
                from: edge.from.clone(),
                leader: self.leader.clone(),
            });
        };
        if !(edge.weight.is_finite() && edge.weight > 0.0) {
            return Err(TopologyError::BadWeight {
                from: edge.from.clone(),
                to: edge.to.clone(),
                weight: edge.weight,
            });
        }
        Ok((from, to))
    }
}

/// Followers that no directed path from the leader reaches (breadth-first search along
/// the direction of information flow), in input order.
fn unreachable_followers(graph: &Graph) -> Vec<NodeId> {
    let n = graph.len();
    let senders: Vec<usize> = graph.links.iter().map(|link| link.from).collect();
    let by_sender = group_by_key(n, &senders);
    let mut reached = vec![false; n];
    let mut queue: VecDeque<usize> = (0..n).filter(|&i| graph.pinning[i] > 0.0).collect();
    for &i in &queue {
        reached[i] = true;
    }
    while let Some(j) = queue.pop_front() {
        for &e in &by_sender.order[by_sender.start[j]..by_sender.start[j + 1]] {
            let i = graph.links[e].to;
            if !reached[i] {
                reached[i] = true;
                queue.push_back(i);
            }
        }
    }
    (0..n)
        .filter(|&i| !reached[i])
        .map(|i| graph.followers[i].clone())
        .collect()
}
