//! `sdu io map`: the PLC register map of the effective configuration (`io.*`), point by
//! point, as the PLC programmer needs it.

use crate::output::stdout;
use crate::{Failure, GlobalOpts, load_config};
use clap::{Subcommand, ValueEnum};
use sdu_io::{Direction, Point};
use sdu_params::Choice;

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
    /// Read the PLC's input image once and print it decoded by the map: each unit's
    /// frame, the panel word, the PLC's state (commissioning: is every wire where the map
    /// says?). Writes nothing. A failed read exits 1 with the link's error.
    #[command(after_help = "Examples:
  sdu io read --io modbus://192.168.0.10:502
  sdu io read --io modbus://127.0.0.1:5020 --format json")]
    Read {
        /// The PLC: modbus://HOST:PORT.
        #[arg(long, value_name = "URL")]
        io: String,
        /// Output format (text or JSON).
        #[arg(long, value_enum, default_value_t = MapFormat::Text)]
        format: MapFormat,
    },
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
        IoCmd::Read { io, format } => read(g, io, *format),
    }
}

fn read(g: &GlobalOpts, url: &str, format: MapFormat) -> Result<(), Failure> {
    let cfg = load_config(g)?;
    let addr = crate::args::parse_modbus_url(url)?;
    let io = *cfg.io();
    let accel = cfg.params().control.accel.fitted;
    let mut link = sdu_io::ModbusUnitIo::connect(addr, io.modbus, io.map, accel)
        .map_err(|e| Failure::input(anyhow::anyhow!("--io {url}: {e}")))?;
    let inputs = *link.read_all();
    if link.stats().failures > 0 {
        return Err(Failure::run(anyhow::anyhow!(
            "--io {url}: the read failed: {}",
            link.last_error().unwrap_or("unknown")
        )));
    }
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
            serde_json::to_string_pretty(&serde_json::json!({
                "units": units,
                "panel": inputs.panel,
                "plc": inputs.plc,
            }))
            .map_err(Failure::run)?
                + "\n"
        }
        _ => {
            let mut s = format!(
                "panel: e-stop chain {}, start {}, stop {}, reset {}; PLC: watchdog {}, heartbeat echo {}\n",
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
            s
        }
    };
    stdout(&out)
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
