//! Node ids: the one type that graphs, their file formats and their errors share (a leaf
//! module, so that `topology` and `error` need not import each other).

use std::fmt;

use serde::{Deserialize, Serialize};

/// A node's name. JSON integers and strings are both accepted; an id is its text, so the
/// integer `1` and the string `"1"` name the same node.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(transparent)]
pub struct NodeId(pub String);

impl fmt::Display for NodeId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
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

impl<'de> Deserialize<'de> for NodeId {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Int(i64),
            Str(String),
        }
        Ok(
            match Raw::deserialize(d)
                .map_err(|_| serde::de::Error::custom("a node id must be an integer or a string"))?
            {
                Raw::Int(i) => NodeId::from(i),
                Raw::Str(s) => NodeId(s),
            },
        )
    }
}
