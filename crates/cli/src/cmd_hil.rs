//! `sdu hil serve`: hardware in the loop without hardware — the full-vehicle twin, paced to
//! wall-clock time, behind the PLC's register map as a Modbus TCP server (`sdu-hil`), with
//! the PLC program's watchdog; `--scenario` plays a scenario's floor and plant events and
//! writes the matching command script for `sdu run`.

use crate::args::scenario_parser;
use crate::output::{OutKind, write_atomic};
use crate::sil_run::{mode, sil_setup};
use crate::{Failure, GlobalOpts, load_config};
use anyhow::anyhow;
use clap::{Args, Subcommand};
use sdu_hil::{Hil, HilError, TRUTH_HEADER, truth_row, world_setup};
use sdu_io::server::RegisterBank;
use sdu_sil::{ScenarioName, World};
use std::io::Write as _;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

#[derive(Subcommand, Debug)]
pub enum HilCmd {
    /// Serve the twin behind the register map over Modbus TCP, paced to wall-clock time.
    Serve(ServeArgs),
}

/// The text after `sdu hil serve --help`'s options: the scenario list from
/// `ScenarioName::ALL` (each with the run the server plays).
fn serve_help() -> String {
    let scenarios: Vec<String> = ScenarioName::ALL
        .iter()
        .map(|n| match n.world_run() {
            "" => n.name().to_string(),
            run => format!("{} ({run})", n.name()),
        })
        .collect();
    // The line holding the list wrapped at 90 characters, as the text around it.
    let mut out = Vec::new();
    for line in SERVE_HELP.lines() {
        if !line.contains("{SCENARIOS}") {
            out.push(line.to_string());
            continue;
        }
        let mut cur = String::new();
        for word in line
            .replace("{SCENARIOS}", &scenarios.join(", "))
            .split(' ')
        {
            if !cur.is_empty() && cur.chars().count() + 1 + word.chars().count() > 90 {
                out.push(std::mem::take(&mut cur));
            }
            if !cur.is_empty() {
                cur.push(' ');
            }
            cur.push_str(word);
        }
        out.push(cur);
    }
    out.join("\n")
}

const SERVE_HELP: &str = "\
The twin runs one PLC cycle (io.plc.cycle_s) per cycle of wall-clock time: it reads the
output image, applies it through the PLC program's model (the heartbeat watchdog zeroes the
outputs when the heartbeat stops for io.plc.watchdog_timeout_s; stepper pulses are released
once per new heartbeat), integrates, and writes the sensors' readings into the input image —
the same sensor, VEC200, valve and stepper models as `sdu sil`.

The first line on stdout is `listening on ADDR` (with --listen 127.0.0.1:0 the port the
system chose). --scenario plays a scenario's main run: {SCENARIOS}.

Lock step (--lockstep): instead of the wall clock, the controller's heartbeat paces the
twin: every output image written with a new heartbeat advances it by one controller tick
(--rate-hz, the rate `sdu run` runs at; a whole number of PLC cycles) before the write is
answered, so the controller's next read sees the plant one tick later. Run the controller
with `sdu run --lockstep`: both then run on one simulated clock over real TCP, and the same
inputs give the same run on an idle or a loaded machine. Once the controller has
disconnected, the twin runs on by itself, unpaced, to the duration (the PLC's watchdog is
seen to trip); without a duration it waits for the next controller.

Exit codes: 0 the world's duration (or --duration) is over, or SIGINT/SIGTERM; 1 the twin
failed; 2 bad input (address in use, unknown scenario).

Examples:
  sdu hil serve --listen 127.0.0.1:5020 --scenario load-change --commands-out lc.txt --log truth.csv
  sdu run --io modbus://127.0.0.1:5020 --commands lc.txt --duration 27
  sdu hil serve --lockstep --scenario twist --commands-out tw.txt --log truth.csv &
  sdu run --lockstep --io modbus://127.0.0.1:5020 --commands tw.txt --duration 12";

