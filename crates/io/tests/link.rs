//! `ModbusUnitIo` against the PLC's side (`sdu_io::server`) over loopback TCP: the image
//! round trip by the default map, chunked requests, and the link faults (exception
//! responses, a 200 ms stall, a closed port, a killed server, a response for another unit,
//! a malformed response) — each must end as failed channels in `io_errors`, never as a
//! hang or a panic, and the link must recover.

use sdu_hal::{Channel, ChannelSet, UnitInputs, UnitIo, UnitOutputs};
use sdu_io::server::{Background, LinkFaults, RegisterBank};
use sdu_io::{Inputs, IoParams, LinkError, ModbusUnitIo, PanelInputs, PlcState};
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpListener as StdListener};
use std::time::{Duration, Instant};

fn defaults() -> IoParams {
    let mut io = sdu_io::IoParams::THESIS;
    // A generous timeout where a test is not about timeouts: a loaded test machine must not
    // turn a round trip into a fault.
    io.modbus.timeout_s = 0.5;
    io
}

/// A PLC stand-in on its own thread and runtime; dropping it (or [`Plc::kill`]) ends the
/// listener and every connection.
struct Plc {
    addr: SocketAddr,
    bank: RegisterBank,
    server: Option<Background>,
}

impl Plc {
    fn start(addr: SocketAddr, bank: RegisterBank) -> Plc {
        let listener = StdListener::bind(addr).expect("bind");
        let server = Background::start(listener, bank.clone()).expect("serve");
        Plc {
            addr: server.addr(),
            bank,
            server: Some(server),
        }
    }

    fn kill(&mut self) {
        if let Some(s) = self.server.take() {
            s.stop().expect("server");
        }
    }
}

fn localhost() -> SocketAddr {
    "127.0.0.1:0".parse().expect("address")
}

/// Distinct inputs per unit, as the PLC would serve them.
fn plc_inputs() -> Inputs {
    let mut units = [UnitInputs::at_rest(0.0); 4];
    let halls = [-5, 70_000, i32::MIN + 3, 12];
    for (u, f) in units.iter_mut().enumerate() {
        f.pot_v = 1.0 + u as f64 * 2.1;
        f.accel_v = Some(5.0 - 0.3 * u as f64);
        f.hall_count = halls[u];
        f.stepper_monitor = u % 2 == 0;
        f.stepper_alarm = u == 1;
        f.motor_fault_led = u == 3;
    }
    Inputs {
        units,
        panel: PanelInputs {
            start: true,
            reset: true,
            ..PanelInputs::default()
        },
        plc: PlcState {
            watchdog_tripped: false,
            heartbeat_echo: 77,
        },
    }
}

fn load(bank: &RegisterBank, io: &IoParams, inputs: &Inputs) {
    let (span, _) = io.map.images();
    bank.with(|regs| {
        let at = usize::from(span.start);
        io.map
            .encode_inputs(span.start, &mut regs[at..at + span.count as usize], inputs)
    });
}

fn outputs(u: usize) -> UnitOutputs {
    UnitOutputs {
        stepper_pulses: 3 + u as u16,
        stepper_rate_steps_per_s: 2000.0 + u as f64,
        stepper_closing: u % 2 == 1,
        stepper_enable: true,
        fill_valve: u == 0,
        vent_valve: u == 2,
        throttle_v: 0.5 + 2.0 * u as f64,
        motor_reverse: u == 3,
        brake_low: u == 1,
        e_lock: true,
        ..UnitOutputs::OFF
    }
}

fn lsb_v(io: &IoParams) -> f64 {
    io.map.analog.full_scale_v / f64::from(io.map.analog.raw_full_scale)
}

fn input_channels() -> ChannelSet {
    Channel::ALL
        .into_iter()
        .filter(|c| !c.is_output())
        .fold(ChannelSet::EMPTY, ChannelSet::with)
}

fn output_channels() -> ChannelSet {
    Channel::ALL
        .into_iter()
        .filter(|c| c.is_output())
        .fold(ChannelSet::EMPTY, ChannelSet::with)
}

