//! Commissioning (`sdu_io::commission`) against the PLC's side (`sdu_io::server`) over
//! loopback TCP: both images read back in every word order, a jog's frames as the PLC
//! receives them (the server keeps every write, so nothing depends on how fast a test polls),
//! the refusal while another master's heartbeat moves, and the stop when one starts
//! mid-jog. No wall-clock durations are judged: the checks are on what was written.

use sdu_hal::UnitOutputs;
use sdu_io::commission::{self, ForceError, Jog, Line, RegisterClient};
use sdu_io::server::{Background, RegisterBank};
use sdu_io::{IoParams, WordOrder};
use std::net::TcpListener;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

fn defaults() -> IoParams {
    sdu_io::IoParams::THESIS
}

/// A generous timeout: a loaded machine must not turn a round trip into a failure.
const TIMEOUT: Duration = Duration::from_secs(5);

fn serve() -> (Background, RegisterBank) {
    let bank = RegisterBank::default();
    let l = TcpListener::bind("127.0.0.1:0").expect("bind");
    (Background::start(l, bank.clone()).expect("serve"), bank)
}

fn client(server: &Background, io: &IoParams) -> RegisterClient {
    RegisterClient::connect(server.addr(), io.modbus.unit_id, TIMEOUT).expect("connect")
}

/// The output frames written, decoded: (heartbeat, the four units' outputs).
fn frames(bank: &RegisterBank, io: &IoParams) -> Vec<(u16, [UnitOutputs; 4])> {
    let (_, outs) = io.map.images();
    bank.take_writes()
        .into_iter()
        .filter(|(start, words)| *start == outs.start && words.len() == outs.count as usize)
        .map(|(start, words)| {
            let (o, hb) = io.map.decode_outputs(start, &words);
            (hb, o)
        })
        .collect()
}

#[test]
fn a_snapshot_reads_both_images_in_either_word_order() {
    let (server, bank) = serve();
    for order in [WordOrder::HighFirst, WordOrder::LowFirst] {
        let mut io = defaults();
        io.map.word_order = order;
        let (ins, outs) = io.map.images();
        let mut inputs = sdu_io::Inputs {
            units: [sdu_hal::UnitInputs::at_rest(3.0); 4],
            panel: sdu_io::PanelInputs::default(),
            plc: sdu_io::PlcState::default(),
        };
        inputs.units[2].hall_count = -70_000;
        let mut written = [UnitOutputs::IMMEDIATE_STOP; 4];
        written[1].fill_valve = true;
        bank.with(|r| {
            let i = usize::from(ins.start);
            io.map
                .encode_inputs(ins.start, &mut r[i..i + ins.count as usize], &inputs);
            let o = usize::from(outs.start);
            io.map.encode_outputs(
                outs.start,
                &mut r[o..o + outs.count as usize],
                &written,
                4321,
            );
        });
        let mut c = client(&server, &io);
        let s = commission::snapshot(&mut c, &io.map, true).expect("read");
        assert_eq!(s.inputs.units[2].hall_count, -70_000, "{order:?}");
        assert!((s.inputs.units[0].pot_v - 3.0).abs() < 1e-3);
        assert_eq!(s.heartbeat, 4321);
        assert!(s.outputs[1].fill_valve && !s.outputs[0].fill_valve);
        assert!(s.outputs[3].brake_high);
    }
}

#[test]
fn a_valve_jog_holds_the_line_with_a_moving_heartbeat_then_writes_the_safe_image() {
    let (server, bank) = serve();
    let io = defaults();
    let mut c = client(&server, &io);
    bank.log_writes(true);
    let jog = Jog::Line {
        line: Line::FillValve,
        on: true,
        duration_s: 0.1,
    };
    let hold = jog.check(&io.plc).expect("valid jog");
    let stop = AtomicBool::new(false);
    let hb = commission::idle_heartbeat(&mut c, &io.map, Duration::from_millis(30)).expect("idle");
    let r = commission::force(
        &mut c,
        &io.map,
        2,
        &jog,
        hold,
        commission::frame_period(&io.plc),
        hb,
        &stop,
    )
    .expect("jog");
    let f = frames(&bank, &io);
    assert_eq!(f.len() as u64, r.frames + commission::SAFE_FRAMES);
    // The heartbeat advances by one every frame, from the one found.
    for (k, (h, _)) in f.iter().enumerate() {
        assert_eq!(*h, hb.wrapping_add(1 + k as u16));
    }
    assert_eq!(r.last_heartbeat, f.last().expect("frames").0);
    let (forced, safe) = f.split_at(r.frames as usize);
    for (_, o) in forced {
        for (u, unit) in o.iter().enumerate() {
            let mut want = UnitOutputs::IMMEDIATE_STOP;
            want.fill_valve = u == 2;
            assert_eq!(*unit, want, "unit {u}");
        }
    }
    for (_, o) in safe {
        assert_eq!(*o, [UnitOutputs::IMMEDIATE_STOP; 4]);
    }
    assert!(!r.stopped);
}

