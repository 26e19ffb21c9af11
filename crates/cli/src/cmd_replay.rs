//! `sdu replay FILE`: the controller, built from the parameters the recording stores, run
//! on the recorded inputs and time steps; the first tick whose outputs differ, or with
//! `--out`, the whole alternative trace.
//!
//! A recording cut short by a crash or with a damaged chunk is replayed from what could be
//! recovered (`sdu_record::Reader`); what was skipped is said on stderr, so a clean exit 0
//! is never mistaken for a whole file. A damaged configuration, impossible contents (a time
//! step that is not positive and finite or longer than the deadlines allow, ticks out of
//! order, a tick missing where nothing was lost), a chunk too large to be a recording's (a
//! decompression bomb) or no tick at all is exit 2: that is a bad file, not a behaviour
//! difference. The file is read as it is replayed, one chunk in memory at a time
//! (`sdu_record::MAX_CHUNK_READ_BYTES`), and read to its end before anything is said, so
//! a file damaged after the first difference is still refused as damaged.

use crate::{Failure, GlobalOpts};
use anyhow::{Context, anyhow};
use clap::Args;
use sdu_record::UnitOutputs;
use std::path::{Path, PathBuf};

/// Arguments of `sdu replay`.
#[derive(Args, Debug)]
#[command(after_help = "\
The controller's parameters are the recording's (its `sdu` metadata holds the effective
configuration); --config and --set apply on top of them, to ask what another parameter set
would have done on the same inputs. With --out the whole recording is replayed and the
alternative trace written (per tick: tick, t_s, each unit's recorded and replayed outputs).

A file that was not finished (the recorder was killed) or has damaged chunks is replayed from
the chunks that could be recovered; each skipped region is a warning on stderr. The replay
stops at the first tick after a lost region (the controller's state cannot cross it).

The file is read as it is replayed, one chunk in memory at a time; a chunk that declares more
than a recording's chunk may hold (docs/limits.md: a damaged header, or a decompression bomb)
is refused unread. Every tick is read and checked, after the first difference too.

Exit codes: 0 the outputs are the recorded ones at every replayed tick; 1 a tick differs (the
first is printed); 2 the file is not a recording, is damaged beyond use (its configuration
fails its hash, a chunk over the bound, impossible contents: a time step that is not positive
and finite or longer than its deadlines allow, ticks or deadlines out of order, a tick missing
where no part of the file is damaged; no tick recovered), the parameters are invalid, or --out
cannot be written.

Examples:
  sdu replay out/sil/twist/run-4.mcap
  sdu replay field.mcap --set control.wheel.kp_per_rad_s=0.2
  sdu replay field.mcap --set control.damping.law=passive --out passive.csv")]
pub struct ReplayArgs {
    /// The recording (`sdu run --record`, `sdu sil --record`).
    pub file: PathBuf,
    /// Replay every tick (not stopping at the first difference) and write the trace here
    /// (CSV).
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
}

/// Run `sdu replay`.
pub fn run(g: &GlobalOpts, a: &ReplayArgs) -> Result<(), Failure> {
    if let Some(p) = &a.out {
        crate::output::check_output_file(p)
            .map_err(|e| Failure::input(anyhow!("--out {}: {e}", p.display())))?;
        if p.extension().and_then(|e| e.to_str()) != Some("csv") {
            return Err(Failure::input(anyhow!(
                "--out {}: the trace is written as CSV: give a name ending in .csv",
                p.display()
            )));
        }
        if crate::output::same_file(p, &a.file) {
            return Err(Failure::input(anyhow!(
                "--out {}: the same file as the recording; it would be replaced",
                p.display()
            )));
        }
    }
    // The header (the stored configuration) first: the controller is built before the
    // first tick is read, then stepped as the ticks come, one chunk in memory at a time.
    let mut rec = sdu_record::Reader::open(&a.file).map_err(Failure::input)?;
    let name = a.file.display();
    let header = rec.header().clone();
    let mut cfg = sdu_config::Config::thesis_default().map_err(Failure::run)?;
    cfg.overlay_str(
        &format!("{name} (recorded configuration)"),
        &header.config_toml,
    )
    .map_err(Failure::input)?;
    if let Some(p) = &g.config {
        cfg.load_file(p).map_err(Failure::input)?;
    }
    for s in &g.set {
        cfg.set(s).map_err(Failure::input)?;
    }
    let params = cfg.to_control().map_err(Failure::input)?;
    let mut controller = sdu_control::vehicle::VehicleController::new(params)
        .map_err(|e| Failure::input(anyhow!("the controller's parameters: {e}")))?;
    let mut trace = match &a.out {
        Some(out) => Some(Trace::create(out).map_err(Failure::run)?),
        None => None,
    };
    // Every tick is read and checked (a corrupt file is exit 2 wherever it is damaged); the
    // controller steps on the replayable ones, without --out only up to the first difference.
    let mut n = 0usize;
    let mut differing = 0usize;
    let mut first: Option<(sdu_record::Difference, usize)> = None;
    while let Some(r) = rec.next_tick().map_err(Failure::input)? {
        if !r.replayable {
            continue;
        }
        n += 1;
        if trace.is_none() && first.is_some() {
            continue;
        }
        let (replayed, d) = sdu_record::replay_tick(&mut controller, &r.tick);
        if let Some(t) = trace.as_mut() {
            t.row(&r.tick, &replayed, d.is_some());
        }
        if let Some(d) = d {
            differing += 1;
            first.get_or_insert((d, n));
        }
    }
    let end = rec.ending();
    if !end.finished {
        crate::output::stderr(&format!(
            "warning: {name}: not finished (no summary or footer: the recorder stopped without closing the file); {} ticks recovered\n",
            end.recovered
        ));
    }
    const LISTED: usize = 10;
    for s in end.skipped.iter().take(LISTED) {
        crate::output::stderr(&format!("warning: {name}: skipped {s}\n"));
    }
    if end.skipped.len() > LISTED {
        crate::output::stderr(&format!(
            "warning: {name}: and {} more skipped region(s)\n",
            end.skipped.len() - LISTED
        ));
    }
    if !end.incomplete_ticks.is_empty() {
        crate::output::stderr(&format!(
            "warning: {name}: {} tick(s) lost some of their messages to a skipped region and were left out (from tick {})\n",
            end.incomplete_ticks.len(),
            end.incomplete_ticks[0]
        ));
    }
    if n == 0 {
        return Err(Failure::input(anyhow!(
            "{name}: the run's first tick (tick 0) was not recovered: a replay needs the run from its start"
        )));
    }
    if let Some((last, next)) = end.stops {
        crate::output::stderr(&format!(
            "warning: {name}: the replay stops after tick {last}: tick {next} follows a lost region; {} recovered tick(s) not replayed\n",
            end.recovered - end.replayable
        ));
    }
    let unit = |d: &sdu_record::Difference| sdu_io::map::UNIT_NAMES[d.unit.min(3)];
    let Some(out) = &a.out else {
        return match first {
            None => {
                outln!(
                    "{name}: {n} ticks replayed ({}): every output as recorded",
                    header.source
                );
                Ok(())
            }
            Some((d, at)) => {
                outln!(
                    "{name}: first difference at tick {} ({at} of {n}), unit {}:\n  recorded {:?}\n  replayed {:?}",
                    d.tick,
                    unit(&d),
                    d.recorded,
                    d.replayed
                );
                Err(Failure::run(anyhow!(
                    "the replay differs from the recording at tick {}",
                    d.tick
                )))
            }
        };
    };
    if let Some(t) = trace {
        t.finish(out).map_err(Failure::run)?;
    }
    outln!(
        "{name}: {n} ticks replayed ({}), trace in {}",
        header.source,
        out.display()
    );
    match first {
        None => {
            outln!("every output as recorded");
            Ok(())
        }
        Some((d, at)) => {
            outln!(
                "{differing} of {n} ticks differ; the first at tick {} ({at} of {n}), unit {}:\n  recorded {:?}\n  replayed {:?}",
                d.tick,
                unit(&d),
                d.recorded,
                d.replayed
            );
            Err(Failure::run(anyhow!(
                "the replay differs from the recording at {differing} of {n} ticks"
            )))
        }
    }
}

/// The output frame's columns: name (with its unit) and value.
fn fields(o: &UnitOutputs) -> [(&'static str, f64); 11] {
    let b = |v: bool| f64::from(u8::from(v));
    [
        ("stepper_pulses", f64::from(o.stepper_pulses)),
        ("stepper_rate_steps_per_s", o.stepper_rate_steps_per_s),
        ("stepper_closing", b(o.stepper_closing)),
        ("stepper_enable", b(o.stepper_enable)),
        ("fill_valve", b(o.fill_valve)),
        ("vent_valve", b(o.vent_valve)),
        ("throttle_v", o.throttle_v),
        ("motor_reverse", b(o.motor_reverse)),
        ("brake_low", b(o.brake_low)),
        ("brake_high", b(o.brake_high)),
        ("e_lock", b(o.e_lock)),
    ]
}

/// The alternative trace, written to a temporary file beside its place and moved there
/// when whole.
struct Trace {
    w: csv::Writer<std::io::BufWriter<tempfile::NamedTempFile>>,
    row: Vec<String>,
    error: Option<csv::Error>,
}

impl Trace {
    fn create(path: &Path) -> anyhow::Result<Self> {
        let tmp = crate::output::temp_beside(path)?;
        let mut w = csv::Writer::from_writer(std::io::BufWriter::new(tmp));
        let mut head = vec!["tick".to_string(), "t_s".to_string(), "differs".to_string()];
        for unit in sdu_io::map::UNIT_NAMES {
            for (f, _) in fields(&UnitOutputs::OFF) {
                head.push(format!("{unit}.{f}.recorded"));
                head.push(format!("{unit}.{f}.replayed"));
            }
        }
        w.write_record(&head)
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(Self {
            w,
            row: Vec::with_capacity(head.len()),
            error: None,
        })
    }

    fn row(&mut self, t: &sdu_record::RecordedTick, replayed: &[UnitOutputs; 4], differs: bool) {
        if self.error.is_some() {
            return;
        }
        self.row.clear();
        self.row.push(t.tick.to_string());
        self.row.push((t.t_ns as f64 / 1e9).to_string());
        self.row.push(u8::from(differs).to_string());
        for (r, n) in t.outputs.iter().zip(replayed) {
            for ((_, a), (_, b)) in fields(r).into_iter().zip(fields(n)) {
                self.row.push(a.to_string());
                self.row.push(b.to_string());
            }
        }
        if let Err(e) = self.w.write_record(&self.row) {
            self.error = Some(e);
        }
    }

    fn finish(self, path: &Path) -> anyhow::Result<()> {
        let cannot = || format!("cannot write {}", path.display());
        if let Some(e) = self.error {
            return Err(e).with_context(cannot);
        }
        let tmp = self
            .w
            .into_inner()
            .map_err(|e| anyhow!("{}", e.error()))
            .with_context(cannot)?
            .into_inner()
            .map_err(|e| anyhow!("{}", e.error()))
            .with_context(cannot)?;
        crate::output::persist(tmp, path)
    }
}
