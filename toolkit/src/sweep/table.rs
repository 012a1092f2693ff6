//! The tidy table of a sweep: one row per cell in index order, in columns that depend on
//! the spec alone (the expansion's `columns`, with their `column_types`), and its CSV form.

use std::collections::HashMap;
use std::fmt::Write as _;

use super::error::SweepError;
pub use super::row::ColumnType;
use super::row::{Datum, Row};
use elsync_gains::number::shortest;

/// A sweep's results, column names and rows of values (missing values are [`Datum::Null`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Table {
    /// Column names.
    pub columns: Vec<String>,
    /// One row per cell, in index order, one value per column.
    pub rows: Vec<Vec<Datum>>,
}

impl Table {
    /// The table of `rows` (sorted here by cell index) in the fixed `columns`: a value whose
    /// column is absent is null (an optional part a run does not have) or a failure of ours.
    ///
    /// # Errors
    /// [`SweepError::Internal`] for a non-null value of a column not in `columns`.
    pub fn new(columns: Vec<String>, mut rows: Vec<Row>) -> Result<Self, SweepError> {
        rows.sort_by_key(|r| r.cell);
        let position: HashMap<&str, usize> = columns
            .iter()
            .enumerate()
            .map(|(k, c)| (c.as_str(), k))
            .collect();
        let rows = rows
            .into_iter()
            .map(|row| {
                let mut values = vec![Datum::Null; columns.len()];
                for (name, datum) in row.columns {
                    match position.get(name.as_str()) {
                        Some(&k) => values[k] = datum,
                        None if datum == Datum::Null => {}
                        None => {
                            return Err(SweepError::Internal(format!(
                                "cell {}: column `{name}` is not among the sweep's columns",
                                row.cell
                            )))
                        }
                    }
                }
                Ok(values)
            })
            .collect::<Result<_, _>>()?;
        Ok(Self { columns, rows })
    }

    /// The values of column `c`.
    pub fn column(&self, c: usize) -> impl Iterator<Item = &Datum> {
        self.rows.iter().map(move |r| &r[c])
    }

    /// The CSV text: a header of column names, then one line per cell; floats in their
    /// shortest round-trip form ([`shortest`]: `10`, `0.1`, `-1e308`), booleans `true`/`false`, a missing value empty, text quoted
    /// where it holds a comma, a quote or a line break.
    #[must_use]
    pub fn to_csv(&self) -> String {
        let mut out = String::new();
        let header: Vec<String> = self.columns.iter().map(|c| quote(c)).collect();
        let _ = writeln!(out, "{}", header.join(","));
        for row in &self.rows {
            let line: Vec<String> = row.iter().map(csv_text).collect();
            let _ = writeln!(out, "{}", line.join(","));
        }
        out
    }
}

/// A value as CSV text.
#[must_use]
pub fn csv_text(d: &Datum) -> String {
    match d {
        Datum::Float(x) => shortest(*x),
        Datum::Int(i) => i.to_string(),
        Datum::Bool(b) => b.to_string(),
        Datum::Text(s) => quote(s),
        Datum::Null => String::new(),
    }
}

fn quote(s: &str) -> String {
    match s.contains([',', '"', '\n', '\r']) {
        true => format!("\"{}\"", s.replace('"', "\"\"")),
        false => s.to_string(),
    }
}
