//! `elsync gains`: the graph's matrices and the gain conditions of Theorem 1, for Lemma 2's
//! P and the SDP's optimal P, as a table or as JSON (schemas/gains.schema.json). The report
//! itself is [`elsync::gains_report::report`]; this module parses arguments and formats it.

use std::fmt::Write as _;
use std::path::PathBuf;

use elsync::gains_report::{
    self, GainsReport, GainsRequest, GraphInput, Matrices, PBlock, PSelection,
};
use elsync_gains::eigopt::{Method, Progress, Settings, Stop};
use elsync_gains::{Gains, PChoice};

use super::CliError;

/// Arguments of `elsync gains`. Gains default to the paper's Sec. V values.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Graph file: our JSON format or networkx node-link JSON [default: the paper's Fig. 1]
    #[arg(long, value_name = "FILE")]
    graph: Option<PathBuf>,
    /// κ > 1 of eq. (cd-02), or `auto` for the κ minimising the k_c2 bound
    #[arg(long, value_name = "K|auto", default_value = "auto", value_parser = parse_kappa, allow_hyphen_values = true)]
    kappa: Kappa,
    /// k_c1 > 0
    #[arg(
        long,
        value_name = "X",
        default_value_t = Gains::default().kc1,
        allow_hyphen_values = true
    )]
    kc1: f64,
    /// k_c2 > 0, checked against the bound
    #[arg(
        long,
        value_name = "X",
        default_value_t = Gains::default().kc2,
        allow_hyphen_values = true
    )]
    kc2: f64,
    /// k_c3 > 0, checked against z̄₀
    #[arg(
        long,
        value_name = "X",
        default_value_t = Gains::default().kc3,
        allow_hyphen_values = true
    )]
    kc3: f64,
    /// k_o1 > 0 (any positive value satisfies the theorem)
    #[arg(
        long,
        value_name = "X",
        default_value_t = Gains::default().ko1,
        allow_hyphen_values = true
    )]
    ko1: f64,
    /// k_o2 > 0
    #[arg(
        long,
        value_name = "X",
        default_value_t = Gains::default().ko2,
        allow_hyphen_values = true
    )]
    ko2: f64,
    /// z̄₀ = sup_t ‖ż₀(t)‖ of Assumption 1
    #[arg(long, value_name = "X", allow_hyphen_values = true)]
    zbar0: Option<f64>,
    /// Which diagonal P: Lemma 2's, the optimum, or both
    #[arg(long, default_value = "both", value_parser = parse_p)]
    p: PSelection,
    /// Relative gap (bound − value)/value at which the optimal P's search stops
    #[arg(long, value_name = "X", default_value_t = Settings::default().gap_tolerance,
          allow_hyphen_values = true, value_parser = parse_positive)]
    gap: f64,
    /// Wall-time budget in seconds of the optimal P's search (its result is certified
    /// whenever it stops)
    #[arg(long, value_name = "S", default_value_t = Settings::default().max_seconds,
          allow_hyphen_values = true, value_parser = parse_positive)]
    max_seconds: f64,
    /// Print one JSON object (schemas/gains.schema.json) instead of a table
    #[arg(long)]
    json: bool,
}

/// `--kappa`: a number or `auto`.
#[derive(Debug, Clone, Copy)]
enum Kappa {
    Auto,
    Value(f64),
}

fn parse_positive(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(g) if g.is_finite() && g > 0.0 => Ok(g),
        _ => Err(format!("expected a positive number, got `{text}`")),
    }
}

fn parse_kappa(text: &str) -> Result<Kappa, String> {
    match text {
        "auto" => Ok(Kappa::Auto),
        _ => text
            .parse()
            .map(Kappa::Value)
            .map_err(|_| format!("expected a number or `auto`, got `{text}`")),
    }
}

/// `--p`: one of [`PSelection::NAMES`].
fn parse_p(text: &str) -> Result<PSelection, String> {
    PSelection::from_name(text).ok_or_else(|| {
        let names: Vec<&str> = PSelection::NAMES.iter().map(|(n, _)| *n).collect();
        format!("expected one of {}, got `{text}`", names.join(", "))
    })
}

/// Runs `elsync gains`, printing to stdout.
///
/// # Errors
/// [`CliError`] for a bad graph file, bad gains, or a numerical failure.
pub fn run(args: &Args) -> Result<(), CliError> {
    let settings = Settings {
        gap_tolerance: args.gap,
        max_seconds: args.max_seconds,
        ..Settings::default()
    };
    let mut progress = progress_printer();
    let report = gains_report::report_with(&request(args), settings, &mut progress)?;
    progress(&Progress {
        iteration: 0,
        value: f64::NAN,
        bound: f64::NAN,
    });
    let text = match args.json {
        true => {
            serde_json::to_string_pretty(&report).map_err(|e| CliError::Output(e.to_string()))?
        }
        false => super::escape_controls(&table(&report)),
    };
    super::print(&format!("{text}\n"))
}

