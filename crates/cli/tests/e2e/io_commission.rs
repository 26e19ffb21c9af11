//! Commissioning end to end: `sdu io read` (both images, its own timeout), `sdu io force`
//! (a jog's frames as the PLC receives them, the refusal while a controller's heartbeat
//! moves, the safe image after), `sdu io plc-source` (the data block parsed back against the
//! map), and their bad input. The PLC is the in-process stand-in (`sdu_io::server`) with a
//! plain register bank that keeps every write: the checks are on what was written, never
//! on how long it took.

use crate::common::{TempDir, bad_input, sdu};
use sdu_hal::UnitOutputs;
use sdu_io::server::{Background, RegisterBank};
use sdu_io::{Inputs, IoParams, PanelInputs, PlcState};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

fn defaults() -> IoParams {
    *sdu_config::Config::thesis_default().expect("default").io()
}

fn serve() -> (Background, RegisterBank, String) {
    let bank = RegisterBank::default();
    let l = std::net::TcpListener::bind("127.0.0.1:0").expect("bind");
    let server = Background::start(l, bank.clone()).expect("serve");
    let url = format!("modbus://{}", server.addr());
    (server, bank, url)
}

/// Both images as a PLC and a controller left them, encoded by `io`'s map.
fn load(bank: &RegisterBank, io: &IoParams, hall: i32, outputs: &[UnitOutputs; 4], hb: u16) {
    let (ins, outs) = io.map.images();
    let mut inputs = Inputs {
        units: [sdu_hal::UnitInputs::at_rest(2.5); 4],
        panel: PanelInputs::default(),
        plc: PlcState {
            watchdog_tripped: false,
            heartbeat_echo: hb,
        },
    };
    inputs.units[3].hall_count = hall;
    bank.with(|r| {
        let i = usize::from(ins.start);
        io.map
            .encode_inputs(ins.start, &mut r[i..i + ins.count as usize], &inputs);
        let o = usize::from(outs.start);
        io.map
            .encode_outputs(outs.start, &mut r[o..o + outs.count as usize], outputs, hb);
    });
}

#[test]
fn io_read_shows_the_inputs_and_the_outputs_as_written_in_text_and_json() {
    let (_server, bank, url) = serve();
    let io = defaults();
    let mut outs = [UnitOutputs::IMMEDIATE_STOP; 4];
    outs[1].vent_valve = true;
    outs[2].stepper_pulses = 12;
    outs[2].stepper_rate_steps_per_s = 300.0;
    load(&bank, &io, -70_000, &outs, 4242);
    let j = sdu(&["io", "read", "--io", &url, "--format", "json"]).json();
    assert_eq!(j["units"][3]["hall_count"], -70_000);
    assert_eq!(j["outputs"]["heartbeat"], 4242);
    assert_eq!(j["outputs"]["units"][1]["vent_valve"], true);
    assert_eq!(j["outputs"]["units"][0]["vent_valve"], false);
    assert_eq!(j["outputs"]["units"][2]["stepper_pulses"], 12);
    assert_eq!(j["outputs"]["units"][3]["brake_high"], true);
    let t = sdu(&["io", "read", "--io", &url, "--timeout", "2"]);
    t.expect_code(0).stdout_has(&[
        "inputs (PLC → controller)",
        "rr: pot 2.5000 V",
        "hall -70000",
        "outputs (controller → PLC, as last written)",
        "heartbeat 4242",
        "fr: throttle 0.0000 V",
        "vent valve ON",
        "rl: throttle 0.0000 V, stepper 12 pulses at 300 steps/s",
    ]);
    // A low-first map reads the same registers as another count: the key has its effect.
    let swapped = sdu(&[
        "io",
        "read",
        "--io",
        &url,
        "--format",
        "json",
        "--set",
        "io.map.word_order=low-first",
    ])
    .json();
    let raw = (-70_000i32) as u32;
    let other = raw.rotate_right(16) as i32; // the two words exchanged
    assert_eq!(swapped["units"][3]["hall_count"], other);
}

