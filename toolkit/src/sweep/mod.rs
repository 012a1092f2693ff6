//! Design sweeps (issue 14): a spec of axes over the scenario's fields, expanded into cells
//! deterministically, run in parallel, gathered into one tidy table.
//!
//! ```text
//! spec (JSON) ──check──▶ expand: cell index → params → Scenario → Prepared (vary of the base)
//!     │
//!     ▼
//! run: cells in parallel (rayon) ──▶ row: Summary of `elsync simulate --json`, flattened
//!     │
//!     ▼
//! table (CSV) · columnar (NumPy .npz) · store (resumable output directory, per chunk)
//! ```
//!
//! - [`spec`]: the spec file, its axes and sampling, their checks.
//! - [`path`]: a field path (JSON pointer or dotted) and setting it in the scenario.
//! - [`expand`]: cells from a spec; every cell checked before anything runs.
//! - [`run`]: the batch runner.
//! - [`row`]: one cell's row, the flattened summary.
//! - [`table`]: the table of all rows; CSV.
//! - [`columnar`]: the table as a NumPy `.npz` (a column per array).
//! - [`store`]: the output directory, one file per chunk of cells, resumable.

pub mod columnar;
pub mod expand;
pub mod path;
pub mod row;
pub mod run;
pub mod spec;
pub mod store;
pub mod table;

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
