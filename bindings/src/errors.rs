//! The Python exceptions of `elsync` and how the Rust errors map onto them: the user's
//! input (the CLI's exit code 2) raises `InputError`, a `ValueError`; an internal failure
//! (exit code 1) raises `InternalError`, a `RuntimeError`. The message is the CLI's.

use elsync::gains_report::GainsError;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::PyErr;

use crate::model::ModelError;

create_exception!(
    elsync,
    InputError,
    PyValueError,
    "Bad input (a graph, gains, a scenario or model arguments); the CLI exits with 2 for it."
);
create_exception!(
    elsync,
    InternalError,
    PyRuntimeError,
    "A numerical or internal failure on valid input; the CLI exits with 1 for it."
);

/// An `InputError` with this message.
pub fn input_error(message: String) -> PyErr {
    InputError::new_err(message)
}

/// The exception for an error whose CLI exit code is `code`.
fn by_exit_code(code: u8, message: String) -> PyErr {
    match code {
        2 => InputError::new_err(message),
        _ => InternalError::new_err(message),
    }
}

/// A failed gain report (a newtype, since `PyErr` and `GainsError` are both foreign here).
pub struct GainsFailure(pub GainsError);

impl From<GainsFailure> for PyErr {
    fn from(GainsFailure(e): GainsFailure) -> Self {
        by_exit_code(e.exit_code(), e.to_string())
    }
}

impl From<ModelError> for PyErr {
    fn from(e: ModelError) -> Self {
        InputError::new_err(e.to_string())
    }
}
