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
