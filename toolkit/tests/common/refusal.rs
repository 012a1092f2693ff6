//! A scenario the library must refuse before anything runs.

use elsync::sim::scenario::{Scenario, ScenarioError};

/// The field and the problem of `s`'s refusal by `prepare` (panics if it is not refused as an
/// invalid field).
pub fn refused(s: &Scenario) -> (String, String) {
    match s.prepare() {
        Err(ScenarioError::Invalid { field, problem }) => (field, problem),
        other => panic!("not refused: {other:?}"),
    }
}
