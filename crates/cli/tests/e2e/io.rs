//! `sdu io map`: the register map as the PLC programmer reads it, in every format, moved by
//! the configuration, refused when it cannot work, and quiet on a closed pipe.

use crate::common::{bad_input, sdu};
use std::collections::HashSet;
use std::io::Read;
use std::process::{Command, Stdio};

fn csv_rows(args: &[&str]) -> Vec<csv::StringRecord> {
    let r = sdu(args);
    r.expect_code(0);
    let mut rd = csv::Reader::from_reader(r.stdout.as_bytes());
    let headers = rd.headers().expect("header").clone();
    assert_eq!(&headers[0], "point");
    assert_eq!(&headers[3], "register");
    rd.records().map(|r| r.expect("row")).collect()
}

fn register(rows: &[csv::StringRecord], point: &str) -> u32 {
    let row = rows
        .iter()
        .find(|r| &r[0] == point)
        .unwrap_or_else(|| panic!("no point {point}"));
    row[3].parse().expect("register number")
}

#[test]
fn every_channel_of_every_unit_has_one_place_and_the_configuration_moves_it() {
    let rows = csv_rows(&["io", "map", "--format", "csv"]);
    // 7 vehicle points; per unit one point per channel (the thesis unit's 16: 3 words + 3
    // status bits, 3 words + 8 bits, the pulse channel's rate a second word) and its
    // diagnostics word(s).
    let per_unit = sdu_hal::Channel::COUNT + 1 + usize::from(sdu_io::map::DIAGNOSTIC_WORDS);
    assert_eq!(rows.len(), 7 + 4 * per_unit);
    for (u, unit) in ["fl", "fr", "rl", "rr"].iter().enumerate() {
        assert_eq!(register(&rows, &format!("{unit}.pot")), 4 + 8 * u as u32);
        assert_eq!(
            register(&rows, &format!("{unit}.throttle")),
            42 + 4 * u as u32
        );
    }
    // No two points share a register and bit (a word's bits apart).
    let mut seen = HashSet::new();
    for r in &rows {
        let key = (r[3].to_string(), r[6].to_string(), r[2].to_string());
        assert!(
            seen.insert(key),
            "two points at register {} {}",
            &r[3],
            &r[6]
        );
    }
    let moved = csv_rows(&[
        "io",
        "map",
        "--format",
        "csv",
        "--set",
        "io.map.unit_inputs_stride=10",
    ]);
    assert_eq!(register(&moved, "rr.pot"), 4 + 3 * 10);
    // The same map in JSON and as text.
    let j = sdu(&["io", "map", "--format", "json"]).json();
    assert_eq!(j["inputs"]["count"], 34);
    assert_eq!(j["points"].as_array().map(Vec::len), Some(rows.len()));
    sdu(&["io", "map"]).expect_code(0).stdout_has(&[
        "input image: registers 0..34",
        "rr.e_lock",
        "DINT",
    ]);
    sdu(&["io", "map", "--format", "markdown"])
        .expect_code(0)
        .stdout_has(&[
            "| point | channel |",
            "| fl.hall | hall | in | 6 | 2 | DINT |",
        ]);
}

#[test]
fn a_map_that_cannot_work_is_refused_naming_the_key() {
    bad_input(
        &["io", "map", "--set", "io.map.bits.e_lock=6"],
        &["io.map.bits.e_lock", "fl.brake_high and fl.e_lock", "bit 6"],
    );
    bad_input(
        &["io", "map", "--set", "io.map.outputs_start=10"],
        &["io.map.outputs_start", "register map cannot work"],
    );
    bad_input(
        &["io", "map", "--set", "io.map.bits.e_lock=16"],
        &["io.map.bits.e_lock", "15"],
    );
}

#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_sdu"))
        .args(["io", "map", "--format", "csv"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start");
    // Hang up before the program writes (it takes milliseconds to start): its first write
    // meets a closed pipe, as behind `| head` once head has exited.
    drop(child.stdout.take());
    let status = child.wait().expect("exit");
    let mut err = String::new();
    child
        .stderr
        .take()
        .expect("stderr")
        .read_to_string(&mut err)
        .expect("stderr");
    assert!(!err.contains("panicked"), "{err}");
    assert!(status.code() == Some(0), "{status:?}: {err}");
}

#[test]
fn the_documented_default_map_is_the_one_sdu_prints() {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/io.md"))
        .expect("docs/io.md");
    let r = sdu(&["io", "map", "--format", "markdown"]);
    r.expect_code(0);
    assert!(
        doc.contains(&r.stdout),
        "docs/io.md does not hold the current `sdu io map --format markdown` output; paste it again"
    );
}
