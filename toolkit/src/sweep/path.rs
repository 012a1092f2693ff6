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
    /// What is wrong with it (empty, an empty key, a `~` in a pointer that is not `~0` or
    /// `~1`).
    pub fn parse(text: &str) -> Result<Self, String> {
        let keys: Vec<String> = match text.strip_prefix('/') {
            Some(pointer) => pointer
                .split('/')
                .map(|k| unescape(k).ok_or_else(|| bad_escape(text, k)))
                .collect::<Result<_, _>>()?,
            None => text.split('.').map(str::to_string).collect(),
        };
        if keys.iter().any(String::is_empty) {
            return Err(format!("`{text}` has an empty key"));
        }
        Ok(Self { keys })
    }

    /// The JSON pointer of this path (RFC 6901: `~` and `/` in a key escaped), one spelling
    /// per field once its array indices are canonical.
    #[must_use]
    pub fn pointer(&self) -> String {
        self.keys
            .iter()
            .map(|k| format!("/{}", k.replace('~', "~0").replace('/', "~1")))
            .collect()
    }

    /// Checks the path's array indices against `root` (the whole scenario as JSON): where the
    /// path steps into an array of `root`, its key must be an index as RFC 6901 writes it
    /// (`0`, or digits without a leading zero). A key that a looser reading takes for an
    /// index (`00`, `+1`) is refused, with the path it would address, so that two spellings
    /// of one field cannot pass for two fields.
    ///
    /// # Errors
    /// [`LooseIndex`] with the key and the canonical path.
    pub fn check_indices(&self, root: &Value) -> Result<(), LooseIndex> {
        let mut node = Some(root);
        for (depth, key) in self.keys.iter().enumerate() {
            node = match node {
                Some(Value::Array(items)) => {
                    if array_index(key).is_none() {
                        if let Some(i) = loose_index(key) {
                            let mut keys = self.keys.clone();
                            keys[depth] = i.to_string();
                            return Err(LooseIndex {
                                key: key.clone(),
                                addresses: FieldPath { keys },
                            });
                        }
                    }
                    array_index(key).and_then(|i| items.get(i))
                }
                Some(Value::Object(map)) => map.get(key),
                _ => None,
            };
        }
        Ok(())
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
                    array_index(key)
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

/// A path whose key steps into an array with an index that RFC 6901 does not allow.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LooseIndex {
    /// The key as written (`00`, `+1`).
    pub key: String,
    /// The field a looser reading would address (`graph.edges.0.weight`).
    pub addresses: FieldPath,
}

/// An array index as RFC 6901 writes it: `0`, or decimal digits without a leading zero (no
/// sign, no `-` for past the end).
fn array_index(key: &str) -> Option<usize> {
    let digits = key.bytes().all(|b| b.is_ascii_digit());
    match (digits, key.as_bytes()) {
        (true, [b'0']) => Some(0),
        (true, [b'1'..=b'9', ..]) => key.parse().ok(),
        _ => None,
    }
}

/// What Rust's integer parsing reads as an index: a `+` and leading zeros allowed.
fn loose_index(key: &str) -> Option<usize> {
    key.parse().ok()
}

/// A pointer's key with `~1` → `/` and `~0` → `~`; `None` for a `~` followed by anything
/// else (RFC 6901 has only those two escapes).
fn unescape(key: &str) -> Option<String> {
    let mut out = String::with_capacity(key.len());
    let mut chars = key.chars();
    while let Some(c) = chars.next() {
        match c {
            '~' => match chars.next() {
                Some('0') => out.push('~'),
                Some('1') => out.push('/'),
                _ => return None,
            },
            c => out.push(c),
        }
    }
    Some(out)
}

fn bad_escape(text: &str, key: &str) -> String {
    format!(
        "`{text}`: the key `{key}` has a `~` that is not `~0` (for `~`) or `~1` (for `/`), the \
         only escapes of a JSON pointer (RFC 6901)"
    )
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
        for bad in ["/a~2b", "/a~", "/~/x", "/a~~0"] {
            let err = FieldPath::parse(bad).unwrap_err();
            assert!(err.contains("RFC 6901"), "{bad}: {err}");
        }
        let odd = FieldPath::parse("/a~1b/c~0d/e.f").unwrap();
        assert_eq!(odd.pointer(), "/a~1b/c~0d/e.f");
        assert_eq!(FieldPath::parse(&odd.pointer()).unwrap(), odd);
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
        for loose in ["a.01.b", "a.+1.b", "a.-0"] {
            let err = FieldPath::parse(loose)
                .unwrap()
                .set(&mut s, json!(0))
                .unwrap_err();
            assert!(err.contains("not an index"), "{loose}: {err}");
        }
    }

    #[test]
    fn a_loose_array_index_is_refused_with_the_field_it_addresses() {
        let root = json!({"graph": {"edges": [{"weight": 1}], "leader": {"00": 1}}});
        for (loose, key) in [("graph.edges.00.weight", "00"), ("/graph/edges/+0", "+0")] {
            let err = FieldPath::parse(loose)
                .unwrap()
                .check_indices(&root)
                .unwrap_err();
            assert_eq!(err.key, key);
            assert_eq!(
                err.addresses.to_string().trim_end_matches(".weight"),
                "graph.edges.0"
            );
        }
        // Object keys are names, not indices: `00` there is its own key.
        assert!(FieldPath::parse("graph.leader.00")
            .unwrap()
            .check_indices(&root)
            .is_ok());
        assert!(FieldPath::parse("graph.edges.0.weight")
            .unwrap()
            .check_indices(&root)
            .is_ok());
    }
}
