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
            r#"{"directed": true, "nodes": [{"id": 1}, {"id": 2}], "links": []}"#,
            TopologyError::MissingLeader,
        ),
        (
            r#"{"directed": true, "graph": {"leader": 9}, "nodes": [{"id": 1}], "links": []}"#,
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

/// The serde error of a text that is not a graph file.
fn rejected(text: &str) -> String {
    serde_json::from_str::<GraphFile>(text)
        .unwrap_err()
        .to_string()
}

#[test]
fn node_link_without_directed_is_undirected_as_in_networkx() {
    // Each link both ways, except into the leader: 0–1, 1–2 give 0→1, 1→2, 2→1.
    let edges = |t: Topology| {
        t.edges
            .into_iter()
            .map(|e| (e.from.0, e.to.0))
            .collect::<Vec<_>>()
    };
    let pairs = |p: &[(&str, &str)]| {
        p.iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect::<Vec<_>>()
    };
    let links = r#""nodes": [{"id": 0}, {"id": 1}, {"id": 2}],
        "links": [{"source": 0, "target": 1}, {"source": 1, "target": 2}]"#;
    let both = pairs(&[("0", "1"), ("1", "2"), ("2", "1")]);
    for directed in ["", r#""directed": false,"#] {
        let t = parse(&format!("{{{directed} {links}}}")).unwrap();
        assert_eq!(edges(t), both, "{directed}");
    }
    let t = parse(&format!(r#"{{"directed": true, {links}}}"#)).unwrap();
    assert_eq!(edges(t), pairs(&[("0", "1"), ("1", "2")]));
}

#[test]
fn unknown_keys_are_refused_in_every_object() {
    let cases = [
        (
            r#"{"leader": 0, "followers": [1], "edges": [{"from": 0, "to": 1, "wieght": 50}]}"#,
            "wieght",
        ),
        (
            r#"{"leader": 0, "followers": [1], "edges": [], "extra": 1}"#,
            "extra",
        ),
        (
            r#"{"directed": true, "nodes": [{"id": 0, "colour": "red"}], "links": []}"#,
            "colour",
        ),
        (
            // networkx's own `name` is accepted and ignored; a typo is not.
            r#"{"directed": true, "graph": {"name": "g", "leadr": 0}, "nodes": [{"id": 0}], "links": []}"#,
            "leadr",
        ),
    ];
    for (text, key) in cases {
        let message = rejected(text);
        assert!(
            message.contains(&format!("unknown field `{key}`")),
            "{message}"
        );
    }
}

#[test]
fn null_and_arrays_are_refused_where_values_and_objects_are_due() {
    let null_weight =
        r#"{"leader": 0, "followers": [1], "edges": [{"from": 0, "to": 1, "weight": null}]}"#;
    assert!(rejected(null_weight).contains("invalid type: null, expected f64"));
    let null_leader = r#"{"leader": null, "followers": [1], "edges": []}"#;
    assert!(rejected(null_leader).contains("invalid type: null"));
    for text in [
        r#"["0", [1], []]"#,
        r#"{"leader": 0, "followers": [1], "edges": [[0, 1, 2.0]]}"#,
    ] {
        let message = rejected(text);
        assert!(message.contains("expected a JSON object"), "{message}");
    }
    let mixed = r#"{"leader": 0, "followers": [1], "edges": [{"from": 0, "target": 1}]}"#;
    assert_eq!(
        parse(mixed).unwrap_err().to_string(),
        "unrecognised graph format: edge 0 mixes \"from\"/\"to\" with \"source\"/\"target\""
    );
}

#[test]
fn node_ids_out_of_range_or_nested_say_so() {
    let big = r#"{"leader": 18446744073709551616, "followers": [1], "edges": []}"#;
    let message = rejected(big);
    assert!(
        message.contains("is not an integer within 64 bits"),
        "{message}"
    );
    // The largest u64 and the smallest i64 are ids.
    let edge = r#"{"from": -9223372036854775808, "to": 18446744073709551615}"#;
    let text = format!(
        r#"{{"leader": -9223372036854775808, "followers": [18446744073709551615], "edges": [{edge}]}}"#
    );
    assert_eq!(parse(&text).unwrap().followers[0].0, "18446744073709551615");
    let deep = format!(
        r#"{{"leader": {}0{}, "followers": [1], "edges": []}}"#,
        "[".repeat(500),
        "]".repeat(500)
    );
    let message = rejected(&deep);
    assert!(
        message.contains("invalid type: sequence, expected a node id"),
        "{message}"
    );
}

#[test]
fn control_characters_in_ids_are_escaped_in_messages() {
    let text =
        "{\"leader\": 0, \"followers\": [\"a\\u001b[31m\", \"a\\u001b[31m\"], \"edges\": []}";
    let t = parse(text).unwrap();
    let message = t.validate().unwrap_err().to_string();
    assert_eq!(message, "node \"a\\u{1b}[31m\" is listed twice");
    assert!(!message.chars().any(char::is_control));
}
