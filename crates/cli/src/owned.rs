//! Output directories that `sdu` writes again and again (`sdu sil --out DIR` writes
//! `DIR/<scenario>/`): `sdu` writes, replaces and removes there only the files it wrote
//! itself, which it lists in the directory's manifest [`MANIFEST`] (one file name per line).
//!
//! - Before a command writes anything, [`foreign`] lists what the directory holds that is
//!   not in its manifest (a user's notes, a file of an older sdu without a manifest, a
//!   subdirectory): the command refuses such a directory, naming the file, and writes
//!   nothing.
//! - [`Owned::claim`] adds a name to the manifest *before* the file is created, so a
//!   command that dies half-way leaves a manifest that still covers every file it made.
//! - [`Owned::finish`] removes the files an earlier run wrote that this run did not write
//!   again (a longer run's traces), and leaves the manifest listing exactly this run's.
//!
//! A temporary file of sdu's atomic writes (`.NAME.XXXXXX.tmp`, NAME a listed file) that a
//! killed run left behind counts as sdu's too, and is removed by [`Owned::finish`].

use anyhow::Context;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The manifest's file name.
pub const MANIFEST: &str = "sdu-written.txt";

/// A plain file name (no directory part, not `.` or `..`): the only kind of entry the
/// manifest may name (an edited manifest cannot make sdu remove files elsewhere).
fn plain(name: &str) -> bool {
    !name.is_empty()
        && name != "."
        && name != ".."
        && name != MANIFEST
        && !name.contains(['/', '\\', '\0'])
}

/// The names the manifest of `dir` lists (none when it has no manifest).
fn listed(dir: &Path) -> anyhow::Result<BTreeSet<String>> {
    let path = dir.join(MANIFEST);
    match std::fs::read(&path) {
        Ok(bytes) => Ok(String::from_utf8_lossy(&bytes)
            .lines()
            .map(str::trim)
            .filter(|n| plain(n))
            .map(String::from)
            .collect()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(BTreeSet::new()),
        Err(e) => Err(e).with_context(|| format!("cannot read {}", path.display())),
    }
}

/// Whether `name` is a temporary file of sdu's atomic write of a listed file
/// (`output::temp_beside`: `.NAME.XXXXXX.tmp`).
fn our_temp(name: &str, listed: &BTreeSet<String>) -> bool {
    name.strip_prefix('.')
        .and_then(|n| n.strip_suffix(".tmp"))
        .and_then(|n| n.rsplit_once('.'))
        .is_some_and(|(target, _)| listed.contains(target))
}

/// The entries of `dir` that sdu did not write (not in its manifest), sorted; none when
/// `dir` does not exist.
pub fn foreign(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(e).with_context(|| format!("cannot list {}", dir.display())),
    };
    let listed = listed(dir)?;
    let mut out = Vec::new();
    for e in entries {
        let e = e.with_context(|| format!("cannot list {}", dir.display()))?;
        let name = e.file_name().to_string_lossy().into_owned();
        let is_file = e.file_type().is_ok_and(|t| t.is_file());
        let ours =
            name == MANIFEST || (is_file && (listed.contains(&name) || our_temp(&name, &listed)));
        if !ours {
            out.push(e.path());
        }
    }
    out.sort();
    Ok(out)
}

/// A directory's manifest while a run writes into it.
pub struct Owned {
    dir: PathBuf,
    listed: BTreeSet<String>,
}

impl Owned {
    /// Open the manifest of `dir` (created with the directory if need be).
    pub fn open(dir: &Path) -> anyhow::Result<Self> {
        crate::output::ensure_dir(dir)?;
        Ok(Self {
            dir: dir.to_path_buf(),
            listed: listed(dir)?,
        })
    }

    fn save(&self) -> anyhow::Result<()> {
        let mut text = String::new();
        for n in &self.listed {
            text.push_str(n);
            text.push('\n');
        }
        crate::output::write_atomic(&self.dir.join(MANIFEST), text.as_bytes())
    }

