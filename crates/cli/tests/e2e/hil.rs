//! Hardware in the loop over loopback TCP: `sdu hil serve` (the twin behind the register
//! map) and `sdu run` (the controller daemon with its Modbus client, clock and command
//! script) as two processes, for the load-change and twist worlds. The criteria are those
//! of `sdu sil` for the same scenarios, judged on the HIL's ground-truth log.
//!
//! In lock step (`--lockstep` on both): the controller's loop runs on a simulated clock and
//! the twin advances one controller tick per heartbeat before it answers the write, so the
//! two processes exchange over real TCP, through the real client, server and register map,
//! and yet the run does not depend on the machine's load: the tests judge the controller
//! and the link, not the host. Two runs of one world give the same ground truth byte for
//! byte (tested).
//!
//! Differences from the in-process SIL, and why the bounds still apply: the controller
//! ticks at 100 Hz here (`sdu run`'s default, a rate a real S7-1200 link sustains; `sdu
//! sil` at 100 Hz passes both scenarios, docs/io.md), the PLC cycles at 1 kHz between the
//! controller's ticks, and the sensor image is the one of the last PLC cycle. The
//! load-change run lasts 20 s of the reduced form's 27 (levelling settles within about 5 s
//! of the load).
//!
//! The same runs against the wall clock (each process paced by its own clock, as on the
//! vehicle) judge the host as much as the code — on a loaded 2-core machine an exchange now
//! and then misses its 4 ms timeout — so they are opt-in:
//! `cargo test -p sdu-cli --test e2e -- --ignored wall_clock`. They bridge single lost
//! frames (`io.modbus.hold_s` = 50 ms). What a lasting outage does is tested in
//! `crates/hil/tests/link_faults.rs`.

use crate::common::{TempDir, sdu};
use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};

/// How the two processes keep time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Pacing {
    /// One simulated clock (`--lockstep` on both), the controller at 100 Hz exchanging with
    /// the PLC at this rate \[Hz\] (`sdu run --io-rate-hz`; the HIL's `--rate-hz`).
    LockStep(u32),
    /// Each its own wall clock.
    WallClock,
}

/// The lock step at sdu run's defaults: an exchange every 10 ms tick.
const LOCK_STEP: Pacing = Pacing::LockStep(100);

/// Start `sdu hil serve` on a free loopback port; returns the child and its address.
fn serve(pacing: Pacing, args: &[&str]) -> (Child, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_sdu"))
        .args(["hil", "serve", "--listen", "127.0.0.1:0"])
        .args(match pacing {
            Pacing::LockStep(hz) => {
                vec!["--lockstep".to_string(), "--rate-hz".into(), hz.to_string()]
            }
            Pacing::WallClock => vec![],
        })
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start sdu hil serve");
    let mut out = BufReader::new(child.stdout.take().expect("stdout"));
    let mut line = String::new();
    out.read_line(&mut line).expect("first line");
    let addr = line
        .trim()
        .strip_prefix("listening on ")
        .unwrap_or_else(|| panic!("unexpected first line {line:?}"))
        .to_string();
    // Keep draining stdout so the server never blocks on a full pipe.
    std::thread::spawn(move || for _ in out.lines() {});
    (child, addr)
}

