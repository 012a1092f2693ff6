//! Subcommands of `elsync`, one module each, and the error type they share.

pub mod gains;
pub mod simulate;

use elsync::input::InputError;
use elsync_gains::{ComputeError, GainError, TopologyError};

/// Why a subcommand failed; [`CliError::exit_code`] maps it to 2 (the user's input) or 1 (ours).
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// An input file could not be read or is malformed JSON.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The graph is unusable.
    #[error("{source_name}: {error}")]
    Topology {
        /// The file, or "built-in graph".
        source_name: String,
        /// What is wrong with it.
        error: TopologyError,
    },
    /// A gain or constant given on the command line is out of range.
    #[error(transparent)]
    Gain(#[from] GainError),
    /// A request the implementation cannot serve for this input (e.g. too large).
    #[error("{0}")]
    Unsupported(String),
    /// The scenario is invalid (names the field) or unreadable.
    #[error(transparent)]
    Scenario(#[from] elsync::scenario::ScenarioError),
    /// A simulation diverged (names time and follower) or its integrator failed.
    #[error(transparent)]
    Simulation(elsync::simulate::SimulateError),
    /// A numerical step failed on valid input.
    #[error("internal: {0}")]
    Compute(#[from] ComputeError),
    /// Output could not be written or serialised.
    #[error("internal: cannot write output: {0}")]
    Output(String),
}

impl CliError {
    /// 2 for usage and input errors, 1 for internal failures.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Input(_)
            | CliError::Topology { .. }
            | CliError::Gain(_)
            | CliError::Unsupported(_)
            | CliError::Scenario(_) => 2,
            CliError::Compute(_) | CliError::Output(_) | CliError::Simulation(_) => 1,
        }
    }
}
