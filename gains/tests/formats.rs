//! Both graph formats parse to the same topology; format-level errors.

use elsync_gains::{GraphFile, Topology, TopologyError};

fn parse(text: &str) -> Result<Topology, TopologyError> {
    serde_json::from_str::<GraphFile>(text)
        .unwrap()
        .into_topology()
}

const PAPER_EDGES: &str = r#"[{"source": 0, "target": 1}, {"source": 1, "target": 2},
    {"source": 3, "target": 1}, {"source": 2, "target": 4}, {"source": 4, "target": 3}]"#;
const PAPER_NODES: &str = r#"[{"id": 0}, {"id": 1}, {"id": 2}, {"id": 3}, {"id": 4}]"#;

#[test]
fn shipped_example_is_the_built_in_graph() {
    let text = include_str!("../../examples/paper_graph.json");
    assert_eq!(parse(text).unwrap(), Topology::paper());
}

#[test]
fn networkx_links_and_edges_keys_both_work() {
    for key in ["links", "edges"] {
        let text =
            format!(r#"{{"directed": true, "nodes": {PAPER_NODES}, "{key}": {PAPER_EDGES}}}"#);
        assert_eq!(parse(&text).unwrap(), Topology::paper(), "{key}");
    }
}

#[test]
fn networkx_leader_from_graph_attribute() {
    let text = r#"{"directed": true, "graph": {"leader": "L"}, "nodes": [{"id": "L"}, {"id": 0}],
        "links": [{"source": "L", "target": 0, "weight": 2}]}"#;
    let t = parse(text).unwrap();
    assert_eq!(t.leader.0, "L");
    assert_eq!(t.followers.len(), 1);
    assert_eq!(t.edges[0].weight, 2.0);
}

#[test]
fn networkx_format_errors() {
    let cases = [
        (
            r#"{"directed": false, "nodes": [{"id": 0}], "links": []}"#,
            TopologyError::Undirected,
        ),
        (
            r#"{"nodes": [{"id": 1}, {"id": 2}], "links": []}"#,
            TopologyError::MissingLeader,
        ),
        (
            r#"{"graph": {"leader": 9}, "nodes": [{"id": 1}], "links": []}"#,
            TopologyError::LeaderNotANode { leader: 9.into() },
        ),
    ];
    for (text, expected) in cases {
        assert_eq!(parse(text).unwrap_err(), expected, "{text}");
    }
}

#[test]
fn our_format_needs_leader_and_followers() {
    let err = parse(r#"{"followers": [1], "edges": []}"#).unwrap_err();
    assert!(
        matches!(err, TopologyError::UnknownFormat { .. }),
        "{err:?}"
    );
    let err = parse(r#"{"leader": 0, "followers": [1], "edges": [{"from": 0}]}"#).unwrap_err();
    assert_eq!(
        err.to_string(),
        "unrecognised graph format: edge 0 has no \"to\""
    );
}
