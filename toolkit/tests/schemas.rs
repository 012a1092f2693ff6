//! The JSON schemas in schemas/ against the serde types: every example input, the built-in
//! default scenario, one scenario of every enum variant (each serialised from the Rust
//! types) and the gain report validate against their schema, so a field added to a type but
//! not to its schema (every object of the schemas has `additionalProperties: false` where
//! the type has `deny_unknown_fields`) fails here.
//!
//! The checker implements the subset of JSON Schema 2020-12 that schemas/ uses (`type`,
//! `properties`, `required`, `additionalProperties`, `items`, `minItems`, `maxItems`,
//! `enum`, `const`, `oneOf`, `$ref` into `$defs`, `minimum`, `maximum`, `exclusiveMinimum`), and
//! refuses any other keyword, so a schema that starts using one cannot pass unchecked.

use std::path::{Path, PathBuf};

use elsync::gains_report::{report, GainsRequest, GraphInput, PSelection};
use elsync::integrate::switched::Switched;
use elsync::integrate::Tolerances;
use elsync::sim::controller::Switching;
use elsync::sim::correction::{Auto, Design, GammaSpec};
use elsync::sim::scenario::{AgentInitial, Initial, Integrator, Mode, Scenario};
use serde_json::Value;

const KNOWN: [&str; 20] = [
    "$schema",
    "default",
    "$id",
    "$defs",
    "title",
    "description",
    "type",
    "properties",
    "required",
    "additionalProperties",
    "items",
    "minItems",
    "maxItems",
    "enum",
    "const",
    "oneOf",
    "$ref",
    "minimum",
    "maximum",
    "exclusiveMinimum",
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn read(path: &str) -> Value {
    let text = std::fs::read_to_string(root().join(path)).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// The problems of `v` against `schema` (empty if it validates), each with its JSON path.
fn check(root: &Value, schema: &Value, v: &Value, path: &str) -> Vec<String> {
    let s = schema.as_object().expect("a schema is an object");
    if let Some(k) = s.keys().find(|k| !KNOWN.contains(&k.as_str())) {
        return vec![format!(
            "{path}: schema keyword `{k}` is not checked by this test"
        )];
    }
    if let Some(r) = s.get("$ref") {
        let name = r
            .as_str()
            .unwrap()
            .strip_prefix("#/$defs/")
            .expect("a $defs ref");
        return check(root, &root["$defs"][name], v, path);
    }
    let mut problems = Vec::new();
    if let Some(t) = s.get("type") {
        let types: Vec<&str> = match t {
            Value::Array(a) => a.iter().map(|x| x.as_str().unwrap()).collect(),
            t => vec![t.as_str().unwrap()],
        };
        let ok = types.iter().any(|t| match *t {
            "object" => v.is_object(),
            "array" => v.is_array(),
            "string" => v.is_string(),
            "number" => v.is_number(),
            "integer" => v.is_u64() || v.is_i64(),
            "boolean" => v.is_boolean(),
            "null" => v.is_null(),
            other => panic!("unknown type {other}"),
        });
        if !ok {
            return vec![format!("{path}: expected {t}, got {v}")];
        }
    }
    if let Some(c) = s.get("const") {
        if c != v {
            problems.push(format!("{path}: expected {c}, got {v}"));
        }
    }
    if let Some(Value::Array(e)) = s.get("enum") {
        if !e.contains(v) {
            problems.push(format!("{path}: {v} not in {e:?}"));
        }
    }
    if let (Some(x), Some(min)) = (v.as_f64(), s.get("minimum").and_then(Value::as_f64)) {
        if x < min {
            problems.push(format!("{path}: {x} < {min}"));
        }
    }
    if let (Some(x), Some(max)) = (v.as_f64(), s.get("maximum").and_then(Value::as_f64)) {
        if x > max {
            problems.push(format!("{path}: {x} > {max}"));
        }
    }
    if let (Some(x), Some(min)) = (
        v.as_f64(),
        s.get("exclusiveMinimum").and_then(Value::as_f64),
    ) {
        if x <= min {
            problems.push(format!("{path}: {x} <= {min}"));
        }
    }
    if let Some(Value::Array(options)) = s.get("oneOf") {
        let matching = options
            .iter()
            .filter(|o| check(root, o, v, path).is_empty())
            .count();
        if matching != 1 {
            problems.push(format!("{path}: {matching} of oneOf's options match {v}"));
        }
    }
    if let Value::Object(obj) = v {
        let props = s.get("properties").and_then(Value::as_object);
        for r in s
            .get("required")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            if !obj.contains_key(r.as_str().unwrap()) {
                problems.push(format!("{path}: missing required `{r}`"));
            }
        }
        for (k, x) in obj {
            let sub = format!("{path}/{k}");
            match (props.and_then(|p| p.get(k)), s.get("additionalProperties")) {
                (Some(p), _) => problems.extend(check(root, p, x, &sub)),
                (None, Some(Value::Bool(false))) => {
                    problems.push(format!("{sub}: not in the schema"));
                }
                (None, Some(extra @ Value::Object(_))) => {
                    problems.extend(check(root, extra, x, &sub));
                }
                (None, _) => {}
            }
        }
    }
    if let Value::Array(items) = v {
        let len = items.len() as u64;
        if s.get("minItems")
            .and_then(Value::as_u64)
            .is_some_and(|m| len < m)
        {
            problems.push(format!("{path}: fewer than minItems"));
        }
        if s.get("maxItems")
            .and_then(Value::as_u64)
            .is_some_and(|m| len > m)
        {
            problems.push(format!("{path}: more than maxItems"));
        }
        if let Some(item) = s.get("items") {
            for (k, x) in items.iter().enumerate() {
                problems.extend(check(root, item, x, &format!("{path}/{k}")));
            }
        }
    }
    problems
}

fn assert_valid(schema_file: &str, v: &Value, what: &str) {
    let schema = read(schema_file);
    let problems = check(&schema, &schema, v, "");
    assert!(
        problems.is_empty(),
        "{what} against {schema_file}: {problems:#?}"
    );
}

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
