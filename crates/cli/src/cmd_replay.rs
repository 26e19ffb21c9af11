//! `sdu replay FILE`: the controller, built from the parameters the recording stores, run
//! on the recorded inputs and time steps; the first tick whose outputs differ, or with
//! `--out`, the whole alternative trace.
//!
//! A recording cut short by a crash or with a damaged chunk is replayed from what could be
//! recovered (`sdu_record::read`); what was skipped is said on stderr, so a clean exit 0 is
//! never mistaken for a whole file. A damaged configuration, impossible contents or no tick
//! at all is exit 2: that is a bad file, not a behaviour difference.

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

Exit codes: 0 the outputs are the recorded ones at every replayed tick; 1 a tick differs (the
first is printed); 2 the file is not a recording, is damaged beyond use (its configuration
fails its hash, impossible contents, no tick recovered), the parameters are invalid, or --out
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
    let rec = sdu_record::read(&a.file).map_err(Failure::input)?;
    let name = a.file.display();
    if !rec.finished {
        crate::output::stderr(&format!(
            "warning: {name}: not finished (no summary or footer: the recorder stopped without closing the file); {} ticks recovered\n",
            rec.ticks.len()
        ));
    }
    for s in &rec.skipped {
        crate::output::stderr(&format!("warning: {name}: skipped {s}\n"));
    }
    if !rec.incomplete_ticks.is_empty() {
        crate::output::stderr(&format!(
            "warning: {name}: {} tick(s) lost some of their messages to a skipped region and were left out (from tick {})\n",
            rec.incomplete_ticks.len(),
            rec.incomplete_ticks[0]
        ));
    }
    let ticks = rec.replayable();
    if ticks.is_empty() {
        return Err(Failure::input(anyhow!(
            "{name}: the run's first tick (tick 0) was not recovered: a replay needs the run from its start"
        )));
    }
    if ticks.len() < rec.ticks.len() {
        crate::output::stderr(&format!(
            "warning: {name}: the replay stops after tick {}: tick {} follows a lost region; {} recovered tick(s) not replayed\n",
            ticks[ticks.len() - 1].tick,
            rec.ticks[ticks.len()].tick,
            rec.ticks.len() - ticks.len()
        ));
    }
    let mut cfg = sdu_config::Config::thesis_default().map_err(Failure::run)?;
    cfg.overlay_str(
        &format!("{name} (recorded configuration)"),
        &rec.config_toml,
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
    let n = ticks.len();
    let position = |tick: u64| ticks.iter().position(|t| t.tick == tick).unwrap_or(0) + 1;
    let Some(out) = &a.out else {
        return match sdu_record::replay(&rec, &mut controller) {
            None => {
                outln!(
                    "{name}: {n} ticks replayed ({}): every output as recorded",
                    rec.source
                );
                Ok(())
            }
            Some(d) => {
                outln!(
                    "{name}: first difference at tick {} ({} of {n}), unit {}:\n  recorded {:?}\n  replayed {:?}",
                    d.tick,
                    position(d.tick),
                    sdu_io::map::UNIT_NAMES[d.unit.min(3)],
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
    let mut trace = Trace::create(out).map_err(Failure::run)?;
    let s = sdu_record::replay_all(&rec, &mut controller, |t, replayed, differs| {
        trace.row(t, replayed, differs);
    });
    trace.finish(out).map_err(Failure::run)?;
    outln!(
        "{name}: {n} ticks replayed ({}), trace in {}",
        rec.source,
        out.display()
    );
    match s.first {
        None => {
            outln!("every output as recorded");
            Ok(())
        }
        Some(d) => {
            outln!(
                "{} of {n} ticks differ; the first at tick {} ({} of {n}), unit {}:\n  recorded {:?}\n  replayed {:?}",
                s.differing,
                d.tick,
                position(d.tick),
                sdu_io::map::UNIT_NAMES[d.unit.min(3)],
                d.recorded,
                d.replayed
            );
            Err(Failure::run(anyhow!(
                "the replay differs from the recording at {} of {n} ticks",
                s.differing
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
