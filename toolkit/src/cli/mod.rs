//! Subcommands of `elsync`, one module each, and the error type they share.

pub mod gains;
pub mod report;
pub mod simulate;

use elsync::error::ErrorKind;
use elsync::gains_report::GainsError;

/// Why a subcommand failed; [`CliError::exit_code`] maps its kind to 2 (the user's input) or
/// 1 (ours).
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
    Simulation(#[from] elsync::sim::run::SimulateError),
    /// The report could not be produced.
    #[error("{0}")]
    Report(#[from] elsync::report::ReportError),
    /// Output could not be written or serialised.
    #[error("internal: cannot write output: {0}")]
    Output(String),
}

impl CliError {
    /// Bad input or an internal failure, as the library says.
    fn kind(&self) -> ErrorKind {
        match self {
            CliError::Gains(e) => e.kind(),
            CliError::Scenario(_) => ErrorKind::Input,
            CliError::Simulation(e) => e.kind(),
            CliError::Report(e) => e.kind(),
            CliError::Output(_) => ErrorKind::Internal,
        }
    }

    /// 2 for usage and input errors, 1 for internal failures.
    pub fn exit_code(&self) -> u8 {
        match self.kind() {
            ErrorKind::Input => 2,
            ErrorKind::Internal => 1,
        }
    }
}
