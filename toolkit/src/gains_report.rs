//! The gain report of `elsync gains` (schemas/gains.schema.json): a graph's matrices and the
//! gain conditions of Theorem 1 (eq. (eq_r2_them)), for Lemma 2's P and the optimal P.
//!
//! [`report`] is the one function behind both the CLI (`elsync gains --json`, which also
//! prints it as a table) and the Python bindings (`elsync.gains`), so both give the same
//! structure for the same input.
//!
//! ```
//! use elsync::gains_report::{report, GainsRequest, GraphInput};
//! let r = report(&GainsRequest::paper(GraphInput::Paper))?;
//! assert_eq!(r.graph.followers, ["1", "2", "3", "4"]);
//! assert_eq!(r.p.len(), 2); // Lemma 2's P and the optimal one
//! # Ok::<(), elsync::gains_report::GainsError>(())
//! ```

use std::path::Path;

use elsync_gains::analysis::SdpReport;
use elsync_gains::bounds;
use elsync_gains::eigopt::{Progress, Settings};
use elsync_gains::{
    assess, Alphas, Assessment, ComputeError, Extra, GainError, Gains, Graph, GraphAnalysis,
    GraphFile, PAnalysis, PChoice, Topology, TopologyError, RATE_NOTE,
};
use serde::Serialize;

use crate::error::ErrorKind;
use crate::input::{self, InputError};

/// Graphs up to this many followers have their matrices in the report.
pub const MATRIX_PRINT_LIMIT: usize = 12;

/// Version tag of the JSON output; bump on any incompatible change of the schema.
pub const SCHEMA: &str = "elsync-gains/2";

/// Where the communication graph comes from.
#[derive(Debug, Clone, Copy)]
pub enum GraphInput<'a> {
    /// The paper's Fig. 1.
    Paper,
    /// A JSON file in our format or networkx node-link (see `elsync_gains::format`).
    File(&'a Path),
    /// JSON text in either format; `name` stands for it in messages and in `graph.source`.
    Text {
        /// The JSON document.
        text: &'a str,
        /// What to call it.
        name: &'a str,
    },
}

/// Which diagonal P the report covers (`--p`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PSelection {
    /// Lemma 2's P = diag(1/h_i) only.
    Lemma2,
    /// P = diag(y_i/h_i) with y = (L+B)^-T 1, which always makes Q positive definite.
    Corrected,
    /// The optimal P only (elsync_gains::eigopt).
    Optimal,
    /// Lemma 2's and the optimal P, with the improvement of the optimal P over Lemma 2's.
    Both,
    /// All three.
    All,
}

impl PSelection {
    /// Every selection with its name (the `--p` values, `p=` of the bindings).
    pub const NAMES: [(&'static str, PSelection); 5] = [
        ("lemma2", PSelection::Lemma2),
        ("corrected", PSelection::Corrected),
        ("optimal", PSelection::Optimal),
        ("both", PSelection::Both),
        ("all", PSelection::All),
    ];

    /// The selection called `name` (one of [`PSelection::NAMES`]).
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::NAMES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|&(_, p)| p)
    }

    /// Whether the SDP is needed.
    fn needs_sdp(self) -> bool {
        matches!(
            self,
            PSelection::Optimal | PSelection::Both | PSelection::All
        )
    }

    /// Which extra P the graph analysis must compute besides Lemma 2's.
    fn extra(self) -> Extra {
        Extra {
            corrected: matches!(self, PSelection::Corrected | PSelection::All),
            optimal: self.needs_sdp(),
        }
    }

    /// Whether Lemma 2's P is reported.
    fn lemma2(self) -> bool {
        !matches!(self, PSelection::Corrected | PSelection::Optimal)
    }
}

/// Everything `elsync gains` takes.
#[derive(Debug, Clone, Copy)]
pub struct GainsRequest<'a> {
    /// The graph.
    pub graph: GraphInput<'a>,
    /// The gain set (default: the paper's, [`Gains::default`]); k_c2 is checked against
    /// the bound and k_c3 against z̄₀.
    pub gains: Gains,
    /// True when the caller gave no κ and `gains.kappa` is the bound-minimising κ*
    /// (reported as `kappa.auto`).
    pub kappa_auto: bool,
    /// z̄₀ = sup_t ‖ż₀(t)‖ of Assumption 1; `None` for the paper's leader
    /// q₀(t) = [2t, sin t] on the paper's robot ([`crate::sim::leader::paper_zbar0`]).
    pub zbar0: Option<f64>,
    /// Which P.
    pub p: PSelection,
}

