//! The designs side by side: the report's scenario with gains that satisfy Theorem 1
//! ([`comparison_kc2`]), simulated for `SweepConfig::comparison_horizon` s (default
//! [`super::convergence_map::COMPARISON_HORIZON`]) by DoPri5 (rtol 1e-6, atol 1e-8: the tail errors
//! judged are ~1e-2, four orders above the integration error), twice: [`run`] on the
//! scenario's arms with the paper's design and the repaired one (`docs/repaired_design.md`:
//! γ `"auto"` of rp-09, saturation 0.5 rad of rp-12), and [`run_differing_arms`] on arms that
//! differ (each follower's within ±25 % of the scenario's per parameter) with the paper's, the
//! repaired and the heterogeneous design (`docs/heterogeneous_design.md`). Figures of the
//! position, x, z and observer errors and of the torques of the last two designs of each;
//! per follower tail errors, fitted decay rates and peak torques; and the outer loop's
//! predicted rate γ·min Re λ(L+B) (rp-07).

use std::fmt::Write as _;

use serde::Serialize;

use super::convergence_map::REPAIRED;
use super::error::ReportError;
use super::figures::{colour, Figure, Series, Stroke};
use super::region::Region;
use super::run_figures::{self, thinned, time_figure};
use crate::integrate::Tolerances;
use crate::sim::correction::{Auto, Design, GammaSpec, PositionLoop};
use crate::sim::run::{self, Run};
use crate::sim::scenario::{Integrator, Mode, OutputSpec, Prepared};
use crate::sim::series::{FollowerSeries, TimeSeries};

/// The position target over the last tenth (rad), the criterion 1e-2 rad with tanh ε = 0.01.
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

/// The heterogeneous design of the comparison on differing arms: γ and μ `"auto"` (rp-09,
/// hd-08), saturation 0.5 rad (rp-12), no integral term.
pub const HETEROGENEOUS: Design = Design::Heterogeneous {
    gamma: GammaSpec::Auto(Auto::Auto),
    mu: GammaSpec::Auto(Auto::Auto),
    beta: None,
    saturation: Some(0.5),
    ko3: None,
    position_loop: PositionLoop::Graph,
};

/// The spread of the differing arms: each physical parameter of each follower within ±25 %
/// of the scenario's arm.
pub const ARM_SPREAD: f64 = 0.25;
/// The ChaCha8 seed of the differing arms' factors.
pub const ARM_SEED: u64 = 7;

/// One design's rows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignRows {
    /// The design's name (`paper`, `repaired`, `heterogeneous`).
    pub design: &'static str,
    /// Per follower.
    pub followers: Vec<FollowerRow>,
}

/// The comparison's numbers (`designs.json`, `differing-arms.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComparisonData {
    /// The followers' arms: `"the scenario's"` or the differing arms' spread and seed.
    pub arms: String,
    /// k_c2 of every run.
    pub kc2: f64,
    /// Horizon (s).
    pub horizon: f64,
    /// γ of the repaired run.
    pub gamma: f64,
    /// min Re λ(L+B).
    pub min_re_lambda: f64,
    /// γ · min Re λ(L+B) (1/s), the rate (rp-07) predicts for the position error.
    pub predicted_rate: f64,
    /// Per design, in the order run.
    pub designs: Vec<DesignRows>,
}

/// The runs and their numbers.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// (design name, its run), in the order run.
    pub runs: Vec<(&'static str, Run)>,
    /// The numbers.
    pub data: ComparisonData,
}

/// The paper's and the repaired design on the base scenario's graph, robots, leader and
/// initial state, over `horizon` s.
///
/// # Errors
/// [`ReportError`] if a run or the spectrum fails.
pub fn run(base: &Prepared, region: &Region, horizon: f64) -> Result<Comparison, ReportError> {
    let designs = [("paper", Design::Paper), ("repaired", REPAIRED)];
    compare(base, region, horizon, "the scenario's".into(), &designs)
}

