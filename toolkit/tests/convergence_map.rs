//! The report's convergence map is one instance of a general sweep: the committed
//! spec `examples/sweeps/convergence_map.json` is the map's grid (20 κ × 20 k_c2 cell
//! centres × 4 initial-condition seeds, the map's horizon, integrator and threshold), and
//! `elsync sweep` on it reproduces the committed report's verdicts (`reports/paper/sweep.json`).
//!
//! The full grid is 1,600 runs of 10 s (≈ 2 min of CPU): too slow for a test, so the test
//! runs every 23rd cell of it (70 runs; 23 is prime to the 4 seeds and the 20 cells of each
//! axis, so every seed, κ and k_c2 column is hit); `scripts/convergence-map-sweep` runs the
//! whole grid and compares every run.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::csv::first_record;
use elsync::report::{map_spec, SweepConfig};
use elsync::sim::correction::Design;
use elsync::sim::scenario::Scenario;
use serde_json::{json, Value};

const STRIDE: usize = 23;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn read_json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).expect("JSON")
}

#[test]
fn the_committed_spec_is_the_reports_map() {
    let spec = map_spec(&Scenario::default(), &SweepConfig::default(), Design::Paper)
        .expect("the map's spec");
    let committed = read_json(&root().join("examples/sweeps/convergence_map.json"));
    assert_eq!(
        serde_json::to_value(&spec).expect("JSON"),
        committed,
        "examples/sweeps/convergence_map.json is stale: regenerate it with \
         `cargo run --release -p elsync --example convergence_map_spec`"
    );
    // Its grid is the committed report's grid, value for value.
    let map = read_json(&root().join("reports/paper/sweep.json"));
    assert_eq!(committed["axes"][0]["values"], map["kappa"]);
    assert_eq!(committed["axes"][1]["values"], map["kc2"]);
    assert_eq!(committed["axes"][2]["values"], json!([1, 2, 3, 4]));
}

/// The largest value of the columns `agents.<id>.errors.<name>.tail_max` for `names`.
fn worst(header: &[String], row: &[String], names: &[&str]) -> f64 {
    header
        .iter()
        .zip(row)
        .filter(|(c, _)| {
            c.starts_with("agents.")
                && names
                    .iter()
                    .any(|n| c.ends_with(&format!(".errors.{n}.tail_max")))
        })
        .map(|(_, v)| v.parse::<f64>().expect("a tail max"))
        .fold(0.0, f64::max)
}

#[test]
fn elsync_sweep_reproduces_the_committed_maps_verdicts() {
    let mut spec = read_json(&root().join("examples/sweeps/convergence_map.json"));
    let axes: Vec<Vec<Value>> = (0..3)
        .map(|a| {
            spec["axes"][a]["values"]
                .as_array()
                .expect("values")
                .clone()
        })
        .collect();
    let (nk, nc, ns) = (axes[0].len(), axes[1].len(), axes[2].len());
    assert_eq!((nk, nc, ns), (20, 20, 4));
    // Every STRIDE-th cell of the grid (κ slowest, then k_c2, then the seed) as a list.
    let picked: Vec<usize> = (0..nk * nc * ns).step_by(STRIDE).collect();
    let index = |k: usize| [k / (nc * ns), k / ns % nc, k % ns];
    for (a, axis) in axes.iter().enumerate() {
        spec["axes"][a]["values"] = picked.iter().map(|&k| axis[index(k)[a]].clone()).collect();
    }
    spec["sampling"] = json!({"kind": "list"});
    let dir = std::env::temp_dir().join(format!("elsync-convergence-map-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let file = dir.join("subset.json");
    std::fs::write(&file, spec.to_string()).expect("write the subset");
    let out = Command::new(env!("CARGO_BIN_EXE_elsync"))
        .args(["sweep", file.to_str().expect("utf-8")])
        .output()
        .expect("the binary runs");
    std::fs::remove_dir_all(&dir).expect("cleanup");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = String::from_utf8(out.stdout).expect("utf-8");
    let mut lines = csv.lines();
    let header = first_record(lines.next().expect("a header"));
    let col = |name: &str| header.iter().position(|c| c == name).expect(name);
    let map = read_json(&root().join("reports/paper/sweep.json"));
    let threshold = map["config"]["threshold"].as_f64().expect("threshold");
    let rows: Vec<Vec<String>> = lines.map(first_record).collect();
    assert_eq!(rows.len(), picked.len());
    for (row, &k) in rows.iter().zip(&picked) {
        let [j, i, s] = index(k);
        let run = &map["cells"][j * nc + i]["runs"][s];
        assert_eq!(row[col("param.initial.seed")], run["seed"].to_string());
        let finished = row[col("status")] == "ok";
        assert_eq!(!finished, run["diverged"], "cell {k}");
        if !finished {
            continue;
        }
        let (tail, position) = (
            worst(&header, row, &["x", "z"]),
            worst(&header, row, &["position"]),
        );
        assert_eq!(
            tail <= threshold,
            run["converged"],
            "cell {k}: x, z tail {tail}"
        );
        assert_eq!(
            position <= threshold,
            run["position_converged"],
            "cell {k}: position tail {position}"
        );
        // The criterion's quantity itself, to scripts/check-report's tolerance (a relative
        // 0.5: rounding-level changes of the simulator move this oscillating tail maximum
        // through the adaptive step sequence; on the committing machine it is identical).
        let committed = run["worst_tail"].as_f64().expect("worst_tail");
        assert!(
            (tail - committed).abs() <= 0.5 * tail.max(committed),
            "cell {k}: worst tail {tail} vs committed {committed}"
        );
    }
}
