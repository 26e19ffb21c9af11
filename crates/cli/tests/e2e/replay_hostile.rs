//! `sdu replay` given recordings a hostile user (or a broken disk) might hand it — a
//! decompression bomb, impossible time steps, a missing tick, no tick, damaged record
//! headers — and recordings whose writer was stopped by a signal (`sdu sil --record`,
//! `sdu run --record`). A bad file is exit 2 naming the file and what is wrong, in one
//! bounded line, nothing on stdout, nothing written; never "the replay differs".
//!
//! The files are made here: a short run of the controller at rest recorded with its real
//! outputs (so the file as made replays with every output as recorded, and each case
//! differs from it by its one fault).

use crate::common::{TempDir, sdu};
use sdu_control::vehicle::{VehicleController, VehicleInputs};
use std::path::Path;

const TICKS: u64 = 40;
const MS: u64 = 1_000_000;

/// A recording of `TICKS` ticks of the controller at rest at 1 kHz; `edit` gives each
/// tick's recorded (number, deadline, time step), or none to leave it out. The controller
/// is stepped with the true time step whatever is recorded.
fn recording(edit: impl Fn(u64) -> Option<(u64, u64, f64)>) -> Vec<u8> {
    let cfg = sdu_config::Config::thesis_default().expect("default");
    let mut c = VehicleController::new(cfg.to_control().expect("controller")).expect("params");
    let mut buf = std::io::Cursor::new(Vec::new());
    let opts = sdu_record::RecorderOptions::starting_at(sdu_record::StartTime::EPOCH);
    let mut rec = sdu_record::Recorder::new(&mut buf, "made", &cfg.to_toml(false), "test", opts)
        .expect("recorder");
    let vi = VehicleInputs::at_rest(2.5);
    for k in 0..TICKS {
        let out = c.step(&vi, 1e-3);
        if let Some((tick, t_ns, dt)) = edit(k) {
            rec.tick(tick, t_ns, dt, &vi, &out.units).expect("tick");
        }
    }
    rec.finish().expect("finish");
    buf.into_inner()
}

fn as_made(k: u64) -> Option<(u64, u64, f64)> {
    Some((k, k * MS, 1e-3))
}

/// The records of a well-formed file: (offset, opcode, whole length with the 9-byte header).
fn records(b: &[u8]) -> Vec<(usize, u8, usize)> {
    let mut out = Vec::new();
    let mut pos = 8;
    while pos + 9 <= b.len() {
        let len = u64::from_le_bytes(b[pos + 1..pos + 9].try_into().expect("8 bytes")) as usize;
        out.push((pos, b[pos], 9 + len));
        if b[pos] == 0x02 {
            break;
        }
        pos += 9 + len;
    }
    out
}

/// A zstd frame of `n` zero bytes in RLE blocks (RFC 8878 §3.1.1): 4 bytes per 128 KiB.
fn zeros_frame(n: u64) -> Vec<u8> {
    let mut f = 0xFD2F_B528u32.to_le_bytes().to_vec();
    f.extend([0x00, 7 << 3]); // no content size; a 128 KiB window
    let mut left = n;
    while left > 0 {
        let size = left.min(1 << 17);
        left -= size;
        let header = ((size as u32) << 3) | (1 << 1) | u32::from(left == 0);
        f.extend(&header.to_le_bytes()[..3]);
        f.push(0);
    }
    f
}

/// `file` with a zstd chunk declaring `declared` bytes of zeros after its metadata; the
/// file and the chunk's offset.
fn with_bomb(file: &[u8], declared: u64) -> (Vec<u8>, usize) {
    let (m, _, len) = records(file)
        .into_iter()
        .find(|r| r.1 == 0x0c)
        .expect("the metadata");
    let at = m + len;
    let frame = zeros_frame(declared);
    let mut body = Vec::new();
    for v in [0u64, 0, declared] {
        body.extend(v.to_le_bytes());
    }
    body.extend(1u32.to_le_bytes()); // a CRC
    body.extend(4u32.to_le_bytes());
    body.extend(b"zstd");
    body.extend((frame.len() as u64).to_le_bytes());
    body.extend(&frame);
    let mut b = file[..at].to_vec();
    b.push(0x06);
    b.extend((body.len() as u64).to_le_bytes());
    b.extend(body);
    b.extend(&file[at..]);
    (b, at)
}

/// Every file under `dir` with its contents.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .expect("dir")
        .flatten()
        .map(|e| {
            let p = e.path();
            (
                p.display().to_string(),
                std::fs::read(&p).unwrap_or_default(),
            )
        })
        .collect();
    v.sort();
    v
}

