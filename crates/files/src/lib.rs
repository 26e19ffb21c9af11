//! Input files read with a size limit, output files written whole or not at all.
//!
//! Why a crate: every command reads files the user names (a configuration, design data, a
//! command script, a recording, sweep shards), and each must be refused, not read, when it
//! is a directory, a device that never ends (`/dev/zero`) or simply far larger than such a
//! file can be. One function, one error, one set of limits listed in `docs/limits.md`.
//! And every result file (CSV, JSON, HTML, SVG, recordings' siblings) is written to a
//! temporary file beside it and renamed into place, so a failure never leaves a half-written
//! file where a good one was: [`temp_beside`] and [`persist`].

use std::io::Read;
use std::path::Path;

/// The largest text input (configuration, design data, command script) \[bytes\]: 1 MiB,
/// a hundred times the largest such file SDU ships.
pub const MAX_TEXT_BYTES: u64 = 1 << 20;

/// Why an input file was not read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The OS refused.
    #[error("{path}: {source}")]
    Io {
        /// The file as named.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// A directory where a file was expected.
    #[error("{path}: is a directory, not a file")]
    Directory {
        /// The path as named.
        path: String,
    },
    /// Larger than the limit for its kind.
    #[error("{path}: more than {limit} bytes; {what} is at most {limit} bytes")]
    TooLarge {
        /// The file as named.
        path: String,
        /// What the file is, e.g. `a command script`.
        what: &'static str,
        /// The limit \[bytes\].
        limit: u64,
    },
    /// Not UTF-8 text.
    #[error("{path}:{line}: not UTF-8 text")]
    NotText {
        /// The file as named.
        path: String,
        /// 1-based line of the first invalid byte.
        line: usize,
    },
}

/// Open the input `path` for reading without blocking on a named pipe: `File::open` of a
/// FIFO waits until a writer opens it, for ever if none does. A FIFO is opened
/// non-blocking and then set back to blocking reads, so its data is read as a writer
/// sends it (process substitution, `--config <(…)`), and with no writer the read ends at
/// once with no bytes. Every other file opens as `File::open` opens it.
pub fn open_input(path: &Path) -> std::io::Result<std::fs::File> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::{FileTypeExt, OpenOptionsExt};
        if std::fs::metadata(path)?.file_type().is_fifo() {
            use nix::fcntl::{FcntlArg, OFlag, fcntl};
            let f = std::fs::OpenOptions::new()
                .read(true)
                .custom_flags(nix::libc::O_NONBLOCK)
                .open(path)?;
            let flags = OFlag::from_bits_truncate(fcntl(&f, FcntlArg::F_GETFL)?);
            fcntl(&f, FcntlArg::F_SETFL(flags - OFlag::O_NONBLOCK))?;
            return Ok(f);
        }
    }
    std::fs::File::open(path)
}

/// The bytes of `path`, refused when it is a directory or holds more than `limit` bytes
/// (read up to `limit + 1` bytes, never more, so a file that never ends is refused too).
/// A named pipe with no writer reads as empty ([`open_input`]). `what` names the kind of
/// file in the message.
pub fn read_bytes(path: &Path, limit: u64, what: &'static str) -> Result<Vec<u8>, ReadError> {
    let name = path.display().to_string();
    let io = |source| ReadError::Io {
        path: name.clone(),
        source,
    };
    let file = open_input(path).map_err(io)?;
    if file.metadata().map_err(io)?.is_dir() {
        return Err(ReadError::Directory { path: name });
    }
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|source| ReadError::Io {
            path: name.clone(),
            source,
        })?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge {
            path: name,
            what,
            limit,
        });
    }
    Ok(bytes)
}

/// The text of `path`, as [`read_bytes`], refused unless it is UTF-8.
pub fn read_text(path: &Path, limit: u64, what: &'static str) -> Result<String, ReadError> {
    let bytes = read_bytes(path, limit, what)?;
    String::from_utf8(bytes).map_err(|e| {
        let valid = e.utf8_error().valid_up_to();
        ReadError::NotText {
            path: path.display().to_string(),
            line: e.as_bytes()[..valid]
                .iter()
                .filter(|&&b| b == b'\n')
                .count()
                + 1,
        }
    })
}