/// The paper's, the repaired and the heterogeneous design on the base scenario with every
/// follower's arm drawn within ±[`ARM_SPREAD`] of its arm per parameter (ChaCha8 seed
/// [`ARM_SEED`], followers in graph order), over `horizon` s.
///
/// # Errors
/// [`ReportError`] if the arms, a run or the spectrum fail.
pub fn run_differing_arms(
    base: &Prepared,
    region: &Region,
    horizon: f64,
) -> Result<Comparison, ReportError> {
    let differing = differing_arms(base)?;
    let designs = [
        ("paper", Design::Paper),
        ("repaired", REPAIRED),
        ("heterogeneous", HETEROGENEOUS),
    ];
    let arms = format!(
        "each follower's within ±{} % of the scenario's per parameter (ChaCha8 seed {ARM_SEED})",
        ARM_SPREAD * 100.0
    );
    compare(&differing, region, horizon, arms, &designs)
}

/// The base scenario with every follower's arm drawn within ±[`ARM_SPREAD`] of its arm per
/// parameter (ChaCha8 seed [`ARM_SEED`], followers in graph order).
///
/// # Errors
/// [`ReportError`] if an arm is not a valid one.
pub fn differing_arms(base: &Prepared) -> Result<Prepared, ReportError> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(ARM_SEED);
    let arm = base.scenario().robot;
    let robots = base
        .checked()
        .ids
        .iter()
        .map(|id| {
            let factors =
                std::array::from_fn(|_| rng.random_range(1.0 - ARM_SPREAD..1.0 + ARM_SPREAD));
            (id.clone(), arm.scaled(&factors))
        })
        .collect();
    Ok(base.with_robots(robots)?)
}

/// Each of `designs` on `base` with the comparison's k_c2, horizon, integrator and output.
fn compare(
    base: &Prepared,
    region: &Region,
    horizon: f64,
    arms: String,
    designs: &[(&'static str, Design)],
) -> Result<Comparison, ReportError> {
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
            // The comparison runs continuously: a sampled scenario's network does not apply.
            s.network = None;
            s.output = OutputSpec {
                csv_interval: horizon / run_figures::MAX_POINTS as f64,
                converged_threshold: THRESHOLD,
            };
        })
    };
    let prepared = designs
        .iter()
        .map(|&(name, design)| Ok((name, with(design)?)))
        .collect::<Result<Vec<_>, ReportError>>()?;
    let gamma = prepared
        .iter()
        .find_map(|(_, p)| p.correction())
        .ok_or(ReportError::Figure {
            figure: "fig-designs",
            detail: "no design resolved to a correction".into(),
        })?
        .gamma;
    let matrices = elsync_gains::matrices::GraphMatrices::new(&base.checked().graph);
    let spectrum = elsync_gains::repair::outer_spectrum(&matrices)?;
    use rayon::prelude::*;
    let runs = prepared
        .par_iter()
        .map(|(name, p)| Ok((*name, run::run(p)?)))
        .collect::<Result<Vec<_>, ReportError>>()?;
    let data = ComparisonData {
        arms,
        kc2,
        horizon,
        gamma,
        min_re_lambda: spectrum.min_re,
        predicted_rate: gamma * spectrum.min_re,
        designs: runs
            .iter()
            .map(|(design, r)| DesignRows {
                design,
                followers: rows(r),
            })
            .collect(),
    };
    Ok(Comparison { runs, data })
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