#[test]
fn the_image_round_trips_through_the_plc_registers_by_the_default_map() {
    let io = defaults();
    let plc = Plc::start(localhost(), RegisterBank::default());
    let want = plc_inputs();
    load(&plc.bank, &io, &want);
    let mut link = ModbusUnitIo::connect(plc.addr, io.modbus, io.map, true).expect("connect");
    let got = *link.read_all();
    assert_eq!(got.panel, want.panel);
    assert_eq!(got.plc, want.plc);
    for (g, w) in got.units.iter().zip(&want.units) {
        assert!((g.pot_v - w.pot_v).abs() <= lsb_v(&io) / 2.0, "{g:?}");
        let (ga, wa) = (g.accel_v.expect("fitted"), w.accel_v.expect("fitted"));
        assert!((ga - wa).abs() <= lsb_v(&io) / 2.0);
        assert_eq!(g.hall_count, w.hall_count);
        assert_eq!(
            (g.stepper_monitor, g.stepper_alarm, g.motor_fault_led),
            (w.stepper_monitor, w.stepper_alarm, w.motor_fault_led)
        );
        assert!(g.io_errors.is_empty(), "{:?}", g.io_errors);
    }
    // Through the per-unit UnitIo, as the controller's loop uses it.
    for u in 0..4 {
        assert_eq!(link.unit(u).read_inputs(), got.units[u]);
        link.unit(u)
            .write_outputs(&outputs(u))
            .expect("representable");
    }
    link.write_all().expect("written");
    link.write_all().expect("written again");
    let (_, span) = io.map.images();
    let (written, heartbeat) = plc.bank.with(|regs| {
        let at = usize::from(span.start);
        io.map
            .decode_outputs(span.start, &regs[at..at + span.count as usize])
    });
    assert_eq!(heartbeat, 2, "+1 per write");
    for (u, w) in written.iter().enumerate() {
        let mut want = outputs(u);
        assert!((w.throttle_v - want.throttle_v).abs() <= lsb_v(&io) / 2.0);
        want.throttle_v = w.throttle_v;
        assert_eq!(*w, want, "unit {u}");
    }
    // The default map is one request each way.
    assert_eq!(link.stats().requests, 3);
    assert_eq!(link.stats().failures, 0);
}

#[test]
fn an_image_larger_than_one_request_is_read_in_chunks() {
    let mut io = defaults();
    io.map.unit_inputs_stride = 60; // four blocks: ≈ 190 registers, two reads
    io.map.outputs_start = 400;
    io.map.validate().expect("valid map");
    let plc = Plc::start(localhost(), RegisterBank::default());
    let want = plc_inputs();
    load(&plc.bank, &io, &want);
    let mut link = ModbusUnitIo::connect(plc.addr, io.modbus, io.map, true).expect("connect");
    let got = *link.read_all();
    let (span, _) = io.map.images();
    assert!(span.count > 125, "{span:?}");
    assert_eq!(link.stats().requests, u64::from(span.count.div_ceil(125)));
    for (g, w) in got.units.iter().zip(&want.units) {
        assert_eq!(g.hall_count, w.hall_count);
        assert!(g.io_errors.is_empty());
    }
}

#[test]
fn what_the_plc_cannot_represent_is_refused_by_channel_and_written_as_zero() {
    let io = defaults();
    let plc = Plc::start(localhost(), RegisterBank::default());
    let mut link = ModbusUnitIo::connect(plc.addr, io.modbus, io.map, false).expect("connect");
    let mut o = outputs(0);
    o.throttle_v = 12.0;
    let e = link.unit(0).write_outputs(&o).expect_err("above 10 V");
    assert_eq!(e, ChannelSet::EMPTY.with(Channel::Throttle));
    let failed = link.write_all().expect_err("reported again");
    assert_eq!(failed[0], ChannelSet::EMPTY.with(Channel::Throttle));
    assert!(failed[1..].iter().all(|s| s.is_empty()));
    let raw = plc
        .bank
        .with(|r| r[io.map.unit_output(0, io.map.unit_outputs.throttle) as usize]);
    assert_eq!(raw, 0);
    // And the next read lists it among the unit's errors, so the controller sees it.
    let got = link.read_all();
    assert!(got.units[0].io_errors.contains(Channel::Throttle));
    // An accelerometer that is not fitted is neither read nor a fault.
    assert_eq!(got.units[1].accel_v, None);
}

