//! The JSON schemas in schemas/ against the serde types: every example input, the built-in
//! default scenario, one scenario of every enum variant (each serialised from the Rust
//! types) and the gain report validate against their schema, so a field added to a type but
//! not to its schema (every object of the schemas has `additionalProperties: false` where
//! the type has `deny_unknown_fields`) fails here.
//!
//! Sweep specs: every example spec validates and expands, and the specs the CLI refuses for
//! their shape fail the schema too (the specs of the sweep tests are validated where they
//! are used, `sweep_expand.rs` and `sweep_cli.rs`).
//!
//! The checker (`common/json_schema.rs`) implements the subset of JSON Schema 2020-12 that
//! schemas/ uses and refuses any other keyword.

use elsync::gains_report::{report, GainsRequest, GraphInput, PSelection};
use elsync::integrate::switched::Switched;
use elsync::integrate::Tolerances;
use elsync::sim::controller::Switching;
use elsync::sim::correction::{Auto, Design, GammaSpec};
use elsync::sim::scenario::{AgentInitial, Initial, Integrator, Mode, Scenario};
use serde_json::Value;

mod common;

use common::json_schema::{assert_valid, check, read};

/// A scenario serialised from the Rust types.
fn json(s: &Scenario) -> Value {
    serde_json::to_value(s).unwrap()
}

#[test]
fn the_example_scenario_and_the_default_validate() {
    assert_valid(
        "schemas/scenario.schema.json",
        &read("examples/paper_scenario.json"),
        "example",
    );
    assert_valid(
        "schemas/scenario.schema.json",
        &json(&Scenario::default()),
        "default",
    );
    assert_valid(
        "schemas/scenario.schema.json",
        &read("examples/urdf_scenario.json"),
        "URDF robot",
    );
}

#[test]
fn a_urdf_robot_with_physical_keys_fails_the_schema() {
    let root = read("schemas/scenario.schema.json");
    let mixed = serde_json::json!({"robot": {"urdf": "arms/planar_2r.urdf", "m1": 1.0}});
    assert!(!check(&root, &root, &mixed, "").is_empty());
}

#[test]
fn every_variant_of_the_scenario_types_validates() {
    let tol = Tolerances {
        rtol: 1e-6,
        atol: 1e-8,
        max_steps: 1000,
    };
    let mut variants = Vec::new();
    for integrator in [
        Integrator::Rk4 { dt: 1e-3 },
        Integrator::Dopri5(tol),
        Integrator::Bdf(tol),
        Integrator::Esdirk34(tol),
        Integrator::Dop853Bdf(Switched {
            rtol: 1e-6,
            atol: 1e-8,
            max_steps: 1000,
            switch_at: 1.0,
        }),
    ] {
        variants.push(Scenario {
            mode: Mode::Continuous { integrator },
            ..Scenario::default()
        });
    }
    variants.push(Scenario {
        mode: Mode::Sampled {
            h: 1e-3,
            dt: 1e-4,
            noise_std: 1e-4,
            quantum: 1e-5,
            seed: 3,
        },
        ..Scenario::default()
    });
    for design in [
        Design::Repaired {
            gamma: GammaSpec::Auto(Auto::Auto),
            saturation: Some(0.5),
        },
        Design::Repaired {
            gamma: GammaSpec::Value(2.0),
            saturation: None,
        },
    ] {
        variants.push(Scenario {
            design,
            ..Scenario::default()
        });
    }
    for switching in [Switching::Sign, Switching::Sat { epsilon: 0.1 }] {
        variants.push(Scenario {
            switching,
            ..Scenario::default()
        });
    }
    let agent = AgentInitial {
        q: [0.1, 0.2],
        qd: [0.0, 0.1],
        xhat: Some([0.3, 0.4]),
        zhat: [0.0, 0.0],
    };
    let mut with_robots = Scenario {
        initial: Initial::Explicit {
            agents: ["1", "2", "3", "4"]
                .map(|id| (id.to_string(), agent))
                .into(),
        },
        ..Scenario::default()
    };
    with_robots.robots.insert("2".into(), with_robots.robot);
    with_robots.leader.robot = Some(with_robots.robot);
    variants.push(with_robots);
    for (k, s) in variants.iter().enumerate() {
        assert!(s.prepare().is_ok(), "variant {k} is a valid scenario");
        assert_valid(
            "schemas/scenario.schema.json",
            &json(s),
            &format!("variant {k}"),
        );
    }
}

/// The schema takes an integrator without `kind` (the parser reads it as `auto`) and still
/// refuses a fixed-step one without its `kind`.
#[test]
fn an_integrator_without_kind_validates_only_with_tolerances() {
    let schema = read("schemas/scenario.schema.json");
    let with = |integrator: Value| serde_json::json!({"mode": {"kind": "continuous", "integrator": integrator}});
    let kindless = with(serde_json::json!({"rtol": 1e-6, "atol": 1e-8}));
    assert_valid("schemas/scenario.schema.json", &kindless, "kindless");
    let parsed: Scenario = serde_json::from_value(kindless).unwrap();
    assert!(matches!(
        parsed.mode,
        Mode::Continuous {
            integrator: Integrator::Auto(_)
        }
    ));
    let fixed = with(serde_json::json!({"dt": 1e-3}));
    assert!(!check(&schema, &schema, &fixed, "").is_empty());
    assert!(serde_json::from_value::<Scenario>(fixed).is_err());
}

