//! Record a controller run, read it back, replay it: the same controller reproduces every
//! output bit for bit; another parameter set is caught at the first tick it differs.

use sdu_control::drive::Twist;
use sdu_control::vehicle::{VehicleController, VehicleInputs};
use sdu_hal::{UnitInputs, UnitOutputs};
use sdu_record::{
    RecordError, Recorder, RecorderOptions, Recording, SkipReason, StartTime, read, read_bytes,
    replay, replay_all,
};

fn params() -> sdu_control::vehicle::VehicleParams {
    sdu_config::Config::thesis_default()
        .expect("default")
        .to_control()
        .expect("controller")
}

/// A SIL run (the controller against the twin: homing, start, driving at 0.5 m/s) recorded
/// tick by tick; the controller's inputs and outputs as it saw them.
fn record(seconds: f64) -> (Vec<u8>, Vec<(VehicleInputs, [UnitOutputs; 4])>) {
    record_with(
        seconds,
        RecorderOptions::starting_at(StartTime::EPOCH),
        true,
    )
}

/// [`record`] with `options`; `finish: false` leaves the recorder as a SIGKILL would: what
/// it had handed to the writer is in the bytes, nothing else (the recorder is forgotten, so
/// no destructor writes the summary).
fn record_with(
    seconds: f64,
    options: RecorderOptions,
    finish: bool,
) -> (Vec<u8>, Vec<(VehicleInputs, [UnitOutputs; 4])>) {
    use sdu_sil::{Action, Rig, Scheduled};
    use sdu_sim::vehicle::{Floor, InitialConditions, Suspension};
    let setup = sdu_config::Config::thesis_default()
        .expect("default")
        .sil_setup(1)
        .expect("setup");
    let floor = Floor::flat();
    let script = vec![
        Scheduled::at(0.0, Action::Command(Twist::ZERO)),
        Scheduled::at(1.0, Action::Start),
        Scheduled::at(
            1.2,
            Action::Command(Twist {
                vx_m_s: 0.5,
                vy_m_s: 0.0,
                wz_rad_s: 0.1,
            }),
        ),
    ];
    let mut rig = Rig::new(
        &setup,
        Suspension::default(),
        &floor,
        &InitialConditions::default(),
        script,
    )
    .expect("rig");
    let mut buf = std::io::Cursor::new(Vec::new());
    let mut rec = Recorder::new(&mut buf, "memory", "# config", "test", options).expect("recorder");
    let mut seen = Vec::new();
    let dt = rig.tick_s();
    let mut k = 0u64;
    rig.run_until(seconds, |r| {
        let vi = *r.controller_inputs();
        let out = *r.unit_outputs();
        let t_ns = (k as f64 * dt * 1e9).round() as u64;
        rec.tick(k, t_ns, dt, &vi, &out).expect("tick");
        seen.push((vi, out));
        k += 1;
    })
    .expect("run");
    if finish {
        rec.finish().expect("finish");
    } else {
        std::mem::forget(rec);
    }
    (buf.into_inner(), seen)
}

#[test]
fn a_recording_reads_back_bit_for_bit_and_replays_identically() {
    let (bytes, seen) = record(3.0);
    let r = read_bytes(&bytes, "memory").expect("read");
    assert_eq!(r.source, "test");
    assert_eq!(r.config_toml, "# config");
    assert_eq!(r.ticks.len(), seen.len());
    for (k, (t, (vi, out))) in r.ticks.iter().zip(&seen).enumerate() {
        assert_eq!(t.tick, k as u64);
        for (g, w) in t.inputs.units.iter().zip(vi.units.iter()) {
            assert_eq!(g.pot_v.to_bits(), w.pot_v.to_bits());
            assert_eq!(g.accel_v.map(f64::to_bits), w.accel_v.map(f64::to_bits));
            assert_eq!((g.hall_count, g.io_errors), (w.hall_count, w.io_errors));
        }
        assert_eq!(t.inputs.command, vi.command);
        assert_eq!((t.inputs.start, t.inputs.estop), (vi.start, vi.estop));
        assert_eq!(&t.outputs, out);
    }
    // The run did something: the wheels were driven.
    assert!(seen.iter().any(|(_, o)| o[0].throttle_v > 0.1));
    let mut again = VehicleController::new(params()).expect("controller");
    assert_eq!(
        replay(&r, &mut again),
        None,
        "the same controller: no difference"
    );
}

