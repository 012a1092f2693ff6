//! `elsync._elsync`, the native module of the Python package `elsync` (python/elsync):
//! `gains` (the report of `elsync gains --json`), `simulate` (the run of `elsync simulate`
//! with numpy time series), `sweep_size` and `sweep_table` (the batch runner of
//! `elsync sweep`, behind `elsync.sweep` and `elsync.dask.sweep`), the vectorised model
//! functions in `model`, and the exceptions `InputError` (a `ValueError`) and
//! `InternalError`.

mod errors;
mod gains;
mod interrupt;
mod json;
mod model;
mod model_table;
mod points;
mod simulate;
mod sweep;

use pyo3::prelude::*;

/// The module `elsync._elsync`; python/elsync/__init__.py re-exports it as `elsync`.
#[pymodule]
fn _elsync(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("InputError", py.get_type::<errors::InputError>())?;
    m.add("InternalError", py.get_type::<errors::InternalError>())?;
    m.add("GRAPH_DICT_SOURCE", gains::DICT_SOURCE)?;
    m.add("SCENARIO_DICT_SOURCE", simulate::DICT_SOURCE)?;
    m.add_function(wrap_pyfunction!(gains::gains, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_size, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_spec_text, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_table, m)?)?;
    m.add_submodule(&model_table::module(py)?)?;
    Ok(())
}
