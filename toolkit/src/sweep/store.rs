//! The output directory of `elsync sweep --out DIR`, resumable:
//!
//! - `DIR/sweep-manifest.json`: the spec, the number of cells and the chunk size; a run
//!   into a directory whose manifest differs is refused (it holds another sweep), a
//!   manifest that does not parse is named corrupt (file:line:column), and a non-empty
//!   directory without a manifest is refused (its files are not a sweep's: nothing of them
//!   is overwritten);
//! - `DIR/chunks/chunk-<first cell>.json`: the table of [`CHUNK_CELLS`] consecutive cells
//!   and a digest of it and of the manifest (64-bit FNV-1a: it detects corruption and
//!   edits, it is not a signature), each written all at once by [`crate::output::write_all`]
//!   when its cells are done, so an interruption loses at most the chunks in flight; a
//!   chunk already there is not rerun if it passes its check (digest, columns, one row per
//!   cell, finite numbers), and is rerun, with the reason reported, if it does not;
//! - `DIR/sweep.csv` and `DIR/sweep.npz`: the whole table, written once every chunk is
//!   there, from the chunk files (so a resumed sweep writes the same bytes).
//!
//! A run that fails before any chunk is written leaves nothing behind: the manifest, and
//! the directories it created, are removed.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::batch::run_cells;
use super::error::SweepError;
use super::expand::Expansion;
use super::row::Datum;
use super::spec::SweepSpec;
use super::table::Table;

/// Cells per chunk file.
pub const CHUNK_CELLS: usize = 64;

/// The file names of the results.
pub const CSV_FILE: &str = "sweep.csv";
/// The columnar file (NumPy `.npz`, see [`super::columnar`]).
pub const NPZ_FILE: &str = "sweep.npz";
const MANIFEST_FILE: &str = "sweep-manifest.json";
const CHUNK_FORMAT: &str = "elsync-sweep-chunk/1";

/// What identifies a sweep's output directory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Manifest {
    format: String,
    cells: usize,
    chunk_cells: usize,
    spec: SweepSpec,
}

impl Manifest {
    /// The manifest with its spec's paths in one spelling ([`SweepSpec::normalised`]).
    fn normalised(&self) -> Self {
        Self {
            spec: self.spec.normalised(),
            ..self.clone()
        }
    }
}

/// A chunk file.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Chunk {
    format: String,
    first: usize,
    digest: String,
    table: Table,
}

/// A sweep's output directory.
#[derive(Debug)]
pub struct Store {
    dir: PathBuf,
    cells: usize,
    columns: Vec<String>,
    /// The manifest's text: the key of every chunk's digest.
    manifest: String,
    /// What this run created (for the clean-up after a failure): the manifest, and the
    /// directory itself if it did not exist.
    created: Option<Created>,
    /// One writer at a time: [`crate::output::write_all`] stages in a directory per process.
    writing: Mutex<()>,
}

#[derive(Debug, Clone, Copy)]
struct Created {
    dir: bool,
}

/// How much work a call of [`Store::run`] did.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Progress {
    /// Cells run now.
    pub ran: usize,
    /// Cells found done in the directory.
    pub resumed: usize,
    /// Chunk files that failed their check and were rerun: (file, why).
    pub rejected: Vec<(String, String)>,
}

impl Store {
    /// Opens (or starts) the output directory of the sweep `expansion`.
    ///
    /// # Errors
    /// [`SweepError::OutDir`] if it cannot be written, holds another sweep or files that
    /// are not a sweep's, or its manifest is corrupt.
    pub fn open(dir: &Path, expansion: &Expansion) -> Result<Self, SweepError> {
        let manifest = Manifest {
            format: "elsync-sweep-out/1".into(),
            cells: expansion.len(),
            chunk_cells: CHUNK_CELLS,
            spec: expansion.spec().clone(),
        };
        let text = serde_json::to_string_pretty(&manifest)
            .map_err(|e| SweepError::Internal(e.to_string()))?;
        let mut store = Self {
            dir: dir.to_path_buf(),
            cells: expansion.len(),
            columns: expansion.columns().to_vec(),
            manifest: text,
            created: None,
            writing: Mutex::new(()),
        };
        store.refuse_symlinked_chunks()?;
        // Before any cell runs: a `chunks` that cannot be written (a file, read-only) failed
        // only once the first 64 cells were done.
        crate::output::check_writable(&store.chunks_dir())
            .map_err(|e| store.error(e.to_string()))?;
        let path = dir.join(MANIFEST_FILE);
        match read_inside(dir, &path, MANIFEST_LIMIT) {
            Ok(text) => match serde_json::from_str::<Manifest>(&text) {
                Ok(found) if found.normalised() == manifest.normalised() => {
                    // The same sweep, perhaps with its paths spelt otherwise: the chunks'
                    // digests are keyed by the manifest as written there.
                    store.manifest = text;
                    Ok(store)
                }
                Ok(_) => Err(store.error(format!(
                    "{} describes another sweep (a different spec); use another directory",
                    path.display()
                ))),
                Err(e) => Err(store.error(format!(
                    "{}:{}:{}: corrupt sweep manifest ({}); remove the directory or use \
                     another",
                    path.display(),
                    crate::input::position(&e).0,
                    crate::input::position(&e).1,
                    crate::input::strip_position(&e.to_string())
                ))),
            },
            Err(None) => {
                store.refuse_foreign_files()?;
                store.created = Some(Created {
                    dir: std::fs::symlink_metadata(dir).is_err(),
                });
                let manifest = store.manifest.clone();
                if let Err(e) = store.write(dir, MANIFEST_FILE, manifest.as_bytes()) {
                    store.clean_up();
                    return Err(e);
                }
                Ok(store)
            }
            Err(Some(why)) => Err(store.error(why)),
        }
    }

