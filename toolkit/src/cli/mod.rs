//! Subcommands of `elsync`, one module each, and the error type they share.

pub mod export;
pub mod gains;
pub mod report;
pub mod simulate;
pub mod sweep;

use elsync::error::ErrorKind;
use elsync::gains_report::GainsError;

/// Why a subcommand failed; [`CliError::exit_code`] maps its kind to 2 (the user's input) or
/// 1 (ours).
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// `elsync gains` could not make its report (bad graph, bad gains, numerical failure).
    #[error(transparent)]
    Gains(#[from] GainsError),
    /// The scenario is invalid (names the field) or unreadable.
    #[error(transparent)]
    Scenario(#[from] elsync::sim::scenario::ScenarioError),
    /// A simulation diverged (names time and follower) or its integrator failed.
    #[error(transparent)]
    Simulation(#[from] elsync::sim::run::SimulateError),
    /// The report could not be produced.
    #[error("{0}")]
    Report(#[from] elsync::report::ReportError),
    /// A sweep's spec, a cell or its output directory is bad, or a sweep failed.
    #[error(transparent)]
    Sweep(#[from] elsync::sweep::SweepError),
    /// A follower cannot be exported (names the field, the follower or `--out`).
    #[error(transparent)]
    Export(#[from] elsync::export::ExportError),
    /// Output could not be written or serialised.
    #[error("internal: cannot write output: {0}")]
    Output(String),
    /// The `--out` directory cannot be created or written (the user's path).
    #[error("--out {}: {message}", dir.display())]
    OutDir {
        /// The directory the user named.
        dir: std::path::PathBuf,
        /// What failed.
        message: String,
    },
}

/// Writes `text` to stdout. A closed pipe (`elsync … | head`) is not an error: the reader
/// has all it wants, so the command ends quietly with success; any other failure (a full
/// disk) is [`CliError::Output`].
///
/// # Errors
/// [`CliError::Output`] if stdout cannot be written for another reason than a closed pipe.
pub fn print(text: &str) -> Result<(), CliError> {
    use std::io::Write as _;
    check_stdout()?;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(CliError::Output(format!("stdout: {e}")))
        }
        _ => Ok(()),
    }
}

/// Fails if stdout was closed (`elsync … >&-`). Rust's runtime reopens a closed descriptor
/// 1 as `/dev/null` (read-write) before `main`, so every write would vanish with success;
/// that reopened descriptor is recognised on Linux by `/proc/self/fd/1` → `/dev/null` open
/// read-write (a shell's `> /dev/null` opens it write-only and is not an error). Where
/// `/proc` cannot be read, stdout is taken to be open.
///
/// # Errors
/// [`CliError::Output`] naming stdout.
pub fn check_stdout() -> Result<(), CliError> {
    const O_ACCMODE: u32 = 0o3;
    const O_RDWR: u32 = 0o2;
    let target = std::fs::read_link("/proc/self/fd/1").ok();
    let flags = std::fs::read_to_string("/proc/self/fdinfo/1")
        .ok()
        .and_then(|info| {
            info.lines()
                .find_map(|l| l.strip_prefix("flags:"))
                .and_then(|f| u32::from_str_radix(f.trim(), 8).ok())
        });
    match (target, flags) {
        (Some(t), Some(f)) if t == std::path::Path::new("/dev/null") && f & O_ACCMODE == O_RDWR => {
            Err(CliError::Output(
                "stdout: closed (nothing could be written)".into(),
            ))
        }
        _ => Ok(()),
    }
}

/// `text` with control characters (other than newline) escaped as `\u{..}`, so that an id
/// or key from a file cannot drive the terminal when an error message echoes it.
#[must_use]
pub fn escape_controls(text: &str) -> String {
    text.chars()
        .map(|c| match c {
            '\n' => c.to_string(),
            c if c.is_control() => c.escape_unicode().to_string(),
            c => c.to_string(),
        })
        .collect()
}

impl CliError {
    /// Bad input or an internal failure, as the library says.
    fn kind(&self) -> ErrorKind {
        match self {
            CliError::Gains(e) => e.kind(),
            CliError::Scenario(_) => ErrorKind::Input,
            CliError::Simulation(e) => e.kind(),
            CliError::Report(e) => e.kind(),
            CliError::Sweep(e) => e.kind(),
            CliError::Export(e) => e.kind(),
            CliError::Output(_) => ErrorKind::Internal,
            CliError::OutDir { .. } => ErrorKind::Input,
        }
    }

    /// 2 for usage and input errors, 1 for internal failures.
    pub fn exit_code(&self) -> u8 {
        match self.kind() {
            ErrorKind::Input => 2,
            ErrorKind::Internal => 1,
        }
    }
}
