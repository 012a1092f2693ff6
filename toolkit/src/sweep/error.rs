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
    /// A part of the sweep asked for (a Dask chunk) that is empty or not inside its cells.
    #[error("cells {start}..{stop} are not a part of the sweep's cells 0..{cells} (start < stop ≤ {cells})")]
    Cells {
        /// The first cell asked for.
        start: usize,
        /// One past the last.
        stop: usize,
        /// The sweep's number of cells.
        cells: usize,
    },
    /// The caller's cancel flag was set (Ctrl-C in Python) before every cell had run.
    #[error("sweep cancelled after {done} of its cells")]
    Cancelled {
        /// The cells that had finished.
        done: usize,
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
            SweepError::Internal(_) | SweepError::Cancelled { .. } => ErrorKind::Internal,
            _ => ErrorKind::Input,
        }
    }
}