fn other_params() -> sdu_control::vehicle::VehicleParams {
    let mut p = params();
    // The wheels' speed controller: another throttle as soon as the vehicle drives.
    for u in &mut p.units {
        u.wheel.kp_per_rad_s *= 1.5;
    }
    p
}

#[test]
fn a_different_controller_is_caught_at_the_first_differing_tick() {
    let (bytes, _) = record(3.0);
    let r = read_bytes(&bytes, "memory").expect("read");
    let mut other = VehicleController::new(other_params()).expect("controller");
    let d = replay(&r, &mut other).expect("a difference");
    assert_ne!(d.recorded, d.replayed, "{d:?}");
    // The ticks before it matched: replaying only those finds nothing.
    let mut before = r.clone();
    before.ticks.retain(|t| t.tick < d.tick);
    let mut third = VehicleController::new(other_params()).expect("controller");
    assert_eq!(replay(&before, &mut third), None);
}

#[test]
fn a_truncated_or_foreign_file_is_an_error_not_a_panic() {
    let (bytes, _) = record(0.2);
    for cut in [0, 8, 100, bytes.len() / 2, bytes.len() - 1] {
        let _ = read_bytes(&bytes[..cut], "cut");
    }
    let dir = tempfile::tempdir().expect("dir");
    let p = dir.path().join("not.mcap");
    std::fs::write(&p, b"hello").expect("write");
    let e = read(&p).expect_err("not MCAP");
    assert!(e.to_string().contains("not.mcap"), "{e}");
    assert!(read(&dir.path().join("missing.mcap")).is_err());
    let _ = UnitInputs::at_rest(0.0);
}

/// A schema-1 file (`tests/fixtures/v1.mcap`, written by the schema-1 writer: a SIL run of
/// 0.15 s, the default configuration) still reads and replays.
#[test]
fn a_schema_1_recording_still_reads_and_replays() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/v1.mcap");
    let r = read(&path).expect("the v1 fixture reads");
    assert_eq!(r.source, "schema-1 fixture (SIL, 0.15 s)");
    assert!(r.config_toml.contains("[control"), "{}", r.config_toml);
    assert_eq!(r.ticks.len(), 150);
    for (k, t) in r.ticks.iter().enumerate() {
        assert_eq!(t.tick, k as u64);
        assert_eq!(t.dt_s, r.ticks[0].dt_s);
    }
    assert!(r.ticks[0].dt_s > 0.0 && r.ticks[0].dt_s < 0.1);
    let mut cfg = sdu_config::Config::thesis_default().expect("default");
    cfg.overlay_str("v1 fixture", &r.config_toml)
        .expect("config");
    let mut c = VehicleController::new(cfg.to_control().expect("controller")).expect("controller");
    assert_eq!(
        replay(&r, &mut c),
        None,
        "the same controller: no difference"
    );
}

/// The records of a well-formed file: (offset, opcode, whole length with the 9-byte header).
fn records(b: &[u8]) -> Vec<(usize, u8, usize)> {
    let mut out = Vec::new();
    let mut pos = 8;
    while pos + 9 <= b.len() {
        let len = u64::from_le_bytes(b[pos + 1..pos + 9].try_into().expect("8 bytes")) as usize;
        out.push((pos, b[pos], 9 + len));
        if b[pos] == 0x02 {
            break; // the footer: the closing magic follows
        }
        pos += 9 + len;
    }
    out
}

