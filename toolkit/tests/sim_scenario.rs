//! Scenario validation: every invalid field is named.

use elsync::sim::scenario::{AgentInitial, Initial, Scenario, ScenarioError, ScenarioGraph};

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
        graph: ScenarioGraph::from_value(
            &serde_json::json!({"leader": 0, "followers": [1, 2], "edges": [{"from": 0, "to": 1}]}),
        )
        .unwrap(),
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

/// The `max_steps` that `prepare` keeps for an adaptive integrator on `followers`
/// followers (a star from the leader), given `max_steps` in the file.
fn kept_max_steps(followers: usize, max_steps: usize) -> usize {
    use elsync::sim::scenario::{Integrator, Mode};
    let edges: Vec<String> = (1..=followers)
        .map(|k| format!(r#"{{"from": 0, "to": {k}}}"#))
        .collect();
    let ids: Vec<String> = (1..=followers).map(|k| k.to_string()).collect();
    let text = format!(
        r#"{{"graph": {{"leader": 0, "followers": [{}], "edges": [{}]}},
            "horizon": 1, "output": {{"csv_interval": 0.5}},
            "mode": {{"kind": "continuous", "integrator":
                {{"kind": "dopri5", "rtol": 1e-6, "atol": 1e-8, "max_steps": {max_steps}}}}}}}"#,
        ids.join(", "),
        edges.join(", ")
    );
    let s = Scenario::parse(&text, std::path::Path::new("s.json")).unwrap();
    match s.prepare().unwrap().scenario().mode {
        Mode::Continuous {
            integrator: Integrator::Dopri5(tol),
        } => tol.max_steps,
        other => panic!("{other:?}"),
    }
}

#[test]
fn an_adaptive_integrators_steps_are_bounded_by_the_work_limit() {
    // 1e10 state updates over followers × 9 state entries (toolkit/src/sim/limits.rs).
    assert_eq!(kept_max_steps(4, 10_000_000), 10_000_000);
    assert_eq!(kept_max_steps(4, 123), 123);
    assert_eq!(kept_max_steps(2_000, 10_000_000), 555_555);
}

#[test]
fn a_key_the_papers_design_lacks_is_named_by_its_path() {
    let text = r#"{"design": {"kind": "paper", "gamma": 1}}"#;
    match Scenario::parse(text, std::path::Path::new("s.json")) {
        Err(ScenarioError::Invalid { field, .. }) => assert_eq!(field, "design.gamma"),
        other => panic!("expected an invalid field, got {other:?}"),
    }
}

/// A dense implicit method on more than 50 followers (450 states, `MAX_DENSE_STATES`: its
/// dense Jacobian and LU per step made a stiff run of a few hundred followers take hours) is
/// refused before the run with the numbers, at 51 followers as at 1,300 (11,700² entries,
/// 1.1 GB), and the sparse BDF takes the same networks; 50 followers are taken.
#[test]
fn a_dense_method_over_its_state_limit_is_refused_up_front() {
    for n in [50, 51, 1300] {
        let followers: Vec<usize> = (1..=n).collect();
        let edges: Vec<serde_json::Value> = followers
            .iter()
            .map(|&i| serde_json::json!({"from": i - 1, "to": i}))
            .collect();
        let scenario = |kind: &str| {
            let text = serde_json::json!({
            "graph": {"leader": 0, "followers": followers, "edges": edges},
            "mode": {"kind": "continuous",
                     "integrator": {"kind": kind, "rtol": 1e-6, "atol": 1e-8}}})
            .to_string();
            Scenario::parse(&text, std::path::Path::new("s.json"))
                .unwrap()
                .prepare()
        };
        for kind in ["bdf", "esdirk34"] {
            if n == 50 {
                assert!(scenario(kind).is_ok(), "{kind} at {n} followers");
                continue;
            }
            let err = scenario(kind).unwrap_err().to_string();
            let states = 9 * n;
            assert!(
                err.contains("`mode.integrator.kind`")
                    && err.contains(&format!(
                        "a dense implicit method on {states} states ({n} followers)"
                    ))
                    && err.contains("more than the limit of 450 states")
                    && err.contains("\"bdf_sparse\""),
                "{kind}: {err}"
            );
        }
        assert!(scenario("bdf_sparse").is_ok());
    }
}

