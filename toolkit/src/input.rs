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
    /// The path is not a regular file (a directory, a device such as `/dev/zero`, a FIFO).
    #[error("cannot read {}: not a regular file", file.display())]
    NotAFile {
        /// The file the user named.
        file: PathBuf,
    },
    /// The file is larger than its limit ([`MAX_INPUT_BYTES`] for an input file).
    #[error("cannot read {}: larger than the limit of {} MiB for this file", file.display(), mebibytes(*limit))]
    TooLarge {
        /// The file the user named.
        file: PathBuf,
        /// The limit in bytes.
        limit: u64,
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

/// The largest input file read (64 MiB): far above any graph or scenario a run can use
/// (a graph of 10⁶ edges is about 40 MiB), and a bound on the memory a bad path can take.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// `bytes` in MiB, to one decimal where it is not whole.
fn mebibytes(bytes: u64) -> String {
    let mib = bytes as f64 / f64::from(1 << 20);
    match mib.fract() == 0.0 {
        true => format!("{mib}"),
        false => format!("{mib:.1}"),
    }
}

/// The text of the input file `file`: a regular file of at most [`MAX_INPUT_BYTES`]
/// (checked before and while reading, so a growing file cannot pass either). Its kind is
/// checked before it is opened too: opening a FIFO waits for a writer, forever.
///
/// # Errors
/// [`InputError::NotAFile`], [`InputError::TooLarge`], or [`InputError::Read`].
pub fn read_text(file: &Path) -> Result<String, InputError> {
    read_text_limited(file, MAX_INPUT_BYTES)
}

/// The text of `file` as [`read_text`], with a size limit of `limit` bytes.
///
/// # Errors
/// As [`read_text`].
pub fn read_text_limited(file: &Path, limit: u64) -> Result<String, InputError> {
    let read_error = |source| InputError::Read {
        file: file.to_path_buf(),
        source,
    };
    let not_a_file = || InputError::NotAFile {
        file: file.to_path_buf(),
    };
    if !std::fs::metadata(file).map_err(read_error)?.is_file() {
        return Err(not_a_file());
    }
    let handle = std::fs::File::open(file).map_err(read_error)?;
    // Again on the open handle: the path may name another file since the first check.
    let metadata = handle.metadata().map_err(read_error)?;
    if !metadata.is_file() {
        return Err(not_a_file());
    }
    if metadata.len() > limit {
        return Err(InputError::TooLarge {
            file: file.to_path_buf(),
            limit,
        });
    }
    read_bounded(handle, file, limit)
}

/// The text of `reader` (named `file` in errors), read up to `limit` bytes and one more, so
/// that an endless stream takes no more memory than the limit.
///
/// # Errors
/// [`InputError::TooLarge`] past the limit, [`InputError::Read`] if reading fails or the
/// text is not UTF-8.
pub fn read_bounded(
    reader: impl std::io::Read,
    file: &Path,
    limit: u64,
) -> Result<String, InputError> {
    use std::io::Read as _;
    let mut text = String::new();
    reader
        .take(limit.saturating_add(1))
        .read_to_string(&mut text)
        .map_err(|source| InputError::Read {
            file: file.to_path_buf(),
            source,
        })?;
    match text.len() as u64 > limit {
        true => Err(InputError::TooLarge {
            file: file.to_path_buf(),
            limit,
        }),
        false => Ok(text),
    }
}

/// Reads and deserialises the JSON file `file`.
///
/// # Errors
/// As [`read_text`], and [`InputError::Json`] with the line and column if it is malformed
/// or does not match `T`.
pub fn read_json<T: DeserializeOwned>(file: &Path) -> Result<T, InputError> {
    parse_json(&read_text(file)?, file)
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
    let at = |e: serde_json::Error| {
        let (line, column) = position(&e);
        InputError::Json {
            file: file.to_path_buf(),
            line,
            column,
            message: strip_position(&e.to_string()),
        }
    };
    serde_json::from_str::<UniqueKeys>(text).map_err(at)?;
    serde_json::from_str(text).map_err(at)
}

/// The 1-based line and column of serde_json's error `e`: serde_json says column 0 for an
/// error before a line's first character (the end of a file that ends in a newline), which
/// is column 1 of that line.
#[must_use]
pub fn position(e: &serde_json::Error) -> (usize, usize) {
    (e.line().max(1), e.column().max(1))
}

/// Any JSON value whose objects each have every key at most once: serde_json (and so a
/// map such as `initial.agents`) silently keeps the last of two equal keys.
struct UniqueKeys;

impl<'de> serde::Deserialize<'de> for UniqueKeys {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(UniqueKeysVisitor)
    }
}

