//! The empirical convergence map: the scenario re-simulated on a grid of (k_c2, κ) with
//! several seeded initial conditions per cell. The map is one instance of a general sweep
//! ([`spec`], committed for the paper's scenario as `examples/sweeps/convergence_map.json`),
//! run by the sweep's batch runner ([`crate::sweep::batch`], cells in parallel with rayon).
//!
//! Convergence criterion (what Theorem 1 promises, s → 0 and x_r → 0, i.e. x_i → x_0 and
//! z_i → z_0): a run converges when it completes without divergence and, for every follower,
//! max ‖x_i − x_0‖ and max ‖z_i − z_0‖ over the last tenth of the horizon are both at most
//! [`SweepConfig::threshold`]. A cell is coloured by how many of its initial conditions
//! converge. The position error q_i − q_0 is recorded too but not part of the criterion,
//! because x_1 is a path integral (errata's eq. (15)): x_i = x_0 does not imply q_i = q_0.
//!
//! Integrator: `"auto"` ([`crate::integrate::auto`]) with rtol 1e-6, atol 1e-8: Dormand–Prince
//! 5(4) while a run is not stiff, the BDF once DoPri5's steps are held by stability (k_c3/ε =
//! 300 with tanh switching once the sliding variables are in their boundary layer, and high
//! k_c2). The step size adapts to each cell, so no cell is misjudged by a fixed step that is
//! unstable for it; the tolerance is four orders below the threshold. On the 1,600 runs of
//! the paper's map this cuts the CPU time of DoPri5 alone by about a third (53–60 s against
//! 81 s, `scripts/convergence-map-sweep --jobs 2`, 2026-12-17) and changes one verdict of
//! 1,600, a run whose tail error is at the threshold (0.0110 with DoPri5, 0.0097 with auto).
//! Horizon 10 s by default: long enough for the paper's example to settle below 1e-2 in x and
//! z (its errors there are about 1e-3), short enough for the time budget.
//!
//! Position convergence ([`Criterion::Position`]): every follower's largest
//! ‖q_i − q_0‖ over the last tenth at most the threshold. It is counted for the paper's design
//! on the same runs, and for the repaired design ([`crate::sim::correction`], γ `"auto"`,
//! saturation 0.5 rad) on a coarser grid of its own: half the cells per axis
//! ([`repaired_size`]), a quarter of the runs, to keep the report's time.

use std::path::Path;

use serde::Serialize;

use super::error::ReportError;
use super::region::{Region, KAPPA_RANGE};
use crate::integrate::Tolerances;
use crate::sim::correction::{Auto, Design, GammaSpec};
use crate::sim::scenario::{Initial, Integrator, Mode, OutputSpec, Scenario};
use crate::sweep::batch::run_cells;
use crate::sweep::expand::Expansion;
use crate::sweep::row::{Datum, Row, STATUS};
use crate::sweep::spec::{Axis, Budget, Sampling, SweepSpec};
use crate::sweep::SweepError;

/// The criterion in words, for the page.
pub const CRITERION: &str = "Each cell re-simulates the scenario with that (k_c2, κ) and the other gains \
unchanged, for several seeded random initial conditions x_i(0) = scale·U[−1, 1]² (the scenario's scale, 3 if its \
initial state is explicit; seeds 1, 2, …), over a shorter \
horizon with an adaptive integrator (rtol 1e-6, atol 1e-8): Dormand–Prince 5(4), handing over to the BDF once the \
run is stiff. A run converges when it completes \
without divergence and, for every follower, the largest ‖x_i − x_0‖ and ‖z_i − z_0‖ over the last tenth of the \
horizon are at most the threshold — what Theorem 1 promises (s → 0, x_r → 0). The joint position error is recorded \
in sweep.json but is not part of the criterion (x₁ is a path integral, so x_i = x_0 does not force q_i = q_0).";