/// What the report is asked for: the flags, with κ = `auto` resolved.
pub fn request(args: &Args) -> GainsRequest<'_> {
    GainsRequest {
        graph: args
            .graph
            .as_deref()
            .map_or(GraphInput::Paper, GraphInput::File),
        gains: Gains {
            ko1: args.ko1,
            ko2: args.ko2,
            kc1: args.kc1,
            kc2: args.kc2,
            kc3: args.kc3,
            kappa: match args.kappa {
                Kappa::Auto => Gains::default().kappa,
                Kappa::Value(k) => k,
            },
        },
        kappa_auto: matches!(args.kappa, Kappa::Auto),
        zbar0: args.zbar0,
        p: args.p,
    }
}

/// On a terminal, a one-line progress report of the optimal P's search, shown once it runs
/// longer than a second; a call with iteration 0 ends the line.
fn progress_printer() -> impl FnMut(&Progress) {
    use std::io::{IsTerminal, Write};
    let start = std::time::Instant::now();
    let terminal = std::io::stderr().is_terminal();
    let mut shown = false;
    move |p: &Progress| {
        if !terminal || (p.iteration > 0 && start.elapsed().as_secs_f64() < 1.0) {
            return;
        }
        let mut err = std::io::stderr().lock();
        match p.iteration {
            0 if shown => {
                let _ = writeln!(err);
            }
            0 => {}
            _ => {
                shown = true;
                let _ = write!(
                    err,
                    "\roptimal P: iteration {}, λ_min(Q) {:.6e}, bound {:.6e}, gap {:.1e}   ",
                    p.iteration,
                    p.value,
                    p.bound,
                    p.gap()
                );
                let _ = err.flush();
            }
        }
    }
}

/// Formats a number compactly for the table.
fn num(x: f64) -> String {
    format!("{x:.6}")
}

fn nums(xs: &[f64]) -> String {
    const SHOWN: usize = 8;
    let mut s = xs
        .iter()
        .take(SHOWN)
        .map(|x| num(*x))
        .collect::<Vec<_>>()
        .join(", ");
    if xs.len() > SHOWN {
        let _ = write!(s, ", … ({} values)", xs.len());
    }
    format!("({s})")
}

fn opt(x: Option<f64>) -> String {
    x.map_or("—".into(), num)
}

fn yes_no(x: Option<bool>, unknown: &str) -> String {
    match x {
        Some(true) => "yes".into(),
        Some(false) => "NO".into(),
        None => unknown.into(),
    }
}

fn table(report: &GainsReport) -> String {
    let mut out = String::new();
    let g = &report.graph;
    let _ = writeln!(
        out,
        "graph: {} — leader {}, {} followers, {} edges",
        g.source,
        g.leader,
        g.followers.len(),
        g.edges
    );
    let _ = writeln!(
        out,
        "(an edge j → i means i receives j's information: a_ij, or b_i if j is the leader)"
    );
    if let Some(m) = &report.matrices {
        write_matrices(m, &mut out, &g.followers);
    }
    let _ = writeln!(out, "{}", report.m_matrix);
    let _ = writeln!(out, "H = (L+B)^-1 1 = {}", nums(&report.h));
    let _ = writeln!(out, "σ̄(L+B) = {}", num(report.sigma_max));
    let k = &report.kappa;
    let _ = writeln!(
        out,
        "κ = {}{}  (κ minimising g(κ) = 3κ+κ²+κ²/(2(κ−1)): {}; g(κ) = {})",
        num(k.value),
        if k.auto { " [auto]" } else { "" },
        num(k.optimal),
        num(k.g)
    );
    let gs = &report.gains;
    let _ = writeln!(
        out,
        "gains: k_c1 = {}, k_c2 = {}, k_c3 = {}, k_o1 = {}, k_o2 = {}; z̄0 = {}",
        gs.kc1,
        gs.kc2,
        gs.kc3,
        gs.ko1,
        gs.ko2,
        num(report.zbar0)
    );
    for block in &report.p {
        write_block(block, &mut out, gs, report.zbar0);
    }
    if let Some(i) = &report.improvement {
        let _ = writeln!(
            out,
            "\nk_c2 bound: Lemma 2's P {} → optimal P {} ({:.1}% lower)",
            num(i.kc2_bound_lemma2),
            num(i.kc2_bound_optimal),
            100.0 * i.relative_reduction
        );
    }
    let _ = writeln!(out, "\nrate: {}", report.rate_note);
    let r = &report.repair;
    let _ = writeln!(
        out,
        "repaired design: γ = {} (rp-09), predicted rate γ·min Re λ(L+B) = {} 1/s; min Re λ = {}, max |λ| = {}{}",
        num(r.gamma),
        num(r.predicted_rate),
        num(r.min_re_lambda),
        num(r.max_abs_lambda),
        if r.exact { "" } else { " (bounds)" }
    );
    let _ = writeln!(
        out,
        "heterogeneous design: μ = {} (hd-08: 2γ), leader observer rate μ·min Re λ = {} 1/s; β = {} (rp-10: γ·min Re λ/4, for a model error)",
        num(r.mu),
        num(r.leader_observer_rate),
        num(r.beta),
    );
    out.trim_end().to_string()
}

