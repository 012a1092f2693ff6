//! Where in a JSON value serde's error is: a value (a sweep's cell, a dict from Python) has
//! no positions, so the value is written as one line of compact JSON, read from that text
//! again, and serde's column there is mapped back to the field it falls in, spelt as the
//! scenario's field errors are (`gains.kc2`, `network.edges[0].drop`).

use serde::de::DeserializeOwned;
use serde_json::Value;

/// serde's error on `value` read as `T`, as (dotted path of the innermost field it falls in,
/// message without the position); `None` if `value` reads as `T` from its text too.
pub fn located_error<T: DeserializeOwned>(value: &Value) -> Option<(String, String)> {
    let text = value.to_string();
    let error = serde_json::from_str::<T>(&text).err()?;
    let message = crate::input::strip_position(&error.to_string());
    let mut found = Found {
        column: crate::input::position(&error).1,
        within: None,
        before: None,
    };
    spans(value, String::new(), 0, &mut found);
    let path = found.before.or(found.within).map(|(_, path)| path);
    Some((path.unwrap_or_else(|| "(scenario)".into()), message))
}

/// The innermost fields found so far (length of its text, path) around serde's `column`
/// (the bytes it has read of the line: the value's last byte, or the byte before the one it
/// peeked at): one whose text holds it, and an internally tagged value (an object with a
/// `kind`, the scenario's one tag) whose text ends just before it: serde reads such a value
/// whole, and the delimiter after it, before it finds the error inside, so it is the field
/// named when there is one.
struct Found {
    column: usize,
    within: Option<(usize, String)>,
    before: Option<(usize, String)>,
}

impl Found {
    /// Offers field `path`, whose text is bytes `start..start + len` (`tagged`: an object
    /// with a `kind`).
    fn offer(&mut self, path: &str, start: usize, len: usize, tagged: bool) {
        let end = start + len;
        let slot = if path.is_empty() {
            return;
        } else if (start..=end).contains(&self.column) {
            &mut self.within
        } else if tagged && self.column == end + 1 {
            &mut self.before
        } else {
            return;
        };
        if slot.as_ref().is_none_or(|(best, _)| len < *best) {
            *slot = Some((len, path.to_string()));
        }
    }
}

/// The length of `value`'s compact text (from byte `start`), offering every value and key in
/// it, with its path, to `found`.
fn spans(value: &Value, path: String, start: usize, found: &mut Found) -> usize {
    let len = match value {
        Value::Object(map) => {
            let mut at = start + 1;
            for (k, (key, item)) in map.iter().enumerate() {
                at += usize::from(k > 0);
                let name = match path.as_str() {
                    "" => key.clone(),
                    _ => format!("{path}.{key}"),
                };
                let key_len = Value::String(key.clone()).to_string().len();
                found.offer(&name, at, key_len, false);
                at += key_len + 1;
                at += spans(item, name, at, found);
            }
            at + 1 - start
        }
        Value::Array(items) => {
            let mut at = start + 1;
            for (k, item) in items.iter().enumerate() {
                at += usize::from(k > 0);
                at += spans(item, format!("{path}[{k}]"), at, found);
            }
            at + 1 - start
        }
        scalar => scalar.to_string().len(),
    };
    let tagged = value.get("kind").is_some();
    found.offer(&path, start, len, tagged);
    len
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    use serde::Deserialize;
    use serde_json::json;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Outer {
        a: f64,
        inner: Vec<Inner>,
    }

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Inner {
        x: f64,
    }

    #[derive(Debug, Deserialize)]
    #[serde(tag = "kind", rename_all = "snake_case")]
    enum Tagged {
        Point { at: [f64; 2] },
    }

    #[test]
    fn an_error_is_named_by_the_innermost_field_it_falls_in() {
        let at = |v: Value| located_error::<Outer>(&v).map(|(path, _)| path);
        assert_eq!(at(json!({"a": "x", "inner": []})), Some("a".into()));
        let nested = json!({"a": 1, "inner": [{"x": 1}, {"x": "ü"}]});
        assert_eq!(at(nested), Some("inner[1].x".into()));
        let unknown = json!({"a": 1, "inner": [{"x": 1, "y": 2}]});
        assert_eq!(at(unknown), Some("inner[0].y".into()));
        let peeked = json!({"a": [1], "inner": []});
        assert_eq!(at(peeked), Some("a".into()));
        let missing = json!({"a": 1, "inner": [{}]});
        assert_eq!(at(missing), Some("inner[0]".into()));
        // serde reads an internally tagged value to the delimiter after it
        let tagged = json!({"t": {"kind": "point", "at": [0, "a"]}, "u": 1});
        let at_tagged = located_error::<BTreeMap<String, Tagged>>(&tagged).map(|(p, _)| p);
        assert_eq!(at_tagged, Some("t".into()));
        let last =
            json!({"u": {"kind": "point", "at": [0, 1]}, "t": {"kind": "point", "at": [0, "a"]}});
        let at_last = located_error::<BTreeMap<String, Tagged>>(&last).map(|(p, _)| p);
        assert_eq!(at_last, Some("t".into()));
        let nested = json!({"t": {"u": {"kind": "point", "at": ["a", 1]}, "v": 1}});
        let at_nested =
            located_error::<BTreeMap<String, BTreeMap<String, Value>>>(&nested).map(|(p, _)| p);
        assert_eq!(at_nested, None, "a map of values reads");
        let deep = json!({"t": {"u": {"kind": "point", "at": ["a", 1]}}});
        let at_deep =
            located_error::<BTreeMap<String, BTreeMap<String, Tagged>>>(&deep).map(|(p, _)| p);
        assert_eq!(at_deep, Some("t.u".into()));
        let fine = json!({"a": 1, "inner": [{"x": 2}]});
        assert_eq!(at(fine.clone()), None);
        let read: Outer = serde_json::from_value(fine).unwrap();
        assert_eq!((read.a, read.inner[0].x), (1.0, 2.0));
        let Tagged::Point { at } =
            serde_json::from_value(json!({"kind": "point", "at": [1, 2]})).unwrap();
        assert_eq!(at, [1.0, 2.0]);
    }
}