/// `sdu replay FILE` (and `--out` beside it) refuses `bytes` as the bad-input matrix asks:
/// exit 2, nothing on stdout, one line starting `error: ` with the file's name and
/// `needles`, under 1200 bytes, no control character, nothing written.
fn refused(d: &TempDir, name: &str, bytes: &[u8], needles: &[&str]) {
    let file = d.path(name);
    std::fs::write(&file, bytes).expect("write");
    let before = snapshot(&d.0);
    for out in [None, Some(d.path("trace.csv"))] {
        let mut args = vec!["replay".to_string(), file.clone()];
        if let Some(o) = &out {
            args.extend(["--out".to_string(), o.clone()]);
        }
        let r = sdu(&args);
        r.expect_code(2).stderr_has(&[&format!("error: {file}: ")]);
        r.stderr_has(needles);
        assert!(
            r.stdout.is_empty(),
            "`sdu {}`: stdout {:?}",
            r.args,
            r.stdout
        );
        let line = r.stderr.strip_suffix('\n').unwrap_or(&r.stderr);
        assert!(
            line.len() < 1200 && !line.chars().any(char::is_control),
            "`sdu {}`: not one bounded plain line: {:?}",
            r.args,
            r.stderr
        );
        assert!(
            !r.stderr.contains("differs"),
            "`sdu {}`: {}",
            r.args,
            r.stderr
        );
        assert_eq!(snapshot(&d.0), before, "`sdu {}` wrote", r.args);
    }
}

#[test]
fn a_recording_as_made_replays_with_every_output_as_recorded() {
    let d = TempDir::new("replay-made");
    let f = d.path("made.mcap");
    std::fs::write(&f, recording(as_made)).expect("write");
    sdu(&["replay", &f]).expect_code(0).stdout_has(&[
        &format!("{TICKS} ticks replayed"),
        "every output as recorded",
    ]);
}

#[test]
fn replay_refuses_a_decompression_bomb_unread_naming_the_file_and_the_chunk() {
    let d = TempDir::new("replay-bomb");
    let (bomb, at) = with_bomb(&recording(as_made), 1_900_000_000);
    assert!(bomb.len() < 100_000, "{} bytes on disk", bomb.len());
    refused(
        &d,
        "bomb.mcap",
        &bomb,
        &[
            &format!("the chunk at byte {at} declares 1900000000 bytes once decompressed"),
            "over the 16777216 bytes a recording's chunk may hold (docs/limits.md)",
            "decompression bomb",
        ],
    );
}

#[test]
fn replay_refuses_impossible_time_steps_a_missing_tick_and_no_tick_as_a_corrupt_file() {
    let d = TempDir::new("replay-impossible");
    let dt_at = |k0: u64, dt: f64| move |k: u64| Some((k, k * MS, if k == k0 { dt } else { 1e-3 }));
    for (name, bytes, needles) in [
        (
            "negative.mcap",
            recording(dt_at(5, -1.0)),
            vec!["tick 5: recorded time step dt_s = -1 is not finite and positive"],
        ),
        (
            "zero.mcap",
            recording(dt_at(5, 0.0)),
            vec!["tick 5: recorded time step dt_s = 0 is not finite and positive"],
        ),
        (
            "huge.mcap",
            recording(dt_at(5, 1e308)),
            vec![
                "tick 5: recorded time step dt_s = 1e308 s is longer than the 0.002 s from the deadline before it to tick 6's",
            ],
        ),
        (
            "huge-last.mcap",
            recording(dt_at(TICKS - 1, 1e308)),
            vec![
                "dt_s = 1e308 s is longer than the 584 years (2^64 ns) a recording's clock counts",
            ],
        ),
        (
            "missing.mcap",
            recording(|k| (k != 7).then_some((k, k * MS, 1e-3))),
            vec!["tick 7 is missing (tick 8 follows tick 6), and no part of the file is damaged"],
        ),
        (
            "renumbered.mcap",
            recording(|k| Some((k + 3, k * MS, 1e-3))),
            vec!["its first tick is tick 3, not 0"],
        ),
        (
            "backwards.mcap",
            recording(|k| Some((if k == 9 { 4 } else { k }, k * MS, 1e-3))),
            vec!["/sdu/inputs: tick 4 after tick 8 (ticks must strictly increase)"],
        ),
        (
            "stalled.mcap",
            recording(|k| Some((k, k.min(20) * MS, 1e-3))),
            vec!["tick 21: its deadline 20000000 ns is not after tick 20's"],
        ),
        ("empty.mcap", recording(|_| None), vec!["no tick recorded"]),
    ] {
        let mut with_corrupt = needles.clone();
        with_corrupt.push("a corrupt file");
        if name == "empty.mcap" {
            with_corrupt.pop();
        }
        refused(&d, name, &bytes, &with_corrupt);
    }
}

