//! Running a prepared scenario end to end: the initial state, the mode's integration, a
//! summary and a time series recorded after every step, and a clear error on divergence.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use crate::error::ErrorKind;
use crate::integrate::{auto, dopri5, implicit, rk4, sparse_bdf, switched, IntegrateError, Stats};
use crate::sim::agents::Agents;
use crate::sim::closed_loop::ClosedLoop;
use crate::sim::layout;
use crate::sim::limits::BLOW_UP;
use crate::sim::link::spec::SpecError;
use crate::sim::link::Links;
use crate::sim::measurement::PositionSensor;
use crate::sim::sampled::SampledLoop;
use crate::sim::scenario::{Integrator, Mode, Prepared, Scenario, ScenarioError};
use crate::sim::series::TimeSeries;
use crate::sim::summary::{Recorder, Summary};
use crate::sim::theorem::{self, LyapunovTracker};
use elsync_gains::number::shortest as short_number;

/// A run that could not be completed.
#[derive(Debug, thiserror::Error)]
pub enum SimulateError {
    /// The scenario is invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The state of a follower became non-finite or exceeded [`BLOW_UP`].
    #[error("simulation diverged at t = {} s: follower `{agent}` has {what}", short_number(*t))]
    Diverged {
        /// Time (s).
        t: f64,
        /// Follower id.
        agent: String,
        /// What was found (a NaN, an infinity or a blow-up, and where).
        what: String,
    },
    /// The adaptive integrator failed.
    #[error("integrator failed: {0}")]
    Integrator(String),
    /// The caller's cancel flag was set (Ctrl-C in Python), seen at this recorded instant.
    #[error("simulation cancelled at t = {} s", short_number(*t))]
    Cancelled {
        /// Time (s).
        t: f64,
    },
}