/// The position criterion in words, for the page.
pub const POSITION_CRITERION: &str = "Position convergence: a run counts when it completes without divergence and, for every follower, the largest ‖q_i − q_0‖ over the last tenth of the horizon is at most the same threshold. For the paper's design it is read off the runs of the map above; the repaired design (γ = \"auto\", saturation 0.5 rad) is run on a coarser grid, half the cells per axis over the same ranges (a quarter of the runs, to keep the report's time), with the same seeds, horizon and integrator; so is the heterogeneous design (γ, μ \"auto\", saturation 0.5 rad) on the arms of the comparison of arms that differ (each parameter of each follower within ±25 % of the scenario's arm).";

/// What a cell's colour counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Criterion {
    /// x and z, what Theorem 1 promises ([`RunOutcome::converged`]).
    Theorem,
    /// The joint positions q ([`RunOutcome::position_converged`]).
    Position,
}

/// The design the repaired map runs: γ `"auto"` (rp-09), saturation 0.5 rad (rp-12).
pub const REPAIRED: Design = Design::Repaired {
    gamma: GammaSpec::Auto(Auto::Auto),
    saturation: Some(0.5),
};

/// Cells per axis of the repaired design's map: half the paper's, rounded up.
#[must_use]
pub fn repaired_size(config: &SweepConfig) -> usize {
    config.size.div_ceil(2)
}

/// Runs of the three maps (for a progress bar): the paper's, and the repaired and the
/// heterogeneous design's on the coarser grid.
#[must_use]
pub fn total_runs(config: &SweepConfig) -> u64 {
    let (a, b) = (config.size as u64, repaired_size(config) as u64);
    (a * a + 2 * b * b) * config.initial_conditions
}

/// The grid and the criterion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SweepConfig {
    /// Cells per axis (k_c2 log-spaced, κ linear).
    pub size: usize,
    /// Seeded initial conditions per cell: seeds 1..=n of the scenario's random x_i(0)
    /// (seed 1 is the scenario's own when it is random).
    pub initial_conditions: u64,
    /// Simulated time per run (s).
    pub horizon: f64,
    /// Convergence threshold on ‖x_i − x_0‖ and ‖z_i − z_0‖ over the last tenth.
    pub threshold: f64,
    /// Horizon (s) of the report's two-design comparison (the report's section 8),
    /// default [`COMPARISON_HORIZON`]; not a sweep setting (not in sweep.json),
    /// carried here as the report's one settings struct.
    #[serde(skip)]
    pub comparison_horizon: f64,
}

/// Simulated time (s) of both runs of the report's two-design comparison by default: the
/// issue's 30 s.
pub const COMPARISON_HORIZON: f64 = 30.0;

impl Default for SweepConfig {
    fn default() -> Self {
        SweepConfig {
            size: 20,
            initial_conditions: 4,
            horizon: 10.0,
            threshold: 1e-2,
            comparison_horizon: COMPARISON_HORIZON,
        }
    }
}

/// One run's outcome.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunOutcome {
    /// Seed of x_i(0).
    pub seed: u64,
    /// Criterion met.
    pub converged: bool,
    /// The run diverged (counts as not converged).
    pub diverged: bool,
    /// Worst tail max of ‖x_i − x_0‖ and ‖z_i − z_0‖ over followers (absent if diverged).
    pub worst_tail: Option<f64>,
    /// Worst tail max of ‖q_i − q_0‖ (rad).
    pub worst_position_tail: Option<f64>,
    /// `worst_position_tail` ≤ the threshold ([`Criterion::Position`]).
    pub position_converged: bool,
}

/// One cell.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cell {
    /// k_c2 (1/s).
    pub kc2: f64,
    /// κ.
    pub kappa: f64,
    /// Inside the theorem's sufficient region (optimal P, with k_c3 > z̄₀).
    pub guaranteed: bool,
    /// Its runs.
    pub runs: Vec<RunOutcome>,
}

impl Cell {
    /// How many runs converged (x and z, [`Criterion::Theorem`]).
    #[must_use]
    pub fn converged(&self) -> usize {
        self.count(Criterion::Theorem)
    }