impl<'a> GainsRequest<'a> {
    /// The paper's gains, automatic κ, unknown z̄₀ and both P, for `graph`.
    pub fn paper(graph: GraphInput<'a>) -> Self {
        GainsRequest {
            graph,
            gains: Gains::default(),
            kappa_auto: true,
            zbar0: None,
            p: PSelection::Both,
        }
    }
}

/// Why no report could be made; [`GainsError::kind`] says whose fault it is.
#[derive(Debug, thiserror::Error)]
pub enum GainsError {
    /// The graph file could not be read or is malformed JSON.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The graph is unusable.
    #[error("{source_name}: {error}")]
    Topology {
        /// The file, or "built-in graph".
        source_name: String,
        /// What is wrong with it.
        error: TopologyError,
    },
    /// A gain or constant is out of range.
    #[error(transparent)]
    Gain(#[from] GainError),
    /// A numerical step failed: on valid input (internal), or because the graph's weights
    /// put a result beyond the range of f64 ([`ComputeError::OutOfRange`], bad input).
    #[error("{prefix}{0}", prefix = if out_of_range(.0) { "" } else { "internal: " })]
    Compute(#[from] ComputeError),
    /// A gain is larger than [`GAIN_LIMIT`], beyond which the report's numbers overflow.
    #[error("gain `{name}` (--{name}) = {value:e} exceeds the limit {GAIN_LIMIT:e}")]
    GainTooLarge {
        /// The gain's field name (and CLI flag).
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A number of the report came out NaN or infinite (never written out).
    #[error("the report's `{field}` is not finite for these gains: {value}")]
    NonFinite {
        /// Which number.
        field: &'static str,
        /// Its value.
        value: f64,
    },
}

/// The largest gain (κ, k_c1, k_c2, k_c3, k_o1, k_o2) a report accepts: κ² and the α's stay
/// far from overflow below it, and no tuning needs a gain near it.
pub const GAIN_LIMIT: f64 = crate::sim::limits::MAGNITUDE_LIMIT;

/// Every gain must be at most [`GAIN_LIMIT`].
fn check_gain_limits(gains: &Gains) -> Result<(), GainsError> {
    let named = [
        ("kappa", gains.kappa),
        ("kc1", gains.kc1),
        ("kc2", gains.kc2),
        ("kc3", gains.kc3),
        ("ko1", gains.ko1),
        ("ko2", gains.ko2),
    ];
    match named.into_iter().find(|(_, v)| v.abs() > GAIN_LIMIT) {
        Some((name, value)) => Err(GainsError::GainTooLarge { name, value }),
        None => Ok(()),
    }
}

impl GainsError {
    /// Bad input, except a numerical failure on valid input.
    #[must_use]
    pub fn kind(&self) -> ErrorKind {
        match self {
            GainsError::Compute(e) if out_of_range(e) => ErrorKind::Input,
            GainsError::Compute(_) | GainsError::NonFinite { .. } => ErrorKind::Internal,
            _ => ErrorKind::Input,
        }
    }
}

/// Whether `e` is the graph's fault: extreme weights (a subnormal one) make a result that no
/// f64 holds.
fn out_of_range(e: &ComputeError) -> bool {
    matches!(e, ComputeError::OutOfRange { .. })
}

/// The report for `request`, with the optimiser's default settings.
///
/// # Errors
/// [`GainsError`] for a bad graph, bad gains, or a numerical failure.
pub fn report(request: &GainsRequest) -> Result<GainsReport, GainsError> {
    report_with(request, Settings::default(), &mut |_| {})
}

/// The report for `request`; the optimal P (if asked for) stops at `settings` and calls
/// `progress` after each iteration.
///
/// # Errors
/// As [`report`].
pub fn report_with(
    request: &GainsRequest,
    settings: Settings,
    progress: &mut dyn FnMut(&Progress),
) -> Result<GainsReport, GainsError> {
    let gains = request.gains;
    gains.validate()?;
    check_gain_limits(&gains)?;
    let zbar0 = zbar0_from(request.zbar0)?;
    let (source, topology) = load(request.graph)?;
    let graph = topology.validate().map_err(|error| GainsError::Topology {
        source_name: source.clone(),
        error,
    })?;
    let analysis = GraphAnalysis::with_progress(&graph, request.p.extra(), settings, progress)?;
    let repair = RepairInfo::from(elsync_gains::repair::propose(
        &analysis.matrices,
        gains.kappa,
    )?);
    let mut report = GainsReport::new(&source, &graph, &analysis, &gains, zbar0, request);
    report.repair = repair;
    report.check_finite()?;
    Ok(report)
}

fn zbar0_from(zbar0: Option<f64>) -> Result<f64, GainsError> {
    match zbar0 {
        Some(value) if !(value.is_finite() && value >= 0.0) => {
            Err(GainError::NegativeZbar0 { value }.into())
        }
        Some(value) => Ok(value),
        None => Ok(crate::sim::leader::paper_zbar0()),
    }
}

/// The graph and a name for it in messages.
fn load(graph: GraphInput) -> Result<(String, Topology), GainsError> {
    let (source, file): (String, GraphFile) = match graph {
        GraphInput::Paper => {
            return Ok(("built-in graph (paper Fig. 1)".into(), Topology::paper()))
        }
        GraphInput::File(path) => (path.display().to_string(), input::read_json(path)?),
        GraphInput::Text { text, name } => {
            (name.to_string(), input::parse_json(text, Path::new(name))?)
        }
    };
    let topology = file.into_topology().map_err(|error| GainsError::Topology {
        source_name: source.clone(),
        error,
    })?;
    Ok((source, topology))
}

/// The report, documented in schemas/gains.schema.json.
#[derive(Debug, Clone, Serialize)]
pub struct GainsReport {
    /// [`SCHEMA`].
    pub schema: &'static str,
    /// The graph's ids and size.
    pub graph: GraphInfo,
    /// L, B and L+B for graphs of at most [`MATRIX_PRINT_LIMIT`] followers.
    pub matrices: Option<Matrices>,
    /// Why L+B is a nonsingular M-matrix (Lemma 2's premise).
    pub m_matrix: &'static str,
    /// H = (L+B)⁻¹ 1.
    pub h: Vec<f64>,
    /// σ̄(L+B).
    pub sigma_max: f64,
    /// κ used, and the optimal one.
    pub kappa: KappaInfo,
    /// The gains assessed.
    pub gains: Gains,
    /// z̄₀, given or the paper leader's.
    pub zbar0: f64,
    /// One block per P asked for.
    pub p: Vec<PBlock>,
    /// With both P, if both give a bound: how much lower the optimal P's k_c2 bound is.
    pub improvement: Option<Improvement>,
    /// What the decay rate of the theorem means.
    pub rate_note: &'static str,
    /// The repaired design's proposed γ (rp-09) for this graph and κ.
    pub repair: RepairInfo,
}

/// The repaired design's proposal (`elsync_gains::repair::propose`, rp-07, rp-09).
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct RepairInfo {
    /// min Re λ(L+B) (exact, or a lower bound when `exact` is false).
    pub min_re_lambda: f64,
    /// max |λ(L+B)| (exact, or an upper bound when `exact` is false).
    pub max_abs_lambda: f64,
    /// Whether both come from the dense eigenvalues.
    pub exact: bool,
    /// γ = min(0.8 κ / min Re λ, 12 κ / max |λ|) (rp-09).
    pub gamma: f64,
    /// γ · min Re λ(L+B) (1/s), the reduced outer loop's rate (rp-07).
    pub predicted_rate: f64,
    /// The heterogeneous design's μ = 2γ (hd-08).
    pub mu: f64,
    /// μ · min Re λ(L+B) (1/s), the leader observer's slowest rate (hd-02).
    pub leader_observer_rate: f64,
    /// The heterogeneous design's β = γ min Re λ(L+B) / 4 (rp-10).
    pub beta: f64,
}

impl From<elsync_gains::repair::RepairGain> for RepairInfo {
    fn from(r: elsync_gains::repair::RepairGain) -> Self {
        Self {
            min_re_lambda: r.spectrum.min_re,
            max_abs_lambda: r.spectrum.max_abs,
            exact: r.spectrum.exact,
            gamma: r.gamma,
            predicted_rate: r.predicted_rate,
            mu: elsync_gains::repair::leader_observer_gain(r.gamma),
            leader_observer_rate: elsync_gains::repair::leader_observer_gain(r.gamma)
                * r.spectrum.min_re,
            beta: elsync_gains::repair::integral_gain(r.gamma, &r.spectrum),
        }
    }
}

impl GainsReport {
    /// Every computed number must be finite (the JSON schema has no NaN or ∞).
    fn check_finite(&self) -> Result<(), GainsError> {
        let mut numbers: Vec<(&'static str, f64)> = vec![
            ("sigma_max", self.sigma_max),
            ("kappa.optimal", self.kappa.optimal),
            ("kappa.g", self.kappa.g),
            ("zbar0", self.zbar0),
            ("repair.min_re_lambda", self.repair.min_re_lambda),
            ("repair.max_abs_lambda", self.repair.max_abs_lambda),
            ("repair.gamma", self.repair.gamma),
            ("repair.predicted_rate", self.repair.predicted_rate),
            ("repair.mu", self.repair.mu),
            (
                "repair.leader_observer_rate",
                self.repair.leader_observer_rate,
            ),
            ("repair.beta", self.repair.beta),
        ];
        numbers.extend(self.h.iter().map(|x| ("h", *x)));
        for b in &self.p {
            b.numbers(&mut numbers);
        }
        if let Some(i) = &self.improvement {
            numbers.extend([
                ("improvement.kc2_bound_lemma2", i.kc2_bound_lemma2),
                ("improvement.kc2_bound_optimal", i.kc2_bound_optimal),
                ("improvement.relative_reduction", i.relative_reduction),
            ]);
        }
        match numbers.into_iter().find(|(_, v)| !v.is_finite()) {
            Some((field, value)) => Err(GainsError::NonFinite { field, value }),
            None => Ok(()),
        }
    }
}

impl PBlock {
    /// The block's computed numbers, named by their JSON field.
    fn numbers(&self, out: &mut Vec<(&'static str, f64)>) {
        out.extend(self.p.iter().map(|x| ("p.p", *x)));
        out.extend([
            ("p.lambda_max_p", self.lambda_max_p),
            ("p.lambda_min_q", self.lambda_min_q),
        ]);
        let optional = [
            ("p.ratio", self.ratio),
            ("p.kc2_bound", self.kc2_bound),
            (
                "p.kc2_bound_at_optimal_kappa",
                self.kc2_bound_at_optimal_kappa,
            ),
            ("p.kc2_margin", self.kc2_margin),
            ("p.varpi", self.varpi),
            ("p.alpha_bar", self.alpha_bar),
            (
                "p.varpi_interval.low",
                self.varpi_interval.as_ref().map(|i| i.low),
            ),
            (
                "p.varpi_interval.high",
                self.varpi_interval.as_ref().map(|i| i.high),
            ),
        ];
        out.extend(optional.into_iter().filter_map(|(n, v)| v.map(|v| (n, v))));
        if let Some(a) = &self.alphas {
            out.extend([
                ("p.alphas.alpha1", a.alpha1),
                ("p.alphas.alpha2", a.alpha2),
                ("p.alphas.alpha3", a.alpha3),
                ("p.alphas.alpha4", a.alpha4),
            ]);
        }
        if let Some(q) = &self.q_spectrum {
            out.extend(q.iter().map(|x| ("p.q_spectrum", *x)));
        }
    }
}

/// The graph's ids and size.
#[derive(Debug, Clone, Serialize)]
pub struct GraphInfo {
    /// The file, or what stands for it.
    pub source: String,
    /// The leader's id.
    pub leader: String,
    /// Follower ids, in the row order of the matrices.
    pub followers: Vec<String>,
    /// Links between followers plus pinning edges.
    pub edges: usize,
}

/// The graph's matrices, row by row.
#[derive(Debug, Clone, Serialize)]
pub struct Matrices {
    /// L.
    pub laplacian: Vec<Vec<f64>>,
    /// The diagonal of B.
    pub pinning: Vec<f64>,
    /// L+B.
    pub l_plus_b: Vec<Vec<f64>>,
}

/// κ of eq. (cd-02).
#[derive(Debug, Clone, Serialize)]
pub struct KappaInfo {
    /// κ used.
    pub value: f64,
    /// Whether it was chosen automatically.
    pub auto: bool,
    /// The κ minimising g(κ).
    pub optimal: f64,
    /// g(κ) = 3κ + κ² + κ²/(2(κ−1)) at the κ used.
    pub g: f64,
}

/// The conditions of Theorem 1 for one choice of P.
#[derive(Debug, Clone, Serialize)]
pub struct PBlock {
    /// Which P.
    pub choice: PChoice,
    /// Its diagonal.
    pub p: Vec<f64>,
    /// λ̄_P.
    pub lambda_max_p: f64,
    /// λ_min(Q); ≤ 0 means this P gives no bound.
    pub lambda_min_q: f64,
    /// Whether Q ≻ 0 (Lemma 2's P can fail it; then this P gives no bound).
    pub q_positive_definite: bool,
    /// λ_min(Q)/λ̄_P, if Q ≻ 0.
    pub ratio: Option<f64>,
    /// Spectrum of Q for small graphs.
    pub q_spectrum: Option<Vec<f64>>,
    /// p, λ̄_P, λ_min(Q), the ratio and the spectrum are those of p_scale·P: 1 unless
    /// those of P would under- or overflow (extreme edge weights; see
    /// [`elsync_gains::PAnalysis::p_scale`]). The verdict and the bounds are the same.
    pub p_scale: f64,
    /// The k_c2 bound of eq. (eq_r2_them) at the κ used, if Q ≻ 0.
    pub kc2_bound: Option<f64>,
    /// The k_c2 bound at the optimal κ, if Q ≻ 0.
    pub kc2_bound_at_optimal_kappa: Option<f64>,
    /// k_c2 minus its bound, if Q ≻ 0.
    pub kc2_margin: Option<f64>,
    /// The admissible ϖ of the proof, if any.
    pub varpi_interval: Option<Interval>,
    /// The ϖ maximising ᾱ.
    pub varpi: Option<f64>,
    /// α₁…α₄ at that ϖ.
    pub alphas: Option<Alphas>,
    /// ᾱ, the decay constant of V_c.
    pub alpha_bar: Option<f64>,
    /// k_c3 > z̄₀, if z̄₀ is known.
    pub kc3_satisfied: bool,
    /// All conditions, if decidable.
    pub theorem_satisfied: Option<bool>,
    /// For the optimal P: the optimiser's report (value, bound, gap).
    pub sdp: Option<SdpReport>,
}

/// An open interval.
#[derive(Debug, Clone, Serialize)]
pub struct Interval {
    /// Lower end.
    pub low: f64,
    /// Upper end.
    pub high: f64,
}

/// Lemma 2's P against the optimal P.
#[derive(Debug, Clone, Serialize)]
pub struct Improvement {
    /// The k_c2 bound with Lemma 2's P.
    pub kc2_bound_lemma2: f64,
    /// The k_c2 bound with the optimal P.
    pub kc2_bound_optimal: f64,
    /// 1 − optimal / Lemma 2.
    pub relative_reduction: f64,
}

impl GainsReport {
    fn new(
        source: &str,
        graph: &Graph,
        analysis: &GraphAnalysis,
        gains: &Gains,
        zbar0: f64,
        request: &GainsRequest,
    ) -> Self {
        // The analysis holds exactly the extra P that request.p asked for.
        let chosen: Vec<&PAnalysis> = request
            .p
            .lemma2()
            .then_some(&analysis.lemma2)
            .into_iter()
            .chain(&analysis.corrected)
            .chain(&analysis.optimal)
            .collect();
        let p: Vec<PBlock> = chosen
            .iter()
            .map(|pa| PBlock::new(pa, gains, zbar0))
            .collect();
        let bound = |choice| {
            p.iter()
                .find(|b| b.choice == choice)
                .and_then(|b| b.kc2_bound)
        };
        let improvement = bound(PChoice::Lemma2)
            .zip(bound(PChoice::Optimal))
            .map(|(l, o)| Improvement {
                kc2_bound_lemma2: l,
                kc2_bound_optimal: o,
                relative_reduction: 1.0 - o / l,
            });
        GainsReport {
            schema: SCHEMA,
            graph: GraphInfo {
                source: source.to_string(),
                // The ids as given (Display quotes ids with control characters for
                // messages; JSON escapes them itself and the table escapes them on output).
                leader: graph.leader.0.clone(),
                followers: graph.followers.iter().map(|id| id.0.clone()).collect(),
                edges: graph.links.len() + graph.pinning.iter().filter(|b| **b > 0.0).count(),
            },
            matrices: (graph.len() <= MATRIX_PRINT_LIMIT).then(|| Matrices::new(analysis)),
            m_matrix: "L+B is a Z-matrix and H = (L+B)^-1 1 > 0, so it is a nonsingular M-matrix",
            h: analysis.h.clone(),
            sigma_max: analysis.sigma_max,
            kappa: KappaInfo {
                value: gains.kappa,
                auto: request.kappa_auto,
                optimal: bounds::optimal_kappa(),
                g: bounds::kappa_part(gains.kappa),
            },
            gains: *gains,
            zbar0,
            p,
            improvement,
            rate_note: RATE_NOTE,
            repair: RepairInfo::default(),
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
    fn new(pa: &PAnalysis, gains: &Gains, zbar0: f64) -> Self {
        let a: Option<Assessment> = pa.constants.map(|c| assess(&c, gains, Some(zbar0)));
        let a = a.as_ref();
        PBlock {
            choice: pa.choice,
            p: pa.p.clone(),
            lambda_max_p: pa.lambda_max_p,
            lambda_min_q: pa.lambda_min_q,
            q_positive_definite: pa.constants.is_some(),
            ratio: pa.ratio,
            q_spectrum: pa.q_spectrum.clone(),
            p_scale: pa.p_scale,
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
            kc3_satisfied: gains.kc3 > zbar0,
            theorem_satisfied: a.map_or(Some(false), |a| a.satisfied),
            sdp: pa.sdp.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_graph_is_named_in_errors() {
        let request = GainsRequest::paper(GraphInput::Text {
            text: r#"{"leader": 0, "followers": [1, 2], "edges": [{"from": 0, "to": 1}]}"#,
            name: "<graph dict>",
        });
        let err = report(&request).unwrap_err();
        assert_eq!(err.kind(), ErrorKind::Input);
        let text = err.to_string();
        assert!(
            text.starts_with("<graph dict>: Assumption 2 fails"),
            "{text}"
        );
    }

    #[test]
    fn file_and_text_give_the_same_report_but_for_the_source() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/paper_graph.json");
        let text = std::fs::read_to_string(&path).unwrap();
        let mut from_file = GainsRequest::paper(GraphInput::File(&path));
        from_file.p = PSelection::Lemma2;
        let mut from_text = from_file;
        from_text.graph = GraphInput::Text {
            text: &text,
            name: "text",
        };
        let a = serde_json::to_value(report(&from_file).unwrap()).unwrap();
        let mut b = serde_json::to_value(report(&from_text).unwrap()).unwrap();
        assert_eq!(b["graph"]["source"], "text");
        b["graph"]["source"] = a["graph"]["source"].clone();
        assert_eq!(a, b);
    }

    #[test]
    fn bad_gain_and_zbar0_are_input_errors() {
        let mut request = GainsRequest::paper(GraphInput::Paper);
        request.gains.kappa = 1.0;
        request.kappa_auto = false;
        let err = report(&request).unwrap_err();
        assert!(matches!(
            err,
            GainsError::Gain(GainError::KappaNotAboveOne { .. })
        ));
        request.gains = Gains::default();
        request.kappa_auto = true;
        request.zbar0 = Some(f64::NAN);
        let err = report(&request).unwrap_err();
        assert!(matches!(
            err,
            GainsError::Gain(GainError::NegativeZbar0 { .. })
        ));
        assert_eq!(err.kind(), ErrorKind::Input);
    }
}
