//! Writing an exported crate all together or not at all: the tree is written into a fresh
//! staging directory beside `--out` and renamed to it only once every file is complete, so a
//! failure leaves no partial crate. `--out` must not exist or be an empty directory.

use std::path::{Path, PathBuf};

use crate::export::error::ExportError;
use crate::output::OutputError;

fn at(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError {
        path: path.to_path_buf(),
        source,
    }
}

/// Refuses an `out` that exists and is not an empty directory (before any work).
///
/// # Errors
/// [`ExportError::OutNotEmpty`].
pub fn check_out(out: &Path) -> Result<(), ExportError> {
    use std::os::unix::fs::FileTypeExt;
    let Ok(meta) = out.symlink_metadata() else {
        return Ok(());
    };
    let kind = meta.file_type();
    let found = if kind.is_dir() {
        match std::fs::read_dir(out).map(|mut d| d.next().is_none()) {
            Ok(true) => return Ok(()),
            Ok(false) => "a directory with files",
            Err(_) => "a directory that cannot be read",
        }
    } else if kind.is_symlink() {
        "a symbolic link"
    } else if kind.is_fifo() {
        "a FIFO"
    } else if kind.is_file() {
        "a regular file"
    } else {
        "a device or socket"
    };
    Err(ExportError::OutNotEmpty {
        dir: out.to_path_buf(),
        found,
    })
}

/// Writes every `(relative path, contents)` of `files` as the directory `out`.
///
/// # Errors
/// [`ExportError::OutNotEmpty`], or [`ExportError::Output`] naming the path that failed; then
/// nothing is left of the new files.
pub fn write(out: &Path, files: &[(PathBuf, String)]) -> Result<(), ExportError> {
    check_out(out)?;
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&parent).map_err(at(&parent))?;
    let name = out
        .file_name()
        .map_or("out".into(), |n| n.to_string_lossy());
    let staging = parent.join(format!(".{name}.elsync-tmp-{}", std::process::id()));
    let result = stage(&staging, files).and_then(|()| {
        if out.is_dir() {
            std::fs::remove_dir(out).map_err(at(out))?;
        }
        std::fs::rename(&staging, out).map_err(at(out))
    });
    if result.is_err() {
        let _ = std::fs::remove_dir_all(&staging);
    }
    Ok(result?)
}

fn stage(staging: &Path, files: &[(PathBuf, String)]) -> Result<(), OutputError> {
    std::fs::create_dir(staging).map_err(at(staging))?;
    for (rel, contents) in files {
        let path = staging.join(rel);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(at(dir))?;
        }
        std::fs::write(&path, contents).map_err(at(&path))?;
    }
    Ok(())
}
