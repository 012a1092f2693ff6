//! The two JSON graph formats accepted: ours and networkx's node-link format. Both are read
//! strictly: every object accepts only its own keys, a key given as `null` is an error (not
//! "absent"), and an array is refused where an object is due.
//!
//! Ours (see `examples/paper_graph.json`):
//! ```json
//! { "leader": 0, "followers": [1, 2, 3, 4],
//!   "edges": [ {"from": 0, "to": 1}, {"from": 3, "to": 1, "weight": 2.5} ] }
//! ```
//! `{"from": 3, "to": 1}` means follower 1 *receives* 3's information (a_13 = weight);
//! an edge from the leader into i sets b_i. `weight` defaults to 1.
//!
//! networkx (`networkx.node_link_data(G)`): keys `directed`, `multigraph`, `graph`,
//! `nodes` (objects with an `id`; networkx's `name`, `pos` and `label` attributes are
//! ignored) and the edges under `links` (networkx < 3.4 default) or `edges`
//! (`edges="edges"`), each with `source`, `target` and an optional `weight` (and the
//! ignored `key`, `name`, `label`; `graph` may hold `leader` and an ignored `name`);
//! `source → target` has the same meaning as `from → to`. The leader is `graph.leader` if
//! present, else the node with id 0 (a documented choice: networkx has no leader; a graph
//! with neither is [`TopologyError::MissingLeader`]). As in networkx, a graph without `"directed": true`
//! is undirected: each link then carries information both ways, except into the leader
//! (a link between the leader and i is the edge leader → i). Multigraphs are refused.

use std::fmt;
use std::marker::PhantomData;

use serde::de::{value::MapAccessDeserializer, MapAccess, Visitor};
use serde::{Deserialize, Deserializer};

use crate::error::TopologyError;
use crate::topology::{Edge, NodeId, Topology};

/// A graph file in either format, as parsed by serde; [`GraphFile::into_topology`] decides
/// which one it is.
#[derive(Debug, Clone)]
pub struct GraphFile(Fields);

impl<'de> Deserialize<'de> for GraphFile {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Object::<Fields>::deserialize(d).map(|o| GraphFile(o.0))
    }
}

/// Every top-level key of either format.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Fields {
    /// Ours: the leader's id.
    #[serde(default, deserialize_with = "present")]
    leader: Option<NodeId>,
    /// Ours: the followers' ids.
    #[serde(default, deserialize_with = "present")]
    followers: Option<Vec<NodeId>>,
    /// Ours: `from`/`to` edges; or networkx: `source`/`target` edges.
    #[serde(default, deserialize_with = "present")]
    edges: Option<Vec<Object<AnyEdge>>>,
    /// networkx: the nodes.
    #[serde(default, deserialize_with = "present")]
    nodes: Option<Vec<Object<NodeLinkNode>>>,
    /// networkx: the edges (older key).
    #[serde(default, deserialize_with = "present")]
    links: Option<Vec<Object<AnyEdge>>>,
    /// networkx: whether the graph is directed (absent: undirected, as in networkx).
    #[serde(default, deserialize_with = "present")]
    directed: Option<bool>,
    /// networkx: whether parallel edges are allowed (only `false` is accepted).
    #[serde(default, deserialize_with = "present")]
    multigraph: Option<bool>,
    /// networkx: graph attributes, where `leader` may be given.
    #[serde(default, deserialize_with = "present")]
    graph: Option<Object<NodeLinkAttrs>>,
}

/// A key that, if present, must hold a `T` (so `null` is an error, not "absent"; serde's
/// own `Option` reads `null` as `None`).
fn present<'de, D: Deserializer<'de>, T: Deserialize<'de>>(d: D) -> Result<Option<T>, D::Error> {
    T::deserialize(d).map(Some)
}

/// A JSON object read as `T`. serde's derived structs also accept an array of the field
/// values in order; this refuses it.
#[derive(Debug, Clone)]
struct Object<T>(T);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Object<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Only<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for Only<T> {
            type Value = T;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a JSON object")
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<T, A::Error> {
                T::deserialize(MapAccessDeserializer::new(map))
            }
        }
        d.deserialize_map(Only(PhantomData)).map(Object)
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct NodeLinkNode {
    id: NodeId,
    /// networkx attributes that carry no weight here (`G.add_node(1, name=…, pos=…)`),
    /// accepted and ignored; any other key is refused as a typo.
    #[serde(default)]
    #[allow(dead_code)]
    name: Option<serde::de::IgnoredAny>,
    #[serde(default)]
    #[allow(dead_code)]
    pos: Option<serde::de::IgnoredAny>,
    #[serde(default)]
    #[allow(dead_code)]
    label: Option<serde::de::IgnoredAny>,
}

/// An edge of either format.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct AnyEdge {
    #[serde(default, deserialize_with = "present")]
    from: Option<NodeId>,
    #[serde(default, deserialize_with = "present")]
    to: Option<NodeId>,
    #[serde(default, deserialize_with = "present")]
    source: Option<NodeId>,
    #[serde(default, deserialize_with = "present")]
    target: Option<NodeId>,
    #[serde(default, deserialize_with = "present")]
    weight: Option<f64>,
    /// networkx link attributes ignored here: a multigraph's `key`, a `name` or `label`
    /// (refused in our format, which has no such keys).
    #[serde(default, deserialize_with = "present")]
    key: Option<serde::de::IgnoredAny>,
    #[serde(default, deserialize_with = "present")]
    name: Option<serde::de::IgnoredAny>,
    #[serde(default, deserialize_with = "present")]
    label: Option<serde::de::IgnoredAny>,
}

