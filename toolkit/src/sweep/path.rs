//! A field of the scenario named by a JSON pointer (`/robots/2/m2`) or a dotted path
//! (`robots.2.m2`), and setting it in the scenario's JSON.

use serde_json::Value;

/// A path into the scenario's JSON, as its keys (array indices as decimal keys).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldPath {
    keys: Vec<String>,
}

impl std::fmt::Display for FieldPath {
    /// The dotted form, as scenario errors name fields.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.keys.join("."))
    }
}

impl FieldPath {
    /// Parses a JSON pointer (RFC 6901, with `~0` and `~1`) or a dotted path.
    ///
    /// # Errors
    /// What is wrong with it (empty, an empty key).
    pub fn parse(text: &str) -> Result<Self, String> {
        let keys: Vec<String> = match text.strip_prefix('/') {
            Some(pointer) => pointer
                .split('/')
                .map(|k| k.replace("~1", "/").replace("~0", "~"))
                .collect(),
            None => text.split('.').map(str::to_string).collect(),
        };
        if keys.iter().any(String::is_empty) {
            return Err(format!("`{text}` has an empty key"));
        }
        Ok(Self { keys })
    }

    /// Whether this field lies inside `outer` (`mode.integrator.rtol` inside
    /// `mode.integrator`; a path is inside itself).
    #[must_use]
    pub fn within(&self, outer: &FieldPath) -> bool {
        self.keys.starts_with(&outer.keys)
    }

    /// The first key (`graph` of `graph.edges.0.weight`).
    #[must_use]
    pub fn first(&self) -> Option<&str> {
        self.keys.first().map(String::as_str)
    }

    /// Sets the field in `root` (the whole scenario as JSON) to `value`. A missing or null
    /// object on the way is created: a follower's override `robots.<id>` and `leader.robot`
    /// start as a copy of `robot`, anything else as `{}`. A key that the scenario does not
    /// have is left to the scenario's own parsing to refuse.
    ///
    /// # Errors
    /// Where the path cannot go (through a number, past the end of an array).
    pub fn set(&self, root: &mut Value, value: Value) -> Result<(), String> {
        let robot = root.get("robot").cloned().unwrap_or(Value::Null);
        let mut node = root;
        for (depth, key) in self.keys.iter().enumerate() {
            let seeded = match self.keys[..depth].as_ref() {
                [r] if r == "robots" => robot.clone(),
                [l] if l == "leader" && key == "robot" => robot.clone(),
                _ => Value::Object(serde_json::Map::new()),
            };
            let last = depth + 1 == self.keys.len();
            let child = match node {
                Value::Object(map) => {
                    let slot = map.entry(key.clone()).or_insert(Value::Null);
                    if slot.is_null() && !last {
                        *slot = seeded;
                    }
                    slot
                }
                Value::Array(items) => {
                    let n = items.len();
                    key.parse::<usize>()
                        .ok()
                        .and_then(|i| items.get_mut(i))
                        .ok_or_else(|| {
                            format!("`{self}`: `{key}` is not an index of an array of {n}")
                        })?
                }
                other => {
                    let at = self.keys[..depth].join(".");
                    return Err(format!("`{self}`: `{at}` is {other}, not an object"));
                }
            };
            node = child;
        }
        *node = value;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn pointer_and_dotted_paths_are_the_same_field() {
        let a = FieldPath::parse("/gains/kc2").unwrap();
        let b = FieldPath::parse("gains.kc2").unwrap();
        assert_eq!(a, b);
        assert_eq!(FieldPath::parse("/a~1b/c~0d").unwrap().keys, ["a/b", "c~d"]);
        assert!(FieldPath::parse("gains..kc2").is_err());
        assert!(FieldPath::parse("").is_err());
    }

    #[test]
    fn a_follower_override_starts_from_the_common_robot() {
        let mut s =
            json!({"robot": {"m1": 1.0, "m2": 2.0}, "robots": {}, "leader": {"robot": null}});
        FieldPath::parse("robots.3.m2")
            .unwrap()
            .set(&mut s, json!(5.0))
            .unwrap();
        FieldPath::parse("leader.robot.m1")
            .unwrap()
            .set(&mut s, json!(7.0))
            .unwrap();
        assert_eq!(s["robots"]["3"], json!({"m1": 1.0, "m2": 5.0}));
        assert_eq!(s["leader"]["robot"], json!({"m1": 7.0, "m2": 2.0}));
    }

    #[test]
    fn arrays_take_indices_and_scalars_stop_the_path() {
        let mut s = json!({"a": [1, {"b": 2}], "c": 3});
        FieldPath::parse("a.1.b")
            .unwrap()
            .set(&mut s, json!(9))
            .unwrap();
        assert_eq!(s["a"][1]["b"], json!(9));
        let err = FieldPath::parse("a.5")
            .unwrap()
            .set(&mut s, json!(0))
            .unwrap_err();
        assert!(err.contains("not an index of an array of 2"), "{err}");
        let err = FieldPath::parse("c.d")
            .unwrap()
            .set(&mut s, json!(0))
            .unwrap_err();
        assert!(err.contains("`c` is 3, not an object"), "{err}");
    }
}
