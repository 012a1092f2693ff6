//! The batch runner: cells in parallel (rayon, on the current thread pool), one [`Row`] per
//! cell in index order. A cell's row depends on (spec, index) only, so any split of the
//! cells into chunks, threads or Dask workers gives the same rows (except a cell stopped by
//! the budget's seconds, which depends on the machine's speed).

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;

use super::budget::{fixed_steps, stopped_by_steps, Deadlines};
use super::error::SweepError;
use super::expand::{Expansion, Work};
use super::row::{Outcome, Row};
use super::spec::Budget;
use crate::sim::run::SimulateError;
use crate::sim::scenario::Prepared;
use elsync_gains::number::shortest;

/// Runs cells `cells` of the sweep; `on_cell` after each finished one. A run that diverges,
/// whose integrator fails or that exceeds the budget, and a cell whose graph has no
/// spanning tree, is a row with that status, not an error.
///
/// # Errors
/// [`SweepError::Cell`] if a cell is invalid (never after [`Expansion::check_all`]).
pub fn run_cells(
    expansion: &Expansion,
    cells: std::ops::Range<usize>,
    on_cell: impl Fn() + Sync,
) -> Result<Vec<Row>, SweepError> {
    run_cells_cancellable(expansion, cells, on_cell, &AtomicBool::new(false))
}

/// [`run_cells`], stopping with [`SweepError::Cancelled`] once `cancel` is set (by another
/// thread): no cell starts after it, and the running ones stop at their next step.
///
/// # Errors
/// As [`run_cells`], and [`SweepError::Cancelled`].
pub fn run_cells_cancellable(
    expansion: &Expansion,
    cells: std::ops::Range<usize>,
    on_cell: impl Fn() + Sync,
    cancel: &AtomicBool,
) -> Result<Vec<Row>, SweepError> {
    let budget = expansion.budget();
    let done = AtomicUsize::new(0);
    let cancelled = || SweepError::Cancelled {
        done: done.load(Ordering::Relaxed),
    };
    Deadlines::watch(&budget, cancel, |deadlines| {
        cells
            .into_par_iter()
            .map(|index| {
                if cancel.load(Ordering::Relaxed) {
                    return Err(cancelled());
                }
                let cell = expansion.cell(index)?;
                let outcome = match &cell.work {
                    Work::Run(prepared) => run_one(prepared, &budget, deadlines),
                    Work::NoSpanningTree(why) => Outcome::NoSpanningTree(why.clone()),
                };
                if cancel.load(Ordering::Relaxed) {
                    return Err(cancelled());
                }
                done.fetch_add(1, Ordering::Relaxed);
                on_cell();
                Ok(Row::new(index, cell.columns, &outcome))
            })
            .collect()
    })
}

/// One cell's run within the budget.
fn run_one(prepared: &Prepared, budget: &Budget, deadlines: &Deadlines) -> Outcome {
    if let Some(steps) = fixed_steps(prepared.scenario()).filter(|&n| n > budget.steps as f64) {
        return Outcome::OverBudget(format!(
            "needs {} fixed steps, more than the budget of {} steps per cell (budget.steps)",
            shortest(steps),
            budget.steps
        ));
    }
    let cancel = deadlines.start(budget.seconds);
    let started = std::time::Instant::now();
    let run = crate::sim::run::run_cancellable(prepared, &cancel);
    let overran = started.elapsed().as_secs_f64() > budget.seconds;
    match run.as_ref().map(|r| &r.summary) {
        Err(SimulateError::Cancelled { t }) => Outcome::OverBudget(format!(
            "stopped at t = {} s: over the budget of {} s per cell (budget.seconds)",
            shortest(*t),
            shortest(budget.seconds)
        )),
        Err(SimulateError::Integrator(m)) if stopped_by_steps(m, budget.steps) => {
            Outcome::OverBudget(format!(
                "over the budget of {} steps per cell (budget.steps): {m}",
                budget.steps
            ))
        }
        // The watchdog looks at the clock every tick: a run that ended between two looks
        // after its seconds were spent is over the budget all the same.
        Ok(_) if overran => Outcome::OverBudget(format!(
            "finished after the budget of {} s per cell (budget.seconds)",
            shortest(budget.seconds)
        )),
        result => Outcome::of(result),
    }
}
