//! The Python exceptions of `elsync` and how the Rust errors map onto them, by the kind the
//! library gives each error ([`ErrorKind`]): bad input raises `InputError`, a `ValueError`;
//! an internal failure raises `InternalError`, a `RuntimeError`. The message is the CLI's.

use elsync::error::ErrorKind;
use elsync::gains_report::GainsError;
use elsync::sim::run::SimulateError;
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

/// The exception for an error of `kind`.
fn by_kind(kind: ErrorKind, message: String) -> PyErr {
    match kind {
        ErrorKind::Input => InputError::new_err(message),
        ErrorKind::Internal => InternalError::new_err(message),
    }
}

/// A failed gain report (a newtype, since `PyErr` and `GainsError` are both foreign here).
pub struct GainsFailure(pub GainsError);

impl From<GainsFailure> for PyErr {
    fn from(GainsFailure(e): GainsFailure) -> Self {
        by_kind(e.kind(), e.to_string())
    }
}

/// A failed simulation (a newtype for the same reason).
pub struct SimulateFailure(pub SimulateError);

impl From<SimulateFailure> for PyErr {
    fn from(SimulateFailure(e): SimulateFailure) -> Self {
        by_kind(e.kind(), e.to_string())
    }
}

/// A failed sweep (a newtype for the same reason).
pub struct SweepFailure(pub elsync::sweep::SweepError);

impl From<SweepFailure> for PyErr {
    fn from(SweepFailure(e): SweepFailure) -> Self {
        by_kind(e.kind(), e.to_string())
    }
}

impl From<ModelError> for PyErr {
    fn from(e: ModelError) -> Self {
        InputError::new_err(e.to_string())
    }
}
