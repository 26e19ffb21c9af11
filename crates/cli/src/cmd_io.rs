//! `sdu io`: the PLC register map of the effective configuration (`io.*`), point by point,
//! as the PLC programmer needs it (`map`), the PLC-side source that matches it
//! (`plc-source`), and commissioning over the link: both images read back (`read`), one
//! output jogged while no controller drives (`force`).
//!
//! Why commissioning has its own client (`sdu_io::commission`) and not the control loop's:
//! it reads the output image too (is a controller writing?), waits patiently (`--timeout`,
//! 1 s by default, against the loop's 4 ms) and reports every failure as it is.

use crate::args::{ModbusUrl, parse_modbus_url};
use crate::output::stdout;
use crate::{Failure, GlobalOpts, load_config};
use clap::{Subcommand, ValueEnum};
use sdu_hal::UnitOutputs;
use sdu_io::commission::{ForceError, Jog, JogError, Line, RegisterClient};
use sdu_io::{Direction, Point};
use sdu_params::Choice;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

/// Output format of `sdu io map`.
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum MapFormat {
    /// Aligned table.
    Text,
    /// Markdown table.
    Markdown,
    /// One JSON object: the images and every point.
    Json,
    /// One row per point.
    Csv,
}

#[derive(Subcommand, Debug)]
pub enum IoCmd {
    /// Print the register map: every point of every unit with its holding register,
    /// PLC data type, encoding and meaning (docs/io.md explains the PLC side).
    #[command(after_help = "\
Examples:
  sdu io map
  sdu io map --format csv > map.csv
  sdu io map --set io.map.outputs_start=100 --format markdown")]
    Map {
        /// Output format.
        #[arg(long, value_enum, default_value_t = MapFormat::Text)]
        format: MapFormat,
    },
    /// Read the PLC's input image and the output image once and print them decoded by the
    /// map: each unit's input frame, the panel word, the PLC's state, and the outputs as the
    /// last master wrote them (heartbeat, each unit's throttle, pulses and lines). Writes
    /// nothing (commissioning: is every wire where the map says? is a controller writing?).
    #[command(after_help = "\
--timeout is the read's own (default 1 s), not the control loop's io.modbus.timeout_s (4 ms):
a PLC on a plant network and a person at a laptop can wait. The heartbeat in the output
image moves while a controller (sdu run) drives; read twice to see it move.

Exit codes: 0 read and printed; 1 the read failed (timeout, exception; the link's error is
printed); 2 bad input (URL, nothing listening, --timeout, --format, the map).

Examples:
  sdu io read --io modbus://192.168.0.10:502
  sdu io read --io modbus://127.0.0.1:5020 --format json --timeout 0.5")]
    Read {
        /// The PLC: modbus://HOST:PORT.
        #[arg(long, value_name = "URL", value_parser = parse_modbus_url)]
        io: ModbusUrl,
        /// Output format: text or json (csv and markdown are the map's: they are refused).
        #[arg(long, value_enum, default_value_t = MapFormat::Text)]
        format: MapFormat,
        /// The connect and each request fail after this long \[s\]: (0, 60].
        #[arg(
            long,
            value_name = "S",
            default_value_t = 1.0,
            allow_negative_numbers = true
        )]
        timeout: f64,
    },
    /// Jog one output of one unit for a moment (a valve pulse, one brake line, a burst of
    /// stepper pulses), then write the safe image. Moves hardware: needs
    /// --i-am-at-the-vehicle. Refused while a controller drives (its heartbeat moves).
    #[command(after_help = "\
