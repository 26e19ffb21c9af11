//! Writing the report atomically.

use std::path::Path;

use crate::{Report, ReportError, render_html};

/// Renders `report` and writes it to `path` atomically: the page goes to a
/// temporary file in the same directory (`tempfile`), is flushed to disk and
/// then renamed over `path`. A reader sees the old file or the whole new one,
/// never a part; on any error the temporary file is removed, `path` is left as
/// it was, and the error names `path`. The directory must exist.
///
/// # Errors
///
/// [`ReportError::NotAFile`] when `path` has no file name (empty, `/`, `..`),
/// [`ReportError::Io`] when the temporary file cannot be created or written
/// (missing directory, no permission, disk full) or cannot be renamed
/// (e.g. `path` is a directory).
pub fn write_html(report: &Report, path: &Path) -> Result<(), ReportError> {
    if path.file_name().is_none() {
        return Err(ReportError::NotAFile {
            path: path.to_path_buf(),
        });
    }
    let html = render_html(report);
    let io_err = |source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    };
    // On failure the temporary file is dropped, which removes it.
    sdu_files::write_atomic(path, html.as_bytes()).map_err(io_err)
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
