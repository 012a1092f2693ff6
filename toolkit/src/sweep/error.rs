//! Why a sweep cannot be run or written, and what kind of failure that is.

use crate::error::ErrorKind;

/// A sweep that cannot be run or written.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The spec file cannot be read or is not JSON of the spec's shape.
    #[error(transparent)]
    Input(#[from] crate::input::InputError),
    /// A field of the spec is invalid.
    #[error("sweep spec field `{field}`: {problem}")]
    Spec {
        /// Where, e.g. `axes[1].range.count`.
        field: String,
        /// What is wrong.
        problem: String,
    },
    /// The base scenario is invalid.
    #[error("sweep spec `base`: {0}")]
    Base(crate::sim::scenario::ScenarioError),
    /// A cell's scenario is invalid (nothing has run).
    #[error("cell {index} ({params}): scenario field `{field}`: {problem}")]
    Cell {
        /// The cell's index (0-based).
        index: usize,
        /// Its axis values, `path = value, …`.
        params: String,
        /// The scenario field at fault (an axis path or a field the scenario checks).
        field: String,
        /// What is wrong.
        problem: String,
    },
    /// The output directory cannot be used: unwritable, or it holds another sweep.
    #[error("--out {}: {problem}", dir.display())]
    OutDir {
        /// The directory.
        dir: std::path::PathBuf,
        /// What is wrong.
        problem: String,
    },
    /// A failure of ours (serialising a result).
    #[error("internal: {0}")]
    Internal(String),
}

impl SweepError {
    /// Bad input (the spec, a cell, the output directory) or an internal failure.
    #[must_use]
    pub fn kind(&self) -> ErrorKind {
        match self {
            SweepError::Internal(_) => ErrorKind::Internal,
            _ => ErrorKind::Input,
        }
    }
}
