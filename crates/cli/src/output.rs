//! Writing results: atomic file writes, CSV time series, metrics JSON.

use anyhow::Context;
use sdu_model::CsvNumber;
use sdu_sim::RunResult;
use std::fmt::Write as _;
use std::path::Path;

/// A temporary file beside `path` ([`sdu_files::temp_beside`]), its error naming the place.
pub fn temp_beside(path: &Path) -> anyhow::Result<tempfile::NamedTempFile> {
    sdu_files::temp_beside(path).with_context(|| {
        let dir = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        format!("cannot write in {}", dir.display())
    })
}

/// Whether `a` and `b` name one file: the same inode where both exist, else the same
/// absolute path (so an output that would replace an input is refused before anything runs).
pub fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        _ => std::path::absolute(a).ok() == std::path::absolute(b).ok(),
    }
}

/// The directory a file `path` is written in (`.` for a bare name).
fn parent_dir(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Why `dir` cannot take new files, if it cannot ([`sdu_files::writable_dir`]).
fn unwritable(dir: &Path) -> Option<String> {
    sdu_files::writable_dir(dir)
        .err()
        .map(|e| format!("cannot write in {}: {e}", dir.display()))
}

/// Whether a file can be written at `path` (checked before a long job, so that it is not
/// found out at the end): a regular file or none (not a directory, link, device or FIFO:
/// [`sdu_files::not_replaceable`]), in a directory that exists and can be written.
pub fn check_output_file(path: &Path) -> Result<(), String> {
    if path.as_os_str().as_encoded_bytes().ends_with(b"/") {
        return Err("ends in `/`: give a file name".into());
    }
    if let Some(why) = sdu_files::not_replaceable(path) {
        return Err(why.into());
    }
    let dir = parent_dir(path);
    if !dir.is_dir() {
        return Err(format!("the directory {} does not exist", dir.display()));
    }
    unwritable(dir).map_or(Ok(()), Err)
}

/// Whether `path` can be an output directory (created, with its parents, if missing): a
/// directory that can be written, or no file at all under a directory that can.
pub fn check_output_dir(path: &Path) -> Result<(), String> {
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => return unwritable(path).map_or(Ok(()), Err),
        Ok(_) => {
            return Err(
                "exists and is not a directory; give a directory (created if missing)".into(),
            );
        }
        // Missing, or under a file (ENOTDIR: named below).
        Err(e)
            if !matches!(
                e.kind(),
                std::io::ErrorKind::NotFound | std::io::ErrorKind::NotADirectory
            ) =>
        {
            return Err(e.to_string());
        }
        Err(_) if std::fs::symlink_metadata(path).is_ok() => {
            return Err("is a symbolic link to nothing; give a directory".into());
        }
        Err(_) => {}
    }
    // Missing: the nearest part of it that exists must be a directory that can be written.
    let mut up = path.parent();
    while let Some(p) = up {
        let p = if p.as_os_str().is_empty() {
            Path::new(".")
        } else {
            p
        };
        match std::fs::metadata(p) {
            Ok(m) if m.is_dir() => return unwritable(p).map_or(Ok(()), Err),
            Ok(_) => return Err(format!("{} is not a directory", p.display())),
            Err(e)
                if !matches!(
                    e.kind(),
                    std::io::ErrorKind::NotFound | std::io::ErrorKind::NotADirectory
                ) =>
            {
                return Err(format!("{}: {e}", p.display()));
            }
            Err(_) => up = p.parent(),
        }
    }
    Ok(())
}

/// What an output option names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutKind {
    /// A file, written whole ([`check_output_file`]).
    File,
    /// A directory the command writes files into ([`check_output_dir`]).
    Dir,
}

/// Every output of a command, checked before any work starts and before the first byte
/// reaches stdout or a file (one check for all commands: a refusal is bad input, exit 2,
/// naming the option and what it must be). `outputs` are `(option, path, kind)`; an output
/// file may not be an input (`--config` and `inputs`, `(option, path)`) nor another output
/// file: it would replace it.
pub fn check_outputs(
    g: &crate::GlobalOpts,
    outputs: &[(&str, Option<&Path>, OutKind)],
    inputs: &[(&str, Option<&Path>)],
) -> Result<(), crate::Failure> {
    let refuse = |flag: &str, path: &Path, why: String| {
        crate::Failure::input(anyhow::anyhow!("{flag} {}: {why}", path.display()))
    };
    let inputs: Vec<(&str, &Path)> = [("--config", g.config.as_deref())]
        .iter()
        .chain(inputs)
        .filter_map(|(f, p)| p.map(|p| (*f, p)))
        .collect();
    for (k, (flag, path, kind)) in outputs.iter().enumerate() {
        let Some(path) = path else { continue };
        let checked = match kind {
            OutKind::File => check_output_file(path),
            OutKind::Dir => check_output_dir(path),
        };
        checked.map_err(|why| refuse(flag, path, why))?;
        if *kind == OutKind::Dir {
            continue;
        }
        let later = outputs[k + 1..]
            .iter()
            .filter(|(_, _, kind)| *kind == OutKind::File)
            .filter_map(|(f, p, _)| p.map(|p| (*f, p)));
        for (other, p) in inputs.iter().copied().chain(later) {
            if same_file(path, p) {
                return Err(refuse(
                    flag,
                    path,
                    format!("the same file as {other}; it would be replaced"),
                ));
            }
        }
    }
    Ok(())
}