#[test]
fn io_force_pulses_a_valve_with_the_heartbeat_moving_then_writes_the_safe_image() {
    let (_server, bank, url) = serve();
    let io = defaults();
    load(&bank, &io, 0, &[UnitOutputs::OFF; 4], 500);
    bank.log_writes(true);
    let r = sdu(&[
        "io",
        "force",
        "--io",
        &url,
        "--unit",
        "FL",
        "--output",
        "fill_valve",
        "--for",
        "0.2s",
        "--i-am-at-the-vehicle",
    ]);
    r.expect_code(0)
        .stdout_has(&["fl.fill_valve forced on for 0.2 s", "then the safe image"]);
    let (_, span) = io.map.images();
    let frames: Vec<_> = bank
        .take_writes()
        .into_iter()
        .filter(|(s, w)| *s == span.start && w.len() == span.count as usize)
        .map(|(s, w)| io.map.decode_outputs(s, &w))
        .collect();
    assert!(frames.len() >= 3, "{} frames", frames.len());
    for (k, (_, hb)) in frames.iter().enumerate() {
        assert_eq!(*hb, 501 + k as u16, "the heartbeat +1 every frame");
    }
    let (last, _) = frames.last().expect("frames");
    assert_eq!(
        *last,
        [UnitOutputs::IMMEDIATE_STOP; 4],
        "the safe image last"
    );
    let forced: Vec<_> = frames.iter().filter(|(o, _)| o[0].fill_valve).collect();
    assert_eq!(
        forced.len(),
        frames.len() - 2,
        "forced, then two safe frames"
    );
    for (o, _) in &forced {
        assert!(!o[1].fill_valve && o[0].brake_high && !o[0].e_lock);
    }
    // The report's frame count is what the PLC received.
    assert!(
        r.stdout.contains(&format!("{} frame(s)", forced.len())),
        "{}",
        r.stdout
    );

    // A burst: the pulses once, in the first frame, closing.
    let r = sdu(&[
        "io",
        "force",
        "--io",
        &url,
        "--unit",
        "rr",
        "--output",
        "stepper",
        "--pulses",
        "25",
        "--rate",
        "500",
        "--closing",
        "--i-am-at-the-vehicle",
    ]);
    r.expect_code(0).stdout_has(&["rr.stepper: 25 pulses"]);
    let frames: Vec<_> = bank
        .take_writes()
        .into_iter()
        .filter(|(s, _)| *s == span.start)
        .map(|(s, w)| io.map.decode_outputs(s, &w).0)
        .collect();
    assert_eq!(frames[0][3].stepper_pulses, 25);
    assert!(frames[0][3].stepper_closing);
    let total: u32 = frames.iter().map(|o| u32::from(o[3].stepper_pulses)).sum();
    assert_eq!(total, 25, "one burst");
}

#[test]
fn io_force_is_refused_while_a_controller_drives() {
    let (_server, bank, url) = serve();
    let io = defaults();
    let at = usize::from(io.map.outputs_start + io.map.vehicle_outputs.heartbeat);
    let run = Arc::new(AtomicBool::new(true));
    let other = {
        let (bank, run) = (bank.clone(), run.clone());
        std::thread::spawn(move || {
            while run.load(Ordering::Relaxed) {
                bank.with(|r| r[at] = r[at].wrapping_add(1));
                std::thread::sleep(std::time::Duration::from_millis(2));
            }
        })
    };
    bank.log_writes(true);
    let r = bad_input(
        &[
            "io",
            "force",
            "--io",
            &url,
            "--unit",
            "fl",
            "--output",
            "vent_valve",
            "--for",
            "1",
            "--i-am-at-the-vehicle",
        ],
        &["a controller is running (heartbeat moving"],
    );
    run.store(false, Ordering::Relaxed);
    other.join().expect("thread");
    assert!(
        bank.take_writes().is_empty(),
        "nothing written: {}",
        r.stderr
    );
}

/// The members of a generated data block with their byte offsets, computed from the
/// declarations alone (standard access: Word/Int/UInt 2 bytes, DInt 4, Array[0..n] of Word).
fn db_members(db: &str) -> Vec<(String, String, u32, String)> {
    let body = db
        .split_once("STRUCT")
        .and_then(|(_, r)| r.split_once("END_STRUCT"))
        .expect("STRUCT")
        .0;
    let mut offset = 0;
    let mut out = Vec::new();
    for line in body.lines().map(str::trim).filter(|l| !l.is_empty()) {
        let (decl, comment) = line.split_once("//").unwrap_or((line, ""));
        let (name, ty) = decl.split_once(':').expect("name : type");
        let ty = ty.trim().trim_end_matches(';').trim().to_string();
        let size = match ty.as_str() {
            "Int" | "UInt" | "Word" => 2,
            "DInt" => 4,
            t => {
                let n: u32 = t
                    .strip_prefix("Array[0..")
                    .and_then(|r| r.strip_suffix("] of Word"))
                    .and_then(|n| n.parse().ok())
                    .unwrap_or_else(|| panic!("type {t}"));
                2 * (n + 1)
            }
        };
        out.push((name.trim().into(), ty, offset, comment.trim().into()));
        offset += size;
    }
    out
}