    /// The sweep and the whole table of the finished sweep in `dir` (for `elsync report
    /// --sweep DIR`), from its manifest and chunk files, each chunk checked as on a resume;
    /// nothing is written.
    ///
    /// # Errors
    /// [`SweepError::OutDir`] if `dir` is not a sweep's output directory (no readable
    /// manifest), the sweep there is not finished (a chunk is missing) or a chunk fails its
    /// check; the spec's errors if the manifest's spec no longer checks.
    pub fn read(dir: &Path) -> Result<(Expansion, Table), SweepError> {
        let path = dir.join(MANIFEST_FILE);
        let not_a_sweep = |why: String| SweepError::OutDir {
            dir: dir.to_path_buf(),
            problem: format!("not the output directory of `elsync sweep --out`: {why}"),
        };
        let text = read_inside(dir, &path, MANIFEST_LIMIT).map_err(|why| {
            not_a_sweep(why.unwrap_or_else(|| format!("{} does not exist", path.display())))
        })?;
        let manifest: Manifest = serde_json::from_str(&text)
            .map_err(|e| not_a_sweep(format!("{} is not a sweep manifest: {e}", path.display())))?;
        if manifest.chunk_cells != CHUNK_CELLS {
            return Err(not_a_sweep(format!(
                "{} has chunks of {} cells, this elsync writes {CHUNK_CELLS}",
                path.display(),
                manifest.chunk_cells
            )));
        }
        let expansion = Expansion::new(manifest.spec.clone(), &path)?;
        if manifest.cells != expansion.len() {
            return Err(not_a_sweep(format!(
                "{} names {} cells but its spec has {}",
                path.display(),
                manifest.cells,
                expansion.len()
            )));
        }
        let store = Self {
            dir: dir.to_path_buf(),
            cells: manifest.cells,
            columns: expansion.columns().to_vec(),
            manifest: serde_json::to_string_pretty(&manifest)
                .map_err(|e| SweepError::Internal(e.to_string()))?,
            created: None,
            writing: Mutex::new(()),
        };
        let mut table = Table::new(store.columns.clone(), Vec::new())?;
        for k in 0..store.cells.div_ceil(CHUNK_CELLS) {
            let cells = store.chunk_cells(k);
            let chunk = store.done(k).ok_or_else(|| {
                store.error(format!(
                    "the sweep is not finished: cells {}..{} are missing (rerun `elsync sweep` \
                     with this --out to complete it)",
                    cells.start, cells.end
                ))
            })?;
            let chunk = chunk
                .map_err(|why| store.error(format!("{}: {why}", Self::chunk_name(cells.start))))?;
            table.rows.extend(chunk.rows);
        }
        Ok((expansion, table))
    }

    fn error(&self, problem: String) -> SweepError {
        SweepError::OutDir {
            dir: self.dir.clone(),
            problem,
        }
    }

    fn write(&self, dir: &Path, name: &str, bytes: &[u8]) -> Result<(), SweepError> {
        let _one = self
            .writing
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        crate::output::write_all(dir, &[(name, bytes)]).map_err(|e| self.error(e.to_string()))
    }

    /// A `chunks` entry that is a symbolic link would make every chunk be written through it,
    /// outside the output directory: refused, whatever it points to.
    fn refuse_symlinked_chunks(&self) -> Result<(), SweepError> {
        match std::fs::symlink_metadata(self.chunks_dir()) {
            Ok(m) if m.file_type().is_symlink() => Err(self.error(format!(
                "{} is a symbolic link; refusing to write the chunks through it",
                self.chunks_dir().display()
            ))),
            _ => Ok(()),
        }
    }

