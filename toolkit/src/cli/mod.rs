//! Subcommands of `elsync`, one module each, and the error type they share.

pub mod gains;

use elsync::gains_report::GainsError;

/// Why a subcommand failed; [`CliError::exit_code`] maps it to 2 (the user's input) or 1 (ours).
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// `elsync gains` could not make its report (bad graph, bad gains, numerical failure).
    #[error(transparent)]
    Gains(#[from] GainsError),
    /// Output could not be written or serialised.
    #[error("internal: cannot write output: {0}")]
    Output(String),
}

impl CliError {
    /// 2 for usage and input errors, 1 for internal failures.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Gains(e) => e.exit_code(),
            CliError::Output(_) => 1,
        }
    }
}
