//! `elsync export`: one follower's controller as a crate of its own, to build and deploy on
//! the robot. The crate holds the follower crate's source (the code the simulator runs), the
//! follower's constants ([`spec::FollowerSpec`]), an `extern "C"` interface with its header,
//! a README for the integrator, and tests that replay the simulator's first samples
//! ([`record`]) bit for bit, in Rust and from C.
//!
//! [`generate`] is pure and returns the files; [`write`] is the only I/O.

pub mod record;
pub mod render;
pub mod spec;
pub mod write;

use crate::error::ErrorKind;
use crate::sim::scenario::{Mode, Scenario, ScenarioError};

pub use render::generate;
pub use spec::FollowerSpec;
pub use write::write;

/// How many samples of the simulator's run the exported crate's tests replay.
pub const GOLDEN_SAMPLES: usize = 200;

/// The largest plant step of the recorded run of a continuous scenario (s): the paper's rk4
/// step.
const PLANT_STEP: f64 = 1e-4;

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
    #[error("--h {value}: the sampling period must be a positive number of seconds")]
    BadPeriod {
        /// The value given.
        value: f64,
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
    #[error("--out {}: exists and is not an empty directory", dir.display())]
    OutNotEmpty {
        /// The directory given.
        dir: std::path::PathBuf,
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
            | Self::OutNotEmpty { .. }
            | Self::Output(_) => ErrorKind::Input,
            Self::NotSampled | Self::Diverged { .. } | Self::InDegree { .. } => ErrorKind::Internal,
        }
    }
}

/// The scenario whose controllers run every `h` seconds (or as its sampled mode says when `h`
/// is `None`), for [`GOLDEN_SAMPLES`] samples at most: the run the exported crate replays. A
/// continuous scenario's plant is integrated by RK4 in steps of at most 10⁻⁴ s that divide h.
///
/// # Errors
/// [`ExportError::NoPeriod`] for a continuous scenario without `h`, [`ExportError::BadPeriod`]
/// for an `h` that is not a positive number.
pub fn sampled_scenario(scenario: &Scenario, h: Option<f64>) -> Result<Scenario, ExportError> {
    if let Some(value) = h.filter(|h| !(h.is_finite() && *h > 0.0)) {
        return Err(ExportError::BadPeriod { value });
    }
    let (h, dt, noise_std, quantum, seed) = match (scenario.mode, h) {
        (
            Mode::Sampled {
                h: own,
                dt,
                noise_std,
                quantum,
                seed,
            },
            h,
        ) => (h.unwrap_or(own), dt, noise_std, quantum, seed),
        (Mode::Continuous { .. }, Some(h)) => {
            let steps = ((h / PLANT_STEP) - 1e-9).ceil().max(1.0);
            (h, h / steps, 0.0, 0.0, 0)
        }
        (Mode::Continuous { .. }, None) => return Err(ExportError::NoPeriod),
    };
    Ok(Scenario {
        mode: Mode::Sampled {
            h,
            dt,
            noise_std,
            quantum,
            seed,
        },
        horizon: scenario.horizon.min(h * GOLDEN_SAMPLES as f64),
        ..scenario.clone()
    })
}
