//! Every cell's work limit ([`Budget`]): the steps a fixed-step cell needs, known before it
//! runs; an adaptive integrator's `max_steps` capped at the budget; and a watchdog thread
//! that sets a running cell's cancel flag once its seconds are spent, so that no cell can
//! hang a sweep.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

use serde_json::Value;

use super::spec::Budget;
use crate::sim::scenario::{Integrator, Mode, Scenario};

/// The steps of a fixed-step cell (RK4, or the sampled mode's plant steps): horizon / dt;
/// `None` for an adaptive integrator.
#[must_use]
pub fn fixed_steps(s: &Scenario) -> Option<f64> {
    match s.mode {
        Mode::Continuous {
            integrator: Integrator::Rk4 { dt },
        }
        | Mode::Sampled { dt, .. } => Some((s.horizon / dt).ceil()),
        Mode::Continuous { .. } => None,
    }
}

/// Caps the `max_steps` of an adaptive integrator (every kind but `rk4`, a kindless one
/// included) in a scenario's JSON at `steps`, setting it where the integrator has none (an
/// axis that replaces the whole integrator object would otherwise escape the budget). A
/// value that is no step count (−1, 1.5, "10", null) is left for the scenario's check to
/// refuse.
pub fn cap_max_steps(scenario: &mut Value, steps: usize) {
    let Some(Value::Object(integrator)) = scenario.pointer_mut("/mode/integrator") else {
        return;
    };
    if integrator.get("kind").and_then(Value::as_str) == Some("rk4") {
        return;
    }
    let max = integrator
        .entry("max_steps")
        .or_insert_with(|| steps.into());
    if max.as_u64().is_some_and(|m| m > steps as u64) {
        *max = steps.into();
    }
}

/// Whether an integrator's failure `message` is that of a step limit of `steps`, as the
/// integrators word it ([`crate::integrate::IntegrateError::TooManySteps`]).
#[must_use]
pub fn stopped_by_steps(message: &str, steps: usize) -> bool {
    let limit: crate::integrate::IntegrateError<std::convert::Infallible> =
        crate::integrate::IntegrateError::TooManySteps {
            max_steps: steps,
            t: 0.0,
        };
    let text = limit.to_string();
    let prefix = text.split(" (").next().unwrap_or(&text);
    message.starts_with(prefix)
}

/// Whether the watched body is done, and each running cell's deadline and cancel flag.
type Watched = (bool, Vec<(Instant, Arc<AtomicBool>)>);

/// The running cells' deadlines, watched by one thread.
#[derive(Debug, Default)]
pub struct Deadlines {
    running: Mutex<Watched>,
    wake: Condvar,
}

impl Deadlines {
    /// Runs `body` with a watchdog: a flag from [`Deadlines::start`] is set once its
    /// deadline passes, and every flag once `cancel` is set (checked every 50 ms, or a tenth
    /// of the budget if shorter).
    pub fn watch<R>(budget: &Budget, cancel: &AtomicBool, body: impl FnOnce(&Deadlines) -> R) -> R {
        let deadlines = Deadlines::default();
        let tick = Duration::from_secs_f64((budget.seconds / 10.0).min(0.05));
        std::thread::scope(|scope| {
            scope.spawn(|| deadlines.patrol(tick, cancel));
            let result = body(&deadlines);
            deadlines.lock().0 = true;
            deadlines.wake.notify_all();
            result
        })
    }

    /// A cancel flag that is set `seconds` from now.
    pub fn start(&self, seconds: f64) -> Arc<AtomicBool> {
        let flag = Arc::new(AtomicBool::new(false));
        let deadline = Instant::now() + Duration::from_secs_f64(seconds);
        self.lock().1.push((deadline, flag.clone()));
        flag
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Watched> {
        // Every update is one push, one retain or one store: never half-done.
        self.running
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    fn patrol(&self, tick: Duration, cancel: &AtomicBool) {
        let mut state = self.lock();
        while !state.0 {
            let now = Instant::now();
            let cancelled = cancel.load(Ordering::Relaxed);
            // A flag only the watchdog still holds belongs to a finished cell.
            state.1.retain(|(deadline, flag)| {
                if now >= *deadline || cancelled {
                    flag.store(true, Ordering::Relaxed);
                }
                now < *deadline && Arc::strong_count(flag) > 1
            });
            state = self
                .wake
                .wait_timeout(state, tick)
                .unwrap_or_else(std::sync::PoisonError::into_inner)
                .0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn max_steps_is_capped_not_raised() {
        let mut s = json!({"mode": {"integrator": {"kind": "dopri5", "max_steps": 10_000_000}}});
        cap_max_steps(&mut s, 1000);
        assert_eq!(s["mode"]["integrator"]["max_steps"], json!(1000));
        cap_max_steps(&mut s, 5000);
        assert_eq!(s["mode"]["integrator"]["max_steps"], json!(1000));
        let mut rk4 = json!({"mode": {"integrator": {"kind": "rk4", "dt": 0.001}}});
        cap_max_steps(&mut rk4, 10);
        assert_eq!(rk4["mode"]["integrator"].get("max_steps"), None);
    }

    /// An adaptive integrator without `max_steps` (an axis over `mode.integrator` whose
    /// objects leave it out, kindless ones included) gets the budget's; an invalid one stays.
    #[test]
    fn max_steps_is_set_where_an_adaptive_integrator_has_none() {
        for integrator in [
            json!({"kind": "dopri5", "rtol": 1e-6, "atol": 1e-8}),
            json!({"rtol": 1e-6, "atol": 1e-8}),
        ] {
            let mut s = json!({"mode": {"kind": "continuous", "integrator": integrator}});
            cap_max_steps(&mut s, 1000);
            assert_eq!(s["mode"]["integrator"]["max_steps"], json!(1000), "{s}");
        }
        for invalid in [json!(-1), json!(1.5), json!("10"), json!(null), json!(1e30)] {
            let mut s = json!({"mode": {"integrator": {"kind": "bdf", "max_steps": invalid}}});
            cap_max_steps(&mut s, 1000);
            assert_eq!(
                s["mode"]["integrator"]["max_steps"], invalid,
                "kept for the check"
            );
        }
        let mut sampled = json!({"mode": {"kind": "sampled", "h": 0.01, "dt": 0.001}});
        cap_max_steps(&mut sampled, 10);
        assert_eq!(sampled["mode"].get("max_steps"), None);
    }

    #[test]
    fn a_flag_is_set_after_its_deadline_only() {
        let budget = Budget {
            steps: 1,
            seconds: 0.05,
        };
        Deadlines::watch(&budget, &AtomicBool::new(false), |d| {
            let (late, early) = (d.start(0.05), d.start(60.0));
            std::thread::sleep(Duration::from_millis(300));
            assert!(late.load(Ordering::Relaxed));
            assert!(!early.load(Ordering::Relaxed));
        });
    }
}