What it does: watches the output image's heartbeat for 2 × io.plc.watchdog_timeout_s (at
least 0.5 s); if it moves, another master (a running `sdu run`) writes the image and the jog
is refused (exit 2). Otherwise it writes the whole output image every 10 ms (at most half the watchdog
time) with the heartbeat advanced, so that the PLC's watchdog does not zero the outputs:
every unit holds the safe outputs (throttle 0, brake HIGH, e-lock off, valves closed, no
pulses, stepper driver enabled) except the forced line of --unit. At the end (and on
SIGINT/SIGTERM, after a failed write, or when the heartbeat it reads before each frame is
not its own: another master started) it writes the safe image twice. If the process dies,
the PLC's watchdog zeroes the outputs within io.plc.watchdog_timeout_s.

  a line:    --output fill_valve|vent_valve|brake_low|brake_high|e_lock|stepper_enable|motor_reverse
             --for S (0, 60], --state on|off (default on; the line's safe state is refused:
             brake_high is on and stepper_enable is on in the safe image, force them off)
  a burst:   --output stepper --pulses N (1..65535) --rate R (1..65535 steps/s) [--closing];
             the burst goes out in the first frame (the PLC queues it on the new heartbeat),
             the heartbeat keeps moving while it can run (N / min(R, the PLC's start/stop
             rate) + the watchdog time; at most 60 s)
  throttle:  refused: a throttle voltage turns the wheel (drive with sdu run --commands)

