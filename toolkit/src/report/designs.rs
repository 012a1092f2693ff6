//! The two designs side by side (issue 16): the report's scenario with gains that satisfy
//! Theorem 1 ([`comparison_kc2`]), simulated for `SweepConfig::comparison_horizon` s (default
//! [`super::sweep::COMPARISON_HORIZON`]) with the paper's design and
//! with the repaired one (`docs/repaired_design.md`: γ `"auto"` of rp-09, saturation 0.5 rad
//! of rp-12), both by DoPri5 (rtol 1e-6, atol 1e-8: the tail errors judged are ~1e-2, four
//! orders above the integration error). Figures of the position, x, z and observer errors
//! and of the torques for both designs; per follower tail errors, fitted decay rates and peak
//! torques; and the outer loop's predicted rate γ·min Re λ(L+B) (rp-07).

use std::fmt::Write as _;

use serde::Serialize;

use super::error::ReportError;
use super::figures::{colour, Figure, Series, Stroke};
use super::region::Region;
use super::series::{self, thinned, time_figure};
use super::sweep::REPAIRED;
use crate::integrate::Tolerances;
use crate::sim::correction::Design;
use crate::sim::run::{self, Run};
use crate::sim::scenario::{Integrator, Mode, OutputSpec, Prepared};
use crate::sim::series::{FollowerSeries, TimeSeries};

/// The position target over the last tenth (rad), the issue's 1e-2 with tanh ε = 0.01.
pub const THRESHOLD: f64 = 1e-2;
/// The issue's k_c2 for the paper's example (its theorem bound is 27.98 with the optimal P).
pub const ISSUE_KC2: f64 = 40.0;

/// k_c2 of the comparison: the scenario's, raised to at least [`ISSUE_KC2`] and to 1.1 × the
/// theorem's bound with the optimal P at the scenario's κ (so that it satisfies the k_c2
/// condition on any graph; on the paper's, 40).
#[must_use]
pub fn comparison_kc2(base: &Prepared, region: &Region) -> f64 {
    let g = base.scenario().gains;
    g.kc2.max(ISSUE_KC2).max(1.1 * region.bound(1, g.kappa))
}

/// One follower's figures of merit in one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FollowerRow {
    /// Follower id.
    pub id: String,
    /// max over the last tenth of ‖q_i − q₀‖ (rad).
    pub position_tail: f64,
    /// max over the last tenth of the design's x error (‖x'_i − x₀‖ for the repaired design).
    pub x_tail: f64,
    /// max over the last tenth of ‖z_i − z₀‖.
    pub z_tail: f64,
    /// max over the last tenth of ‖ẑ_i − z_i‖.
    pub observer_tail: f64,
    /// The summary's fitted decay rate of ‖q_i − q₀‖ (1/s), `None` where it does not decay
    /// exponentially.
    pub position_rate: Option<f64>,
    /// max over t of ‖τ_i‖ (N·m).
    pub peak_torque: f64,
}

/// The comparison's numbers (`designs.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComparisonData {
    /// k_c2 of both runs.
    pub kc2: f64,
    /// Horizon (s).
    pub horizon: f64,
    /// γ of the repaired run.
    pub gamma: f64,
    /// min Re λ(L+B).
    pub min_re_lambda: f64,
    /// γ · min Re λ(L+B) (1/s), the rate (rp-07) predicts for the position error.
    pub predicted_rate: f64,
    /// Per follower, the paper's design.
    pub paper: Vec<FollowerRow>,
    /// Per follower, the repaired design.
    pub repaired: Vec<FollowerRow>,
}

/// Both runs and their numbers.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The paper's design.
    pub paper: Run,
    /// The repaired design.
    pub repaired: Run,
    /// The numbers.
    pub data: ComparisonData,
}

/// Runs both designs on the base scenario's graph, robots, leader and initial state, over
/// `horizon` s.
///
/// # Errors
/// [`ReportError`] if a run or the spectrum fails.
pub fn run(base: &Prepared, region: &Region, horizon: f64) -> Result<Comparison, ReportError> {
    let kc2 = comparison_kc2(base, region);
    let with = |design: Design| {
        base.vary(|s| {
            s.design = design;
            s.gains.kc2 = kc2;
            s.horizon = horizon;
            s.mode = Mode::Continuous {
                integrator: Integrator::Dopri5(Tolerances {
                    rtol: 1e-6,
                    atol: 1e-8,
                    max_steps: 10_000_000,
                }),
            };
            s.output = OutputSpec {
                csv_interval: horizon / series::MAX_POINTS as f64,
                converged_threshold: THRESHOLD,
            };
        })
    };
    let (paper, repaired) = (with(Design::Paper)?, with(REPAIRED)?);
    let gamma = repaired
        .correction()
        .ok_or(ReportError::Figure {
            figure: "fig-designs",
            detail: "the repaired design resolved to no correction".into(),
        })?
        .gamma;
    let matrices = elsync_gains::matrices::GraphMatrices::new(&base.checked().graph);
    let spectrum = elsync_gains::repair::outer_spectrum(&matrices)?;
    let (paper, repaired) = rayon::join(|| run::run(&paper), || run::run(&repaired));
    let (paper, repaired) = (paper?, repaired?);
    let data = ComparisonData {
        kc2,
        horizon,
        gamma,
        min_re_lambda: spectrum.min_re,
        predicted_rate: gamma * spectrum.min_re,
        paper: rows(&paper),
        repaired: rows(&repaired),
    };
    Ok(Comparison {
        paper,
        repaired,
        data,
    })
}

