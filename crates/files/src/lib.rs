//! Reading an input file with a size limit.
//!
//! Why a crate: every command reads files the user names (a configuration, design data, a
//! command script, a recording, sweep shards), and each must be refused, not read, when it
//! is a directory, a device that never ends (`/dev/zero`) or simply far larger than such a
//! file can be. One function, one error, one set of limits listed in `docs/limits.md`.

use std::io::Read;
use std::path::Path;

/// The largest text input (configuration, design data, command script) [bytes]: 1 MiB,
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
        /// The limit [bytes].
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

/// The bytes of `path`, refused when it is a directory or holds more than `limit` bytes
/// (read up to `limit + 1` bytes, never more, so a file that never ends is refused too).
/// `what` names the kind of file in the message.
pub fn read_bytes(path: &Path, limit: u64, what: &'static str) -> Result<Vec<u8>, ReadError> {
    let name = path.display().to_string();
    let io = |source| ReadError::Io {
        path: name.clone(),
        source,
    };
    let file = std::fs::File::open(path).map_err(io)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str, bytes: &[u8]) -> std::path::PathBuf {
        let p = std::env::temp_dir().join(format!("sdu-files-{}-{name}", std::process::id()));
        std::fs::write(&p, bytes).expect("write");
        p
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
