//! The table as a columnar file that pandas and polars read in one line: a NumPy `.npz`
//! archive (an uncompressed ZIP of one `.npy` array per column, the format of
//! `numpy.savez`):
//!
//! ```python
//! df = pandas.DataFrame(dict(numpy.load("sweep.npz")))   # or polars.DataFrame(...)
//! ```
//!
//! Why not Parquet or Arrow IPC: the arrow crates (arrow-array, arrow-ipc, and parquet's
//! encoders) cost minutes of the CI's 30-minute budget of which ~25 are spent, while NumPy is
//! already a dependency of the Python side, and the format is ~100 lines here. Column order
//! is kept (`numpy.load` lists the archive's entries in order).
//!
//! Types are the spec's ([`super::expand::Expansion::column_types`]), the same whatever the
//! results: a number column is `<f8` with NaN where a value is missing (an option that is
//! absent, a diverged run's summary), the cell index and an axis of integers `<i8`, a
//! verdict column `<f8` with 1, 0 and NaN (numpy has no nullable boolean; pandas' is
//! `.astype("boolean")`), text `<U n` (n its longest value) with "" where missing. Member
//! names are UTF-8, flagged so in the archive (bit 11), so that numpy reads a non-ASCII
//! follower id as written.

use super::error::SweepError;
use super::row::Datum;
use super::table::{ColumnType, Table};

/// The `.npz` bytes of `table`, whose columns have `types`.
///
/// # Errors
/// [`SweepError::Internal`] if the archive would exceed the 4 GiB of a ZIP without ZIP64,
/// or an integer column holds another value.
pub fn to_npz(table: &Table, types: &[ColumnType]) -> Result<Vec<u8>, SweepError> {
    let mut zip = Zip::default();
    for ((c, name), &kind) in table.columns.iter().enumerate().zip(types) {
        zip.add(&format!("{name}.npy"), &npy(table, c, kind)?)?;
    }
    zip.finish()
}

/// Column `c` of type `kind` as a `.npy` file (format version 1.0).
fn npy(table: &Table, c: usize, kind: ColumnType) -> Result<Vec<u8>, SweepError> {
    let (descr, body) = match kind {
        ColumnType::Text => text_column(table, c),
        ColumnType::Int => ("<i8".to_string(), int_column(table, c)?),
        ColumnType::Float | ColumnType::Bool => (
            "<f8".to_string(),
            table
                .column(c)
                .flat_map(|d| float_of(d).to_le_bytes())
                .collect(),
        ),
    };
    let mut header = format!(
        "{{'descr': '{descr}', 'fortran_order': False, 'shape': ({},), }}",
        table.rows.len()
    );
    // Magic (6) + version (2) + length (2) + header, padded to a multiple of 64, ending "\n".
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend((header.len() as u16).to_le_bytes());
    out.extend(header.as_bytes());
    out.extend(body);
    Ok(out)
}

/// An integer column's bytes: every value an integer (the spec makes it so).
fn int_column(table: &Table, c: usize) -> Result<Vec<u8>, SweepError> {
    let mut body = Vec::with_capacity(table.rows.len() * 8);
    for d in table.column(c) {
        match d {
            Datum::Int(i) => body.extend(i.to_le_bytes()),
            other => {
                return Err(SweepError::Internal(format!(
                    "column `{}` of integers holds {other:?}",
                    table.columns[c]
                )))
            }
        }
    }
    Ok(body)
}

/// A float column's value: integers and booleans widened, a missing value NaN.
fn float_of(d: &Datum) -> f64 {
    match d {
        Datum::Float(x) => *x,
        Datum::Int(i) => *i as f64,
        Datum::Bool(b) => f64::from(u8::from(*b)),
        Datum::Text(_) | Datum::Null => f64::NAN,
    }
}

/// A text column as UTF-32 (`<U n`), every value padded to the longest.
fn text_column(table: &Table, c: usize) -> (String, Vec<u8>) {
    let texts: Vec<String> = table
        .column(c)
        .map(|d| match d {
            Datum::Text(s) => s.clone(),
            Datum::Null => String::new(),
            other => super::table::csv_text(other),
        })
        .collect();
    let width = texts
        .iter()
        .map(|s| s.chars().count())
        .max()
        .unwrap_or(0)
        .max(1);
    let mut body = Vec::with_capacity(texts.len() * width * 4);
    for s in &texts {
        let n = s.chars().count();
        body.extend(s.chars().flat_map(|ch| u32::from(ch).to_le_bytes()));
        body.extend(std::iter::repeat_n(0u8, (width - n) * 4));
    }
    (format!("<U{width}"), body)
}

