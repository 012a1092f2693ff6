//! `elsync report`: writes the HTML report of a scenario (default: the paper's Section V
//! example) into a directory, with a progress bar for the convergence sweep on a terminal.

use std::io::IsTerminal as _;
use std::path::PathBuf;

use elsync::report::{self, SweepConfig};
use elsync::sim::scenario::Scenario;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::CliError;

/// Arguments of `elsync report`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (JSON, see `elsync simulate`) [default: the paper's Section V example]
    #[arg(long, value_name = "FILE")]
    scenario: Option<PathBuf>,
    /// Output directory (created if needed)
    #[arg(long, value_name = "DIR", default_value = "reports/paper")]
    out: PathBuf,
    /// Cells per axis of the convergence map (k_c2 × κ)
    #[arg(long, value_name = "N", default_value_t = 20, allow_hyphen_values = true, value_parser = clap::value_parser!(u64).range(1..=200))]
    grid: u64,
    /// Seeded initial conditions per cell
    #[arg(long, value_name = "N", default_value_t = 4, allow_hyphen_values = true, value_parser = clap::value_parser!(u64).range(1..=64))]
    initial_conditions: u64,
}

fn progress(cells: u64) -> ProgressBar {
    let target = match std::io::stderr().is_terminal() {
        true => ProgressDrawTarget::stderr(),
        false => ProgressDrawTarget::hidden(),
    };
    let bar = ProgressBar::with_draw_target(Some(cells), target);
    bar.set_style(
        ProgressStyle::with_template(
            "convergence map {bar:40} {pos}/{len} cells, {elapsed} elapsed, ETA {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

/// Runs the subcommand.
///
/// # Errors
/// [`CliError`]: exit code 2 for a bad scenario, 1 for internal failures.
pub fn run(args: &Args) -> Result<(), CliError> {
    let scenario = match &args.scenario {
        Some(file) => Scenario::read(file).map_err(report::ReportError::from)?,
        None => Scenario::default(),
    };
    elsync::output::check_writable(&args.out).map_err(|e| CliError::OutDir {
        dir: args.out.clone(),
        message: e.to_string(),
    })?;
    let config = SweepConfig {
        size: args.grid as usize,
        initial_conditions: args.initial_conditions,
        ..SweepConfig::default()
    };
    let bar = progress(report::sweep::total_cells(&config));
    let result = report::generate(&scenario, &config, || bar.inc(1));
    bar.finish_and_clear();
    result?.write(&args.out)?;
    super::print(&format!(
        "wrote {}\n",
        args.out.join("index.html").display()
    ))
}