    /// How many runs meet `criterion`.
    #[must_use]
    pub fn count(&self, criterion: Criterion) -> usize {
        self.runs
            .iter()
            .filter(|r| match criterion {
                Criterion::Theorem => r.converged,
                Criterion::Position => r.position_converged,
            })
            .count()
    }
}

/// The whole map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepResult {
    /// The configuration.
    pub config: SweepConfig,
    /// The design every run used.
    pub design: Design,
    /// k_c2 values (cell centres, log-spaced).
    pub kc2: Vec<f64>,
    /// κ values (cell centres).
    pub kappa: Vec<f64>,
    /// Cells, κ-major (all k_c2 of the first κ, then the next κ).
    pub cells: Vec<Cell>,
}

/// The k_c2 range of the map: from 1/4 to 1.25 × Lemma 2's bound at the largest κ, so the
/// whole boundary of both sufficient regions is inside it.
#[must_use]
pub fn kc2_range(region: &Region) -> (f64, f64) {
    (0.25, 1.25 * region.bound(0, KAPPA_RANGE.1))
}

/// Centres of `n` equal cells tiling `range`.
fn cell_centres(range: (f64, f64), n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| range.0 + (range.1 - range.0) * (i as f64 + 0.5) / n as f64)
        .collect()
}

/// k_c2 cell centres: equal cells in log k_c2 over [`kc2_range`].
fn kc2_axis(region: &Region, n: usize) -> Vec<f64> {
    let (lo, hi) = kc2_range(region);
    cell_centres((lo.ln(), hi.ln()), n)
        .into_iter()
        .map(f64::exp)
        .collect()
}

/// Runs the map of `design` (the paper's on `config.size` cells per axis, the repaired on
/// [`repaired_size`]) as the general sweep [`spec`] of `base` through the sweep's batch
/// runner (cells in parallel, rayon); `on_run` after each finished run.
///
/// # Errors
/// [`ReportError::Sweep`] if a cell's scenario is invalid (only if the base one is).
pub fn run(
    base: &Scenario,
    config: &SweepConfig,
    region: &Region,
    design: Design,
    on_run: impl Fn() + Sync,
) -> Result<SweepResult, ReportError> {
    let spec = spec(base, config, region, design)?;
    let [kappa, kc2] = [0, 1].map(|a| axis_values(&spec, a));
    let expansion = Expansion::new(spec, Path::new("(convergence map)"))?;
    let rows = run_cells(&expansion, 0..expansion.len(), on_run)?;
    let n = config.initial_conditions as usize;
    let cells = rows
        .chunks(n)
        .enumerate()
        .map(|(k, runs)| {
            let (c, kappa) = (kc2[k % kc2.len()], kappa[k / kc2.len()]);
            Cell {
                kc2: c,
                kappa,
                guaranteed: region.guaranteed(kappa, c),
                runs: runs.iter().map(|r| outcome(r, config.threshold)).collect(),
            }
        })
        .collect();
    Ok(SweepResult {
        config: *config,
        design,
        kc2,
        kappa,
        cells,
    })
}

/// The numbers of axis `a` of a map's [`spec`].
fn axis_values(spec: &SweepSpec, a: usize) -> Vec<f64> {
    spec.axes[a]
        .values
        .iter()
        .flatten()
        .filter_map(serde_json::Value::as_f64)
        .collect()
}