/// Arguments of `sdu hil serve`.
#[derive(Args, Debug)]
#[command(after_help = serve_help())]
pub struct ServeArgs {
    /// Address to serve on (loopback by default; another needs --public).
    #[arg(long, default_value = "127.0.0.1:5020", value_name = "ADDR")]
    pub listen: SocketAddr,
    /// Serve --listen on an address that is not loopback: the register bank is not
    /// authenticated, and any client that reaches it can write the output image and move
    /// the twin.
    #[arg(long)]
    pub public: bool,
    /// Play this scenario's world (floor, starting mass, plant events).
    #[arg(long, value_name = "NAME", value_parser = scenario_parser(), ignore_case = true)]
    pub scenario: Option<ScenarioName>,
    /// The scenario's full-length form.
    #[arg(long)]
    pub full: bool,
    /// Seed of the sensor noise.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub seed: u64,
    /// Stop after this long \[s\] (default: the scenario's duration; without one, until a signal).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Write the ground truth (CSV, units in the names) here while running.
    #[arg(long, value_name = "FILE")]
    pub log: Option<PathBuf>,
    /// Ground-truth rows per second of the log.
    #[arg(
        long,
        default_value_t = 100.0,
        value_name = "HZ",
        allow_negative_numbers = true
    )]
    pub log_rate_hz: f64,
    /// Pace the twin by the controller's heartbeat (lock step with `sdu run --lockstep`),
    /// not by the wall clock.
    #[arg(long)]
    pub lockstep: bool,
    /// The controller's tick rate in lock step \[Hz\] (as `sdu run --rate-hz`).
    #[arg(
        long,
        value_name = "HZ",
        requires = "lockstep",
        allow_negative_numbers = true
    )]
    pub rate_hz: Option<f64>,
    /// Write the scenario's command script for `sdu run --commands` here.
    #[arg(long, value_name = "FILE")]
    pub commands_out: Option<PathBuf>,
}

/// `sdu run`'s default rate, the lock step's default tick.
const DEFAULT_RATE_HZ: f64 = 100.0;