impl SimulateError {
    /// Bad input (an invalid scenario) or an internal failure (divergence, integrator).
    #[must_use]
    pub fn kind(&self) -> ErrorKind {
        match self {
            SimulateError::Scenario(_) => ErrorKind::Input,
            SimulateError::Diverged { .. }
            | SimulateError::Integrator(_)
            | SimulateError::Cancelled { .. } => ErrorKind::Internal,
        }
    }
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct Run {
    /// The summary.
    pub summary: Summary,
    /// The decimated time series (every `output.csv_interval`).
    pub series: TimeSeries,
    /// Integrator work.
    pub stats: Stats,
    /// The final ODE state (layout: [`crate::sim::layout`]).
    pub final_state: Vec<f64>,
}

/// Checks and runs a scenario (for one run; a sweep prepares once and calls [`run`]).
///
/// # Errors
/// As [`run`], and [`SimulateError::Scenario`] for invalid input.
pub fn run_scenario(scenario: &Scenario) -> Result<Run, SimulateError> {
    run(&scenario.prepare()?)
}

/// Runs a prepared scenario end to end.
///
/// # Errors
/// [`SimulateError::Diverged`] naming time and follower, [`SimulateError::Integrator`].
pub fn run(prepared: &Prepared) -> Result<Run, SimulateError> {
    run_cancellable(prepared, &Arc::new(AtomicBool::new(false)))
}

/// [`run`], stopping with [`SimulateError::Cancelled`] at the first recorded instant after
/// `cancel` is set (by another thread).
///
/// # Errors
/// As [`run`], and [`SimulateError::Cancelled`].
pub fn run_cancellable(
    prepared: &Prepared,
    cancel: &Arc<AtomicBool>,
) -> Result<Run, SimulateError> {
    let (scenario, checked) = (prepared.scenario(), prepared.checked());
    let mut sys = ClosedLoop::new(prepared).cancellable(cancel.clone());
    let mut y = sys.agents.initial_state(prepared);
    let zbar0 = crate::sim::leader::zbar0(
        &scenario.leader.trajectory,
        &checked.leader_model,
        0.0,
        scenario.horizon,
    );
    let theorem = theorem::assess(checked.proof_p.as_ref(), &scenario.gains, zbar0);
    let p = checked
        .proof_p
        .as_ref()
        .map(|pp| pp.p.clone())
        .unwrap_or_default();
    let tracker = LyapunovTracker::new(&theorem, p, checked.network.clone(), scenario.gains.kappa);
    let mut rec = Recorder::new(prepared, tracker);
    let ids = &checked.ids;
    let blocks = sys.agents.blocks;
    // Every recorded instant: stop on divergence first, then the true quantities.
    let mut record = |agents: &Agents, t: f64, y: &[f64], taus: &[[f64; 2]]| {
        let (leader, snapshots) = agents.snapshot(t, y, taus);
        rec.record(t, &leader, &snapshots);
    };
    check_finite(0.0, &y, ids, blocks)?;
    let taus = sys.torques(0.0, &y);
    record(&sys.agents, 0.0, &y, &taus);
    let stats = match scenario.mode {
        Mode::Continuous { integrator } => integrate_continuous(
            &mut sys,
            &mut y,
            scenario.horizon,
            integrator,
            |sys, t, y| {
                check_cancel(t, cancel)?;
                check_finite(t, y, ids, blocks)?;
                let taus = sys.torques(t, y);
                record(&sys.agents, t, y, &taus);
                Ok(())
            },
        )?,
        Mode::Sampled {
            h,
            dt,
            noise_std,
            quantum,
            seed,
        } => {
            let sensor = PositionSensor::new(noise_std, quantum, seed);
            let mut sampled = SampledLoop::new(&sys.agents, &y, sensor);
            if let Some(network) = &scenario.network {
                let invalid = |e: SpecError| ScenarioError::Invalid {
                    field: e.field,
                    problem: e.problem,
                };
                let clocks = match &network.sampling {
                    Some(s) => s.own_clocks(&checked.graph, network.seed, h),
                    None => Ok(None),
                };
                sampled = match clocks.map_err(invalid)? {
                    Some(clocks) => sampled.with_clocks(clocks),
                    None => {
                        sampled.with_links(Links::new(network, &checked.graph, h).map_err(invalid)?)
                    }
                };
            }
            sampled.run(&mut y, scenario.horizon, h, dt, |t, y, taus| {
                check_cancel(t, cancel)?;
                check_finite(t, y, ids, blocks)?;
                record(&sys.agents, t, y, taus);
                Ok::<(), SimulateError>(())
            })?
        }
    };
    let (summary, series) = rec.finish(prepared, stats, theorem);
    Ok(Run {
        summary,
        series,
        stats,
        final_state: y,
    })
}

fn check_cancel(t: f64, cancel: &AtomicBool) -> Result<(), SimulateError> {
    match cancel.load(Ordering::Relaxed) {
        true => Err(SimulateError::Cancelled { t }),
        false => Ok(()),
    }
}

/// The continuous mode with the chosen integrator; `hook` after every step.
///
/// # Errors
/// The hook's error, or [`SimulateError::Integrator`].
pub fn integrate_continuous(
    sys: &mut ClosedLoop,
    y: &mut [f64],
    horizon: f64,
    integrator: Integrator,
    hook: impl FnMut(&mut ClosedLoop, f64, &[f64]) -> Result<(), SimulateError>,
) -> Result<Stats, SimulateError> {
    let result = match integrator {
        Integrator::Rk4 { dt } => rk4::integrate(sys, y, 0.0, horizon, dt, hook),
        Integrator::Dopri5(tol) => dopri5::integrate(sys, y, 0.0, horizon, &tol, hook),
        Integrator::Bdf(tol) => {
            implicit::integrate(sys, y, 0.0, horizon, &tol, implicit::Method::Bdf, hook)
        }
        Integrator::Esdirk34(tol) => {
            implicit::integrate(sys, y, 0.0, horizon, &tol, implicit::Method::Esdirk34, hook)
        }
        Integrator::Dop853Bdf(opts) => switched::integrate(sys, y, 0.0, horizon, &opts, hook),
        Integrator::BdfSparse(tol) => sparse_bdf::integrate(sys, y, 0.0, horizon, &tol, hook),
        Integrator::Auto(tol) => auto::integrate(sys, y, 0.0, horizon, &tol, hook),
    };
    result.map_err(|e| match e {
        IntegrateError::Stopped(e) => e,
        IntegrateError::Cancelled { t } => SimulateError::Cancelled { t },
        other => SimulateError::Integrator(other.to_string()),
    })
}

/// Stops a run whose state is non-finite or beyond [`BLOW_UP`], naming time and follower.
fn check_finite(
    t: f64,
    y: &[f64],
    ids: &[String],
    blocks: layout::Blocks,
) -> Result<(), SimulateError> {
    for (k, v) in y.iter().enumerate() {
        if !v.is_finite() || v.abs() > BLOW_UP {
            let (agent, what) = layout::describe(k, ids, blocks);
            let kind = if v.is_nan() {
                "NaN".to_string()
            } else {
                format!("|value| > {}", short_number(BLOW_UP))
            };
            return Err(SimulateError::Diverged {
                t,
                agent,
                what: format!("{kind} in {what}"),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Times in messages are in the one number format: before, `{t:.6}` wrote 2e-4 as
    /// 0.000200 and a time of 1e-124 as 0.000000, and the integrators' `{t}` wrote 124 digits.
    #[test]
    fn times_in_messages_are_shortest_decimals() {
        let diverged = SimulateError::Diverged {
            t: 2e-4,
            agent: "1".into(),
            what: "NaN in q1".into(),
        };
        assert!(
            diverged.to_string().contains("at t = 0.0002 s:"),
            "{diverged}"
        );
        let cancelled = SimulateError::Cancelled { t: 1e-124 };
        assert_eq!(
            cancelled.to_string(),
            "simulation cancelled at t = 1e-124 s"
        );
        let steps: IntegrateError<std::convert::Infallible> = IntegrateError::TooManySteps {
            max_steps: 10,
            t: 1e-124,
        };
        assert_eq!(
            steps.to_string(),
            "more than 10 steps needed (stopped at t = 1e-124 s)"
        );
    }

    #[test]
    fn a_set_cancel_flag_stops_the_run_at_its_first_step() {
        let prepared = Scenario::default().prepare().unwrap();
        let err = run_cancellable(&prepared, &Arc::new(AtomicBool::new(true))).unwrap_err();
        assert!(
            matches!(err, SimulateError::Cancelled { t } if t > 0.0 && t <= 1e-3),
            "{err:?}"
        );
    }
}
