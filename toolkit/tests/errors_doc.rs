//! Runs every example of the error table in docs/errors.md through the binary and checks
//! its exit code and that stderr contains the stated text (and never a panic).

use std::path::Path;
use std::process::{Command, Stdio};

/// One row of the table.
struct Row {
    class: String,
    exit: i32,
    args: String,
    scenario: String,
    message: String,
}

/// A cell without the one pair of backticks around it, if it has them.
fn unquote(cell: &str) -> String {
    let cell = cell.trim();
    match cell.len() >= 2 && cell.starts_with('`') && cell.ends_with('`') {
        true => cell[1..cell.len() - 1].to_string(),
        false => cell.to_string(),
    }
}

fn rows() -> Vec<Row> {
    let doc = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/errors.md");
    let text = std::fs::read_to_string(doc).unwrap();
    text.lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| class") && !l.starts_with("| ---"))
        .map(|l| {
            let cells: Vec<&str> = l.trim().trim_matches('|').split(" | ").collect();
            assert_eq!(cells.len(), 5, "row {l}");
            Row {
                class: cells[0].trim().to_string(),
                exit: cells[1].trim().parse().unwrap(),
                args: unquote(cells[2]),
                scenario: unquote(cells[3]),
                message: unquote(cells[4]),
            }
        })
        .collect()
}

fn run(row: &Row, dir: &Path) -> (i32, String) {
    let file = dir.join("scenario.json");
    let arms = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/arms");
    let text = row
        .scenario
        .replace("<BOM>", "\u{feff}")
        .replace("<ARMS>", &arms.display().to_string());
    std::fs::write(&file, text).unwrap();
    let (args, full) = match row.args.strip_suffix(" > /dev/full") {
        Some(a) => (a, true),
        None => (row.args.as_str(), false),
    };
    let args: Vec<String> = args
        .split_whitespace()
        .map(|a| match a {
            "FILE" => file.display().to_string(),
            a => a.to_string(),
        })
        .collect();
    let stdout = match full {
        true => Stdio::from(
            std::fs::OpenOptions::new()
                .write(true)
                .open("/dev/full")
                .unwrap(),
        ),
        false => Stdio::null(),
    };
    let out = Command::new(env!("CARGO_BIN_EXE_elsync"))
        .args(&args)
        .stdout(stdout)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn every_documented_error_has_its_exit_code_and_message() {
    let rows = rows();
    assert!(rows.len() >= 20, "the table has {} rows", rows.len());
    let dir = std::env::temp_dir().join(format!("elsync-errors-doc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut failures = Vec::new();
    for row in &rows {
        let (code, err) = run(row, &dir);
        if code != row.exit || !err.contains(&row.message) || err.contains("panicked") {
            failures.push(format!(
                "{}: `elsync {}` exit {code} (want {}), stderr {err:?} (want {:?})",
                row.class, row.args, row.exit, row.message
            ));
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
