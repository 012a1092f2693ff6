//! The binary under hostile conditions: closed and full stdout, `--out`
//! directories with symlinks and unwritable entries, extreme gains, Lemma 2's counterexample.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use common::csv::first_record;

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

/// One run of each subcommand on a short scenario in `dir`: `gains` and `simulate` with `extra`
/// flags, `report` into `dir/report` on the smallest grid.
fn every_subcommand(dir: &Path, extra: &[&str]) -> [Vec<String>; 3] {
    let scenario = short_scenario(dir, "").to_str().unwrap().to_owned();
    let out_dir = dir.join("report").to_str().unwrap().to_owned();
    let owned = |args: &[&str]| args.iter().map(|a| a.to_string()).collect::<Vec<_>>();
    [
        owned(&[&["gains"], extra].concat()),
        owned(&[&["simulate", "--scenario", &scenario], extra].concat()),
        owned(&[
            "report",
            "--scenario",
            &scenario,
            "--out",
            &out_dir,
            "--grid",
            "1",
            "--initial-conditions",
            "1",
        ]),
    ]
}

fn stderr_of(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Runs `elsync args` with stdout captured and returns the output.
fn run(args: &[&str]) -> std::process::Output {
    elsync().args(args).output().unwrap()
}

/// Runs `elsync args` and asserts its exit code and that stderr contains every one of
/// `wanted` (and no panic); returns stderr.
fn expect(args: &[&str], code: i32, wanted: &[&str]) -> String {
    let out = run(args);
    let err = stderr_of(&out);
    assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
    for w in wanted {
        assert!(err.contains(w), "{args:?}: want {w:?} in {err}");
    }
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    err
}

/// `simulate --scenario FILE` on a file with `text`, expecting exit 2 and `wanted`.
fn expect_scenario_error(dir: &Path, text: &str, wanted: &[&str]) -> String {
    let file = dir.join("bad.json");
    std::fs::write(&file, text).unwrap();
    expect(
        &["simulate", "--scenario", file.to_str().unwrap()],
        2,
        wanted,
    )
}

#[test]
fn a_closed_stdout_ends_every_subcommand_quietly() {
    for args in every_subcommand(&scratch("pipe"), &["--json"]) {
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
    for args in every_subcommand(&scratch("full"), &[]) {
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
    let args = ["simulate", "--scenario", scenario.to_str().unwrap()];
    expect(
        &[&args[..], &["--out", out_dir.to_str().unwrap()]].concat(),
        0,
        &[],
    );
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
    let args = ["simulate", "--scenario", scenario.to_str().unwrap()];
    let out = ["--out", out_dir.to_str().unwrap()];
    expect(&[&args[..], &out].concat(), 2, &["timeseries.csv"]);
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
        let out = run(&["gains", "--json", flag, "1e6"]);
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
        for value in ["1e154", "1e308"] {
            expect(&["gains", flag, value], 2, &[&format!("({flag})")]);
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
    let args = ["report", "--scenario", file.to_str().unwrap()];
    let options = ["--out", out_dir.to_str().unwrap(), "--grid", "2"];
    let sweep = ["--initial-conditions", "1"];
    expect(&[&args[..], &options, &sweep].concat(), 0, &[]);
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
    expect(
        &["simulate", "--scenario", file.to_str().unwrap()],
        2,
        &["initial.agents.2.q"],
    );
}

#[test]
fn devices_and_oversized_files_are_refused_with_the_limit() {
    expect(
        &["simulate", "--scenario", "/dev/zero"],
        2,
        &["/dev/zero", "not a regular file"],
    );
    expect(
        &["gains", "--graph", "/dev/zero"],
        2,
        &["not a regular file"],
    );
    let dir = scratch("large");
    let file = dir.join("large.json");
    // A sparse file of 64 MiB + 1 byte: no disk use, one byte over the limit.
    std::fs::File::create(&file)
        .unwrap()
        .set_len((64 << 20) + 1)
        .unwrap();
    for sub in [["simulate", "--scenario"], ["gains", "--graph"]] {
        expect(
            &[&sub[..], &[file.to_str().unwrap()]].concat(),
            2,
            &["large.json", "64 MiB"],
        );
    }
}

/// A FIFO given as an input file is refused at once (opening it waited for a writer forever).
#[test]
fn a_fifo_is_refused_without_waiting_for_a_writer() {
    let dir = scratch("fifo");
    let fifo = dir.join("input.json");
    let made = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo runs");
    assert!(made.success());
    let fifo = fifo.to_str().unwrap();
    for args in [
        ["gains", "--graph", fifo],
        ["simulate", "--scenario", fifo],
        ["sweep", fifo, "--jobs=1"],
    ] {
        let mut child = elsync()
            .args(args)
            .stderr(Stdio::piped())
            .spawn()
            .expect("runs");
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(20);
        let status = loop {
            if let Some(status) = child.try_wait().expect("waits") {
                break status;
            }
            if std::time::Instant::now() > deadline {
                child.kill().expect("kill");
                panic!("{args:?} still waiting after 20 s");
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        };
        let out = child.wait_with_output().expect("output");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("input.json: not a regular file"),
            "{args:?}: {err}"
        );
    }
}

/// A graph JSON of a directed path 0 → 1 → … → n with string or integer ids.
fn path_graph(n: usize) -> String {
    let followers: Vec<String> = (1..=n).map(|i| i.to_string()).collect();
    let edges: Vec<String> = (1..=n)
        .map(|i| format!("{{\"from\": {}, \"to\": {i}}}", i - 1))
        .collect();
    format!(
        "{{\"leader\": 0, \"followers\": [{}], \"edges\": [{}]}}",
        followers.join(","),
        edges.join(",")
    )
}

#[test]
fn work_and_memory_limits_count_the_followers() {
    let dir = scratch("work");
    let graph = path_graph(20_000);
    // 2e5 RK4 steps × 20,000 followers × 9 state entries: refused before any step.
    expect_scenario_error(
        &dir,
        &format!("{{\"graph\": {graph}}}"),
        &[
            "mode.integrator.dt",
            "20000 followers",
            "3.6e10",
            "limit 1e10",
        ],
    );
    // An adaptive run of the same graph: its time series would not fit in memory.
    let adaptive = r#""mode": {"kind": "continuous", "integrator": {"kind": "dopri5", "rtol": 1e-6, "atol": 1e-8}}"#;
    expect_scenario_error(
        &dir,
        &format!("{{\"graph\": {graph}, {adaptive}}}"),
        &["output.csv_interval", "20000 followers", "limit 1.25e8"],
    );
}

#[test]
fn csv_headers_quote_ids_with_commas_quotes_and_newlines() {
    let dir = scratch("csv");
    let scenario = dir.join("s.json");
    std::fs::write(
        &scenario,
        r#"{"horizon": 0.05, "graph": {"leader": "L", "followers": ["a,b", "q\"x", "n\nl"],
            "edges": [{"from": "L", "to": "a,b"}, {"from": "a,b", "to": "q\"x"},
                      {"from": "q\"x", "to": "n\nl"}]}}"#,
    )
    .unwrap();
    let out_dir = dir.join("out");
    let args = ["simulate", "--scenario", scenario.to_str().unwrap()];
    expect(
        &[&args[..], &["--out", out_dir.to_str().unwrap()]].concat(),
        0,
        &[],
    );
    let csv = std::fs::read_to_string(out_dir.join("timeseries.csv")).unwrap();
    let header = first_record(&csv);
    for id in ["a,b", "q\"x", "n\nl"] {
        assert!(
            header.contains(&format!("{id}_q1_rad")),
            "{id:?} in {header:?}"
        );
    }
    let rows: Vec<&str> = csv.lines().collect();
    let columns = rows.last().unwrap().split(',').count();
    assert_eq!(header.len(), columns, "one header field per column");
}

#[test]
fn scenario_magnitudes_are_limited_and_name_the_field() {
    let dir = scratch("magnitudes");
    let cases = [
        (
            r#"{"gains": {"ko1": 3, "ko2": 5, "kc1": 5, "kc2": 1e7, "kc3": 3, "kappa": 1.3}}"#,
            "gains.kc2",
        ),
        (
            r#"{"design": {"kind": "repaired", "gamma": 1e300}}"#,
            "design.gamma",
        ),
        (
            r#"{"design": {"kind": "repaired", "gamma": "auto", "saturation": 1e9}}"#,
            "design.saturation",
        ),
        (
            r#"{"robot": {"m1": 1e300, "m2": 1, "l1": 1, "l2": 1, "lc1": 0.5, "lc2": 0.5, "j1": 1, "j2": 1, "g": 9.8}}"#,
            "robot.m1",
        ),
        (
            r#"{"mode": {"kind": "sampled", "h": 0.01, "dt": 0.001, "noise_std": 1e7}}"#,
            "mode.noise_std",
        ),
        (
            r#"{"leader": {"trajectory": {"q1": {"polynomial": [0, 1e300]}, "q2": {"polynomial": []}}}}"#,
            "leader.trajectory.q1",
        ),
        // Every coefficient is small, but t⁸ over 20 s is not.
        (
            r#"{"leader": {"trajectory": {"q1": {"polynomial": [0, 0, 0, 0, 0, 0, 0, 0, 1]}, "q2": {"polynomial": []}}}}"#,
            "leader.trajectory.q1",
        ),
    ];
    for (text, field) in cases {
        let err = expect_scenario_error(&dir, text, &[field]);
        assert!(err.len() < 300, "numbers are shortened: {err}");
    }
}

#[test]
fn extreme_weight_ratios_are_input_errors_in_gains_and_simulate() {
    let dir = scratch("weights");
    let graph = r#"{"leader": 0, "followers": [1, 2], "edges": [{"from": 0, "to": 1},
        {"from": 1, "to": 2, "weight": 1e200}]}"#;
    let file = dir.join("g.json");
    std::fs::write(&file, graph).unwrap();
    expect(
        &["gains", "--graph", file.to_str().unwrap()],
        2,
        &["ratio of 1e200", "1 -> 2"],
    );
    expect_scenario_error(
        &dir,
        &format!("{{\"graph\": {graph}}}"),
        &["graph", "ratio of 1e200"],
    );
    // Only the ratio is limited: weights far from 1 but close to each other are accepted.
    let scaled = r#"{"leader": 0, "followers": [1, 2], "edges": [{"from": 0, "to": 1,
        "weight": 1e-3}, {"from": 1, "to": 2, "weight": 3e-3}]}"#;
    std::fs::write(&file, scaled).unwrap();
    expect(
        &["gains", "--graph", file.to_str().unwrap(), "--p", "lemma2"],
        0,
        &[],
    );
}