pub fn run(g: &GlobalOpts, cmd: &HilCmd) -> Result<(), Failure> {
    let HilCmd::Serve(a) = cmd;
    if a.full && a.scenario.is_none() {
        return Err(Failure::input(anyhow!(
            "--full applies only with --scenario NAME (the scenario's full-length world); without one the twin stands on a flat floor with no events, which has no full form"
        )));
    }
    if !a.public {
        crate::args::loopback_only(
            "--listen",
            a.listen,
            "the Modbus TCP register bank (any client can write the output image and move the twin)",
            Some("--public"),
        )?;
    } else if a.listen.ip().is_loopback() {
        return Err(Failure::input(anyhow!(
            "--public with --listen {}: a loopback address is not reachable from another host; --public applies only to one that is",
            a.listen
        )));
    }
    let cfg = load_config(g)?;
    let io = *cfg.io();
    let base = sil_setup(&cfg, a.seed)?;
    let world = match a.scenario {
        Some(n) => sdu_sil::scenario::world(n, &base, mode(a.full))
            .map_err(|e| Failure::input(anyhow!("--scenario {}: {e}", n.name())))?,
        None => World {
            name: "flat floor, no events",
            floor: sdu_sim::vehicle::Floor::flat(),
            mass_kg: base.twin.unit.vehicle.mass_kg,
            script: Vec::new(),
            duration_s: f64::INFINITY,
            step_cap_s: f64::INFINITY,
        },
    };
    let duration_s = a.duration.unwrap_or(world.duration_s);
    if duration_s.is_nan() || duration_s <= 0.0 {
        return Err(Failure::input(anyhow!(
            "--duration {duration_s}: must be a positive number of seconds"
        )));
    }
    if !(a.log_rate_hz.is_finite() && a.log_rate_hz > 0.0) {
        return Err(Failure::input(anyhow!(
            "--log-rate-hz {}: must be a positive rate",
            a.log_rate_hz
        )));
    }
    let cycles_per_tick = match (a.lockstep, a.rate_hz.unwrap_or(DEFAULT_RATE_HZ)) {
        (false, _) => 0,
        (true, hz) => {
            let n = 1.0 / hz / io.plc.cycle_s;
            if !(hz.is_finite() && hz > 0.0) || (n - n.round()).abs() > 1e-6 || n.round() < 1.0 {
                return Err(Failure::input(anyhow!(
                    "--rate-hz {}: in lock step a controller tick must be a whole number of PLC cycles (io.plc.cycle_s = {} s): e.g. --rate-hz {}",
                    sdu_params::Num(hz),
                    sdu_params::Num(io.plc.cycle_s),
                    // The rate nearest the default whose tick is whole cycles.
                    sdu_params::Num(
                        1.0 / ((1.0 / DEFAULT_RATE_HZ / io.plc.cycle_s).round().max(1.0)
                            * io.plc.cycle_s)
                    )
                )));
            }
            n.round() as u64
        }
    };
    // Every output checked before anything is bound, written or printed.
    crate::output::check_outputs(
        g,
        &[
            ("--commands-out", a.commands_out.as_deref(), OutKind::File),
            ("--log", a.log.as_deref(), OutKind::File),
        ],
        &[],
    )?;
    let setup = world_setup(&base, &world);
    let bank = RegisterBank::default();
    let mut hil = Hil::new(&setup, &world, &io, bank.clone()).map_err(|e| match e {
        HilError::Map(_) => Failure::input(e),
        other => Failure::run(other),
    })?;
    // In lock step from before the first connection: the controller's first write advances.
    let events = a.lockstep.then(|| hil.lock_step());
    // The address bound before any file is written: a port in use leaves the user's files
    // as they were.
    let listener = std::net::TcpListener::bind(a.listen)
        .map_err(|e| Failure::input(anyhow!("--listen {}: {e}", a.listen)))?;
    if let Some(p) = &a.commands_out {
        write_atomic(p, world.command_script().as_bytes()).map_err(Failure::run)?;
    }
    let mut log = match &a.log {
        Some(p) => Some(
            csv::Writer::from_path(p)
                .map_err(|e| Failure::run(anyhow!("--log {}: {e}", p.display())))?,
        ),
        None => None,
    };
    if let Some(w) = log.as_mut() {
        w.write_record(TRUTH_HEADER).map_err(Failure::run)?;
    }
    let server = sdu_io::server::Background::start(listener, bank).map_err(Failure::run)?;
    let addr = server.addr();
    let stop = Arc::new(AtomicBool::new(false));
    sdu_runtime::stop_on_signals(&stop).map_err(Failure::run)?;
    if a.public {
        crate::output::stderr(&format!(
            "warning: --public: serving on {addr} (reachable from other hosts) an unauthenticated Modbus TCP register bank: any client that connects can write the output image and move the twin\n"
        ));
    }
    outln!("listening on {addr}");
    outln!("world: {}; {} s", world.name, sdu_params::Num(duration_s));
    let _ = std::io::stdout().flush();
    let log_every = ((1.0 / a.log_rate_hz) / io.plc.cycle_s).round().max(1.0) as u64;
    let mut write_log = |t: &sdu_hil::Truth| {
        if let Some(w) = log.as_mut() {
            w.write_record(truth_row(t))?;
        }
        Ok(())
    };
    let result = if let Some(events) = &events {
        hil.run_lock_step(
            events,
            sdu_hil::LockStep {
                cycles_per_tick,
                duration_s,
                free_run_when_alone: true,
            },
            &stop,
            log_every,
            &mut write_log,
        )
        .map(|s| {
            format!(
                "lock step: {} controller ticks followed, {} images repeated, {} PLC cycles after the controller left ({:?})\n",
                s.ticks, s.repeated, s.free_cycles, s.ended
            )
        })
    } else {
        hil.run_paced(
            &mut sdu_runtime::MonotonicClock,
            duration_s,
            &stop,
            log_every,
            &mut write_log,
        )
        .map(|s| s.text())
    };
    // The log first: what was written is kept whatever follows.
    if let Some(mut w) = log.take() {
        w.flush().map_err(Failure::run)?;
    }
    stop.store(true, Ordering::Relaxed);
    let served = server.stop();
    let stats = result.map_err(Failure::run)?;
    served.map_err(|e| Failure::run(anyhow!("Modbus server: {e}")))?;
    let t = hil.truth();
    out!("{stats}");
    outln!(
        "twin at t = {:.3} s: x = {:.3} m, y = {:.3} m, strokes from static [mm] FL {:.1} FR {:.1} RL {:.1} RR {:.1}; PLC watchdog tripped {} time(s), now {}",
        t.t_s,
        t.position_m[0],
        t.position_m[1],
        t.stroke_m[0] * 1e3,
        t.stroke_m[1] * 1e3,
        t.stroke_m[2] * 1e3,
        t.stroke_m[3] * 1e3,
        hil.watchdog_trips(),
        if t.watchdog_tripped {
            "tripped"
        } else {
            "released"
        }
    );
    Ok(())
}
