//! What the study commands (`sdu sweep`, `sdu optimise`) share on the command line: the
//! `--out-format` choices, the checks of `--out` before any work, the stop flag of
//! SIGINT/SIGTERM, comma lists, and the study library's refusals with the option named.

use crate::Failure;
use crate::output::temp_beside;
use anyhow::anyhow;
use clap::ValueEnum;
use sdu_study::sink;
use sdu_study::{self as sweep, StudyError};
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// The file format of `sdu sweep --out` (the choices of `--out-format`; the sinks are
/// `sdu_study::sink`).
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum OutFormat {
    /// CSV with the `# sdu-sweep` first line (the default).
    Csv,
    /// Apache Parquet, the sweep's identity in the file's key-value metadata.
    Parquet,
}

impl From<OutFormat> for sink::OutFormat {
    fn from(f: OutFormat) -> Self {
        match f {
            OutFormat::Csv => sink::OutFormat::Csv,
            OutFormat::Parquet => sink::OutFormat::Parquet,
        }
    }
}

/// The format of `--out` under `--out-format` ([`sink::choose`]); a contradiction is bad
/// input.
pub fn out_format(flag: Option<OutFormat>, out: &Path) -> Result<sink::OutFormat, Failure> {
    sink::choose(flag.map(Into::into), out).map_err(|c| {
        Failure::input(anyhow!(
            "--out-format {} contradicts --out {} (a .{} name); give a file name ending in .{} or leave --out-format out",
            c.flag.name(),
            c.out.display(),
            c.extension.name(),
            c.flag.name()
        ))
    })
}

/// Check `--out FILE` before any work and make the temporary file beside it (removed when
/// dropped, renamed over FILE by [`persist`](crate::output::persist)): a directory, a name ending in `/`, or a
/// directory that does not exist or cannot be written is bad input (exit 2).
pub fn out_file(path: &Path) -> Result<tempfile::NamedTempFile, Failure> {
    let text = path.display().to_string();
    if path.is_dir() || text.ends_with('/') {
        return Err(Failure::input(anyhow!(
            "--out {text}: is a directory; give the CSV file's name, e.g. --out {}",
            path.join("sweep.csv").display()
        )));
    }
    crate::output::check_output_file(path)
        .map_err(|why| Failure::input(anyhow!("--out {text}: {why}")))?;
    temp_beside(path).map_err(|e| Failure::input(anyhow!("--out {text}: {e:#}")))
}

/// The flag SIGINT/SIGTERM raise from now on (the process no longer ends on them).
pub fn stop_flag() -> Result<Arc<AtomicBool>, Failure> {
    let stop = Arc::new(AtomicBool::new(false));
    sdu_runtime::stop_on_signals(&stop)
        .map_err(|e| Failure::run(anyhow!("cannot handle SIGINT/SIGTERM: {e}")))?;
    Ok(stop)
}

/// The values of a list option (clap parsed each), refused when there are none
/// (`--concept ""`... gives one empty value, which its parser refuses; this is the list
/// clap leaves empty).
pub fn non_empty<T: Clone>(what: &str, v: &[T]) -> Result<Vec<T>, Failure> {
    if v.is_empty() {
        return Err(Failure::input(anyhow!("--{what}: give at least one value")));
    }
    Ok(v.to_vec())
}

/// A sweep that cannot be set up, as the user sees it: bad input names the option (and the
/// value) it came from; reading or writing failed exits 1.
pub fn sweep_failure(e: sweep::SweepError) -> Failure {
    use sweep::SweepError as E;
    Failure::input(match e {
        E::BadParam { arg, why } => anyhow!("--param {arg}: {why}"),
        E::BadShard { arg, why } | E::ShardEnv { arg, why, .. } => anyhow!("--shard {arg}: {why}"),
        E::BadConstraint { arg, why } => anyhow!("--constraint {arg}: {why}"),
        E::NoRandomRuns => anyhow!("--random 0: {e}"),
        // The quarter car's categories are named as their options (`concept`: --concept).
        E::Repeated {
            ref category,
            ref value,
        } if !category.contains('.') => {
            anyhow!("--{category}: `{value}` is listed twice; give each value once")
        }
        E::TooManyRuns { .. } => anyhow!("{e} (--random N)"),
        E::Io { .. } => return Failure::run(e),
        other => anyhow!(other),
    })
}

/// A sweep that cannot be set up or written, as the user sees it: the engine's refusals
/// name their option ([`sweep_failure`]); other bad input exits 2, a failed write 1.
pub fn study_failure(e: StudyError) -> Failure {
    match e {
        StudyError::Sweep(e) => sweep_failure(e),
        StudyError::Param { arg, why } => Failure::input(anyhow!("--param {arg}: {why}")),
        e if e.is_input() => Failure::input(e),
        e => Failure::run(e),
    }
}