fn assert_lost(inputs: &Inputs, accel_fitted: bool) {
    let mut want = input_channels();
    if !accel_fitted {
        want = ChannelSet(want.0 & !ChannelSet::EMPTY.with(Channel::Accel).0);
    }
    assert!(
        inputs.panel.estop_open,
        "a lost panel reads as an open e-stop chain"
    );
    for u in &inputs.units {
        assert_eq!(ChannelSet(u.io_errors.0 & want.0), want, "{u:?}");
        assert!(u.pot_v.is_nan());
        assert!(u.stepper_alarm, "a lost alarm line reads active");
    }
}

#[test]
fn an_exception_response_fails_every_channel_and_the_link_recovers() {
    let mut io = defaults();
    io.modbus.reconnect_period_s = 0.0;
    let plc = Plc::start(localhost(), RegisterBank::default());
    load(&plc.bank, &io, &plc_inputs());
    let mut link = ModbusUnitIo::connect(plc.addr, io.modbus, io.map, true).expect("connect");
    plc.bank.set_faults(LinkFaults {
        exception: Some(tokio_modbus::ExceptionCode::ServerDeviceFailure),
        ..LinkFaults::default()
    });
    assert_lost(link.read_all(), true);
    assert!(
        link.last_error().is_some_and(|e| e.contains("exception")),
        "{:?}",
        link.last_error()
    );
    let failed = link.write_all().expect_err("no link");
    assert!(failed.iter().all(|s| *s == output_channels()));
    plc.bank.set_faults(LinkFaults::default());
    let got = link.read_all();
    assert!(!got.panel.estop_open);
    // The failed write of the tick before is still reported once.
    assert!(got.units[0].io_errors.any_output());
    link.write_all().expect("recovered");
    assert!(link.read_all().units.iter().all(|u| u.io_errors.is_empty()));
    // An exception is an answer: the connection was healthy and is kept.
    let s = link.stats();
    assert_eq!((s.reconnects, s.disconnects), (0, 0), "{s:?}");
    assert!(link.is_connected());
}

/// The output image as the PLC holds it: the units' outputs and the heartbeat.
fn written(bank: &RegisterBank, io: &IoParams) -> ([UnitOutputs; 4], u16) {
    let (_, span) = io.map.images();
    bank.with(|regs| {
        let at = usize::from(span.start);
        io.map
            .decode_outputs(span.start, &regs[at..at + span.count as usize])
    })
}

#[test]
fn exceptions_on_reads_only_still_let_every_tick_write_its_image() {
    let io = defaults();
    let plc = Plc::start(localhost(), RegisterBank::default());
    load(&plc.bank, &io, &plc_inputs());
    let mut link = ModbusUnitIo::connect(plc.addr, io.modbus, io.map, true).expect("connect");
    plc.bank.set_faults(LinkFaults {
        exception: Some(tokio_modbus::ExceptionCode::IllegalDataAddress),
        exception_on_reads_only: true,
        ..LinkFaults::default()
    });
    for tick in 1..=5u16 {
        assert_lost(link.read_all(), true);
        // The controller's answer to lost inputs: the safe image, on that very tick.
        for u in 0..4 {
            link.stage(u, &UnitOutputs::IMMEDIATE_STOP);
        }
        link.write_all().expect("the write is served");
        let (out, hb) = written(&plc.bank, &io);
        assert_eq!(hb, tick, "one image per tick reached the PLC");
        assert_eq!(out, [UnitOutputs::IMMEDIATE_STOP; 4]);
    }
    let s = link.stats();
    assert_eq!((s.read_failures, s.write_failures), (5, 0), "{s:?}");
    assert_eq!(s.disconnects, 0, "{s:?}");
}

