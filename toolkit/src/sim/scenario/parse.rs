//! Reading a scenario: from a file's text (errors at their line and column) or from a JSON
//! value (a sweep's cell), deserialised once, strictly: besides serde's checks (unknown
//! keys, types, nulls where a number is due), an array where an object is due and a key that
//! the scenario does not keep (such as an `epsilon` of `{"kind": "sign"}`) are refused.

use std::path::Path;

use serde::Deserialize;
use serde_json::Value;

use super::check::written;
use super::error::{invalid, ScenarioError};
use super::types::Scenario;

impl Scenario {
    /// Reads a scenario file.
    ///
    /// # Errors
    /// [`ScenarioError::Input`] with file, line and column.
    pub fn read(file: &Path) -> Result<Self, ScenarioError> {
        Self::parse(&crate::input::read_text(file)?, file)
    }

    /// Parses the scenario text of `file`, strictly (see the module docs). A robot given as
    /// `{"urdf": PATH}` is read from that file (relative to `file`'s folder;
    /// [`crate::sim::robot_source`]).
    ///
    /// # Errors
    /// [`ScenarioError::Input`] with line and column, or [`ScenarioError::Invalid`] naming
    /// the field.
    pub fn parse(text: &str, file: &Path) -> Result<Self, ScenarioError> {
        let given: Value = crate::input::parse_json(text, file)?;
        Self::typed(given, file).map_err(|(e, in_text)| match (e, in_text) {
            // serde's message has no position in a value: the text's parse gives it one
            (e @ ScenarioError::Shape { .. }, true) => {
                crate::input::parse_json::<Scenario>(text, file).map_or_else(Into::into, |_| e)
            }
            (e, _) => e,
        })
    }

    /// A scenario from a JSON value, strictly as [`Scenario::parse`]; a URDF robot's path
    /// is relative to `file`'s folder. serde's errors name the innermost field they fall in
    /// (`gains.kc2`: [`located`](super::located)), as the field checks do.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the field, or [`ScenarioError::Shape`] with serde's
    /// message where it falls in no field.
    pub fn from_value(given: Value, file: &Path) -> Result<Self, ScenarioError> {
        let copy = given.clone();
        Self::typed(given, file).map_err(|(e, given_as_written)| match e {
            ScenarioError::Shape { message } if given_as_written => {
                match super::located::located_error::<Scenario>(&copy) {
                    Some((field, problem)) => invalid(field, problem),
                    None => ScenarioError::Shape { message },
                }
            }
            e => e,
        })
    }

    /// `given` read as a scenario; the error says with it whether it is serde's on what the
    /// text said (no robot was replaced by its URDF's parameters).
    fn typed(mut given: Value, file: &Path) -> Result<Self, (ScenarioError, bool)> {
        let from_urdf = crate::sim::robot_source::resolve(&mut given, file)
            .map_err(|e| (invalid(e.field, e.problem), false))?;
        let scenario = Scenario::deserialize(&given).map_err(|e| {
            let message = e.to_string();
            (ScenarioError::Shape { message }, !from_urdf)
        })?;
        let mut kept = written(&scenario).map_err(|e| (e, false))?;
        // The paper's design is not written back; compare against it all the same, so that
        // a key it lacks (`design.gamma` of `{"kind": "paper"}`) is named by its path.
        if let (Value::Object(map), Ok(design)) = (&mut kept, serde_json::to_value(scenario.design))
        {
            map.entry("design").or_insert(design);
        }
        // Nor is the heterogeneous design's default position loop (`"graph"`, hd-12).
        if let Some(Value::Object(design)) = kept.get_mut("design") {
            if design.get("kind").and_then(Value::as_str) == Some("heterogeneous") {
                design.entry("position_loop").or_insert("graph".into());
            }
        }
        // The graph is as strict as its own format (either one, unknown keys refused) and is
        // written back in ours: it is not compared.
        if let (Value::Object(map), Some(graph)) = (&mut kept, given.get("graph")) {
            map.insert("graph".into(), graph.clone());
        }
        same_shape(&given, &kept, "").map_err(|e| (e, false))?;
        Ok(scenario)
    }
}

/// `given` (the file's JSON) against `kept` (the parsed scenario written back): where
/// `kept` has an object, `given` must have one, and every key of it must be kept; an
/// optional block given as null (`"network": null`) is refused as such: it is left out for
/// none.
fn same_shape(
    given: &serde_json::Value,
    kept: &serde_json::Value,
    path: &str,
) -> Result<(), ScenarioError> {
    let name = |key: &str| match path {
        "" => key.to_string(),
        _ => format!("{path}.{key}"),
    };
    match (given, kept) {
        (Value::Object(g), Value::Object(k)) => {
            for (key, value) in g {
                match (k.get(key), value) {
                    (Some(kept_value), _) => same_shape(value, kept_value, &name(key))?,
                    // serde reads null as an absent optional block, which is not written back
                    (None, Value::Null) => {
                        return Err(invalid(
                            name(key),
                            "null is not a value of this block: leave the key out for none",
                        ))
                    }
                    (None, _) => return Err(invalid(name(key), "unknown field for this kind")),
                }
            }
            Ok(())
        }
        (_, Value::Object(_)) => Err(invalid(
            if path.is_empty() { "(scenario)" } else { path },
            format!("expected an object, got {given}"),
        )),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A networkx node-link graph is read as it is (its keys are not those of our format,
    /// in which the scenario writes it back), and an unknown key in it is still refused.
    #[test]
    fn a_node_link_graph_is_its_own_format() {
        let graph = r#"{"directed": true, "multigraph": false, "graph": {"leader": 0},
            "nodes": [{"id": 0}, {"id": 1}], "links": [{"source": 0, "target": 1}]}"#;
        let text = format!(r#"{{"graph": {graph}}}"#);
        let s = Scenario::parse(&text, Path::new("s.json")).unwrap();
        assert_eq!(s.graph.follower_ids().collect::<Vec<_>>(), ["1"]);
        let bad = text.replace("\"directed\"", "\"sideways\": 1, \"directed\"");
        assert!(Scenario::parse(&bad, Path::new("s.json")).is_err());
    }
}
