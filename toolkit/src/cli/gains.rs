//! `elsync gains`: the graph's matrices and the gain conditions of Theorem 1, for Lemma 2's
//! P and the SDP's optimal P, as a table or as JSON (schemas/gains.schema.json).

use std::fmt::Write as _;
use std::path::PathBuf;

use elsync_gains::analysis::SdpReport;
use elsync_gains::bounds::{self, check_kappa};
use elsync_gains::error::GainError;
use elsync_gains::sdp::SDP_LIMIT;
use elsync_gains::{
    assess, Alphas, Assessment, Gains, Graph, GraphAnalysis, GraphFile, PAnalysis, PChoice,
    Topology, RATE_NOTE,
};
use serde::Serialize;

use super::CliError;

/// Graphs up to this many followers have their matrices printed.
const MATRIX_PRINT_LIMIT: usize = 12;

/// Version tag of the JSON output; bump on any incompatible change of the schema.
const SCHEMA: &str = "elsync-gains/1";

/// Arguments of `elsync gains`. Gains default to the paper's Sec. V values.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Graph file: our JSON format or networkx node-link JSON [default: the paper's Fig. 1]
    #[arg(long, value_name = "FILE")]
    graph: Option<PathBuf>,
    /// κ > 1 of eq. (cd-02), or `auto` for the κ minimising the k_c2 bound
    #[arg(long, value_name = "K|auto", default_value = "auto", value_parser = parse_kappa)]
    kappa: Kappa,
    /// k_c1 > 0
    #[arg(
        long,
        value_name = "X",
        default_value_t = 5.0,
        allow_negative_numbers = true
    )]
    kc1: f64,
    /// k_c2 > 0, checked against the bound
    #[arg(
        long,
        value_name = "X",
        default_value_t = 6.0,
        allow_negative_numbers = true
    )]
    kc2: f64,
    /// k_c3 > 0, checked against z̄₀
    #[arg(
        long,
        value_name = "X",
        default_value_t = 3.0,
        allow_negative_numbers = true
    )]
    kc3: f64,
    /// k_o1 > 0 (any positive value satisfies the theorem)
    #[arg(
        long,
        value_name = "X",
        default_value_t = 3.0,
        allow_negative_numbers = true
    )]
    ko1: f64,
    /// k_o2 > 0
    #[arg(
        long,
        value_name = "X",
        default_value_t = 5.0,
        allow_negative_numbers = true
    )]
    ko2: f64,
    /// z̄₀ = sup_t ‖ż₀(t)‖ of Assumption 1
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    zbar0: Option<f64>,
    /// Which diagonal P: Lemma 2's, the SDP's optimum, or both
    #[arg(long, value_enum, default_value_t = PArg::Both)]
    p: PArg,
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

fn parse_kappa(text: &str) -> Result<Kappa, String> {
    match text {
        "auto" => Ok(Kappa::Auto),
        _ => text
            .parse()
            .map(Kappa::Value)
            .map_err(|_| format!("expected a number or `auto`, got `{text}`")),
    }
}

/// `--p`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum PArg {
    Lemma2,
    Optimal,
    Both,
}

/// Runs `elsync gains`, printing to stdout.
///
/// # Errors
/// [`CliError`] for a bad graph file, bad gains, or a numerical failure.
pub fn run(args: &Args) -> Result<(), CliError> {
    let gains = gains_from(args)?;
    let zbar0 = zbar0_from(args)?;
    let (source, topology) = load(args)?;
    let graph = topology.validate().map_err(|error| CliError::Topology {
        source_name: source.clone(),
        error,
    })?;
    if args.p != PArg::Lemma2 && graph.len() > SDP_LIMIT {
        return Err(CliError::Unsupported(format!(
            "the SDP for the optimal P is limited to {SDP_LIMIT} followers (this graph has {}); \
             use --p lemma2",
            graph.len()
        )));
    }
    let analysis = GraphAnalysis::new(&graph, args.p != PArg::Lemma2)?;
    let report = Report::new(&source, &graph, &analysis, &gains, zbar0, args);
    let text = match args.json {
        true => {
            serde_json::to_string_pretty(&report).map_err(|e| CliError::Output(e.to_string()))?
        }
        false => report.table(),
    };
    println!("{text}");
    Ok(())
}

