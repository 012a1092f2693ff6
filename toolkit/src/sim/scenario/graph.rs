//! The scenario's graph, typed when the scenario is read: either format of the gains crate
//! (ours or networkx node-link, [`GraphFile`]) as a [`Topology`]. It is checked against
//! Assumption 2 ([`Topology::validate`]) when the scenario is prepared, so that a graph
//! without a spanning tree is a field error naming `graph`, and a sweep's graph family can
//! hold one.

use std::hash::{Hash, Hasher};

use elsync_gains::{Edge, GraphFile, NodeId, Topology, TopologyError};
use serde::{Deserialize, Serialize, Serializer};

/// A scenario's communication graph, in the format of `elsync gains`: equal (and hashed) by
/// its ids and the bits of its weights, so that it keys a cache of prepared graphs.
#[derive(Debug, Clone, Deserialize)]
#[serde(try_from = "GraphFile")]
pub struct ScenarioGraph(Topology);

impl ScenarioGraph {
    /// The paper's Fig. 1 graph: leader 0; edges 0→1, 1→2, 3→1, 2→4, 4→3 (the gains crate's).
    #[must_use]
    pub fn paper() -> Self {
        Self(Topology::paper())
    }

    /// The graph as given (not yet validated).
    #[must_use]
    pub fn topology(&self) -> &Topology {
        &self.0
    }

    /// Its follower ids, in the order of the rows of L and B.
    pub fn follower_ids(&self) -> impl Iterator<Item = &str> {
        self.0.followers.iter().map(|id| id.0.as_str())
    }

    /// Reads a graph from a JSON value in either format.
    ///
    /// # Errors
    /// serde's message if it is neither format.
    pub fn from_value(value: &serde_json::Value) -> Result<Self, serde_json::Error> {
        Self::deserialize(value)
    }
}

impl From<Topology> for ScenarioGraph {
    fn from(t: Topology) -> Self {
        Self(t)
    }
}

impl TryFrom<GraphFile> for ScenarioGraph {
    type Error = TopologyError;

    fn try_from(file: GraphFile) -> Result<Self, TopologyError> {
        file.into_topology().map(Self)
    }
}

/// Written in our format with its keys in alphabetical order (`edges`, `followers`,
/// `leader`; each edge `from`, `to`, `weight`), the order of the JSON object it was before
/// it was typed, so that a written scenario reads as it did.
impl Serialize for ScenarioGraph {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Written<'a> {
            edges: &'a [Edge],
            followers: &'a [NodeId],
            leader: &'a NodeId,
        }
        let t = &self.0;
        Written {
            edges: &t.edges,
            followers: &t.followers,
            leader: &t.leader,
        }
        .serialize(s)
    }
}

impl PartialEq for ScenarioGraph {
    fn eq(&self, other: &Self) -> bool {
        let (a, b) = (&self.0, &other.0);
        a.leader == b.leader
            && a.followers == b.followers
            && a.edges.len() == b.edges.len()
            && a.edges.iter().zip(&b.edges).all(|(x, y)| {
                x.from == y.from && x.to == y.to && x.weight.to_bits() == y.weight.to_bits()
            })
    }
}

impl Eq for ScenarioGraph {}

impl Hash for ScenarioGraph {
    fn hash<H: Hasher>(&self, h: &mut H) {
        self.0.leader.hash(h);
        self.0.followers.hash(h);
        for e in &self.0.edges {
            e.from.hash(h);
            e.to.hash(h);
            e.weight.to_bits().hash(h);
        }
    }
}
