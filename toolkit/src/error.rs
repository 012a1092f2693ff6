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

/// `v` for a message, in the one number format ([`elsync_gains::number::shortest`]: the
/// shortest decimal that reads back as `v`, in exponent form when plain digits would be long;
/// Rust's `{}` writes 1e300 as 301 digits).
#[must_use]
pub fn short_number(v: f64) -> String {
    elsync_gains::number::shortest(v)
}

#[cfg(test)]
mod tests {
    use super::short_number;

    #[test]
    fn numbers_in_messages_are_short() {
        assert_eq!(short_number(1e300), "1e300");
        assert_eq!(short_number(-2.5e-300), "-2.5e-300");
        assert_eq!(short_number(20.0), "20");
        assert_eq!(short_number(0.01), "0.01");
        assert_eq!(short_number(f64::INFINITY), "inf");
        let long = short_number(0.1 + 0.2);
        assert!(long.len() <= 20, "{long}");
    }
}
