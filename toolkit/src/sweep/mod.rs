//! Design sweeps: a spec of axes over the scenario's fields, expanded into cells
//! deterministically, run in parallel, gathered into one tidy table.
//!
//! ```text
//! spec (JSON) ──check──▶ expand: cell index → params → Scenario → Prepared (with_scenario of the base)
//!     │
//!     ▼
//! run: cells in parallel (rayon) ──▶ row: the Summary in its explicit columns
//!     │
//!     ▼
//! table (CSV) · columnar (NumPy .npz) · store (resumable output directory, per chunk)
//! ```
//!
//! - [`spec`]: the spec file, its axes and sampling, the budget, their checks.
//! - [`family`]: generated graph families (a dropped link, a new robot).
//! - [`span`]: where `base` is in the spec file, for error positions.
//! - [`number`]: JSON numbers in the one number format of tables and messages.
//! - [`budget`]: every cell's work limit (steps, seconds).
//! - [`path`]: a field path (JSON pointer or dotted) and setting it in the scenario.
//! - [`expand`]: cells from a spec; every cell checked before anything runs.
//! - [`run`]: the batch runner.
//! - [`row`]: one cell's row, the summary in its explicit columns.
//! - [`table`]: the table of all rows; CSV.
//! - [`columnar`]: the table as a NumPy `.npz` (a column per array).
//! - [`error`]: why a sweep cannot be run or written.
//! - [`store`]: the output directory, one file per chunk of cells, resumable.

pub mod batch;
pub mod budget;
pub mod columnar;
pub mod error;
pub mod expand;
pub mod family;
pub mod number;
pub mod path;
pub mod row;
pub mod span;
pub mod spec;
pub mod store;
pub mod table;

pub use error::SweepError;
