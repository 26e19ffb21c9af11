//! `sdu replay` on recordings that were cut short (the recorder killed before it finished),
//! damaged or tampered with, and `sdu replay --out`: the alternative trace of another
//! parameter set.

use crate::common::{TempDir, bad_input, sdu};

/// A recording of the load-change scenario (27 000 ticks at 1 kHz) in `d`.
fn recording(d: &TempDir) -> (String, Vec<u8>) {
    sdu(&[
        "sil",
        "--scenario",
        "load-change",
        "--record",
        "--out",
        &d.arg("sil"),
    ])
    .expect_code(0);
    let file = d.path("sil/load-change/run-0.mcap");
    let bytes = std::fs::read(&file).expect("the recording");
    (file, bytes)
}

/// The records of a well-formed MCAP file: (offset, opcode, length with the 9-byte header).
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

/// The number before " ticks replayed" in `stdout`.
fn replayed(stdout: &str) -> usize {
    let at = stdout.find(" ticks replayed").expect("ticks replayed");
    let start = stdout[..at].rfind(' ').map_or(0, |k| k + 1);
    stdout[start..at].parse().expect("a count")
}

#[test]
fn a_cut_or_damaged_recording_replays_what_it_recovers_and_says_what_it_skipped() {
    let d = TempDir::new("record-damaged");
    let (_, bytes) = recording(&d);
    let recs = records(&bytes);
    let chunks: Vec<(usize, usize)> = recs
        .iter()
        .filter(|r| r.1 == 0x06)
        .map(|r| (r.0, r.2))
        .collect();
    // A chunk closes at least every second of recorded time: 27 s, 27 chunks at least (and
    // the channels' own chunk).
    assert!(chunks.len() >= 28, "{} chunks", chunks.len());
    let write = |name: &str, b: &[u8]| {
        let p = d.path(name);
        std::fs::write(&p, b).expect("write");
        p
    };

    // Killed mid-run: the file ends inside a chunk, no summary, no footer.
    let (o, l) = chunks[chunks.len() / 2];
    let cut = write("cut.mcap", &bytes[..o + l / 2]);
    let r = sdu(&["replay", &cut]);
    r.expect_code(0)
        .stdout_has(&["every output as recorded"])
        .stderr_has(&[
            "warning:",
            "not finished",
            &format!("skipped bytes {o}.."),
            "the file ends inside a record",
        ]);
    let n = replayed(&r.stdout);
    assert!((10_000..20_000).contains(&n), "{n} ticks replayed");

    // A chunk in the middle damaged: skipped, said, the replay stops before it.
    let mut bad = bytes.clone();
    bad[o + l - 100] ^= 0x20;
    let damaged = write("damaged.mcap", &bad);
    let r = sdu(&["replay", &damaged]);
    r.expect_code(0)
        .stdout_has(&["every output as recorded"])
        .stderr_has(&[
            &format!("skipped bytes {o}..{} ", o + l),
            "the replay stops after tick",
        ]);
    assert!(!r.stderr.contains("not finished"), "{}", r.stderr);
    assert!(replayed(&r.stdout) < 27_000);

    // Garbage after the footer.
    let mut trailing = bytes.clone();
    trailing.extend((0..3000u32).map(|k| (k.wrapping_mul(2_654_435_761) >> 24) as u8));
    let trailing = write("trailing.mcap", &trailing);
    sdu(&["replay", &trailing])
        .expect_code(0)
        .stdout_has(&["27000 ticks replayed", "every output as recorded"])
        .stderr_has(&[&format!(
            "skipped bytes {}..{} ",
            bytes.len(),
            bytes.len() + 3000
        )]);

    // The stored configuration with one bit flipped: damage, not a behaviour difference.
    let at = bytes
        .windows(8)
        .position(|w| w == b"[control")
        .expect("the configuration in the metadata");
    let mut flipped = bytes.clone();
    flipped[at + 3] ^= 0x20; // "[coNtrol"
    let flipped = write("flipped.mcap", &flipped);
    bad_input(
        &["replay", &flipped],
        &[
            "flipped.mcap",
            "the stored configuration is damaged (hash sha256:",
        ],
    );

    // Cut before the first tick's chunk: nothing to replay.
    let (mo, ml, _) = recs
        .iter()
        .find(|r| r.1 == 0x0c)
        .map(|r| (r.0, r.2, ()))
        .expect("the metadata record");
    let early = write("early.mcap", &bytes[..mo + ml + 200]);
    bad_input(
        &["replay", &early],
        &["early.mcap", "no complete tick could be recovered"],
    );
}

/// The columns of a CSV file: header and rows.
fn csv(path: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).expect("the trace");
    let mut lines = text.lines();
    let head = lines
        .next()
        .expect("a header")
        .split(',')
        .map(String::from)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (head, rows)
}