#[test]
fn ids_and_messages_are_shown_as_data_not_as_rust() {
    let dir = scratch("display");
    let graph = r#"{"leader": 0, "followers": ["a\u001b[31mb"], "edges": [{"from": 0, "to": "a\u001b[31mb"}]}"#;
    let file = dir.join("g.json");
    std::fs::write(&file, graph).unwrap();
    let out = run(&[
        "gains",
        "--graph",
        file.to_str().unwrap(),
        "--json",
        "--p",
        "lemma2",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["graph"]["followers"][0], "a\u{1b}[31mb", "the id itself");
    let out = run(&["gains", "--graph", file.to_str().unwrap(), "--p", "lemma2"]);
    assert!(!out.stdout.contains(&0x1b), "no raw ESC in the table");
    let scenario = dir.join("s.json");
    std::fs::write(
        &scenario,
        format!("{{\"horizon\": 0.05, \"graph\": {graph}}}"),
    )
    .unwrap();
    let out = run(&["simulate", "--scenario", scenario.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr_of(&out));
    assert!(!out.stdout.contains(&0x1b), "no raw ESC in the table");
    let err = expect_scenario_error(
        &dir,
        r#"{"design": {"kind": "repaired", "gamma": "fast"}}"#,
        &["\"auto\""],
    );
    assert!(
        !err.contains("GammaSpec") && !err.contains("untagged"),
        "{err}"
    );
    let err = expect_scenario_error(&dir, r#"{"horizon": 1e300}"#, &["`horizon`", "got 1e300"]);
    assert!(err.len() < 200, "{err}");
}

#[test]
fn steps_and_horizons_have_named_limits() {
    let dir = scratch("steps");
    let rk4 = |dt: &str| {
        format!(
            r#"{{"horizon": 0.5, "mode": {{"kind": "continuous", "integrator": {{"kind": "rk4", "dt": {dt}}}}}}}"#
        )
    };
    expect_scenario_error(
        &dir,
        &rk4("1"),
        &["mode.integrator.dt", "must not exceed the horizon 0.5"],
    );
    expect_scenario_error(
        &dir,
        &rk4("1e-12"),
        &["mode.integrator.dt", "at least 1e-9"],
    );
    expect_scenario_error(
        &dir,
        r#"{"horizon": 1e-300}"#,
        &["`horizon`", "at least 1e-3", "1e-300"],
    );
}

#[test]
fn negative_flag_values_reach_the_validator_which_names_the_flag() {
    for (args, wanted) in [
        (&["gains", "--gap", "-1"][..], "--gap"),
        (&["gains", "--max-seconds", "-1"], "--max-seconds"),
        (&["gains", "--kc2", "-inf"], "k_c2"),
        (&["gains", "--kappa", "-inf"], "kappa"),
        (&["report", "--grid", "-1"], "--grid"),
    ] {
        let err = expect(args, 2, &[wanted]);
        assert!(!err.contains("unexpected argument"), "{args:?}: {err}");
    }
}

#[test]
fn an_unwritable_out_is_refused_before_the_run() {
    // The run itself would fail (one step allowed, exit 1): the directory is checked first.
    let dir = scratch("out-first");
    let file = short_scenario(
        &dir,
        r#", "mode": {"kind": "continuous", "integrator": {"kind": "dopri5", "rtol": 1e-6, "atol": 1e-8, "max_steps": 1}}"#,
    );
    let args = ["simulate", "--scenario", file.to_str().unwrap()];
    expect(&args, 1, &["integrator"]);
    expect(
        &[&args[..], &["--out", "/dev/null/x"]].concat(),
        2,
        &["--out /dev/null/x"],
    );
}

#[test]
fn help_on_a_full_disk_is_exit_1() {
    for args in [&["--help"][..], &["gains", "--help"], &["--version"]] {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = elsync().args(args).stdout(full).output().unwrap();
        let err = stderr_of(&out);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("No space left"), "{err}");
    }
    assert_eq!(run(&["--help"]).status.code(), Some(0));
}

#[test]
fn duplicate_keys_are_refused_with_line_and_column() {
    let dir = scratch("duplicates");
    expect_scenario_error(
        &dir,
        "{\"graph\": {\"leader\": 0,\n \"leader\": 1, \"followers\": [1], \"edges\": [{\"from\": 0, \"to\": 1}]}}",
        &["bad.json:2:", "duplicate key `leader`"],
    );
    expect_scenario_error(
        &dir,
        r#"{"robots": {"1": {}, "1": {}}}"#,
        &["bad.json:1:", "duplicate key `1`"],
    );
}

#[test]
fn networkx_attributes_are_accepted_and_typos_refused() {
    let dir = scratch("networkx");
    let file = dir.join("g.json");
    let graph = |link_extra: &str| {
        format!(
            r#"{{"directed": true, "multigraph": false, "graph": {{"name": "G", "leader": 0}},
            "nodes": [{{"id": 0, "name": "leader", "pos": [0.0, 1.0]}}, {{"id": 1, "label": "a"}}],
            "links": [{{"source": 0, "target": 1, "key": 0{link_extra}}}]}}"#
        )
    };
    std::fs::write(&file, graph("")).unwrap();
    expect(
        &["gains", "--graph", file.to_str().unwrap(), "--p", "lemma2"],
        0,
        &[],
    );
    std::fs::write(&file, graph(", \"wieght\": 2")).unwrap();
    expect(
        &["gains", "--graph", file.to_str().unwrap()],
        2,
        &["wieght"],
    );
}
