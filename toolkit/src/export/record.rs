//! The controllers' inputs and outputs at the first samples of a sampled run: the golden data
//! an exported crate replays.

use crate::export::error::ExportError;
use crate::sim::closed_loop::ClosedLoop;
use crate::sim::measurement::PositionSensor;
use crate::sim::sampled::{SampleRecord, SampledLoop};
use crate::sim::scenario::{Mode, Prepared};

/// Every sample of the run of `prepared` (in the sampled mode) up to its horizon.
///
/// # Errors
/// [`ExportError::NotSampled`] for a continuous scenario, [`ExportError::Diverged`] when a
/// recorded torque or message is not finite.
pub fn record(prepared: &Prepared) -> Result<Vec<SampleRecord>, ExportError> {
    let scenario = prepared.scenario();
    let Mode::Sampled {
        h,
        dt,
        noise_std,
        quantum,
        seed,
    } = scenario.mode
    else {
        return Err(ExportError::NotSampled);
    };
    let sys = ClosedLoop::new(prepared);
    let mut y = sys.agents.initial_state(prepared);
    let sensor = PositionSensor::new(noise_std, quantum, seed);
    let mut sampled = SampledLoop::new(&sys.agents, &y, sensor).recording();
    let never = sampled.run(&mut y, scenario.horizon, h, dt, |_, _, _| {
        Ok::<(), Never>(())
    });
    let Ok(_) = never;
    let records = sampled.records();
    match records.iter().position(|r| !finite(r)) {
        Some(k) => Err(ExportError::Diverged { t: records[k].t }),
        None => Ok(records.to_vec()),
    }
}

/// The hook of an unchecked run cannot fail.
enum Never {}

/// True when every number the controllers gave at the sample is finite.
fn finite(r: &SampleRecord) -> bool {
    r.taus.iter().flatten().all(|v| v.is_finite()) && r.messages.iter().all(|m| m.is_finite())
}
