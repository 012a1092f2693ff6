//! The controllers' relative model error (`model_error`): the same run as the controller
//! models written out by hand in `controller_robots`; a follower's error replaces the
//! default's; the plant keeps its arm; bad errors are refused naming the field; a sweep
//! varies it (and the network's fields) like any other field.

mod common;

use common::refusal::refused;
use elsync::model::RobotParams;
use elsync::sim::model_error::ModelError;
use elsync::sim::run;
use elsync::sim::scenario::{Mode, Scenario};
use serde_json::json;

fn sampled_paper() -> Scenario {
    Scenario {
        horizon: 1.0,
        mode: Mode::Sampled {
            h: 1e-3,
            dt: 1e-4,
            noise_std: 0.0,
            quantum: 0.0,
            seed: 0,
        },
        ..Default::default()
    }
}

fn errors(v: serde_json::Value) -> ModelError {
    serde_json::from_value(v).unwrap()
}

/// m1 +5 % and J2 −10 % for every controller, follower 3's m1 +20 % instead: bit for bit the
/// run whose `controller_robots` hold those arms, and not the run without a model error; the
/// plants keep the true arm (the prepared true models are unchanged).
#[test]
fn a_relative_error_is_the_scaled_arm_in_controller_robots() {
    let base = sampled_paper();
    let with_error = Scenario {
        model_error: errors(json!({"default": {"m1": 0.05, "j2": -0.1},
                                   "followers": {"3": {"m1": 0.2}}})),
        ..base.clone()
    };
    let arm = |m1: f64| RobotParams::paper().scaled(&[m1, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.9]);
    let mut by_hand = base.clone();
    for id in ["1", "2", "4"] {
        by_hand.controller_robots.insert(id.into(), arm(1.05));
    }
    by_hand.controller_robots.insert("3".into(), arm(1.2));
    common::json_schema::assert_valid(
        "schemas/scenario.schema.json",
        &serde_json::to_value(&with_error).unwrap(),
        "model_error",
    );
    let prepared = with_error.prepare().unwrap();
    assert_eq!(
        prepared.checked().models,
        base.prepare().unwrap().checked().models
    );
    assert_ne!(
        prepared.checked().models,
        prepared.checked().controller_models
    );
    let a = run::run(&prepared).unwrap();
    let b = run::run_scenario(&by_hand).unwrap();
    let plain = run::run_scenario(&base).unwrap();
    assert_eq!(a.final_state, b.final_state);
    assert_ne!(a.final_state, plain.final_state);
}

/// The error applies on top of `controller_robots`.
#[test]
fn an_error_scales_the_controller_robot_when_given() {
    let mut base = sampled_paper();
    let other = RobotParams::paper().scaled(&[1.1; 8]);
    base.controller_robots.insert("2".into(), other);
    let s = Scenario {
        model_error: errors(json!({"followers": {"2": {"l1": 0.1}}})),
        ..base.clone()
    };
    let mut by_hand = base;
    by_hand.controller_robots.insert(
        "2".into(),
        other.scaled(&[1.0, 1.0, 1.1, 1.0, 1.0, 1.0, 1.0, 1.0]),
    );
    let models = |s: &Scenario| s.prepare().unwrap().checked().controller_models.clone();
    assert_eq!(models(&s), models(&by_hand));
}

#[test]
fn bad_model_errors_are_refused_naming_the_field() {
    let with = |v| Scenario {
        model_error: errors(v),
        ..sampled_paper()
    };
    let (field, problem) = refused(&with(json!({"default": {"m2": -1.0}})));
    assert_eq!(field, "model_error.default.m2");
    assert!(problem.contains("> -1"), "{problem}");
    let (field, _) = refused(&with(json!({"followers": {"9": {"m2": 0.1}}})));
    assert_eq!(field, "model_error.followers.9");
    let (field, _) = refused(&with(json!({"followers": {"2": {"lc2": 1e300}}})));
    assert!(field.starts_with("model_error"), "{field}");
}

/// A 2 × 2 grid over the loss probability and the controllers' m1 error runs through
/// `elsync sweep`: every cell ok, and the four tail errors differ (each axis moves the run).
#[test]
fn a_sweep_varies_network_and_model_error_fields() {
    let spec = json!({
        "base": {"horizon": 0.5, "output": {"csv_interval": 0.01},
                 "mode": {"kind": "sampled", "h": 0.001, "dt": 0.0005},
                 "network": {"default": {"drop": {"kind": "bernoulli", "p": 0.0}}}},
        "axes": [{"path": "/network/default/drop/p", "values": [0.0, 0.5]},
                 {"path": "model_error.default.m1", "values": [0.0, 0.2]}]
    });
    common::json_schema::assert_valid("schemas/sweep.schema.json", &spec, "spec");
    let dir = std::env::temp_dir().join(format!("elsync-model-error-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("spec.json");
    std::fs::write(&file, spec.to_string()).unwrap();
    let (code, out, err) = common::cli::elsync(&["sweep", file.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let mut lines = out.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (status, tail) = (col("status"), col("agents.1.errors.position.tail_max"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 4);
    let mut tails: Vec<&str> = rows.iter().map(|r| r[tail]).collect();
    assert!(rows.iter().all(|r| r[status] == "ok"), "{out}");
    tails.sort_unstable();
    tails.dedup();
    assert_eq!(tails.len(), 4, "{out}");
    std::fs::remove_dir_all(&dir).unwrap();
}