#[test]
fn replay_out_writes_the_whole_alternative_trace_and_counts_the_differing_ticks() {
    let d = TempDir::new("record-trace");
    let (file, _) = recording(&d);
    // The output's place is checked before any work (the recording is not even read).
    let missing = d.path("missing.mcap");
    bad_input(&["replay", &missing, "--out", &d.arg("")], &["--out"]);
    bad_input(
        &["replay", &missing, "--out", &d.path("no/such/dir/t.csv")],
        &["--out", "does not exist"],
    );
    bad_input(
        &["replay", &missing, "--out", &d.path("t.txt")],
        &["--out", ".csv"],
    );

    // The same parameters: every tick as recorded, the two columns equal.
    let same = d.path("same.csv");
    sdu(&["replay", &file, "--out", &same])
        .expect_code(0)
        .stdout_has(&["27000 ticks replayed", "every output as recorded"]);
    let (head, rows) = csv(&same);
    assert_eq!(rows.len(), 27_000);
    assert_eq!(&head[..3], ["tick", "t_s", "differs"]);
    assert_eq!(head.len(), 3 + 4 * 11 * 2);
    let col = |name: &str| head.iter().position(|h| h == name).expect(name);
    let (rec, rep) = (
        col("fl.stepper_rate_steps_per_s.recorded"),
        col("fl.stepper_rate_steps_per_s.replayed"),
    );
    assert!(col("rr.throttle_v.replayed") > rec);
    for r in &rows {
        assert_eq!(r[2], "0");
        assert_eq!(r[rec], r[rep]);
    }
    assert_eq!(rows[1000][1], "1");
    // The stepper moved (homing): the columns carry the run, not zeros.
    assert!(
        rows.iter()
            .any(|r| r[rec].parse::<f64>().expect("steps/s") > 100.0)
    );

    // Another damping law: the whole run, every differing tick counted.
    let passive = d.path("passive.csv");
    let r = sdu(&[
        "replay",
        &file,
        "--set",
        "control.damping.law=passive",
        "--out",
        &passive,
    ]);
    r.expect_code(1)
        .stdout_has(&["27000 ticks replayed", "ticks differ; the first at tick"]);
    let (_, rows) = csv(&passive);
    assert_eq!(rows.len(), 27_000, "not stopped at the first difference");
    let differing = rows.iter().filter(|r| r[2] == "1").count();
    assert!(
        r.stdout
            .contains(&format!("{differing} of 27000 ticks differ")),
        "{}",
        r.stdout
    );
    let first = rows.iter().find(|r| r[2] == "1").expect("a differing tick");
    assert!(
        r.stdout
            .contains(&format!("the first at tick {} ", first[0])),
        "{}",
        r.stdout
    );
    // Ticks differ after the first one too: the run went on.
    assert!(differing >= 2, "{differing}");
}

/// The temporary file a recording of `sdu sil` is written to before it is renamed into
/// place (`.run-0.mcap.XXXXXX.tmp` in `dir`), if there is one.
pub(crate) fn temp_recording(dir: &std::path::Path) -> Option<std::path::PathBuf> {
    std::fs::read_dir(dir)
        .ok()?
        .flatten()
        .map(|e| e.path())
        .find(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with(".run-0.mcap.") && n.ends_with(".tmp"))
        })
}

#[test]
fn a_sil_recording_killed_mid_run_replays_up_to_its_last_flushed_chunk() {
    let d = TempDir::new("record-killed");
    let dir = std::path::PathBuf::from(d.path("sil/load-change"));
    let file = d.path("sil/load-change/run-0.mcap");
    let tmp = crate::common::shared(|| {
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_sdu"))
            .args(["sil", "--scenario", "load-change", "--record", "--out"])
            .arg(d.arg("sil"))
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("sdu sil starts");
        // SIGKILL once a few chunks are in the file (no destructor, no summary, no footer).
        let t0 = std::time::Instant::now();
        let tmp = loop {
            let tmp = temp_recording(&dir);
            let size = tmp
                .as_ref()
                .and_then(|p| std::fs::metadata(p).ok())
                .map_or(0, |m| m.len());
            if size > 300_000 {
                break tmp.expect("the recording");
            }
            assert!(
                child.try_wait().expect("wait").is_none(),
                "sdu sil ended before it could be killed ({size} bytes written)"
            );
            assert!(t0.elapsed().as_secs() < 120, "no recording after 2 min");
            std::thread::sleep(std::time::Duration::from_millis(5));
        };
        child.kill().expect("SIGKILL");
        child.wait().expect("reaped");
        tmp
    });
    // The listed name never holds a cut recording; the temporary file holds what was
    // flushed, and replays up to there.
    assert!(!std::path::Path::new(&file).exists(), "{file} exists");
    let r = sdu(&["replay", &tmp.display().to_string()]);
    r.expect_code(0)
        .stdout_has(&["every output as recorded"])
        .stderr_has(&["warning:", "not finished"]);
    let n = replayed(&r.stdout);
    assert!((1000..27_000).contains(&n), "{n} ticks replayed");
    // The next run into the directory removes it, and writes the recording whole.
    sdu(&[
        "sil",
        "--scenario",
        "load-change",
        "--record",
        "--out",
        &d.arg("sil"),
    ])
    .expect_code(0);
    assert!(!tmp.exists(), "{} left", tmp.display());
    sdu(&["replay", &file])
        .expect_code(0)
        .stdout_has(&["27000 ticks replayed"]);
}
