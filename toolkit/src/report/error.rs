//! Why a report could not be produced, and what kind of failure that is.

use crate::error::ErrorKind;
use crate::sim::run::SimulateError;
use crate::sim::scenario::ScenarioError;

/// Why a report could not be produced.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// The scenario is invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The scenario's own simulation failed (diverged or the integrator gave up).
    #[error("simulation of the scenario: {0}")]
    Simulate(SimulateError),
    /// The gains crate could not analyse the graph.
    #[error("gain analysis: {0}")]
    Gains(#[from] elsync_gains::ComputeError),
    /// Lemma 2's P gives no bound for this graph (its Q is not positive definite) and the
    /// report needs one to draw the admissible region.
    #[error("{which}'s Q is not positive definite for this graph: no admissible region")]
    NoBound {
        /// Which P ("Lemma 2's P" or "the SDP's P").
        which: &'static str,
    },
    /// The committed verdicts file is malformed.
    #[error("symbolic/verdicts.json: {0}")]
    Verdicts(String),
    /// The committed classification of the example arms is malformed.
    #[error("symbolic/arms.json: {0}")]
    Arms(String),
    /// A figure could not be drawn.
    #[error("figure `{figure}`: {detail}")]
    Figure {
        /// The figure's id.
        figure: &'static str,
        /// plotters' message.
        detail: String,
    },
    /// A sweep could not be expanded, run or read (`elsync report --sweep DIR`: a DIR that
    /// is not a sweep's output, an axis that is not the sweep's).
    #[error(transparent)]
    Sweep(#[from] crate::sweep::SweepError),
    /// `elsync report --sweep DIR`: DIR is not a finished sweep's output directory.
    #[error("--sweep {}: {problem}", dir.display())]
    SweepDir {
        /// The directory.
        dir: std::path::PathBuf,
        /// What is wrong.
        problem: String,
    },
    /// `--x` or `--y` names a field that is not an axis of the sweep.
    #[error("{flag} {field}: not an axis of the sweep (its axes: {axes})")]
    NotAnAxis {
        /// `--x` or `--y`.
        flag: &'static str,
        /// The field given.
        field: String,
        /// The sweep's axes, comma-separated.
        axes: String,
    },
    /// `--x` and `--y` name the same axis (a map of one axis against itself is a diagonal).
    #[error("--x and --y both name {field}: a map needs two different axes")]
    SameAxis {
        /// The axis named twice.
        field: String,
    },
    /// The output directory could not be written (the user's `--out`: bad input).
    #[error("cannot write {path}: {detail}")]
    Write {
        /// The file.
        path: String,
        /// The OS error.
        detail: String,
    },
}

impl ReportError {
    /// Bad input when the user's scenario or output directory is at fault, else internal.
    #[must_use]
    pub fn kind(&self) -> ErrorKind {
        match self {
            ReportError::Scenario(_)
            | ReportError::Write { .. }
            | ReportError::SweepDir { .. }
            | ReportError::NotAnAxis { .. }
            | ReportError::SameAxis { .. } => ErrorKind::Input,
            ReportError::Simulate(e) => e.kind(),
            ReportError::Sweep(e) => e.kind(),
            _ => ErrorKind::Internal,
        }
    }
}

impl From<SimulateError> for ReportError {
    fn from(e: SimulateError) -> Self {
        match e {
            SimulateError::Scenario(s) => ReportError::Scenario(s),
            other => ReportError::Simulate(other),
        }
    }
}
