//! `sdu io map`: the PLC register map of the effective configuration (`io.*`), point by
//! point, as the PLC programmer needs it.

use crate::output::stdout;
use crate::{Failure, GlobalOpts, load_config};
use clap::{Subcommand, ValueEnum};
use sdu_io::{Direction, Point};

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
}

const HEADERS: [&str; 8] = [
    "point", "channel", "dir", "register", "words", "type", "encoding", "meaning",
];

fn row(p: &Point) -> [String; 8] {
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
        p.format.to_string(),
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
    let cfg = load_config(g)?;
    let IoCmd::Map { format } = cmd;
    let map = &cfg.io().map;
    let points = map.points();
    let rows: Vec<[String; 8]> = points.iter().map(row).collect();
    let (inputs, outputs) = map.images();
    let requests = |count: u32, max: u16| count.div_ceil(u32::from(max));
    let summary = format!(
        "input image: registers {}..{} ({} words, {} read request(s)); output image: registers {}..{} ({} words, {} write request(s)); Modbus unit id {}, timeout {} s\n",
        inputs.start,
        u32::from(inputs.start) + inputs.count,
        inputs.count,
        requests(inputs.count, sdu_io::map::MAX_READ_REGISTERS),
        outputs.start,
        u32::from(outputs.start) + outputs.count,
        outputs.count,
        requests(outputs.count, sdu_io::map::MAX_WRITE_REGISTERS),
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
                "modbus": cfg.io().modbus,
                "points": points,
            });
            serde_json::to_string_pretty(&v).map_err(Failure::run)? + "\n"
        }
    };
    stdout(&out)
}