Safety: the Modbus link is not authenticated (nor is the PLC's MB_SERVER): whoever reaches
the port can write the image. Keep the link on loopback or a closed plant network. This
command asks for --i-am-at-the-vehicle: run it only where you see the unit, with the vehicle
secured (a released brake lets it roll).

Exit codes: 0 forced and the safe image written; 1 the link failed, or another master started
writing, while forcing (the message says whether the safe image went out); 2 bad input (a flag, the map, nothing listening, a
controller running); 130 interrupted (the safe image written).

Examples:
  sdu io force --io modbus://192.168.0.10:502 --unit fl --output fill_valve --for 0.2 --i-am-at-the-vehicle
  sdu io force --io modbus://192.168.0.10:502 --unit rr --output brake_high --state off --for 1 --i-am-at-the-vehicle
  sdu io force --io modbus://192.168.0.10:502 --unit fr --output stepper --pulses 200 --rate 400 --closing --i-am-at-the-vehicle")]
    Force(ForceArgs),
    /// Write the PLC-side source that matches the map: DIR/SDU_IO.db (a data block in the
    /// TIA Portal external-source format, one member per register at byte offset 2 × its
    /// register) and DIR/SDU_Link.scl (an SCL example: the heartbeat watchdog, the heartbeat
    /// echo, the pulse queue).
    #[command(after_help = "\
The data block has standard access (MB_SERVER's MB_HOLD_REG needs absolute offsets): holding
register n is DBW 2n, gaps are reserved words, and a packed word lists its bits in the
member's comment. The SCL is an example to adapt (the hardware outputs and the pulse-train
axes are the plant's). Neither is compiled here (no TIA Portal): import them with External
source files > Generate blocks from source. A byte-swapped map (io.map.byte_order = swapped)
has no data block and is refused. Existing files of those two names are replaced.

Exit codes: 0 written; 1 a write failed; 2 bad input (the map, --out).

Examples:
  sdu io plc-source --out plc/
  sdu io plc-source --out plc/ --set io.map.outputs_start=100")]
    PlcSource {
        /// The directory to write SDU_IO.db and SDU_Link.scl into (created if missing).
        #[arg(long, value_name = "DIR")]
        out: std::path::PathBuf,
    },
}

/// The unit to force.
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
#[value(rename_all = "lower")]
pub enum UnitName {
    /// Front left.
    Fl,
    /// Front right.
    Fr,
    /// Rear left.
    Rl,
    /// Rear right.
    Rr,
}

/// The output to force (the map's point names).
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
#[value(rename_all = "snake_case")]
pub enum ForceOutput {
    /// Fill valve.
    FillValve,
    /// Vent valve.
    VentValve,
    /// VEC200 brake LOW.
    BrakeLow,
    /// VEC200 brake HIGH (on in the safe image: force it off).
    BrakeHigh,
    /// VEC200 e-lock.
    ELock,
    /// Stepper driver enable (on in the safe image: force it off).
    StepperEnable,
    /// Motor direction reverse.
    MotorReverse,
    /// A burst of stepper pulses (--pulses, --rate, --closing).
    Stepper,
    /// Refused: a throttle voltage moves the vehicle.
    Throttle,
}

/// A line's forced state.
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum OnOff {
    /// Energised / set.
    On,
    /// De-energised / clear.
    Off,
}

/// `sdu io force`.
#[derive(clap::Args, Debug)]
pub struct ForceArgs {
    /// The PLC: modbus://HOST:PORT.
    #[arg(long, value_name = "URL", value_parser = parse_modbus_url)]
    pub io: ModbusUrl,
    /// The unit.
    #[arg(long, value_enum, ignore_case = true)]
    pub unit: UnitName,
    /// The output (the map's point name).
    #[arg(long, value_enum)]
    pub output: ForceOutput,
    /// How long to hold a line \[s\]: (0, 60] (a trailing `s` is allowed: 0.2s).
    #[arg(long = "for", value_name = "S", value_parser = parse_seconds, allow_negative_numbers = true)]
    pub for_s: Option<f64>,
    /// The line's state while forced (default on).
    #[arg(long, value_enum)]
    pub state: Option<OnOff>,
    /// Stepper pulses of the burst (with --output stepper).
    #[arg(long, value_name = "N")]
    pub pulses: Option<u16>,
    /// Pulse rate of the burst [steps/s] (with --output stepper).
    #[arg(long, value_name = "R")]
    pub rate: Option<u16>,
    /// The burst goes in the closing (firmer) direction (with --output stepper).
    #[arg(long)]
    pub closing: bool,
    /// Confirm that you are at the vehicle, it is secured, and the hardware may move.
    #[arg(long)]
    pub i_am_at_the_vehicle: bool,
    /// The connect and each request fail after this long \[s\]: (0, 60].
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub timeout: f64,
}

/// Seconds, with an optional `s`: `0.2`, `0.2s` (the range is checked by the command, which
/// names the flag and the bounds).
fn parse_seconds(s: &str) -> Result<f64, String> {
    let t = s.trim();
    let t = t.strip_suffix('s').unwrap_or(t);
    t.trim()
        .parse::<f64>()
        .map_err(|_| format!("`{s}` is not a number of seconds (e.g. 0.2 or 0.2s)"))
}

const HEADERS: [&str; 8] = [
    "point", "channel", "dir", "register", "words", "type", "encoding", "meaning",
];

fn row(map: &sdu_io::RegisterMap, p: &Point) -> [String; 8] {
    [
        p.label(),
        p.channel.map_or("-".into(), |c| c.name().to_string()),
        match p.direction {
            Direction::Input => "in",
            Direction::Output => "out",
        }
        .into(),
        p.address.to_string(),
        p.format.registers().to_string(),
        p.format.plc_type().into(),
        map.encoding(p),
        p.meaning.into(),
    ]
}

fn text(rows: &[[String; 8]]) -> String {
    let mut w = HEADERS.map(|h| h.chars().count());
    for r in rows {
        for (i, c) in r.iter().enumerate() {
            w[i] = w[i].max(c.chars().count());
        }
    }
    let line = |cells: &[String]| {
        let mut s = String::new();
        for (i, c) in cells.iter().enumerate() {
            if i + 1 == cells.len() {
                s.push_str(c);
            } else {
                s.push_str(&format!("{c:<width$}  ", width = w[i]));
            }
        }
        s.trim_end().to_string() + "\n"
    };
    let mut s = line(&HEADERS.map(String::from));
    for r in rows {
        s.push_str(&line(r));
    }
    s
}

fn markdown(rows: &[[String; 8]]) -> String {
    let mut s = format!("| {} |\n|{}\n", HEADERS.join(" | "), "---|".repeat(8));
    for r in rows {
        s.push_str(&format!("| {} |\n", r.join(" | ")));
    }
    s
}

fn csv(rows: &[[String; 8]]) -> Result<String, Failure> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(HEADERS).map_err(Failure::run)?;
    for r in rows {
        w.write_record(r).map_err(Failure::run)?;
    }
    let bytes = w.into_inner().map_err(|e| Failure::run(e.into_error()))?;
    String::from_utf8(bytes).map_err(Failure::run)
}

