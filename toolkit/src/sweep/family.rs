//! Generated graph families, an axis of plausible failures and extensions of one graph:
//!
//! - `drop_one_edge`: one graph per edge, in edge order, without that edge (label
//!   `drop <from>-><to>`); a graph whose leader no longer reaches every follower is kept,
//!   with the reason, and its cells are rows with status `no spanning tree`;
//! - `add_one_follower`: one graph per existing node (the leader, then the followers in
//!   order), with a new follower that listens to that node alone with weight 1 (label
//!   `add <node>-><new>`); the new id is one more than the largest integer id, or `new`,
//!   `new1`, … where an id is not an integer. It has the common `robot`.
//!
//! The graphs are written in the format of `elsync gains` (`leader`, `followers`, `edges`),
//! whatever the format of the original (ours or networkx node-link).

use crate::sim::scenario::ScenarioGraph;
use elsync_gains::{Edge, NodeId, Topology, TopologyError};
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// One generated graph of a family.
#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    /// Its name in the table (`drop 3->1`, `add 2->5`).
    pub label: String,
    /// The graph (the format of `elsync gains`).
    pub graph: serde_json::Value,
    /// Why it has no spanning tree from the leader (its cells are rows with status
    /// `no spanning tree`, not errors), `None` if it has one.
    pub no_spanning_tree: Option<String>,
}

/// The generated graph families.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FamilyKind {
    /// One graph per edge, without that edge (a dropped link).
    DropOneEdge,
    /// One graph per existing node, with a new follower that listens to that node only
    /// (a new robot).
    AddOneFollower,
}

/// The members of family `kind` of `graph`.
///
/// # Errors
/// What is wrong with `graph` (not a valid graph, no edge to drop).
pub fn members(kind: FamilyKind, graph: &Value) -> Result<Vec<Member>, String> {
    let topology = topology(graph)?;
    let members = match kind {
        FamilyKind::DropOneEdge => drop_one_edge(&topology)?,
        FamilyKind::AddOneFollower => add_one_follower(&topology)?,
    };
    match members.is_empty() {
        true => Err("the graph has no edge to drop".into()),
        false => Ok(members),
    }
}

/// The graph, checked (it must have a spanning tree from the leader: the family's starting
/// point is a working network).
fn topology(graph: &Value) -> Result<Topology, String> {
    let graph = ScenarioGraph::from_value(graph).map_err(|e| e.to_string())?;
    let topology = graph.topology().clone();
    topology
        .validate()
        .map_err(|e| format!("the family's graph: {e}"))?;
    Ok(topology)
}

fn member(label: String, topology: &Topology) -> Result<Member, String> {
    let no_spanning_tree = match topology.validate() {
        Ok(_) => None,
        Err(e @ (TopologyError::UnreachableFollowers { .. } | TopologyError::NoEdges { .. })) => {
            Some(e.to_string())
        }
        Err(e) => return Err(format!("{label}: {e}")),
    };
    let graph = serde_json::to_value(topology).map_err(|e| format!("internal: {e}"))?;
    Ok(Member {
        label,
        graph,
        no_spanning_tree,
    })
}

fn drop_one_edge(t: &Topology) -> Result<Vec<Member>, String> {
    (0..t.edges.len())
        .map(|k| {
            let mut dropped = t.clone();
            let e = dropped.edges.remove(k);
            member(format!("drop {}->{}", e.from, e.to), &dropped)
        })
        .collect()
}

fn add_one_follower(t: &Topology) -> Result<Vec<Member>, String> {
    let new = new_id(t);
    std::iter::once(&t.leader)
        .chain(&t.followers)
        .map(|node| {
            let mut grown = t.clone();
            grown.followers.push(new.clone());
            grown.edges.push(Edge {
                from: node.clone(),
                to: new.clone(),
                weight: 1.0,
            });
            member(format!("add {node}->{new}"), &grown)
        })
        .collect()
}

/// An id no node has: one more than the largest integer id, or `new`, `new1`, ….
fn new_id(t: &Topology) -> NodeId {
    let ids: Vec<&str> = std::iter::once(&t.leader)
        .chain(&t.followers)
        .map(|id| id.0.as_str())
        .collect();
    let numbers: Option<Vec<u64>> = ids.iter().map(|id| id.parse().ok()).collect();
    if let Some(max) = numbers.and_then(|n| n.into_iter().max()) {
        if let Some(next) = max.checked_add(1) {
            return NodeId(next.to_string());
        }
    }
    let free = (0..)
        .map(|k: usize| match k {
            0 => "new".to_string(),
            k => format!("new{k}"),
        })
        .find(|c| !ids.contains(&c.as_str()));
    NodeId(free.unwrap_or_default())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn paper() -> Value {
        serde_json::to_value(Topology::paper()).unwrap()
    }

    #[test]
    fn dropping_each_edge_of_the_paper_graph() {
        let m = members(FamilyKind::DropOneEdge, &paper()).unwrap();
        let labels: Vec<&str> = m.iter().map(|m| m.label.as_str()).collect();
        assert_eq!(
            labels,
            [
                "drop 0->1",
                "drop 1->2",
                "drop 3->1",
                "drop 2->4",
                "drop 4->3"
            ]
        );
        // The paper's graph is a cycle 1→2→4→3→1 fed at 1: only 3→1 can go.
        let lost: Vec<bool> = m.iter().map(|m| m.no_spanning_tree.is_some()).collect();
        assert_eq!(lost, [true, true, false, true, true]);
        assert!(m[0]
            .no_spanning_tree
            .as_ref()
            .unwrap()
            .contains("cannot reach"));
        assert_eq!(m[2].graph["edges"].as_array().unwrap().len(), 4);
    }

    #[test]
    fn a_new_follower_listens_to_each_node_in_turn() {
        let m = members(FamilyKind::AddOneFollower, &paper()).unwrap();
        assert_eq!(m.len(), 5);
        assert_eq!(m[0].label, "add 0->5");
        assert_eq!(m[4].label, "add 4->5");
        assert!(m.iter().all(|m| m.no_spanning_tree.is_none()));
        assert_eq!(m[3].graph["followers"], json!(["1", "2", "3", "4", "5"]));
        let star = json!({"leader": "a", "followers": ["b", "new"], "edges": [
            {"from": "a", "to": "b"}, {"from": "a", "to": "new"}]});
        let m = members(FamilyKind::AddOneFollower, &star).unwrap();
        assert_eq!(m[0].label, "add a->new1");
    }

    #[test]
    fn a_bad_or_edgeless_graph_is_refused() {
        let err = members(FamilyKind::DropOneEdge, &json!({"leader": 0})).unwrap_err();
        assert!(err.contains("followers"), "{err}");
        let lonely = json!({"leader": 0, "followers": [1], "edges": []});
        let err = members(FamilyKind::DropOneEdge, &lonely).unwrap_err();
        assert!(err.contains("the family's graph"), "{err}");
    }
}