fn gains_from(args: &Args) -> Result<Gains, CliError> {
    let kappa = match args.kappa {
        Kappa::Auto => bounds::optimal_kappa(),
        Kappa::Value(k) => k,
    };
    check_kappa(kappa)?;
    let gains = Gains {
        kappa,
        kc1: args.kc1,
        kc2: args.kc2,
        kc3: args.kc3,
        ko1: args.ko1,
        ko2: args.ko2,
    };
    gains.validate()?;
    Ok(gains)
}

fn zbar0_from(args: &Args) -> Result<Option<f64>, CliError> {
    match args.zbar0 {
        Some(value) if !(value.is_finite() && value >= 0.0) => {
            Err(GainError::NegativeZbar0 { value }.into())
        }
        z => Ok(z),
    }
}

/// The graph and a name for it in messages.
fn load(args: &Args) -> Result<(String, Topology), CliError> {
    let Some(path) = &args.graph else {
        return Ok(("built-in graph (paper Fig. 1)".into(), Topology::paper()));
    };
    let source = path.display().to_string();
    let file: GraphFile = elsync::input::read_json(path)?;
    let topology = file.into_topology().map_err(|error| CliError::Topology {
        source_name: source.clone(),
        error,
    })?;
    Ok((source, topology))
}

/// The JSON output, documented in schemas/gains.schema.json.
#[derive(Debug, Serialize)]
struct Report {
    schema: &'static str,
    graph: GraphInfo,
    matrices: Option<Matrices>,
    m_matrix: &'static str,
    h: Vec<f64>,
    sigma_max: f64,
    kappa: KappaInfo,
    gains: Gains,
    zbar0: Option<f64>,
    p: Vec<PBlock>,
    improvement: Option<Improvement>,
    rate_note: &'static str,
}

#[derive(Debug, Serialize)]
struct GraphInfo {
    source: String,
    leader: String,
    followers: Vec<String>,
    edges: usize,
}

#[derive(Debug, Serialize)]
struct Matrices {
    laplacian: Vec<Vec<f64>>,
    pinning: Vec<f64>,
    l_plus_b: Vec<Vec<f64>>,
}

#[derive(Debug, Serialize)]
struct KappaInfo {
    value: f64,
    auto: bool,
    optimal: f64,
    g: f64,
}

#[derive(Debug, Serialize)]
struct PBlock {
    choice: PChoice,
    p: Vec<f64>,
    lambda_max_p: f64,
    lambda_min_q: f64,
    q_positive_definite: bool,
    ratio: Option<f64>,
    q_spectrum: Option<Vec<f64>>,
    kc2_bound: Option<f64>,
    kc2_bound_at_optimal_kappa: Option<f64>,
    kc2_margin: Option<f64>,
    varpi_interval: Option<Interval>,
    varpi: Option<f64>,
    alphas: Option<Alphas>,
    alpha_bar: Option<f64>,
    kc3_satisfied: Option<bool>,
    theorem_satisfied: Option<bool>,
    sdp: Option<SdpReport>,
}

#[derive(Debug, Serialize)]
struct Interval {
    low: f64,
    high: f64,
}

#[derive(Debug, Serialize)]
struct Improvement {
    kc2_bound_lemma2: f64,
    kc2_bound_optimal: f64,
    relative_reduction: f64,
}

