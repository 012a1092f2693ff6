//! The symbolic verification's verdicts (`symbolic/verdicts.json`, committed by
//! `python -m elsync_symbolic verify`), embedded at build time, with a one-sentence
//! explanation of every failure.

use serde::Deserialize;

use super::error::ReportError;

/// The verdicts file as committed.
const VERDICTS_JSON: &str = include_str!("../../../symbolic/verdicts.json");

/// One claim of the paper and its verdict.
#[derive(Debug, Clone, Deserialize)]
pub struct Verdict {
    /// The paper's equation label (or a derived name).
    pub label: String,
    /// The claim in words.
    pub statement: String,
    /// `exact`, `numeric` or `fails`.
    pub verdict: String,
    /// How it was decided.
    pub method: String,
    /// Where a failing claim fails.
    pub counterexample: Option<Counterexample>,
}

/// A point where the two sides of a failing claim differ.
#[derive(Debug, Clone, Deserialize)]
pub struct Counterexample {
    /// Variable → value.
    pub point: std::collections::BTreeMap<String, f64>,
    /// lhs − rhs per component.
    pub lhs_minus_rhs: Vec<f64>,
    /// Relative size of the difference.
    pub relative: f64,
}

impl Verdict {
    /// One sentence saying why a failing claim fails; `None` for a claim that holds.
    #[must_use]
    pub fn explanation(&self) -> Option<String> {
        let c = self.counterexample.as_ref()?;
        let point: Vec<String> = c
            .point
            .iter()
            .map(|(k, v)| format!("{k} = {v:.4}"))
            .collect();
        let diff: Vec<String> = c.lhs_minus_rhs.iter().map(|v| format!("{v:.4}")).collect();
        Some(format!(
            "The claim does not hold as stated: at {} its two sides differ by [{}], {:.1}% relative.",
            point.join(", "),
            diff.join(", "),
            100.0 * c.relative
        ))
    }
}

/// The embedded verdicts.
///
/// # Errors
/// [`ReportError::Verdicts`] if the committed file does not parse.
pub fn load() -> Result<Vec<Verdict>, ReportError> {
    serde_json::from_str(VERDICTS_JSON).map_err(|e| ReportError::Verdicts(e.to_string()))
}
