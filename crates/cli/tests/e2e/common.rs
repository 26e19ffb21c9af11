//! Helpers shared by the end-to-end tests: run the binary, check exit codes and messages,
//! temporary directories.
#![allow(dead_code)] // each test module uses a subset

use serde_json::Value;
use std::path::PathBuf;
use std::process::Command;

/// What one run of the binary gave.
pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
    pub args: String,
}

impl Run {
    /// Assert the exit code, showing the whole run on failure.
    pub fn expect_code(&self, code: i32) -> &Self {
        assert_eq!(
            self.code, code,
            "`sdu {}` exited {} (expected {code})\nstdout:\n{}\nstderr:\n{}",
            self.args, self.code, self.stdout, self.stderr
        );
        self
    }

    /// Assert stderr contains every one of `needles`.
    pub fn stderr_has(&self, needles: &[&str]) -> &Self {
        for n in needles {
            assert!(
                self.stderr.contains(n),
                "`sdu {}`: stderr does not contain {n:?}\nstderr:\n{}",
                self.args,
                self.stderr
            );
        }
        self
    }

    /// stdout parsed as one JSON value.
    pub fn json(&self) -> Value {
        serde_json::from_str(&self.stdout).unwrap_or_else(|e| {
            panic!(
                "`sdu {}`: stdout is not JSON ({e}):\n{}",
                self.args, self.stdout
            )
        })
    }

    /// Assert stdout contains every one of `needles`.
    pub fn stdout_has(&self, needles: &[&str]) -> &Self {
        for n in needles {
            assert!(
                self.stdout.contains(n),
                "`sdu {}`: stdout does not contain {n:?}\nstdout:\n{}",
                self.args,
                self.stdout
            );
        }
        self
    }
}

/// Runs of the binary share the machine, except while a test that runs against the wall
/// clock (the HIL's two processes, a daemon's signal handling) holds it alone: its timing
/// is what it tests, and the other tests' simulations would steal its CPU.
static GATE: std::sync::RwLock<()> = std::sync::RwLock::new(());

thread_local! {
    static ALONE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Run `f` with no other test's `sdu` process running (see [`GATE`]).
pub fn alone<T>(f: impl FnOnce() -> T) -> T {
    let _g = GATE
        .write()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    ALONE.set(true);
    let r = f();
    ALONE.set(false);
    r
}

/// Run `f`, which starts `sdu` processes itself (not through [`sdu`]), as one of the tests
/// that share the machine: it waits while a test runs [`alone`], and such a test waits for
/// it.
pub fn shared<T>(f: impl FnOnce() -> T) -> T {
    let _shared = (!ALONE.get()).then(|| {
        GATE.read()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    });
    f()
}

/// Run `sdu args…`; checks it exited normally and did not panic.
pub fn sdu<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> Run {
    sdu_env(args, &[])
}

/// [`sdu`] with environment variables changed: `(NAME, Some(value))` sets one, `(NAME,
/// None)` removes it (the rest of the test's environment is inherited).
pub fn sdu_env<S: AsRef<std::ffi::OsStr>>(args: &[S], env: &[(&str, Option<&str>)]) -> Run {
    let _shared = (!ALONE.get()).then(|| {
        GATE.read()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    });
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_sdu"));
    cmd.args(args);
    for (name, value) in env {
        match value {
            Some(v) => cmd.env(name, v),
            None => cmd.env_remove(name),
        };
    }
    let out = cmd.output().expect("the sdu binary must start");
    // Arguments as failure messages show them: a long one cut, with its length.
    let shown: Vec<String> = args
        .iter()
        .map(|a| {
            let a = a.as_ref().to_string_lossy();
            match a.char_indices().nth(200) {
                Some((cut, _)) => format!("{}…({} bytes)", &a[..cut], a.len()),
                None => a.into_owned(),
            }
        })
        .collect();
    let run = Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        args: shown.join(" "),
    };
    assert!(
        !run.stderr.contains("panicked"),
        "`sdu {}` panicked:\n{}",
        run.args,
        run.stderr
    );
    assert!(
        out.status.code().is_some() && run.code != 101,
        "`sdu {}` did not exit normally ({:?})\nstderr:\n{}",
        run.args,
        out.status,
        run.stderr
    );
    run
}

/// `sdu args…` must be rejected as bad input (exit 2, nothing on stdout, one `error:`
/// message on stderr containing every one of `needles`).
pub fn bad_input<S: AsRef<std::ffi::OsStr>>(args: &[S], needles: &[&str]) -> Run {
    let r = sdu(args);
    r.expect_code(2).stderr_has(&["error"]).stderr_has(needles);
    assert!(
        r.stdout.is_empty(),
        "`sdu {}`: bad input must print nothing on stdout, got:\n{}",
        r.args,
        r.stdout
    );
    r
}

/// A temporary directory, removed when dropped (also when the test fails).
pub struct TempDir(pub PathBuf);

impl TempDir {
    /// A fresh directory of its own: two tests (or two calls in one test) with the same name
    /// never share one, whatever runs in parallel.
    pub fn new(test: &str) -> Self {
        static MADE: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let n = MADE.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let p =
            std::env::temp_dir().join(format!("sdu-cli-test-{}-{test}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).expect("create temporary directory");
        TempDir(p)
    }

    /// Write `text` to `name` inside the directory; returns the full path.
    pub fn file(&self, name: &str, text: &str) -> PathBuf {
        let p = self.0.join(name);
        std::fs::write(&p, text).expect("write test file");
        p
    }

    /// Write `text` to `name` inside the directory; returns the path as a `String` argument.
    pub fn file_arg(&self, name: &str, text: &str) -> String {
        self.file(name, text).display().to_string()
    }

    /// The path of `name` inside the directory as a `String` argument.
    pub fn path(&self, name: &str) -> String {
        self.arg(name)
    }

    /// The directory path as a `String` argument.
    pub fn arg(&self, sub: &str) -> String {
        self.0.join(sub).display().to_string()
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A sweep CSV as a user reads it: its first line (the `# sdu-sweep` comment), then a plain
/// CSV reader (cells may be quoted): (first line, header, rows).
pub fn read_sweep_csv(path: &str) -> (String, Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).expect("csv");
    let (first, body) = text.split_once('\n').expect("first line");
    let mut r = csv::Reader::from_reader(body.as_bytes());
    let header = r
        .headers()
        .expect("header")
        .iter()
        .map(str::to_string)
        .collect();
    let rows = r
        .records()
        .map(|rec| rec.expect("row").iter().map(str::to_string).collect())
        .collect();
    (first.to_string(), header, rows)
}