const CHUNK: u8 = 0x06;

/// The recovered ticks are the recorded ones from the start, bit for bit.
fn assert_prefix(r: &Recording, seen: &[(VehicleInputs, [UnitOutputs; 4])]) {
    for t in &r.ticks {
        let (vi, out) = &seen[t.tick as usize];
        assert_eq!(&t.outputs, out, "tick {}", t.tick);
        assert_eq!(t.inputs.command, vi.command, "tick {}", t.tick);
    }
}

#[test]
fn a_recorder_killed_before_finish_loses_at_most_the_flush_interval() {
    // 1 kHz; chunks are also closed at 1 MiB (about 0.5 s here), so the interval that binds
    // is the shorter one set here.
    for interval_ns in [250_000_000u64, 100_000_000] {
        let opts = RecorderOptions::starting_at(StartTime::EPOCH).flush_interval_ns(interval_ns);
        let (bytes, seen) = record_with(2.37, opts, false);
        let r = read_bytes(&bytes, "killed").expect("the closed chunks are recovered");
        assert!(!r.finished, "no footer: the recorder was not finished");
        assert!(r.skipped.is_empty(), "{:?}", r.skipped);
        let lost = seen.len() - r.ticks.len();
        assert!(lost > 0, "the open chunk is lost with the process");
        let interval_ticks = (interval_ns / 1_000_000) as usize;
        assert!(
            lost <= interval_ticks + 1,
            "{lost} ticks lost, at most {} allowed",
            interval_ticks + 1
        );
        assert!(r.ticks.len() >= 2000, "{} ticks recovered", r.ticks.len());
        // Contiguous from tick 0, bit for bit, and they replay.
        assert_eq!(r.replayable().len(), r.ticks.len());
        assert_prefix(&r, &seen);
        let mut c = VehicleController::new(params()).expect("controller");
        assert_eq!(replay(&r, &mut c), None);
    }
    // The same run finished keeps every tick.
    let (bytes, seen) = record_with(0.5, RecorderOptions::starting_at(StartTime::EPOCH), true);
    let r = read_bytes(&bytes, "finished").expect("read");
    assert!(r.finished);
    assert_eq!(r.ticks.len(), seen.len());
}

#[test]
fn a_recording_cut_anywhere_recovers_its_complete_chunks_or_is_refused() {
    let opts = RecorderOptions::starting_at(StartTime::EPOCH).flush_interval_ns(100_000_000);
    let (bytes, seen) = record_with(1.0, opts, true);
    let recs = records(&bytes);
    let chunks: Vec<(usize, usize)> = recs
        .iter()
        .filter(|r| r.1 == CHUNK)
        .map(|r| (r.0, r.2))
        .collect();
    assert!(chunks.len() >= 10, "{} chunks", chunks.len());
    for cut in (0..bytes.len())
        .step_by(bytes.len() / 37)
        .chain([bytes.len() - 1])
    {
        let Ok(r) = read_bytes(&bytes[..cut], "cut") else {
            // Refused only before the first chunk with a tick is complete.
            assert!(cut < chunks[1].0 + chunks[1].1, "cut at {cut} refused");
            continue;
        };
        // Every chunk that ends before the cut is recovered (a chunk of 100 ticks).
        let complete = chunks.iter().filter(|(o, l)| o + l <= cut).count();
        assert!(
            r.ticks.len() >= complete.saturating_sub(1) * 100,
            "cut at {cut}: {} ticks",
            r.ticks.len()
        );
        assert!(!r.finished);
        assert_prefix(&r, &seen);
        // A cut inside a chunk is said, with its offset.
        if let Some((o, _)) = chunks.iter().find(|(o, l)| *o < cut && cut < o + l) {
            assert!(
                r.skipped
                    .iter()
                    .any(|s| s.offset == *o as u64
                        && matches!(s.reason, SkipReason::CutShort { .. })),
                "cut at {cut} inside the chunk at {o}: {:?}",
                r.skipped
            );
        }
    }
}

