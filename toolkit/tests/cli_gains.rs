//! `elsync gains` through the built binary: every graph error exits 2 with a clear message,
//! the paper's graph prints both P, and --json has the schema's keys with finite numbers.

use std::path::PathBuf;
use std::process::{Command, Output};

fn elsync(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_elsync"))
        .args(args)
        .output()
        .expect("the elsync binary runs")
}

/// Writes `text` to a fresh file in the target's temporary directory.
fn graph_file(name: &str, text: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_gains");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Runs `elsync gains --graph FILE` on `text`; asserts exit code 2 and that stderr is one
/// `error: FILE...` message containing `needle`.
fn assert_input_error(name: &str, text: &str, needle: &str) {
    let path = graph_file(name, text);
    let out = elsync(&["gains", "--graph", path.to_str().unwrap()]);
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.starts_with(&format!("error: {}", path.display())),
        "{stderr}"
    );
    assert!(stderr.contains(needle), "expected {needle:?} in {stderr}");
    assert!(
        out.stdout.is_empty(),
        "nothing is computed from a bad graph"
    );
}

#[test]
fn unreachable_followers_are_all_named() {
    let text = r#"{"leader": 0, "followers": [1, 2, 3, "x"],
        "edges": [{"from": 0, "to": 1}, {"from": 3, "to": 2}, {"from": 2, "to": "x"}]}"#;
    assert_input_error(
        "unreachable.json",
        text,
        "Assumption 2 fails: the leader 0 cannot reach follower(s) 2, 3, x",
    );
}

#[test]
fn self_loop() {
    let text =
        r#"{"leader": 0, "followers": [1], "edges": [{"from": 0, "to": 1}, {"from": 1, "to": 1}]}"#;
    assert_input_error("self_loop.json", text, "self-loop at node 1");
}

#[test]
fn duplicate_edge() {
    let text = r#"{"leader": 0, "followers": [1], "edges": [{"from": 0, "to": 1}, {"from": 0, "to": "1"}]}"#;
    assert_input_error("duplicate.json", text, "duplicate edge 0 -> 1");
}

#[test]
fn unknown_node() {
    let text =
        r#"{"leader": 0, "followers": [1], "edges": [{"from": 0, "to": 1}, {"from": 7, "to": 1}]}"#;
    assert_input_error("unknown.json", text, "edge 7 -> 1 names unknown node 7");
}

#[test]
fn non_positive_weight() {
    let text = r#"{"leader": 0, "followers": [1], "edges": [{"from": 0, "to": 1, "weight": -2}]}"#;
    assert_input_error(
        "negative.json",
        text,
        "edge 0 -> 1 has weight -2; weights must be positive",
    );
    let text = r#"{"leader": 0, "followers": [1], "edges": [{"from": 0, "to": 1, "weight": 0}]}"#;
    assert_input_error("zero.json", text, "edge 0 -> 1 has weight 0");
}

#[test]
fn non_finite_weight() {
    // JSON has no NaN or infinity; an overflowing literal is where they come from.
    let text =
        r#"{"leader": 0, "followers": [1], "edges": [{"from": 0, "to": 1, "weight": 1e999}]}"#;
    assert_input_error("infinite.json", text, ":1:78: number out of range");
}

#[test]
fn edge_into_leader() {
    let text =
        r#"{"leader": 0, "followers": [1], "edges": [{"from": 0, "to": 1}, {"from": 1, "to": 0}]}"#;
    assert_input_error("into_leader.json", text, "edge 1 -> 0 goes into the leader");
}

#[test]
fn no_followers() {
    let text = r#"{"leader": 0, "followers": [], "edges": []}"#;
    assert_input_error("no_followers.json", text, "the graph has no followers");
}

#[test]
fn malformed_json_names_line_and_column() {
    let text = "{\"leader\": 0,\n \"followers\": [1,,2]}";
    assert_input_error("malformed.json", text, "malformed.json:2:18: ");
}

