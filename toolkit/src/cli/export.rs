//! `elsync export`: writes follower `--follower`'s controller as a crate into `--out` (see
//! `elsync::export`), all or nothing.

use std::path::PathBuf;

use elsync::export::{self, record::record, FollowerSpec};
use elsync::sim::scenario::Scenario;

use super::CliError;

/// Arguments of `elsync export`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (schemas/scenario.schema.json) [default: the paper's Section V example]
    #[arg(long, value_name = "FILE")]
    scenario: Option<PathBuf>,
    /// The follower's id in the scenario's graph
    #[arg(long, value_name = "ID")]
    follower: String,
    /// The directory of the crate (must not exist, or be empty)
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Sampling period (s) [default: the follower's network.sampling period, else the scenario's mode.h; required for a continuous scenario]
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    h: Option<f64>,
}

/// Runs `elsync export`.
///
/// # Errors
/// [`CliError::Export`]: exit 2 for a bad scenario, an unknown follower, a missing or bad
/// period, a non-empty `--out`; exit 1 if the recorded run diverges.
pub fn run(args: &Args) -> Result<(), CliError> {
    let (scenario, name) = match &args.scenario {
        Some(path) => (Scenario::read(path)?, path.display().to_string()),
        None => (
            Scenario::default(),
            "the paper's Section V example".to_string(),
        ),
    };
    export::write::check_out(&args.out)?;
    let sampled = export::sampled_scenario(&scenario, args.h, &args.follower)?.prepare()?;
    let spec = FollowerSpec::new(&sampled, &args.follower)?;
    let files = export::generate(&spec, &record(&sampled)?, &name);
    export::write(&args.out, &files)?;
    super::print(&format!(
        "wrote {} ({} files): follower `{}`, in-degree {}, h = {} s\n",
        args.out.display(),
        files.len(),
        spec.id,
        spec.in_degree(),
        spec.period
    ))
}
