//! A scenario's arm read from its URDF: the file as a serial chain ([`chain`]) and the check
//! that it is the paper's planar two-link arm, with its physical parameters ([`planar_2r`]).
//! The Python side reads the same files (`python -m elsync_symbolic classify`) and says
//! whether the paper's method applies to other arms.

pub mod chain;
mod geometry;
pub mod planar_2r;

use std::path::Path;

use crate::model::RobotParams;

/// A URDF file that cannot be read, or whose arm is not the paper's. Maps to exit code 2.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}:{column}: {element}: {problem}")]
pub struct UrdfError {
    /// The URDF file.
    pub file: String,
    /// 1-based line of the element.
    pub line: u32,
    /// 1-based column of the element.
    pub column: u32,
    /// The element, e.g. `joint 'elbow'`.
    pub element: String,
    /// What is wrong with it.
    pub problem: String,
}

impl UrdfError {
    fn new(file: &str, (line, column): (u32, u32), element: &str, problem: String) -> Self {
        Self {
            file: file.to_string(),
            line,
            column,
            element: element.to_string(),
            problem,
        }
    }
}

/// The paper's physical parameters of the arm in the URDF file `path`, gravity `g`.
///
/// # Errors
/// [`UrdfError`]: the file cannot be read or parsed, or its arm is not the paper's.
pub fn robot_params(path: &Path, g: f64) -> Result<RobotParams, UrdfError> {
    let file = path.display().to_string();
    let text = crate::input::read_text(path)
        .map_err(|e| UrdfError::new(&file, (1, 1), "(file)", e.to_string()))?;
    planar_2r::paper_params(&chain::parse(&text, &file)?, g, &file)
}
