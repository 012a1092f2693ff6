//! The example arms of `examples/arms/` and whether the paper's method applies to them
//! (`symbolic/arms.json`, written by `python -m elsync_symbolic verify` from
//! `python -m elsync_symbolic classify`), embedded at build time, as plain-text rows for the
//! report's section on other arms.

use serde::Deserialize;

use super::error::ReportError;
use super::verdicts::Verdict;

/// The classification file as committed.
const ARMS_JSON: &str = include_str!("../../../symbolic/arms.json");

/// What the section says before its table.
pub const INTRO: &str = "The paper's closing remark says its partial linearisation extends to n > 2 joints \
with T in an upper triangular form. The classifier reads each arm from its URDF, builds M, C, G and \
decides whether the structure exists: for two joints with a cyclic q1 it always does (T22 = sqrt(|M|/M11)); \
for three it needs W = −M11²[∂3(M12/M11) − ∂2(M13/M11)] ≡ 0, a Killing 1-form of the reduced metric h \
as the second row and an integrable third row. Each row's verdict is the claim arm-NAME of the \
symbolic verification above; where the method applies, ż from the Newton–Euler dynamics matched f + D u \
at random states (≤ 1e-10 relative). The control design for the three-joint arms that admit the \
structure is not part of this toolkit.";

/// Column headers of [`rows`].
pub const HEADER: [&str; 6] = [
    "arm",
    "joints",
    "verdict",
    "method applies",
    "T (rows)",
    "why",
];

/// One classified example arm.
#[derive(Debug, Clone, Deserialize)]
pub struct Arm {
    /// Its name (the URDF's file stem).
    pub arm: String,
    /// Its file, from the repository's root.
    pub file: String,
    /// Its moving joints with their kinds.
    pub joints: Vec<String>,
    /// Whether the paper's method applies.
    pub applies: bool,
    /// The classifier's one-line summary.
    pub summary: String,
    /// T, entry by entry as formulas in M and the reduced metric h, where the method applies.
    #[serde(rename = "T")]
    pub t: Option<Vec<Vec<String>>>,
    /// The label of its verdict in `symbolic/verdicts.json`.
    pub verdict: String,
}

/// The embedded classification.
///
/// # Errors
/// [`ReportError::Arms`] if the committed file does not parse.
pub fn load() -> Result<Vec<Arm>, ReportError> {
    serde_json::from_str(ARMS_JSON).map_err(|e| ReportError::Arms(e.to_string()))
}

/// One row of plain text per arm, in [`HEADER`]'s order (the verdict from `verdicts`).
#[must_use]
pub fn rows(arms: &[Arm], verdicts: &[Verdict]) -> Vec<[String; 6]> {
    arms.iter()
        .map(|a| {
            let verdict = verdicts.iter().find(|v| v.label == a.verdict).map_or_else(
                || "(missing)".to_string(),
                |v| format!("{}: {}", a.verdict, v.verdict),
            );
            let t = a.t.as_ref().map_or_else(
                || "—".to_string(),
                |rows| {
                    rows.iter()
                        .map(|r| r.join(", "))
                        .collect::<Vec<_>>()
                        .join("; ")
                },
            );
            [
                format!("{} ({})", a.arm, a.file),
                a.joints.join(", "),
                verdict,
                if a.applies { "yes" } else { "no" }.to_string(),
                t,
                a.summary.clone(),
            ]
        })
        .collect()
}
