//! Node ids: the one type that graphs, their file formats and their errors share (a leaf
//! module, so that `topology` and `error` need not import each other).

use std::fmt;

use serde::{Deserialize, Serialize};

/// A node's name. JSON integers and strings are both accepted; an id is its text, so the
/// integer `1` and the string `"1"` name the same node.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(transparent)]
pub struct NodeId(pub String);

/// The id as written, or, if it contains control characters, quoted with Rust's Debug
/// escapes (`"a\u{1b}[31m"`), so that a message never sends raw control codes to a terminal.
impl fmt::Display for NodeId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0.chars().any(char::is_control) {
            true => write!(f, "{:?}", self.0),
            false => f.write_str(&self.0),
        }
    }
}

impl From<i64> for NodeId {
    fn from(id: i64) -> Self {
        NodeId(id.to_string())
    }
}

impl From<&str> for NodeId {
    fn from(id: &str) -> Self {
        NodeId(id.to_string())
    }
}

/// A JSON integer (in the range of i64 or u64) or string; anything else is refused with
/// a message that says what was found, including integers beyond 64 bits (which JSON
/// parsers read as floating-point numbers).
impl<'de> Deserialize<'de> for NodeId {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Id;
        impl serde::de::Visitor<'_> for Id {
            type Value = NodeId;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a node id (an integer or a string)")
            }
            fn visit_i64<E>(self, v: i64) -> Result<NodeId, E> {
                Ok(NodeId(v.to_string()))
            }
            fn visit_u64<E>(self, v: u64) -> Result<NodeId, E> {
                Ok(NodeId(v.to_string()))
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<NodeId, E> {
                Err(E::custom(format!(
                    "node id {v} is not an integer within 64 bits (-2^63 to 2^64 - 1); \
                     write it as a string to use it"
                )))
            }
            fn visit_str<E>(self, v: &str) -> Result<NodeId, E> {
                Ok(NodeId(v.to_string()))
            }
        }
        d.deserialize_any(Id)
    }
}