#[test]
fn a_burst_goes_out_once_in_the_first_frame_in_its_direction() {
    let (server, bank) = serve();
    let io = defaults();
    let mut c = client(&server, &io);
    bank.log_writes(true);
    let jog = Jog::Pulses {
        pulses: 40,
        rate_steps_per_s: 800,
        closing: true,
    };
    let hold = jog.check(&io.plc).expect("valid");
    // 40 pulses at no less than the 500 steps/s start/stop rate, plus the watchdog time.
    assert!(hold >= Duration::from_secs_f64(40.0 / 500.0 + io.plc.watchdog_timeout_s));
    let stop = AtomicBool::new(false);
    let r = commission::force(
        &mut c,
        &io.map,
        0,
        &jog,
        hold,
        commission::frame_period(&io.plc),
        0,
        &stop,
    )
    .expect("jog");
    let f = frames(&bank, &io);
    assert!(r.frames >= 2, "the heartbeat kept while the burst runs");
    let pulses: u32 = f.iter().map(|(_, o)| u32::from(o[0].stepper_pulses)).sum();
    assert_eq!(pulses, 40, "one burst");
    assert_eq!(f[0].1[0].stepper_pulses, 40);
    assert_eq!(f[0].1[0].stepper_rate_steps_per_s, 800.0);
    for (_, o) in &f[..r.frames as usize] {
        assert!(o[0].stepper_closing && o[0].stepper_enable);
        assert_eq!(o[1], UnitOutputs::IMMEDIATE_STOP);
    }
    assert_eq!(f.last().expect("safe").1, [UnitOutputs::IMMEDIATE_STOP; 4]);
}

#[test]
fn a_moving_heartbeat_refuses_the_jog_and_a_master_that_starts_stops_it() {
    let (server, bank) = serve();
    let io = defaults();
    let hb_at = usize::from(io.map.outputs_start + io.map.vehicle_outputs.heartbeat);
    // Another master: the heartbeat +1 every 2 ms.
    let run = Arc::new(AtomicBool::new(true));
    let other = {
        let (bank, run) = (bank.clone(), run.clone());
        std::thread::spawn(move || {
            while run.load(Ordering::Relaxed) {
                bank.with(|r| r[hb_at] = r[hb_at].wrapping_add(1));
                std::thread::sleep(Duration::from_millis(2));
            }
        })
    };
    let mut c = client(&server, &io);
    bank.log_writes(true);
    let e = commission::idle_heartbeat(&mut c, &io.map, commission::idle_wait(&io.plc))
        .expect_err("a controller is running");
    assert!(matches!(e, ForceError::ControllerRunning { .. }), "{e}");
    assert!(e.to_string().contains("heartbeat moving"), "{e}");
    assert!(frames(&bank, &io).is_empty(), "nothing written");
    run.store(false, Ordering::Relaxed);
    other.join().expect("thread");

    // A master that writes while the jog runs (here: the test, between two frames).
    let hb = commission::idle_heartbeat(&mut c, &io.map, Duration::from_millis(30)).expect("idle");
    let jog = Jog::Line {
        line: Line::VentValve,
        on: true,
        duration_s: 30.0,
    };
    let hold = jog.check(&io.plc).expect("valid");
    let stop = AtomicBool::new(false);
    let run = Arc::new(AtomicBool::new(true));
    let intruder = {
        let (bank, run) = (bank.clone(), run.clone());
        std::thread::spawn(move || {
            // Once the jog has written a frame, write another heartbeat until it stops.
            while bank.with(|r| r[hb_at]) == hb {
                std::thread::sleep(Duration::from_millis(1));
            }
            while run.load(Ordering::Relaxed) {
                bank.with(|r| r[hb_at] = 60_000);
                std::thread::sleep(Duration::from_millis(1));
            }
        })
    };
    let e = commission::force(
        &mut c,
        &io.map,
        1,
        &jog,
        hold,
        commission::frame_period(&io.plc),
        hb,
        &stop,
    )
    .expect_err("another master");
    run.store(false, Ordering::Relaxed);
    intruder.join().expect("thread");
    assert!(
        matches!(
            e,
            ForceError::Contended {
                found: 60_000,
                safe: true,
                ..
            }
        ),
        "{e}"
    );
    let f = frames(&bank, &io);
    assert_eq!(f.last().expect("safe").1, [UnitOutputs::IMMEDIATE_STOP; 4]);
}

#[test]
fn a_stop_request_ends_the_jog_with_the_safe_image() {
    let (server, bank) = serve();
    let io = defaults();
    let mut c = client(&server, &io);
    bank.log_writes(true);
    let jog = Jog::Line {
        line: Line::BrakeHigh,
        on: false,
        duration_s: 60.0,
    };
    let hold = jog.check(&io.plc).expect("valid");
    let stop = AtomicBool::new(true);
    let r = commission::force(
        &mut c,
        &io.map,
        3,
        &jog,
        hold,
        commission::frame_period(&io.plc),
        0,
        &stop,
    )
    .expect("jog");
    assert!(r.stopped);
    let f = frames(&bank, &io);
    assert_eq!(f.len() as u64, 1 + commission::SAFE_FRAMES);
    assert!(!f[0].1[3].brake_high);
    assert_eq!(f[2].1, [UnitOutputs::IMMEDIATE_STOP; 4]);
}

#[test]
fn jogs_that_cannot_be_done_are_refused_before_the_link() {
    let io = defaults();
    for (jog, what) in [
        (
            Jog::Line {
                line: Line::BrakeHigh,
                on: true,
                duration_s: 1.0,
            },
            "already on",
        ),
        (
            Jog::Line {
                line: Line::FillValve,
                on: true,
                duration_s: f64::NAN,
            },
            "(0, 60]",
        ),
        (
            Jog::Line {
                line: Line::FillValve,
                on: true,
                duration_s: 0.0,
            },
            "(0, 60]",
        ),
        (
            Jog::Pulses {
                pulses: 0,
                rate_steps_per_s: 100,
                closing: false,
            },
            "pulses >= 1",
        ),
        (
            Jog::Pulses {
                pulses: 65535,
                rate_steps_per_s: 1000,
                closing: false,
            },
            "at most 60 s",
        ),
    ] {
        let e = jog.check(&io.plc).expect_err("refused");
        assert!(e.to_string().contains(what), "{e}");
    }
}
