//! Fuzzing the scenario parser: `cargo test` runs 10⁴ cases per property, the
//! long pass is `scripts/fuzz` (`ELSYNC_FUZZ_CASES`, 10⁶). Inputs are the default scenario
//! with one value somewhere replaced (by a leaf, an array, an object of stray keys), and
//! random JSON shaped from the scenario's keys. Properties: parsing and preparing never
//! panic; every failure is a bad-input error; a scenario that prepares has only finite,
//! bounded numbers where the validation promises them.

use std::path::Path;

use elsync::sim::scenario::{Scenario, ScenarioError};
use elsync_test_support::fuzz_config;
use proptest::prelude::*;
use serde_json::{json, Map, Value};

/// Keys of the scenario, near-misses and strangers.
const KEYS: &[&str] = &[
    "robot",
    "robots",
    "graph",
    "leader",
    "gains",
    "switching",
    "initial",
    "horizon",
    "mode",
    "output",
    "kind",
    "epsilon",
    "scale",
    "seed",
    "agents",
    "q",
    "qd",
    "xhat",
    "zhat",
    "h",
    "dt",
    "integrator",
    "rtol",
    "atol",
    "max_steps",
    "csv_interval",
    "converged_threshold",
    "trajectory",
    "kappa",
    "kc1",
    "sign",
    "tanh",
    "sampled",
    "rk4",
    "dopri5",
    "1",
    "",
    "\u{1b}[31m",
    "horizn",
];

fn leaf() -> impl Strategy<Value = Value> {
    prop_oneof![
        (-3i64..6).prop_map(Value::from),
        any::<i64>().prop_map(Value::from),
        any::<u64>().prop_map(Value::from),
        prop::sample::select(vec![
            0.0, -1.0, 1e-12, 1e-200, 1e9, 1e300, 1e308, 0.5, 5e-324
        ])
        .prop_map(|x| json!(x)),
        any::<bool>().prop_map(Value::from),
        Just(Value::Null),
        prop::sample::select(KEYS.to_vec()).prop_map(Value::from),
        "[a-c0-3\u{0}-\u{1f}]{0,3}".prop_map(Value::from),
    ]
}

fn json_like() -> impl Strategy<Value = Value> {
    leaf().prop_recursive(4, 48, 5, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(Value::Array),
            prop::collection::vec((prop::sample::select(KEYS.to_vec()), inner), 0..5).prop_map(
                |kv| Value::Object(kv.into_iter().map(|(k, v)| (k.to_string(), v)).collect())
            ),
        ]
    })
}

/// Every path (object keys and array indices) of `v`, as pointers.
fn pointers(v: &Value, at: String, out: &mut Vec<String>) {
    match v {
        Value::Object(m) => m.iter().for_each(|(k, x)| {
            out.push(format!("{at}/{k}"));
            pointers(x, format!("{at}/{k}"), out);
        }),
        Value::Array(a) => a.iter().enumerate().for_each(|(i, x)| {
            out.push(format!("{at}/{i}"));
            pointers(x, format!("{at}/{i}"), out);
        }),
        _ => {}
    }
}

fn default_json() -> Value {
    let mut v = serde_json::to_value(Scenario::default()).unwrap();
    // A short horizon keeps the step-count checks in their normal range.
    v["horizon"] = json!(1.0);
    v
}

/// Parses and prepares `text`; panics (a failing property) only if the parser does.
fn check(text: &str) -> Result<(), TestCaseError> {
    match Scenario::parse(text, Path::new("fuzz.json")) {
        Ok(s) => match s.prepare() {
            Ok(p) => {
                let s = p.scenario();
                prop_assert!(s.horizon.is_finite() && s.horizon > 0.0);
                prop_assert!(s.output.csv_interval > 0.0);
            }
            Err(e) => prop_assert!(matches!(e, ScenarioError::Invalid { .. }), "{e:?}"),
        },
        Err(e) => prop_assert!(!e.to_string().is_empty()),
    }
    Ok(())
}

proptest! {
    #![proptest_config(fuzz_config())]

    #[test]
    fn one_value_of_the_default_replaced(pick in any::<prop::sample::Index>(), new in json_like()) {
        let mut v = default_json();
        let mut paths = Vec::new();
        pointers(&v, String::new(), &mut paths);
        let path = pick.get(&paths).clone();
        *v.pointer_mut(&path).unwrap() = new;
        check(&v.to_string())?;
    }

    #[test]
    fn random_json_shaped_like_a_scenario(v in json_like()) {
        check(&v.to_string())?;
    }

    #[test]
    fn a_stray_key_anywhere_is_refused(pick in any::<prop::sample::Index>(), key in "[a-z]{1,8}z") {
        let mut v = default_json();
        let mut objects = vec![String::new()];
        let mut paths = Vec::new();
        pointers(&v, String::new(), &mut paths);
        objects.extend(paths.into_iter().filter(|p| {
            !p.starts_with("/graph") && v.pointer(p).is_some_and(Value::is_object)
        }));
        let at = pick.get(&objects).clone();
        let target = if at.is_empty() { &mut v } else { v.pointer_mut(&at).unwrap() };
        let map: &mut Map<String, Value> = target.as_object_mut().unwrap();
        map.insert(key, json!(1));
        let parsed = Scenario::parse(&v.to_string(), Path::new("fuzz.json"));
        prop_assert!(parsed.is_err(), "a stray key at {at:?} was accepted");
    }
}
