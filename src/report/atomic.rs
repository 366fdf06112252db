//! Crash-safe file writes: a temporary file in the same folder, fsync, rename.

use super::error::ReportError;
use std::fs::{self, File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The temporary name used while `path` is being written: `.<file name>.<tag>.<pid>`
/// in the same folder, so the final rename never crosses a file system.
pub(crate) fn temp_path(path: &Path, tag: &str) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".to_string());
    let tmp = format!(".{name}.{tag}.{}", std::process::id());
    match path.parent() {
        Some(dir) => dir.join(tmp),
        None => PathBuf::from(tmp),
    }
}

/// Flushes the folder entry of `path` to disk (best effort: not every platform or
/// file system allows opening a directory).
pub(crate) fn sync_parent(path: &Path) {
    if let Some(dir) = path.parent() {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
    }
}

/// Writes `bytes` to `path` atomically: readers see either the old file or the
/// complete new one, never a torn write. The data are written to a temporary file
/// in the same folder, fsynced, then renamed over `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    let tmp = temp_path(path, "tmp");
    let result = (|| {
        let mut f = OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(true)
            .open(&tmp)
            .map_err(|e| ReportError::io("create", &tmp, e))?;
        f.write_all(bytes)
            .map_err(|e| ReportError::io("write", &tmp, e))?;
        f.sync_all().map_err(|e| ReportError::io("sync", &tmp, e))?;
        drop(f);
        fs::rename(&tmp, path).map_err(|e| ReportError::io("rename into place", path, e))?;
        sync_parent(path);
        Ok(())
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn write_atomic_replaces_content_and_leaves_no_temp_file() {
        let dir = std::env::temp_dir().join(format!("icecrush_atomic_{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.txt");
        write_atomic(&p, b"first").unwrap();
        write_atomic(&p, b"second, longer").unwrap();
        let got = fs::read(&p).unwrap();
        assert_eq!(got, b"second, longer", "content after two atomic writes");
        let leftovers: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n != "a.txt")
            .collect();
        assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn write_atomic_into_missing_folder_names_the_file() {
        let p = std::env::temp_dir()
            .join(format!("icecrush_missing_{}", std::process::id()))
            .join("sub")
            .join("report.json");
        let err = write_atomic(&p, b"x").unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains("report.json") && msg.contains("--out"),
            "message should name the file and the fix: {msg}"
        );
    }
}