/// An integrator object without `kind` is `auto` at its tolerances (the adaptive run of a
/// user who names no method), a named kind stays that kind, and an error inside a kindless
/// object is positioned as inside any other kind's.
#[test]
fn an_integrator_without_kind_is_auto() {
    use elsync::integrate::Tolerances;
    use elsync::sim::scenario::{Integrator, Mode};
    let parse = |integrator: &str| {
        let text = format!(
            r#"{{"mode": {{"kind": "continuous",
            "integrator": {integrator}}}}}"#
        );
        Scenario::parse(&text, std::path::Path::new("s.json")).map(|s| s.mode)
    };
    let tol = Tolerances {
        rtol: 1e-7,
        atol: 1e-9,
        max_steps: 500,
    };
    assert_eq!(
        parse(r#"{"rtol": 1e-7, "atol": 1e-9, "max_steps": 500}"#).unwrap(),
        Mode::Continuous {
            integrator: Integrator::Auto(tol)
        }
    );
    assert_eq!(
        parse(r#"{"kind": "dopri5", "rtol": 1e-7, "atol": 1e-9, "max_steps": 500}"#).unwrap(),
        Mode::Continuous {
            integrator: Integrator::Dopri5(tol)
        }
    );
    // serde positions an error inside the internally tagged `mode` object at that object's
    // end: column 12 + `"integrator": ` (14) + the integrator + `}` + 1.
    for (integrator, message) in [
        (r#"{"rtol": 1e-7}"#, "missing field `atol`"),
        (
            r#"{"rtol": 1e-7, "atol": 1e-9, "h": 0.1}"#,
            "unknown field `h`",
        ),
        (r#"{"rtol": "tight", "atol": 1e-9}"#, "invalid type: string"),
        // a key of another kind: no default, the missing kind is named
        (r#"{"dt": 1e-4}"#, "missing field `kind`"),
        (
            r#"{"rtol": 1e-7, "atol": 1e-9, "switch_at": 1}"#,
            "missing field `kind`",
        ),
    ] {
        let err = parse(integrator).unwrap_err().to_string();
        let message = format!("s.json:2:{}: {message}", integrator.len() + 28);
        assert!(err.contains(&message), "{integrator}: {err}");
    }
}

/// `random_x` initial states are keyed by follower id: listing the paper's followers in another
/// order (and with a follower id "10" that sorts after "9" by value, not before "2" as text)
/// gives every follower the same q(0), and the paper's own listing (ids in order) keeps the
/// draws it always had.
#[test]
fn random_initial_states_do_not_depend_on_the_listing_order() {
    let initial_q = |followers: &[&str], rename: Option<(&str, &str)>| {
        let mut s = elsync::sim::scenario::Scenario {
            horizon: 0.01,
            ..Default::default()
        };
        let mut graph = serde_json::to_value(&s.graph).unwrap();
        let text = |v: &serde_json::Value| v.as_str().unwrap().to_string();
        let map = |id: String| match rename {
            Some((from, to)) if id == from => to.to_string(),
            _ => id,
        };
        graph["followers"] = followers.iter().map(|f| map(f.to_string())).collect();
        for e in graph["edges"].as_array_mut().unwrap() {
            let (from, to) = (map(text(&e["from"])), map(text(&e["to"])));
            (e["from"], e["to"]) = (from.into(), to.into());
        }
        s.graph = elsync::sim::scenario::ScenarioGraph::from_value(&graph).unwrap();
        let r = elsync::sim::run::run_scenario(&s).unwrap();
        let mut q: Vec<(String, [f64; 2])> = r
            .series
            .followers
            .iter()
            .map(|f| (f.id.clone(), f.q.values[0]))
            .collect();
        q.sort_by(|a, b| a.0.cmp(&b.0));
        q
    };
    let listed = initial_q(&["1", "2", "3", "4"], None);
    assert_eq!(listed, initial_q(&["4", "2", "1", "3"], None));
    let renamed = initial_q(&["1", "2", "3", "4"], Some(("4", "10")));
    assert_eq!(
        renamed,
        initial_q(&["10", "3", "2", "1"], Some(("4", "10")))
    );
    // "10" takes the draws of the follower with the largest id, as "4" did.
    let by_id = |q: &[(String, [f64; 2])], id: &str| q.iter().find(|(i, _)| i == id).unwrap().1;
    assert_eq!(by_id(&listed, "4"), by_id(&renamed, "10"));
}
