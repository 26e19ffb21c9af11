//! `sdu replay FILE`: the controller, built from the parameters the recording stores, run
//! on the recorded inputs and time steps; the first tick whose outputs differ.

use crate::{Failure, GlobalOpts};
use anyhow::anyhow;
use clap::Args;
use std::path::PathBuf;

/// Arguments of `sdu replay`.
#[derive(Args, Debug)]
#[command(after_help = "\
The controller's parameters are the recording's (its `sdu` metadata holds the effective
configuration); --config and --set apply on top of them, to ask what another parameter set
would have done on the same inputs.

Exit codes: 0 the outputs are the recorded ones at every tick; 1 a tick differs (the first
is printed); 2 the file is not a recording, or the parameters are invalid.

Examples:
  sdu replay out/sil/twist/run-4.mcap
  sdu replay field.mcap --set control.wheel.kp_per_rad_s=0.2")]
pub struct ReplayArgs {
    /// The recording (`sdu run --record`, `sdu sil --record`).
    pub file: PathBuf,
}

/// Run `sdu replay`.
pub fn run(g: &GlobalOpts, a: &ReplayArgs) -> Result<(), Failure> {
    let rec = sdu_record::read(&a.file).map_err(Failure::input)?;
    let mut cfg = sdu_config::Config::thesis_default().map_err(Failure::run)?;
    cfg.overlay_str(
        &format!("{} (recorded configuration)", a.file.display()),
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
    let n = rec.ticks.len();
    match sdu_record::replay(&rec, &mut controller) {
        None => {
            outln!(
                "{}: {n} ticks replayed ({}): every output as recorded",
                a.file.display(),
                rec.source
            );
            Ok(())
        }
        Some(d) => {
            outln!(
                "{}: first difference at tick {} ({} of {n}), unit {}:\n  recorded {:?}\n  replayed {:?}",
                a.file.display(),
                d.tick,
                rec.ticks.iter().position(|t| t.tick == d.tick).unwrap_or(0) + 1,
                sdu_io::map::UNIT_NAMES[d.unit.min(3)],
                d.recorded,
                d.replayed
            );
            Err(Failure::run(anyhow!(
                "the replay differs from the recording at tick {}",
                d.tick
            )))
        }
    }
}
