//! `elsync report`: writes the HTML report of a scenario (default: the paper's Section V
//! example) into a directory, with a progress bar for the convergence sweep on a terminal;
//! with `--sweep DIR`, the page of a finished `elsync sweep --out DIR` instead.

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
    /// Output directory (created if needed) [default: reports/paper; with --sweep DIR:
    /// DIR/report]
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Render the output directory of `elsync sweep --out DIR` (maps and marginal plots of
    /// its verdicts) instead of a scenario's report
    #[arg(long, value_name = "DIR", conflicts_with = "scenario")]
    sweep: Option<PathBuf>,
    /// The sweep's axis across the maps (a field path of an axis; not --y's) [default: the
    /// first varied axis that --y does not name]
    #[arg(long, value_name = "FIELD", requires = "sweep")]
    x: Option<String>,
    /// The sweep's axis up the maps [default: the next varied axis other than --x's]
    #[arg(long, value_name = "FIELD", requires = "sweep")]
    y: Option<String>,
    /// Cells per axis of the convergence map (k_c2 × κ); not with --sweep (its cells are the
    /// sweep's)
    #[arg(long, value_name = "N", default_value_t = 20, allow_hyphen_values = true, value_parser = clap::value_parser!(u64).range(1..=200), conflicts_with = "sweep")]
    grid: u64,
    /// Seeded initial conditions per cell; not with --sweep
    #[arg(long, value_name = "N", default_value_t = 4, allow_hyphen_values = true, value_parser = clap::value_parser!(u64).range(1..=64), conflicts_with = "sweep")]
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
            "convergence maps {bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta}",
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
    if let Some(dir) = &args.sweep {
        let out = match &args.out {
            Some(out) => out.clone(),
            None => report_in(dir)?,
        };
        check_writable(&out)?;
        let report = report::sweep_report(dir, args.x.as_deref(), args.y.as_deref())?;
        return write(&report, &out);
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("reports/paper"));
    let scenario = match &args.scenario {
        Some(file) => Scenario::read(file).map_err(report::ReportError::from)?,
        None => Scenario::default(),
    };
    check_writable(&out)?;
    let config = SweepConfig {
        size: args.grid as usize,
        initial_conditions: args.initial_conditions,
        ..SweepConfig::default()
    };
    let bar = progress(report::convergence_map::total_runs(&config));
    let result = report::generate(&scenario, &config, || bar.inc(1));
    bar.finish_and_clear();
    write(&result?, &out)
}

/// The default output of `--sweep DIR`, `DIR/report`, refused if it is a symbolic link: an
/// entry of the sweep's directory would send the report out of it (an explicit `--out`
/// that is a link is the user's choice and followed).
fn report_in(sweep: &std::path::Path) -> Result<PathBuf, CliError> {
    let out = sweep.join("report");
    match out.symlink_metadata() {
        Ok(m) if m.file_type().is_symlink() => Err(CliError::OutDir {
            dir: out,
            message: "a symbolic link inside the sweep's directory; refusing to write the \
                      report through it (name the output with --out)"
                .into(),
        }),
        _ => Ok(out),
    }
}

fn check_writable(out: &std::path::Path) -> Result<(), CliError> {
    elsync::output::check_writable(out).map_err(|e| CliError::OutDir {
        dir: out.to_path_buf(),
        message: e.to_string(),
    })
}

fn write(report: &report::ReportFiles, out: &std::path::Path) -> Result<(), CliError> {
    report.write(out)?;
    super::print(&format!("wrote {}\n", out.join("index.html").display()))
}
