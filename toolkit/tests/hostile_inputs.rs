//! This round's hostile inputs that are no rows of docs/errors.md: the time series always
//! ends at the horizon, and an `--out` FIFO is named as one.

mod common;

use common::cli::elsync;

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("elsync-hostile-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A horizon below `output.csv_interval` (and one that is no whole number of intervals)
/// had only the rows before it: the last row is at t = horizon.
#[test]
fn the_time_series_ends_at_the_horizon() {
    let dir = scratch("series");
    for (horizon, interval, rows) in [(0.005, 0.01, 2), (0.025, 0.01, 4)] {
        let scenario = dir.join("s.json");
        let text = format!(r#"{{"horizon": {horizon}, "output": {{"csv_interval": {interval}}}}}"#);
        std::fs::write(&scenario, text).unwrap();
        let out = dir.join(format!("out-{horizon}"));
        let (code, _, err) = elsync(&[
            "simulate",
            "--scenario",
            scenario.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
        let times: Vec<f64> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap().parse().unwrap())
            .collect();
        assert_eq!(times.len(), rows, "{times:?}");
        assert_eq!(times[0], 0.0);
        let last = *times.last().unwrap();
        assert!((last - horizon).abs() <= 1e-12 * horizon, "{times:?}");
    }
}

/// `export --out` at a FIFO said only "exists and is not an empty directory".
#[test]
fn an_export_into_a_fifo_names_the_fifo() {
    let dir = scratch("fifo");
    let fifo = dir.join("pipe");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    let (code, _, err) = elsync(&[
        "export",
        "--follower",
        "1",
        "--out",
        fifo.to_str().unwrap(),
        "--h",
        "0.001",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("is not an empty directory (a FIFO)"), "{err}");
}
