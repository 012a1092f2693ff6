//! Running the built `elsync` binary.

use std::process::Command;

/// Runs `elsync args` and returns its exit code (−1 when a signal ended it), stdout and stderr.
pub fn elsync(args: &[&str]) -> (i32, String, String) {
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
