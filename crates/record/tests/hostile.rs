//! A recording read as a hostile user might hand it over: a decompression bomb, a chunk
//! whose header lies about its size, damaged record headers, chunks with and without CRCs —
//! and the memory a streaming read takes, which does not grow with the file.

use sdu_control::vehicle::VehicleInputs;
use sdu_hal::UnitOutputs;
use sdu_record::{
    MAX_CHUNK_BYTES, MAX_CHUNK_READ_BYTES, Reader, RecordError, Recorder, RecorderOptions,
    SkipReason, StartTime, read, read_bytes,
};

#[global_allocator]
static GLOBAL: sdu_testkit::CountingAllocator = sdu_testkit::CountingAllocator;

/// A recording of `n` ticks at rest, 1 ms apart (the outputs all off: not what the
/// controller would write, which a reading test does not need).
fn at_rest(n: u64) -> Vec<u8> {
    let mut buf = std::io::Cursor::new(Vec::new());
    let opts = RecorderOptions::starting_at(StartTime::EPOCH);
    let mut rec = Recorder::new(&mut buf, "memory", "# c", "test", opts).expect("recorder");
    let vi = VehicleInputs::at_rest(1.0);
    for k in 0..n {
        rec.tick(k, k * 1_000_000, 1e-3, &vi, &[UnitOutputs::OFF; 4])
            .expect("tick");
    }
    rec.finish().expect("finish");
    buf.into_inner()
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

/// A zstd frame of `n` zero bytes made of RLE blocks (RFC 8878 §3.1.1: magic, a frame
/// header without content size and a 128 KiB window, then blocks of type 1 — one byte to be
/// repeated up to 128 KiB times): 4 bytes on disk per 128 KiB decompressed.
fn zeros_frame(n: u64) -> Vec<u8> {
    let mut f = 0xFD2F_B528u32.to_le_bytes().to_vec();
    f.push(0x00); // no content size, not single-segment, no checksum, no dictionary
    f.push(7 << 3); // window 2^(10 + 7) = 128 KiB
    const BLOCK: u64 = 1 << 17;
    let mut left = n;
    while left > 0 {
        let size = left.min(BLOCK);
        left -= size;
        let header = ((size as u32) << 3) | (1 << 1) | u32::from(left == 0);
        f.extend(&header.to_le_bytes()[..3]);
        f.push(0);
    }
    f
}

/// A chunk record: `uncompressed_size` and `crc` as given, `compression`, `data`.
fn chunk(uncompressed_size: u64, crc: u32, compression: &str, data: &[u8]) -> Vec<u8> {
    let mut body = Vec::new();
    body.extend(0u64.to_le_bytes());
    body.extend(0u64.to_le_bytes());
    body.extend(uncompressed_size.to_le_bytes());
    body.extend(crc.to_le_bytes());
    body.extend((compression.len() as u32).to_le_bytes());
    body.extend(compression.as_bytes());
    body.extend((data.len() as u64).to_le_bytes());
    body.extend(data);
    let mut r = vec![0x06];
    r.extend((body.len() as u64).to_le_bytes());
    r.extend(body);
    r
}

/// `file` with `inserted` put right after its metadata record (before the first tick).
fn after_metadata(file: &[u8], inserted: &[u8]) -> (Vec<u8>, usize) {
    let (at, _, len) = records(file)
        .into_iter()
        .find(|r| r.1 == 0x0c)
        .expect("the metadata record");
    let at = at + len;
    let mut b = file[..at].to_vec();
    b.extend(inserted);
    b.extend(&file[at..]);
    (b, at)
}

#[test]
fn the_crafted_frame_is_zstd_for_that_many_zeros() {
    // The bomb below is real: the same construction, small, decompresses to its zeros.
    let n = 300_000;
    let out = zstd::stream::decode_all(&zeros_frame(n)[..]).expect("a zstd frame");
    assert_eq!(out.len() as u64, n);
    assert!(out.iter().all(|&b| b == 0));
}

#[test]
fn a_decompression_bomb_is_refused_unread_naming_the_file_and_the_chunk() {
    let declared = 1_900_000_000u64;
    let frame = zeros_frame(declared);
    assert!(frame.len() < 60_000, "{} bytes of zstd", frame.len());
    let (bytes, at) = after_metadata(&at_rest(5), &chunk(declared, 1, "zstd", &frame));
    let dir = tempfile::tempdir().expect("dir");
    let path = dir.path().join("bomb.mcap");
    std::fs::write(&path, &bytes).expect("write");
    sdu_testkit::reset_peak();
    let before = sdu_testkit::live_bytes();
    let e = read(&path).expect_err("a bomb");
    let peak = sdu_testkit::peak_bytes() - before;
    assert!(matches!(e, RecordError::TooLarge { .. }), "{e}");
    let text = e.to_string();
    for needle in [
        format!(
            "{}: the chunk at byte {at} declares 1900000000 bytes",
            path.display()
        ),
        format!("over the {MAX_CHUNK_READ_BYTES} bytes"),
        "decompression bomb".to_string(),
    ] {
        assert!(text.contains(&needle), "{needle:?} not in {text}");
    }
    // Refused from its header: the reader took about the chunk's compressed bytes.
    assert!(peak < 1 << 20, "{peak} bytes at the peak");
}

#[test]
fn a_chunk_that_decompresses_beyond_what_it_declares_is_cut_there_and_skipped() {
    // The header says 64 KiB, the data would give 1.9 GB: decompression stops at 64 KiB.
    let frame = zeros_frame(1_900_000_000);
    let (bytes, at) = after_metadata(&at_rest(5), &chunk(1 << 16, 1, "zstd", &frame));
    sdu_testkit::reset_peak();
    let before = sdu_testkit::live_bytes();
    let r = read_bytes(&bytes, "liar").expect("the other chunks are read");
    let peak = sdu_testkit::peak_bytes() - before;
    assert_eq!(r.ticks.len(), 5);
    assert_eq!(r.skipped.len(), 1, "{:?}", r.skipped);
    assert_eq!(r.skipped[0].offset, at as u64);
    assert!(
        matches!(&r.skipped[0].reason, SkipReason::BadChunk(e) if e.contains("zstd")),
        "{}",
        r.skipped[0]
    );
    assert!(peak < 1 << 20, "{peak} bytes at the peak");
}

#[test]
fn a_chunk_over_the_bound_by_its_own_length_is_refused_too() {
    // An uncompressed chunk longer than the bound (a damaged length, or another writer's
    // giant chunk): refused before its bytes are read.
    let n = MAX_CHUNK_READ_BYTES as usize + 8192;
    let (bytes, at) = after_metadata(&at_rest(2), &chunk(n as u64, 0, "", &vec![0u8; n]));
    let e = read_bytes(&bytes, "long").expect_err("over the bound");
    assert!(
        e.to_string().contains(&format!(
            "long: the chunk at byte {at} is {} bytes long",
            n + 40
        )),
        "{e}"
    );
    // At the bound it is read: zeros are whole records of opcode 0 (9 bytes each), skipped
    // without a cost per record.
    let n = MAX_CHUNK_READ_BYTES as usize / 9 * 9;
    let (bytes, _) = after_metadata(&at_rest(2), &chunk(n as u64, 0, "", &vec![0u8; n]));
    let r = read_bytes(&bytes, "at").expect("read");
    assert_eq!((r.ticks.len(), r.skipped.len()), (2, 0));
}

#[test]
fn a_chunk_without_a_crc_is_read_in_sequence_and_a_wrong_crc_is_skipped() {
    let file = at_rest(3);
    let recs = records(&file);
    let (at, _, len) = *recs
        .iter()
        .filter(|r| r.1 == 0x06)
        .nth(1)
        .expect("a tick chunk");
    // The CRC field: after the record header (9) and start, end, size (24).
    let crc = at + 9 + 24;
    let mut none = file.clone();
    none[crc..crc + 4].copy_from_slice(&[0; 4]);
    let r = read_bytes(&none, "no crc").expect("read");
    assert_eq!((r.ticks.len(), r.skipped.len()), (3, 0));
    let mut wrong = file.clone();
    wrong[crc] ^= 0x40;
    let r = read_bytes(&wrong, "wrong crc");
    // The only tick chunk skipped: no tick left, the CRC said.
    let e = r.expect_err("nothing recovered").to_string();
    assert!(e.contains("a chunk whose CRC fails"), "{e}");
    assert!(e.contains(&format!("bytes {at}..{}", at + len)), "{e}");
}

#[test]
fn every_damaged_header_byte_gives_one_bounded_line_never_a_panic() {
    // Each byte of the file's head (header, the channels' chunk, the metadata, the first
    // tick chunk's header) flipped three ways: whatever is read or refused is said in one
    // line of plain text — no backtrace, no colour code, no source path.
    let file = at_rest(3);
    let recs = records(&file);
    let head_end = recs
        .iter()
        .filter(|r| r.1 == 0x06)
        .nth(1)
        .map(|r| r.0 + 9 + 48)
        .expect("a tick chunk");
    let plain = |t: &str| {
        t.len() < 600
            && !t.contains('\n')
            && !t.chars().any(|c| c.is_control())
            && !t.contains(".cargo")
            && !t.contains("binrw")
    };
    let mut refused = 0;
    for pos in 0..head_end {
        for x in [0x01u8, 0x80, 0xff] {
            let mut b = file.clone();
            b[pos] ^= x;
            match read_bytes(&b, "d") {
                Ok(r) => {
                    for s in &r.skipped {
                        assert!(plain(&s.to_string()), "byte {pos} ^ {x:#x}: {s}");
                    }
                }
                Err(e) => {
                    refused += 1;
                    assert!(plain(&e.to_string()), "byte {pos} ^ {x:#x}: {e}");
                }
            }
        }
    }
    assert!(refused > 0);
}

#[test]
fn a_streaming_read_takes_the_memory_of_a_chunk_whatever_the_file_length() {
    // 10 s and 100 s at 1 kHz: chunks close at MAX_CHUNK_BYTES (about 0.4 s of ticks here),
    // and the reader holds one at a time.
    let peak = |bytes: &[u8]| {
        sdu_testkit::reset_peak();
        let before = sdu_testkit::live_bytes();
        let mut r = Reader::from_bytes(bytes, "long").expect("header");
        let mut n = 0u64;
        while let Some(t) = r.next_tick().expect("tick") {
            assert!(t.replayable);
            assert_eq!(t.tick.tick, n);
            n += 1;
        }
        assert!(r.ending().finished);
        (n, sdu_testkit::peak_bytes() - before)
    };
    let short = at_rest(10_000);
    let long = at_rest(100_000);
    let (n_short, p_short) = peak(&short);
    let (n_long, p_long) = peak(&long);
    assert_eq!((n_short, n_long), (10_000, 100_000));
    // The messages alone: about 3 KB a tick uncompressed, 300 MB for the long file.
    let bound = 3 * MAX_CHUNK_BYTES as isize;
    assert!(
        p_long < bound,
        "{p_long} bytes at the peak for {} bytes of file",
        long.len()
    );
    assert!(
        p_long < p_short + p_short / 2,
        "{p_long} bytes for 100 000 ticks, {p_short} for 10 000"
    );
}

#[test]
#[ignore = "long: 10^6 ticks of the SIL, a few minutes; cargo test -p sdu-record --test hostile -- --ignored long (SDU_LONG_RECORDING=FILE keeps the file)"]
fn a_long_sil_recording_streams_and_replays_in_the_memory_of_a_chunk() {
    use sdu_control::drive::Twist;
    use sdu_control::vehicle::VehicleController;
    use sdu_sil::{Action, Rig, Scheduled};
    use sdu_sim::vehicle::{Floor, InitialConditions, Suspension};
    let cfg = sdu_config::Config::thesis_default().expect("default");
    let setup = cfg.sil_setup(1).expect("setup");
    let floor = Floor::flat();
    // Start, drive a slow circle, stop and start again now and then: every task at work.
    let mut script = vec![Scheduled::at(0.0, Action::Command(Twist::ZERO))];
    for k in 0..50 {
        let t = 20.0 * f64::from(k);
        script.push(Scheduled::at(t + 1.0, Action::Start));
        script.push(Scheduled::at(
            t + 1.2,
            Action::Command(Twist {
                vx_m_s: 0.3,
                vy_m_s: 0.0,
                wz_rad_s: 0.05,
            }),
        ));
        script.push(Scheduled::at(t + 15.0, Action::Stop));
    }
    let mut rig = Rig::new(
        &setup,
        Suspension::default(),
        &floor,
        &InitialConditions::default(),
        script,
    )
    .expect("rig");
    let dir = tempfile::tempdir().expect("dir");
    let path = std::env::var_os("SDU_LONG_RECORDING")
        .map_or_else(|| dir.path().join("long.mcap"), std::path::PathBuf::from);
    let opts = RecorderOptions::starting_at(StartTime::EPOCH);
    let mut rec = Recorder::create(&path, &cfg.to_toml(false), "long SIL", opts).expect("create");
    let dt = rig.tick_s();
    let mut k = 0u64;
    rig.run_until(1000.0, |r| {
        let t_ns = (k as f64 * dt * 1e9).round() as u64;
        rec.tick(k, t_ns, dt, r.controller_inputs(), r.unit_outputs())
            .expect("tick");
        k += 1;
    })
    .expect("run");
    rec.finish().expect("finish");
    let size = std::fs::metadata(&path).expect("file").len();
    let mut c = VehicleController::new(cfg.to_control().expect("controller")).expect("params");
    sdu_testkit::reset_peak();
    let before = sdu_testkit::live_bytes();
    let mut r = Reader::open(&path).expect("header");
    let mut n = 0u64;
    while let Some(t) = r.next_tick().expect("tick") {
        assert!(t.replayable);
        let (_, d) = sdu_record::replay_tick(&mut c, &t.tick);
        assert_eq!(d, None, "tick {}", t.tick.tick);
        n += 1;
    }
    let peak = sdu_testkit::peak_bytes() - before;
    assert_eq!(n, k);
    assert!(n >= 1_000_000, "{n} ticks");
    assert!(
        peak < 3 * MAX_CHUNK_BYTES as isize,
        "{peak} bytes at the peak for a file of {size} bytes"
    );
}

#[test]
fn an_mcap_file_that_is_not_an_sdu_recording_is_refused_saying_so() {
    // Another program's MCAP: a channel and messages, no `sdu` metadata.
    let mut buf = std::io::Cursor::new(Vec::new());
    let mut w = mcap::Writer::new(&mut buf).expect("writer");
    let ch = w
        .add_channel(0, "/other", "json", &Default::default())
        .expect("channel");
    let header = mcap::records::MessageHeader {
        channel_id: ch,
        sequence: 0,
        log_time: 0,
        publish_time: 0,
    };
    w.write_to_known_channel(&header, b"{}").expect("message");
    w.finish().expect("finish");
    drop(w);
    let e = read_bytes(&buf.into_inner(), "other").expect_err("not ours");
    assert_eq!(
        e.to_string(),
        "other: no `sdu` metadata record before its first message: not an SDU recording"
    );
    // An empty one.
    let mut buf = std::io::Cursor::new(Vec::new());
    mcap::Writer::new(&mut buf)
        .expect("writer")
        .finish()
        .expect("finish");
    let e = read_bytes(&buf.into_inner(), "empty").expect_err("not ours");
    assert_eq!(
        e.to_string(),
        "empty: no `sdu` metadata record: not an SDU recording"
    );
}