/// Sync a temporary file from [`temp_beside`] and rename it to `path`.
pub fn persist(tmp: tempfile::NamedTempFile, path: &Path) -> anyhow::Result<()> {
    sdu_files::persist(tmp, path).with_context(|| format!("cannot write {}", path.display()))
}

/// Write `bytes` to `path` via a temporary file in the same directory (`tempfile`) and a
/// rename, so that a failure never leaves a half-written file in place of an earlier good
/// one, and the temporary file is removed on every error.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    use std::io::Write as _;
    let mut tmp = temp_beside(path)?;
    tmp.write_all(bytes)
        .with_context(|| format!("cannot write {}", path.display()))?;
    persist(tmp, path)
}

/// Write every one of `files` or none: each to a temporary file beside it first, renamed
/// into place only when all are written (a full disk leaves the old set whole, not half new).
pub fn write_all_atomic(files: &[(&Path, &[u8])]) -> anyhow::Result<()> {
    use std::io::Write as _;
    let mut staged = Vec::with_capacity(files.len());
    for (path, bytes) in files {
        let mut tmp = temp_beside(path)?;
        tmp.write_all(bytes)
            .and_then(|()| tmp.flush())
            .with_context(|| format!("cannot write {}", path.display()))?;
        staged.push((tmp, *path));
    }
    for (tmp, path) in staged {
        persist(tmp, path)?;
    }
    Ok(())
}

/// Create the output directory.
pub fn ensure_dir(dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create output directory {}", dir.display()))
}

/// Write the time series as CSV to `path` (atomically; header: column names with units;
/// every number as [`CsvNumber`], the one number format of SDU's CSVs: shortest round-trip
/// text, an empty cell for a non-finite value). Streamed: the text is never held whole.
pub fn write_csv(path: &Path, r: &RunResult) -> anyhow::Result<()> {
    let mut tmp = temp_beside(path)?;
    {
        let w = std::io::BufWriter::with_capacity(1 << 16, tmp.as_file_mut());
        write_series_csv(w, &r.series.names, &r.series.columns)?;
    }
    persist(tmp, path)
}

/// Columns (each as long as the first) as CSV to `out`, written with the `csv` crate.
fn write_series_csv<W: std::io::Write>(
    out: W,
    names: &[String],
    columns: &[Vec<f64>],
) -> anyhow::Result<()> {
    let rows = columns.first().map_or(0, Vec::len);
    let mut w = csv::Writer::from_writer(out);
    let mut cell = String::with_capacity(32);
    w.write_record(names)?;
    for i in 0..rows {
        for c in columns {
            cell.clear();
            let _ = write!(cell, "{}", CsvNumber(c[i]));
            w.write_field(&cell)?;
        }
        w.write_record(None::<&[u8]>)?;
    }
    w.flush()?;
    Ok(())
}

/// The metrics JSON object of a run: what was run, then every metric.
pub fn metrics_json(r: &RunResult) -> serde_json::Value {
    let mut obj = serde_json::Map::new();
    obj.insert("concept".into(), r.spec.concept.name().into());
    obj.insert("form".into(), r.spec.form.name().into());
    obj.insert("frame".into(), r.spec.frame.name().into());
    obj.insert("road".into(), r.road_label.clone().into());
    obj.insert("speed_m_s".into(), r.spec.speed_m_s.into());
    obj.insert("duration_s".into(), r.spec.duration_s.into());
    if let Ok(serde_json::Value::Object(m)) = serde_json::to_value(&r.metrics) {
        obj.extend(m);
    }
    obj.insert(
        "events".into(),
        serde_json::to_value(&r.events).unwrap_or_default(),
    );
    obj.insert(
        "solver".into(),
        serde_json::to_value(r.stats).unwrap_or_default(),
    );
    serde_json::Value::Object(obj)
}