#[test]
fn a_chunk_whose_crc_fails_is_skipped_and_said_and_the_replay_stops_before_it() {
    let opts = RecorderOptions::starting_at(StartTime::EPOCH).flush_interval_ns(100_000_000);
    let (bytes, seen) = record_with(1.0, opts, true);
    let chunks: Vec<(usize, usize)> = records(&bytes)
        .iter()
        .filter(|r| r.1 == CHUNK)
        .map(|r| (r.0, r.2))
        .collect();
    let (at, len) = chunks[4];
    // The stored CRC (record header 9 bytes, then start, end, uncompressed size: 24 bytes).
    let mut crc = bytes.clone();
    crc[at + 9 + 24] ^= 0x01;
    // A byte of the compressed messages.
    let mut data = bytes.clone();
    data[at + len - 50] ^= 0x10;
    for (what, b) in [("crc", crc), ("data", data)] {
        let r = read_bytes(&b, what).expect("the other chunks are recovered");
        assert_eq!(r.skipped.len(), 1, "{what}: {:?}", r.skipped);
        let s = &r.skipped[0];
        assert_eq!((s.offset, s.length), (at as u64, len as u64), "{what}");
        if what == "crc" {
            assert!(matches!(s.reason, SkipReason::ChunkCrc { .. }), "{s}");
        }
        assert!(s.to_string().contains(&format!("bytes {at}..")), "{s}");
        // The chunk's ticks are missing, the ones after it are there.
        assert!(r.ticks.len() < seen.len() && r.ticks.len() > seen.len() - 150);
        assert_eq!(r.ticks.last().map(|t| t.tick), Some(seen.len() as u64 - 1));
        assert_prefix(&r, &seen);
        // The replay runs up to the gap, and matches there.
        let gap = r.replayable().len();
        assert!((300..r.ticks.len()).contains(&gap), "{what}: {gap}");
        assert_eq!(r.ticks[gap].tick, r.ticks[gap - 1].tick + 102, "{what}");
        let mut c = VehicleController::new(params()).expect("controller");
        assert_eq!(replay(&r, &mut c), None);
    }
}

#[test]
fn garbage_after_the_last_good_chunk_is_skipped_and_said() {
    let opts = RecorderOptions::starting_at(StartTime::EPOCH).flush_interval_ns(100_000_000);
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut garbage = |n: usize| -> Vec<u8> {
        (0..n)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 24) as u8
            })
            .collect()
    };
    for finish in [false, true] {
        let (mut bytes, seen) = record_with(0.6, opts, finish);
        let good = bytes.len();
        let n = if finish { seen.len() } else { 501 };
        bytes.extend(garbage(5000));
        let r = read_bytes(&bytes, "garbage").expect("read");
        assert_eq!(r.skipped.len(), 1, "{:?}", r.skipped);
        assert_eq!(
            (r.skipped[0].offset, r.skipped[0].length),
            (good as u64, 5000)
        );
        assert!(r.ticks.len() >= n, "{} of {n}", r.ticks.len());
        assert_prefix(&r, &seen);
    }
}

