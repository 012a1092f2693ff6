//! `elsync sweep SPEC`: checks every cell of a sweep spec, runs them in parallel with a
//! progress bar on a terminal, and writes the table: with `--out DIR` resumably into DIR
//! (`sweep.csv`, `sweep.npz`, the chunk files; see [`elsync::sweep::store`]), else as CSV
//! on stdout. `-` as SPEC reads the spec from stdin.

use std::io::IsTerminal as _;
use std::path::{Path, PathBuf};

use elsync::input::{read_bounded, MAX_INPUT_BYTES};
use elsync::sweep::expand::Expansion;
use elsync::sweep::store::{Progress, Store};
use elsync::sweep::table::Table;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::CliError;

/// Arguments of `elsync sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Sweep spec (schemas/sweep.schema.json); `-` reads it from stdin
    #[arg(value_name = "SPEC")]
    spec: PathBuf,
    /// Output directory (created if needed; a sweep interrupted there resumes where it
    /// stopped; a directory with other files is refused) [default: the CSV on stdout,
    /// nothing kept]
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Worker threads [default: one per core]
    #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = clap::value_parser!(u16).range(1..=1024))]
    jobs: Option<u16>,
}

/// The name of stdin in messages.
const STDIN: &str = "<stdin>";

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

/// The spec named by SPEC: a file, or stdin for `-` (at most [`MAX_INPUT_BYTES`]).
fn expansion(spec: &Path) -> Result<Expansion, CliError> {
    if spec != Path::new("-") {
        return Ok(Expansion::read(spec)?);
    }
    let file = Path::new(STDIN);
    let text = read_bounded(std::io::stdin(), file, MAX_INPUT_BYTES)
        .map_err(elsync::sweep::SweepError::from)?;
    Ok(Expansion::parse(&text, file)?)
}

/// Runs `elsync sweep`.
///
/// # Errors
/// [`CliError::Sweep`]: exit 2 for a bad spec, a bad cell (nothing runs) or an unusable
/// `--out`, 1 for an internal failure or a closed stdout.
pub fn run(args: &Args) -> Result<(), CliError> {
    super::check_stdout()?;
    let expansion = expansion(&args.spec)?;
    if std::io::stderr().is_terminal() {
        eprintln!("{}", expansion.plan());
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.map_or(0, usize::from))
        .build()
        .map_err(|e| CliError::Output(format!("cannot start the worker threads: {e}")))?;
    pool.install(|| run_in_pool(args, &expansion))
}

fn run_in_pool(args: &Args, expansion: &Expansion) -> Result<(), CliError> {
    expansion.check_table(expansion.len())?;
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
        None => elsync::sweep::batch::run_cells(expansion, 0..expansion.len(), || bar.inc(1))
            .and_then(|rows| Table::new(expansion.columns().to_vec(), rows))
            .map(|table| (table, Progress::default())),
    };
    bar.finish_and_clear();
    let (table, progress) = result?;
    for (file, why) in &progress.rejected {
        eprintln!("warning: chunk {file} failed its check ({why}); its cells were run again");
    }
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
