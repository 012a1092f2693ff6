//! A scenario's robot given by its URDF, `{"urdf": "PATH"}` or `{"urdf": "PATH", "g": G}`,
//! anywhere a robot goes (`robot`, `robots.ID`, `controller_robots.ID`, `leader.robot`): the
//! one reader of a robot's source for each of them, replaced, when the scenario
//! is parsed, by the paper's physical parameters of that arm ([`crate::urdf::robot_params`];
//! PATH is relative to the scenario file's folder, g defaults to the paper's 9.8 m/s²). The
//! rest of the toolkit sees physical parameters only, as if the user had typed them.

use std::path::Path;

use serde_json::Value;

use crate::model::RobotParams;

/// A URDF robot that cannot be used: the field and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfRobotError {
    /// Dotted path of the field, e.g. `robots.2.urdf`.
    pub field: String,
    /// What is wrong with it.
    pub problem: String,
}

/// Replaces every URDF robot of the scenario JSON `given` (read from `file`) by its physical
/// parameters; whether there was one.
///
/// # Errors
/// [`UrdfRobotError`] naming the field: keys other than `urdf` and `g`, a path that is not a
/// string, a `g` that is not a number, or the URDF's own error (file, line, element).
pub fn resolve(given: &mut Value, file: &Path) -> Result<bool, UrdfRobotError> {
    let folder = file.parent().unwrap_or(Path::new(""));
    let mut found = false;
    let mut slots: Vec<(String, &mut Value)> = Vec::new();
    if let Value::Object(top) = given {
        for (key, value) in top.iter_mut() {
            match (key.as_str(), value) {
                ("robot", v) => slots.push(("robot".into(), v)),
                (per_follower @ ("robots" | "controller_robots"), Value::Object(map)) => {
                    let name = per_follower.to_string();
                    slots.extend(map.iter_mut().map(|(id, v)| (format!("{name}.{id}"), v)));
                }
                ("leader", Value::Object(leader)) => {
                    if let Some(v) = leader.get_mut("robot") {
                        slots.push(("leader.robot".into(), v));
                    }
                }
                _ => {}
            }
        }
    }
    for (field, slot) in slots {
        if let Some(params) = urdf_robot(slot, &field, folder)? {
            *slot = serde_json::to_value(params).map_err(|e| UrdfRobotError {
                field: field.clone(),
                problem: format!("cannot be serialised: {e}"),
            })?;
            found = true;
        }
    }
    Ok(found)
}

/// The parameters of one robot slot if it names a URDF.
fn urdf_robot(
    slot: &Value,
    field: &str,
    folder: &Path,
) -> Result<Option<RobotParams>, UrdfRobotError> {
    let Value::Object(map) = slot else {
        return Ok(None);
    };
    let Some(path) = map.get("urdf") else {
        return Ok(None);
    };
    let error = |at: &str, problem: String| UrdfRobotError {
        field: format!("{field}{at}"),
        problem,
    };
    if let Some(key) = map.keys().find(|k| *k != "urdf" && *k != "g") {
        return Err(error(
            "",
            format!("a URDF robot has only the keys `urdf` and `g`, not `{key}`"),
        ));
    }
    let Value::String(path) = path else {
        return Err(error(".urdf", "must be a path (a string)".into()));
    };
    let g = match map.get("g") {
        None => RobotParams::paper().g,
        Some(g) => g
            .as_f64()
            .ok_or_else(|| error(".g", "must be a number".into()))?,
    };
    crate::urdf::robot_params(&folder.join(path), g)
        .map(Some)
        .map_err(|e| error(".urdf", e.to_string()))
}