pub fn run(g: &GlobalOpts, cmd: &IoCmd) -> Result<(), Failure> {
    match cmd {
        IoCmd::Map { format } => map(g, *format),
        IoCmd::Read {
            io,
            format,
            timeout,
        } => read(g, io, *format, *timeout),
        IoCmd::Force(a) => force(g, a),
        IoCmd::PlcSource { out } => plc_source(g, out),
    }
}

/// `--timeout`: (0, 60] s.
fn check_timeout(t: f64) -> Result<Duration, Failure> {
    if !(t.is_finite() && t > 0.0 && t <= MAX_TIMEOUT_S) {
        return Err(Failure::input(anyhow::anyhow!(
            "--timeout {t}: allowed (0, 60] s (a commissioning request's timeout; the control loop's is io.modbus.timeout_s)"
        )));
    }
    Ok(Duration::from_secs_f64(t))
}

/// The longest `--timeout`.
const MAX_TIMEOUT_S: f64 = 60.0;

fn connect(
    cfg: &sdu_config::Config,
    url: &ModbusUrl,
    timeout: Duration,
) -> Result<RegisterClient, Failure> {
    RegisterClient::connect(url.value, cfg.io().modbus.unit_id, timeout)
        .map_err(|e| Failure::input(anyhow::anyhow!("--io {url}: {e}")))
}

fn on(b: bool) -> &'static str {
    if b { "ON" } else { "off" }
}

fn outputs_json(o: &UnitOutputs, name: &str) -> serde_json::Value {
    serde_json::json!({
        "unit": name,
        "throttle_v": o.throttle_v,
        "stepper_pulses": o.stepper_pulses,
        "stepper_rate_steps_per_s": o.stepper_rate_steps_per_s,
        "stepper_closing": o.stepper_closing,
        "stepper_enable": o.stepper_enable,
        "fill_valve": o.fill_valve,
        "vent_valve": o.vent_valve,
        "motor_reverse": o.motor_reverse,
        "brake_low": o.brake_low,
        "brake_high": o.brake_high,
        "e_lock": o.e_lock,
    })
}

