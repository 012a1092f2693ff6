//! `elsync._elsync`, the native module of the Python package `elsync` (python/elsync):
//! `Prepared` (a checked scenario, behind `elsync.Scenario`) and its `Run` (behind
//! `elsync.Simulation`), `gains` (the report of `elsync gains --json`, behind
//! `elsync.Gains`), `sweep_size` and `sweep_table` (the batch runner of `elsync sweep`,
//! behind `elsync.sweep` and `elsync.dask.sweep`), the vectorised model functions in
//! `model`, and the exceptions `InputError` (a `ValueError`) and `InternalError`. Values
//! cross as Python objects ([`values`]).

mod errors;
mod gains;
mod interrupt;
mod model;
mod model_table;
mod points;
mod run;
mod scenario;
mod sweep;
mod values;

use pyo3::prelude::*;

/// The module `elsync._elsync`; python/elsync/__init__.py builds the package `elsync` on it.
#[pymodule]
fn _elsync(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("InputError", py.get_type::<errors::InputError>())?;
    m.add("InternalError", py.get_type::<errors::InternalError>())?;
    m.add("GRAPH_DICT_SOURCE", gains::DICT_SOURCE)?;
    m.add("SCENARIO_DICT_SOURCE", scenario::DICT_SOURCE)?;
    m.add_class::<scenario::Prepared>()?;
    m.add_class::<run::Run>()?;
    m.add_function(wrap_pyfunction!(gains::gains, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_size, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_spec_text, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_table, m)?)?;
    m.add_submodule(&model_table::module(py)?)?;
    Ok(())
}
