//! What `sdu sil` and `sdu report` share around a campaign of SIL scenarios
//! (`sdu_sil::campaign`): the setup from the configuration, the `--full` mode, the progress
//! bar on stderr, the totals line and the exit code of scenarios that could not run — one
//! place, so that neither command imports the other.

use crate::Failure;
use anyhow::anyhow;
use sdu_sil::campaign::{Ran, Totals};
use sdu_sil::scenario::{self, Mode, Progress, Ratings, ScenarioName, num};
use sdu_sil::{SilError, SilSetup};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// A configuration error: bad input, except an internal missing key.
pub fn config_error(e: sdu_config::ConfigError) -> Failure {
    match e {
        sdu_config::ConfigError::Missing(_) => Failure::run(e),
        other => Failure::input(other),
    }
}

/// The SIL setup from the configuration ([`sdu_config::Config::sil_setup`]); a twin the
/// configuration cannot build is bad input (exit 2), not a failed run.
pub fn sil_setup(cfg: &sdu_config::Config, seed: u64) -> Result<SilSetup, Failure> {
    let setup = cfg.sil_setup(seed).map_err(config_error)?;
    setup.twin.validate().map_err(Failure::input)?;
    Ok(setup)
}

/// The SIL setup ([`sil_setup`]) and the design's ratings, from the configuration.
pub fn build_setup(cfg: &sdu_config::Config, seed: u64) -> Result<(SilSetup, Ratings), Failure> {
    let setup = sil_setup(cfg, seed)?;
    let ratings = Ratings::from_design(&cfg.design_inputs());
    Ok((setup, ratings))
}

/// The mode `--full` selects.
pub fn mode(full: bool) -> Mode {
    if full { Mode::Full } else { Mode::Reduced }
}

/// A progress bar over the planned simulated time of a list of scenarios, on stderr; hidden
/// when stderr is not a terminal or when asked to be.
pub struct Bar {
    bar: indicatif::ProgressBar,
    mode: Mode,
    offset_s: f64,
}

fn millis(s: f64) -> u64 {
    (s.max(0.0) * 1e3).round() as u64
}

impl Bar {
    /// A bar for `names` in `mode`; `visible = false` hides it.
    pub fn new(names: &[ScenarioName], mode: Mode, visible: bool) -> Self {
        let total: f64 = names.iter().map(|&n| scenario::planned_s(n, mode)).sum();
        let bar = if visible && std::io::stderr().is_terminal() {
            let b = indicatif::ProgressBar::with_draw_target(
                Some(millis(total)),
                indicatif::ProgressDrawTarget::stderr(),
            );
            if let Ok(st) = indicatif::ProgressStyle::with_template(
                "{prefix:>13} {bar:40} {percent:>3}%  {msg}  eta {eta}",
            ) {
                b.set_style(st);
            }
            b
        } else {
            indicatif::ProgressBar::hidden()
        };
        Self {
            bar,
            mode,
            offset_s: 0.0,
        }
    }

    /// Show a stage of work that is not a scenario.
    pub fn stage(&self, what: &str) {
        self.bar.set_prefix(what.to_string());
        self.bar.set_message("");
        self.bar.tick();
    }

    /// Remove the bar.
    pub fn clear(&self) {
        self.bar.finish_and_clear();
    }
}

impl Progress for Bar {
    fn update(&mut self, scenario: ScenarioName, done_s: f64, total_s: f64) {
        self.bar.set_prefix(scenario.name());
        self.bar
            .set_message(format!("{done_s:.1}/{total_s:.1} s simulated"));
        let done = if total_s > 0.0 {
            done_s.clamp(0.0, total_s)
        } else {
            0.0
        };
        self.bar.set_position(millis(self.offset_s + done));
    }

    fn scenario_done(&mut self, name: ScenarioName) {
        self.offset_s += scenario::planned_s(name, self.mode);
        self.bar.set_position(millis(self.offset_s));
    }
}

/// The error that ends a command whose scenarios did not all run: exit 2 when the
/// controller rejected its parameters (bad input), else exit 1.
pub fn run_errors(ran: &[Ran]) -> Option<Failure> {
    let errs: Vec<(ScenarioName, &SilError)> = ran
        .iter()
        .filter_map(|r| r.result.as_ref().err().map(|e| (r.name, e)))
        .collect();
    if errs.is_empty() {
        return None;
    }
    let text = errs
        .iter()
        .map(|(n, e)| format!("scenario {} could not run: {e}", n.name()))
        .collect::<Vec<_>>()
        .join("; ");
    let input = errs.iter().all(|(_, e)| matches!(e, SilError::Control(_)));
    Some(if input {
        Failure::input(anyhow!(text))
    } else {
        Failure::run(anyhow!(text))
    })
}

/// `simulated … s in … s wall (…× real time)`.
pub fn timing_text(simulated_s: f64, wall_s: f64, real_time_factor: f64) -> String {
    format!(
        "simulated {simulated_s:.1} s in {wall_s:.2} s wall ({}× real time)",
        num(real_time_factor)
    )
}

/// The final line of the text output.
pub fn totals_text(ran: &[Ran], t: &Totals) -> String {
    let mut s = format!(
        "total: {} scenario(s): {} PASS, {} FAIL",
        ran.len(),
        t.passed,
        t.failed
    );
    if t.not_run > 0 {
        s.push_str(&format!(", {} could not run", t.not_run));
    }
    s.push_str(&format!(
        "; {}\n",
        timing_text(t.simulated_s, t.wall_s, t.real_time_factor)
    ));
    s
}