fn read(g: &GlobalOpts, url: &ModbusUrl, format: MapFormat, timeout: f64) -> Result<(), Failure> {
    if matches!(format, MapFormat::Csv | MapFormat::Markdown) {
        return Err(Failure::input(anyhow::anyhow!(
            "--format {}: `sdu io read` prints one decoded image, as text or json; a table of points is the map's (`sdu io map --format {0}`)",
            format
                .to_possible_value()
                .map_or("?".into(), |v| v.get_name().to_string())
        )));
    }
    let timeout = check_timeout(timeout)?;
    let cfg = load_config(g)?;
    let map = cfg.io().map;
    let accel = cfg.params().control.accel.fitted;
    let mut client = connect(&cfg, url, timeout)?;
    let snap = sdu_io::commission::snapshot(&mut client, &map, accel)
        .map_err(|e| Failure::run(anyhow::anyhow!("--io {url}: the read failed: {e}")))?;
    let inputs = snap.inputs;
    let out = match format {
        MapFormat::Json => {
            let units: Vec<serde_json::Value> = inputs
                .units
                .iter()
                .zip(sdu_io::map::UNIT_NAMES)
                .map(|(u, name)| {
                    serde_json::json!({
                        "unit": name,
                        "pot_v": u.pot_v,
                        "accel_v": u.accel_v,
                        "hall_count": u.hall_count,
                        "stepper_monitor": u.stepper_monitor,
                        "stepper_alarm": u.stepper_alarm,
                        "motor_fault_led": u.motor_fault_led,
                        "io_errors": u.io_errors.iter().map(|c| c.name()).collect::<Vec<_>>(),
                    })
                })
                .collect();
            let outputs: Vec<serde_json::Value> = snap
                .outputs
                .iter()
                .zip(sdu_io::map::UNIT_NAMES)
                .map(|(o, name)| outputs_json(o, name))
                .collect();
            serde_json::to_string_pretty(&serde_json::json!({
                "units": units,
                "panel": inputs.panel,
                "plc": inputs.plc,
                "outputs": { "heartbeat": snap.heartbeat, "units": outputs },
            }))
            .map_err(Failure::run)?
                + "\n"
        }
        _ => {
            let mut s = format!(
                "inputs (PLC → controller)\npanel: e-stop chain {}, start {}, stop {}, reset {}; PLC: watchdog {}, heartbeat echo {}\n",
                if inputs.panel.estop_open {
                    "OPEN"
                } else {
                    "closed"
                },
                inputs.panel.start,
                inputs.panel.stop,
                inputs.panel.reset,
                if inputs.plc.watchdog_tripped {
                    "TRIPPED"
                } else {
                    "ok"
                },
                inputs.plc.heartbeat_echo
            );
            for (u, name) in inputs.units.iter().zip(sdu_io::map::UNIT_NAMES) {
                let errs: Vec<&str> = u.io_errors.iter().map(|c| c.name()).collect();
                s.push_str(&format!(
                    "{name}: pot {:.4} V, accel {}, hall {}, stepper monitor {}, alarm {}, VEC200 LED {}{}\n",
                    u.pot_v,
                    u.accel_v.map_or("not fitted".to_string(), |v| format!("{v:.4} V")),
                    u.hall_count,
                    u.stepper_monitor,
                    u.stepper_alarm,
                    u.motor_fault_led,
                    if errs.is_empty() {
                        String::new()
                    } else {
                        format!("; failed: {}", errs.join(", "))
                    }
                ));
            }
            s.push_str(&format!(
                "outputs (controller → PLC, as last written)\nheartbeat {}\n",
                snap.heartbeat
            ));
            for (o, name) in snap.outputs.iter().zip(sdu_io::map::UNIT_NAMES) {
                s.push_str(&format!(
                    "{name}: throttle {:.4} V, stepper {} pulses at {} steps/s {}, driver {}, fill valve {}, vent valve {}, motor reverse {}, brake low {}, brake high {}, e-lock {}\n",
                    o.throttle_v,
                    o.stepper_pulses,
                    sdu_params::Num(o.stepper_rate_steps_per_s),
                    if o.stepper_closing { "closing" } else { "opening" },
                    on(o.stepper_enable),
                    on(o.fill_valve),
                    on(o.vent_valve),
                    on(o.motor_reverse),
                    on(o.brake_low),
                    on(o.brake_high),
                    on(o.e_lock),
                ));
            }
            s
        }
    };
    stdout(&out)
}

/// A flag given with an output it does not apply to.
fn not_with(flag: &str, output: &str, why: &str) -> Failure {
    Failure::input(anyhow::anyhow!(
        "{flag} does not apply to --output {output}: {why}"
    ))
}

fn line_of(o: ForceOutput) -> Option<Line> {
    Some(match o {
        ForceOutput::FillValve => Line::FillValve,
        ForceOutput::VentValve => Line::VentValve,
        ForceOutput::BrakeLow => Line::BrakeLow,
        ForceOutput::BrakeHigh => Line::BrakeHigh,
        ForceOutput::ELock => Line::ELock,
        ForceOutput::StepperEnable => Line::StepperEnable,
        ForceOutput::MotorReverse => Line::MotorReverse,
        ForceOutput::Stepper | ForceOutput::Throttle => return None,
    })
}

