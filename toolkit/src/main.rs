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
    /// Run a design sweep (schemas/sweep.schema.json) in parallel, resumably with --out.
    Sweep(cli::sweep::Args),
    /// Write one follower's controller as a crate (Rust and C) that replays the simulator.
    Export(cli::export::Args),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return clap_exit(&e),
    };
    let result = match &cli.command {
        Command::Gains(args) => cli::gains::run(args),
        Command::Simulate(args) => cli::simulate::run(args),
        Command::Report(args) => cli::report::run(args),
        Command::Sweep(args) => cli::sweep::run(args),
        Command::Export(args) => cli::export::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", cli::escape_controls(&e.to_string()));
            ExitCode::from(e.exit_code())
        }
    }
}

/// clap's own exit, except that help and version text that cannot be written to stdout (a
/// full disk) is exit 1 with a message, as for every other output; usage errors are exit 2.
fn clap_exit(e: &clap::Error) -> ExitCode {
    if e.use_stderr() {
        let _ = e.print();
        return ExitCode::from(2);
    }
    match cli::print(&e.render().to_string()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err}");
            ExitCode::from(err.exit_code())
        }
    }
}

/// Fuzzing the argument handling in-process: random argument lists from the
/// flags, near-misses and extreme numbers are parsed by clap and, for `elsync gains`,
/// validated and reported on the paper's graph. No input may panic; every report is finite.
/// `cargo test` runs 10⁴ cases, `scripts/fuzz` `ELSYNC_FUZZ_CASES`.
#[cfg(test)]
mod fuzz {
    use clap::Parser as _;
    use elsync_test_support::fuzz_config;
    use proptest::prelude::*;

    use super::{Cli, Command};

    const TOKENS: &[&str] = &[
        "gains",
        "simulate",
        "report",
        "--kappa",
        "--kc1",
        "--kc2",
        "--kc3",
        "--ko1",
        "--ko2",
        "--zbar0",
        "--json",
        "--p",
        "lemma2",
        "corrected",
        "auto",
        "--grid",
        "--out",
        "-1",
        "0",
        "1",
        "1.5",
        "40",
        "1e6",
        "1e154",
        "1e308",
        "-1e308",
        "nan",
        "inf",
        "-inf",
        "5e-324",
        "1e-300",
        "--",
        "-",
        "--kapa",
        "=",
        "--kappa=2",
        "\u{1b}[31m",
        "",
    ];

    proptest! {
        #![proptest_config(fuzz_config())]

        #[test]
        fn arguments_never_panic_and_reports_are_finite(
            words in prop::collection::vec(prop::sample::select(TOKENS.to_vec()), 0..8)
        ) {
            let mut argv = vec!["elsync"];
            argv.extend(words.iter().copied());
            let Ok(cli) = Cli::try_parse_from(&argv) else { return Ok(()) };
            let Command::Gains(args) = &cli.command else { return Ok(()) };
            let mut request = super::cli::gains::request(args);
            // Lemma 2's P only: the SDP is the gains crate's and is fuzzed there.
            request.p = elsync::gains_report::PSelection::from_name("lemma2").unwrap();
            if let Ok(report) = elsync::gains_report::report(&request) {
                prop_assert!(report.sigma_max.is_finite() && report.h.iter().all(|x| x.is_finite()));
            }
        }
    }
}
