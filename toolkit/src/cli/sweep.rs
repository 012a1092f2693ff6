//! `elsync sweep SPEC`: checks every cell of a sweep spec, runs them in parallel with a
//! progress bar on a terminal, and writes the table: with `--out DIR` resumably into DIR
//! (`sweep.csv`, `sweep.npz`, the chunk files; see [`elsync::sweep::store`]), else as CSV
//! on stdout.

use std::io::IsTerminal as _;
use std::path::PathBuf;

use elsync::sweep::expand::Expansion;
use elsync::sweep::spec::SweepSpec;
use elsync::sweep::store::Store;
use elsync::sweep::table::Table;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::CliError;

/// Arguments of `elsync sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Sweep spec (schemas/sweep.schema.json)
    #[arg(value_name = "SPEC")]
    spec: PathBuf,
    /// Output directory (created if needed; a sweep interrupted there resumes where it
    /// stopped) [default: the CSV on stdout, nothing kept]
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Worker threads [default: one per core]
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=1024))]
    jobs: Option<u16>,
}

fn progress(cells: usize) -> ProgressBar {
    let target = match std::io::stderr().is_terminal() {
        true => ProgressDrawTarget::stderr(),
        false => ProgressDrawTarget::hidden(),
    };
    let bar = ProgressBar::with_draw_target(Some(cells as u64), target);
    bar.set_style(
        ProgressStyle::with_template(
            "sweep {bar:40} {pos}/{len} cells, {per_sec}, {elapsed} elapsed, ETA {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

/// Runs `elsync sweep`.
///
/// # Errors
/// [`CliError::Sweep`]: exit 2 for a bad spec, a bad cell (nothing runs) or an unusable
/// `--out`, 1 for an internal failure.
pub fn run(args: &Args) -> Result<(), CliError> {
    let spec = SweepSpec::read(&args.spec)?;
    let expansion = Expansion::new(spec, &args.spec)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.map_or(0, usize::from))
        .build()
        .map_err(|e| CliError::Output(format!("cannot start the worker threads: {e}")))?;
    pool.install(|| run_in_pool(args, &expansion))
}

fn run_in_pool(args: &Args, expansion: &Expansion) -> Result<(), CliError> {
    expansion.check_all()?;
    let bar = progress(expansion.len());
    let result = match &args.out {
        Some(dir) => Store::open(dir, expansion).and_then(|store| {
            let on_resumed = |n: usize| {
                bar.inc(n as u64);
                bar.reset_eta();
            };
            store.run(expansion, on_resumed, || bar.inc(1))
        }),
        None => elsync::sweep::run::run_cells(expansion, 0..expansion.len(), || bar.inc(1))
            .map(|rows| (Table::new(rows), Default::default())),
    };
    bar.finish_and_clear();
    let (table, progress): (Table, elsync::sweep::store::Progress) = result?;
    match &args.out {
        Some(dir) => super::print(&format!(
            "{} cells ({} run, {} already done): wrote {} and {}\n",
            table.rows.len(),
            progress.ran,
            progress.resumed,
            dir.join(elsync::sweep::store::CSV_FILE).display(),
            dir.join(elsync::sweep::store::NPZ_FILE).display(),
        )),
        None => super::print(&table.to_csv()),
    }
}
