//! What kind of failure an error is: the library's errors say it, the CLI turns it into an
//! exit code and the Python bindings into an exception type.

/// Whose fault a failure is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The input is unusable (a file, a field, a graph, a gain): the caller can fix it.
    Input,
    /// A computation failed on valid input (divergence, a numerical failure, I/O).
    Internal,
}