    /// A directory without a manifest must be new or empty: its files are not a sweep's.
    fn refuse_foreign_files(&self) -> Result<(), SweepError> {
        let Ok(entries) = std::fs::read_dir(&self.dir) else {
            return Ok(());
        };
        let mut names: Vec<String> = entries
            .filter_map(Result::ok)
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        match names.first() {
            None => Ok(()),
            Some(first) => Err(self.error(format!(
                "holds {} file(s) ({first}{}) but no {MANIFEST_FILE}: not a sweep's output; \
                 refusing to overwrite them (use a new or empty directory)",
                names.len(),
                if names.len() > 1 { ", …" } else { "" }
            ))),
        }
    }

    /// After a failure of a new directory's run with no chunk written: removes the
    /// manifest, an empty `chunks`, and the directory if this run created it and it is
    /// empty (never anything else).
    fn clean_up(&self) {
        let Some(created) = self.created else {
            return;
        };
        let has_chunk = std::fs::read_dir(self.chunks_dir())
            .map(|mut d| d.next().is_some())
            .unwrap_or(false);
        if has_chunk {
            return;
        }
        let _ = std::fs::remove_file(self.dir.join(MANIFEST_FILE));
        let _ = std::fs::remove_dir(self.chunks_dir());
        if created.dir {
            let _ = std::fs::remove_dir(&self.dir);
        }
    }

    fn chunks_dir(&self) -> PathBuf {
        self.dir.join("chunks")
    }

    fn chunk_name(first: usize) -> String {
        format!("chunk-{first:09}.json")
    }

    /// The cells of chunk `k`.
    fn chunk_cells(&self, k: usize) -> std::ops::Range<usize> {
        k * CHUNK_CELLS..((k + 1) * CHUNK_CELLS).min(self.cells)
    }

    /// The digest of chunk `first`'s table text, keyed by the manifest.
    fn digest(&self, first: usize, table: &str) -> String {
        let key = format!("{}\n{first}\n", self.manifest);
        format!("{:016x}", fnv1a(key.bytes().chain(table.bytes())))
    }

    /// The text of chunk `first`'s file.
    fn chunk_text(&self, first: usize, table: Table) -> Result<String, SweepError> {
        let internal = |e: serde_json::Error| SweepError::Internal(e.to_string());
        let digest = self.digest(first, &serde_json::to_string(&table).map_err(internal)?);
        let chunk = Chunk {
            format: CHUNK_FORMAT.into(),
            first,
            digest,
            table,
        };
        serde_json::to_string(&chunk).map_err(internal)
    }

    /// The table of chunk `k`: `None` if its file is absent, `Err(why)` if it fails its
    /// check.
    fn done(&self, k: usize) -> Option<Result<Table, String>> {
        let cells = self.chunk_cells(k);
        let path = self.chunks_dir().join(Self::chunk_name(cells.start));
        let limit = chunk_limit(cells.len(), self.columns.len());
        match read_inside(&self.dir, &path, limit) {
            Ok(text) => Some(self.verify(cells, &text)),
            Err(None) => None,
            Err(Some(why)) => Some(Err(why)),
        }
    }

    fn verify(&self, cells: std::ops::Range<usize>, text: &str) -> Result<Table, String> {
        let chunk: Chunk = serde_json::from_str(text).map_err(|e| e.to_string())?;
        let table_text = serde_json::to_string(&chunk.table).map_err(|e| e.to_string())?;
        if chunk.format != CHUNK_FORMAT || chunk.first != cells.start {
            return Err(format!("not the chunk of cells {cells:?}"));
        }
        if chunk.digest != self.digest(cells.start, &table_text) {
            return Err("its digest does not match its contents and this sweep".into());
        }
        if chunk.table.columns != self.columns {
            return Err("its columns are not this sweep's".into());
        }
        let indices: Vec<Datum> = cells.map(|c| Datum::Int(c as i64)).collect();
        if chunk
            .table
            .rows
            .iter()
            .map(|r| r.first())
            .ne(indices.iter().map(Some))
            || chunk
                .table
                .rows
                .iter()
                .any(|r| r.len() != self.columns.len())
        {
            return Err("it does not have one row per cell".into());
        }
        Ok(chunk.table)
    }