#[test]
fn replay_says_a_damaged_header_in_one_line_of_its_own() {
    // A record header's fields damaged: one line naming the field, never a parser's
    // backtrace (colour codes, the build machine's paths).
    let d = TempDir::new("replay-header");
    let file = recording(as_made);
    let recs = records(&file);
    let (meta, _, _) = *recs.iter().find(|r| r.1 == 0x0c).expect("metadata");
    // The metadata's name length: past the record's end.
    let mut b = file.clone();
    b[meta + 9 + 3] = 0x7f;
    refused(
        &d,
        "meta.mcap",
        &b,
        &[
            "no `sdu` metadata record (the file is damaged: skipped bytes",
            "a record that does not parse (its `name` field runs past the record's end)",
        ],
    );
    // The magic.
    let mut b = file.clone();
    b[3] ^= 0x20;
    refused(&d, "magic.mcap", &b, &["not an MCAP recording"]);
    // The channels' chunk header (its compression's length): skipped and said on one line
    // each, the ticks still replayed (the channels are this writer's).
    let (ch, _, _) = *recs.iter().find(|r| r.1 == 0x06).expect("a chunk");
    let mut b = file.clone();
    b[ch + 9 + 28 + 3] = 0x7f;
    let p = d.path("channels.mcap");
    std::fs::write(&p, &b).expect("write");
    let r = sdu(&["replay", &p]);
    r.expect_code(0)
        .stdout_has(&["every output as recorded"])
        .stderr_has(&["its `compression` field runs past the record's end"]);
    for line in r.stderr.lines() {
        assert!(
            line.starts_with("warning: ") && !line.chars().any(char::is_control),
            "{line:?}"
        );
    }
}

/// `sdu replay FILE`: exit 0, every output as recorded, and no word of an unfinished file.
fn whole(file: &Path) {
    let r = sdu(&["replay", &file.display().to_string()]);
    r.expect_code(0).stdout_has(&["every output as recorded"]);
    assert!(
        !r.stderr.contains("not finished"),
        "{}: {}",
        file.display(),
        r.stderr
    );
}

/// What `sdu sil --record` leaves when stopped by `signal` once `ready` says so: each
/// recording its manifest lists is absent or whole.
fn sil_signalled(signal: &str, ready: impl Fn(&Path) -> bool) {
    let d = TempDir::new("replay-sil-signal");
    let dir = d.0.join("sil/load-change");
    crate::common::shared(|| {
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_sdu"))
            .args(["sil", "--scenario", "load-change", "--record", "--out"])
            .arg(d.arg("sil"))
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("sdu sil starts");
        let t0 = std::time::Instant::now();
        while !ready(&dir) {
            assert!(
                child.try_wait().expect("wait").is_none(),
                "sdu sil ended first"
            );
            assert!(t0.elapsed().as_secs() < 120, "not ready after 2 min");
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        let sent = std::process::Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .expect("kill");
        assert!(sent.success());
        child.wait().expect("reaped");
    });
    let listed = std::fs::read_to_string(dir.join("sdu-written.txt")).unwrap_or_default();
    for name in listed.lines().filter(|n| n.ends_with(".mcap")) {
        let p = dir.join(name);
        if p.exists() {
            whole(&p);
        }
    }
    // The first run's temporary file still there: it was cut, and its name is not taken.
    if crate::record::temp_recording(&dir).is_some() {
        assert!(!dir.join("run-0.mcap").exists(), "a cut run took its name");
    }
    // A run into the directory afterwards is whole, and the cut run's leftovers are gone.
    sdu(&[
        "sil",
        "--scenario",
        "load-change",
        "--record",
        "--out",
        &d.arg("sil"),
    ])
    .expect_code(0);
    whole(&dir.join("run-0.mcap"));
    assert!(crate::record::temp_recording(&dir).is_none());
}

#[test]
fn a_sigterm_during_sil_record_leaves_no_cut_recording_for_replay() {
    // Part-way: several chunks flushed.
    sil_signalled("-TERM", |dir| {
        crate::record::temp_recording(dir)
            .and_then(|p| std::fs::metadata(p).ok())
            .is_some_and(|m| m.len() > 200_000)
    });
}

#[test]
fn a_sigint_before_the_first_flush_of_sil_record_leaves_no_cut_recording_for_replay() {
    // As soon as the file exists: no tick flushed yet.
    sil_signalled("-INT", |dir| crate::record::temp_recording(dir).is_some());
}

#[test]
fn a_sigterm_during_run_record_finishes_the_recording_it_replays_whole() {
    crate::common::shared(|| {
        let (server, _bank, _plc) = crate::hil::bank_plc(true);
        let d = TempDir::new("replay-run-signal");
        let rec = d.0.join("run.mcap");
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_sdu"))
            .args(["run", "--lockstep", "--io"])
            .arg(format!("modbus://{}", server.addr()))
            .arg("--record")
            .arg(&rec)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("sdu run starts");
        // A few chunks in (one a second of recorded time, 100 ticks at 100 Hz).
        let t0 = std::time::Instant::now();
        while std::fs::metadata(&rec).map_or(0, |m| m.len()) < 60_000 {
            assert!(t0.elapsed().as_secs() < 120, "no recording after 2 min");
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        let sent = std::process::Command::new("kill")
            .args(["-TERM", &child.id().to_string()])
            .status()
            .expect("kill");
        assert!(sent.success());
        assert_eq!(child.wait().expect("exit").code(), Some(0));
        whole(&rec);
        server.stop().expect("server");
    });
}