/// A temporary file beside `path` (same directory, so that [`persist`] is a rename), named
/// `.NAME.<random>.tmp`, with the permissions of an ordinary new file (`0666` less the
/// umask, as `File::create` makes it, not tempfile's private `0600`); removed when dropped
/// unless persisted.
pub fn temp_beside(path: &Path) -> std::io::Result<tempfile::NamedTempFile> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let prefix = format!(".{name}.");
    let mut b = tempfile::Builder::new();
    b.prefix(&prefix).suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt as _;
        b.permissions(std::fs::Permissions::from_mode(0o666));
    }
    b.tempfile_in(dir)
}

/// Why an existing `path` is not one an output may replace: a symbolic link, a device, a
/// FIFO or a socket (the rename would put a regular file in its place, and a write through
/// the link would not happen); `None` for a regular file or no file.
pub fn not_replaceable(path: &Path) -> Option<&'static str> {
    let m = std::fs::symlink_metadata(path).ok()?;
    let t = m.file_type();
    if t.is_symlink() {
        Some("is a symbolic link; give the file it points to, or another name")
    } else if t.is_dir() {
        Some("is a directory; give a file name")
    } else if !t.is_file() {
        Some("is not a regular file (a device, FIFO or socket); give a file name")
    } else {
        None
    }
}

/// Whether the directory `dir` can be written (a file created in it): `access(2)` with
/// `W_OK`, so a read-only file system or a directory without write permission is found
/// before a command starts, not when its first file is renamed into place. Writes nothing.
pub fn writable_dir(dir: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        nix::unistd::access(
            dir,
            nix::unistd::AccessFlags::W_OK | nix::unistd::AccessFlags::X_OK,
        )
        .map_err(std::io::Error::from)
    }
    #[cfg(not(unix))]
    {
        let m = std::fs::metadata(dir)?;
        if m.permissions().readonly() {
            return Err(std::io::Error::from(std::io::ErrorKind::PermissionDenied));
        }
        Ok(())
    }
}

/// Sync a temporary file from [`temp_beside`] to disk and rename it to `path` — refused
/// (an `InvalidInput` error, the temporary file removed) where `path` is not a regular file
/// ([`not_replaceable`]).
pub fn persist(tmp: tempfile::NamedTempFile, path: &Path) -> std::io::Result<()> {
    if let Some(why) = not_replaceable(path) {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("{}: {why}", path.display()),
        ));
    }
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// Write `bytes` to `path` through [`temp_beside`] and [`persist`].
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write as _;
    let mut tmp = temp_beside(path)?;
    tmp.write_all(bytes)?;
    persist(tmp, path)
}

