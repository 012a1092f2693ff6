//! `elsync sweep` through the binary: exit codes, the output directory, resuming after an
//! interruption (simulated by a directory that holds only some chunk files; a tampered chunk
//! is found and rerun), that a bad cell stops everything before anything runs, and the
//! findings of a hostile pass (a foreign directory, a closed stdout, a corrupt manifest,
//! stdin as the spec, error positions inside `base`).

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::cli::{elsync, elsync_bounded};
use serde_json::{json, Value};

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

/// Writes a test's spec (which the schema must take: the tests' bad specs are bad in their
/// values, not their shape).
fn write_spec(dir: &Path, spec: &Value) -> String {
    common::json_schema::assert_valid("schemas/sweep.schema.json", spec, "a test's spec");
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

    // An interrupted run: the first and third chunks are done, the second was never
    // written; the first's modification time shows it is not rewritten.
    let chunks = part.join("chunks");
    std::fs::create_dir_all(&chunks).unwrap();
    std::fs::copy(
        full.join("sweep-manifest.json"),
        part.join("sweep-manifest.json"),
    )
    .unwrap();
    for name in ["chunk-000000000.json", "chunk-000000128.json"] {
        std::fs::copy(full.join("chunks").join(name), chunks.join(name)).unwrap();
    }
    let before = std::fs::metadata(chunks.join("chunk-000000000.json"))
        .unwrap()
        .modified()
        .unwrap();
    let (code, out, err) = elsync(&["sweep", &file, "--out", part.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("150 cells (64 run, 86 already done)"), "{out}");
    assert_eq!(
        std::fs::metadata(chunks.join("chunk-000000000.json"))
            .unwrap()
            .modified()
            .unwrap(),
        before
    );
    assert_eq!(
        read(part.join("sweep.csv")),
        csv.as_bytes(),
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
        err.contains("cell 1 (gains.kc2 = 5, switching.epsilon = -0.5)"),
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

/// A chunk whose values were edited (a NaN, a changed number, a changed status) fails its
/// check and is rerun, with a warning naming it; the result is the uninterrupted one.
#[test]
fn a_tampered_chunk_is_found_and_rerun() {
    let dir = scratch("tampered");
    let mut small = spec();
    small["axes"][1]["values"] = json!([0.1, 0.2, 0.3, 0.4, 0.5]);
    let file = write_spec(&dir, &small);
    let out = dir.join("out");
    let (code, _, err) = elsync(&["sweep", &file, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let csv = read(out.join("sweep.csv"));
    let chunk = out.join("chunks/chunk-000000000.json");
    let original = String::from_utf8(read(chunk.clone())).unwrap();
    let number = original.find("\"0.").expect("a float in the chunk");
    let end = number + 1 + original[number + 1..].find('"').unwrap();
    for tampered in [
        format!("{}\"NaN\"{}", &original[..number], &original[end + 1..]),
        format!("{}\"9.{}", &original[..number], &original[number + 3..]),
        original.replacen("[\"ok\"]", "[\"ok-forged\"]", 1),
    ] {
        std::fs::write(&chunk, &tampered).unwrap();
        let (code, out_text, err) = elsync(&["sweep", &file, "--out", out.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
        assert!(out_text.contains("(64 run, 11 already done)"), "{out_text}");
        assert!(
            err.contains("chunk chunk-000000000.json failed its check"),
            "{err}"
        );
        assert_eq!(read(out.join("sweep.csv")), csv);
        assert_eq!(read(chunk.clone()), original.as_bytes());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Replaces `file` by a FIFO (`"fifo"`) or a symbolic link to /dev/zero (`"zero"`).
fn plant(file: &Path, kind: &str) {
    std::fs::remove_file(file).unwrap();
    match kind {
        "fifo" => assert!(Command::new("mkfifo").arg(file).status().unwrap().success()),
        _ => std::os::unix::fs::symlink("/dev/zero", file).unwrap(),
    }
}

/// Files read back from `--out` get an input file's checks (a regular file, a size cap, no
/// link out of the directory): a chunk that is a FIFO or a link to /dev/zero fails its
/// check and is rerun by `sweep` and named by `report --sweep`; such a manifest is an
/// `--out` error of both. Before, each blocked forever or read until memory ran out. A
/// link that stays inside the directory is read.
#[test]
fn files_read_back_from_out_are_checked_like_inputs() {
    let dir = scratch("read-back");
    let file = write_spec(&dir, &tiny());
    let out = dir.join("out");
    let out_arg = out.to_str().unwrap();
    let report = dir.join("report");
    let report_arg = report.to_str().unwrap();
    assert_eq!(elsync(&["sweep", &file, "--out", out_arg]).0, 0);
    let chunk = out.join("chunks/chunk-000000000.json");
    let original = read(chunk.clone());
    for kind in ["fifo", "zero"] {
        plant(&chunk, kind);
        let (code, _, err) =
            elsync_bounded(&["report", "--sweep", out_arg, "--out", report_arg], 60);
        assert_eq!(code, 2, "{kind}: {err}");
        assert!(err.contains("chunk-000000000.json"), "{kind}: {err}");
        let (code, _, err) = elsync_bounded(&["sweep", &file, "--out", out_arg], 60);
        assert_eq!(code, 0, "{kind}: {err}");
        assert!(
            err.contains("chunk chunk-000000000.json failed its check"),
            "{kind}: {err}"
        );
        assert_eq!(read(chunk.clone()), original, "{kind}");
    }
    let manifest = out.join("sweep-manifest.json");
    let manifest_text = read(manifest.clone());
    for kind in ["fifo", "zero"] {
        plant(&manifest, kind);
        for args in [
            vec!["sweep", &file, "--out", out_arg],
            vec!["report", "--sweep", out_arg, "--out", report_arg],
        ] {
            let (code, _, err) = elsync_bounded(&args, 60);
            assert_eq!(code, 2, "{kind} {args:?}: {err}");
            assert!(
                err.contains("sweep-manifest.json"),
                "{kind} {args:?}: {err}"
            );
        }
    }
    std::fs::remove_file(&manifest).unwrap();
    std::fs::write(&manifest, &manifest_text).unwrap();
    std::fs::rename(&chunk, out.join("kept.json")).unwrap();
    std::os::unix::fs::symlink("../kept.json", &chunk).unwrap();
    let (code, text, err) = elsync_bounded(&["sweep", &file, "--out", out_arg], 60);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("(0 run, 2 already done)"), "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Specs that differ only in how their paths are spelt (a dotted path, a JSON pointer, `~1`
/// for a `/`) are the same sweep: an interrupted `--out` resumes under either spelling with
/// the same bytes (before, the other spelling was refused as "another sweep").
#[test]
fn a_respelt_path_resumes_the_same_sweep() {
    let dir = scratch("respelt");
    let dotted = tiny();
    let mut pointer = tiny();
    pointer["axes"][0]["path"] = json!("/gains/kc2");
    pointer["axes"][1]["path"] = json!("/switching/epsilon");
    let (a, b) = (dir.join("a.json"), dir.join("b.json"));
    std::fs::write(&a, dotted.to_string()).unwrap();
    std::fs::write(&b, pointer.to_string()).unwrap();
    let out = dir.join("out");
    let out_arg = out.to_str().unwrap();
    let (code, _, err) = elsync(&["sweep", a.to_str().unwrap(), "--out", out_arg]);
    assert_eq!(code, 0, "{err}");
    let csv = read(out.join("sweep.csv"));
    let (code, text, err) = elsync(&["sweep", b.to_str().unwrap(), "--out", out_arg]);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("(0 run, 2 already done)"), "{text}");
    assert_eq!(read(out.join("sweep.csv")), csv);
    // A different field is still another sweep.
    pointer["axes"][0]["path"] = json!("/gains/kc1");
    std::fs::write(&b, pointer.to_string()).unwrap();
    let (code, _, err) = elsync(&["sweep", b.to_str().unwrap(), "--out", out_arg]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("describes another sweep"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A directory with files but no manifest is not a sweep's: refused, its files untouched.
#[test]
fn a_foreign_directory_is_refused_and_left_as_it_was() {
    let dir = scratch("foreign");
    let file = write_spec(&dir, &tiny());
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("sweep.csv"), "precious\n").unwrap();
    let (code, _, err) = elsync(&["sweep", &file, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no sweep-manifest.json"), "{err}");
    assert_eq!(read(out.join("sweep.csv")), b"precious\n");
    assert_eq!(std::fs::read_dir(&out).unwrap().count(), 1);
    // An empty directory is fine.
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let (code, _, err) = elsync(&["sweep", &file, "--out", empty.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A manifest that does not parse is named corrupt, with its line and column.
#[test]
fn a_corrupt_manifest_is_named_corrupt() {
    let dir = scratch("corrupt");
    let file = write_spec(&dir, &tiny());
    let out = dir.join("out");
    let (code, _, err) = elsync(&["sweep", &file, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    std::fs::write(out.join("sweep-manifest.json"), "{\n  \"format\": ,").unwrap();
    let (code, _, err) = elsync(&["sweep", &file, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("sweep-manifest.json:2:13: corrupt sweep manifest"),
        "{err}"
    );
    assert!(!err.contains("another sweep"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// 2 cells of 10 RK4 steps.
fn tiny() -> Value {
    let mut small = spec();
    small["axes"][0]["range"]["count"] = json!(2);
    small["axes"][1]["values"] = json!([0.1]);
    small
}

/// A closed stdout is an error (exit 1, a message), not a silent success; `> /dev/null`
/// is not.
#[test]
fn a_closed_stdout_is_an_error() {
    let dir = scratch("closed");
    let file = write_spec(&dir, &tiny());
    for (redirect, want) in [(">&-", 1), (">/dev/null", 0)] {
        let out = Command::new("sh")
            .arg("-c")
            .arg(format!("exec \"$0\" sweep \"$1\" {redirect}"))
            .arg(env!("CARGO_BIN_EXE_elsync"))
            .arg(&file)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(want), "{redirect}: {err}");
        if want == 1 {
            assert!(err.contains("stdout: closed"), "{err}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `-` reads the spec from stdin; a spec that is not an object says what a spec is; an
/// error inside `base` is at its line and column in the file; nothing is printed before
/// the run when stderr is not a terminal.
#[test]
fn stdin_specs_and_error_positions() {
    use std::io::Write as _;
    let run_stdin = |text: &str| {
        let mut child = Command::new(env!("CARGO_BIN_EXE_elsync"))
            .args(["sweep", "-"])
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        child
            .stdin
            .take()
            .unwrap()
            .write_all(text.as_bytes())
            .unwrap();
        let out = child.wait_with_output().unwrap();
        (
            out.status.code().unwrap_or(-1),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (code, out, err) = run_stdin(&tiny().to_string());
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.lines().count(), 3);
    assert_eq!(err, "", "no plan or progress on a pipe");
    let (code, _, err) = run_stdin("  []");
    assert_eq!(code, 2);
    assert!(
        err.contains("<stdin>:1:3: a sweep spec must be a JSON object with `axes`"),
        "{err}"
    );
    let dir = scratch("positions");
    let file = dir.join("spec.json");
    std::fs::write(
        &file,
        "{\"axes\": [{\"path\": \"gains.kc2\", \"values\": [1]}],\n \"base\": {\"horizon\": 1,\n   \"horizn\": 1}}",
    )
    .unwrap();
    let (code, _, err) = elsync(&["sweep", file.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("spec.json:3:11: unknown field `horizn`"),
        "{err}"
    );
    std::fs::write(
        &file,
        "{\"base\": {\"horizon\": [1]}, \"axes\": [{\"path\": \"gains.kc2\", \"values\": [1]}]}",
    )
    .unwrap();
    let (code, _, err) = elsync(&["sweep", file.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("spec.json:1:21: invalid type"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A new directory whose run fails before any chunk is written keeps no manifest (here the
/// chunks cannot be written: `chunks` became a file, which is not ours and stays).
#[test]
fn a_failed_new_directory_keeps_no_manifest() {
    use elsync::sweep::expand::Expansion;
    use elsync::sweep::store::Store;
    let dir = scratch("failed");
    let e = Expansion::parse(&tiny().to_string(), Path::new("spec.json")).unwrap();
    let out = dir.join("new");
    let store = Store::open(&out, &e).unwrap();
    assert!(out.join("sweep-manifest.json").exists());
    std::fs::write(out.join("chunks"), "not a directory").unwrap();
    let err = store.run(&e, |_| {}, || {}).unwrap_err();
    assert_eq!(err.kind(), elsync::error::ErrorKind::Input, "{err}");
    assert!(!out.join("sweep-manifest.json").exists());
    let left: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, ["chunks"]);
    // An unwritable path leaves nothing either.
    let blocked = dir.join("file");
    std::fs::write(&blocked, "").unwrap();
    assert!(Store::open(&blocked.join("out"), &e).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A negative `--jobs` is named as the flag's bad value (it was "unexpected argument '-1'",
/// as `--kappa -1` once was); 0 and more than 1,024 are out of its range.
#[test]
fn a_bad_jobs_count_names_the_flag() {
    let dir = scratch("jobs");
    let file = write_spec(&dir, &spec());
    for (jobs, needle) in [
        ("-1", "invalid value '-1' for '--jobs <N>'"),
        ("0", "0 is not in 1..=1024"),
        ("1025", "1025 is not in 1..=1024"),
    ] {
        let (code, _, err) = elsync(&["sweep", &file, "--jobs", jobs]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(needle), "--jobs {jobs}: {err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A sweep of an implicit method has the columns of its counts (found: the sparse BDF's
/// `stats.factorisations` was "not among the sweep's columns", exit 1): they are filled
/// for `bdf_sparse` and empty for RK4, in one table.
#[test]
fn implicit_and_explicit_cells_share_one_table() {
    let dir = scratch("implicit");
    let mut spec = tiny();
    spec["axes"] = json!([{"path": "mode.integrator", "values": [
        {"kind": "bdf_sparse", "rtol": 1e-6, "atol": 1e-6},
        {"kind": "rk4", "dt": 2e-3}]}]);
    let file = write_spec(&dir, &spec);
    let (code, out, err) = elsync(&["sweep", &file]);
    assert_eq!(code, 0, "{err}");
    let mut lines = out.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    for name in ["stats.jacobian_evaluations", "stats.factorisations"] {
        let c = header.iter().position(|h| *h == name).expect(name);
        let implicit: u64 = rows[0][c]
            .parse()
            .unwrap_or_else(|_| panic!("{name}: {}", rows[0][c]));
        assert!(implicit >= 1, "{name} = {implicit}");
        assert_eq!(rows[1][c], "", "{name} of the RK4 cell");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A cell whose axis names a field its object does not have is refused with the field named
/// once (it was named twice, "scenario field `X`: scenario field `X`: …").
#[test]
fn a_cell_error_names_its_field_once() {
    let dir = scratch("field-once");
    let spec = json!({"base": {"horizon": 0.3,
                               "mode": {"kind": "sampled", "h": 0.001, "dt": 0.0005},
                               "network": {"default": {}}},
                      "axes": [{"path": "network.default.quantiser.step", "values": [0.1]}]});
    let file = write_spec(&dir, &spec);
    let (code, _, err) = elsync(&["sweep", &file]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.matches("scenario field").count(), 1, "{err}");
    assert!(
        err.contains("`network.default.quantiser.step`: unknown field"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
