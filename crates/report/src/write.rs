//! Writing the report atomically.

use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::{Report, ReportError, render_html};

/// Renders `report` and writes it to `path` atomically: the page goes to a
/// temporary file in the same directory (`.NAME.tmp-PID-N`), is flushed to
/// disk and then renamed over `path`. A reader sees the old file or the whole
/// new one, never a part; on any error the temporary file is removed, `path`
/// is left as it was, and the error names `path`. The directory must exist.
///
/// # Errors
///
/// [`ReportError::NotAFile`] when `path` has no file name (empty, `/`, `..`),
/// [`ReportError::Io`] when the temporary file cannot be created or written
/// (missing directory, no permission, disk full) or cannot be renamed
/// (e.g. `path` is a directory).
pub fn write_html(report: &Report, path: &Path) -> Result<(), ReportError> {
    let Some(name) = path.file_name() else {
        return Err(ReportError::NotAFile {
            path: path.to_path_buf(),
        });
    };
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let html = render_html(report);
    let io_err = |source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    };
    let (tmp_path, mut file) = create_temp(dir, &name.to_string_lossy()).map_err(io_err)?;
    let result = file
        .write_all(html.as_bytes())
        .and_then(|()| file.sync_all())
        .and_then(|()| {
            drop(file);
            fs::rename(&tmp_path, path)
        });
    if let Err(source) = result {
        // Best effort: the error that matters is the one above.
        let _ = fs::remove_file(&tmp_path);
        return Err(io_err(source));
    }
    Ok(())
}

/// Creates a new temporary file next to the destination.
fn create_temp(dir: &Path, name: &str) -> io::Result<(PathBuf, File)> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    loop {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!(".{name}.tmp-{}-{n}", std::process::id()));
        match File::create_new(&tmp) {
            Ok(file) => return Ok((tmp, file)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {}
            Err(e) => return Err(e),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_without_a_file_name_is_rejected() {
        for p in ["", "/", "a/.."] {
            let err = write_html(&Report::default(), Path::new(p)).expect_err(p);
            assert!(matches!(err, ReportError::NotAFile { .. }), "{p}: {err}");
        }
    }
}