/// A progress display that also records every run tick by tick (`sdu sil --record`):
/// `DIR/<scenario>/run-<k>.mcap`, `k` the run's number within its scenario (listed in the
/// directory's manifest, `crate::owned`). A file that cannot
/// be written ends the recording of that run; the first such error is kept for the end.
///
/// Each recording is written under a temporary name beside its place (`.run-<k>.mcap.…tmp`)
/// and renamed there when it is finished, so that a run killed part-way (SIGTERM, SIGINT,
/// SIGKILL: `sdu sil` has no run to stop cleanly, it ends where it is) never leaves a
/// truncated file under the listed name — that name holds a whole recording or none. What
/// the killed run had flushed stays in the temporary file (`sdu replay` recovers it, as it
/// recovers any cut recording), until the next `sdu sil` into the directory removes it
/// (`crate::owned`: a temporary file of a listed name is sdu's).
pub struct Recording<'a, P: Progress> {
    /// The display it wraps.
    pub inner: &'a mut P,
    dir: PathBuf,
    config_toml: String,
    current: Option<Current>,
    /// The first error.
    pub error: Option<sdu_record::RecordError>,
    /// The files written.
    pub files: Vec<PathBuf>,
}

/// The recording of the run in progress: its recorder (on a temporary file), the next tick
/// number, and the file's place.
struct Current {
    recorder: sdu_record::Recorder<std::io::BufWriter<tempfile::NamedTempFile>>,
    tick: u64,
    path: PathBuf,
}

impl<'a, P: Progress> Recording<'a, P> {
    /// Record under `dir` with the effective configuration `config_toml`.
    pub fn new(inner: &'a mut P, dir: &std::path::Path, config_toml: String) -> Self {
        Self {
            inner,
            dir: dir.to_path_buf(),
            config_toml,
            current: None,
            error: None,
            files: Vec::new(),
        }
    }

    fn keep(&mut self, e: sdu_record::RecordError) {
        if self.error.is_none() {
            self.error = Some(e);
        }
    }
}

impl<P: Progress> Progress for Recording<'_, P> {
    fn update(&mut self, scenario: ScenarioName, done_s: f64, total_s: f64) {
        self.inner.update(scenario, done_s, total_s);
    }

    fn scenario_done(&mut self, scenario: ScenarioName) {
        self.inner.scenario_done(scenario);
    }

    fn run_begins(&mut self, scenario: ScenarioName, index: usize) {
        let dir = scenario_dir(&self.dir, scenario.name());
        let name = format!("run-{index}.mcap");
        // Listed in the directory's manifest before it is created (`crate::owned`).
        let claimed = crate::owned::Owned::open(&dir).and_then(|mut o| o.claim([name.as_str()]));
        if let Err(e) = claimed {
            self.keep(sdu_record::RecordError::Io {
                path: dir.display().to_string(),
                source: std::io::Error::other(format!("{e:#}")),
            });
            return;
        }
        let path = dir.join(name);
        let source = format!("sdu sil --scenario {} (run {index})", scenario.name());
        // A fixed start (the epoch): the same run gives the same file, its log times the
        // simulated time.
        let options = sdu_record::RecorderOptions::starting_at(sdu_record::StartTime::EPOCH);
        let tmp = match crate::output::temp_beside(&path) {
            Ok(t) => t,
            Err(e) => {
                self.keep(sdu_record::RecordError::Io {
                    path: path.display().to_string(),
                    source: std::io::Error::other(format!("{e:#}")),
                });
                return;
            }
        };
        match sdu_record::Recorder::new(
            std::io::BufWriter::new(tmp),
            &path.display().to_string(),
            &self.config_toml,
            &source,
            options,
        ) {
            Ok(recorder) => {
                self.current = Some(Current {
                    recorder,
                    tick: 0,
                    path,
                });
            }
            Err(e) => self.keep(e),
        }
    }

    fn tick(&mut self, rig: &sdu_sil::Rig<'_>) {
        let Some(c) = self.current.as_mut() else {
            return;
        };
        let dt = rig.tick_s();
        let t_ns = (c.tick as f64 * dt * 1e9).round() as u64;
        let r = c.recorder.tick(
            c.tick,
            t_ns,
            dt,
            rig.controller_inputs(),
            rig.unit_outputs(),
        );
        c.tick += 1;
        if let Err(e) = r {
            self.current = None;
            self.keep(e);
        }
    }

    fn run_ends(&mut self) {
        let Some(c) = self.current.take() else {
            return;
        };
        // Finished, then renamed into place: only a whole recording takes the name.
        let placed = c.recorder.finish().and_then(|w| {
            let tmp = w.into_inner().map_err(|e| sdu_record::RecordError::Io {
                path: c.path.display().to_string(),
                source: e.into_error(),
            })?;
            crate::output::persist(tmp, &c.path).map_err(|e| sdu_record::RecordError::Io {
                path: c.path.display().to_string(),
                source: std::io::Error::other(format!("{e:#}")),
            })
        });
        match placed {
            Ok(()) => self.files.push(c.path),
            Err(e) => self.keep(e),
        }
    }
}

/// A run name as a file name (anything but `[A-Za-z0-9._-]` becomes `_`).
pub fn file_stem(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with('.') {
        format!("run{s}")
    } else {
        s
    }
}

/// The directory of a scenario's files under `--out DIR`.
pub fn scenario_dir(dir: &Path, scenario: &str) -> PathBuf {
    dir.join(file_stem(scenario))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_names_become_safe_file_names() {
        assert_eq!(file_stem("static_up_oleo"), "static_up_oleo");
        assert_eq!(file_stem("a/b c"), "a_b_c");
        assert_eq!(file_stem(".."), "run..");
        assert_eq!(file_stem(""), "run");
    }
}
