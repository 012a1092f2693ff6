//! The page: sections in a fixed order, every figure inline as SVG with its caption and a
//! link to its data, tables of the inputs, verdicts, gains and the simulation summary. Plain
//! HTML and CSS, no JavaScript, no external resources.

use std::fmt::Write as _;

use elsync_gains::{Assessment, GraphAnalysis, PAnalysis};

use super::arms::{self, Arm};
use super::convergence_map::{Criterion, SweepResult};
use super::designs::{self, Comparison};
use super::error::ReportError;
use super::figures::{self, num, Figure};
use super::region::Region;
use super::robustness::{self, Curve};
use super::run_figures;
use super::verdicts::{self, Verdict};
use crate::model::RobotParams;
use crate::sim::run::Run;
use crate::sim::scenario::Scenario;
use crate::sim::series::ERROR_NAMES;

pub(crate) const STYLE: &str =
    "body{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;\
line-height:1.45;color:#222}h1{font-size:1.9em}h2{border-bottom:2px solid #ccc;margin-top:2em}\
table{border-collapse:collapse;margin:1em 0;font-size:.92em}td,th{border:1px solid #bbb;\
padding:.25em .5em;text-align:left;vertical-align:top}th{background:#f0f0f0}\
figure{margin:1.5em 0}figure svg{width:100%;height:auto;border:1px solid #ddd}\
figcaption{font-size:.92em;color:#444}.fails{color:#b00;font-weight:bold}\
.ok{color:#060;font-weight:bold}pre{background:#f6f6f6;padding:.6em;overflow-x:auto;\
font-size:.85em}.num{font-family:monospace}";

/// HTML-escapes text.
pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn vector(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| num(*x)).collect();
    format!("({})", items.join(", "))
}

fn json(value: &impl serde::Serialize, what: &'static str) -> Result<String, ReportError> {
    serde_json::to_string_pretty(value)
        .map(|s| s + "\n")
        .map_err(|e| ReportError::Figure {
            figure: what,
            detail: e.to_string(),
        })
}

/// A figure with its caption and the link to its data.
pub(crate) fn figure_html(out: &mut String, f: &Figure) {
    let _ = write!(
        out,
        "<figure id=\"{}\">\n{}\n<figcaption>{} Data: <a href=\"{}\">{}</a>.</figcaption>\n</figure>\n",
        f.id,
        f.svg.trim(),
        esc(&f.caption),
        f.data_file,
        f.data_file
    );
}