#[test]
fn a_flipped_bit_in_the_stored_configuration_is_reported_as_damage() {
    let mut buf = std::io::Cursor::new(Vec::new());
    let cfg = "[control.wheel]\nkp_per_rad_s = 0.125\n";
    let opts = RecorderOptions::starting_at(StartTime::EPOCH);
    let mut rec = Recorder::new(&mut buf, "memory", cfg, "test", opts).expect("recorder");
    let vi = VehicleInputs::at_rest(1.0);
    for k in 0..10 {
        rec.tick(k, k * 1_000_000, 1e-3, &vi, &[UnitOutputs::OFF; 4])
            .expect("tick");
    }
    rec.finish().expect("finish");
    let bytes = buf.into_inner();
    assert_eq!(read_bytes(&bytes, "ok").expect("read").config_toml, cfg);
    let at = bytes
        .windows(12)
        .position(|w| w == b"kp_per_rad_s")
        .expect("the configuration is in the file");
    let mut bad = bytes.clone();
    bad[at + 3] ^= 0x04;
    let e = read_bytes(&bad, "flipped").expect_err("damaged");
    assert!(matches!(e, RecordError::ConfigDamaged { .. }), "{e}");
    assert!(
        e.to_string()
            .contains("flipped: the stored configuration is damaged (hash sha256:"),
        "{e}"
    );
}

/// A recording of `ticks` (tick number, deadline, time step) at rest.
fn synthetic(ticks: &[(u64, u64, f64)]) -> Vec<u8> {
    let mut buf = std::io::Cursor::new(Vec::new());
    let opts = RecorderOptions::starting_at(StartTime::EPOCH);
    let mut rec = Recorder::new(&mut buf, "memory", "# c", "test", opts).expect("recorder");
    let vi = VehicleInputs::at_rest(1.0);
    for &(k, t, dt) in ticks {
        rec.tick(k, t, dt, &vi, &[UnitOutputs::OFF; 4])
            .expect("tick");
    }
    rec.finish().expect("finish");
    buf.into_inner()
}

#[test]
fn impossible_contents_are_refused_as_a_corrupt_file() {
    const MS: u64 = 1_000_000;
    for (ticks, needle) in [
        (
            vec![(0, 0, 1e-3), (1, MS, 0.0)],
            "dt_s = 0 is not finite and positive",
        ),
        (
            vec![(0, 0, -1e-3)],
            "dt_s = -0.001 is not finite and positive",
        ),
        (
            vec![(0, 0, 1e-3), (2, MS, 1e-3), (1, 2 * MS, 1e-3)],
            "tick 1 after tick 2",
        ),
        (vec![(0, 0, 1e-3), (0, MS, 1e-3)], "tick 0 after tick 0"),
        (vec![], "no tick recorded"),
        // A gap where nothing was lost: a corrupt file, not the end of a replay.
        (
            vec![(0, 0, 1e-3), (1, MS, 1e-3), (5, 2 * MS, 1e-3)],
            "tick 2 is missing (tick 5 follows tick 1), and no part of the file is damaged",
        ),
        (
            vec![(3, 0, 1e-3), (4, MS, 1e-3)],
            "its first tick is tick 3, not 0",
        ),
        // Deadlines that do not increase.
        (
            vec![(0, 0, 1e-3), (1, MS, 1e-3), (2, MS, 1e-3)],
            "tick 2: its deadline 1000000 ns is not after tick 1's",
        ),
        // A step longer than the time between the deadlines around it.
        (
            vec![(0, 0, 1e-3), (1, MS, 2.5e-3), (2, 2 * MS, 1e-3)],
            "tick 1: recorded time step dt_s = 0.0025 s is longer than the 0.002 s from the deadline before it to tick 2's",
        ),
        (
            vec![(0, 0, 1e-3), (1, MS, 1e308)],
            "tick 1: recorded time step dt_s = 1e308 s is longer than the 584 years",
        ),
    ] {
        let e = read_bytes(&synthetic(&ticks), "bad").expect_err(needle);
        assert!(matches!(e, RecordError::Format { .. }), "{e}");
        assert!(e.to_string().contains(needle), "{e}");
        assert!(e.to_string().starts_with("bad: "), "{e}");
    }
    // The largest steps the loop can give pass: the first tick's up to the next deadline,
    // a later one's up to the span from the deadline before it to the one after.
    let r = read_bytes(
        &synthetic(&[(0, 0, 1e-3), (1, MS, 2e-3), (2, 2 * MS, 1e-3)]),
        "edge",
    )
    .expect("read");
    assert_eq!(r.ticks.len(), 3);
}