impl Report {
    fn new(
        source: &str,
        graph: &Graph,
        analysis: &GraphAnalysis,
        gains: &Gains,
        zbar0: Option<f64>,
        args: &Args,
    ) -> Self {
        let chosen: Vec<&PAnalysis> = match args.p {
            PArg::Lemma2 => vec![&analysis.lemma2],
            PArg::Optimal => analysis.optimal.iter().collect(),
            PArg::Both => std::iter::once(&analysis.lemma2)
                .chain(&analysis.optimal)
                .collect(),
        };
        let p: Vec<PBlock> = chosen
            .iter()
            .map(|pa| PBlock::new(pa, gains, zbar0))
            .collect();
        let improvement = match p.as_slice() {
            [l, o] => l.kc2_bound.zip(o.kc2_bound).map(|(l, o)| Improvement {
                kc2_bound_lemma2: l,
                kc2_bound_optimal: o,
                relative_reduction: 1.0 - o / l,
            }),
            _ => None,
        };
        Report {
            schema: SCHEMA,
            graph: GraphInfo {
                source: source.to_string(),
                leader: graph.leader.to_string(),
                followers: graph.followers.iter().map(ToString::to_string).collect(),
                edges: graph.links.len() + graph.pinning.iter().filter(|b| **b > 0.0).count(),
            },
            matrices: (graph.len() <= MATRIX_PRINT_LIMIT).then(|| Matrices::new(analysis)),
            m_matrix: "L+B is a Z-matrix and H = (L+B)^-1 1 > 0, so it is a nonsingular M-matrix",
            h: analysis.h.clone(),
            sigma_max: analysis.sigma_max,
            kappa: KappaInfo {
                value: gains.kappa,
                auto: matches!(args.kappa, Kappa::Auto),
                optimal: bounds::optimal_kappa(),
                g: bounds::kappa_part(gains.kappa),
            },
            gains: *gains,
            zbar0,
            p,
            improvement,
            rate_note: RATE_NOTE,
        }
    }
}

impl Matrices {
    fn new(analysis: &GraphAnalysis) -> Self {
        let rows = |m: faer::Mat<f64>| {
            (0..m.nrows())
                .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
                .collect()
        };
        Matrices {
            laplacian: rows(analysis.matrices.laplacian_dense()),
            pinning: analysis.matrices.pinning().to_vec(),
            l_plus_b: rows(analysis.matrices.l_plus_b().to_dense()),
        }
    }
}