    /// List `names` before their files are created.
    pub fn claim<'n>(&mut self, names: impl IntoIterator<Item = &'n str>) -> anyhow::Result<()> {
        let before = self.listed.len();
        self.listed
            .extend(names.into_iter().filter(|n| plain(n)).map(String::from));
        if self.listed.len() == before && self.dir.join(MANIFEST).is_file() {
            return Ok(());
        }
        self.save()
    }

    /// This run wrote `written`: remove the other listed files (an earlier run's) and the
    /// temporary files sdu left, and list exactly `written`.
    pub fn finish(&mut self, written: &BTreeSet<String>) -> anyhow::Result<()> {
        let entries = std::fs::read_dir(&self.dir)
            .with_context(|| format!("cannot list {}", self.dir.display()))?;
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            let stale = (self.listed.contains(&name) && !written.contains(&name))
                || our_temp(&name, &self.listed);
            if stale && e.file_type().is_ok_and(|t| t.is_file()) {
                std::fs::remove_file(e.path())
                    .with_context(|| format!("cannot remove stale {}", e.path().display()))?;
            }
        }
        self.listed = written.iter().filter(|n| plain(n)).cloned().collect();
        self.save()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .expect("dir")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn only_listed_files_are_replaced_or_removed() {
        let t = tempfile::tempdir().expect("dir");
        let dir = t.path().join("twist");
        assert!(foreign(&dir).expect("absent").is_empty());
        let mut o = Owned::open(&dir).expect("open");
        o.claim(["a.csv", "b.csv"]).expect("claim");
        for n in ["a.csv", "b.csv"] {
            std::fs::write(dir.join(n), "x").expect("write");
        }
        o.finish(&["a.csv".to_string(), "b.csv".to_string()].into())
            .expect("finish");
        assert!(foreign(&dir).expect("ours").is_empty());
        // A second run writes only a.csv: b.csv (listed, not rewritten) goes.
        let mut o = Owned::open(&dir).expect("again");
        o.claim(["a.csv"]).expect("claim");
        o.finish(&["a.csv".to_string()].into()).expect("finish");
        assert_eq!(names(&dir), ["a.csv", MANIFEST]);
        assert_eq!(
            std::fs::read_to_string(dir.join(MANIFEST)).expect("manifest"),
            "a.csv\n"
        );
        // A user's file and directory are foreign; a leftover temporary file of a listed
        // file is not, and goes at the end of the next run.
        std::fs::write(dir.join("notes.txt"), "mine").expect("notes");
        std::fs::create_dir(dir.join("sub")).expect("sub");
        std::fs::write(dir.join(".a.csv.Xy12ab.tmp"), "half").expect("tmp");
        assert_eq!(
            foreign(&dir).expect("foreign"),
            [dir.join("notes.txt"), dir.join("sub")]
        );
        let mut o = Owned::open(&dir).expect("open");
        o.finish(&["a.csv".to_string()].into()).expect("finish");
        assert_eq!(names(&dir), ["a.csv", "notes.txt", MANIFEST, "sub"]);
    }

    #[test]
    fn a_manifest_cannot_name_files_outside_its_directory() {
        let t = tempfile::tempdir().expect("dir");
        let dir = t.path().join("s");
        std::fs::create_dir(&dir).expect("dir");
        std::fs::write(t.path().join("precious.txt"), "keep").expect("file");
        std::fs::write(dir.join(MANIFEST), "../precious.txt\n..\n/etc/passwd\n").expect("m");
        let mut o = Owned::open(&dir).expect("open");
        o.finish(&BTreeSet::new()).expect("finish");
        assert!(t.path().join("precious.txt").is_file());
        assert_eq!(std::fs::read_to_string(dir.join(MANIFEST)).expect("m"), "");
    }
}
