//! Reading the user's JSON input files (graphs, scenarios) with errors that say where.

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;

/// An input file could not be read or parsed. Maps to exit code 2.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The file could not be opened or read.
    #[error("cannot read {}: {source}", file.display())]
    Read {
        /// The file the user named.
        file: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The file is not valid JSON, or does not have the expected fields and types.
    #[error("{}:{line}:{column}: {message}", file.display())]
    Json {
        /// The file the user named.
        file: PathBuf,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// What serde_json found wrong there.
        message: String,
    },
}

/// Reads and deserialises the JSON file `file`.
///
/// # Errors
/// [`InputError::Read`] if the file cannot be read, [`InputError::Json`] with the
/// line and column if it is malformed or does not match `T`.
pub fn read_json<T: DeserializeOwned>(file: &Path) -> Result<T, InputError> {
    let text = std::fs::read_to_string(file).map_err(|source| InputError::Read {
        file: file.to_path_buf(),
        source,
    })?;
    parse_json(&text, file)
}

/// Deserialises `text`, naming `file` in the error.
///
/// # Errors
/// [`InputError::Json`] with the line and column of the first problem (a leading byte order
/// mark is named as such).
pub fn parse_json<T: DeserializeOwned>(text: &str, file: &Path) -> Result<T, InputError> {
    if text.starts_with('\u{feff}') {
        return Err(InputError::Json {
            file: file.to_path_buf(),
            line: 1,
            column: 1,
            message: "the file starts with a UTF-8 byte order mark (BOM), which JSON does not \
                      allow; save it without the BOM"
                .into(),
        });
    }
    serde_json::from_str(text).map_err(|e| InputError::Json {
        file: file.to_path_buf(),
        line: e.line(),
        column: e.column(),
        message: strip_position(&e.to_string()),
    })
}

/// serde_json appends " at line L column C"; the error reports those as fields.
fn strip_position(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(at) => message[..at].to_string(),
        None => message.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, serde::Deserialize)]
    #[allow(dead_code)]
    struct Point {
        x: f64,
    }

    #[test]
    fn malformed_json_names_file_line_and_column() {
        let err = parse_json::<Point>("{\n  \"x\": 1,,\n}", Path::new("p.json")).unwrap_err();
        match &err {
            InputError::Json { line, column, .. } => assert_eq!((*line, *column), (2, 10)),
            other => panic!("unexpected {other:?}"),
        }
        assert!(err.to_string().starts_with("p.json:2:10: "), "{err}");
    }

    #[test]
    fn a_byte_order_mark_is_named() {
        let err = parse_json::<Point>("\u{feff}{\"x\": 1}", Path::new("p.json")).unwrap_err();
        assert!(err.to_string().contains("byte order mark"), "{err}");
    }

    #[test]
    fn missing_file_is_a_read_error() {
        let err = read_json::<Point>(Path::new("/nonexistent/elsync.json")).unwrap_err();
        assert!(matches!(err, InputError::Read { .. }), "{err:?}");
    }
}