    /// Runs every chunk not yet in the directory (in parallel), then writes the CSV and the
    /// `.npz` of the whole sweep; `on_resumed(n)` once, with the number of cells found
    /// done, then `on_cell()` after each cell run. A failure before any chunk is written
    /// leaves nothing of a new directory.
    ///
    /// # Errors
    /// [`SweepError::OutDir`] if a file cannot be written, [`SweepError::Cell`] for a bad
    /// cell (never after [`Expansion::check_all`]).
    pub fn run(
        &self,
        expansion: &Expansion,
        on_resumed: impl FnOnce(usize),
        on_cell: impl Fn() + Sync,
    ) -> Result<(Table, Progress), SweepError> {
        let result = self.run_chunks(expansion, on_resumed, on_cell);
        if result.is_err() {
            self.clean_up();
        }
        result
    }

    fn run_chunks(
        &self,
        expansion: &Expansion,
        on_resumed: impl FnOnce(usize),
        on_cell: impl Fn() + Sync,
    ) -> Result<(Table, Progress), SweepError> {
        let chunks = self.cells.div_ceil(CHUNK_CELLS);
        let mut rejected = Vec::new();
        let mut pending = Vec::new();
        for k in 0..chunks {
            match self.done(k) {
                Some(Ok(_)) => {}
                Some(Err(why)) => {
                    rejected.push((Self::chunk_name(self.chunk_cells(k).start), why));
                    pending.push(k);
                }
                None => pending.push(k),
            }
        }
        let ran: usize = pending.iter().map(|&k| self.chunk_cells(k).len()).sum();
        on_resumed(self.cells - ran);
        pending.par_iter().try_for_each(|&k| {
            let cells = self.chunk_cells(k);
            let rows = run_cells(expansion, cells.clone(), &on_cell)?;
            let text = self.chunk_text(cells.start, Table::new(self.columns.clone(), rows)?)?;
            self.write(
                &self.chunks_dir(),
                &Self::chunk_name(cells.start),
                text.as_bytes(),
            )
        })?;
        let mut table = Table::new(self.columns.clone(), Vec::new())?;
        for k in 0..chunks {
            let chunk = self.done(k).and_then(Result::ok).ok_or_else(|| {
                self.error(format!("chunk {k} vanished or changed while the sweep ran"))
            })?;
            table.rows.extend(chunk.rows);
        }
        let csv = table.to_csv();
        let npz = super::columnar::to_npz(&table, expansion.column_types())?;
        let _one = self
            .writing
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        crate::output::write_all(&self.dir, &[(CSV_FILE, csv.as_bytes()), (NPZ_FILE, &npz)])
            .map_err(|e| self.error(e.to_string()))?;
        let progress = Progress {
            ran,
            resumed: self.cells - ran,
            rejected,
        };
        Ok((table, progress))
    }
}

/// The largest manifest read back: the spec it holds was an input file.
const MANIFEST_LIMIT: u64 = crate::input::MAX_INPUT_BYTES;

/// The largest chunk file read back for `cells` cells of `columns` columns: 64 bytes a value
/// (a float's shortest text is at most 24 bytes, its quotes and comma 3), and the input
/// limit besides for the column names and the rows' error messages.
fn chunk_limit(cells: usize, columns: usize) -> u64 {
    crate::input::MAX_INPUT_BYTES + 64 * (cells as u64) * (columns as u64)
}

/// The text of `path`, a file that this program wrote into the output directory `dir`, read
/// with the checks of an input file (a regular file, at most `limit` bytes, a FIFO refused
/// before it is opened) and refused if it is a symbolic link out of `dir`: a file there may
/// have been replaced by anything. `Err(None)` if it does not exist, `Err(Some(why))` if it
/// cannot be read or fails a check.
fn read_inside(dir: &Path, path: &Path, limit: u64) -> Result<String, Option<String>> {
    let link = match std::fs::symlink_metadata(path) {
        Ok(m) => m.file_type().is_symlink(),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Err(None),
        Err(e) => return Err(Some(format!("cannot read {}: {e}", path.display()))),
    };
    if link {
        let inside = match (std::fs::canonicalize(path), std::fs::canonicalize(dir)) {
            (Ok(target), Ok(dir)) => target.starts_with(dir),
            _ => false,
        };
        if !inside {
            return Err(Some(format!(
                "{} is a symbolic link out of the output directory; refusing to read it",
                path.display()
            )));
        }
    }
    crate::input::read_text_limited(path, limit).map_err(|e| Some(e.to_string()))
}

/// 64-bit FNV-1a of `bytes`.
fn fnv1a(bytes: impl Iterator<Item = u8>) -> u64 {
    bytes.fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_of_known_strings() {
        // The published FNV-1a 64 test vectors.
        assert_eq!(fnv1a("".bytes()), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a("a".bytes()), 0xaf63_dc4c_8601_ec8c);
    }
}
