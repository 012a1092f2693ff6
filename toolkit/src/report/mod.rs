//! `elsync report`: one self-contained HTML page (inline SVG, no JavaScript) with the inputs,
//! the symbolic verification's verdicts, the gains crate's matrices and bounds, plots of the
//! admissible gain region, the closed-loop simulation (the paper's Figs. 2–4 and torques),
//! an empirical convergence map beside the theorem's sufficient region with position maps of
//! both designs, the paper's and the repaired design side by side ([`designs`]), whether
//! the paper's method applies to other arms ([`arms`]) and the designs' measured margins to
//! delay, loss and model error ([`robustness`]); the data behind every figure is written
//! beside the page.
//!
//! The output is deterministic: fixed seeds, no timestamps or paths, floats printed with fixed
//! formats, and the sweep's cells collected in grid order whatever the thread schedule.

pub mod arms;
pub mod convergence_map;
pub mod designs;
pub mod error;
pub mod figures;
pub mod html;
pub mod region;
pub mod robustness;
pub mod run_figures;
pub mod sensitivity;
pub mod sweep_page;
pub mod verdicts;

use std::path::Path;

use elsync_gains::eigopt::Settings;
use elsync_gains::{Extra, GraphAnalysis};

use crate::sim::correction::Design;
use crate::sim::run;
use crate::sim::scenario::{OutputSpec, Scenario};

pub use convergence_map::{SweepConfig, SweepResult};
pub use error::ReportError;

/// The files of a report: `index.html` and the data beside it, as (file name, contents).
#[derive(Debug, Clone)]
pub struct ReportFiles {
    /// File name → contents, in a fixed order.
    pub files: Vec<(String, String)>,
}

impl ReportFiles {
    /// Writes every file into `dir` (created if needed), all or none ([`crate::output`]).
    ///
    /// # Errors
    /// [`ReportError::Write`] naming the file.
    pub fn write(&self, dir: &Path) -> Result<(), ReportError> {
        let files: Vec<(&str, &[u8])> = self
            .files
            .iter()
            .map(|(name, text)| (name.as_str(), text.as_bytes()))
            .collect();
        crate::output::write_all(dir, &files).map_err(|e| ReportError::Write {
            path: e.path.display().to_string(),
            detail: e.source.to_string(),
        })
    }
}

/// Coarsens the scenario's CSV interval to at most [`run_figures::MAX_POINTS`] rows, the points
/// the figures draw (the summary's statistics are taken at every step regardless).
fn plotted(s: &Scenario) -> OutputSpec {
    let interval = s.horizon / run_figures::MAX_POINTS as f64;
    OutputSpec {
        csv_interval: s.output.csv_interval.max(interval),
        ..s.output
    }
}

/// The optimal P's search settings of the report: relative gap 10⁻⁹. The page prints the
/// k_c2 bound (∝ λ̄_P/λ_min(Q)) with 6 decimals (~28 on the paper's graph, so 4·10⁻⁸
/// relative), which the default gap 10⁻⁶ does not resolve (27.975425 instead of clarabel's
/// 27.975421); 10⁻⁹ does, and still stops on the paper's graph in 8 iterations.
fn printed_precision() -> Settings {
    Settings {
        gap_tolerance: 1e-9,
        ..Settings::default()
    }
}

/// What the report computes of a scenario before its maps: the graph's analysis with both
/// P's, the scenario's own run and the admissible region.
struct Basis {
    prepared: crate::sim::scenario::Prepared,
    graph: elsync_gains::Graph,
    analysis: GraphAnalysis,
    run: run::Run,
    region: region::Region,
}

fn basis(scenario: &Scenario) -> Result<Basis, ReportError> {
    let prepared = scenario.prepare()?;
    let graph = prepared.checked().graph.clone();
    let optimal_with = |corrected| {
        let extra = Extra {
            corrected,
            optimal: true,
        };
        GraphAnalysis::with_progress(&graph, extra, printed_precision(), &mut |_| {})
    };
    let mut analysis = optimal_with(false)?;
    if analysis.lemma2.constants.is_none() {
        // Lemma 2's P gives no bound for this graph: the corrected P (Q ≻ 0 always) does.
        analysis = optimal_with(true)?;
    }
    let run = run::run(&prepared.with_output(plotted(prepared.scenario()))?)?;
    let region = region::Region::new(&analysis, scenario, run.summary.theorem.zbar0)?;
    Ok(Basis {
        prepared,
        graph,
        analysis,
        run,
        region,
    })
}

/// The sweep spec of the report's convergence map of `design` for `scenario`
/// ([`convergence_map::spec`]): `elsync sweep` on it runs exactly the map's runs.
///
/// # Errors
/// [`ReportError`] naming what failed.
pub fn map_spec(
    scenario: &Scenario,
    config: &SweepConfig,
    design: Design,
) -> Result<crate::sweep::spec::SweepSpec, ReportError> {
    convergence_map::spec(scenario, config, &basis(scenario)?.region, design)
}

/// Builds the report of `scenario`; `on_run` is called once per finished run of either
/// convergence map ([`convergence_map::total_runs`] in all, for a progress bar).
///
/// # Errors
/// [`ReportError`] naming what failed.
pub fn generate(
    scenario: &Scenario,
    sweep: &SweepConfig,
    on_run: impl Fn() + Sync,
) -> Result<ReportFiles, ReportError> {
    let Basis {
        prepared,
        graph,
        analysis,
        run,
        region,
    } = basis(scenario)?;
    let comparison = designs::run(&prepared, &region, sweep.comparison_horizon)?;
    let differing_arms = designs::run_differing_arms(&prepared, &region, sweep.comparison_horizon)?;
    let robustness = robustness::run(&prepared, &region)?;
    let repaired_sweep =
        convergence_map::run(scenario, sweep, &region, convergence_map::REPAIRED, &on_run)?;
    let heterogeneous_sweep = convergence_map::run(
        designs::differing_arms(&prepared)?.scenario(),
        sweep,
        &region,
        designs::HETEROGENEOUS,
        &on_run,
    )?;
    let sweep = convergence_map::run(scenario, sweep, &region, Design::Paper, &on_run)?;
    let inputs = html::Inputs {
        scenario,
        graph,
        analysis,
        run,
        sweep,
        repaired_sweep,
        heterogeneous_sweep,
        comparison,
        differing_arms,
        robustness,
    };
    Ok(ReportFiles {
        files: html::page(&inputs, &region)?,
    })
}

/// The page of the finished sweep in `dir` (`elsync report --sweep DIR`, [`sweep_page`]):
/// maps over the axes `x` × `y` and a marginal plot per axis.
///
/// # Errors
/// [`ReportError::SweepDir`] if `dir` is not a finished sweep's output,
/// [`ReportError::NotAnAxis`] for an `x` or `y` that is not one of its axes.
pub fn sweep_report(
    dir: &Path,
    x: Option<&str>,
    y: Option<&str>,
) -> Result<ReportFiles, ReportError> {
    Ok(ReportFiles {
        files: sweep_page::page(dir, x, y)?,
    })
}