/// Write `text` to stdout. A reader that went away (`sdu … | head`) ends the command
/// quietly ([`crate::Failure::closed_pipe`], exit 0); any other failure to write (a full
/// disk behind `> file`) is a one-line error, exit 1. Never a panic (`print!` panics).
pub fn stdout(text: &str) -> Result<(), crate::Failure> {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(crate::Failure::closed_pipe()),
        Err(e) => Err(crate::Failure::run(
            anyhow::Error::new(e).context("cannot write to stdout"),
        )),
    }
}

/// Write `text` to stderr, if it can be written (a message about a failure must not fail).
pub fn stderr(text: &str) {
    use std::io::Write as _;
    let _ = std::io::stderr().lock().write_all(text.as_bytes());
}

/// `print!` through [`stdout`]: `?`-returns the failure.
macro_rules! out {
    ($($t:tt)*) => {
        $crate::output::stdout(&format!($($t)*))?
    };
}

/// `println!` through [`stdout`].
macro_rules! outln {
    () => {
        $crate::output::stdout("\n")?
    };
    ($($t:tt)*) => {
        $crate::output::stdout(&(format!($($t)*) + "\n"))?
    };
}

/// A plain (right-aligned columns) or Markdown table of `head` and `rows`.
pub fn table(md: bool, head: &[&str], rows: &[Vec<String>]) -> String {
    if md {
        let mut s = format!("| {} |\n|{}\n", head.join(" | "), "---|".repeat(head.len()));
        for r in rows {
            s.push_str(&format!("| {} |\n", r.join(" | ")));
        }
        return s;
    }
    let w: Vec<usize> = (0..head.len())
        .map(|i| {
            rows.iter()
                .map(|r| r.get(i).map_or(0, |c| c.chars().count()))
                .chain([head[i].chars().count()])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let line = |v: Vec<&str>| {
        v.iter()
            .zip(&w)
            .map(|(c, w)| format!("{c:>w$}"))
            .collect::<Vec<_>>()
            .join("  ")
    };
    let mut s = line(head.to_vec());
    s.push('\n');
    for r in rows {
        s.push_str(&line(r.iter().map(String::as_str).collect()));
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_series_uses_csv_number_and_quotes_names() {
        let vals = vec![
            0.1,
            1e-300,
            123456789.123,
            -0.0,
            3.0,
            f64::NAN,
            f64::NEG_INFINITY,
        ];
        let names = vec!["t_s".to_string(), "odd, \"name\"_m".to_string()];
        let mut bytes = Vec::new();
        write_series_csv(&mut bytes, &names, &[vals.clone(), vals.clone()]).expect("to memory");
        let text = String::from_utf8(bytes).expect("UTF-8");
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some(r#"t_s,"odd, ""name""_m""#));
        for (line, &v) in lines.zip(&vals) {
            let n = CsvNumber(v).to_string();
            assert_eq!(line, format!("{n},{n}"));
        }
        assert_eq!(
            text.lines()
                .skip(1)
                .map(|l| &l[..l.find(',').unwrap_or(0)])
                .collect::<Vec<_>>(),
            ["0.1", "1e-300", "123456789.123", "-0", "3", "", ""]
        );
        let mut r = csv::Reader::from_reader(text.as_bytes());
        assert_eq!(r.headers().expect("header").get(1), Some(names[1].as_str()));
        assert_eq!(r.records().count(), vals.len());
    }
}

#[cfg(test)]
mod write_all_tests {
    use super::*;

    #[test]
    fn a_set_of_files_is_written_whole_or_not_at_all() {
        let d = tempfile::tempdir().expect("temporary directory");
        let first = d.path().join("a.db");
        std::fs::write(&first, "old").expect("old file");
        // The second cannot be written (its directory does not exist): the first stays old.
        let second = d.path().join("missing-dir").join("b.scl");
        let r = write_all_atomic(&[(&first, b"new"), (&second, b"new")]);
        assert!(r.is_err());
        assert_eq!(std::fs::read_to_string(&first).expect("read"), "old");
        assert_eq!(
            std::fs::read_dir(d.path()).expect("list").count(),
            1,
            "no temporary file left behind"
        );
        // Both writable: both new.
        let second = d.path().join("b.scl");
        write_all_atomic(&[(&first, b"new"), (&second, b"new too")]).expect("written");
        assert_eq!(std::fs::read_to_string(&first).expect("read"), "new");
        assert_eq!(std::fs::read_to_string(&second).expect("read"), "new too");
    }
}
