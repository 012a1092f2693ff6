//! `elsync report` as a library: the page holds every figure, no NaN anywhere, the output is
//! deterministic (also across thread counts), and the sweep classifies by its stated
//! criterion. Small sweeps and short horizons keep it fast.

use elsync::report::{self, ReportFiles, SweepConfig};
use elsync::sim::scenario::Scenario;

const FIGURES: [&str; 26] = [
    "fig-graph",
    "fig-bound-kappa",
    "fig-varpi",
    "fig-bound-coupling",
    "fig-position",
    "fig-velocity",
    "fig-observer",
    "fig-x",
    "fig-z",
    "fig-torque",
    "fig-sweep",
    "fig-sweep-position",
    "fig-sweep-repaired",
    "fig-sweep-heterogeneous",
    "fig-designs-position",
    "fig-designs-x",
    "fig-designs-z",
    "fig-designs-xhat",
    "fig-designs-zhat",
    "fig-designs-torque",
    "fig-arms-position",
    "fig-arms-x",
    "fig-arms-z",
    "fig-arms-xhat",
    "fig-arms-zhat",
    "fig-arms-torque",
];

fn short() -> Scenario {
    Scenario {
        horizon: 2.0,
        ..Scenario::default()
    }
}

fn small() -> SweepConfig {
    SweepConfig {
        size: 3,
        initial_conditions: 2,
        horizon: 2.0,
        comparison_horizon: 2.0,
        ..SweepConfig::default()
    }
}

fn generate(threads: usize) -> ReportFiles {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool")
        .install(|| report::generate(&short(), &small(), || {}))
        .expect("the paper's scenario reports")
}

fn file<'a>(r: &'a ReportFiles, name: &str) -> &'a str {
    &r.files
        .iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("no {name}"))
        .1
}

#[test]
fn page_has_every_figure_with_svg_text_and_its_data() {
    let r = generate(2);
    let html = file(&r, "index.html");
    for id in FIGURES {
        let start = html
            .find(&format!("<figure id=\"{id}\">"))
            .unwrap_or_else(|| panic!("{id} missing"));
        let body = &html[start..start + html[start..].find("</figure>").expect("closed")];
        assert!(body.contains("<svg"), "{id}: no inline SVG");
        // plotters' SVG backend emits text as <text> elements (no font rasterising).
        assert!(body.contains("<text"), "{id}: no <text> element");
        let data = body
            .rsplit("href=\"")
            .next()
            .and_then(|s| s.split('"').next())
            .expect("a data link");
        assert!(
            r.files.iter().any(|(n, _)| n == data),
            "{id}: data file {data} not written"
        );
    }
    assert!(
        !html.contains("<script"),
        "the page must need no JavaScript"
    );
    // No network resources (the SVG namespace URI is an identifier, not a fetch).
    assert!(
        !html.contains("src=\"http") && !html.contains("href=\"http"),
        "no network resources"
    );
}

#[test]
fn no_nan_or_absolute_path_in_any_file() {
    let r = generate(2);
    for (name, text) in &r.files {
        assert!(
            !text.contains("NaN") && !text.contains("inf,"),
            "{name} has a non-finite value"
        );
        assert!(
            !text.contains("/work/") && !text.contains("/tmp/"),
            "{name} has an absolute path"
        );
        assert!(!text.contains("time_s\""), "{name} has a wall-clock time");
    }
}

#[test]
fn output_is_identical_for_one_and_two_threads() {
    let (a, b) = (generate(1), generate(2));
    assert_eq!(a.files.len(), b.files.len());
    for ((na, ta), (nb, tb)) in a.files.iter().zip(&b.files) {
        assert_eq!(na, nb);
        assert!(ta == tb, "{na} differs between thread counts");
    }
}

#[test]
fn sweep_cells_follow_the_stated_criterion() {
    let r = generate(2);
    // The paper's design on the 3 × 3 grid, the repaired and the heterogeneous design on half
    // of it rounded up (2 × 2).
    for (name, design, n_cells) in [
        ("sweep.json", "paper", 9),
        ("sweep_repaired.json", "repaired", 4),
        ("sweep_heterogeneous.json", "heterogeneous", 4),
    ] {
        let sweep: serde_json::Value = serde_json::from_str(file(&r, name)).expect("JSON");
        assert_eq!(sweep["design"]["kind"], design);
        let threshold = sweep["config"]["threshold"].as_f64().expect("threshold");
        let cells = sweep["cells"].as_array().expect("cells");
        assert_eq!(cells.len(), n_cells);
        for cell in cells {
            let runs = cell["runs"].as_array().expect("runs");
            assert_eq!(runs.len(), 2);
            for run in runs {
                let converged = run["converged"].as_bool().expect("bool");
                let in_q = run["position_converged"].as_bool().expect("bool");
                match (
                    run["worst_tail"].as_f64(),
                    run["worst_position_tail"].as_f64(),
                ) {
                    (Some(tail), Some(q)) => {
                        assert_eq!(converged, tail <= threshold, "{run}");
                        assert_eq!(in_q, q <= threshold, "{run}");
                    }
                    _ => assert!(!converged && !in_q && run["diverged"].as_bool() == Some(true)),
                }
            }
        }
    }
}

#[test]
fn region_bounds_match_the_gains_crate_on_the_paper_graph() {
    // `elsync gains` on the paper's graph prints 39.128504 (Lemma 2's P) and 27.975421 (SDP)
    // at κ*; the report's curve must pass through them (6 printed decimals → 1e-6).
    let r = generate(2);
    let csv = file(&r, "bound_vs_kappa.csv");
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().expect("number")).collect())
        .collect();
    let min = |k: usize| rows.iter().map(|r| r[k]).fold(f64::INFINITY, f64::min);
    // The grid's minimum is above the exact minimum but within the curve's flatness there.
    assert!(min(1) >= 39.128504 - 1e-6 && min(1) < 39.2, "{}", min(1));
    assert!(min(2) >= 27.975421 - 1e-6 && min(2) < 28.1, "{}", min(2));
    let html = file(&r, "index.html");
    assert!(html.contains("39.128504") && html.contains("27.975421"));
}

#[test]
fn varpi_csv_leaves_empty_intervals_blank() {
    let r = generate(2);
    let csv = file(&r, "varpi_vs_kc2.csv");
    let first = csv.lines().nth(1).expect("a row");
    // Just above the optimal P's bound, Lemma 2's interval is still empty.
    assert!(
        first.contains(",,"),
        "first row {first} should have an empty Lemma-2 interval"
    );
}