#[cfg(test)]
mod tests {
    #[cfg(unix)]
    #[test]
    fn a_named_pipe_without_a_writer_reads_as_empty_and_with_one_as_its_data() {
        let dir = tempfile::tempdir().expect("dir");
        let p = dir.path().join("fifo");
        nix::unistd::mkfifo(&p, nix::sys::stat::Mode::S_IRWXU).expect("mkfifo");
        // No writer: at once, no bytes (File::open would wait for ever).
        assert_eq!(read_bytes(&p, 100, "a test file").expect("read"), b"");
        // A writer: its bytes.
        let q = p.clone();
        let writer = std::thread::spawn(move || {
            use std::io::Write;
            // Opening for writing waits for a reader; a reader that found no writer yet and
            // closed again breaks the pipe: then write again to the next one.
            for _ in 0..200 {
                let mut w = std::fs::OpenOptions::new()
                    .write(true)
                    .open(&q)
                    .expect("writer");
                if w.write_all(b"a = 1\n").is_ok() {
                    return;
                }
            }
            panic!("no reader took the bytes");
        });
        // The reader may open before the writer: then it reads nothing, so retry briefly.
        let mut got = Vec::new();
        for _ in 0..200 {
            got = read_bytes(&p, 100, "a test file").expect("read");
            if !got.is_empty() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        writer.join().expect("writer");
        assert_eq!(got, b"a = 1\n");
    }

    use super::*;

    #[cfg(unix)]
    #[test]
    fn an_output_never_replaces_a_link_a_fifo_or_a_directory() {
        let dir = std::env::temp_dir().join(format!("sdu-files-{}-nodes", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("sub")).expect("dir");
        let real = dir.join("real.csv");
        std::fs::write(&real, b"keep").expect("write");
        let link = dir.join("link.csv");
        std::os::unix::fs::symlink(&real, &link).expect("symlink");
        let fifo = dir.join("fifo");
        let ok = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .is_ok_and(|s| s.success());
        let mut targets = vec![link.clone(), dir.join("sub")];
        if ok {
            targets.push(fifo.clone());
        }
        for t in &targets {
            let e = write_atomic(t, b"new").expect_err("refused");
            assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput, "{t:?}");
            assert!(not_replaceable(t).is_some());
        }
        // The link is still a link, its file untouched; no temporary file left.
        assert!(
            std::fs::symlink_metadata(&link)
                .expect("link")
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read(&real).expect("real"), b"keep");
        if ok {
            assert!(!std::fs::symlink_metadata(&fifo).expect("fifo").is_file());
        }
        let left: Vec<_> = std::fs::read_dir(&dir)
            .expect("dir")
            .filter_map(Result::ok)
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(left.is_empty(), "{left:?}");
        // A regular file is replaced.
        write_atomic(&real, b"new").expect("regular");
        assert_eq!(std::fs::read(&real).expect("real"), b"new");
        let _ = std::fs::remove_dir_all(&dir);
    }

    fn temp(name: &str, bytes: &[u8]) -> std::path::PathBuf {
        let p = std::env::temp_dir().join(format!("sdu-files-{}-{name}", std::process::id()));
        std::fs::write(&p, bytes).expect("write");
        p
    }

    #[test]
    fn an_output_file_is_whole_ordinary_and_leaves_no_temporary_file() {
        let dir = std::env::temp_dir().join(format!("sdu-files-out-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let p = dir.join("result.csv");
        write_atomic(&p, b"a,b\n1,2\n").expect("write");
        assert_eq!(std::fs::read(&p).expect("read"), b"a,b\n1,2\n");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt as _;
            // Group and others may read it unless the umask forbids (022 here: 0644).
            let mode = std::fs::metadata(&p).expect("meta").permissions().mode() & 0o777;
            assert_eq!(mode & 0o600, 0o600, "{mode:o}");
            assert_ne!(mode, 0o600, "tempfile's private mode leaked: {mode:o}");
        }
        // A failed write (the target is a directory) leaves the directory as it was.
        std::fs::create_dir_all(dir.join("taken")).expect("dir");
        assert!(write_atomic(&dir.join("taken"), b"x").is_err());
        let names: Vec<_> = std::fs::read_dir(&dir)
            .expect("list")
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        assert!(names.iter().all(|n| !n.ends_with(".tmp")), "{names:?}");
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn reads_up_to_the_limit_and_refuses_one_byte_more() {
        let p = temp("limit", &[b'a'; 100]);
        assert_eq!(
            read_bytes(&p, 100, "a test file")
                .expect("at the limit")
                .len(),
            100
        );
        let e = read_bytes(&p, 99, "a test file").expect_err("over");
        assert_eq!(
            e.to_string(),
            format!(
                "{}: more than 99 bytes; a test file is at most 99 bytes",
                p.display()
            )
        );
        std::fs::remove_file(p).ok();
    }

    #[test]
    fn a_device_that_never_ends_is_refused_after_limit_bytes() {
        let e = read_bytes(Path::new("/dev/zero"), 1 << 16, "a test file").expect_err("endless");
        assert!(matches!(e, ReadError::TooLarge { limit: 65536, .. }), "{e}");
    }

    #[test]
    fn directories_missing_files_and_binary_text_name_the_path() {
        let dir = std::env::temp_dir();
        let e = read_text(&dir, 10, "x").expect_err("dir");
        assert!(matches!(e, ReadError::Directory { .. }), "{e}");
        let e = read_text(Path::new("/nonexistent/sdu"), 10, "x").expect_err("missing");
        assert!(e.to_string().starts_with("/nonexistent/sdu: "), "{e}");
        let p = temp("binary", b"ok\nok\n\xff\xfe");
        let e = read_text(&p, 100, "x").expect_err("binary");
        assert_eq!(e.to_string(), format!("{}:3: not UTF-8 text", p.display()));
        std::fs::remove_file(p).ok();
    }
}
