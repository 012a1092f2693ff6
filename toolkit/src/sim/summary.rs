//! The summary of a run, from the true plant states: per follower and per error, the final
//! and peak value, the maximum over the last tenth of the horizon, a fitted exponential decay
//! rate where the decay is exponential, and a verdict; the peak torque; and the decimated
//! time series ([`TimeSeries`]).
//!
//! Reading the verdicts: with the errata's x-maps, x_i → x₀ and z_i → z₀ do **not** imply
//! q_i → q₀. x₂ is a function of q₂ alone, so q₂ follows; but x₁ contains the path integral
//! ∫ M₁₁(q₂) dq₁, so once q₂ and q̇ agree, x₁ᵢ − x₁₀ stays constant whatever constant offset
//! q₁ᵢ − q₁₀ the transient left. In the paper's example `position` therefore settles to a
//! non-zero constant (mostly in q₁; see the time series) while `x`, `z` and `velocity` converge (to the
//! tanh/sat residual, or to the chattering level with sign).
//!
//! Each design has its own `x` criterion, the coordinates its law drives to x₀ (recorded in
//! [`Summary::design`]): ‖x_i − x₀‖ for the paper's design; ‖x'_i − x₀‖, x' = x − w (rp-01), for
//! the repaired design, whose true x_i ends at x₀ + w_i (w_i absorbs the path integral's
//! offset, so that q_i → q₀; design doc §2). Every other error is the same quantity in both.

use serde::Serialize;

use crate::integrate::Stats;
use crate::sim::correction::{Design, GammaSpec, PositionLoop};
use crate::sim::scenario::Prepared;
use crate::sim::series::{error_norms, TimeSeries, ERROR_NAMES};
use crate::sim::snapshot::{AgentSnapshot, LeaderState};
use crate::sim::theorem::{LyapunovTracker, TheoremCheck};

/// The fraction of the horizon at its end over which convergence is judged.
pub const TAIL_FRACTION: f64 = 0.1;

/// Errors below this are rounding noise: the decay fit stops there.
const FIT_FLOOR: f64 = 1e-10;

/// Minimum coefficient of determination for a fit of ln e(t) to count as exponential.
const MIN_R2: f64 = 0.9;

/// One error's statistics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ErrorStats {
    /// Value at the end of the horizon.
    pub final_value: f64,
    /// Largest value.
    pub peak: f64,
    /// Largest value over the last [`TAIL_FRACTION`] of the horizon.
    pub tail_max: f64,
    /// λ (1/s) of an exponential fit to the error's upper envelope over the time series' samples,
    /// from the peak until the error first falls below max(1e-10, 10·`tail_max`) (the
    /// rounding floor or the residual it settles to); `None` where the decay is not
    /// exponential or not a decay (see [`fit_decay`]).
    pub decay_rate: Option<f64>,
    /// `tail_max` ≤ the threshold.
    pub converged: bool,
}

/// One follower's summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AgentSummary {
    /// Follower id.
    pub id: String,
    /// ‖q_i − q₀‖ (rad), ‖q̇_i − q̇₀‖ (rad/s), ‖x_i − x₀‖, ‖z_i − z₀‖, ‖x̂_i − x_i‖, ‖ẑ_i − z_i‖,
    /// keyed by [`ERROR_NAMES`].
    pub errors: std::collections::BTreeMap<String, ErrorStats>,
    /// max over t of ‖τ_i(t)‖₂ (N·m).
    pub peak_torque: f64,
}

/// The whole summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Horizon (s).
    pub horizon: f64,
    /// Convergence threshold applied to `tail_max`.
    pub converged_threshold: f64,
    /// Integrator work.
    pub stats: Stats,
    /// Per follower, in graph order.
    pub agents: Vec<AgentSummary>,
    /// Theorem 1: the gains crate's verdict and, when it holds, the V_c check.
    pub theorem: TheoremCheck,
    /// The design the followers ran, with γ resolved.
    pub design: DesignRecord,
}

/// The `x` criterion of the paper's design.
pub const PAPER_X_ERROR: &str = "‖x_i − x_0‖";
/// The `x` criterion of the repaired design.
pub const REPAIRED_X_ERROR: &str = "‖x_i − w_i − x_0‖ (x' of rp-01)";