/// One plotted quantity: (ids in the comparison on the scenario's arms and on differing arms,
/// title, y label, column, caption).
type Quantity = (
    [&'static str; 2],
    &'static str,
    &'static str,
    fn(&FollowerSeries) -> Vec<f64>,
    &'static str,
);

const QUANTITIES: [Quantity; 6] = [
    (
        ["fig-designs-position", "fig-arms-position"],
        "Position error",
        "‖q_i − q_0‖ (rad)",
        |f| f.errors[0].values.clone(),
        "‖q_i − q_0‖: the paper's design keeps a constant offset, the repaired design's decays to the tanh layer's floor (~1e-2 rad) on identical arms, the heterogeneous design's on arms that differ.",
    ),
    (
        ["fig-designs-x", "fig-arms-x"],
        "x error",
        "x error (model units)",
        |f| f.errors[2].values.clone(),
        "‖x_i − x_0‖ for the paper's design; ‖x'_i − x_0‖, x' = x − w (rp-01), for the repaired and heterogeneous designs (their true x_i ends at x_0 + w_i: w absorbs the path integral's offset and, for arms that differ, the arms' mismatch).",
    ),
    (
        ["fig-designs-z", "fig-arms-z"],
        "z error",
        "‖z_i − z_0‖ (model units)",
        |f| f.errors[3].values.clone(),
        "‖z_i − z_0‖, z = T(q)q̇, from the true states (for arms that differ z_i ≠ z_0 at q_i = q_0: each arm has its own T).",
    ),
    (
        ["fig-designs-xhat", "fig-arms-xhat"],
        "Observer error in x",
        "‖x̂_i − x_i‖ (model units)",
        |f| f.errors[4].values.clone(),
        "‖x̂_i − x_i‖: the observer is the paper's in every design (rp-04), fed the uncorrected x.",
    ),
    (
        ["fig-designs-zhat", "fig-arms-zhat"],
        "Observer error in z",
        "‖ẑ_i − z_i‖ (model units)",
        |f| f.errors[5].values.clone(),
        "‖ẑ_i − z_i‖: its error dynamics are the paper's (ob-05)/(ob-12) in every design (claim rp-04).",
    ),
    (
        ["fig-designs-torque", "fig-arms-torque"],
        "Torque norms",
        "‖τ_i‖ (N·m)",
        torque_norm,
        "‖τ_i‖ = ‖u_i + G_i(q_i)‖; the peaks are at t ≈ 0.",
    ),
];

/// The comparison's figures of its last two designs (the earlier dashed, the later solid; the
/// table has every design), with the ids of the comparison on the scenario's arms (`which` =
/// 0) or on differing arms (1) (data: `data_file`, `csv`).
///
/// # Errors
/// [`ReportError::Figure`].
pub fn figures(
    c: &Comparison,
    which: usize,
    (data_file, csv): (&str, &str),
) -> Result<Vec<Figure>, ReportError> {
    let plotted = &c.runs[c.runs.len().saturating_sub(2)..];
    let names: Vec<&str> = plotted.iter().map(|(name, _)| *name).collect();
    QUANTITIES
        .iter()
        .map(|&(ids, title, y_label, column, caption)| {
            let mut curves = Vec::new();
            for (k, (name, r)) in plotted.iter().enumerate() {
                let stroke = if k + 1 == plotted.len() {
                    Stroke::Solid
                } else {
                    Stroke::Dashed
                };
                let ts = &r.series;
                for (i, f) in ts.followers.iter().enumerate() {
                    curves.push(Series {
                        label: format!("follower {}, {name}", f.id),
                        points: thinned(&ts.t.values, &column(f)),
                        colour: colour(i),
                        stroke,
                    });
                }
            }
            let text = run_figures::Text {
                id: ids[which],
                title: format!("{title}, {} designs", names.join(" and ")),
                y_label,
                caption: format!(
                    "{caption} {} dashed, {} solid; arms: {}; k_c2 = {}, {} s.",
                    names[0],
                    names[names.len() - 1],
                    c.data.arms,
                    super::figures::num(c.data.kc2),
                    super::figures::num(c.data.horizon)
                ),
            };
            time_figure(&text, true, curves, c.data.horizon, (data_file, csv))
        })
        .collect()
}

/// The plotted quantities of every run as one long-form CSV: `design,t_s,follower` and the
/// columns of `QUANTITIES` (units in the header).
#[must_use]
pub fn csv(c: &Comparison) -> String {
    let mut out =
        String::from("design,t_s,follower,err_q_rad,err_x,err_z,err_xhat,err_zhat,tau_norm_N_m\n");
    for (name, r) in &c.runs {
        write_rows(&mut out, name, &r.series);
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