/// The jog the flags ask for, checked (bad input names the flag).
fn jog_of(a: &ForceArgs, plc: &sdu_io::PlcParams) -> Result<(Jog, Duration), Failure> {
    let name = a
        .output
        .to_possible_value()
        .map_or("?".to_string(), |v| v.get_name().to_string());
    let jog = match (a.output, line_of(a.output)) {
        (ForceOutput::Throttle, _) => {
            return Err(Failure::input(anyhow::anyhow!(
                "--output throttle: a throttle voltage turns the wheel, and sdu io force does not move the vehicle; drive with `sdu run --commands` (allowed: fill_valve, vent_valve, brake_low, brake_high, e_lock, stepper_enable, motor_reverse, stepper)"
            )));
        }
        (_, Some(line)) => {
            for (given, flag) in [
                (a.pulses.is_some(), "--pulses"),
                (a.rate.is_some(), "--rate"),
                (a.closing, "--closing"),
            ] {
                if given {
                    return Err(not_with(flag, &name, "it is a burst's (--output stepper)"));
                }
            }
            let Some(duration_s) = a.for_s else {
                return Err(Failure::input(anyhow::anyhow!(
                    "--output {name} needs --for S: how long to hold the line, (0, 60] s"
                )));
            };
            Jog::Line {
                line,
                on: a.state != Some(OnOff::Off),
                duration_s,
            }
        }
        (_, None) => {
            if a.for_s.is_some() {
                return Err(not_with(
                    "--for",
                    &name,
                    "a burst lasts as long as its pulses take (--pulses, --rate)",
                ));
            }
            if a.state.is_some() {
                return Err(not_with("--state", &name, "it is a line's (on/off)"));
            }
            let (Some(pulses), Some(rate)) = (a.pulses, a.rate) else {
                return Err(Failure::input(anyhow::anyhow!(
                    "--output stepper needs --pulses N (1..65535) and --rate R (1..65535 steps/s)"
                )));
            };
            Jog::Pulses {
                pulses,
                rate_steps_per_s: rate,
                closing: a.closing,
            }
        }
    };
    let hold = jog.check(plc).map_err(|e| {
        let flag = match &e {
            JogError::Duration(v) => {
                return Failure::input(anyhow::anyhow!(
                    "--for {}: allowed (0, 60] s",
                    sdu_params::Num(*v)
                ));
            }
            JogError::NoChange { on, .. } => format!(
                "--state {}{}",
                if *on { "on" } else { "off" },
                if a.state.is_none() {
                    " (the default)"
                } else {
                    ""
                }
            ),
            JogError::EmptyBurst { .. } | JogError::BurstTooLong { .. } => format!(
                "--pulses {} --rate {}",
                a.pulses.unwrap_or(0),
                a.rate.unwrap_or(0)
            ),
        };
        Failure::input(anyhow::anyhow!("{flag}: {e}"))
    })?;
    Ok((jog, hold))
}

fn force(g: &GlobalOpts, a: &ForceArgs) -> Result<(), Failure> {
    if !a.i_am_at_the_vehicle {
        return Err(Failure::input(anyhow::anyhow!(
            "sdu io force moves hardware (valves, brakes, the stepper): pass --i-am-at-the-vehicle to confirm that you see the unit and the vehicle is secured (the Modbus link is not authenticated; nothing else stops a jog)"
        )));
    }
    let timeout = check_timeout(a.timeout)?;
    let cfg = load_config(g)?;
    let io = *cfg.io();
    let (jog, hold) = jog_of(a, &io.plc)?;
    let unit = a.unit as usize;
    let label = format!(
        "{}.{}",
        sdu_io::map::UNIT_NAMES[unit],
        a.output
            .to_possible_value()
            .map_or("?".to_string(), |v| v.get_name().to_string())
    );
    let stop = Arc::new(AtomicBool::new(false));
    sdu_runtime::stop_on_signals(&stop).map_err(Failure::run)?;
    let mut client = connect(&cfg, &a.io, timeout)?;
    let wait = sdu_io::commission::idle_wait(&io.plc);
    let hb =
        sdu_io::commission::idle_heartbeat(&mut client, &io.map, wait).map_err(|e| match e {
            ForceError::ControllerRunning { .. } => {
                Failure::input(anyhow::anyhow!("--io {}: {e}", a.io))
            }
            _ => Failure::run(anyhow::anyhow!("--io {}: {e}", a.io)),
        })?;
    let frame = sdu_io::commission::frame_period(&io.plc);
    let r = sdu_io::commission::force(&mut client, &io.map, unit, &jog, hold, frame, hb, &stop)
        .map_err(|e| Failure::run(anyhow::anyhow!("--io {}: {label}: {e}", a.io)))?;
    let what = match jog {
        Jog::Line { on, .. } if r.stopped => format!(
            "{label} forced {} for about {} s of the {} s asked (stopped early)",
            if on { "on" } else { "off" },
            sdu_params::Num(r.frames as f64 * frame.as_secs_f64()),
            sdu_params::Num(hold.as_secs_f64())
        ),
        Jog::Line { on, .. } => format!(
            "{label} forced {} for {} s",
            if on { "on" } else { "off" },
            sdu_params::Num(hold.as_secs_f64())
        ),
        Jog::Pulses {
            pulses,
            rate_steps_per_s,
            closing,
        } => format!(
            "{label}: {pulses} pulses at {rate_steps_per_s} steps/s {} sent, the heartbeat kept for {:.3} s",
            if closing { "closing" } else { "opening" },
            hold.as_secs_f64()
        ),
    };
    let msg = format!(
        "{what}: {} frame(s), heartbeat {}..{}; then the safe image (throttle 0, brake HIGH, e-lock off, valves closed, no pulses)\n",
        r.frames, r.first_heartbeat, r.last_heartbeat
    );
    if r.stopped {
        eprint!("{msg}");
        return Err(Failure::interrupted(anyhow::anyhow!(
            "interrupted: the jog ended early and the safe image was written"
        )));
    }
    stdout(&msg)
}

