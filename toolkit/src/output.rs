//! Writing a set of files into an output directory all together or not at all.
//!
//! The files are first written into a fresh temporary directory inside the output directory
//! and renamed into place only once every one of them is complete: a failure while writing
//! (a full disk, a permission) leaves the old files as they were. A rename replaces a
//! symlink in the output directory by the new file instead of writing through it, so no file
//! outside the directory is ever touched.

use std::path::{Path, PathBuf};

/// The output directory could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {source}", path.display())]
pub struct OutputError {
    /// The directory or file that failed.
    pub path: PathBuf,
    /// What the operating system said.
    pub source: std::io::Error,
}

fn at(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError {
        path: path.to_path_buf(),
        source,
    }
}

/// Checks before any work that `dir` can be written (or created): a probe file is created
/// and removed in `dir`, or, if it does not exist yet, in its nearest existing ancestor, so
/// the check leaves nothing behind.
///
/// # Errors
/// [`OutputError`] naming the directory or the probe that failed.
pub fn check_writable(dir: &Path) -> Result<(), OutputError> {
    let existing = dir
        .ancestors()
        .find(|a| a.as_os_str().is_empty() || a.symlink_metadata().is_ok())
        .filter(|a| !a.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !existing.is_dir() {
        return Err(at(existing)(std::io::Error::other("not a directory")));
    }
    let probe = existing.join(format!(".elsync-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(at(&probe))?;
    std::fs::remove_file(&probe).map_err(at(&probe))
}

/// Writes every `(name, contents)` of `files` into `dir` (created if missing); `name` is a
/// plain file name.
///
/// # Errors
/// [`OutputError`] naming the path that failed; then none of the new files is in `dir`.
pub fn write_all(dir: &Path, files: &[(&str, &[u8])]) -> Result<(), OutputError> {
    std::fs::create_dir_all(dir).map_err(at(dir))?;
    let staging = dir.join(format!(".elsync-tmp-{}", std::process::id()));
    if staging.symlink_metadata().is_ok() {
        std::fs::remove_dir_all(&staging).map_err(at(&staging))?;
    }
    std::fs::create_dir(&staging).map_err(at(&staging))?;
    let result = stage_and_move(&staging, dir, files);
    // The staging directory is empty after a success; after a failure it holds the partial
    // files, which are removed (an error removing them would hide the first one).
    let _ = std::fs::remove_dir_all(&staging);
    result
}

fn stage_and_move(staging: &Path, dir: &Path, files: &[(&str, &[u8])]) -> Result<(), OutputError> {
    for (name, contents) in files {
        let path = staging.join(name);
        std::fs::write(&path, contents).map_err(at(&path))?;
    }
    for (name, _) in files {
        let target = dir.join(name);
        if target.symlink_metadata().is_ok_and(|m| m.is_dir()) {
            return Err(at(&target)(std::io::Error::other("is a directory")));
        }
    }
    for (name, _) in files {
        let target = dir.join(name);
        std::fs::rename(staging.join(name), &target).map_err(at(&target))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("elsync-output-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    #[test]
    fn a_failing_file_leaves_the_old_files() {
        let dir = scratch("fail");
        write_all(&dir, &[("a.txt", b"old a"), ("b.txt", b"old b")]).unwrap();
        // A name that cannot be created (a missing subdirectory) fails after a.txt is staged.
        let err = write_all(&dir, &[("a.txt", b"new a"), ("no/b.txt", b"new b")]).unwrap_err();
        assert!(err.to_string().contains("no/b.txt"), "{err}");
        assert_eq!(std::fs::read(dir.join("a.txt")).unwrap(), b"old a");
        assert_eq!(
            std::fs::read_dir(&dir).unwrap().count(),
            2,
            "no staging left"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_writability_check_leaves_nothing_behind() {
        let dir = scratch("probe");
        check_writable(&dir.join("a/b")).unwrap();
        assert!(!dir.exists(), "nothing was created");
        let file = scratch("probe-file");
        std::fs::write(&file, b"x").unwrap();
        let err = check_writable(&file.join("out")).unwrap_err();
        assert!(err.to_string().contains("not a directory"), "{err}");
        std::fs::remove_file(&file).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_in_the_directory_is_replaced_not_followed() {
        let dir = scratch("link");
        let outside = scratch("outside");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(&outside, b"precious").unwrap();
        std::os::unix::fs::symlink(&outside, dir.join("a.txt")).unwrap();
        write_all(&dir, &[("a.txt", b"new")]).unwrap();
        assert_eq!(std::fs::read(&outside).unwrap(), b"precious");
        assert_eq!(std::fs::read(dir.join("a.txt")).unwrap(), b"new");
        std::fs::remove_dir_all(&dir).unwrap();
        std::fs::remove_file(&outside).unwrap();
    }
}
