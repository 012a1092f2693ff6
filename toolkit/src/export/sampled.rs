//! The sampled scenario an export records: the scenario's own sampled mode, or a sampling
//! period given for a continuous one.

use crate::export::error::ExportError;
use crate::sim::scenario::{Mode, Scenario};

/// How many samples of the simulator's run the exported crate's tests replay.
pub const GOLDEN_SAMPLES: usize = 200;

/// The largest plant step of the recorded run of a continuous scenario (s): the paper's rk4
/// step.
const PLANT_STEP: f64 = 1e-4;

/// The scenario whose controllers run every `h` seconds (or, when `h` is `None`, at the
/// period `network.sampling` gives follower `follower`, else as its sampled mode says), for
/// [`GOLDEN_SAMPLES`] samples at most: the run the exported crate replays. A continuous
/// scenario's plant is integrated by RK4 in steps of at most 10⁻⁴ s that divide h. The
/// scenario's `network` is left out of the recorded run (a jitter too: the deployed code
/// advances over its period and does not know its jitter).
///
/// # Errors
/// [`ExportError::NoPeriod`] for a continuous scenario without `h`, [`ExportError::BadPeriod`]
/// for an `h` that is not a positive number, [`ExportError::ShortPeriod`] for one whose
/// replay would be shorter than the shortest horizon.
pub fn sampled_scenario(
    scenario: &Scenario,
    h: Option<f64>,
    follower: &str,
) -> Result<Scenario, ExportError> {
    if let Some(value) = h.filter(|h| !(h.is_finite() && *h > 0.0)) {
        return Err(ExportError::BadPeriod { value });
    }
    let least = crate::sim::limits::MIN_HORIZON / GOLDEN_SAMPLES as f64;
    if let Some(value) = h.filter(|h| *h < least) {
        return Err(ExportError::ShortPeriod {
            value,
            least,
            samples: GOLDEN_SAMPLES,
        });
    }
    let own = scenario
        .network
        .as_ref()
        .and_then(|n| n.sampling.as_ref())
        .and_then(|s| s.period_of(follower));
    let h = h.or(own);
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
        // The replay is of the controller alone, every message delivered at once: the
        // network's delays, losses and switching act between robots, not inside the follower
        // (and its windows and delays are checked against the full horizon by `simulate`).
        network: None,
        ..scenario.clone()
    })
}