struct UniqueKeysVisitor;

impl<'de> serde::de::Visitor<'de> for UniqueKeysVisitor {
    type Value = UniqueKeys;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_bool<E>(self, _: bool) -> Result<UniqueKeys, E> {
        Ok(UniqueKeys)
    }
    fn visit_i64<E>(self, _: i64) -> Result<UniqueKeys, E> {
        Ok(UniqueKeys)
    }
    fn visit_u64<E>(self, _: u64) -> Result<UniqueKeys, E> {
        Ok(UniqueKeys)
    }
    fn visit_f64<E>(self, _: f64) -> Result<UniqueKeys, E> {
        Ok(UniqueKeys)
    }
    fn visit_str<E>(self, _: &str) -> Result<UniqueKeys, E> {
        Ok(UniqueKeys)
    }
    fn visit_unit<E>(self) -> Result<UniqueKeys, E> {
        Ok(UniqueKeys)
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<UniqueKeys, A::Error> {
        while seq.next_element::<UniqueKeys>()?.is_some() {}
        Ok(UniqueKeys)
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<UniqueKeys, A::Error> {
        let mut seen = std::collections::HashSet::new();
        while let Some(key) = map.next_key::<String>()? {
            if !seen.insert(key.clone()) {
                return Err(serde::de::Error::custom(format!(
                    "duplicate key `{key}` in an object"
                )));
            }
            map.next_value::<UniqueKeys>()?;
        }
        Ok(UniqueKeys)
    }
}

/// serde_json's message without the " at line L column C" it appends (the error reports
/// those as fields), and in the user's words where serde names a Rust type ("expected struct
/// RawSampling", "expected internally tagged enum Design"): the user wrote JSON, and the
/// type's name is ours.
pub fn strip_position(message: &str) -> String {
    let message = match message.rfind(" at line ") {
        Some(at) => &message[..at],
        None => message,
    };
    let mut out = message.to_string();
    for (rust, json) in [
        (
            "expected internally tagged enum ",
            "expected an object with a `kind`",
        ),
        ("expected struct ", "expected an object"),
        ("expected tuple struct ", "expected a value"),
        (
            "expected enum ",
            "expected one of the names the schema lists",
        ),
    ] {
        while let Some(at) = out.find(rust) {
            let name_end = out[at + rust.len()..]
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .map_or(out.len(), |k| at + rust.len() + k);
            out.replace_range(at..name_end, json);
        }
    }
    out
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

    /// serde's "expected struct RawSampling" names our type, not the user's JSON.
    #[test]
    fn rust_type_names_become_json_words() {
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        #[serde(tag = "kind")]
        enum Shape {
            Circle { r: f64 },
        }
        let err = parse_json::<Point>("3", Path::new("p.json")).unwrap_err();
        assert!(err.to_string().ends_with("expected an object"), "{err}");
        let err = parse_json::<Shape>("3", Path::new("p.json")).unwrap_err();
        assert!(
            err.to_string()
                .ends_with("expected an object with a `kind`"),
            "{err}"
        );
        assert!(!err.to_string().contains("Shape"), "{err}");
    }

    #[test]
    fn a_byte_order_mark_is_named() {
        let err = parse_json::<Point>("\u{feff}{\"x\": 1}", Path::new("p.json")).unwrap_err();
        assert!(err.to_string().contains("byte order mark"), "{err}");
    }

    #[test]
    fn a_duplicate_key_is_named_with_its_line_and_column() {
        let text = "{\"a\": {\"x\": 1,\n \"x\": 2}}";
        let err = parse_json::<serde_json::Value>(text, Path::new("p.json")).unwrap_err();
        let message = err.to_string();
        assert!(
            message.starts_with("p.json:2:") && message.contains("duplicate key `x`"),
            "{message}"
        );
    }

    #[test]
    fn a_device_is_not_a_file() {
        let err = read_text(Path::new("/dev/zero")).unwrap_err();
        assert!(matches!(err, InputError::NotAFile { .. }), "{err:?}");
    }

    #[test]
    fn missing_file_is_a_read_error() {
        let err = read_json::<Point>(Path::new("/nonexistent/elsync.json")).unwrap_err();
        assert!(matches!(err, InputError::Read { .. }), "{err:?}");
    }
}