fn finish(mut child: Child) {
    let status = child.wait().expect("hil exit");
    let mut err = String::new();
    if let Some(mut e) = child.stderr.take() {
        use std::io::Read;
        let _ = e.read_to_string(&mut err);
    }
    assert!(status.success(), "sdu hil serve: {status:?}\n{err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// The ground-truth log: header and rows.
fn truth(path: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut rd = csv::Reader::from_path(path).expect("truth log");
    let header: Vec<String> = rd
        .headers()
        .expect("header")
        .iter()
        .map(String::from)
        .collect();
    let rows = rd
        .records()
        .map(|r| {
            r.expect("row")
                .iter()
                .map(|c| c.parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

const CORNERS: [&str; 4] = ["fl", "fr", "rl", "rr"];

/// `sdu run` against `addr` for `duration_s` at 100 Hz, recording to `record`; checks a
/// clean end: no fault, and no failed exchange in lock step (every failed one bridged
/// against the wall clock).
fn run_controller(pacing: Pacing, addr: &str, commands: &str, duration_s: &str, record: &str) {
    let io = format!("modbus://{addr}");
    let mut args = vec![
        "run",
        "--io",
        &io,
        "--commands",
        commands,
        "--duration",
        duration_s,
        "--record",
        record,
    ];
    let io_hz = match pacing {
        Pacing::LockStep(hz) => hz.to_string(),
        Pacing::WallClock => String::new(),
    };
    match pacing {
        Pacing::LockStep(_) => args.extend(["--lockstep", "--io-rate-hz", &io_hz]),
        Pacing::WallClock => args.extend(["--set", "io.modbus.hold_s=0.05"]),
    }
    let r = sdu(&args);
    r.expect_code(0)
        .stdout_has(&["ended: Duration", "faults [],"]);
    // "…, F failed (B bridged; …), …": none in lock step, every one bridged otherwise.
    let counts = r
        .stdout
        .split_once(" exchanges, ")
        .and_then(|(_, rest)| rest.split_once(" bridged;"))
        .and_then(|(c, _)| c.split_once(" failed ("))
        .unwrap_or_else(|| panic!("no link counters in:\n{}", r.stdout));
    match pacing {
        Pacing::LockStep(_) => {
            assert_eq!(counts, ("0", "0"), "failed exchanges:\n{}", r.stdout);
        }
        Pacing::WallClock => {
            assert_eq!(counts.0, counts.1, "unbridged link failures:\n{}", r.stdout);
        }
    }
    assert!(
        !r.stdout.contains("state Fault"),
        "the controller ended in a fault:\n{}",
        r.stdout
    );
}

#[test]
fn load_change_levels_over_modbus_as_in_the_sil() {
    crate::common::shared(|| load_change(LOCK_STEP));
}

/// A PLC too slow for a read and a write in a 10 ms tick (one of its own 10 ms cycles per
/// answer) is exchanged with at 25 Hz; the controller keeps its 100 Hz (docs/io.md).
#[test]
fn load_change_levels_with_the_plc_exchanged_at_25_hz() {
    crate::common::shared(|| load_change(Pacing::LockStep(25)));
}

#[test]
#[ignore = "wall clock: judges the host's scheduling too; cargo test -p sdu-cli --test e2e -- --ignored wall_clock"]
fn wall_clock_load_change_levels_over_modbus_as_in_the_sil() {
    crate::common::alone(|| load_change(Pacing::WallClock));
}

#[test]
fn twist_every_wheel_keeps_contact_over_modbus_as_in_the_sil() {
    crate::common::shared(|| {
        twist(LOCK_STEP);
    });
}

#[test]
fn twist_keeps_every_wheel_in_contact_with_the_plc_exchanged_at_25_hz() {
    crate::common::shared(|| {
        twist(Pacing::LockStep(25));
    });
}

#[test]
#[ignore = "wall clock: judges the host's scheduling too; cargo test -p sdu-cli --test e2e -- --ignored wall_clock"]
fn wall_clock_twist_every_wheel_keeps_contact_over_modbus_as_in_the_sil() {
    crate::common::alone(|| {
        twist(Pacing::WallClock);
    });
}

#[test]
fn a_lock_step_run_is_the_same_run_twice_byte_for_byte() {
    crate::common::shared(|| {
        let (a, b) = (twist(LOCK_STEP), twist(LOCK_STEP));
        assert!(a.len() > 10_000, "a ground truth of {} bytes", a.len());
        assert!(a == b, "two lock-step runs of the twist world differ");
    });
}

fn load_change(pacing: Pacing) {
    {
        let d = TempDir::new("hil-load-change");
        let (cmds, log) = (d.path("lc.txt"), d.path("truth.csv"));
        let (hil, addr) = serve(
            pacing,
            &[
                "--scenario",
                "load-change",
                "--commands-out",
                &cmds,
                "--log",
                &log,
                "--duration",
                "21",
            ],
        );
        let rec = d.path("run.mcap");
        // 20 s of the reduced form's 27: room for a second correction after an overshoot.
        run_controller(pacing, &addr, &cmds, "20", &rec);
        finish(hil);
        // The run replays: the controller on the recorded inputs and time steps writes what it
        // wrote on the vehicle, tick by tick.
        sdu(&["replay", &rec])
            .expect_code(0)
            .stdout_has(&["ticks replayed", "every output as recorded"]);
        let (h, rows) = truth(&log);
        let (t, payload) = (col(&h, "t_s"), col(&h, "payload_kg"));
        let strokes: Vec<usize> = CORNERS
            .iter()
            .map(|c| col(&h, &format!("stroke_{c}_m")))
            .collect();
        // The 400 kg went on (the world's plant event).
        assert!(rows.iter().any(|r| r[payload] == 400.0));
        let cfg = sdu_config::Config::thesis_default().expect("default");
        let deadband = cfg
            .number("control.levelling.deadband_m")
            .expect("deadband");
        let timeout = cfg.number("control.levelling.timeout_s").expect("timeout");
        // The SIL's criteria: settled inside the deadband within the levelling timeout, and the
        // final error inside the deadband — every corner.
        let last = rows.last().expect("rows");
        for &s in &strokes {
            let timeline: Vec<String> = rows
                .iter()
                .step_by(100)
                .map(|r| format!("{:.0}s:{:.1}mm", r[t], r[s] * 1e3))
                .collect();
            assert!(
                last[s].abs() <= deadband,
                "final error {} m; {}",
                last[s],
                timeline.join(" ")
            );
        }
        let load_at = rows
            .iter()
            .find(|r| r[payload] == 400.0)
            .map(|r| r[t])
            .expect("load time");
        let last_outside = rows
            .iter()
            .filter(|r| strokes.iter().any(|&s| r[s].abs() > deadband))
            .map(|r| r[t])
            .fold(load_at, f64::max);
        let settle = last_outside - load_at;
        assert!(settle <= timeout, "settled after {settle} s");
        // And it did have something to do: the load compressed the struts beyond the deadband.
        assert!(last_outside > load_at, "the load never left the deadband");
        // The PLC watchdog held the outputs safe until the controller's heartbeat came, released
        // them while it ran, and zeroed them again once `sdu run` had ended (its last second).
        let wd = col(&h, "watchdog_tripped");
        assert_eq!(rows[0][wd], 1.0, "safe before the first heartbeat");
        assert!(
            rows.iter()
                .filter(|r| (1.0..19.0).contains(&r[t]))
                .all(|r| r[wd] == 0.0),
            "released while the controller ran"
        );
        assert_eq!(
            last[col(&h, "watchdog_tripped")],
            1.0,
            "tripped after it stopped"
        );
    }
}

/// The twist world over Modbus; its ground-truth log, as written.
fn twist(pacing: Pacing) -> Vec<u8> {
    {
        let d = TempDir::new("hil-twist");
        let (cmds, log) = (d.path("tw.txt"), d.path("truth.csv"));
        let (hil, addr) = serve(
            pacing,
            &[
                "--scenario",
                "twist",
                "--commands-out",
                &cmds,
                "--log",
                &log,
                "--log-rate-hz",
                "1000",
                "--duration",
                "13",
            ],
        );
        run_controller(pacing, &addr, &cmds, "12.2", &d.path("run.mcap"));
        finish(hil);
        let (h, rows) = truth(&log);
        let x = col(&h, "x_m");
        let last = rows.last().expect("rows");
        // It drove over both features (plate 1–2 m, pit 3–4 m ahead of the FL wheel).
        assert!(last[x] > 4.5, "drove {} m", last[x]);
        for c in CORNERS {
            let f = col(&h, &format!("contact_{c}_n"));
            let min = rows.iter().map(|r| r[f]).fold(f64::INFINITY, f64::min);
            assert!(
                min > 0.0,
                "{c}: a wheel left the floor (least contact force {min} N)"
            );
        }
        std::fs::read(&log).expect("the ground truth")
    }
}

#[test]
fn sdu_run_refuses_what_cannot_work_naming_the_flag() {
    use crate::common::bad_input;
    bad_input(
        &["run", "--io", "tcp://127.0.0.1:502"],
        &["--io", "modbus://HOST:PORT"],
    );
    bad_input(
        &["run", "--io", "modbus://127.0.0.1"],
        &["--io", "port is missing"],
    );
    bad_input(
        &["run", "--io", "modbus://no-such-host.invalid:502"],
        &["--io"],
    );
    // Nothing listens on a port just freed: unreachable is bad input, not a crash.
    let free = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .expect("a free port");
    bad_input(
        &["run", "--io", &format!("modbus://{free}")],
        &["--io", "cannot connect"],
    );
    bad_input(
        &["run", "--io", "modbus://127.0.0.1:502", "--rate-hz", "150"],
        &["--rate-hz 150", "multiples of 100 Hz"],
    );
    bad_input(
        &["run", "--io", "modbus://192.0.2.10:502", "--lockstep"],
        &["--lockstep", "loopback", "faster than time passes"],
    );
    bad_input(
        &[
            "run",
            "--io",
            "modbus://127.0.0.1:502",
            "--lockstep",
            "--lockstep-timeout",
            "0",
        ],
        &["--lockstep-timeout 0", "0.001 to 600"],
    );
    bad_input(
        &[
            "run",
            "--io",
            "modbus://127.0.0.1:502",
            "--lockstep",
            "--realtime",
        ],
        &["--lockstep with --realtime"],
    );
    bad_input(
        &[
            "run",
            "--io",
            "modbus://127.0.0.1:502",
            "--lockstep",
            "--set",
            "io.modbus.timeout_s=0.5",
        ],
        &["io.modbus.timeout_s (set by --set", "--lockstep-timeout"],
    );
    bad_input(
        &[
            "run",
            "--io",
            "modbus://127.0.0.1:502",
            "--lockstep",
            "--set",
            "io.modbus.hold_s=0.05",
        ],
        &["io.modbus.hold_s = 0.05 with --lockstep", "wall clock"],
    );
    bad_input(
        &["run", "--io", "modbus://127.0.0.1:502", "--rate-hz", "1000"],
        &[
            "--rate-hz 1000",
            "io.modbus.timeout_s",
            "--io-rate-hz 111.1",
            "the tick rate over 9 or more",
        ],
    );
    // A PLC that needs 5 ms an answer at 100 Hz: exchange at 50 Hz (the rate given is not
    // what is suggested, and lower exchange rates are allowed).
    bad_input(
        &[
            "run",
            "--io",
            "modbus://127.0.0.1:502",
            "--set",
            "io.modbus.timeout_s=0.005",
        ],
        &["--io-rate-hz 50 or lower", "keeps its 100 Hz"],
    );
    for bad in ["30", "0", "200", "-25", "nan", "5"] {
        bad_input(
            &["run", "--io", "modbus://127.0.0.1:502", "--io-rate-hz", bad],
            &["--io-rate-hz", "whole number of controller ticks"],
        );
    }
    bad_input(
        &[
            "run",
            "--io",
            "modbus://127.0.0.1:502",
            "--rate-hz",
            "100",
            "--udp",
            "0.0.0.0:7010",
        ],
        &["--udp", "loopback only"],
    );
    let d = TempDir::new("run-bad-script");
    let script = d.file_arg("bad.txt", "0s:vx=0\n1s:jump\n");
    bad_input(
        &[
            "run",
            "--io",
            "modbus://127.0.0.1:502",
            "--rate-hz",
            "100",
            "--commands",
            &script,
        ],
        &["--commands", "unknown action `jump`", "column"],
    );
    bad_input(
        &["hil", "serve", "--scenario", "nope"],
        &[
            "invalid value 'nope' for '--scenario",
            "possible values: bump",
        ],
    );
    bad_input(
        &["hil", "serve", "--lockstep", "--rate-hz", "300"],
        &["--rate-hz 300", "whole number of PLC cycles"],
    );
    // The suggestion works for the cycle configured (3 ms: 3 cycles, 111.1 Hz).
    bad_input(
        &[
            "hil",
            "serve",
            "--lockstep",
            "--set",
            "io.plc.cycle_s=0.003",
        ],
        &["--rate-hz 100", "e.g. --rate-hz 111.1"],
    );
}

#[test]
fn sigterm_writes_the_safe_outputs_then_everything_off_and_exits_0() {
    crate::common::shared(|| {
        use sdu_hal::UnitOutputs;
        // The PLC's side in this process: a register bank in lock step, so the test reads
        // what the controller wrote last; a PLC program of a few lines answers each image
        // with the unit at rest and the heartbeat echoed (as `docs/io.md` asks of the PLC).
        let (server, bank, _plc) = bank_plc(true);
        let io = *sdu_config::Config::thesis_default().expect("default").io();
        let (_, ospan) = io.map.images();
        let decode = move |r: &[u16]| {
            let at = usize::from(ospan.start);
            io.map
                .decode_outputs(ospan.start, &r[at..at + ospan.count as usize])
        };
        let addr = server.addr();
        // In lock step: the ticks follow each other at once, none can miss its timeout.
        let child = Command::new(env!("CARGO_BIN_EXE_sdu"))
            .args(["run", "--lockstep", "--io", &format!("modbus://{addr}")])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start sdu run");
        let heartbeat = || bank.with(|r| decode(r));
        // Running: the heartbeat moves.
        let t0 = std::time::Instant::now();
        while heartbeat().1 < 20 {
            assert!(t0.elapsed().as_secs() < 60, "the controller never wrote");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        let killed = Command::new("kill")
            .args(["-TERM", &child.id().to_string()])
            .status()
            .expect("kill");
        assert!(killed.success());
        let out = child.wait_with_output().expect("exit");
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{stdout}\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(stdout.contains("ended: StopRequested"), "{stdout}");
        // Exit 0 is "not in Fault" (the command timeout of a run with no commands is a
        // controlled stop, no fault state).
        assert!(!stdout.contains("state Fault"), "{stdout}");
        let (last, _) = heartbeat();
        assert_eq!(last, [UnitOutputs::OFF; 4], "everything off at the end");
        server.stop().expect("server");
    })
}

#[test]
fn a_sil_recording_replays_identically_and_another_parameter_set_differs() {
    let d = TempDir::new("sil-record");
    sdu(&[
        "sil",
        "--scenario",
        "load-change",
        "--record",
        "--out",
        &d.arg(""),
    ])
    .expect_code(0)
    .stdout_has(&["recorded 1 run(s)"]);
    let file = d.path("load-change/run-0.mcap");
    sdu(&["replay", &file])
        .expect_code(0)
        .stdout_has(&["27000 ticks replayed", "every output as recorded"]);
    // Another damping law acts differently on the same inputs.
    sdu(&["replay", &file, "--set", "control.damping.law=passive"])
        .expect_code(1)
        .stdout_has(&["first difference at tick"]);
    crate::common::bad_input(&["replay", &d.file_arg("x.mcap", "not mcap")], &["x.mcap"]);
}

/// A PLC stand-in in this process: a register bank served on loopback, in lock step with a
/// thread that answers each written image with the unit at rest — echoing the heartbeat
/// when `echo` — and keeps every write. Returns the server, the bank and the thread.
pub(crate) fn bank_plc(
    echo: bool,
) -> (
    sdu_io::server::Background,
    sdu_io::server::RegisterBank,
    std::thread::JoinHandle<()>,
) {
    use sdu_io::server::{BankEvent, RegisterBank};
    use sdu_io::{Inputs, PanelInputs, PlcState};
    let io = *sdu_config::Config::thesis_default().expect("default").io();
    let bank = RegisterBank::default();
    bank.log_writes(true);
    let (ispan, ospan) = io.map.images();
    let events = bank.lock_step((u32::from(ospan.start) + ospan.count - 1) as u16);
    let b = bank.clone();
    let plc = std::thread::spawn(move || {
        let mut inputs = Inputs {
            units: [sdu_hal::UnitInputs::at_rest(5.0); 4],
            panel: PanelInputs::default(),
            plc: PlcState::default(),
        };
        let publish = |inputs: &Inputs| {
            b.with(|r| {
                let at = usize::from(ispan.start);
                io.map
                    .encode_inputs(ispan.start, &mut r[at..at + ispan.count as usize], inputs);
            });
        };
        publish(&inputs);
        while let Ok(e) = events.recv() {
            if let BankEvent::ImageWritten { done } = e {
                if echo {
                    inputs.plc.heartbeat_echo = b.with(|r| {
                        let at = usize::from(ospan.start);
                        io.map
                            .decode_outputs(ospan.start, &r[at..at + ospan.count as usize])
                            .1
                    });
                }
                publish(&inputs);
                let _ = done.send(());
            }
        }
    });
    let listener = std::net::TcpListener::bind("127.0.0.1:0").expect("bind");
    let server = sdu_io::server::Background::start(listener, bank.clone()).expect("serve");
    (server, bank, plc)
}

/// The JSON lines of `sdu run --log-format json` on stderr.
fn log_lines(stderr: &str) -> Vec<serde_json::Value> {
    stderr
        .lines()
        .filter(|l| l.starts_with('{'))
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

#[test]
fn a_plc_that_never_echoes_the_heartbeat_stops_the_vehicle_and_the_run_exits_1_saying_so() {
    crate::common::shared(|| {
        let (server, _bank, _plc) = bank_plc(false);
        let r = sdu(&[
            "run",
            "--lockstep",
            "--io",
            &format!("modbus://{}", server.addr()),
            "--duration",
            "0.5",
            "--log-format",
            "json",
        ]);
        r.expect_code(1)
            .stdout_has(&["state Fault", "PlcHeartbeatLost"]);
        let lines = log_lines(&r.stderr);
        // (With no command script the command timeout is raised too, a controlled stop.)
        let raised = lines
            .iter()
            .find(|l| {
                l["fields"]["kind"] == "fault_raised"
                    && l["fields"]["message"]
                        .as_str()
                        .is_some_and(|m| m.contains("PlcHeartbeatLost"))
            })
            .unwrap_or_else(|| panic!("no PlcHeartbeatLost in the log:\n{}", r.stderr));
        assert_eq!(raised["level"], "ERROR", "{raised}");
        let msg = raised["fields"]["message"].as_str().expect("message");
        assert!(
            msg.contains("PlcHeartbeatLost") && msg.contains("immediate_stop"),
            "{msg}"
        );
        // Bound 5 ticks: the sixth image without an echo is the fault (tick 6, 60 ms).
        assert_eq!(raised["fields"]["tick"], 6, "{raised}");
        assert!(
            lines.iter().any(|l| l["fields"]["kind"] == "state"
                && l["fields"]["message"]
                    .as_str()
                    .is_some_and(|m| m.ends_with("Fault"))),
            "{}",
            r.stderr
        );
        server.stop().expect("server");
    })
}

#[test]
fn a_dry_run_reads_and_steps_and_writes_nothing() {
    crate::common::shared(|| {
        let (server, bank, _plc) = bank_plc(true);
        let d = TempDir::new("dry-run");
        let rec = d.path("dry.mcap");
        // In lock step: every tick runs (on the wall clock a loaded machine skips some).
        let r = sdu(&[
            "run",
            "--lockstep",
            "--io",
            &format!("modbus://{}", server.addr()),
            "--dry-run",
            "--duration",
            "0.3",
            "--record",
            &rec,
        ]);
        r.expect_code(0)
            .stdout_has(&["dry run: 32 output frames withheld", "ended: Duration"]);
        assert!(
            bank.take_writes().is_empty(),
            "nothing may reach the PLC in a dry run"
        );
        // What it would have written is recorded, and replays.
        sdu(&["replay", &rec])
            .expect_code(0)
            .stdout_has(&["30 ticks replayed"]);
        // With the exchange on its own thread (a lower I/O rate, the wall clock) too: the
        // thread only reads (how many ticks ran is the machine's business, not judged).
        let r = sdu(&[
            "run",
            "--io",
            &format!("modbus://{}", server.addr()),
            "--dry-run",
            "--io-rate-hz",
            "25",
            "--duration",
            "0.3",
        ]);
        assert!(
            r.stdout.contains("nothing written to the PLC"),
            "{}",
            r.stdout
        );
        assert!(
            bank.take_writes().is_empty(),
            "nothing may reach the PLC in a dry run at a lower I/O rate"
        );
        server.stop().expect("server");
    })
}

#[test]
fn sdu_run_and_replay_refuse_to_replace_their_inputs_and_impossible_durations() {
    use crate::common::bad_input;
    let d = TempDir::new("run-same-file");
    let script = d.file_arg("c.txt", "0s:vx=0\n");
    let io = ["run", "--io", "modbus://127.0.0.1:502"];
    for extra in [
        vec!["--commands", &script, "--record", &script],
        vec!["--commands", &script, "--stats", &script],
    ] {
        let args: Vec<&str> = io.iter().copied().chain(extra).collect();
        bad_input(&args, &["the same file as --commands", "would be replaced"]);
    }
    let both = d.path("r.mcap");
    bad_input(
        &[&io[..], &["--record", &both, "--stats", &both]].concat(),
        &["--record", "the same file as --stats"],
    );
    // The place of --stats is checked before the run, as --record's is.
    bad_input(
        &[&io[..], &["--stats", "/nonexistent-sdu-dir/s.json"]].concat(),
        &["--stats /nonexistent-sdu-dir/s.json"],
    );
    for long in ["1e20", "1e300", "2e10"] {
        bad_input(
            &[&io[..], &["--duration", long]].concat(),
            &["--duration", "at most 1e10"],
        );
    }
    // replay: the trace onto the recording, and a FIFO (which must not block).
    let rec = d.file_arg("x.csv", "not a recording");
    bad_input(
        &["replay", &rec, "--out", &rec],
        &["the same file as the recording"],
    );
    let fifo = d.path("f.mcap");
    let made = Command::new("mkfifo").arg(&fifo).status().expect("mkfifo");
    assert!(made.success());
    bad_input(&["replay", &fifo], &["not a regular file"]);
}

#[test]
fn a_closed_log_pipe_does_not_stop_the_daemon_it_ends_with_its_safe_outputs() {
    crate::common::shared(|| {
        let (server, bank, _plc) = bank_plc(true);
        let mut child = Command::new(env!("CARGO_BIN_EXE_sdu"))
            .args([
                "run",
                "--lockstep",
                "--io",
                &format!("modbus://{}", server.addr()),
                "--duration",
                "2",
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start sdu run");
        // The log's reader goes away at once: every line written after is a closed pipe.
        drop(child.stderr.take());
        let out = child.wait_with_output().expect("exit");
        assert_ne!(out.status.code(), Some(101), "a panic");
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(stdout.contains("ended: Duration"), "{stdout}");
        let writes = bank.take_writes();
        let io = *sdu_config::Config::thesis_default().expect("default").io();
        let (_, ospan) = io.map.images();
        let last = writes.last().expect("writes");
        let (o, _) = io.map.decode_outputs(ospan.start, &last.1);
        assert_eq!(
            o,
            [sdu_hal::UnitOutputs::OFF; 4],
            "everything off at the end"
        );
        server.stop().expect("server");
    })
}

#[test]
fn sdu_run_counts_the_udp_commands_it_accepted_and_rejected() {
    crate::common::shared(|| {
        let (server, _bank, _plc) = bank_plc(true);
        let udp = std::net::UdpSocket::bind("127.0.0.1:0").expect("a free port");
        let port = udp.local_addr().expect("addr").port();
        drop(udp);
        let child = Command::new(env!("CARGO_BIN_EXE_sdu"))
            .args([
                "run",
                "--io",
                &format!("modbus://{}", server.addr()),
                "--udp",
                &format!("127.0.0.1:{port}"),
                "--duration",
                "3",
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start sdu run");
        let tx = std::net::UdpSocket::bind("127.0.0.1:0").expect("bind");
        // Sent until the run ends; whatever arrives is counted, one way or the other.
        let to = format!("127.0.0.1:{port}");
        let mut sent = 0;
        while sent < 40 {
            let _ = tx.send_to(br#"{"vx_m_s": 0.1}"#, &to);
            let _ = tx.send_to(b"notjson", &to);
            let _ = tx.send_to(br#"{"vx_m_s": 0.1, "speed": 3}"#, &to);
            sent += 1;
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        let out = child.wait_with_output().expect("exit");
        let stdout = String::from_utf8_lossy(&out.stdout);
        let line = stdout
            .lines()
            .find(|l| l.starts_with("UDP commands: "))
            .unwrap_or_else(|| panic!("no UDP count:\n{stdout}"));
        let n: Vec<u64> = line
            .split(|c: char| !c.is_ascii_digit())
            .filter_map(|w| w.parse().ok())
            .collect();
        // Two bad datagrams for every good one that arrived (the first ones may come
        // before the socket is bound: those are lost, not counted).
        assert!(n[0] > 0 && n[1] > 0, "{line}");
        assert!(n[1] >= n[0] && n[1] <= 2 * n[0] + 2, "{line}");
        server.stop().expect("server");
    })
}

/// `--public` serves the register bank on a non-loopback address and says on stderr what it
/// exposes (without it the address is refused: the bad-input matrix).
#[test]
fn public_serves_on_every_interface_saying_what_it_exposes() {
    let r = sdu(&[
        "hil",
        "serve",
        "--listen",
        "0.0.0.0:0",
        "--public",
        "--duration",
        "0.05",
    ]);
    r.expect_code(0).stderr_has(&[
        "warning: --public",
        "unauthenticated Modbus TCP register bank",
        "move the twin",
    ]);
    assert!(
        r.stdout.starts_with("listening on 0.0.0.0:"),
        "{}",
        r.stdout
    );
}