fn write_matrices(m: &Matrices, out: &mut String, ids: &[String]) {
    let _ = writeln!(out, "followers (row order): {}", ids.join(", "));
    let _ = writeln!(out, "L+B =");
    for row in &m.l_plus_b {
        let cells: Vec<String> = row.iter().map(|x| format!("{x:7.3}")).collect();
        let _ = writeln!(out, "  [{} ]", cells.join(""));
    }
    let _ = writeln!(out, "B = diag{}", nums(&m.pinning));
}

fn write_block(block: &PBlock, out: &mut String, gains: &Gains, zbar0: f64) {
    let title = match block.choice {
        PChoice::Lemma2 => "Lemma 2's P = diag(1/h_i)",
        PChoice::Corrected => "corrected P = diag(y_i/h_i), y = (L+B)^-T 1 (Q ≻ 0 always)",
        PChoice::Optimal => "optimal diagonal P (certified optimiser)",
    };
    let _ = writeln!(out, "\n== {title}");
    if block.p_scale != 1.0 {
        let _ = writeln!(
            out,
            "  (P itself under- or overflows at these weights: p, λ̄_P and Q are shown for {:e}·P; the verdict and the bounds are the same)",
            block.p_scale
        );
    }
    if let Some(sdp) = &block.sdp {
        let _ = writeln!(
            out,
            "  {} {} in {} iterations ({} eigen-solver): λ_min(Q) = {}, upper bound {}, gap {:.1e}, ε = {:e}{}",
            match sdp.solve.method {
                Method::InteriorPoint => "interior-point method",
                Method::Bundle => "spectral bundle method",
                Method::Ascent => "L-BFGS ascent",
            },
            match sdp.solve.stop {
                Stop::Gap => "converged",
                Stop::IterationLimit => "stopped at the iteration limit",
                Stop::TimeLimit => "stopped at the time limit",
                Stop::Accuracy => "stopped at the method's accuracy",
            },
            sdp.solve.iterations,
            sdp.solve.eigen_solver,
            num(sdp.solve.value),
            num(sdp.solve.bound),
            sdp.solve.gap,
            sdp.solve.epsilon,
            if sdp.fell_back_to_lemma2 {
                "; worse than Lemma 2's P, which is used instead"
            } else {
                ""
            }
        );
    }
    let rows = [
        ("p_i", nums(&block.p)),
        ("λ̄_P", num(block.lambda_max_p)),
        (
            "λ_min(Q)",
            match block.q_positive_definite {
                true => num(block.lambda_min_q),
                false => format!(
                    "{} — Q is NOT positive definite: no bound from this P",
                    num(block.lambda_min_q)
                ),
            },
        ),
        ("λ_min(Q)/λ̄_P", opt(block.ratio)),
        (
            "spectrum of Q",
            block
                .q_spectrum
                .as_deref()
                .map_or("(not computed for large n)".into(), nums),
        ),
        ("k_c2 bound at this κ", opt(block.kc2_bound)),
        (
            "k_c2 bound at optimal κ",
            opt(block.kc2_bound_at_optimal_kappa),
        ),
        (
            "k_c2 condition",
            block.kc2_margin.map_or("—".into(), |m| {
                let sign = if m > 0.0 { ">" } else { "≤" };
                format!("k_c2 = {} {sign} bound (margin {})", gains.kc2, num(m))
            }),
        ),
        (
            "admissible ϖ",
            match (&block.varpi_interval, block.q_positive_definite) {
                (Some(i), _) => format!("({}, {})", num(i.low), num(i.high)),
                (None, true) => "empty (k_c2 below the bound)".into(),
                (None, false) => "—".into(),
            },
        ),
        ("ϖ maximising ᾱ", opt(block.varpi)),
        (
            "α1, α2, α3, α4",
            block.alphas.map_or("—".into(), |a| {
                nums(&[a.alpha1, a.alpha2, a.alpha3, a.alpha4])
            }),
        ),
        ("ᾱ (V_c decay constant)", opt(block.alpha_bar)),
        (
            "k_c3 condition",
            format!(
                "k_c3 = {} > z̄0 = {}: {}",
                gains.kc3,
                num(zbar0),
                yes_no(Some(block.kc3_satisfied), "")
            ),
        ),
        (
            "theorem satisfied",
            yes_no(
                block.theorem_satisfied,
                "undetermined (k_c3 condition needs z̄0)",
            ),
        ),
    ];
    for (label, value) in rows {
        let _ = writeln!(out, "  {label:<26} {value}");
    }
}