impl AnyEdge {
    /// The edge with the given endpoint keys, or which key edge number `k` lacks or
    /// should not have.
    fn endpoints(self, k: usize, networkx: bool) -> Result<Edge, TopologyError> {
        let (from, to, keys, other) = match networkx {
            true => (
                self.source,
                self.target,
                ["source", "target"],
                [self.from, self.to],
            ),
            false => (
                self.from,
                self.to,
                ["from", "to"],
                [self.source, self.target],
            ),
        };
        let format = |reason: String| TopologyError::UnknownFormat { reason };
        let attributes = [
            ("key", self.key.is_some()),
            ("name", self.name.is_some()),
            ("label", self.label.is_some()),
        ];
        if let Some((key, _)) = attributes.iter().find(|(_, given)| *given && !networkx) {
            return Err(format(format!(
                "edge {k} has \"{key}\", a networkx attribute, in our format"
            )));
        }
        if other.iter().any(Option::is_some) {
            return Err(format(format!(
                "edge {k} mixes \"from\"/\"to\" with \"source\"/\"target\""
            )));
        }
        let missing = |key: &str| format(format!("edge {k} has no \"{key}\""));
        Ok(Edge {
            from: from.ok_or_else(|| missing(keys[0]))?,
            to: to.ok_or_else(|| missing(keys[1]))?,
            weight: self.weight.unwrap_or(1.0),
        })
    }
}

fn convert(edges: Vec<Object<AnyEdge>>, networkx: bool) -> Result<Vec<Edge>, TopologyError> {
    edges
        .into_iter()
        .enumerate()
        .map(|(k, e)| e.0.endpoints(k, networkx))
        .collect()
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct NodeLinkAttrs {
    #[serde(default, deserialize_with = "present")]
    leader: Option<NodeId>,
    /// networkx's graph name (`nx.DiGraph(name=…)`), ignored.
    #[serde(default)]
    #[allow(dead_code)]
    name: Option<serde::de::IgnoredAny>,
}

impl GraphFile {
    /// Interprets the file as our format or networkx node-link (not yet validated).
    ///
    /// # Errors
    /// [`TopologyError::UnknownFormat`] if it is neither (or a multigraph),
    /// [`TopologyError::MissingLeader`], [`TopologyError::LeaderNotANode`].
    pub fn into_topology(self) -> Result<Topology, TopologyError> {
        match self.0.nodes.is_some() {
            true => self.0.node_link(),
            false => self.0.ours(),
        }
    }
}

impl Fields {
    fn ours(self) -> Result<Topology, TopologyError> {
        let unknown = |reason: &str| TopologyError::UnknownFormat {
            reason: reason.to_string(),
        };
        for (key, given) in [
            ("links", self.links.is_some()),
            ("directed", self.directed.is_some()),
            ("multigraph", self.multigraph.is_some()),
            ("graph", self.graph.is_some()),
        ] {
            if given {
                return Err(TopologyError::UnknownFormat {
                    reason: format!("\"{key}\" (networkx) without \"nodes\""),
                });
            }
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
        let format = |reason: &str| TopologyError::UnknownFormat {
            reason: reason.into(),
        };
        if self.leader.is_some() || self.followers.is_some() {
            return Err(format(
                "both \"nodes\" (networkx) and \"leader\"/\"followers\" (ours)",
            ));
        }
        if self.multigraph == Some(true) {
            return Err(format(
                "a multigraph (parallel edges) is not a weighted digraph",
            ));
        }
        let links = match (self.links, self.edges) {
            (Some(_), Some(_)) => return Err(format("both \"links\" and \"edges\"")),
            (Some(links), None) | (None, Some(links)) => convert(links, true)?,
            (None, None) => Vec::new(),
        };
        let ids: Vec<NodeId> = self
            .nodes
            .unwrap_or_default()
            .into_iter()
            .map(|n| n.0.id)
            .collect();
        let leader = match self.graph.map(|g| g.0.leader).unwrap_or_default() {
            Some(leader) if ids.contains(&leader) => leader,
            Some(leader) => return Err(TopologyError::LeaderNotANode { leader }),
            None => ids
                .iter()
                .find(|id| id.0 == "0")
                .cloned()
                .ok_or(TopologyError::MissingLeader)?,
        };
        let edges = match self.directed == Some(true) {
            true => links,
            false => both_ways(links, &leader),
        };
        Ok(Topology {
            followers: ids.into_iter().filter(|id| *id != leader).collect(),
            leader,
            edges,
        })
    }
}

/// The edges of an undirected graph: each link in both directions, except into the leader.
fn both_ways(links: Vec<Edge>, leader: &NodeId) -> Vec<Edge> {
    links
        .into_iter()
        .flat_map(|e| {
            let back = Edge {
                from: e.to.clone(),
                to: e.from.clone(),
                weight: e.weight,
            };
            let forward = (e.to != *leader).then_some(e);
            forward
                .into_iter()
                .chain((back.to != *leader).then_some(back))
        })
        .collect()
}