impl PBlock {
    fn new(pa: &PAnalysis, gains: &Gains, zbar0: Option<f64>) -> Self {
        let a: Option<Assessment> = pa.constants.map(|c| assess(&c, gains, zbar0));
        let a = a.as_ref();
        PBlock {
            choice: pa.choice,
            p: pa.p.clone(),
            lambda_max_p: pa.lambda_max_p,
            lambda_min_q: pa.lambda_min_q,
            q_positive_definite: pa.constants.is_some(),
            ratio: pa.ratio,
            q_spectrum: pa.q_spectrum.clone(),
            kc2_bound: a.map(|a| a.kc2_bound),
            kc2_bound_at_optimal_kappa: pa
                .constants
                .map(|c| bounds::kc2_bound(&c, bounds::optimal_kappa(), gains.kc1, gains.ko2)),
            kc2_margin: a.map(|a| a.kc2_margin),
            varpi_interval: a
                .and_then(|a| a.varpi_interval)
                .map(|(low, high)| Interval { low, high }),
            varpi: a.and_then(|a| a.varpi),
            alphas: a.and_then(|a| a.alphas),
            alpha_bar: a.and_then(|a| a.alpha_bar),
            kc3_satisfied: zbar0.map(|z| gains.kc3 > z),
            theorem_satisfied: a.map_or(Some(false), |a| a.satisfied),
            sdp: pa.sdp.clone(),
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

impl Report {
    fn table(&self) -> String {
        let mut out = String::new();
        let g = &self.graph;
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
        if let Some(m) = &self.matrices {
            m.write(&mut out, &g.followers);
        }
        let _ = writeln!(out, "{}", self.m_matrix);
        let _ = writeln!(out, "H = (L+B)^-1 1 = {}", nums(&self.h));
        let _ = writeln!(out, "σ̄(L+B) = {}", num(self.sigma_max));
        let k = &self.kappa;
        let _ = writeln!(
            out,
            "κ = {}{}  (κ minimising g(κ) = 3κ+κ²+κ²/(2(κ−1)): {}; g(κ) = {})",
            num(k.value),
            if k.auto { " [auto]" } else { "" },
            num(k.optimal),
            num(k.g)
        );
        let gs = &self.gains;
        let _ = writeln!(
            out,
            "gains: k_c1 = {}, k_c2 = {}, k_c3 = {}, k_o1 = {}, k_o2 = {}; z̄0 = {}",
            gs.kc1,
            gs.kc2,
            gs.kc3,
            gs.ko1,
            gs.ko2,
            self.zbar0.map_or("unknown (pass --zbar0)".into(), num)
        );
        for block in &self.p {
            block.write(&mut out, gs, self.zbar0);
        }
        if let Some(i) = &self.improvement {
            let _ = writeln!(
                out,
                "\nk_c2 bound: Lemma 2's P {} → optimal P {} ({:.1}% lower)",
                num(i.kc2_bound_lemma2),
                num(i.kc2_bound_optimal),
                100.0 * i.relative_reduction
            );
        }
        let _ = writeln!(out, "\nrate: {}", self.rate_note);
        out.trim_end().to_string()
    }
}

impl Matrices {
    fn write(&self, out: &mut String, ids: &[String]) {
        let _ = writeln!(out, "followers (row order): {}", ids.join(", "));
        let _ = writeln!(out, "L+B =");
        for row in &self.l_plus_b {
            let cells: Vec<String> = row.iter().map(|x| format!("{x:7.3}")).collect();
            let _ = writeln!(out, "  [{} ]", cells.join(""));
        }
        let _ = writeln!(out, "B = diag{}", nums(&self.pinning));
    }
}

impl PBlock {
    fn write(&self, out: &mut String, gains: &Gains, zbar0: Option<f64>) {
        let title = match self.choice {
            PChoice::Lemma2 => "Lemma 2's P = diag(1/h_i)",
            PChoice::Optimal => "optimal diagonal P (SDP, clarabel)",
        };
        let _ = writeln!(out, "\n== {title}");
        if let Some(sdp) = &self.sdp {
            let _ = writeln!(
                out,
                "  SDP: {} in {} iterations, t = {}, ε = {:e}{}",
                sdp.solve.status,
                sdp.solve.iterations,
                num(sdp.solve.t_solver),
                sdp.solve.epsilon,
                if sdp.fell_back_to_lemma2 {
                    "; worse than Lemma 2's P, which is used instead"
                } else {
                    ""
                }
            );
        }
        let rows = [
            ("p_i", nums(&self.p)),
            ("λ̄_P", num(self.lambda_max_p)),
            (
                "λ_min(Q)",
                match self.q_positive_definite {
                    true => num(self.lambda_min_q),
                    false => format!(
                        "{} — Q is NOT positive definite: no bound from this P",
                        num(self.lambda_min_q)
                    ),
                },
            ),
            ("λ_min(Q)/λ̄_P", opt(self.ratio)),
            (
                "spectrum of Q",
                self.q_spectrum
                    .as_deref()
                    .map_or("(not computed for large n)".into(), nums),
            ),
            ("k_c2 bound at this κ", opt(self.kc2_bound)),
            (
                "k_c2 bound at optimal κ",
                opt(self.kc2_bound_at_optimal_kappa),
            ),
            (
                "k_c2 condition",
                self.kc2_margin.map_or("—".into(), |m| {
                    let sign = if m > 0.0 { ">" } else { "≤" };
                    format!("k_c2 = {} {sign} bound (margin {})", gains.kc2, num(m))
                }),
            ),
            (
                "admissible ϖ",
                self.varpi_interval
                    .as_ref()
                    .map_or("empty (k_c2 below the bound)".into(), |i| {
                        format!("({}, {})", num(i.low), num(i.high))
                    }),
            ),
            ("ϖ maximising ᾱ", opt(self.varpi)),
            (
                "α1, α2, α3, α4",
                self.alphas.map_or("—".into(), |a| {
                    nums(&[a.alpha1, a.alpha2, a.alpha3, a.alpha4])
                }),
            ),
            ("ᾱ (V_c decay constant)", opt(self.alpha_bar)),
            (
                "k_c3 condition",
                match zbar0 {
                    Some(z) => format!(
                        "k_c3 = {} > z̄0 = {}: {}",
                        gains.kc3,
                        num(z),
                        yes_no(self.kc3_satisfied, "")
                    ),
                    None => "k_c3 > z̄0 (pass --zbar0)".into(),
                },
            ),
            (
                "theorem satisfied",
                yes_no(
                    self.theorem_satisfied,
                    "undetermined (k_c3 condition needs z̄0)",
                ),
            ),
        ];
        for (label, value) in rows {
            let _ = writeln!(out, "  {label:<26} {value}");
        }
    }
}