/// A table: a header row of escaped text, then rows of HTML cells.
pub(crate) fn table(out: &mut String, header: &[&str], rows: &[Vec<String>]) {
    out.push_str("<table><tr>");
    for h in header {
        let _ = write!(out, "<th>{}</th>", esc(h));
    }
    out.push_str("</tr>\n");
    for r in rows {
        out.push_str("<tr>");
        for c in r {
            let _ = write!(out, "<td>{c}</td>");
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</table>\n");
}

/// Everything the page shows, computed.
#[derive(Debug)]
pub struct Inputs<'a> {
    /// The scenario.
    pub scenario: &'a Scenario,
    /// The validated graph.
    pub graph: elsync_gains::Graph,
    /// The gains crate's analysis with both P's.
    pub analysis: GraphAnalysis,
    /// The scenario's run.
    pub run: Run,
    /// The convergence sweep (the paper's design).
    pub sweep: SweepResult,
    /// The repaired design's sweep (coarser grid, [`super::convergence_map::repaired_size`]).
    pub repaired_sweep: SweepResult,
    /// The heterogeneous design's sweep on arms that differ ([`designs::differing_arms`]),
    /// on the repaired design's grid.
    pub heterogeneous_sweep: SweepResult,
    /// The paper's and the repaired design side by side on the scenario's arms.
    pub comparison: designs::Comparison,
    /// The three designs side by side on arms that differ.
    pub differing_arms: designs::Comparison,
    /// The designs' curves against delay, loss and model error.
    pub robustness: Vec<Curve>,
}

/// Builds the whole report: its files (`index.html` and the data beside it) as (name,
/// contents), in a fixed order.
///
/// # Errors
/// [`ReportError`] from a figure or the verdicts.
pub fn page(inp: &Inputs, region: &Region) -> Result<Vec<(String, String)>, ReportError> {
    let s = inp.scenario;
    let csv = inp.run.series.to_csv();
    let topology = json(&s.graph, "graph")?;
    let graph_fig = figures::graph::figure(&inp.graph, topology)?;
    let region_figs = region.figures()?;
    let series_figs = run_figures::figures(&inp.run.series, &csv)?;
    let mut sweep_fig = figures::sweep_map::figure(&inp.sweep, region, Criterion::Theorem)?;
    sweep_fig.caption = sweep_caption(&inp.sweep, region);
    let mut position_figs = Vec::new();
    for sw in [&inp.sweep, &inp.repaired_sweep, &inp.heterogeneous_sweep] {
        let mut f = figures::sweep_map::figure(sw, region, Criterion::Position)?;
        f.caption = position_caption(sw);
        position_figs.push(f);
    }
    let designs_csv = designs::csv(&inp.comparison);
    let designs_figs = designs::figures(&inp.comparison, 0, ("designs.csv", &designs_csv))?;
    let differing_csv = designs::csv(&inp.differing_arms);
    let differing_figs = designs::figures(
        &inp.differing_arms,
        1,
        ("differing-arms.csv", &differing_csv),
    )?;
    let robustness_csv = robustness::csv(&inp.robustness);
    let robustness_figs = robustness::figures(&inp.robustness, &robustness_csv)?;
    let verdicts = verdicts::load()?;
    let arms = arms::load()?;

    let mut o = String::new();
    let _ = write!(
        o,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
<title>elsync report: admissible gains and simulation</title>\n<style>{STYLE}</style>\n</head>\n<body>\n\
<h1>elsync report: admissible gain regions and closed-loop simulation</h1>\n\
<p>Distributed output-feedback tracking of networked two-link manipulators (the paper's Theorem 1). \
Generated by <code>elsync report</code>; every figure is followed by a link to the data it was drawn from.</p>\n\
<nav><ol><li><a href=\"#verdict\">What converges</a></li><li><a href=\"#inputs\">Inputs</a></li>\
<li><a href=\"#verification\">Symbolic verification</a></li><li><a href=\"#gains\">Gains: matrices and bounds</a></li>\
<li><a href=\"#region\">Admissible region</a></li><li><a href=\"#simulation\">Simulation</a></li>\
<li><a href=\"#sweep\">Empirical convergence map</a></li><li><a href=\"#designs\">Two designs side by side</a></li>\
<li><a href=\"#differing-arms\">Arms that differ: three designs</a></li><li><a href=\"#arms\">Other arms</a></li>\
<li><a href=\"#robustness\">Robustness margins</a></li></ol></nav>\n"
    );
    verdict_section(&mut o, inp, region);
    inputs_section(&mut o, inp, &graph_fig);
    verification_section(&mut o, &verdicts);
    gains_section(&mut o, inp);
    o.push_str("<h2 id=\"region\">5. Admissible region</h2>\n");
    for f in &region_figs {
        figure_html(&mut o, f);
    }
    simulation_section(&mut o, inp, &series_figs);
    o.push_str("<h2 id=\"sweep\">7. Empirical convergence map</h2>\n");
    let _ = writeln!(o, "<p>{}</p>", esc(super::convergence_map::CRITERION));
    figure_html(&mut o, &sweep_fig);
    let _ = writeln!(
        o,
        "<p>{}</p>",
        esc(super::convergence_map::POSITION_CRITERION)
    );
    for f in &position_figs {
        figure_html(&mut o, f);
    }
    let repaired_runs =
        "the paper's design and the repaired design of <code>docs/repaired_design.md</code> \
(<code>\"design\": {\"kind\": \"repaired\", \"gamma\": \"auto\", \"saturation\": 0.5}</code>)";
    let designs_text = DesignsText {
        number: 8,
        anchor: "designs",
        title: "Two designs side by side",
        runs: repaired_runs.into(),
        proven: PROVEN_OBSERVED,
    };
    designs_section(&mut o, &inp.comparison, &designs_figs, &designs_text);
    let arms_text = DesignsText {
        number: 9,
        anchor: "differing-arms",
        title: "Arms that differ: three designs",
        runs: format!("{repaired_runs} and the heterogeneous design of <code>docs/heterogeneous_design.md</code> \
(<code>\"design\": {{\"kind\": \"heterogeneous\", \"gamma\": \"auto\", \"mu\": \"auto\", \"saturation\": 0.5}}</code>); \
the figures show the last two"),
        proven: HETEROGENEOUS_PROVEN_OBSERVED,
    };
    designs_section(&mut o, &inp.differing_arms, &differing_figs, &arms_text);
    arms_section(&mut o, &arms, &verdicts);
    robustness_section(&mut o, 11, &inp.robustness, &robustness_figs);
    o.push_str("</body>\n</html>\n");

    let mut files = vec![("index.html".to_string(), o)];
    let mut add = |f: &Figure| {
        if !files.iter().any(|(n, _)| *n == f.data_file) {
            files.push((f.data_file.clone(), f.data.clone()));
        }
    };
    std::iter::once(&graph_fig)
        .chain(&region_figs)
        .chain(&series_figs)
        .chain(std::iter::once(&sweep_fig))
        .chain(&position_figs)
        .chain(&designs_figs)
        .chain(&differing_figs)
        .chain(&robustness_figs)
        .for_each(&mut add);
    files.push(("summary.json".into(), json(&inp.run.summary, "summary")?));
    files.push(("gains.json".into(), json(&gains_data(inp)?, "gains")?));
    files.push(("scenario.json".into(), json(s, "scenario")?));
    files.push((
        "designs.json".into(),
        json(&inp.comparison.data, "designs")?,
    ));
    files.push((
        "differing-arms.json".into(),
        json(&inp.differing_arms.data, "differing-arms")?,
    ));
    Ok(files)
}

fn verdict_section(o: &mut String, inp: &Inputs, region: &Region) {
    let sum = &inp.run.summary;
    o.push_str("<h2 id=\"verdict\">1. What converges</h2>\n<ul>\n");
    for (name, c) in &region.p {
        let a = elsync_gains::assess(c, &region.gains, Some(region.zbar0));
        let _ = writeln!(
            o,
            "<li>Theorem 1 with {}: the chosen gains {} (k_c2 = {} against the bound {}; k_c3 = {} against z̄₀ = {}).</li>",
            esc(name),
            match a.satisfied {
                Some(true) => "<span class=\"ok\">satisfy it</span>",
                _ => "<span class=\"fails\">do not satisfy it</span>",
            },
            num(region.gains.kc2),
            num(a.kc2_bound),
            num(region.gains.kc3),
            num(region.zbar0),
        );
    }
    for name in ERROR_NAMES {
        let bad: Vec<&str> = sum
            .agents
            .iter()
            .filter(|a| !a.errors[name].converged)
            .map(|a| a.id.as_str())
            .collect();
        let worst = sum
            .agents
            .iter()
            .map(|a| a.errors[name].tail_max)
            .fold(0.0, f64::max);
        let verdict = match bad.len() {
            0 => "<span class=\"ok\">converges</span> for every follower".to_string(),
            k if k == sum.agents.len() => {
                "<span class=\"fails\">does not converge</span> for any follower".to_string()
            }
            _ => format!(
                "<span class=\"fails\">does not converge</span> for followers {}",
                bad.join(", ")
            ),
        };
        let _ = writeln!(
            o,
            "<li>{}: {verdict} (largest value over the last tenth of the {} s run: {}; threshold {}).</li>",
            error_title(name),
            num(sum.horizon),
            num(worst),
            num(sum.converged_threshold),
        );
    }
    o.push_str("</ul>\n<p>Errors are computed from the true plant states, not from the controllers' estimates. \
Theorem 1 concerns x and z; the joint positions q need not follow from them, because x₁ of the errata's eq. (15) is a \
path integral: two arms with equal x can stand at different q.</p>\n");
}

fn error_title(name: &str) -> &'static str {
    match name {
        "position" => "Position tracking error ‖q_i − q_0‖",
        "velocity" => "Velocity tracking error ‖q̇_i − q̇_0‖",
        "x" => "Transformed position error ‖x_i − x_0‖",
        "z" => "Transformed velocity error ‖z_i − z_0‖",
        "x_observer" => "Observer error ‖x̂_i − x_i‖",
        _ => "Velocity observation error ‖ẑ_i − z_i‖",
    }
}

fn robot_row(name: &str, r: &RobotParams) -> Vec<String> {
    let mut row = vec![esc(name)];
    row.extend(
        [r.m1, r.m2, r.l1, r.l2, r.lc1, r.lc2, r.j1, r.j2, r.g]
            .iter()
            .map(|v| num(*v)),
    );
    row
}

fn inputs_section(o: &mut String, inp: &Inputs, graph: &Figure) {
    let s = inp.scenario;
    o.push_str("<h2 id=\"inputs\">2. Inputs</h2>\n<h3>Robots</h3>\n");
    let mut rows = vec![robot_row("every arm (unless listed below)", &s.robot)];
    rows.extend(
        s.robots
            .iter()
            .map(|(id, r)| robot_row(&format!("follower {id}"), r)),
    );
    if let Some(r) = &s.leader.robot {
        rows.push(robot_row("leader", r));
    }
    table(
        o,
        &[
            "arm",
            "m₁ (kg)",
            "m₂ (kg)",
            "l₁ (m)",
            "l₂ (m)",
            "l_c1 (m)",
            "l_c2 (m)",
            "J₁ (kg·m²)",
            "J₂ (kg·m²)",
            "g (m/s²)",
        ],
        &rows,
    );
    o.push_str("<h3>Gains</h3>\n");
    let g = &s.gains;
    table(
        o,
        &["k_o1", "k_o2", "k_c1", "k_c2", "k_c3", "κ"],
        &[[g.ko1, g.ko2, g.kc1, g.kc2, g.kc3, g.kappa]
            .iter()
            .map(|v| num(*v))
            .collect()],
    );
    let _ = writeln!(
        o,
        "<p>Leader, initial conditions, switching function, horizon and integrator are in the scenario \
(<a href=\"scenario.json\">scenario.json</a>): switching <code>{}</code>, horizon {} s, mode <code>{}</code>.</p>",
        esc(&serde_json::to_string(&s.switching).unwrap_or_default()),
        num(s.horizon),
        esc(&serde_json::to_string(&s.mode).unwrap_or_default()),
    );
    o.push_str("<h3>Graph</h3>\n");
    figure_html(o, graph);
}

fn verification_section(o: &mut String, verdicts: &[Verdict]) {
    o.push_str("<h2 id=\"verification\">3. Symbolic verification of the paper's claims</h2>\n\
<p>From <code>symbolic/verdicts.json</code> (<code>python -m elsync_symbolic verify</code>): <b>exact</b> = proved \
identically (CasADi/sympy), <b>numeric</b> = holds at every seeded sample point, <b>fails</b> = a counterexample was found.</p>\n");
    let rows: Vec<Vec<String>> = verdicts
        .iter()
        .map(|v| {
            let class = if v.verdict == "fails" { "fails" } else { "ok" };
            vec![
                format!("<code>{}</code>", esc(&v.label)),
                format!("<span class=\"{class}\">{}</span>", esc(&v.verdict)),
                esc(&v.statement),
                v.explanation().map_or_else(|| "—".into(), |e| esc(&e)),
            ]
        })
        .collect();
    table(o, &["label", "verdict", "claim", "why it fails"], &rows);
}

/// Section 11: how the margins were found, their table, the figures and the closing note.
fn robustness_section(o: &mut String, number: usize, curves: &[Curve], figs: &[Figure]) {
    let _ = writeln!(
        o,
        "<h2 id=\"robustness\">{number}. Robustness margins</h2>\n<p>{}</p>",
        esc(robustness::HOW)
    );
    let designs: Vec<&str> = curves.iter().fold(Vec::new(), |mut v, c| {
        if !v.contains(&c.design) {
            v.push(c.design);
        }
        v
    });
    let rows: Vec<Vec<String>> = designs
        .iter()
        .map(|d| {
            let mut row = vec![esc(d)];
            for p in robustness::Parameter::ALL {
                let c = curves.iter().find(|c| c.design == *d && c.parameter == p);
                row.push(c.map_or("—".into(), |c| figures::label_number(c.margin)));
            }
            row
        })
        .collect();
    table(
        o,
        &[
            "design",
            "delay (s)",
            "loss probability",
            "model error e",
            "jitter (s)",
        ],
        &rows,
    );
    for f in figs {
        figure_html(o, f);
    }
    let note: Vec<String> = rows
        .iter()
        .map(|r| {
            format!(
                "{}: delay {} s, loss {}, model error {}, jitter {} s",
                r[0], r[1], r[2], r[3], r[4]
            )
        })
        .collect();
    let _ = writeln!(
        o,
        "<p><strong>Closing note.</strong> Measured margins (largest level at which the tail \
error stays within {} × the nominal run's, h = {} s, {} s): {}. These are \
observations on one scenario and one seed each, not guarantees: no theorem of the paper or of \
elsync covers delays, losses, sampling jitter or model error.</p>",
        robustness::TOLERATED,
        robustness::H,
        robustness::HORIZON,
        note.join("; ")
    );
}

fn arms_section(o: &mut String, list: &[Arm], verdicts: &[Verdict]) {
    o.push_str("<h2 id=\"arms\">10. Other arms: does the paper's method apply?</h2>\n");
    let _ = writeln!(o, "<p>{}</p>", esc(arms::INTRO));
    let rows: Vec<Vec<String>> = arms::rows(list, verdicts)
        .iter()
        .map(|r| r.iter().map(|cell| esc(cell)).collect())
        .collect();
    table(o, &arms::HEADER, &rows);
}

fn p_rows(p: &PAnalysis, a: Option<&Assessment>) -> Vec<(String, String)> {
    let mut rows = vec![
        ("p_i".to_string(), vector(&p.p)),
        ("λ̄_P".into(), num(p.lambda_max_p)),
        ("λ_min(Q)".into(), num(p.lambda_min_q)),
        (
            "spectrum of Q".into(),
            p.q_spectrum.as_deref().map_or("—".into(), vector),
        ),
        (
            "λ_min(Q)/λ̄_P".into(),
            p.ratio.map_or("— (Q not positive definite)".into(), num),
        ),
    ];
    if let Some(a) = a {
        rows.extend([
            ("k_c2 bound at the chosen κ".into(), num(a.kc2_bound)),
            ("k_c2 margin (k_c2 − bound)".into(), num(a.kc2_margin)),
            (
                "admissible ϖ".into(),
                a.varpi_interval
                    .map_or("empty".into(), |(l, h)| format!("({}, {})", num(l), num(h))),
            ),
            (
                "α₁…α₄".into(),
                a.alphas.map_or("—".into(), |x| {
                    vector(&[x.alpha1, x.alpha2, x.alpha3, x.alpha4])
                }),
            ),
            (
                "ᾱ (V_c decay constant)".into(),
                a.alpha_bar.map_or("—".into(), num),
            ),
            (
                "theorem satisfied".into(),
                match a.satisfied {
                    Some(true) => "yes".into(),
                    Some(false) => "no".into(),
                    None => "unknown".into(),
                },
            ),
        ]);
    }
    rows
}

fn gains_section(o: &mut String, inp: &Inputs) {
    let a = &inp.analysis;
    o.push_str("<h2 id=\"gains\">4. Gains: matrices and bounds (<code>elsync gains</code>)</h2>\n");
    if a.matrices.len() <= 12 {
        let lb = a.matrices.l_plus_b().to_dense();
        let rows: Vec<Vec<String>> = (0..lb.nrows())
            .map(|i| {
                let mut r = vec![esc(&inp.graph.followers[i].0)];
                r.extend(
                    (0..lb.ncols())
                        .map(|j| format!("<span class=\"num\">{}</span>", num(lb[(i, j)]))),
                );
                r
            })
            .collect();
        let mut header = vec!["L+B".to_string()];
        header.extend(inp.graph.followers.iter().map(|f| f.0.clone()));
        table(
            o,
            &header.iter().map(String::as_str).collect::<Vec<_>>(),
            &rows,
        );
    }
    let _ = writeln!(
        o,
        "<p>B = diag{}, H = (L+B)⁻¹1 = {}, σ̄(L+B) = {}.</p>",
        vector(a.matrices.pinning()),
        vector(&a.h),
        num(a.sigma_max)
    );
    let zbar0 = Some(inp.run.summary.theorem.zbar0);
    let gains = inp.scenario.gains;
    let assess = |p: &PAnalysis| p.constants.map(|c| elsync_gains::assess(&c, &gains, zbar0));
    let lemma = p_rows(&a.lemma2, assess(&a.lemma2).as_ref());
    let optimal = a
        .optimal
        .as_ref()
        .map(|p| p_rows(p, assess(p).as_ref()))
        .unwrap_or_default();
    let rows: Vec<Vec<String>> = lemma
        .iter()
        .enumerate()
        .map(|(k, (name, v))| {
            vec![
                esc(name),
                v.clone(),
                optimal.get(k).map_or("—".into(), |x| x.1.clone()),
            ]
        })
        .collect();
    table(
        o,
        &[
            "quantity",
            "Lemma 2's P = diag(1/h_i)",
            "optimal diagonal P (SDP)",
        ],
        &rows,
    );
    let _ = writeln!(o, "<p>{}</p>", esc(elsync_gains::RATE_NOTE));
}

fn simulation_section(o: &mut String, inp: &Inputs, figs: &[Figure]) {
    o.push_str("<h2 id=\"simulation\">6. Simulation of the scenario</h2>\n");
    for f in figs {
        figure_html(o, f);
    }
    let sum = &inp.run.summary;
    let mut rows = Vec::new();
    for a in &sum.agents {
        for name in ERROR_NAMES {
            let e = &a.errors[name];
            rows.push(vec![
                esc(&a.id),
                esc(error_title(name)),
                num(e.final_value),
                num(e.peak),
                num(e.tail_max),
                e.decay_rate.map_or("—".into(), num),
                if e.converged {
                    "<span class=\"ok\">yes</span>".into()
                } else {
                    "<span class=\"fails\">no</span>".into()
                },
            ]);
        }
        rows.push(vec![
            esc(&a.id),
            "peak torque ‖τ_i‖ (N·m)".into(),
            "—".into(),
            num(a.peak_torque),
            "—".into(),
            "—".into(),
            "—".into(),
        ]);
    }
    let _ = writeln!(o, "<p>Per follower, from the true plant states (<a href=\"summary.json\">summary.json</a>); converged = the largest value over the last tenth of the horizon is at most {}.</p>", num(sum.converged_threshold));
    table(
        o,
        &[
            "follower",
            "error",
            "final",
            "peak",
            "max over last tenth",
            "fitted decay rate (1/s)",
            "converged",
        ],
        &rows,
    );
}

/// What is proven and what is only observed about the repaired design
/// (`docs/repaired_design.md` §3).
const PROVEN_OBSERVED: &str = "Proven (claims rp-04 … rp-11 of the verification, section 3): the observer's error \
dynamics are the paper's (ob-05)/(ob-12) exactly with the correction (rp-04); on the inner loop's sliding set the \
position offsets obey ė = −γ(L+B)e for identical arms (rp-05 … rp-08), so they decay at the rate γ·min Re λ(L+B); \
for different arms a forcing proportional to the leader's velocity remains (rp-11). Not proven: the stability of the \
whole closed loop with the correction (the correction's ẅ enters the sliding variable's dynamics, and k_c3 > z̄₀ does \
not cover it); the rule for γ (rp-09) and the saturation (rp-12) are observed choices. Observed, not proven: the \
runs below, the maps of section 7 and the seeded random cases of toolkit/tests/sim_repair.rs.";

/// What is proven and what is only observed about the heterogeneous design
/// (`docs/heterogeneous_design.md` §2).
const HETEROGENEOUS_PROVEN_OBSERVED: &str = "Proven (claims hd-01 … hd-06, section 3): the leader observer's error \
obeys ė = (I ⊗ S − μ(L+B) ⊗ I)e, Hurwitz for every μ > 0 (hd-02, hd-02-hurwitz); with the feed-forward ẇ_ff = \
z_i(q̂₀, q̂̇₀) − z₀(q̂₀, q̂̇₀) and its rate added to v, the consensus q_i ≡ q₀ is an exact solution for arms that differ \
(hd-03), and for identical arms the design is the repaired one (hd-06). Not proven: the stability of the whole loop. \
A model error is not covered (hd-07 fails, as it should; docs/heterogeneous_design.md §4). Observed, not proven: the \
runs below and the seeded random cases of toolkit/tests/sim_heterogeneous.rs (48 of 50 within 2e-2 rad).";

/// One comparison of designs: its section heading (number, anchor, title), the paragraph
/// that says which runs, and what is proven and observed.
pub struct DesignsText {
    /// `8`.
    pub number: u32,
    /// `designs`.
    pub anchor: &'static str,
    /// The heading's text.
    pub title: &'static str,
    /// Which designs, in HTML.
    pub runs: String,
    /// What is proven and what is observed, plain text.
    pub proven: &'static str,
}

fn designs_section(o: &mut String, c: &Comparison, figs: &[Figure], text: &DesignsText) {
    let d = &c.data;
    let _ = writeln!(
        o,
        "<h2 id=\"{}\">{}. {}</h2>",
        text.anchor, text.number, text.title
    );
    let theorem = match c.runs[0]
        .1
        .summary
        .theorem
        .assessment
        .as_ref()
        .and_then(|a| a.satisfied)
    {
        Some(true) => "satisfy Theorem 1",
        _ => "do not satisfy Theorem 1",
    };
    let _ = writeln!(
        o,
        "<p>The scenario above with k_c2 = {} (gains that {theorem}; the other gains, the graph, the leader and the \
initial state unchanged; arms: {}), {} s, DoPri5 (rtol 1e-6, atol 1e-8), with {}; γ = {} (the proposal rp-09), \
saturation 0.5 rad (rp-12). Data: <a href=\"{}.json\">{}.json</a>.</p>\n<p>{}</p>",
        num(d.kc2),
        esc(&d.arms),
        num(d.horizon),
        text.runs,
        num(d.gamma),
        text.anchor,
        text.anchor,
        esc(text.proven),
    );
    for f in figs {
        figure_html(o, f);
    }
    let mut rows = Vec::new();
    for group in &d.designs {
        for r in &group.followers {
            let ok = |v: f64| {
                let class = if v <= designs::THRESHOLD {
                    "ok"
                } else {
                    "fails"
                };
                format!("<span class=\"{class}\">{}</span>", num(v))
            };
            rows.push(vec![
                esc(&r.id),
                group.design.into(),
                ok(r.position_tail),
                num(r.x_tail),
                num(r.z_tail),
                num(r.observer_tail),
                r.position_rate.map_or("—".into(), num),
                num(r.peak_torque),
            ]);
        }
    }
    let _ = writeln!(
        o,
        "<p>Per follower, max over the last tenth of the horizon; position in green when at most {} rad (the issue's \
target with tanh ε = 0.01). The x error is each design's own criterion (summary.json's <code>design.x_error</code>): \
‖x_i − x_0‖ for the paper's design, ‖x_i − w_i − x_0‖ for the others.</p>",
        num(designs::THRESHOLD)
    );
    table(
        o,
        &[
            "follower",
            "design",
            "‖q_i − q_0‖ (rad)",
            "x error",
            "‖z_i − z_0‖",
            "‖ẑ_i − z_i‖",
            "fitted decay rate of ‖q_i − q_0‖ (1/s)",
            "peak ‖τ_i‖ (N·m)",
        ],
        &rows,
    );
    let last = d.designs.last().map_or(&[][..], |g| &g.followers[..]);
    let measured: Vec<String> = last
        .iter()
        .map(|r| r.position_rate.map_or("—".into(), num))
        .collect();
    let _ = writeln!(
        o,
        "<p>Decay rate of the position error: predicted γ·min Re λ(L+B) = {} × {} = {} 1/s (rp-07: the reduced outer \
loop, which ignores the finite k_c2, the observer and the tanh layer); measured for the {} design (the summary's \
exponential fit to the envelope of ‖q_i − q_0‖, from its peak to ten times its tail value) {} 1/s for followers {}. \
The paper's design has no such rate: its offsets are constant.</p>",
        num(d.gamma),
        num(d.min_re_lambda),
        num(d.predicted_rate),
        d.designs.last().map_or("", |g| g.design),
        measured.join(", "),
        last.iter()
            .map(|r| esc(&r.id))
            .collect::<Vec<_>>()
            .join(", "),
    );
}

/// The caption of a position-convergence map.
fn position_caption(sw: &SweepResult) -> String {
    let n = sw.config.initial_conditions as usize;
    let count = |k: usize| {
        sw.cells
            .iter()
            .filter(|c| c.count(Criterion::Position) == k)
            .count()
    };
    let design = match sw.design {
        crate::sim::correction::Design::Paper => "the paper's design (the runs of the map above)",
        crate::sim::correction::Design::Repaired { .. } => {
            "the repaired design (γ \"auto\", saturation 0.5 rad)"
        }
        crate::sim::correction::Design::Heterogeneous { .. } => {
            "the heterogeneous design on arms that differ (γ, μ \"auto\", saturation 0.5 rad)"
        }
    };
    format!(
        "Position convergence of {design}: {} × {} cells, {n} initial conditions each; {} cells with every initial \
condition converging in q, {} with none.",
        sw.kc2.len(),
        sw.kappa.len(),
        count(n),
        count(0),
    )
}

fn sweep_caption(sw: &SweepResult, region: &Region) -> String {
    let n = sw.config.initial_conditions as usize;
    let all = |c: &&super::convergence_map::Cell| c.converged() == n;
    let all_ref = |c: &&&super::convergence_map::Cell| c.converged() == n;
    let inside: Vec<_> = sw.cells.iter().filter(|c| c.guaranteed).collect();
    let outside_ok = sw
        .cells
        .iter()
        .filter(|c| !c.guaranteed)
        .filter(all)
        .count();
    let outside = sw.cells.len() - inside.len();
    let min_ok = sw
        .cells
        .iter()
        .filter(all)
        .map(|c| c.kc2)
        .fold(f64::INFINITY, f64::min);
    let mut text = format!(
        "{} × {} cells, {n} initial conditions each. Inside the theorem's sufficient region (optimal P): {} cells, {} of them converged for every initial condition. Outside it: {} cells, {} of them converged for every initial condition — the sufficient condition's conservatism.",
        sw.kc2.len(),
        sw.kappa.len(),
        inside.len(),
        inside.iter().filter(all_ref).count(),
        outside,
        outside_ok,
    );
    if min_ok.is_finite() {
        let _ = write!(text, " The smallest k_c2 on the grid that converged everywhere is {}, against a smallest bound of {} (optimal P, κ*).", num(min_ok), num(region.bound(1, elsync_gains::optimal_kappa())));
    }
    if !region.kc3_holds() {
        let _ = write!(text, " Note: k_c3 = {} ≤ z̄₀ = {}, so the theorem guarantees no cell at all; the curves show where the k_c2 condition alone would be met.", num(region.gains.kc3), num(region.zbar0));
    }
    text
}

/// The gains section's data: followers, B, H, σ̄ and both P analyses, without the SDP's wall
/// time (machine-dependent, so it would make the committed report irreproducible).
fn gains_data(inp: &Inputs) -> Result<serde_json::Value, ReportError> {
    let a = &inp.analysis;
    let mut v = serde_json::json!({
        "followers": inp.graph.followers.iter().map(|f| f.0.as_str()).collect::<Vec<_>>(),
        "pinning": a.matrices.pinning(),
        "h": a.h,
        "sigma_max": a.sigma_max,
        "lemma2": a.lemma2,
        "optimal": a.optimal,
    });
    if let Some(solve) = v
        .pointer_mut("/optimal/sdp/solve")
        .and_then(|s| s.as_object_mut())
    {
        solve.remove("solve_time_s");
    }
    Ok(v)
}
