//! The output directory of `elsync sweep --out DIR`, resumable:
//!
//! - `DIR/sweep-manifest.json`: the spec, the number of cells and the chunk size; a run
//!   into a directory whose manifest differs is refused (it holds another sweep);
//! - `DIR/chunks/chunk-<first cell>.json`: the table of [`CHUNK_CELLS`] consecutive cells,
//!   each written all at once by [`crate::output::write_all`] when its cells are done, so an
//!   interruption loses at most the chunks in flight; a chunk already there is not rerun;
//! - `DIR/sweep.csv` and `DIR/sweep.npz`: the whole table, written once every chunk is
//!   there, from the chunk files (so a resumed sweep writes the same bytes).

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::error::SweepError;
use super::expand::Expansion;
use super::run::run_cells;
use super::spec::SweepSpec;
use super::table::Table;

/// Cells per chunk file.
pub const CHUNK_CELLS: usize = 64;

/// The file names of the results.
pub const CSV_FILE: &str = "sweep.csv";
/// The columnar file (NumPy `.npz`, see [`super::columnar`]).
pub const NPZ_FILE: &str = "sweep.npz";
const MANIFEST_FILE: &str = "sweep-manifest.json";

/// What identifies a sweep's output directory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Manifest {
    format: String,
    cells: usize,
    chunk_cells: usize,
    spec: SweepSpec,
}

/// A sweep's output directory.
#[derive(Debug)]
pub struct Store {
    dir: PathBuf,
    cells: usize,
    /// One writer at a time: [`crate::output::write_all`] stages in a directory per process.
    writing: Mutex<()>,
}

/// How much work a call of [`Store::run`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Progress {
    /// Cells run now.
    pub ran: usize,
    /// Cells found done in the directory.
    pub resumed: usize,
}

impl Store {
    /// Opens (or starts) the output directory of the sweep `expansion`.
    ///
    /// # Errors
    /// [`SweepError::OutDir`] if it cannot be written or holds another sweep.
    pub fn open(dir: &Path, expansion: &Expansion) -> Result<Self, SweepError> {
        let manifest = Manifest {
            format: "elsync-sweep-out/1".into(),
            cells: expansion.len(),
            chunk_cells: CHUNK_CELLS,
            spec: expansion.spec().clone(),
        };
        let store = Self {
            dir: dir.to_path_buf(),
            cells: expansion.len(),
            writing: Mutex::new(()),
        };
        store.refuse_symlinked_chunks()?;
        let path = dir.join(MANIFEST_FILE);
        match std::fs::read_to_string(&path) {
            Ok(text) => match serde_json::from_str::<Manifest>(&text) {
                Ok(found) if found == manifest => Ok(store),
                _ => Err(store.error(format!(
                    "{} describes another sweep (a different spec); use another directory",
                    path.display()
                ))),
            },
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                let text = serde_json::to_string_pretty(&manifest)
                    .map_err(|e| SweepError::Internal(e.to_string()))?;
                store.write(dir, MANIFEST_FILE, text.as_bytes())?;
                Ok(store)
            }
            Err(e) => Err(store.error(format!("cannot read {}: {e}", path.display()))),
        }
    }

    /// The spec and the whole table of the finished sweep in `dir` (for `elsync report
    /// --sweep DIR`), from its manifest and chunk files; nothing is written.
    ///
    /// # Errors
    /// [`SweepError::OutDir`] if `dir` is not a sweep's output directory (no readable
    /// manifest) or the sweep there is not finished (a chunk is missing).
    pub fn read(dir: &Path) -> Result<(SweepSpec, Table), SweepError> {
        let path = dir.join(MANIFEST_FILE);
        let not_a_sweep = |why: String| SweepError::OutDir {
            dir: dir.to_path_buf(),
            problem: format!("not the output directory of `elsync sweep --out`: {why}"),
        };
        let text = std::fs::read_to_string(&path)
            .map_err(|e| not_a_sweep(format!("cannot read {}: {e}", path.display())))?;
        let manifest: Manifest = serde_json::from_str(&text)
            .map_err(|e| not_a_sweep(format!("{} is not a sweep manifest: {e}", path.display())))?;
        if manifest.chunk_cells != CHUNK_CELLS {
            return Err(not_a_sweep(format!(
                "{} has chunks of {} cells, this elsync writes {CHUNK_CELLS}",
                path.display(),
                manifest.chunk_cells
            )));
        }
        let store = Self {
            dir: dir.to_path_buf(),
            cells: manifest.cells,
            writing: Mutex::new(()),
        };
        let mut rows = Vec::with_capacity(store.cells);
        for k in 0..store.cells.div_ceil(CHUNK_CELLS) {
            let cells = store.chunk_cells(k);
            let table = store.done(k).ok_or_else(|| {
                store.error(format!(
                    "the sweep is not finished: cells {}..{} are missing (rerun `elsync sweep` \
                     with this --out to complete it)",
                    cells.start, cells.end
                ))
            })?;
            rows.extend(table.into_rows(cells.start));
        }
        Ok((manifest.spec, Table::new(rows)))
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

    /// The table of chunk `k` if its file is there and complete.
    fn done(&self, k: usize) -> Option<Table> {
        let cells = self.chunk_cells(k);
        let text =
            std::fs::read_to_string(self.chunks_dir().join(Self::chunk_name(cells.start))).ok()?;
        let table: Table = serde_json::from_str(&text).ok()?;
        (table.rows.len() == cells.len()).then_some(table)
    }

    /// Runs every chunk not yet in the directory (in parallel), then writes the CSV and the
    /// `.npz` of the whole sweep; `on_resumed(n)` once, with the number of cells found
    /// done, then `on_cell()` after each cell run.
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
        let chunks = self.cells.div_ceil(CHUNK_CELLS);
        let pending: Vec<usize> = (0..chunks).filter(|&k| self.done(k).is_none()).collect();
        let ran: usize = pending.iter().map(|&k| self.chunk_cells(k).len()).sum();
        on_resumed(self.cells - ran);
        pending.par_iter().try_for_each(|&k| {
            let cells = self.chunk_cells(k);
            let table = Table::new(run_cells(expansion, cells.clone(), &on_cell)?);
            let text =
                serde_json::to_string(&table).map_err(|e| SweepError::Internal(e.to_string()))?;
            self.write(
                &self.chunks_dir(),
                &Self::chunk_name(cells.start),
                text.as_bytes(),
            )
        })?;
        let mut rows = Vec::with_capacity(self.cells);
        for k in 0..chunks {
            let table = self
                .done(k)
                .ok_or_else(|| self.error(format!("chunk {k} vanished while the sweep ran")))?;
            rows.extend(table.into_rows(self.chunk_cells(k).start));
        }
        let table = Table::new(rows);
        let csv = table.to_csv();
        let npz = super::columnar::to_npz(&table)?;
        let _one = self
            .writing
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        crate::output::write_all(&self.dir, &[(CSV_FILE, csv.as_bytes()), (NPZ_FILE, &npz)])
            .map_err(|e| self.error(e.to_string()))?;
        let progress = Progress {
            ran,
            resumed: self.cells - ran,
        };
        Ok((table, progress))
    }
}