#[test]
fn after_a_read_on_a_closed_connection_the_same_tick_writes_on_a_new_one() {
    let mut io = defaults();
    // However long the period, a dropped connection is reopened by the next exchange.
    io.modbus.reconnect_period_s = 60.0;
    let bank = RegisterBank::default();
    let mut plc = Plc::start(localhost(), bank.clone());
    let addr = plc.addr;
    load(&bank, &io, &plc_inputs());
    let mut link = ModbusUnitIo::connect(addr, io.modbus, io.map, true).expect("connect");
    assert!(link.read_all().units[0].io_errors.is_empty());
    link.write_all().expect("written");
    // The PLC closes the connection (its server restarts); it listens again at once.
    plc.kill();
    let _plc = Plc::start(addr, bank.clone());
    assert_lost(link.read_all(), true);
    for u in 0..4 {
        link.stage(u, &UnitOutputs::IMMEDIATE_STOP);
    }
    link.write_all()
        .expect("the same tick's write goes out on a new connection");
    assert_eq!(
        written(&bank, &io),
        ([UnitOutputs::IMMEDIATE_STOP; 4], 2),
        "the safe image reached the PLC on the tick that lost the read"
    );
    let s = link.stats();
    assert_eq!((s.disconnects, s.reconnects), (1, 1), "{s:?}");
}

#[test]
fn the_plcs_watchdog_and_a_lagging_echo_are_judged_against_the_heartbeat() {
    let mut io = defaults();
    io.modbus.echo_lag_max_ticks = 3;
    let plc = Plc::start(localhost(), RegisterBank::default());
    let mut inputs = plc_inputs();
    // Before the first heartbeat the PLC holds the outputs safe: no fault.
    inputs.plc = PlcState {
        watchdog_tripped: true,
        heartbeat_echo: 4321,
    };
    load(&plc.bank, &io, &inputs);
    let mut link = ModbusUnitIo::connect(plc.addr, io.modbus, io.map, true).expect("connect");
    link.read_all();
    assert_eq!(
        link.plc_link(),
        sdu_hal::PlcLink::HEALTHY,
        "before any heartbeat"
    );
    // A PLC that echoes every heartbeat and releases its watchdog: healthy throughout.
    for _ in 0..10 {
        link.write_all().expect("write");
        inputs.plc = PlcState {
            watchdog_tripped: false,
            heartbeat_echo: link.heartbeat(),
        };
        load(&plc.bank, &io, &inputs);
        link.read_all();
        assert_eq!(link.plc_link(), sdu_hal::PlcLink::HEALTHY);
    }
    // Its echo freezes: three ticks of lag are allowed, the fourth is the fault.
    let frozen = link.heartbeat();
    let mut lost_at = None;
    for k in 1..=6u16 {
        link.write_all().expect("write");
        link.read_all();
        if link.plc_link().heartbeat_lost && lost_at.is_none() {
            lost_at = Some(k);
        }
    }
    assert_eq!(lost_at, Some(4), "echo frozen at {frozen}");
    // Its watchdog trips (after the grace): reported.
    inputs.plc = PlcState {
        watchdog_tripped: true,
        heartbeat_echo: link.heartbeat(),
    };
    load(&plc.bank, &io, &inputs);
    link.read_all();
    assert_eq!(
        link.plc_link(),
        sdu_hal::PlcLink {
            watchdog_tripped: true,
            heartbeat_lost: false
        }
    );
}