fn check_db_against_map(dir: &std::path::Path, set: &[&str]) {
    let db = std::fs::read_to_string(dir.join("SDU_IO.db")).expect("SDU_IO.db");
    let scl = std::fs::read_to_string(dir.join("SDU_Link.scl")).expect("SDU_Link.scl");
    assert!(db.contains("DATA_BLOCK \"SDU_IO\"") && db.contains("S7_Optimized_Access := 'FALSE'"));
    assert!(scl.contains("FUNCTION_BLOCK \"SDU_Link\"") && scl.contains("END_FUNCTION_BLOCK"));
    let members = db_members(&db);
    let mut args = vec!["io", "map", "--format", "json"];
    for s in set {
        args.extend(["--set", s]);
    }
    let map = sdu(&args).json();
    let points = map["points"].as_array().expect("points");
    for p in points {
        let label = match p["unit"].as_str() {
            Some(u) => format!("{u}.{}", p["name"].as_str().expect("name")),
            None => p["name"].as_str().expect("name").to_string(),
        };
        let register = p["address"].as_u64().expect("address") as u32;
        let m = members
            .iter()
            .find(|m| {
                m.3.split(" — ")
                    .next()
                    .unwrap_or("")
                    .split("; ")
                    .any(|q| q.split_once(" (").is_some_and(|(l, _)| l == label))
            })
            .unwrap_or_else(|| panic!("{label} is not in SDU_IO.db"));
        assert_eq!(m.2, 2 * register, "{label} at {m:?}");
    }
}

#[test]
fn io_plc_source_writes_a_data_block_that_matches_the_map_and_moves_with_it() {
    let d = TempDir::new("plc-source");
    let out = d.0.join("plc");
    let out_s = out.to_str().expect("utf-8 path");
    sdu(&["io", "plc-source", "--out", out_s])
        .expect_code(0)
        .stdout_has(&["SDU_IO.db", "SDU_Link.scl"]);
    check_db_against_map(&out, &[]);
    let db = std::fs::read_to_string(out.join("SDU_IO.db")).expect("db");
    assert!(db.contains("heartbeat : UInt;"), "{db}");
    let moved = d.0.join("moved");
    let moved_s = moved.to_str().expect("utf-8 path");
    let set = ["io.map.outputs_start=100", "io.plc.watchdog_timeout_s=0.08"];
    sdu(&[
        "io",
        "plc-source",
        "--out",
        moved_s,
        "--set",
        set[0],
        "--set",
        set[1],
    ])
    .expect_code(0);
    check_db_against_map(&moved, &set);
    let members = db_members(&std::fs::read_to_string(moved.join("SDU_IO.db")).expect("db"));
    let hb = members
        .iter()
        .find(|m| m.0 == "heartbeat")
        .expect("heartbeat");
    assert_eq!(hb.2, 200, "the output image moved to register 100 = DBW200");
    let scl = std::fs::read_to_string(moved.join("SDU_Link.scl")).expect("scl");
    assert!(
        scl.contains("PT := T#80MS"),
        "the watchdog time follows the key"
    );
}

