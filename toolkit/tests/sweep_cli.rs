//! `elsync sweep` through the binary: exit codes, the output directory, resuming after an
//! interruption (simulated by a directory that holds only some chunk files, one of them
//! tampered with to prove it is not rerun), and that a bad cell stops everything before
//! anything runs.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::{json, Value};

fn elsync(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_elsync"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("elsync-sweep-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// 150 cells (3 chunks of 64, 64, 22) of 0.02 s of RK4 at 2 ms: 10 steps each.
fn spec() -> Value {
    json!({"base": {"horizon": 0.02, "output": {"csv_interval": 0.01},
                    "mode": {"kind": "continuous", "integrator": {"kind": "rk4", "dt": 2e-3}}},
           "per_cell_seeds": true, "seed": 5,
           "axes": [{"path": "gains.kc2", "range": {"low": 5, "high": 80, "count": 15, "scale": "log"}},
                    {"path": "switching.epsilon", "values": [0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 1.0]}]})
}

fn write_spec(dir: &Path, spec: &Value) -> String {
    let file = dir.join("spec.json");
    std::fs::write(&file, spec.to_string()).unwrap();
    file.to_str().unwrap().to_string()
}

fn read(path: PathBuf) -> Vec<u8> {
    std::fs::read(path).unwrap()
}

#[test]
fn a_sweep_writes_one_row_per_cell_and_resumes_without_rerunning_done_chunks() {
    let dir = scratch("resume");
    let file = write_spec(&dir, &spec());
    let (full, part) = (dir.join("full"), dir.join("part"));
    let (code, out, err) = elsync(&[
        "sweep",
        &file,
        "--out",
        full.to_str().unwrap(),
        "--jobs",
        "2",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("150 cells (150 run, 0 already done)"), "{out}");
    let csv = String::from_utf8(read(full.join("sweep.csv"))).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 151);
    let header: Vec<&str> = lines[0].split(',').collect();
    for column in [
        "cell",
        "status",
        "param.gains.kc2",
        "param.switching.epsilon",
        "agents.1.errors.position.tail_max",
        "agents.4.errors.z.converged",
        "agents.2.peak_torque",
        "theorem.assessment.kc2_margin",
        "stats.steps",
    ] {
        assert!(header.contains(&column), "no {column} in {header:?}");
    }
    assert!(lines[1].starts_with("0,ok,"), "{}", lines[1]);
    assert!(lines[150].starts_with("149,ok,"), "{}", lines[150]);

    // An interrupted run: the first chunk is done (tampered with so that rerunning it would
    // show), the second was never written, the third is done.
    let chunks = part.join("chunks");
    std::fs::create_dir_all(&chunks).unwrap();
    std::fs::copy(
        full.join("sweep-manifest.json"),
        part.join("sweep-manifest.json"),
    )
    .unwrap();
    let first = String::from_utf8(read(full.join("chunks/chunk-000000000.json"))).unwrap();
    assert!(first.contains("[\"ok\"]"), "{first:.200}");
    let tampered = first.replacen("[\"ok\"]", "[\"ok-resumed\"]", 1);
    std::fs::write(chunks.join("chunk-000000000.json"), tampered).unwrap();
    std::fs::copy(
        full.join("chunks/chunk-000000128.json"),
        chunks.join("chunk-000000128.json"),
    )
    .unwrap();
    let (code, out, err) = elsync(&["sweep", &file, "--out", part.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("150 cells (64 run, 86 already done)"), "{out}");
    let resumed = String::from_utf8(read(part.join("sweep.csv"))).unwrap();
    assert!(resumed.lines().nth(1).unwrap().starts_with("0,ok-resumed,"));
    assert_eq!(
        resumed.replacen("ok-resumed", "ok", 1),
        csv,
        "a resumed sweep has the bytes of an uninterrupted one"
    );
    assert_eq!(
        read(part.join("chunks/chunk-000000064.json")),
        read(full.join("chunks/chunk-000000064.json"))
    );

    // A finished directory: nothing runs again.
    let (code, out, _) = elsync(&["sweep", &file, "--out", full.to_str().unwrap()]);
    assert_eq!(code, 0);
    assert!(out.contains("(0 run, 150 already done)"), "{out}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_npz_file_has_every_column_of_the_csv() {
    let dir = scratch("npz");
    let mut small = spec();
    small["axes"][1]["values"] = json!([0.1]);
    let file = write_spec(&dir, &small);
    let out = dir.join("out");
    let (code, _, err) = elsync(&["sweep", &file, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let csv = String::from_utf8(read(out.join("sweep.csv"))).unwrap();
    let npz = read(out.join("sweep.npz"));
    for column in csv.lines().next().unwrap().split(',') {
        let entry = format!("{column}.npy");
        assert!(
            npz.windows(entry.len()).any(|w| w == entry.as_bytes()),
            "no {entry} in the archive"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn without_out_the_csv_goes_to_stdout() {
    let dir = scratch("stdout");
    let mut small = spec();
    small["axes"][0]["range"]["count"] = json!(2);
    small["axes"][1]["values"] = json!([0.1]);
    let (code, out, err) = elsync(&["sweep", &write_spec(&dir, &small)]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.lines().count(), 3, "{out}");
    assert!(
        out.starts_with("cell,status,error,param.gains.kc2,"),
        "{out:.100}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let dir = scratch("bad");
    let mut bad = spec();
    bad["axes"][1]["values"] = json!([0.1, -0.5]);
    let file = write_spec(&dir, &bad);
    let out = dir.join("out");
    let (code, _, err) = elsync(&["sweep", &file, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("cell 1 (gains.kc2 = 5.0, switching.epsilon = -0.5)"),
        "{err}"
    );
    assert!(err.contains("`switching.epsilon`"), "{err}");
    assert!(!out.exists(), "nothing is written for a bad cell");

    for (args, needle) in [
        (vec!["sweep", "/nonexistent/spec.json"], "cannot read"),
        (vec!["sweep", &file, "--jobs", "0"], "--jobs"),
    ] {
        let (code, _, err) = elsync(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    std::fs::write(dir.join("broken.json"), "{\"axes\": [").unwrap();
    let (code, _, err) = elsync(&["sweep", dir.join("broken.json").to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("broken.json:1:"), "{err}");

    // Another sweep's directory is refused.
    let good = write_spec(&dir, &{
        let mut s = spec();
        s["axes"][1]["values"] = json!([0.1]);
        s
    });
    let (code, _, err) = elsync(&["sweep", &good, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let mut other = spec();
    other["axes"][1]["values"] = json!([0.2]);
    let other = {
        let f = dir.join("other.json");
        std::fs::write(&f, other.to_string()).unwrap();
        f
    };
    let (code, _, err) = elsync(&[
        "sweep",
        other.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("another sweep"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A `chunks` symlink inside `--out` is refused (exit 2): no chunk is written through it.
#[test]
fn a_symlinked_chunks_directory_is_refused() {
    let dir = scratch("symlink");
    let mut small = spec();
    small["axes"][0]["range"]["count"] = json!(2);
    small["axes"][1]["values"] = json!([0.1]);
    let file = write_spec(&dir, &small);
    let (out, outside) = (dir.join("out"), dir.join("outside"));
    std::fs::create_dir_all(&out).unwrap();
    std::fs::create_dir_all(&outside).unwrap();
    std::os::unix::fs::symlink(&outside, out.join("chunks")).unwrap();
    let (code, _, err) = elsync(&["sweep", &file, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("symbolic link"), "{err}");
    assert_eq!(std::fs::read_dir(&outside).unwrap().count(), 0);
    std::fs::remove_dir_all(&dir).unwrap();
}
