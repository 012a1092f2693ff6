//! The `elsync` command line: parses arguments, calls the library, formats results.

mod cli;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// elsync: distributed output-feedback tracking for networked two-link manipulators.
#[derive(Debug, Parser)]
#[command(name = "elsync", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Gains the theorem guarantees for a communication graph (eq. (eq_r2_them)).
    Gains(cli::gains::Args),
    /// Simulate the closed loop of a scenario (default: the paper's Section V example).
    Simulate(cli::simulate::Args),
    /// The HTML report of a scenario: inputs, verdicts, gain regions, simulation, convergence map.
    Report(cli::report::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Gains(args) => cli::gains::run(args),
        Command::Simulate(args) => cli::simulate::run(args),
        Command::Report(args) => cli::report::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", cli::escape_controls(&e.to_string()));
            ExitCode::from(e.exit_code())
        }
    }
}
