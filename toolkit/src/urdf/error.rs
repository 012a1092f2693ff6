//! Why a URDF robot cannot be used: the file, line, column and element.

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
    pub(crate) fn new(
        file: &str,
        (line, column): (u32, u32),
        element: &str,
        problem: String,
    ) -> Self {
        Self {
            file: file.to_string(),
            line,
            column,
            element: element.to_string(),
            problem,
        }
    }
}
