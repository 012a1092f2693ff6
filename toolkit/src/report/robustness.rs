//! The report's robustness margins: for each design, the largest delay, loss rate, sampling
//! jitter and model error at which the scenario still converges, found by a one-parameter sweep, with the
//! curve of the tail error against each. Measured on these runs, not proven.
//!
//! Every run is the report's scenario with the comparison's k_c2 ([`super::designs`]) in the
//! sampled mode (h = dt = [`H`], [`HORIZON`] s): the paper's and the repaired design on the
//! scenario's arms, the heterogeneous design on the arms that differ
//! ([`super::designs::differing_arms`]). One parameter at a time, the others nominal:
//! a constant delay on every edge (leader edges too), a Bernoulli loss on every edge
//! (`docs/network.md`), a sampling jitter J on every follower (`network.sampling`: sample k at
//! k h + U[0, J), the controller advancing its observer over h), a relative error e of every
//! physical parameter of every controller's model (`model_error`).
//!
//! The tail error of a run is the largest over its followers of the error over the last
//! tenth of the horizon: of x for the paper's design (what Theorem 1 promises; its q keeps an
//! offset) and of q for the others. A sampled loop keeps a residual at every level (the
//! tanh law's chattering at the sample rate), so "still converges" is relative: the run
//! finished and its tail error is at most [`TOLERATED`] times the nominal run's. The margin
//! is the largest level up to which every level converges so.

use std::fmt::Write as _;

use serde::Serialize;

use super::convergence_map::REPAIRED;
use super::designs::{self, comparison_kc2, HETEROGENEOUS};
use super::error::ReportError;
use super::figures::{self, colour, Axis, Figure, LineChart, Series, Stroke};
use super::region::Region;
use crate::sim::correction::Design;
use crate::sim::link::spec::{ClockSpec, Delay, Drop, LinkSpec, NetworkSpec, SamplingSpec};
use crate::sim::model_error::{ModelError, ParameterErrors};
use crate::sim::run::{self, Run};
use crate::sim::scenario::{Mode, Prepared, Scenario};

/// The sampling period and plant step (s).
pub const H: f64 = 1e-3;
/// The simulated time of every run (s).
pub const HORIZON: f64 = 10.0;
/// A run converges while its tail error is at most this many times the nominal run's.
pub const TOLERATED: f64 = 2.0;

/// A perturbed parameter and its levels (the first, 0, is the nominal run).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Parameter {
    /// A constant delay on every edge (s).
    Delay,
    /// The probability that a message is lost, on every edge.
    Loss,
    /// The sampling jitter of every follower (s).
    Jitter,
    /// The relative error of every parameter of every controller's model.
    ModelError,
}

impl Parameter {
    /// Every parameter.
    pub const ALL: [Parameter; 4] = [Self::Delay, Self::Loss, Self::ModelError, Self::Jitter];

    /// Its levels.
    #[must_use]
    pub fn levels(self) -> &'static [f64] {
        match self {
            Self::Delay => &[0.0, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05],
            Self::Loss => &[0.0, 0.1, 0.2, 0.4, 0.6, 0.8, 0.9],
            Self::ModelError => &[0.0, 0.0005, 0.001, 0.002, 0.005, 0.01, 0.05, 0.2],
            Self::Jitter => &[0.0, 0.0001, 0.0002, 0.0005, 0.0009],
        }
    }

    /// The quantity and its unit, for an axis and a table.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::Delay => "delay (s)",
            Self::Loss => "loss probability",
            Self::ModelError => "relative model error e",
            Self::Jitter => "sampling jitter (s)",
        }
    }

    fn figure_id(self) -> &'static str {
        match self {
            Self::Delay => "fig-robust-delay",
            Self::Loss => "fig-robust-loss",
            Self::ModelError => "fig-robust-model",
            Self::Jitter => "fig-robust-jitter",
        }
    }

    /// The scenario with this parameter at `level`.
    fn apply(self, s: &mut Scenario, level: f64) {
        let link = match self {
            Self::Delay => LinkSpec {
                delay: Delay::Constant { seconds: level },
                ..LinkSpec::default()
            },
            Self::Loss => LinkSpec {
                drop: Drop::Bernoulli { p: level },
                ..LinkSpec::default()
            },
            Self::Jitter => {
                s.network = Some(NetworkSpec {
                    sampling: Some(SamplingSpec {
                        default: ClockSpec {
                            period: None,
                            jitter: level,
                        },
                        followers: Vec::new(),
                    }),
                    ..NetworkSpec::default()
                });
                return;
            }
            Self::ModelError => {
                let e = Some(level);
                s.model_error = ModelError {
                    default: ParameterErrors {
                        m1: e,
                        m2: e,
                        l1: e,
                        l2: e,
                        lc1: e,
                        lc2: e,
                        j1: e,
                        j2: e,
                    },
                    ..ModelError::default()
                };
                return;
            }
        };
        s.network = Some(NetworkSpec {
            default: link,
            ..NetworkSpec::default()
        });
    }
}

