//! When the search for the best diagonal P stops, what it reports after each iteration, and
//! why it stopped.

use serde::Serialize;

/// When to stop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Stop when (bound − value)/value is at most this.
    pub gap_tolerance: f64,
    /// Stop after this many subproblems whatever the gap (the result is still certified).
    pub max_iterations: usize,
    /// Stop after this much wall time in seconds, so that no default run hangs on a large
    /// graph (the result is still certified). Checked before each iteration against the mean
    /// time of those so far; the first iteration always runs, so a run overshoots by at most
    /// about one iteration plus the start's eigen-solve (measured, `elsync gains --p optimal
    /// --max-seconds 1` on a 10,000-follower random digraph: 1.6 s of CPU, one iteration).
    pub max_seconds: f64,
}

impl Default for Settings {
    /// Relative gap 10⁻⁶, at most 5,000 iterations and 10 s (the time limit is the usual
    /// stop: the ascent at n = 10,000 needs several hundred iterations of ~0.1 s each).
    fn default() -> Self {
        Settings {
            gap_tolerance: 1e-6,
            max_iterations: 5000,
            max_seconds: 10.0,
        }
    }
}

/// The state after one iteration, for progress reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Iterations so far.
    pub iteration: usize,
    /// The best λ_min(Q(p)) so far (at the centre, max p_i = 1).
    pub value: f64,
    /// The best upper bound on f* so far.
    pub bound: f64,
}

impl Progress {
    /// (bound − value)/|value|.
    pub fn gap(&self) -> f64 {
        (self.bound - self.value) / self.value.abs()
    }
}

/// Why the bundle method stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stop {
    /// The relative gap reached the tolerance.
    Gap,
    /// [`Settings::max_iterations`] iterations were made.
    IterationLimit,
    /// [`Settings::max_seconds`] passed.
    TimeLimit,
    /// The subproblem cannot resolve further progress: clarabel failed on it, or the rise
    /// it predicts is below the bundle method's stall threshold (10⁻¹⁰ relative, its own accuracy); the best point and bound
    /// so far are returned.
    Accuracy,
}
