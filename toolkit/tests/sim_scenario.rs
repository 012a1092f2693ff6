//! Scenario validation: every invalid field is named.

use elsync::sim::scenario::{AgentInitial, Initial, Scenario, ScenarioError};

fn field_of(s: &Scenario) -> String {
    match s.prepare() {
        Err(ScenarioError::Invalid { field, .. }) => field,
        other => panic!("expected an invalid field, got {other:?}"),
    }
}

#[test]
fn the_default_is_valid_and_is_the_paper() {
    let c = Scenario::default().prepare().unwrap();
    assert_eq!(c.checked().ids, ["1", "2", "3", "4"]);
    let parsed: Scenario = serde_json::from_str("{}").unwrap();
    assert_eq!(parsed, Scenario::default());
}

#[test]
fn kappa_not_above_one_is_named() {
    let mut s = Scenario::default();
    s.gains.kappa = 1.0;
    assert_eq!(field_of(&s), "gains.kappa");
}

#[test]
fn negative_gain_is_named() {
    let mut s = Scenario::default();
    s.gains.kc2 = -6.0;
    assert_eq!(field_of(&s), "gains.kc2");
}

#[test]
fn nan_initial_state_is_named() {
    let mut s = Scenario::default();
    let mut agents: std::collections::BTreeMap<_, _> = ["1", "2", "3", "4"]
        .iter()
        .map(|id| {
            (
                id.to_string(),
                AgentInitial {
                    q: [0.0; 2],
                    qd: [0.0; 2],
                    xhat: None,
                    zhat: [0.0; 2],
                },
            )
        })
        .collect();
    agents.get_mut("3").unwrap().qd[1] = f64::NAN;
    s.initial = Initial::Explicit { agents };
    assert_eq!(field_of(&s), "initial.agents.3.qd");
}

#[test]
fn graph_errors_come_from_the_gains_crate() {
    let s = Scenario {
        graph: serde_json::json!({"leader": 0, "followers": [1, 2], "edges": [{"from": 0, "to": 1}]}),
        ..Default::default()
    };
    let err = s.prepare().unwrap_err().to_string();
    assert!(err.contains("graph") && err.contains('2'), "{err}");
}

#[test]
fn unknown_robot_id_is_named() {
    let mut s = Scenario::default();
    s.robots.insert("9".into(), s.robot);
    assert_eq!(field_of(&s), "robots.9");
}

#[test]
fn sampled_step_must_divide_the_period() {
    let s = Scenario {
        mode: elsync::sim::scenario::Mode::Sampled {
            h: 1e-3,
            dt: 3e-4,
            noise_std: 0.0,
            quantum: 0.0,
            seed: 0,
        },
        ..Default::default()
    };
    assert_eq!(field_of(&s), "mode.dt");
}

#[test]
fn unknown_json_field_is_a_parse_error_with_position() {
    let err = elsync::input::parse_json::<Scenario>(
        "{\n  \"gainz\": {}\n}",
        std::path::Path::new("s.json"),
    )
    .unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.starts_with("s.json:2:") && msg.contains("gainz"),
        "{msg}"
    );
}

/// The shipped example is exactly the built-in default (so the file documents the default).
#[test]
fn example_file_is_the_built_in_default() {
    let file =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/paper_scenario.json");
    assert_eq!(Scenario::read(&file).unwrap(), Scenario::default());
}