/// One design's curve against one parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Curve {
    /// The design.
    pub design: &'static str,
    /// The parameter.
    pub parameter: Parameter,
    /// The levels.
    pub levels: Vec<f64>,
    /// The tail error at each level (rad); `None` where the run did not finish.
    pub tails: Vec<Option<f64>>,
    /// The largest level up to which every run converges (see the module doc).
    pub margin: f64,
}

/// The designs and the scenarios they run on.
fn cases(base: &Prepared) -> Result<[(&'static str, Design, Prepared); 3], ReportError> {
    let differing = designs::differing_arms(base)?;
    Ok([
        ("paper", Design::Paper, base.clone()),
        ("repaired", REPAIRED, base.clone()),
        ("heterogeneous (arms that differ)", HETEROGENEOUS, differing),
    ])
}

/// The worst tail error of a finished run: of x (`paper`) or q.
fn tail(run: &Run, design: Design) -> f64 {
    let error = match design {
        Design::Paper => "x",
        _ => "position",
    };
    run.summary
        .agents
        .iter()
        .map(|a| a.errors[error].tail_max)
        .fold(0.0, f64::max)
}

/// The margin of the tails at `levels`.
fn margin(levels: &[f64], tails: &[Option<f64>]) -> f64 {
    let nominal = tails[0].unwrap_or(f64::NAN);
    levels
        .iter()
        .zip(tails)
        .take_while(|(_, t)| t.is_some_and(|t| t <= TOLERATED * nominal))
        .last()
        .map_or(0.0, |(l, _)| *l)
}

/// Every design's curve against every parameter (the runs in parallel).
///
/// # Errors
/// [`ReportError`] if a perturbed scenario is invalid (a run that diverges is a point of
/// the curve, not an error).
pub fn run(base: &Prepared, region: &Region) -> Result<Vec<Curve>, ReportError> {
    use rayon::prelude::*;
    let kc2 = comparison_kc2(base, region);
    let mut groups = Vec::new();
    for (name, design, scenario) in cases(base)? {
        for p in Parameter::ALL {
            let runs = p
                .levels()
                .iter()
                .map(|&level| {
                    scenario.vary(|s| {
                        s.design = design;
                        s.gains.kc2 = kc2;
                        s.horizon = HORIZON;
                        s.mode = Mode::Sampled {
                            h: H,
                            dt: H,
                            noise_std: 0.0,
                            quantum: 0.0,
                            seed: 0,
                        };
                        s.output.csv_interval = HORIZON;
                        p.apply(s, level);
                    })
                })
                .collect::<Result<Vec<_>, _>>()?;
            groups.push((name, design, p, runs));
        }
    }
    let flat: Vec<(Design, &Prepared)> = groups
        .iter()
        .flat_map(|(_, d, _, runs)| runs.iter().map(move |r| (*d, r)))
        .collect();
    let tails: Vec<Option<f64>> = flat
        .par_iter()
        .map(|(design, prepared)| run::run(prepared).ok().map(|r| tail(&r, *design)))
        .collect();
    let mut tails = tails.into_iter();
    let curves = groups
        .iter()
        .map(|(design, _, parameter, runs)| {
            let tails: Vec<Option<f64>> = tails.by_ref().take(runs.len()).collect();
            Curve {
                design,
                parameter: *parameter,
                levels: parameter.levels().to_vec(),
                margin: margin(parameter.levels(), &tails),
                tails,
            }
        })
        .collect();
    Ok(curves)
}

/// The curves as CSV: design, parameter, level, tail (empty where the run did not finish).
#[must_use]
pub fn csv(curves: &[Curve]) -> String {
    let mut out = String::from("design,parameter,level,tail\n");
    for c in curves {
        let parameter = serde_json::to_value(c.parameter)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default();
        for (l, t) in c.levels.iter().zip(&c.tails) {
            let t = t.map_or(String::new(), |t| format!("{t:e}"));
            let _ = writeln!(out, "{},{parameter},{l:e},{t}", c.design);
        }
    }
    out
}

/// One figure per parameter: every design's tail error against its levels (log scale).
///
/// # Errors
/// [`ReportError::Figure`] from plotters.
pub fn figures(curves: &[Curve], data: &str) -> Result<Vec<Figure>, ReportError> {
    Parameter::ALL
        .iter()
        .map(|&p| {
            let of_p: Vec<&Curve> = curves.iter().filter(|c| c.parameter == p).collect();
            let series: Vec<Series> = of_p
                .iter()
                .enumerate()
                .map(|(k, c)| Series {
                    label: c.design.into(),
                    points: c
                        .levels
                        .iter()
                        .zip(&c.tails)
                        .filter_map(|(l, t)| t.map(|t| (*l, t)))
                        .collect(),
                    colour: colour(k),
                    stroke: Stroke::Solid,
                })
                .collect();
            let ys = series.iter().flat_map(|s| s.points.iter().map(|p| p.1));
            let (lo, hi) = ys.fold((f64::INFINITY, 0.0f64), |(lo, hi), y| {
                (lo.min(y.max(1e-12)), hi.max(y))
            });
            let levels = p.levels();
            let chart = LineChart {
                title: format!("Tail error against the {}", p.label()),
                x: Axis::linear(p.label(), (levels[0], levels[levels.len() - 1])),
                y: Axis::log("tail error (rad)", (lo.min(hi), hi.max(lo))),
                bands: Vec::new(),
                series,
                markers: Vec::new(),
            };
            Ok(Figure {
                id: p.figure_id(),
                caption: format!(
                    "The tail error of each design against the {} (the other parameters \
nominal; a level whose run did not finish is left out). Measured, not proven.",
                    p.label()
                ),
                svg: figures::render(p.figure_id(), figures::SIZE, |a| {
                    figures::line_chart(a, &chart)
                })?,
                data_file: "robustness.csv".into(),
                data: data.into(),
            })
        })
        .collect()
}

/// How the margins are found, for the page.
pub const HOW: &str = "Each design is run in the sampled mode (h = dt = 1 ms, 10 s, the comparison's k_c2) \
with one parameter perturbed at a time: a constant delay on every edge, a Bernoulli loss on every edge \
(docs/network.md), a sampling jitter J on every follower (sample k at k h + U[0, J) on the follower's own \
seeded stream; the controller does not know its jitter and advances its observer over h, as the exported \
code does), and a relative error e of every physical parameter of every controller's model \
(model_error). The tail error is the largest over the followers of the error over the last tenth of the \
horizon, of x for the paper's design (what Theorem 1 promises; its q keeps an offset) and of q for the \
others. A sampled loop keeps a residual even unperturbed, so a run counts as converging while it finishes \
and its tail error is at most 2 × the nominal run's; the margin is the largest level up to which every level \
converges. The paper's and the repaired design run on the scenario's arms, the heterogeneous design on the \
arms that differ of section 9. Measured, not proven.";

#[cfg(test)]
mod tests {
    use super::*;

    /// The margin stops at the first level beyond 2 × nominal or unfinished, even if a later
    /// one is back within.
    #[test]
    fn the_margin_is_the_last_level_of_the_first_run_within() {
        let levels = [0.0, 1.0, 2.0, 3.0];
        assert_eq!(
            margin(&levels, &[Some(1.0), Some(1.5), Some(3.0), Some(1.0)]),
            1.0
        );
        assert_eq!(
            margin(&levels, &[Some(1.0), None, Some(1.0), Some(1.0)]),
            0.0
        );
        assert_eq!(margin(&levels, &[Some(1.0); 4]), 3.0);
        assert_eq!(margin(&levels, &[None; 4]), 0.0);
    }
}
