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
    let mut best = Span::whole();
    spans(value, String::new(), 0, crate::input::position(&error).1, &mut best);
    Some((best.path, message))
}

/// The innermost part of the text found so far that holds the error's column.
struct Span {
    path: String,
    len: usize,
}

impl Span {
    fn whole() -> Self {
        Self {
            path: "(scenario)".into(),
            len: usize::MAX,
        }
    }

    /// Keeps `path` if its text, bytes `start..start + len`, holds the 1-based `column`
    /// (serde's column is that of the last byte it read) and is shorter than the best.
    fn offer(&mut self, path: &str, start: usize, len: usize, column: usize) {
        if !path.is_empty() && start < column && column <= start + len && len < self.len {
            *self = Self {
                path: path.to_string(),
                len,
            };
        }
    }
}

/// The length of `value`'s compact text (from byte `start`), offering every value and key in
/// it, with its path, to `best`.
fn spans(value: &Value, path: String, start: usize, column: usize, best: &mut Span) -> usize {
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
                best.offer(&name, at, key_len, column);
                at += key_len + 1;
                at += spans(item, name, at, column, best);
            }
            at + 1 - start
        }
        Value::Array(items) => {
            let mut at = start + 1;
            for (k, item) in items.iter().enumerate() {
                at += usize::from(k > 0);
                at += spans(item, format!("{path}[{k}]"), at, column, best);
            }
            at + 1 - start
        }
        scalar => scalar.to_string().len(),
    };
    best.offer(&path, start, len, column);
    len
}

#[cfg(test)]
mod tests {
    use super::*;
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

    #[test]
    fn an_error_is_named_by_the_innermost_field_it_falls_in() {
        let at = |v: Value| located_error::<Outer>(&v).map(|(path, _)| path);
        assert_eq!(at(json!({"a": "x", "inner": []})), Some("a".into()));
        let nested = json!({"a": 1, "inner": [{"x": 1}, {"x": "ü"}]});
        assert_eq!(at(nested), Some("inner[1].x".into()));
        let unknown = json!({"a": 1, "inner": [{"x": 1, "y": 2}]});
        assert_eq!(at(unknown), Some("inner[0].y".into()));
        let missing = json!({"a": 1, "inner": [{}]});
        assert_eq!(at(missing), Some("inner[0]".into()));
        let fine = json!({"a": 1, "inner": [{"x": 2}]});
        assert_eq!(at(fine.clone()), None);
        let read: Outer = serde_json::from_value(fine).unwrap();
        assert_eq!((read.a, read.inner[0].x), (1.0, 2.0));
    }
}