/// The design of a run as the summary records it: γ resolved (`"auto"` → its value) and the
/// quantity its `x` error measures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum DesignRecord {
    /// The paper's law.
    Paper {
        /// [`PAPER_X_ERROR`].
        x_error: &'static str,
    },
    /// The repaired design (rp-01…rp-04).
    Repaired {
        /// γ of (rp-02) used.
        gamma: f64,
        /// γ was `"auto"` in the scenario (the proposal rp-09).
        gamma_auto: bool,
        /// c of (rp-12) (rad), `None` for none.
        saturation: Option<f64>,
        /// [`REPAIRED_X_ERROR`].
        x_error: &'static str,
    },
    /// The heterogeneous design (hd-01…hd-08).
    Heterogeneous {
        /// γ of (rp-02) used.
        gamma: f64,
        /// γ was `"auto"` in the scenario (rp-09).
        gamma_auto: bool,
        /// μ of the leader observer (hd-02), `None` when it was left out (every controller's
        /// model equals the leader's and no integral term: the repaired design, hd-06).
        mu: Option<f64>,
        /// β of the integral term (rp-10), `None` for none.
        beta: Option<f64>,
        /// c of (rp-12) (rad), `None` for none.
        saturation: Option<f64>,
        /// The leader observer's exosystem states (hd-01), 0 when it was left out.
        exosystem_states: usize,
        /// k_{o,3} of the extended-state observer (hd-09), `None` for none.
        ko3: Option<f64>,
        /// The position loop (hd-12); written only when it is `"local"`.
        #[serde(skip_serializing_if = "PositionLoop::is_graph")]
        position_loop: PositionLoop,
        /// [`REPAIRED_X_ERROR`].
        x_error: &'static str,
    },
}

impl DesignRecord {
    /// The record of a prepared scenario's design.
    #[must_use]
    pub fn of(prepared: &Prepared) -> Self {
        match (prepared.scenario().design, prepared.correction()) {
            (Design::Repaired { gamma, .. }, Some(c)) => Self::Repaired {
                gamma: c.gamma,
                gamma_auto: matches!(gamma, GammaSpec::Auto(_)),
                saturation: c.saturation,
                x_error: REPAIRED_X_ERROR,
            },
            (
                Design::Heterogeneous {
                    gamma,
                    position_loop,
                    ..
                },
                Some(c),
            ) => Self::Heterogeneous {
                gamma: c.gamma,
                gamma_auto: matches!(gamma, GammaSpec::Auto(_)),
                mu: prepared.tracking().map(|t| t.mu),
                beta: c.beta,
                saturation: c.saturation,
                exosystem_states: prepared.tracking().map_or(0, |t| t.exosystem.dim()),
                ko3: prepared.tracking().and_then(|t| t.ko3),
                position_loop,
                x_error: REPAIRED_X_ERROR,
            },
            _ => Self::Paper {
                x_error: PAPER_X_ERROR,
            },
        }
    }
}

#[derive(Debug, Clone, Default)]
struct Track {
    last: f64,
    peak: f64,
    tail_max: f64,
    samples: Vec<(f64, f64)>,
}

/// Accumulates statistics at every step and a time-series row every `csv_interval`.
#[derive(Debug, Clone)]
pub struct Recorder {
    ids: Vec<String>,
    tracks: Vec<[Track; 6]>,
    peak_torque: Vec<f64>,
    tail_start: f64,
    csv_interval: f64,
    horizon: f64,
    next_row: f64,
    series: TimeSeries,
    lyapunov: Option<LyapunovTracker>,
}

impl Recorder {
    /// A recorder for a prepared scenario, with a V_c tracker when the theorem applies.
    #[must_use]
    pub fn new(prepared: &Prepared, lyapunov: Option<LyapunovTracker>) -> Self {
        let (scenario, checked) = (prepared.scenario(), prepared.checked());
        let n = checked.ids.len();
        Self {
            ids: checked.ids.clone(),
            tracks: vec![Default::default(); n],
            peak_torque: vec![0.0; n],
            tail_start: scenario.horizon * (1.0 - TAIL_FRACTION),
            csv_interval: scenario.output.csv_interval,
            horizon: scenario.horizon,
            next_row: 0.0,
            series: TimeSeries::new(
                &checked.ids,
                prepared.correction().is_some(),
                prepared.tracking().is_some(),
            ),
            lyapunov,
        }
    }