#[test]
fn networkx_without_edges_is_an_error() {
    let text = r#"{"directed": true, "nodes": [{"id": 0}, {"id": 1}], "links": []}"#;
    assert_input_error(
        "nx_empty.json",
        text,
        "the graph has 1 followers but no edges",
    );
}

#[test]
fn missing_file_exits_2() {
    let out = elsync(&["gains", "--graph", "/nonexistent/graph.json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8(out.stderr)
        .unwrap()
        .starts_with("error: cannot read /nonexistent/graph.json"));
}

#[test]
fn bad_gains_and_usage_exit_2() {
    for (args, needle) in [
        (
            vec!["gains", "--kappa", "1"],
            "kappa must be finite and > 1",
        ),
        (vec!["gains", "--kc2", "-1"], "k_c2 must be positive"),
        (
            vec!["gains", "--kc2=-1.7e308"],
            "k_c2 must be positive and finite, got -1.7e308\n",
        ),
        (
            vec!["gains", "--zbar0", "-1"],
            "zbar0 must be finite and >= 0",
        ),
        (vec!["gains", "--p", "bogus"], "invalid value 'bogus'"),
    ] {
        let out = elsync(&args);
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
}

#[test]
fn example_files_give_the_built_in_result() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/");
    let builtin = elsync(&["gains", "--json", "--p", "lemma2"]);
    let strip = |o: Output| {
        let mut v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        v["graph"]["source"] = serde_json::Value::Null;
        v
    };
    let builtin = strip(builtin);
    for file in ["paper_graph.json", "paper_graph_networkx.json"] {
        let path = format!("{root}{file}");
        let out = elsync(&["gains", "--json", "--p", "lemma2", "--graph", &path]);
        assert_eq!(out.status.code(), Some(0), "{file}");
        assert_eq!(strip(out), builtin, "{file}");
    }
}

#[test]
fn paper_graph_table_shows_both_p_and_the_verdict() {
    let out = elsync(&["gains"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    for needle in [
        "H = (L+B)^-1 1 = (4.000000, 5.000000, 7.000000, 6.000000)",
        "== Lemma 2's P",
        "== optimal diagonal P",
        "k_c2 = 6 ≤ bound",
        // z̄0 of the paper's leader on the paper's robot (toolkit/tests/sim_leader.rs pins it).
        "k_c3 = 3 > z̄0 = 0.0908",
        "theorem satisfied",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
}

/// Keys listed as `required` in a schema object.
fn required(schema: &serde_json::Value) -> Vec<String> {
    schema["required"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| k.as_str().unwrap().to_string())
        .collect()
}

/// Every null in `v`, as a JSON pointer.
fn nulls(v: &serde_json::Value, at: String, out: &mut Vec<String>) {
    match v {
        serde_json::Value::Null => out.push(at),
        serde_json::Value::Array(items) => {
            for (i, x) in items.iter().enumerate() {
                nulls(x, format!("{at}/{i}"), out);
            }
        }
        serde_json::Value::Object(map) => {
            for (k, x) in map {
                nulls(x, format!("{at}/{k}"), out);
            }
        }
        _ => {}
    }
}

#[test]
fn json_has_the_schema_keys_and_only_finite_numbers() {
    let schema: serde_json::Value =
        serde_json::from_str(include_str!("../../schemas/gains.schema.json")).unwrap();
    // With k_c2 above both bounds and z̄0 given, every quantity is defined.
    let out = elsync(&["gains", "--json", "--kc2", "40", "--zbar0", "2"]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in required(&schema) {
        assert!(v.get(&key).is_some(), "missing top-level {key}");
    }
    let pblock = &schema["$defs"]["pblock"];
    let blocks = v["p"].as_array().unwrap();
    assert_eq!(blocks.len(), 2);
    for block in blocks {
        for key in required(pblock) {
            assert!(block.get(&key).is_some(), "missing p[].{key}");
        }
    }
    // serde_json writes NaN and ±∞ as null, so a null anywhere else would be a non-finite
    // number; the only null allowed here is Lemma 2's absent SDP report.
    let mut found = Vec::new();
    nulls(&v, String::new(), &mut found);
    assert_eq!(found, vec!["/p/0/sdp".to_string()]);
    assert_eq!(v["p"][0]["theorem_satisfied"], true);
    assert_eq!(v["schema"], schema["properties"]["schema"]["const"]);
}

#[test]
fn p_all_reports_three_choices_and_the_corrected_p_gives_a_bound() {
    let out = elsync(&["gains", "--json", "--p", "all"]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let choices: Vec<&str> = v["p"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["choice"].as_str().unwrap())
        .collect();
    assert_eq!(choices, ["lemma2", "corrected", "optimal"]);
    assert_eq!(v["p"][1]["q_positive_definite"], true);
    assert!(v["p"][1]["kc2_bound"].as_f64().unwrap() > 0.0);
}

/// The repaired design's γ (rp-09) for the paper's graph: min Re λ(L+B) is the smallest real
/// root of (2 − λ)(1 − λ)³ − 1 (design doc §3), found here by bisection on [0, 0.5]
/// independently of the eigen-solver; γ = 0.8 κ / min Re λ (the first term binds: 12κ/max|λ|
/// is 6.49). Tolerance 1e-9 relative: bisection to 1e-15 against a dense eigen-solver.
#[test]
fn json_proposes_the_repairs_gamma() {
    let out = elsync(&["gains", "--json"]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let r = &v["repair"];
    let p = |l: f64| (2.0 - l) * (1.0 - l).powi(3) - 1.0;
    let (mut lo, mut hi) = (0.0, 0.5);
    while hi - lo > 1e-15 {
        let mid = 0.5 * (lo + hi);
        if p(lo) * p(mid) <= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let min_re = 0.5 * (lo + hi);
    let kappa = v["kappa"]["value"].as_f64().unwrap();
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(
        rel(r["min_re_lambda"].as_f64().unwrap(), min_re) < 1e-9,
        "{r}"
    );
    assert!(
        rel(r["gamma"].as_f64().unwrap(), 0.8 * kappa / min_re) < 1e-9,
        "{r}"
    );
    assert_eq!(r["exact"], serde_json::Value::Bool(true));
}

#[test]
fn extreme_weights_on_the_papers_graph_give_the_verdicts_of_weight_one() {
    // Scaling every weight by w cannot change whether Q ≻ 0 for a P: Lemma 2's Q
    // scales by w², 1e-400 or 1e600 here, so its numbers are reported for p_scale·P.
    let verdicts = |w: f64| {
        let graph: serde_json::Value =
            serde_json::from_str(include_str!("../../examples/paper_graph.json")).unwrap();
        let mut graph = graph;
        for edge in graph["edges"].as_array_mut().unwrap() {
            edge["weight"] = serde_json::json!(w);
        }
        let path = graph_file(&format!("weights-{w:e}.json"), &graph.to_string());
        let out = elsync(&[
            "gains",
            "--graph",
            path.to_str().unwrap(),
            "--p",
            "all",
            "--json",
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "w = {w:e}: {stderr}");
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let blocks = v["p"].as_array().unwrap().clone();
        let found: Vec<(String, bool)> = blocks
            .iter()
            .map(|b| {
                let scale = b["p_scale"].as_f64().unwrap();
                assert!(scale > 0.0 && scale.is_finite(), "w = {w:e}: {scale}");
                (
                    b["choice"].as_str().unwrap().to_string(),
                    b["q_positive_definite"].as_bool().unwrap(),
                )
            })
            .collect();
        found
    };
    let unit = verdicts(1.0);
    assert_eq!(unit.len(), 3);
    for w in [1e-200, 3e-200, 1e-300, 1e300] {
        assert_eq!(verdicts(w), unit, "w = {w:e}");
    }
}
