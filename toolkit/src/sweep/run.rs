//! The batch runner: cells in parallel (rayon, on the current thread pool), one [`Row`] per
//! cell in index order. A cell's row depends on (spec, index) only, so any split of the
//! cells into chunks, threads or Dask workers gives the same rows.

use rayon::prelude::*;

use super::error::SweepError;
use super::expand::Expansion;
use super::row::{Outcome, Row};

/// Runs cells `cells` of the sweep; `on_cell` after each finished one. A run that diverges
/// or whose integrator fails is a row with that status, not an error.
///
/// # Errors
/// [`SweepError::Cell`] if a cell is invalid (never after [`Expansion::check_all`]).
pub fn run_cells(
    expansion: &Expansion,
    cells: std::ops::Range<usize>,
    on_cell: impl Fn() + Sync,
) -> Result<Vec<Row>, SweepError> {
    cells
        .into_par_iter()
        .map(|index| {
            let cell = expansion.cell(index)?;
            let run = crate::sim::run::run(&cell.prepared);
            let outcome = Outcome::of(run.as_ref().map(|r| &r.summary));
            on_cell();
            Ok(Row::new(index, &expansion.param_columns(&cell), &outcome))
        })
        .collect()
}
