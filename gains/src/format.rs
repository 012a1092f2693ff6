//! The two JSON graph formats accepted: ours and networkx's node-link format.
//!
//! Ours (see `examples/paper_graph.json`):
//! ```json
//! { "leader": 0, "followers": [1, 2, 3, 4],
//!   "edges": [ {"from": 0, "to": 1}, {"from": 3, "to": 1, "weight": 2.5} ] }
//! ```
//! `{"from": 3, "to": 1}` means follower 1 *receives* 3's information (a_13 = weight);
//! an edge from the leader into i sets b_i. `weight` defaults to 1.
//!
//! networkx (`networkx.node_link_data(G)` of a `DiGraph`): `nodes` with `id`s, and the
//! edges under `links` (networkx < 3.4 default) or `edges` (`edges="edges"`), each with
//! `source`, `target` and an optional `weight`; `source → target` has the same meaning as
//! `from → to`. The leader is `graph.leader` if present, else the node with id 0.

use serde::Deserialize;

use crate::error::TopologyError;
use crate::topology::{Edge, NodeId, Topology};

/// A graph file in either format, as parsed by serde; [`GraphFile::into_topology`] decides
/// which one it is.
#[derive(Debug, Clone, Deserialize)]
pub struct GraphFile {
    /// Ours: the leader's id.
    leader: Option<NodeId>,
    /// Ours: the followers' ids.
    followers: Option<Vec<NodeId>>,
    /// Ours: `from`/`to` edges; or networkx: `source`/`target` edges.
    edges: Option<Vec<AnyEdge>>,
    /// networkx: the nodes.
    nodes: Option<Vec<NodeLinkNode>>,
    /// networkx: the edges (older key).
    links: Option<Vec<AnyEdge>>,
    /// networkx: whether the graph is directed.
    directed: Option<bool>,
    /// networkx: graph attributes, where `leader` may be given.
    graph: Option<NodeLinkAttrs>,
}

#[derive(Debug, Clone, Deserialize)]
struct NodeLinkNode {
    id: NodeId,
}

/// An edge of either format; other attributes (networkx adds some) are ignored.
#[derive(Debug, Clone, Deserialize)]
struct AnyEdge {
    from: Option<NodeId>,
    to: Option<NodeId>,
    source: Option<NodeId>,
    target: Option<NodeId>,
    weight: Option<f64>,
}

impl AnyEdge {
    /// The edge with the given endpoint keys, or which key edge number `k` lacks.
    fn endpoints(self, k: usize, networkx: bool) -> Result<Edge, TopologyError> {
        let (from, to, keys) = match networkx {
            true => (self.source, self.target, ["source", "target"]),
            false => (self.from, self.to, ["from", "to"]),
        };
        let missing = |key: &str| TopologyError::UnknownFormat {
            reason: format!("edge {k} has no \"{key}\""),
        };
        Ok(Edge {
            from: from.ok_or_else(|| missing(keys[0]))?,
            to: to.ok_or_else(|| missing(keys[1]))?,
            weight: self.weight.unwrap_or(1.0),
        })
    }
}

fn convert(edges: Vec<AnyEdge>, networkx: bool) -> Result<Vec<Edge>, TopologyError> {
    edges
        .into_iter()
        .enumerate()
        .map(|(k, e)| e.endpoints(k, networkx))
        .collect()
}

#[derive(Debug, Clone, Default, Deserialize)]
struct NodeLinkAttrs {
    leader: Option<NodeId>,
}

impl GraphFile {
    /// Interprets the file as our format or networkx node-link (not yet validated).
    ///
    /// # Errors
    /// [`TopologyError::UnknownFormat`] if it is neither, [`TopologyError::Undirected`],
    /// [`TopologyError::MissingLeader`], [`TopologyError::LeaderNotANode`].
    pub fn into_topology(self) -> Result<Topology, TopologyError> {
        if self.nodes.is_some() {
            self.node_link()
        } else {
            self.ours()
        }
    }

    fn ours(self) -> Result<Topology, TopologyError> {
        let unknown = |reason: &str| TopologyError::UnknownFormat {
            reason: reason.to_string(),
        };
        if self.links.is_some() {
            return Err(unknown("\"links\" without \"nodes\""));
        }
        let leader = self
            .leader
            .ok_or_else(|| unknown("no \"leader\" (and no \"nodes\")"))?;
        let followers = self.followers.ok_or_else(|| unknown("no \"followers\""))?;
        let edges = convert(self.edges.unwrap_or_default(), false)?;
        Ok(Topology {
            leader,
            followers,
            edges,
        })
    }

    fn node_link(self) -> Result<Topology, TopologyError> {
        if self.directed == Some(false) {
            return Err(TopologyError::Undirected);
        }
        if self.leader.is_some() || self.followers.is_some() {
            return Err(TopologyError::UnknownFormat {
                reason: "both \"nodes\" (networkx) and \"leader\"/\"followers\" (ours)".into(),
            });
        }
        let links = match (self.links, self.edges) {
            (Some(_), Some(_)) => {
                return Err(TopologyError::UnknownFormat {
                    reason: "both \"links\" and \"edges\"".into(),
                })
            }
            (Some(links), None) | (None, Some(links)) => convert(links, true)?,
            (None, None) => Vec::new(),
        };
        let ids: Vec<NodeId> = self
            .nodes
            .unwrap_or_default()
            .into_iter()
            .map(|n| n.id)
            .collect();
        let leader = match self.graph.unwrap_or_default().leader {
            Some(leader) if ids.contains(&leader) => leader,
            Some(leader) => return Err(TopologyError::LeaderNotANode { leader }),
            None => ids
                .iter()
                .find(|id| id.0 == "0")
                .cloned()
                .ok_or(TopologyError::MissingLeader)?,
        };
        Ok(Topology {
            followers: ids.into_iter().filter(|id| *id != leader).collect(),
            leader,
            edges: links,
        })
    }
}