/// The map as a general sweep (`elsync sweep`, `schemas/sweep.schema.json`): the base
/// scenario with the map's design, horizon, integrator, output and random x_i(0) (seed 1),
/// and three axes on a grid — `gains.kappa` (the κ cell centres, slowest), `gains.kc2`
/// (the k_c2 cell centres) and `initial.seed` (1..=n, fastest) — so cell k of the sweep is
/// run (k mod n) of map cell ⌊k/n⌋ in [`SweepResult::cells`]' order.
///
/// # Errors
/// [`ReportError::Sweep`] if the scenario cannot be written as JSON (never for a checked
/// one).
pub fn spec(
    base: &Scenario,
    config: &SweepConfig,
    region: &Region,
    design: Design,
) -> Result<SweepSpec, ReportError> {
    let size = match design {
        Design::Paper => config.size,
        Design::Repaired { .. } | Design::Heterogeneous { .. } => repaired_size(config),
    };
    let mut scenario = base.clone();
    let gains = (scenario.gains.kc2, scenario.gains.kappa);
    cell_scenario(&mut scenario, config, design, gains, 1);
    let values = |v: Vec<f64>| -> Option<Vec<serde_json::Value>> {
        Some(v.into_iter().map(serde_json::Value::from).collect())
    };
    let axis = |path: &str, values: Option<Vec<serde_json::Value>>| Axis {
        path: path.into(),
        values,
        range: None,
        family: None,
    };
    Ok(SweepSpec {
        base: serde_json::to_value(&scenario)
            .map_err(|e| SweepError::Internal(format!("the map's base scenario: {e}")))?,
        axes: vec![
            axis("gains.kappa", values(cell_centres(KAPPA_RANGE, size))),
            axis("gains.kc2", values(kc2_axis(region, size))),
            axis(
                "initial.seed",
                Some((1..=config.initial_conditions).map(Into::into).collect()),
            ),
        ],
        sampling: Sampling::Grid,
        seed: 0,
        per_cell_seeds: false,
        budget: Budget::default(),
    })
}

/// The scenario of one run: the base with `design` and (k_c2, κ), the sweep's horizon and
/// integrator, and random x_i(0) with `seed` (the base's scale, or the paper's 3 if the base
/// is explicit).
fn cell_scenario(
    s: &mut Scenario,
    config: &SweepConfig,
    design: Design,
    (kc2, kappa): (f64, f64),
    seed: u64,
) {
    s.design = design;
    s.gains.kc2 = kc2;
    s.gains.kappa = kappa;
    s.horizon = config.horizon;
    s.mode = Mode::Continuous {
        integrator: Integrator::Auto(Tolerances {
            rtol: 1e-6,
            atol: 1e-8,
            max_steps: 2_000_000,
        }),
    };
    // The map runs continuously: a sampled scenario's network does not apply.
    s.network = None;
    s.initial = match s.initial {
        Initial::RandomX { scale, .. } => Initial::RandomX { scale, seed },
        Initial::Explicit { .. } => Initial::RandomX { scale: 3.0, seed },
    };
    s.output = OutputSpec {
        csv_interval: config.horizon,
        converged_threshold: config.threshold,
    };
}

/// A run's outcome from its sweep row: a run that diverged or whose integrator failed
/// (status `diverged` or `failed`) has none of the summary's columns and converges by
/// neither criterion.
fn outcome(row: &Row, threshold: f64) -> RunOutcome {
    let seed = row
        .columns
        .iter()
        .find_map(|(name, d)| match (name.as_str(), d) {
            ("param.initial.seed", Datum::Int(s)) => u64::try_from(*s).ok(),
            _ => None,
        });
    let worst = |names: &[&str]| {
        row.columns
            .iter()
            .filter(|(c, _)| {
                c.starts_with("agents.")
                    && names
                        .iter()
                        .any(|n| c.ends_with(&format!(".errors.{n}.tail_max")))
            })
            .map(|(_, d)| match d {
                Datum::Float(x) => *x,
                _ => f64::NAN,
            })
            .fold(0.0, f64::max)
    };
    let finished = row
        .columns
        .iter()
        .any(|(c, d)| c == STATUS && *d == Datum::Text("ok".into()));
    let (tail, position) = (worst(&["x", "z"]), worst(&["position"]));
    RunOutcome {
        seed: seed.unwrap_or(0),
        converged: finished && tail <= threshold,
        diverged: !finished,
        worst_tail: finished.then_some(tail),
        worst_position_tail: finished.then_some(position),
        position_converged: finished && position <= threshold,
    }
}
