//! `elsync report` through the binary: input errors exit with 2 and name what is wrong.

use std::process::Command;

fn report(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_elsync"))
        .arg("report")
        .args(args)
        .output()
        .expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn missing_scenario_file_is_a_usage_error_naming_it() {
    let (code, err) = report(&["--scenario", "no/such/scenario.json", "--out", "unused"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no/such/scenario.json"), "{err}");
}

#[test]
fn invalid_scenario_field_is_named() {
    let dir = std::env::temp_dir().join(format!("elsync-report-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let file = dir.join("bad.json");
    std::fs::write(
        &file,
        r#"{"gains": {"ko1": 3, "ko2": 5, "kc1": 5, "kc2": 6, "kc3": 3, "kappa": 0.5}}"#,
    )
    .expect("write");
    let (code, err) = report(&[
        "--scenario",
        file.to_str().expect("utf-8"),
        "--out",
        dir.to_str().expect("utf-8"),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("kappa"), "{err}");
    assert!(
        !dir.join("index.html").exists(),
        "nothing is written for a bad scenario"
    );
    std::fs::remove_dir_all(&dir).expect("cleanup");
}

#[test]
fn zero_grid_is_rejected() {
    let (code, err) = report(&["--grid", "0"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--grid"), "{err}");
}

/// A temporary directory of this test process.
fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("elsync-report-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// 12 cells of 0.02 s of RK4 at 2 ms: 3 k_c2 × 2 κ × 2 switching kinds (a text axis).
const SMALL_SWEEP: &str = r#"{
  "base": {"horizon": 0.02, "output": {"csv_interval": 0.01, "converged_threshold": 1.5},
           "mode": {"kind": "continuous", "integrator": {"kind": "rk4", "dt": 2e-3}}},
  "axes": [
    {"path": "gains.kc2", "values": [5, 40, 80]},
    {"path": "/gains/kappa", "values": [1.2, 2.0]},
    {"path": "switching.kind", "values": ["tanh", "sat"]}
  ]
}"#;

/// Runs SMALL_SWEEP into `dir/out`.
fn small_sweep(dir: &std::path::Path) -> std::path::PathBuf {
    let spec = dir.join("spec.json");
    std::fs::write(&spec, SMALL_SWEEP).expect("write the spec");
    let out = dir.join("out");
    let status = Command::new(env!("CARGO_BIN_EXE_elsync"))
        .args(["sweep", spec.to_str().expect("utf-8"), "--out"])
        .arg(&out)
        .output()
        .expect("the binary runs");
    assert!(status.status.success(), "{status:?}");
    out
}

/// The SVG of figure `id` in the page.
fn svg_of<'a>(page: &'a str, id: &str) -> &'a str {
    let start = page
        .find(&format!("<figure id=\"{id}\">"))
        .unwrap_or_else(|| panic!("no figure {id}"));
    let end = start + page[start..].find("</figure>").expect("figure end");
    &page[start..end]
}

#[test]
fn a_sweeps_page_has_its_maps_and_marginals_with_the_right_cells() {
    let dir = temp("sweep-page");
    let out = small_sweep(&dir);
    let page_dir = dir.join("page");
    let (code, err) = report(&[
        "--sweep",
        out.to_str().expect("utf-8"),
        "--x",
        "gains.kc2",
        "--y",
        "gains.kappa",
        "--out",
        page_dir.to_str().expect("utf-8"),
    ]);
    assert_eq!(code, 0, "{err}");
    let page = std::fs::read_to_string(page_dir.join("index.html")).expect("index.html");
    // The three maps: 3 × 2 squares each (a square per (k_c2, κ), both switching kinds
    // aggregated), plus the legend's 5 swatches and the white background.
    for id in [
        "fig-sweep-slice",
        "fig-sweep-slice-position",
        "fig-sweep-slice-theorem",
    ] {
        let svg = svg_of(&page, id);
        assert_eq!(svg.matches("<rect").count(), 6 + 5 + 1, "{id}");
        assert!(
            svg.contains("k_c2 bound (theorem)"),
            "{id}: the bound's legend"
        );
    }
    assert!(page.contains("6 squares with cells (3 × 2 levels), 12 cells in all"));
    // The bound is one per κ (the graph and the other gains are fixed): drawn at both.
    assert!(page.contains("The k_c2 bound is drawn at 2 levels of the other axis."));
    // One marginal panel per axis.
    let marginals = svg_of(&page, "fig-sweep-marginals");
    for axis in ["gains.kc2", "gains.kappa", "switching.kind"] {
        assert!(
            marginals.contains(&format!("Marginal over {axis}")),
            "{axis}"
        );
    }
    // The squares' counts against the sweep's own table: a cell converges when every
    // follower's x and z errors converged.
    let csv = std::fs::read_to_string(out.join("sweep.csv")).expect("sweep.csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |name: &str| header.iter().position(|c| *c == name).expect(name);
    let mut expected = std::collections::BTreeMap::new();
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        let converged = header.iter().zip(&f).all(|(c, v)| {
            !(c.ends_with(".errors.x.converged") || c.ends_with(".errors.z.converged"))
                || *v == "true"
        });
        let key = (
            f[col("param.gains.kc2")].to_string(),
            f[col("param.gains.kappa")].to_string(),
        );
        let e = expected.entry(key).or_insert((0, 0));
        e.0 += 1;
        e.1 += usize::from(converged);
    }
    let slice = std::fs::read_to_string(page_dir.join("sweep_slice.csv")).expect("slice");
    let mut slice_lines = slice.lines();
    assert_eq!(
        slice_lines.next(),
        Some("gains.kc2,gains.kappa,cells,converges,position,guaranteed")
    );
    let mut found = 0;
    for line in slice_lines {
        let f: Vec<&str> = line.split(',').collect();
        let (kc2, kappa): (f64, f64) = (f[0].parse().expect("x"), f[1].parse().expect("y"));
        let (cells, converges) = expected
            .iter()
            .find(|((a, b), _)| a.parse::<f64>() == Ok(kc2) && b.parse::<f64>() == Ok(kappa))
            .map(|(_, v)| *v)
            .expect("a square of the table");
        assert_eq!(
            (f[2].parse(), f[3].parse()),
            (Ok(cells), Ok(converges)),
            "{line}"
        );
        found += 1;
    }
    assert_eq!(found, 6);
    let marginal_csv = std::fs::read_to_string(page_dir.join("sweep_marginals.csv")).expect("m");
    assert_eq!(
        marginal_csv.lines().count(),
        1 + 3 + 2 + 2,
        "{marginal_csv}"
    );
    std::fs::remove_dir_all(&dir).expect("cleanup");
}

#[test]
fn a_sweep_of_k_c2_alone_draws_the_bound_on_its_marginal() {
    let dir = temp("sweep-bound");
    let spec = dir.join("spec.json");
    std::fs::write(
        &spec,
        r#"{"base": {"horizon": 0.02, "output": {"csv_interval": 0.01},
             "mode": {"kind": "continuous", "integrator": {"kind": "rk4", "dt": 2e-3}}},
            "axes": [{"path": "gains.kc2", "range": {"low": 5, "high": 200, "count": 4, "scale": "log"}},
                     {"path": "initial.seed", "values": [1, 2]}]}"#,
    )
    .expect("spec");
    let out = dir.join("out");
    let ran = Command::new(env!("CARGO_BIN_EXE_elsync"))
        .args(["sweep", spec.to_str().expect("utf-8"), "--out"])
        .arg(&out)
        .output()
        .expect("runs");
    assert!(ran.status.success(), "{ran:?}");
    // Default axes (k_c2 across, the seed up) and default --out (DIR/report).
    let (code, err) = report(&["--sweep", out.to_str().expect("utf-8")]);
    assert_eq!(code, 0, "{err}");
    let page = std::fs::read_to_string(out.join("report/index.html")).expect("index.html");
    assert!(page.contains("8 squares with cells (4 × 2 levels), 8 cells in all"));
    assert!(
        page.contains("gains.kc2, log scale"),
        "a log range is drawn on a log axis"
    );
    // Every cell has the paper's κ: one bound, drawn as a dashed line on the marginal.
    assert!(
        page.contains("Dashed: the theorem's k_c2 bound (gains.kc2: "),
        "the bound on the k_c2 marginal"
    );
    assert!(svg_of(&page, "fig-sweep-marginals").contains("k_c2 bound (theorem)"));
    std::fs::remove_dir_all(&dir).expect("cleanup");
}

#[test]
fn a_directory_that_is_not_a_sweep_and_a_field_that_is_not_an_axis_exit_2() {
    let dir = temp("sweep-bad");
    let (code, err) = report(&["--sweep", dir.to_str().expect("utf-8")]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--sweep") && err.contains("not the output directory"),
        "{err}"
    );
    assert!(err.contains(dir.to_str().expect("utf-8")), "{err}");
    let out = small_sweep(&dir);
    let sweep = out.to_str().expect("utf-8");
    for flag in ["--x", "--y"] {
        let (code, err) = report(&["--sweep", sweep, flag, "gains.kc3"]);
        assert_eq!(code, 2, "{err}");
        assert!(
            err.contains(&format!("{flag} gains.kc3: not an axis of the sweep"))
                && err.contains("gains.kc2, gains.kappa, switching.kind"),
            "{err}"
        );
    }
    // One axis as both: a map of an axis against itself is refused (it drew a diagonal).
    let (code, err) = report(&["--sweep", sweep, "--x", "gains.kc2", "--y", "/gains/kc2"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--x and --y both name gains.kc2: a map needs two different axes"),
        "{err}"
    );
    // An unwritable --out is named before the sweep's directory is read.
    let (code, err) = report(&["--sweep", sweep, "--out", "/dev/null/x"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.starts_with("error: --out /dev/null/x: "), "{err}");
    assert!(
        !out.join("report").exists(),
        "nothing is written for a bad axis"
    );
    // An unfinished sweep (a chunk file gone) is named, not rendered.
    for chunk in std::fs::read_dir(out.join("chunks")).expect("chunks") {
        std::fs::remove_file(chunk.expect("entry").path()).expect("remove");
    }
    let (code, err) = report(&["--sweep", sweep]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("not finished: cells 0..12 are missing"),
        "{err}"
    );
    // --x belongs to --sweep.
    let (code, err) = report(&["--x", "gains.kc2"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--sweep"), "{err}");
    // The scenario report's flags are refused with --sweep (they would be ignored).
    for flag in ["--grid", "--initial-conditions"] {
        let (code, err) = report(&["--sweep", sweep, flag, "3"]);
        assert_eq!(code, 2, "{flag}: {err}");
        assert!(
            err.contains(flag) && err.contains("--sweep"),
            "{flag}: {err}"
        );
    }
    std::fs::remove_dir_all(&dir).expect("cleanup");
}

/// `--y` alone on the first varied axis: x is the next varied one, not the same axis.
#[test]
fn a_given_y_leaves_x_to_another_axis() {
    let dir = temp("sweep-y");
    let out = small_sweep(&dir);
    let page = dir.join("page");
    let (code, err) = report(&[
        "--sweep",
        out.to_str().expect("utf-8"),
        "--y",
        "gains.kc2",
        "--out",
        page.to_str().expect("utf-8"),
    ]);
    assert_eq!(code, 0, "{err}");
    let slice = std::fs::read_to_string(page.join("sweep_slice.csv")).expect("slice");
    assert!(slice.starts_with("gains.kappa,gains.kc2,cells,"), "{slice}");
    std::fs::remove_dir_all(&dir).expect("cleanup");
}

/// A hostile pass over `--sweep`: a manifest whose cell count was edited to
/// disagree with its spec (0 cells panicked on an empty table) is named, and a `report`
/// entry of the sweep's directory that is a symbolic link (the default output, which wrote
/// the page into the link's target) is refused; an explicit `--out` is still written.
#[test]
fn an_edited_manifest_and_a_symlinked_default_output_are_refused() {
    let dir = temp("sweep-hostile");
    let out = small_sweep(&dir);
    let sweep = out.to_str().expect("utf-8");
    let manifest = out.join("sweep-manifest.json");
    let original = std::fs::read_to_string(&manifest).expect("manifest");
    for cells in ["0", "11", "13"] {
        let edited = original.replace("\"cells\": 12", &format!("\"cells\": {cells}"));
        assert_ne!(edited, original, "the manifest states its cells");
        std::fs::write(&manifest, edited).expect("edit");
        let (code, err) = report(&["--sweep", sweep]);
        assert_eq!(code, 2, "{err}");
        assert!(
            err.contains(&format!("names {cells} cells but its spec has 12")),
            "{err}"
        );
    }
    std::fs::write(&manifest, original).expect("restore");
    let outside = dir.join("outside");
    std::fs::create_dir_all(&outside).expect("outside");
    std::os::unix::fs::symlink(&outside, out.join("report")).expect("symlink");
    let (code, err) = report(&["--sweep", sweep]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("report: a symbolic link inside the sweep's directory"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_dir(&outside).expect("outside").count(),
        0,
        "nothing is written through the link"
    );
    let page = dir.join("page");
    let (code, err) = report(&["--sweep", sweep, "--out", page.to_str().expect("utf-8")]);
    assert_eq!(code, 0, "{err}");
    assert!(page.join("index.html").exists());
    std::fs::remove_dir_all(&dir).expect("cleanup");
}