#[test]
fn commissioning_bad_input_names_the_flag() {
    let d = TempDir::new("commission-bad");
    let file = d.file("afile", "x");
    let file_s = file.to_str().expect("utf-8 path");
    let url = "modbus://127.0.0.1:1";
    for (args, needles) in [
        (
            vec!["io", "read", "--io", url, "--timeout", "0"],
            vec!["--timeout 0", "(0, 60] s"],
        ),
        (
            vec!["io", "read", "--io", url, "--timeout", "nan"],
            vec!["--timeout NaN", "(0, 60] s"],
        ),
        (
            vec!["io", "read", "--io", url, "--timeout", "61"],
            vec!["--timeout 61", "(0, 60] s"],
        ),
        (
            vec!["io", "read", "--io", url, "--format", "csv"],
            vec!["--format csv", "text or json"],
        ),
        (
            vec!["io", "read", "--io", url, "--format", "markdown"],
            vec!["--format markdown", "text or json"],
        ),
        (
            vec![
                "io",
                "force",
                "--io",
                url,
                "--unit",
                "fl",
                "--output",
                "fill_valve",
                "--for",
                "1",
            ],
            vec!["--i-am-at-the-vehicle", "not authenticated"],
        ),
        (
            vec![
                "io",
                "force",
                "--io",
                url,
                "--unit",
                "fl",
                "--output",
                "throttle",
                "--for",
                "1",
                "--i-am-at-the-vehicle",
            ],
            vec!["--output throttle", "turns the wheel"],
        ),
        (
            vec![
                "io",
                "force",
                "--io",
                url,
                "--unit",
                "fl",
                "--output",
                "fill_valve",
                "--i-am-at-the-vehicle",
            ],
            vec!["--output fill_valve needs --for"],
        ),
        (
            vec![
                "io",
                "force",
                "--io",
                url,
                "--unit",
                "fl",
                "--output",
                "fill_valve",
                "--for",
                "0",
                "--i-am-at-the-vehicle",
            ],
            vec!["--for 0", "(0, 60] s"],
        ),
        (
            vec![
                "io",
                "force",
                "--io",
                url,
                "--unit",
                "fl",
                "--output",
                "fill_valve",
                "--for",
                "inf",
                "--i-am-at-the-vehicle",
            ],
            vec!["--for inf", "(0, 60] s"],
        ),
        (
            vec![
                "io",
                "force",
                "--io",
                url,
                "--unit",
                "fl",
                "--output",
                "fill_valve",
                "--for",
                "1x",
                "--i-am-at-the-vehicle",
            ],
            vec!["--for", "not a number of seconds"],
        ),
        (
            vec![
                "io",
                "force",
                "--io",
                url,
                "--unit",
                "fl",
                "--output",
                "brake_high",
                "--for",
                "1",
                "--i-am-at-the-vehicle",
            ],
            vec!["--state on", "already on in the safe image"],
        ),
        (
            vec![
                "io",
                "force",
                "--io",
                url,
                "--unit",
                "fl",
                "--output",
                "vent_valve",
                "--for",
                "1",
                "--pulses",
                "3",
                "--i-am-at-the-vehicle",
            ],
            vec!["--pulses does not apply to --output vent_valve"],
        ),
        (
            vec![
                "io",
                "force",
                "--io",
                url,
                "--unit",
                "fl",
                "--output",
                "stepper",
                "--pulses",
                "10",
                "--i-am-at-the-vehicle",
            ],
            vec!["--output stepper needs --pulses N", "--rate R"],
        ),
        (
            vec![
                "io",
                "force",
                "--io",
                url,
                "--unit",
                "fl",
                "--output",
                "stepper",
                "--pulses",
                "10",
                "--rate",
                "100",
                "--for",
                "1",
                "--i-am-at-the-vehicle",
            ],
            vec!["--for does not apply to --output stepper"],
        ),
        (
            vec![
                "io",
                "force",
                "--io",
                url,
                "--unit",
                "fl",
                "--output",
                "stepper",
                "--pulses",
                "0",
                "--rate",
                "100",
                "--i-am-at-the-vehicle",
            ],
            vec!["--pulses 0 --rate 100", "pulses >= 1"],
        ),
        (
            vec![
                "io",
                "force",
                "--io",
                url,
                "--unit",
                "fl",
                "--output",
                "stepper",
                "--pulses",
                "60000",
                "--rate",
                "100",
                "--i-am-at-the-vehicle",
            ],
            vec!["--pulses 60000 --rate 100", "at most 60 s"],
        ),
        (
            vec![
                "io",
                "force",
                "--io",
                url,
                "--unit",
                "fl",
                "--output",
                "stepper",
                "--pulses",
                "70000",
                "--rate",
                "100",
                "--i-am-at-the-vehicle",
            ],
            vec!["--pulses"],
        ),
        (
            vec![
                "io",
                "force",
                "--io",
                url,
                "--unit",
                "xx",
                "--output",
                "fill_valve",
                "--for",
                "1",
                "--i-am-at-the-vehicle",
            ],
            vec!["--unit", "fl, fr, rl, rr"],
        ),
        (
            vec![
                "io",
                "force",
                "--io",
                url,
                "--unit",
                "fl",
                "--output",
                "stepper_closing",
                "--for",
                "1",
                "--i-am-at-the-vehicle",
            ],
            vec!["--output", "fill_valve"],
        ),
        (
            vec!["io", "plc-source", "--out", file_s],
            vec!["--out", "not a directory"],
        ),
        (
            vec![
                "io",
                "plc-source",
                "--out",
                "x",
                "--set",
                "io.map.byte_order=swapped",
            ],
            vec!["io.map.byte_order = swapped", "high byte first"],
        ),
    ] {
        bad_input(&args, &needles);
    }
    // Nothing listening: the connect fails as bad input naming --io (after every flag passed).
    bad_input(
        &[
            "io",
            "force",
            "--io",
            url,
            "--unit",
            "fl",
            "--output",
            "fill_valve",
            "--for",
            "0.1",
            "--i-am-at-the-vehicle",
            "--timeout",
            "2",
        ],
        &["--io modbus://127.0.0.1:1"],
    );
    assert!(
        !std::path::Path::new("x").exists(),
        "nothing written before a refusal"
    );
}