#[test]
fn log_times_are_the_start_plus_the_deadline_and_the_start_is_kept() {
    let start = StartTime {
        realtime_ns: 1_767_225_600_000_000_000, // 2026-01-01T00:00:00Z
        monotonic_ns: 12_345_678_901,
    };
    let mut buf = std::io::Cursor::new(Vec::new());
    let mut rec = Recorder::new(
        &mut buf,
        "memory",
        "# c",
        "test",
        RecorderOptions::starting_at(start),
    )
    .expect("recorder");
    let vi = VehicleInputs::at_rest(1.0);
    for k in 0..5u64 {
        rec.tick(k, k * 2_000_000, 2e-3, &vi, &[UnitOutputs::OFF; 4])
            .expect("tick");
    }
    rec.finish().expect("finish");
    let bytes = buf.into_inner();
    let r = read_bytes(&bytes, "abs").expect("read");
    assert_eq!((r.schema_version, r.start), (2, Some(start)));
    let t: Vec<u64> = r.ticks.iter().map(|t| t.t_ns).collect();
    assert_eq!(t, [0, 2_000_000, 4_000_000, 6_000_000, 8_000_000]);
    // An MCAP reader that knows nothing of SDU sees the real date.
    let logs: Vec<u64> = mcap::MessageStream::new(&bytes)
        .expect("mcap")
        .map(|m| m.expect("message").log_time)
        .collect();
    assert_eq!(logs.len(), 15);
    assert_eq!(logs[0], start.realtime_ns);
    assert_eq!(logs[14], start.realtime_ns + 8_000_000);
    // Schema 1 kept no start: its deadlines are its log times.
    let v1 = read(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/v1.mcap"))
        .expect("v1");
    assert_eq!((v1.schema_version, v1.start), (1, None));
    assert_eq!(v1.ticks[3].t_ns, 3_000_000);
}

#[test]
fn a_file_with_no_recoverable_tick_is_an_error() {
    let (bytes, _) = record(0.3);
    let first_chunk_with_ticks = records(&bytes)
        .iter()
        .filter(|r| r.1 == CHUNK)
        .nth(1)
        .map(|r| r.0)
        .expect("chunks");
    let e = read_bytes(&bytes[..first_chunk_with_ticks + 100], "early").expect_err("no tick");
    assert!(
        e.to_string()
            .contains("no complete tick could be recovered"),
        "{e}"
    );
    assert!(
        e.to_string().contains("the file ends inside a record"),
        "{e}"
    );
}

#[test]
fn replay_all_runs_past_the_first_difference_and_counts_every_differing_tick() {
    let (bytes, _) = record(3.0);
    let r = read_bytes(&bytes, "memory").expect("read");
    let first = replay(
        &r,
        &mut VehicleController::new(other_params()).expect("controller"),
    )
    .expect("a difference");
    let mut flagged = Vec::new();
    let s = replay_all(
        &r,
        &mut VehicleController::new(other_params()).expect("controller"),
        |t, out, differs| {
            assert_eq!(differs, t.outputs != *out, "tick {}", t.tick);
            if differs {
                flagged.push(t.tick);
            }
        },
    );
    assert_eq!(
        s.ticks,
        r.ticks.len(),
        "every tick, not only up to the first difference"
    );
    assert_eq!(s.first.as_ref(), Some(&first));
    assert_eq!(s.differing, flagged.len());
    assert_eq!(flagged.first(), Some(&first.tick));
    assert!(s.differing > 1, "{}", s.differing);
    // The same controller: none.
    let same = replay_all(
        &r,
        &mut VehicleController::new(params()).expect("c"),
        |_, _, d| {
            assert!(!d);
        },
    );
    assert_eq!(
        (same.ticks, same.differing, same.first),
        (r.ticks.len(), 0, None)
    );
}