fn plc_source(g: &GlobalOpts, out: &std::path::Path) -> Result<(), Failure> {
    let cfg = load_config(g)?;
    let io = cfg.io();
    let src = sdu_io::plc_source::generate(&io.map, &io.plc)
        .map_err(|e| Failure::input(anyhow::anyhow!("{e}")))?;
    crate::output::check_outputs(g, &[("--out", Some(out), crate::output::OutKind::Dir)], &[])?;
    let files = [
        (
            out.join(format!("{}.db", sdu_io::plc_source::DB_NAME)),
            &src.db,
        ),
        (
            out.join(format!("{}.scl", sdu_io::plc_source::FB_NAME)),
            &src.scl,
        ),
    ];
    for (path, _) in &files {
        if let Some(e) = sdu_files::not_replaceable(path) {
            return Err(Failure::input(anyhow::anyhow!(
                "--out {}: {}: {e}",
                out.display(),
                path.display()
            )));
        }
    }
    crate::output::ensure_dir(out).map_err(Failure::run)?;
    // The data block and the SCL belong together: both written, or neither.
    let both: Vec<(&std::path::Path, &[u8])> = files
        .iter()
        .map(|(p, t)| (p.as_path(), t.as_bytes()))
        .collect();
    crate::output::write_all_atomic(&both).map_err(Failure::run)?;
    let said: String = files
        .iter()
        .map(|(p, _)| format!("wrote {}\n", p.display()))
        .collect();
    stdout(&said)
}

fn map(g: &GlobalOpts, format: MapFormat) -> Result<(), Failure> {
    let cfg = load_config(g)?;
    let map = &cfg.io().map;
    let points = map.points();
    let rows: Vec<[String; 8]> = points.iter().map(|p| row(map, p)).collect();
    let (inputs, outputs) = map.images();
    let requests = |count: u32, max: u16| count.div_ceil(u32::from(max));
    let summary = format!(
        "input image: registers {}..{} ({} words, {} read request(s)); output image: registers {}..{} ({} words, {} write request(s)); word order {}, byte order {}; Modbus unit id {}, timeout {} s\n",
        inputs.start,
        u32::from(inputs.start) + inputs.count,
        inputs.count,
        requests(inputs.count, sdu_io::map::MAX_READ_REGISTERS),
        outputs.start,
        u32::from(outputs.start) + outputs.count,
        outputs.count,
        requests(outputs.count, sdu_io::map::MAX_WRITE_REGISTERS),
        map.word_order.name(),
        map.byte_order.name(),
        cfg.io().modbus.unit_id,
        sdu_params::Num(cfg.io().modbus.timeout_s),
    );
    let out = match format {
        MapFormat::Text => format!("{summary}\n{}", text(&rows)),
        MapFormat::Markdown => format!("{summary}\n{}", markdown(&rows)),
        MapFormat::Csv => csv(&rows)?,
        MapFormat::Json => {
            let v = serde_json::json!({
                "inputs": inputs,
                "outputs": outputs,
                "word_order": map.word_order,
                "byte_order": map.byte_order,
                "modbus": cfg.io().modbus,
                "points": points,
            });
            serde_json::to_string_pretty(&v).map_err(Failure::run)? + "\n"
        }
    };
    stdout(&out)
}
