//! Subcommands of `elsync`, one module each, and the error type they share.

pub mod gains;
pub mod report;
pub mod simulate;

use elsync::gains_report::GainsError;

/// Why a subcommand failed; [`CliError::exit_code`] maps it to 2 (the user's input) or 1 (ours).
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// `elsync gains` could not make its report (bad graph, bad gains, numerical failure).
    #[error(transparent)]
    Gains(#[from] GainsError),
    /// The scenario is invalid (names the field) or unreadable.
    #[error(transparent)]
    Scenario(#[from] elsync::sim::scenario::ScenarioError),
    /// A simulation diverged (names time and follower) or its integrator failed.
    #[error(transparent)]
    Simulation(elsync::sim::closed_loop::SimulateError),
    /// The report could not be produced.
    #[error("{0}")]
    Report(#[from] elsync::report::ReportError),
    /// Output could not be written or serialised.
    #[error("internal: cannot write output: {0}")]
    Output(String),
}

impl CliError {
    /// 2 for usage and input errors, 1 for internal failures.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Gains(e) => e.exit_code(),
            CliError::Scenario(_) => 2,
            CliError::Report(e) => e.exit_code(),
            CliError::Simulation(_) | CliError::Output(_) => 1,
        }
    }
}
