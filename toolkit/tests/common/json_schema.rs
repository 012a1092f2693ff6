//! A checker of the subset of JSON Schema 2020-12 that schemas/ uses (`type`,
//! `properties`, `required`, `additionalProperties`, `items`, `minItems`, `maxItems`,
//! `enum`, `const`, `oneOf`, `$ref` into `$defs`, `minimum`, `maximum`, `exclusiveMinimum`);
//! any other keyword is refused, so a schema that starts using one cannot pass unchecked.
//! Shared by the tests that validate inputs and outputs against schemas/.

use std::path::{Path, PathBuf};

use serde_json::Value;

const KNOWN: [&str; 21] = [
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
    "exclusiveMaximum",
];

pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

pub fn read(path: &str) -> Value {
    let text = std::fs::read_to_string(root().join(path)).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// The problems of `v` against `schema` (empty if it validates), each with its JSON path.
pub fn check(root: &Value, schema: &Value, v: &Value, path: &str) -> Vec<String> {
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
    if let (Some(x), Some(max)) = (
        v.as_f64(),
        s.get("exclusiveMaximum").and_then(Value::as_f64),
    ) {
        if x >= max {
            problems.push(format!("{path}: {x} >= {max}"));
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

pub fn assert_valid(schema_file: &str, v: &Value, what: &str) {
    let schema = read(schema_file);
    let problems = check(&schema, &schema, v, "");
    assert!(
        problems.is_empty(),
        "{what} against {schema_file}: {problems:#?}"
    );
}
