//! `elsync.sweep` and `elsync.dask.sweep`'s chunks: [`elsync::sweep`]'s batch runner on the
//! text of a sweep spec, with the GIL released while rayon runs the cells.

use std::path::Path;

use elsync::sweep::expand::Expansion;
use elsync::sweep::row::Datum;
use elsync::sweep::table::{ColumnType, Table};
use elsync::sweep::SweepError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors::{input_error, SweepFailure};
use crate::interrupt::run_interruptible;

/// The name of a dict spec in messages.
const DICT_SOURCE: &str = "<sweep dict>";

/// The JSON text of a sweep spec and the name messages give it: a dict (a NaN or infinity
/// named by its field path), or a path read as the CLI reads a spec (a regular file of at
/// most 64 MiB: `/dev/zero` was read until memory ran out).
///
/// Raises elsync.InputError for an unreadable file or a dict JSON cannot hold.
#[pyfunction]
pub fn sweep_spec_text(spec: &Bound<'_, PyAny>) -> PyResult<(String, String)> {
    if spec.is_instance_of::<PyDict>() {
        let value = crate::values::from_python(spec, DICT_SOURCE)?;
        return Ok((value.to_string(), DICT_SOURCE.into()));
    }
    let Ok(path) = spec.extract::<std::path::PathBuf>() else {
        return Err(input_error(format!(
            "spec must be a dict or a path, got {}",
            spec.get_type().name()?
        )));
    };
    let text = elsync::input::read_text(&path).map_err(|e| input_error(e.to_string()))?;
    Ok((text, path.display().to_string()))
}

fn expansion(text: &str, source: &str) -> Result<Expansion, SweepError> {
    Expansion::parse(text, Path::new(source))
}

/// The number of cells of the sweep spec `text` (named `source` in messages), after
/// checking every cell.
///
/// Raises elsync.InputError naming the cell, its parameters and the field for a bad cell.
#[pyfunction]
pub fn sweep_size(py: Python<'_>, text: &str, source: &str) -> PyResult<usize> {
    py.detach(|| {
        let e = expansion(text, source)?;
        e.check_all()?;
        Ok::<_, SweepError>(e.len())
    })
    .map_err(|e| SweepFailure(e).into())
}

/// Runs cells start..stop (default: all, each checked first; a part must be non-empty and
/// inside the sweep) of the sweep spec `text`;
/// Ctrl-C cancels it between cells (the running ones stop at their next step) and raises
/// KeyboardInterrupt.
///
/// Returns {"columns": [name, ...], "types": ["float" | "int" | "bool" | "text", ...],
/// "data": {name: [value or None per cell]}, "cells": number of rows}: the table of those
/// cells, the same rows as `elsync sweep`.
#[pyfunction]
#[pyo3(signature = (text, source, start=None, stop=None))]
pub fn sweep_table<'py>(
    py: Python<'py>,
    text: &str,
    source: &str,
    start: Option<usize>,
    stop: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let table = run_interruptible(py, |cancel| {
        let e = expansion(text, source)?;
        let (start, stop) = (start.unwrap_or(0), stop.unwrap_or(e.len()));
        if !(start < stop && stop <= e.len()) {
            let cells = e.len();
            return Err(SweepError::Cells { start, stop, cells });
        }
        e.check_table(stop - start)?;
        if start == 0 && stop == e.len() {
            e.check_all()?;
        }
        let cells = start..stop;
        let rows = elsync::sweep::batch::run_cells_cancellable(&e, cells, || {}, cancel)?;
        let types: Vec<&'static str> = e.column_types().iter().map(type_name).collect();
        Ok::<_, SweepError>((Table::new(e.columns().to_vec(), rows)?, types))
    })?
    .map_err(SweepFailure)?;
    let (table, types) = table;
    let out = PyDict::new(py);
    let data = PyDict::new(py);
    for (c, name) in table.columns.iter().enumerate() {
        let values = PyList::empty(py);
        for d in table.column(c) {
            match d {
                Datum::Float(x) => values.append(*x)?,
                Datum::Int(i) => values.append(*i)?,
                Datum::Bool(b) => values.append(*b)?,
                Datum::Text(s) => values.append(s)?,
                Datum::Null => values.append(py.None())?,
            }
        }
        data.set_item(name, values)?;
    }
    out.set_item("columns", &table.columns)?;
    out.set_item("types", types)?;
    out.set_item("data", data)?;
    out.set_item("cells", table.rows.len())?;
    Ok(out)
}

/// A column's type as the sweep's spec fixes it (the npz's, `elsync::sweep::columnar`):
/// `float` (NaN where missing), `int`, `bool` (missing allowed) or `text`.
fn type_name(t: &ColumnType) -> &'static str {
    match t {
        ColumnType::Float => "float",
        ColumnType::Int => "int",
        ColumnType::Bool => "bool",
        ColumnType::Text => "text",
    }
}