    /// Records one instant.
    pub fn record(&mut self, t: f64, leader: &LeaderState, agents: &[AgentSnapshot]) {
        // The series always ends at the horizon, even when it is not a whole number of
        // intervals (a horizon below csv_interval had only the row at t = 0).
        let slack = 1e-9 * self.csv_interval;
        let row = t >= self.next_row - slack || t >= self.horizon - slack;
        if let Some(l) = &mut self.lyapunov {
            l.record(t, leader, agents);
        }
        let errors: Vec<[f64; 6]> = agents.iter().map(|a| error_norms(leader, a)).collect();
        for (i, a) in agents.iter().enumerate() {
            for (track, &e) in self.tracks[i].iter_mut().zip(&errors[i]) {
                track.last = e;
                track.peak = track.peak.max(e);
                if t >= self.tail_start {
                    track.tail_max = track.tail_max.max(e);
                }
                if row {
                    track.samples.push((t, e));
                }
            }
            self.peak_torque[i] = self.peak_torque[i].max(a.tau[0].hypot(a.tau[1]));
        }
        if row {
            self.series.push(t, leader, agents, &errors);
            self.next_row += self.csv_interval
                * ((t - self.next_row) / self.csv_interval + 1.0)
                    .floor()
                    .max(1.0);
        }
    }

    /// The summary and the time series.
    #[must_use]
    pub fn finish(
        self,
        prepared: &Prepared,
        stats: Stats,
        mut theorem: TheoremCheck,
    ) -> (Summary, TimeSeries) {
        let scenario = prepared.scenario();
        theorem.lyapunov = self.lyapunov.as_ref().map(LyapunovTracker::finish);
        let threshold = scenario.output.converged_threshold;
        let agents = self
            .ids
            .iter()
            .zip(&self.tracks)
            .zip(&self.peak_torque)
            .map(|((id, tracks), &peak_torque)| AgentSummary {
                id: id.clone(),
                errors: ERROR_NAMES
                    .iter()
                    .zip(tracks)
                    .map(|(name, tr)| (name.to_string(), stats_of(tr, threshold)))
                    .collect(),
                peak_torque,
            })
            .collect();
        let summary = Summary {
            horizon: scenario.horizon,
            converged_threshold: threshold,
            stats,
            agents,
            theorem,
            design: DesignRecord::of(prepared),
        };
        (summary, self.series)
    }
}

fn stats_of(tr: &Track, threshold: f64) -> ErrorStats {
    ErrorStats {
        final_value: tr.last,
        peak: tr.peak,
        tail_max: tr.tail_max,
        decay_rate: fit_decay(&tr.samples, FIT_FLOOR.max(10.0 * tr.tail_max)),
        converged: tr.tail_max <= threshold,
    }
}

/// λ of a least-squares fit of ln ē = c − λ t, where ē(t) = max_{s ≥ t} e(s) is the upper
/// envelope of the sampled error (so the dips of an oscillating decay do not spoil the fit),
/// from the peak until e first falls below `floor`. `None` unless the error fell by at least
/// a factor 100 from its peak (a decay, not a plateau), the window has ≥ 10 samples, λ > 0
/// and R² ≥ 0.9.
#[must_use]
pub fn fit_decay(samples: &[(f64, f64)], floor: f64) -> Option<f64> {
    let (start, peak) =
        samples
            .iter()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |best, (k, &(_, e))| {
                if e > best.1 {
                    (k, e)
                } else {
                    best
                }
            });
    let last = samples.last()?.1;
    if last.is_nan() || last > peak / 100.0 {
        return None;
    }
    let mut window: Vec<(f64, f64)> = samples[start..]
        .iter()
        .take_while(|(_, e)| *e > floor)
        .copied()
        .collect();
    if window.len() < 10 {
        return None;
    }
    let mut envelope = 0.0_f64;
    for (_, e) in window.iter_mut().rev() {
        envelope = envelope.max(*e);
        *e = envelope.ln();
    }
    let m = window.len() as f64;
    let (mt, ml) = window
        .iter()
        .fold((0.0, 0.0), |(a, b), (t, l)| (a + t / m, b + l / m));
    let (mut stt, mut stl, mut sll) = (0.0, 0.0, 0.0);
    for (t, l) in &window {
        stt += (t - mt) * (t - mt);
        stl += (t - mt) * (l - ml);
        sll += (l - ml) * (l - ml);
    }
    if stt == 0.0 || sll == 0.0 {
        return None;
    }
    let slope = stl / stt;
    let r2 = stl * stl / (stt * sll);
    (slope < 0.0 && r2 >= MIN_R2).then_some(-slope)
}
