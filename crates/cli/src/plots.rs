//! Writing the figures of a run and of a comparison (drawn by `sdu_assessment::figures`)
//! into an output directory.

use anyhow::Context;
use sdu_assessment::figures::{RUN_FIGURE_FILES, compare_figures, run_figures};
use sdu_sim::RunResult;
use std::path::Path;

use crate::output::write_atomic;

/// Write `figures` (file name, SVG) into `dir`; returns the file names written.
fn write_all(dir: &Path, figures: Vec<(String, String)>) -> anyhow::Result<Vec<String>> {
    let mut written = Vec::with_capacity(figures.len());
    for (file, svg) in figures {
        write_atomic(&dir.join(&file), svg.as_bytes())?;
        written.push(file);
    }
    Ok(written)
}

/// Write the figures of one run into `dir`; returns the file names written.
pub fn write_run(dir: &Path, r: &RunResult) -> anyhow::Result<Vec<String>> {
    let written = write_all(dir, run_figures(r)?)?;
    // A figure this run does not have must not survive from an earlier run in the same dir.
    for stale in RUN_FIGURE_FILES {
        let path = dir.join(stale);
        if !written.iter().any(|w| w == stale) && path.exists() {
            std::fs::remove_file(&path)
                .with_context(|| format!("cannot remove stale {}", path.display()))?;
        }
    }
    Ok(written)
}

/// Write the comparison overlays into `dir`.
pub fn write_compare(dir: &Path, runs: &[RunResult]) -> anyhow::Result<Vec<String>> {
    write_all(dir, compare_figures(runs)?)
}
