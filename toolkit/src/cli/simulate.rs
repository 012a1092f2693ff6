//! `elsync simulate`: runs a scenario (default: the paper's Section V example) and prints its
//! summary as a table or JSON; with `--out DIR` also writes `DIR/summary.json` and
//! `DIR/timeseries.csv`.

use std::fmt::Write as _;
use std::path::PathBuf;

use elsync::sim::correction::PositionLoop;
use elsync::sim::run::run_scenario;
use elsync::sim::scenario::Scenario;
use elsync::sim::series::ERROR_NAMES;
use elsync::sim::summary::{DesignRecord, Summary};

use super::CliError;

/// Arguments of `elsync simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (schemas/scenario.schema.json) [default: the paper's Section V example]
    #[arg(long, value_name = "FILE")]
    scenario: Option<PathBuf>,
    /// Directory for summary.json and timeseries.csv (created if missing)
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Print the summary as JSON instead of a table
    #[arg(long)]
    json: bool,
}

/// Runs `elsync simulate`.
///
/// # Errors
/// [`CliError::Scenario`] (exit 2) for a bad scenario, [`CliError::Simulation`] (exit 1) for a
/// diverging run, [`CliError::Output`] if the results cannot be written.
pub fn run(args: &Args) -> Result<(), CliError> {
    let scenario = match &args.scenario {
        Some(path) => Scenario::read(path)?,
        None => Scenario::default(),
    };
    if let Some(dir) = &args.out {
        elsync::output::check_writable(dir).map_err(|e| CliError::OutDir {
            dir: dir.clone(),
            message: e.to_string(),
        })?;
    }
    let run = run_scenario(&scenario)?;
    let json =
        serde_json::to_string_pretty(&run.summary).map_err(|e| CliError::Output(e.to_string()))?;
    if let Some(dir) = &args.out {
        let csv = run.series.to_csv();
        let files: [(&str, &[u8]); 2] = [
            ("summary.json", json.as_bytes()),
            ("timeseries.csv", csv.as_bytes()),
        ];
        elsync::output::write_all(dir, &files).map_err(|e| CliError::OutDir {
            dir: dir.clone(),
            message: e.to_string(),
        })?;
    }
    match args.json {
        true => super::print(&format!("{json}\n")),
        false => super::print(&super::escape_controls(&table(&run.summary))),
    }
}

/// The design and its `x` criterion in one line.
fn design_line(d: &DesignRecord) -> String {
    match d {
        DesignRecord::Paper { x_error } => format!("design: the paper's; x error = {x_error}"),
        DesignRecord::Repaired {
            gamma,
            gamma_auto,
            saturation,
            x_error,
        } => format!(
            "design: repaired, gamma = {gamma:.6}{}, saturation {}; x error = {x_error}",
            if *gamma_auto { " (auto)" } else { "" },
            saturation.map_or("none".to_string(), |c| format!("{c} rad")),
        ),
        DesignRecord::Heterogeneous {
            gamma,
            gamma_auto,
            mu,
            beta,
            saturation,
            exosystem_states,
            ko3,
            position_loop,
            x_error,
        } => format!(
            "design: heterogeneous, gamma = {gamma:.6}{}, mu = {}, beta = {}, saturation {}; \
             {}{}{}; x error = {x_error}",
            if *gamma_auto { " (auto)" } else { "" },
            mu.map_or("none".to_string(), |m| format!("{m:.6}")),
            beta.map_or("none".to_string(), |b| format!("{b:.6}")),
            saturation.map_or("none".to_string(), |c| format!("{c} rad")),
            match mu {
                None => "no leader observer (every model equals the leader's: the repaired design)"
                    .to_string(),
                Some(_) => format!("leader observer of {exosystem_states} exosystem states"),
            },
            ko3.map_or(String::new(), |k| format!(
                "; extended-state observer k_o3 = {k}"
            )),
            match position_loop {
                PositionLoop::Graph => "",
                PositionLoop::Local =>
                    "; local position loop (each follower pinned to its own \
                                        estimate of the leader)",
            },
        ),
    }
}

/// The summary as plain text.
fn table(s: &Summary) -> String {
    let mut out = String::new();
    let _ = write!(
        out,
        "horizon {} s, {} steps, {} right-hand-side evaluations",
        s.horizon, s.stats.steps, s.stats.rhs_evaluations
    );
    if s.stats.jacobian_evaluations > 0 {
        let _ = write!(
            out,
            ", {} Jacobians, {} factorisations",
            s.stats.jacobian_evaluations, s.stats.factorisations
        );
    }
    let _ = writeln!(
        out,
        "; converged = max over the last 10% ≤ {:e}",
        s.converged_threshold
    );
    let _ = writeln!(out, "{}", design_line(&s.design));
    for a in &s.agents {
        let _ = writeln!(
            out,
            "\nfollower {} (peak ‖τ‖ = {:.4} N·m)",
            a.id, a.peak_torque
        );
        let _ = writeln!(
            out,
            "  {:<11} {:>11} {:>11} {:>11} {:>10}  verdict",
            "error", "final", "peak", "tail max", "rate 1/s"
        );
        for name in ERROR_NAMES {
            let e = &a.errors[name];
            let rate = e.decay_rate.map_or("-".to_string(), |r| format!("{r:.3}"));
            let verdict = if e.converged {
                "converged"
            } else {
                "NOT converged"
            };
            let _ = writeln!(
                out,
                "  {name:<11} {:>11.3e} {:>11.3e} {:>11.3e} {rate:>10}  {verdict}",
                e.final_value, e.peak, e.tail_max
            );
        }
    }
    let t = &s.theorem;
    let Some(a) = &t.assessment else {
        let _ = writeln!(
            out,
            "\nTheorem 1: no diagonal P with Q ≻ 0 was found for this graph; no bound"
        );
        return out;
    };
    let _ = writeln!(
        out,
        "\nTheorem 1 ({:?} P): k_c2 bound {:.4} (k_c2 margin {:+.4}); z̄0 = {:.6}, k_c3 > z̄0: {}",
        t.p_choice.unwrap_or(elsync_gains::PChoice::Lemma2),
        a.kc2_bound,
        a.kc2_margin,
        t.zbar0,
        a.kc3.satisfied.unwrap_or(false)
    );
    match (a.satisfied, &t.lyapunov) {
        (Some(true), Some(l)) => {
            let _ = writeln!(
                out,
                "  satisfied; V_c from {:.4e} to {:.4e}; (eq_r2_16) violated on {} of {} step intervals (worst excess {:.3e} at t = {:.4} s)",
                l.initial, l.final_value, l.violations, l.intervals, l.worst_excess, l.worst_time
            );
        }
        _ => {
            let _ = writeln!(
                out,
                "  NOT satisfied by these gains: the run above is not covered by the theorem"
            );
        }
    }
    out
}
