//! Fuzzing the graph parsers (our JSON and networkx node-link) with structured
//! generators. `cargo test` runs 10⁴ cases per target; the long pass is
//! `scripts/fuzz` (`ELSYNC_FUZZ_CASES=1000000`). Properties: no panic; every failure is a
//! named bad-input error (a serde error with a position, or a `TopologyError` whose
//! message carries no raw control character); a valid generated graph round-trips.

use elsync_gains::{Edge, GraphFile, NodeId, Topology};
use elsync_test_support::fuzz_config;
use proptest::prelude::*;
use serde_json::{json, Map, Value};

/// The keys either format uses, plus near-misses and strangers.
const KEYS: &[&str] = &[
    "leader",
    "followers",
    "edges",
    "from",
    "to",
    "weight",
    "nodes",
    "links",
    "source",
    "target",
    "directed",
    "multigraph",
    "graph",
    "id",
    "wieght",
    "Leader",
    "",
    "\u{1b}[31m",
];

/// Leaves that are plausible for every field: ids, weights (with extreme and invalid
/// ones), booleans, null, strings with control characters.
fn leaf() -> impl Strategy<Value = Value> {
    prop_oneof![
        (-3i64..6).prop_map(Value::from),
        any::<i64>().prop_map(Value::from),
        any::<u64>().prop_map(Value::from),
        prop::sample::select(vec![
            0.0,
            -1.0,
            1e-200,
            1e308,
            2.5,
            1.8446744073709552e19,
            5e-324
        ])
        .prop_map(|w| json!(w)),
        any::<bool>().prop_map(Value::from),
        Just(Value::Null),
        "[a-c0-3\u{0}-\u{1f}]{0,3}".prop_map(Value::from),
    ]
}

/// Random JSON shaped like graph files: objects keyed from [`KEYS`], arrays, leaves.
fn json_like() -> impl Strategy<Value = Value> {
    leaf().prop_recursive(5, 64, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::vec((prop::sample::select(KEYS), inner), 0..6).prop_map(|kv| {
                Value::Object(kv.into_iter().map(|(k, v)| (k.to_string(), v)).collect())
            }),
        ]
    })
}

/// A text that is valid JSON of a graph-like shape, or such a text with one byte
/// replaced (often no longer JSON at all).
fn text(top: impl Strategy<Value = Value>) -> impl Strategy<Value = String> {
    (
        top,
        any::<prop::sample::Index>(),
        any::<u8>(),
        any::<bool>(),
    )
        .prop_map(|(value, at, byte, mutate)| {
            let mut bytes = value.to_string().into_bytes();
            if mutate && !bytes.is_empty() {
                let i = at.index(bytes.len());
                bytes[i] = byte;
            }
            String::from_utf8_lossy(&bytes).into_owned()
        })
}

/// A top-level object with the keys of our format, or of networkx's.
fn graph_like(networkx: bool) -> impl Strategy<Value = Value> {
    let keys: &[&str] = match networkx {
        false => &["leader", "followers", "edges"],
        true => &["directed", "multigraph", "graph", "nodes", "links"],
    };
    prop::collection::vec(json_like(), keys.len()).prop_map(move |values| {
        Value::Object(
            keys.iter()
                .map(|k| k.to_string())
                .zip(values)
                .collect::<Map<_, _>>(),
        )
    })
}

/// Parses, interprets and validates `text`; every failure must be a bad-input error (the
/// types make it one: serde's, with a position, or a TopologyError), and a TopologyError's
/// message must carry no raw control character. (serde's messages quote unknown keys
/// verbatim, control characters included — the fuzzer found `"\u001b[31m"` as a key —
/// so escaping them is left to whoever prints a serde error.)
fn check_no_panic(text: &str) -> Result<(), TestCaseError> {
    let message = match serde_json::from_str::<GraphFile>(text) {
        Err(e) => {
            prop_assert!(e.line() >= 1, "serde errors carry a position: {e}");
            return Ok(());
        }
        Ok(file) => match file.into_topology().and_then(|t| t.validate().map(|_| ())) {
            Ok(()) => return Ok(()),
            Err(e) => e.to_string(),
        },
    };
    prop_assert!(!message.is_empty());
    prop_assert!(
        !message.chars().any(|c| c.is_control() && c != '\n'),
        "raw control character in {message:?}"
    );
    Ok(())
}

/// Valid graphs: distinct ids (integers or strings, some with control characters),
/// edges from a spanning tree plus random extras, weights over six decades at any scale.
fn valid_topology() -> impl Strategy<Value = Topology> {
    (1usize..8).prop_flat_map(|n| {
        let ids = prop::collection::vec(
            prop_oneof![
                any::<i64>().prop_map(NodeId::from),
                "[a-z\u{1}-\u{1f}]{1,4}".prop_map(|s| NodeId(format!("s{s}"))),
            ],
            n + 1,
        );
        let parents = prop::collection::vec(any::<prop::sample::Index>(), n);
        // Weights over six decades (within WEIGHT_RATIO_LIMIT, 1e8, with room for powi rounding)
        // around a common scale anywhere in 10^-30 … 10^30.
        let weights = prop::collection::vec(-3i32..=3, n);
        let scale = -26i32..26;
        (ids, parents, weights, scale).prop_filter_map(
            "distinct ids",
            move |(ids, parents, w, s)| {
                let mut seen = std::collections::HashSet::new();
                if !ids.iter().all(|id| seen.insert(id.clone())) {
                    return None;
                }
                let edges = (1..=n)
                    .map(|k| Edge {
                        from: ids[parents[k - 1].index(k)].clone(),
                        to: ids[k].clone(),
                        weight: 10f64.powi(w[k - 1] + s),
                    })
                    .collect();
                Some(Topology {
                    leader: ids[0].clone(),
                    followers: ids[1..].to_vec(),
                    edges,
                })
            },
        )
    })
}

/// The topology written in networkx's node-link format (directed).
fn node_link(t: &Topology) -> Value {
    let nodes: Vec<Value> = std::iter::once(&t.leader)
        .chain(&t.followers)
        .map(|id| json!({ "id": id }))
        .collect();
    let links: Vec<Value> = t
        .edges
        .iter()
        .map(|e| json!({ "source": e.from, "target": e.to, "weight": e.weight }))
        .collect();
    json!({ "directed": true, "multigraph": false, "graph": { "leader": t.leader },
            "nodes": nodes, "links": links })
}

fn parse(text: &str) -> Topology {
    serde_json::from_str::<GraphFile>(text)
        .unwrap()
        .into_topology()
        .unwrap()
}

proptest! {
    #![proptest_config(fuzz_config())]

    #[test]
    fn our_format_never_panics(t in text(graph_like(false))) {
        check_no_panic(&t)?;
    }

    #[test]
    fn node_link_never_panics(t in text(graph_like(true))) {
        check_no_panic(&t)?;
    }

    #[test]
    fn valid_graphs_round_trip_in_both_formats(t in valid_topology()) {
        prop_assert!(t.validate().is_ok());
        let ours = serde_json::to_string(&t).unwrap();
        prop_assert_eq!(&parse(&ours), &t);
        prop_assert_eq!(&parse(&node_link(&t).to_string()), &t);
    }
}