fn rows(r: &Run) -> Vec<FollowerRow> {
    r.summary
        .agents
        .iter()
        .map(|a| FollowerRow {
            id: a.id.clone(),
            position_tail: a.errors["position"].tail_max,
            x_tail: a.errors["x"].tail_max,
            z_tail: a.errors["z"].tail_max,
            observer_tail: a.errors["z_observer"].tail_max,
            position_rate: a.errors["position"].decay_rate,
            peak_torque: a.peak_torque,
        })
        .collect()
}

/// ‖τ_i‖ over time.
fn torque_norm(f: &FollowerSeries) -> Vec<f64> {
    f.tau.values.iter().map(|t| t[0].hypot(t[1])).collect()
}

/// One plotted quantity: (id, title, y label, column, caption).
type Quantity = (
    &'static str,
    &'static str,
    &'static str,
    fn(&FollowerSeries) -> Vec<f64>,
    &'static str,
);

const QUANTITIES: [Quantity; 6] = [
    (
        "fig-designs-position",
        "Position error, both designs",
        "‖q_i − q_0‖ (rad)",
        |f| f.errors[0].values.clone(),
        "‖q_i − q_0‖: the paper's design keeps a constant offset, the repaired design's decays to the tanh layer's floor (~1e-2 rad).",
    ),
    (
        "fig-designs-x",
        "x error, both designs",
        "x error (model units)",
        |f| f.errors[2].values.clone(),
        "‖x_i − x_0‖ for the paper's design; ‖x'_i − x_0‖, x' = x − w (rp-01), for the repaired design (its true x_i ends at x_0 + w_i: w absorbs the path integral's offset).",
    ),
    (
        "fig-designs-z",
        "z error, both designs",
        "‖z_i − z_0‖ (model units)",
        |f| f.errors[3].values.clone(),
        "‖z_i − z_0‖, z = T(q)q̇, from the true states.",
    ),
    (
        "fig-designs-xhat",
        "Observer error in x, both designs",
        "‖x̂_i − x_i‖ (model units)",
        |f| f.errors[4].values.clone(),
        "‖x̂_i − x_i‖: the observer is the paper's in both designs (rp-04), fed the uncorrected x.",
    ),
    (
        "fig-designs-zhat",
        "Observer error in z, both designs",
        "‖ẑ_i − z_i‖ (model units)",
        |f| f.errors[5].values.clone(),
        "‖ẑ_i − z_i‖: its error dynamics are the paper's (ob-05)/(ob-12) in both designs (claim rp-04).",
    ),
    (
        "fig-designs-torque",
        "Torque norms, both designs",
        "‖τ_i‖ (N·m)",
        torque_norm,
        "‖τ_i‖ = ‖u_i + G_i(q_i)‖; the peaks are at t ≈ 0.",
    ),
];

/// The comparison's figures (data: `designs.csv`, `csv`).
///
/// # Errors
/// [`ReportError::Figure`].
pub fn figures(c: &Comparison, csv: &str) -> Result<Vec<Figure>, ReportError> {
    QUANTITIES
        .iter()
        .map(|&(id, title, y_label, column, caption)| {
            let mut curves = Vec::new();
            for (ts, name, stroke) in [
                (&c.paper.series, "paper", Stroke::Dashed),
                (&c.repaired.series, "repaired", Stroke::Solid),
            ] {
                for (i, f) in ts.followers.iter().enumerate() {
                    curves.push(Series {
                        label: format!("follower {}, {name}", f.id),
                        points: thinned(&ts.t.values, &column(f)),
                        colour: colour(i),
                        stroke,
                    });
                }
            }
            let text = series::Text {
                id,
                title,
                y_label,
                caption: format!(
                    "{caption} Paper's design dashed, repaired solid; k_c2 = {}, {} s.",
                    super::figures::num(c.data.kc2),
                    super::figures::num(c.data.horizon)
                ),
            };
            time_figure(&text, true, curves, c.data.horizon, ("designs.csv", csv))
        })
        .collect()
}

/// The plotted quantities of both runs as one long-form CSV: `design,t_s,follower` and the
/// columns of `QUANTITIES` (units in the header).
#[must_use]
pub fn csv(c: &Comparison) -> String {
    let mut out =
        String::from("design,t_s,follower,err_q_rad,err_x,err_z,err_xhat,err_zhat,tau_norm_N_m\n");
    for (name, ts) in [("paper", &c.paper.series), ("repaired", &c.repaired.series)] {
        write_rows(&mut out, name, ts);
    }
    out
}

fn write_rows(out: &mut String, design: &str, ts: &TimeSeries) {
    let columns: Vec<Vec<Vec<f64>>> = ts
        .followers
        .iter()
        .map(|f| QUANTITIES.iter().map(|q| (q.3)(f)).collect())
        .collect();
    for (k, t) in ts.t.values.iter().enumerate() {
        for (f, cols) in ts.followers.iter().zip(&columns) {
            let _ = write!(out, "{design},{t},{}", f.id);
            for col in cols {
                let _ = write!(out, ",{:.6e}", col[k]);
            }
            out.push('\n');
        }
    }
}