#[test]
fn within_hold_s_a_failed_exchange_is_bridged_and_past_it_reported() {
    let mut io = defaults();
    io.modbus.hold_s = 0.03;
    // A long reconnect period: a bridged failure reconnects at once all the same.
    io.modbus.reconnect_period_s = 10.0;
    let plc = Plc::start(localhost(), RegisterBank::default());
    load(&plc.bank, &io, &plc_inputs());
    let mut link = ModbusUnitIo::connect(plc.addr, io.modbus, io.map, true).expect("connect");
    let good = *link.read_all();
    link.write_all().expect("write");
    assert!(!good.panel.estop_open && good.units.iter().all(|u| u.io_errors.is_empty()));
    // One lost frame: the last good image stands, the write is retried by the next one.
    plc.bank.set_faults(LinkFaults {
        exception: Some(tokio_modbus::ExceptionCode::ServerDeviceBusy),
        ..LinkFaults::default()
    });
    assert_eq!(*link.read_all(), good, "bridged: the last good image");
    assert!(
        link.held(),
        "a bridged read is held: the loop holds its outputs"
    );
    link.write_all().expect("a bridged write is not reported");
    let s = link.stats();
    assert_eq!((s.failures, s.bridged), (2, 2), "{s:?}");
    // The PLC answers again: the link is back on the next tick, without the 10 s wait.
    plc.bank.set_faults(LinkFaults::default());
    // Before the last good read: whatever the machine's load, the failure below cannot be
    // reported sooner than hold_s after this instant.
    let t0 = Instant::now();
    let back = *link.read_all();
    assert!(
        back.units.iter().all(|u| u.io_errors.is_empty()),
        "{back:?}"
    );
    link.write_all().expect("write");
    assert!(link.is_connected());
    // A lasting failure: bridged until hold_s after the last good exchange, then reported.
    plc.bank.set_faults(LinkFaults {
        exception: Some(tokio_modbus::ExceptionCode::ServerDeviceBusy),
        ..LinkFaults::default()
    });
    let mut reported = None;
    // A generous bound: only "reported at all" is judged, not how soon.
    while t0.elapsed() < Duration::from_secs(5) {
        let lost = link.read_all().panel.estop_open;
        let failed = link.write_all().is_err();
        if lost {
            reported.get_or_insert(t0.elapsed());
        }
        // The write's hold ends hold_s after the last good write, which came a little after
        // the last good read: it may be reported a tick later.
        if lost && failed {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(link.write_all().is_err(), "the write is past its hold too");
    let after = reported.expect("reported within 5 s");
    assert!(
        after >= Duration::from_millis(25),
        "reported after {after:?}, before hold_s"
    );
    assert_lost(link.inputs(), true);
}

#[test]
fn a_200_ms_stall_costs_one_timeout_not_the_loop() {
    let mut io = defaults();
    io.modbus.timeout_s = 0.02;
    io.modbus.reconnect_period_s = 0.0;
    let plc = Plc::start(localhost(), RegisterBank::default());
    load(&plc.bank, &io, &plc_inputs());
    let mut link = ModbusUnitIo::connect(plc.addr, io.modbus, io.map, true).expect("connect");
    plc.bank.set_faults(LinkFaults {
        stall: Some(Duration::from_millis(200)),
        ..LinkFaults::default()
    });
    // It fails by its own timeout (20 ms), not by waiting for the stalled answer (which would
    // arrive after 200 ms and read fine): judged by the outcome, not by the clock.
    assert_lost(link.read_all(), true);
    assert!(
        link.last_error()
            .is_some_and(|e| e.contains("timed out") || e.contains("deadline")),
        "{:?}",
        link.last_error()
    );
    plc.bank.set_faults(LinkFaults::default());
    let got = link.read_all();
    assert!(
        got.units.iter().all(|u| u.io_errors.is_empty()),
        "recovered"
    );
}

#[test]
fn a_closed_port_is_refused_at_connect_and_a_killed_server_is_a_lost_link() {
    let mut io = defaults();
    io.modbus.reconnect_period_s = 0.0;
    // Nothing listens on a port just freed.
    let free = StdListener::bind(localhost())
        .and_then(|l| l.local_addr())
        .expect("a free port");
    match ModbusUnitIo::connect(free, io.modbus, io.map, true) {
        Err(LinkError::Connect { addr, .. }) => assert_eq!(addr, free),
        other => panic!("expected a connect error, got {other:?}"),
    }
    let bank = RegisterBank::default();
    let mut plc = Plc::start(localhost(), bank.clone());
    let addr = plc.addr;
    load(&bank, &io, &plc_inputs());
    let mut link = ModbusUnitIo::connect(addr, io.modbus, io.map, true).expect("connect");
    assert!(link.read_all().units[0].io_errors.is_empty());
    plc.kill();
    assert_lost(link.read_all(), true);
    assert!(link.write_all().is_err());
    // Still down: every tick keeps failing (and trying), without blocking.
    assert_lost(link.read_all(), true);
    let _plc = Plc::start(addr, bank);
    let got = link.read_all();
    // The inputs are back; the write that failed while it was down is reported once more.
    assert!(
        got.units.iter().all(|u| u.io_errors == output_channels()),
        "{got:?}"
    );
    link.write_all().expect("written");
    let got = link.read_all();
    assert!(got.units.iter().all(|u| u.io_errors.is_empty()), "{got:?}");
}

/// A raw Modbus TCP responder that answers each request with `reply(request)`.
fn raw_server(reply: fn(&[u8]) -> Vec<u8>) -> SocketAddr {
    let l = StdListener::bind(localhost()).expect("bind");
    let addr = l.local_addr().expect("addr");
    std::thread::spawn(move || {
        for mut s in l.incoming().flatten() {
            loop {
                let mut head = [0u8; 7];
                if s.read_exact(&mut head).is_err() {
                    break;
                }
                let len = usize::from(u16::from_be_bytes([head[4], head[5]]));
                let mut pdu = vec![0u8; len.saturating_sub(1)];
                if s.read_exact(&mut pdu).is_err() {
                    break;
                }
                let mut req = head.to_vec();
                req.extend_from_slice(&pdu);
                if s.write_all(&reply(&req)).is_err() {
                    break;
                }
            }
        }
    });
    addr
}

/// A well-formed answer to a read-holding-registers request (all zeros), for `unit`.
fn answer(req: &[u8], unit: u8) -> Vec<u8> {
    let count = u16::from_be_bytes([req[10], req[11]]);
    let bytes = 2 * count as usize;
    let mut out = vec![req[0], req[1], 0, 0];
    out.extend_from_slice(&((3 + bytes) as u16).to_be_bytes());
    out.extend_from_slice(&[unit, 3, bytes as u8]);
    out.extend(std::iter::repeat_n(0u8, bytes));
    out
}

#[test]
fn a_response_for_another_unit_or_a_malformed_one_is_a_failed_exchange() {
    let mut io = defaults();
    io.modbus.timeout_s = 0.05;
    let wrong_unit = raw_server(|req| answer(req, req[6].wrapping_add(1)));
    let mut link = ModbusUnitIo::connect(wrong_unit, io.modbus, io.map, true).expect("connect");
    assert_lost(link.read_all(), true);
    // A reply whose length field promises more than it sends: no answer within the timeout.
    let malformed = raw_server(|req| {
        let mut a = answer(req, req[6]);
        a[5] = a[5].wrapping_add(10);
        a
    });
    let mut link = ModbusUnitIo::connect(malformed, io.modbus, io.map, true).expect("connect");
    assert_lost(link.read_all(), true);
    // Garbage: a function code that was not asked for.
    let garbage = raw_server(|req| {
        let mut a = answer(req, req[6]);
        a[7] = 0x2b;
        a
    });
    let mut link = ModbusUnitIo::connect(garbage, io.modbus, io.map, true).expect("connect");
    assert_lost(link.read_all(), true);
    // The same responder answering correctly reads fine (the checks above are not vacuous).
    let good = raw_server(|req| answer(req, req[6]));
    let mut link = ModbusUnitIo::connect(good, io.modbus, io.map, true).expect("connect");
    let got = link.read_all();
    assert!(
        !got.units[0].io_errors.contains(Channel::Pot),
        "{:?}",
        got.units[0]
    );
}