/// An uncompressed ZIP archive being written.
#[derive(Default)]
struct Zip {
    bytes: Vec<u8>,
    central: Vec<u8>,
    entries: u16,
}

/// A 1980-01-01 00:00 DOS date: archives of the same table are the same bytes.
const DOS_DATE: u16 = 0x21;

/// The general-purpose flag "the name is UTF-8" (bit 11, APPNOTE 4.4.4); without it readers
/// take the name for CP437.
const UTF8_NAME: u16 = 1 << 11;

impl Zip {
    fn add(&mut self, name: &str, data: &[u8]) -> Result<(), SweepError> {
        let too_big = || SweepError::Internal("the .npz archive would exceed 4 GiB".into());
        let offset = u32::try_from(self.bytes.len()).map_err(|_| too_big())?;
        let size = u32::try_from(data.len()).map_err(|_| too_big())?;
        self.entries = self
            .entries
            .checked_add(1)
            .ok_or_else(|| SweepError::Internal("more than 65535 columns".into()))?;
        let crc = crc32(data);
        let name_len = name.len() as u16;
        let mut local = 0x0403_4b50_u32.to_le_bytes().to_vec();
        for v in [20_u16, UTF8_NAME, 0, 0, DOS_DATE] {
            local.extend(v.to_le_bytes());
        }
        for v in [crc, size, size] {
            local.extend(v.to_le_bytes());
        }
        for v in [name_len, 0] {
            local.extend(v.to_le_bytes());
        }
        self.central.extend(0x0201_4b50_u32.to_le_bytes());
        for v in [20_u16, 20, UTF8_NAME, 0, 0, DOS_DATE] {
            self.central.extend(v.to_le_bytes());
        }
        for v in [crc, size, size] {
            self.central.extend(v.to_le_bytes());
        }
        for v in [name_len, 0, 0, 0, 0] {
            self.central.extend(v.to_le_bytes());
        }
        for v in [0_u32, offset] {
            self.central.extend(v.to_le_bytes());
        }
        self.central.extend(name.as_bytes());
        self.bytes.extend(local);
        self.bytes.extend(name.as_bytes());
        self.bytes.extend(data);
        u32::try_from(self.bytes.len()).map_err(|_| too_big())?;
        Ok(())
    }

    fn finish(mut self) -> Result<Vec<u8>, SweepError> {
        let offset = self.bytes.len() as u32;
        let size = u32::try_from(self.central.len())
            .map_err(|_| SweepError::Internal("the .npz directory would exceed 4 GiB".into()))?;
        self.bytes.extend(std::mem::take(&mut self.central));
        self.bytes.extend(0x0605_4b50_u32.to_le_bytes());
        for v in [0_u16, 0, self.entries, self.entries] {
            self.bytes.extend(v.to_le_bytes());
        }
        for v in [size, offset] {
            self.bytes.extend(v.to_le_bytes());
        }
        self.bytes.extend(0_u16.to_le_bytes());
        Ok(self.bytes)
    }
}

/// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320), as ZIP uses.
fn crc32(data: &[u8]) -> u32 {
    let table: Vec<u32> = (0..256_u32)
        .map(|n| {
            (0..8).fold(n, |c, _| {
                if c & 1 == 1 {
                    0xEDB8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                }
            })
        })
        .collect();
    !data.iter().fold(!0_u32, |c, &b| {
        table[((c ^ u32::from(b)) & 0xFF) as usize] ^ (c >> 8)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_of_the_check_string() {
        // The standard check value of CRC-32/ISO-HDLC.
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn npy_headers_are_aligned_to_64_bytes() {
        let table = Table {
            columns: vec!["a".into()],
            rows: vec![vec![Datum::Float(1.5)], vec![Datum::Null]],
        };
        let bytes = npy(&table, 0, ColumnType::Float).unwrap();
        let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!((10 + header_len) % 64, 0);
        assert_eq!(bytes.len(), 10 + header_len + 16);
        assert_eq!(
            &bytes[10 + header_len..10 + header_len + 8],
            &1.5_f64.to_le_bytes()
        );
        assert!(f64::from_le_bytes(bytes[10 + header_len + 8..].try_into().unwrap()).is_nan());
    }
}
