//! `elsync simulate` through the binary: outputs, exit codes and messages.

mod common;

use common::cli::elsync;

/// Writes `text` to a fresh scenario file and runs `elsync simulate --scenario` on it.
fn simulate_text(name: &str, text: &str, extra: &[&str]) -> (i32, String, String) {
    let dir = std::env::temp_dir().join(format!("elsync-sim-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("scenario.json");
    std::fs::write(&file, text).unwrap();
    let mut args = vec!["simulate", "--scenario", file.to_str().unwrap()];
    args.extend_from_slice(extra);
    elsync(&args)
}

#[test]
fn default_run_prints_the_papers_summary() {
    let (code, out, err) = elsync(&["simulate"]);
    assert_eq!(code, 0, "{err}");
    for needle in [
        "follower 1",
        "follower 4",
        "position",
        "z_observer",
        "Theorem 1",
        "NOT satisfied",
    ] {
        assert!(out.contains(needle), "missing {needle:?} in\n{out}");
    }
}

#[test]
fn json_and_out_dir() {
    let dir = std::env::temp_dir().join(format!("elsync-sim-out-{}", std::process::id()));
    let (code, out, err) = simulate_text(
        "json",
        r#"{"horizon": 1.0}"#,
        &["--json", "--out", dir.to_str().unwrap()],
    );
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["agents"].as_array().unwrap().len(), 4);
    assert!(v["agents"][0]["errors"]["position"]["final_value"].is_f64());
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("t_s,leader_q1_rad,") && header.contains("4_tau2_N_m"));
    let columns = header.split(',').count();
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 101, "1 s at 0.01 s intervals, both ends");
    assert!(rows.iter().all(|r| r.split(',').count() == columns));
    assert!(!csv.to_lowercase().contains("nan") && !csv.contains("inf"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary, v);
}

fn assert_input_error(name: &str, text: &str, needles: &[&str]) {
    let (code, _, err) = simulate_text(name, text, &[]);
    assert_eq!(code, 2, "{name}: {err}");
    for n in needles {
        assert!(err.contains(n), "{name}: {n:?} not in {err:?}");
    }
}

#[test]
fn bad_field_is_exit_2_with_its_name() {
    assert_input_error(
        "unknown",
        "{\n  \"horizn\": 3\n}",
        &["scenario.json:2:", "horizn"],
    );
}

#[test]
fn kappa_not_above_one_is_exit_2() {
    assert_input_error(
        "kappa",
        r#"{"gains": {"ko1": 3, "ko2": 5, "kc1": 5, "kc2": 6, "kc3": 3, "kappa": 0.9}}"#,
        &["gains.kappa", "> 1"],
    );
}

#[test]
fn negative_gain_is_exit_2() {
    assert_input_error(
        "gain",
        r#"{"gains": {"ko1": 3, "ko2": 5, "kc1": 5, "kc2": 6, "kc3": -3}}"#,
        &["gains.kc3"],
    );
}

/// JSON has no NaN: a NaN initial state is rejected where it is written (file:line:column).
/// (A NaN that reaches the checks through the library API is named by field; see
/// `sim_scenario.rs`.)
#[test]
fn nan_initial_state_is_exit_2() {
    assert_input_error(
        "nan",
        "{\"initial\": {\"kind\": \"explicit\", \"agents\": {\n \"1\": {\"q\": [NaN, 0]}}}}",
        &["scenario.json:2:"],
    );
    assert_input_error(
        "missing",
        r#"{"initial": {"kind": "explicit", "agents": {"1": {"q": [0, 0]}}}}"#,
        &["initial.agents.2", "missing"],
    );
}

#[test]
fn bad_graph_is_exit_2() {
    assert_input_error(
        "graph",
        r#"{"graph": {"leader": 0, "followers": [1, 2], "edges": [{"from": 0, "to": 1}]}}"#,
        &["graph", "2"],
    );
}

#[test]
fn missing_file_is_exit_2() {
    let (code, _, err) = elsync(&["simulate", "--scenario", "/nonexistent/s.json"]);
    assert_eq!(code, 2);
    assert!(err.contains("/nonexistent/s.json"));
}

/// RK4 with dt = 0.01 and k_c2 = 10⁴ is far outside RK4's stability region (|h λ| ~ 100 > 2.8):
/// the run must stop with exit 1 naming the time and a follower, and print no summary.
#[test]
fn divergence_is_reported_with_time_and_follower() {
    let (code, out, err) = simulate_text(
        "diverge",
        r#"{"horizon": 5, "gains": {"ko1": 3, "ko2": 5, "kc1": 5, "kc2": 1e4, "kc3": 3},
            "mode": {"kind": "continuous", "integrator": {"kind": "rk4", "dt": 0.01}}}"#,
        &[],
    );
    assert_eq!(code, 1, "{out}{err}");
    assert!(
        err.contains("diverged at t = ") && err.contains("follower `"),
        "{err}"
    );
    assert!(out.is_empty());
}