/// The schema and the scenario's check agree on rtol's upper bound: below 1.
#[test]
fn schema_and_validation_agree_on_rtol_below_one() {
    let schema = read("schemas/scenario.schema.json");
    for (rtol, ok) in [(0.5, true), (1.0, false), (1e3, false)] {
        let v = serde_json::json!({"mode": {"kind": "continuous",
            "integrator": {"kind": "dopri5", "rtol": rtol, "atol": 1e-8}}});
        let schema_ok = check(&schema, &schema, &v, "").is_empty();
        let parsed: Scenario = serde_json::from_value(v).unwrap();
        assert_eq!(
            (schema_ok, parsed.prepare().is_ok()),
            (ok, ok),
            "rtol {rtol}"
        );
    }
}

#[test]
fn a_field_missing_from_the_schema_fails() {
    // The check itself: a key the types do not have must be refused.
    let mut v = json(&Scenario::default());
    v["gains"]["k_extra"] = Value::from(1.0);
    let schema = read("schemas/scenario.schema.json");
    assert!(!check(&schema, &schema, &v, "").is_empty());
}

#[test]
fn the_gain_report_validates_for_every_p_selection() {
    for (name, p) in PSelection::NAMES {
        let request = GainsRequest {
            p,
            ..GainsRequest::paper(GraphInput::Paper)
        };
        let v = serde_json::to_value(report(&request).unwrap()).unwrap();
        assert_valid("schemas/gains.schema.json", &v, name);
    }
}

#[test]
fn schema_and_validation_agree_on_the_initial_state_limit() {
    let schema = read("schemas/scenario.schema.json");
    for (scale, ok) in [(1e6, true), (1.5e6, false)] {
        let s = Scenario {
            initial: Initial::RandomX { scale, seed: 1 },
            ..Scenario::default()
        };
        let schema_ok = check(&schema, &schema, &json(&s), "").is_empty();
        let code_ok = s.prepare().is_ok();
        assert_eq!((schema_ok, code_ok), (ok, ok), "scale {scale}");
    }
    let mut agents = std::collections::BTreeMap::new();
    for id in ["1", "2", "3", "4"] {
        let q = if id == "3" { [2e6, 0.0] } else { [0.0, 0.0] };
        let a = AgentInitial {
            q,
            qd: [0.0; 2],
            xhat: Some([0.0; 2]),
            zhat: [0.0; 2],
        };
        agents.insert(id.to_string(), a);
    }
    let s = Scenario {
        initial: Initial::Explicit { agents },
        ..Scenario::default()
    };
    assert!(!check(&schema, &schema, &json(&s), "").is_empty());
    assert!(s.prepare().is_err());
}

#[test]
fn every_example_sweep_spec_validates_and_expands() {
    let dir = common::json_schema::root().join("examples");
    let mut found = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if !(name.starts_with("sweep") && name.ends_with(".json")) {
            continue;
        }
        found += 1;
        assert_valid(
            "schemas/sweep.schema.json",
            &read(&format!("examples/{name}")),
            &name,
        );
        elsync::sweep::expand::Expansion::read(&path).unwrap();
    }
    assert!(found >= 1, "no examples/sweep*.json");
}

/// Specs refused for their shape (not for a value only the code can judge, such as a log
/// range through 0 or two axes on one field): the schema refuses them as well.
#[test]
fn specs_refused_for_their_shape_fail_the_schema() {
    let axis = serde_json::json!({"path": "gains.kc2", "values": [1]});
    for spec in [
        serde_json::json!([]),
        serde_json::json!({}),
        serde_json::json!({"axes": []}),
        serde_json::json!({"axes": [axis], "sed": 1}),
        serde_json::json!({"axes": [{"path": "gains.kc2"}]}),
        serde_json::json!({"axes": [{"path": "gains.kc2", "values": [1], "range": {"low": 0, "high": 1}}]}),
        serde_json::json!({"axes": [{"path": "gains.kc2", "values": []}]}),
        serde_json::json!({"axes": [{"path": "gains.kc2", "range": {"low": 0, "high": 1, "count": 0}}]}),
        serde_json::json!({"axes": [axis], "sampling": {"kind": "grid", "cells": 3}}),
        serde_json::json!({"axes": [axis], "sampling": {"kind": "list", "cells": 3}}),
        serde_json::json!({"axes": [axis], "sampling": {"kind": "random"}}),
        serde_json::json!({"axes": [axis], "sampling": {"kind": "random", "cells": 0}}),
        serde_json::json!({"axes": [axis], "budget": {"steps": 0}}),
        serde_json::json!({"axes": [axis], "budget": {"seconds": 0}}),
        serde_json::json!({"axes": [axis], "budget": {"minutes": 1}}),
        serde_json::json!({"axes": [{"path": "graph", "family": {"kind": "drop_two_edges"}}]}),
        serde_json::json!({"axes": [{"path": "graph", "family": {"of": {}}}]}),
    ] {
        let schema = read("schemas/sweep.schema.json");
        assert!(
            !check(&schema, &schema, &spec, "").is_empty(),
            "the schema takes {spec}"
        );
        let refused = elsync::sweep::expand::Expansion::parse(
            &spec.to_string(),
            std::path::Path::new("spec.json"),
        );
        assert!(refused.is_err(), "the CLI takes {spec}");
    }
}
