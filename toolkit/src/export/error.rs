//! Why a follower cannot be exported, and whose fault it is.

use elsync_gains::number::shortest;

use crate::error::ErrorKind;
use crate::sim::scenario::ScenarioError;

/// Why a follower cannot be exported.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The scenario is invalid (names the field) or unreadable.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// `--follower` names no follower of the graph.
    #[error("--follower `{id}` is not a follower of the scenario's graph (followers: {})", known.join(", "))]
    UnknownFollower {
        /// The id given.
        id: String,
        /// The graph's follower ids.
        known: Vec<String>,
    },
    /// The scenario runs in continuous mode and no sampling period was given.
    #[error(
        "scenario field `mode`: the exported controller runs at samples; the scenario's mode is \
         continuous, so give the sampling period with --h SECONDS (or a sampled mode)"
    )]
    NoPeriod,
    /// `--h` is not a positive number.
    #[error("--h {}: the sampling period must be a positive number of seconds", shortest(*value))]
    BadPeriod {
        /// The value given.
        value: f64,
    },
    /// `--h` is so short that the recorded replay (its samples × h) would be shorter than a
    /// scenario's shortest horizon.
    #[error(
        "--h {}: the sampling period must be at least {} s (its replay of {samples} samples \
         must last the shortest horizon, {} s)",
        shortest(*value), shortest(*least), shortest(crate::sim::limits::MIN_HORIZON)
    )]
    ShortPeriod {
        /// The value given.
        value: f64,
        /// The shortest period.
        least: f64,
        /// The samples of the replay.
        samples: usize,
    },
    /// The recording was asked of a continuous scenario (an internal wiring error).
    #[error("internal: the recorded run is not in the sampled mode")]
    NotSampled,
    /// The recorded run gave a non-finite torque or message.
    #[error("the recorded run diverged at t = {t} s: nothing to export")]
    Diverged {
        /// The sample time (s).
        t: f64,
    },
    /// `FollowerSpec::params` was asked for another in-degree.
    #[error("internal: in-degree {found} asked of a follower with in-degree {expected}")]
    InDegree {
        /// The follower's in-degree.
        expected: usize,
        /// The one asked for.
        found: usize,
    },
    /// `--out` exists and is not an empty directory.
    #[error("--out {}: exists and is not an empty directory ({found})", dir.display())]
    OutNotEmpty {
        /// The directory given.
        dir: std::path::PathBuf,
        /// What is there: a directory with files, a regular file, a FIFO, ...
        found: &'static str,
    },
    /// The crate could not be written into `--out` (the user's path).
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
}

impl ExportError {
    /// Bad input (scenario, follower id, period, `--out`) or an internal failure.
    #[must_use]
    pub fn kind(&self) -> ErrorKind {
        match self {
            Self::Scenario(_)
            | Self::UnknownFollower { .. }
            | Self::NoPeriod
            | Self::BadPeriod { .. }
            | Self::ShortPeriod { .. }
            | Self::OutNotEmpty { .. }
            | Self::Output(_) => ErrorKind::Input,
            Self::NotSampled | Self::Diverged { .. } | Self::InDegree { .. } => ErrorKind::Internal,
        }
    }
}
