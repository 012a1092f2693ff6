//! The binary under hostile conditions (issue 12): closed and full stdout, `--out`
//! directories with symlinks and unwritable entries, extreme gains, Lemma 2's counterexample.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn elsync() -> Command {
    Command::new(env!("CARGO_BIN_EXE_elsync"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("elsync-robust-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A short scenario (0.5 s of the paper's example) in `dir`.
fn short_scenario(dir: &Path, extra: &str) -> PathBuf {
    let file = dir.join("scenario.json");
    std::fs::write(&file, format!("{{\"horizon\": 0.5{extra}}}")).unwrap();
    file
}

fn stderr_of(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn a_closed_stdout_ends_every_subcommand_quietly() {
    let dir = scratch("pipe");
    let scenario = short_scenario(&dir, "");
    let out_dir = dir.join("report");
    let runs: [Vec<&str>; 3] = [
        vec!["gains", "--json"],
        vec![
            "simulate",
            "--json",
            "--scenario",
            scenario.to_str().unwrap(),
        ],
        vec![
            "report",
            "--scenario",
            scenario.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
            "--grid",
            "1",
            "--initial-conditions",
            "1",
        ],
    ];
    for args in runs {
        let mut child = elsync()
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take()); // the reader goes away before anything is written
        let out = child.wait_with_output().unwrap();
        assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr_of(&out));
        assert!(stderr_of(&out).is_empty(), "{args:?}: {}", stderr_of(&out));
    }
}

#[test]
fn a_full_stdout_is_exit_1_with_a_message_for_every_subcommand() {
    let dir = scratch("full");
    let scenario = short_scenario(&dir, "");
    let out_dir = dir.join("report");
    let runs: [Vec<&str>; 3] = [
        vec!["gains"],
        vec!["simulate", "--scenario", scenario.to_str().unwrap()],
        vec![
            "report",
            "--scenario",
            scenario.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
            "--grid",
            "1",
            "--initial-conditions",
            "1",
        ],
    ];
    for args in runs {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = elsync().args(&args).stdout(full).output().unwrap();
        let err = stderr_of(&out);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains("No space left") && !err.contains("panicked"),
            "{err}"
        );
    }
}

#[cfg(unix)]
#[test]
fn a_symlink_in_out_is_replaced_and_its_target_untouched() {
    let dir = scratch("symlink");
    let scenario = short_scenario(&dir, "");
    let out_dir = dir.join("out");
    std::fs::create_dir_all(&out_dir).unwrap();
    let outside = dir.join("precious.txt");
    std::fs::write(&outside, "precious").unwrap();
    std::os::unix::fs::symlink(&outside, out_dir.join("summary.json")).unwrap();
    let out = elsync()
        .args(["simulate", "--scenario", scenario.to_str().unwrap()])
        .args(["--out", out_dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr_of(&out));
    assert_eq!(std::fs::read_to_string(&outside).unwrap(), "precious");
    let summary = std::fs::read_to_string(out_dir.join("summary.json")).unwrap();
    assert!(summary.contains("\"agents\""), "{summary}");
}

#[test]
fn a_failing_out_file_leaves_the_old_files_and_is_exit_2() {
    let dir = scratch("partial");
    let scenario = short_scenario(&dir, "");
    let out_dir = dir.join("out");
    std::fs::create_dir_all(out_dir.join("timeseries.csv")).unwrap(); // cannot be replaced
    std::fs::write(out_dir.join("summary.json"), "old").unwrap();
    let out = elsync()
        .args(["simulate", "--scenario", scenario.to_str().unwrap()])
        .args(["--out", out_dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", stderr_of(&out));
    assert!(
        stderr_of(&out).contains("timeseries.csv"),
        "{}",
        stderr_of(&out)
    );
    assert_eq!(
        std::fs::read_to_string(out_dir.join("summary.json")).unwrap(),
        "old"
    );
    let names: Vec<_> = std::fs::read_dir(&out_dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 2, "no staging directory left: {names:?}");
}

#[test]
fn gains_at_the_limit_give_finite_json() {
    for flag in ["--kappa", "--kc1", "--kc2", "--kc3", "--ko1", "--ko2"] {
        let out = elsync()
            .args(["gains", "--json", flag, "1e6"])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0), "{flag}: {}", stderr_of(&out));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let h = &v["h"];
        assert!(
            h.as_array().unwrap().iter().all(|x| x.is_f64()),
            "{flag}: {h}"
        );
        let text = String::from_utf8_lossy(&out.stdout);
        for block in v["p"].as_array().unwrap() {
            for key in ["lambda_max_p", "lambda_min_q"] {
                assert!(block[key].is_f64(), "{flag}: {key} in {text}");
            }
        }
        for (flag2, value) in [(flag, "1e154"), (flag, "1e308")] {
            let out = elsync().args(["gains", flag2, value]).output().unwrap();
            assert_eq!(out.status.code(), Some(2), "{flag2} {value}");
            assert!(
                stderr_of(&out).contains(&format!("({flag2})")),
                "{}",
                stderr_of(&out)
            );
        }
    }
}

#[test]
fn report_on_lemma2s_counterexample_uses_the_corrected_p() {
    let dir = scratch("counterexample");
    // The graph of gains/tests/exact.rs's lemma2_counterexample: Lemma 2's Q is indefinite.
    let file = dir.join("scenario.json");
    std::fs::write(
        &file,
        r#"{"horizon": 1, "graph": {"leader": 0, "followers": [1, 2, 3], "edges": [
            {"from": 0, "to": 1}, {"from": 2, "to": 1}, {"from": 3, "to": 1},
            {"from": 1, "to": 2}, {"from": 3, "to": 2}, {"from": 2, "to": 3}]}}"#,
    )
    .unwrap();
    let out_dir = dir.join("out");
    let out = elsync()
        .args(["report", "--scenario", file.to_str().unwrap()])
        .args([
            "--out",
            out_dir.to_str().unwrap(),
            "--grid",
            "2",
            "--initial-conditions",
            "1",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr_of(&out));
    let html = std::fs::read_to_string(out_dir.join("index.html")).unwrap();
    assert!(html.contains("corrected P"), "the page names the P it used");
}

#[test]
fn an_explicit_initial_q_of_1e300_is_refused_before_the_run() {
    let dir = scratch("initial");
    let agents: Vec<String> = (1..=4)
        .map(|i| {
            format!(
                "\"{i}\": {{\"q\": [{}, 0]}}",
                if i == 2 { "1e300" } else { "0" }
            )
        })
        .collect();
    let file = short_scenario(
        &dir,
        &format!(
            ", \"initial\": {{\"kind\": \"explicit\", \"agents\": {{{}}}}}",
            agents.join(", ")
        ),
    );
    let out = elsync()
        .args(["simulate", "--scenario", file.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", stderr_of(&out));
    assert!(
        stderr_of(&out).contains("initial.agents.2.q"),
        "{}",
        stderr_of(&out)
    );
}
