//! The controller through a link fault, end to end: the runtime (`sdu-runtime`, as `sdu
//! run` runs it) with `ModbusUnitIo` over loopback TCP to the HIL (the twin behind the
//! register map), driving at 0.3 m/s when the PLC stalls (answers nothing), answers every
//! request with an exception, answers reads only with an exception, its server is killed
//! (and then restarted on the same port), or — through a proxy that alters the responses —
//! it answers for another unit id or with a length field that lies.
//!
//! In lock step (the default here): the runtime on a simulated clock, the twin advanced one
//! tick per heartbeat (`Hil::run_lock_step`), the fault 50 ms of simulated time; a stall is
//! a PLC that answers nothing, so each exchange of it fails by the link's timeout (0.5 s of
//! wall clock here: far above any answer's latency on a loaded machine, so nothing else
//! fails). Deterministic: what the test sees is the link and the controller, not the host.
//! The same against the wall clock (200 ms faults, the 4 ms timeout, retried when the host
//! missed a deadline outside the fault) is opt-in:
//! `cargo test -p sdu-hil --test link_faults -- --ignored wall_clock`.
//!
//! What must happen (docs/io.md, the fault table): the tick that sees the failed exchange
//! reacts with the immediate stop; every tick of the outage writes the safe outputs again,
//! and where writes can reach the PLC (reads refused, a wrong unit id or a malformed answer
//! to a write that was applied) the PLC holds the safe image from that very tick on; the link
//! comes back by itself; the vehicle does not drive again until a reset and a start (ISO
//! 3691-4: no automatic restart), though the navigation keeps commanding 0.3 m/s
//! throughout; after them it drives.

use sdu_control::fault::Reaction;
use sdu_control::vehicle::VehicleController;
use sdu_hal::UnitOutputs;
use sdu_hil::{Hil, LockStep, world_setup};
use sdu_io::ModbusUnitIo;
use sdu_io::server::{LinkFaults, RegisterBank};
use sdu_runtime::{CommandScript, MonotonicClock, RunClock, Runtime, SteppedClock};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

const STALL_FROM_S: f64 = 4.0;
const RESET_AT_S: f64 = 8.0;
const END_S: f64 = 11.0;

#[derive(Clone, Copy, Debug)]
struct Seen {
    t_s: f64,
    io_failed: bool,
    reaction: Reaction,
    outputs: [UnitOutputs; 4],
    /// The output image the PLC holds after the tick, and its heartbeat.
    at_plc: ([UnitOutputs; 4], u16),
    /// The heartbeat the tick wrote.
    heartbeat: u16,
}

/// How the two sides keep time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Pacing {
    LockStep,
    WallClock,
}

impl Pacing {
    /// How long the fault lasts.
    fn fault_s(self) -> f64 {
        match self {
            Pacing::LockStep => 0.05,
            Pacing::WallClock => 0.2,
        }
    }
}

fn safe(o: &UnitOutputs) -> bool {
    o.throttle_v == 0.0 && o.brake_high && !o.e_lock
}

/// The fault from 4 s.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Fault {
    Stall,
    Exception,
    ReadExceptions,
    ServerKilled,
    WrongUnitId,
    Malformed,
}

/// How the proxy passes the server's responses on: 0 as they are, 1 with the unit id
/// changed, 2 with a length field that promises ten bytes more than come.
type ProxyMode = Arc<std::sync::atomic::AtomicU8>;

/// A Modbus TCP proxy on a loopback port in front of `server` that alters responses as
/// `mode` says (the client's side of a faulty gateway).
fn proxy(server: std::net::SocketAddr, mode: ProxyMode) -> std::net::SocketAddr {
    use std::io::{Read, Write};
    let l = std::net::TcpListener::bind("127.0.0.1:0").expect("bind");
    let addr = l.local_addr().expect("addr");
    std::thread::spawn(move || {
        for client in l.incoming().flatten() {
            let Ok(upstream) = std::net::TcpStream::connect(server) else {
                continue;
            };
            // No Nagle delay in either direction: a frame goes on at once, as without us.
            let _ = upstream.set_nodelay(true);
            let _ = client.set_nodelay(true);
            let (mut c_in, mut u_out) = (
                client.try_clone().expect("clone"),
                upstream.try_clone().expect("clone"),
            );
            // Requests pass as they are.
            std::thread::spawn(move || {
                let _ = std::io::copy(&mut c_in, &mut u_out);
            });
            let (mut u_in, mut c_out) = (upstream, client);
            let mode = mode.clone();
            std::thread::spawn(move || {
                loop {
                    let mut head = [0u8; 7];
                    if u_in.read_exact(&mut head).is_err() {
                        break;
                    }
                    let len = usize::from(u16::from_be_bytes([head[4], head[5]]));
                    let mut pdu = vec![0u8; len.saturating_sub(1)];
                    if u_in.read_exact(&mut pdu).is_err() {
                        break;
                    }
                    match mode.load(Ordering::Relaxed) {
                        1 => head[6] = head[6].wrapping_add(1),
                        2 => head[5] = head[5].wrapping_add(10),
                        _ => {}
                    }
                    if c_out
                        .write_all(&head)
                        .and_then(|()| c_out.write_all(&pdu))
                        .is_err()
                    {
                        break;
                    }
                }
            });
        }
    });
    addr
}

static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

#[test]
fn a_stall_stops_the_vehicle_at_once_and_it_waits_for_reset_and_start() {
    through(Fault::Stall, Pacing::LockStep);
}

#[test]
fn exception_responses_stop_the_vehicle_at_once_and_it_waits_for_reset_and_start() {
    through(Fault::Exception, Pacing::LockStep);
}

#[test]
fn exceptions_on_reads_stop_the_vehicle_at_once_and_every_tick_writes_the_safe_image() {
    through(Fault::ReadExceptions, Pacing::LockStep);
}

#[test]
fn responses_for_another_unit_id_stop_the_vehicle_at_once_and_it_waits_for_reset_and_start() {
    through(Fault::WrongUnitId, Pacing::LockStep);
}

#[test]
fn malformed_responses_stop_the_vehicle_at_once_and_it_waits_for_reset_and_start() {
    through(Fault::Malformed, Pacing::LockStep);
}

#[test]
fn a_killed_server_stops_the_vehicle_at_once_and_after_its_restart_it_waits_for_reset_and_start() {
    through(Fault::ServerKilled, Pacing::LockStep);
}

#[test]
#[ignore = "wall clock: judges the host's scheduling too; cargo test -p sdu-hil --test link_faults -- --ignored wall_clock"]
fn wall_clock_link_faults_stop_the_vehicle_at_once() {
    for f in [
        Fault::Stall,
        Fault::Exception,
        Fault::ReadExceptions,
        Fault::WrongUnitId,
        Fault::Malformed,
        Fault::ServerKilled,
    ] {
        through(f, Pacing::WallClock);
    }
}

/// Attempts of a scenario: a run in which an exchange failed outside the fault (the host
/// missed a 4 ms deadline: this is not a real-time machine) says nothing about the fault's
/// handling and is run again.
const ATTEMPTS: usize = 3;

/// Ticks after the fault's end whose failed exchanges still belong to it (the reconnect).
const AFTER_FAULT_S: f64 = 0.5;

/// The reset before the start (the script's first).
const FIRST_RESET_S: f64 = 0.9;

fn through(fault: Fault, pacing: Pacing) {
    let _alone = ONE_AT_A_TIME
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    if pacing == Pacing::LockStep {
        let seen = run_once(fault, pacing);
        return check(fault, pacing, &seen);
    }
    let mut voided = Vec::new();
    for _ in 0..ATTEMPTS {
        let seen = run_once(fault, pacing);
        // A failed exchange before the fault, or after it and its reconnect: the machine's,
        // not the fault's.
        // (Before the first reset the connection's first exchanges may fail: the reset
        // clears them, as an operator's start sequence does.)
        let stray = seen.iter().find(|s| {
            s.io_failed
                && s.t_s >= FIRST_RESET_S
                && !(STALL_FROM_S..STALL_FROM_S + pacing.fault_s() + AFTER_FAULT_S).contains(&s.t_s)
        });
        match stray {
            Some(s) => voided.push(s.t_s),
            None => return check(fault, pacing, &seen),
        }
    }
    panic!(
        "{fault:?}: every attempt had a failed exchange outside the fault (at {voided:?} s): the machine is too loaded for a wall-clock test"
    );
}

/// One run of the scenario: what every tick saw.
fn run_once(fault: Fault, pacing: Pacing) -> Vec<Seen> {
    let stall_s = pacing.fault_s();
    if pacing == Pacing::WallClock {
        // Memory locked, as `sdu run --realtime` does: a freshly built test binary otherwise
        // takes page faults of several ms the first time a code path runs, longer than the
        // link's 4 ms timeout. Where the machine refuses, the test runs without.
        if let Err(e) = sdu_runtime::realtime::lock_memory() {
            eprintln!("memory not locked: {e}");
        }
    }
    let mut cfg = sdu_config::Config::thesis_default().expect("default");
    cfg.set_control_rate_hz(100.0, "test").expect("rate");
    let mut io = *cfg.io();
    if pacing == Pacing::LockStep {
        // A guard, not a deadline: only a PLC that answers nothing (or too little) meets it.
        io.modbus.timeout_s = 0.5;
    }
    let (_, ospan) = io.map.images();
    let at_plc = |bank: &RegisterBank| {
        bank.with(|r| {
            let at = usize::from(ospan.start);
            io.map
                .decode_outputs(ospan.start, &r[at..at + ospan.count as usize])
        })
    };
    let base = cfg.sil_setup(1).expect("setup");
    let control = base.control;
    let bank = RegisterBank::default();
    let stop = Arc::new(AtomicBool::new(false));

    // The PLC's side: the server on its own runtime, the twin paced on its own thread.
    let listener = std::net::TcpListener::bind("127.0.0.1:0").expect("bind");
    let mut server =
        Some(sdu_io::server::Background::start(listener, bank.clone()).expect("serve"));
    let addr = server.as_ref().map(|s| s.addr()).expect("addr");
    let (b, s) = (bank.clone(), stop.clone());
    let events = (pacing == Pacing::LockStep)
        .then(|| bank.lock_step((u32::from(ospan.start) + ospan.count - 1) as u16));
    let cycles_per_tick = (0.01 / io.plc.cycle_s).round() as u64;
    let twin = std::thread::spawn(move || {
        let world = sdu_sil::World {
            name: "flat",
            floor: sdu_sim::vehicle::Floor::flat(),
            mass_kg: base.twin.unit.vehicle.mass_kg,
            script: Vec::new(),
            duration_s: END_S + 2.0,
            step_cap_s: f64::INFINITY,
        };
        let setup = world_setup(&base, &world);
        let mut hil = Hil::new(&setup, &world, &io, b).expect("hil");
        match events {
            Some(events) => {
                hil.run_lock_step(
                    &events,
                    LockStep {
                        cycles_per_tick,
                        duration_s: world.duration_s,
                        free_run_when_alone: false,
                    },
                    &s,
                    0,
                    |_| Ok(()),
                )
                .expect("twin");
            }
            None => {
                hil.run_paced(&mut MonotonicClock, world.duration_s, &s, 0, |_| Ok(()))
                    .expect("twin");
            }
        }
    });

    // The controller's side, as `sdu run` runs it (through the proxy for the faults that
    // alter responses).
    let mode: ProxyMode = Arc::new(std::sync::atomic::AtomicU8::new(0));
    let via = if matches!(fault, Fault::WrongUnitId | Fault::Malformed) {
        proxy(addr, mode.clone())
    } else {
        addr
    };
    let link = ModbusUnitIo::connect(via, io.modbus, io.map, true).expect("connect");
    let controller = VehicleController::new(control).expect("controller");
    let clock = match pacing {
        Pacing::LockStep => RunClock::Simulated(SteppedClock::default()),
        Pacing::WallClock => RunClock::Monotonic(MonotonicClock),
    };
    let mut rt = Runtime::new(controller, link, clock, Duration::from_millis(10));
    let mut script = CommandScript::parse(&format!(
        // A reset before the start, as an operator's start sequence has it: whatever the
        // connection's first exchanges met is cleared.
        "0s:vx=0; {FIRST_RESET_S}s:reset; 1s:start; 1.5s:vx=0.3; {RESET_AT_S}s:reset; {}s:start",
        RESET_AT_S + 0.5
    ))
    .expect("script");
    let mut seen: Vec<Seen> = Vec::new();
    // The fault begins and ends once, at the first tick at or after its time: a tick whose
    // deadline was skipped (a loaded machine) must not skip the fault's end.
    let (mut began, mut ended) = (false, false);
    rt.run(&mut script, Some(Duration::from_secs_f64(END_S)), |t| {
        let t_s = t.deadline.as_secs_f64();
        if !began && t_s >= STALL_FROM_S {
            began = true;
            match fault {
                Fault::Stall if pacing == Pacing::LockStep => bank.set_faults(LinkFaults {
                    silent: true,
                    ..LinkFaults::default()
                }),
                Fault::Stall => bank.set_faults(LinkFaults {
                    stall: Some(Duration::from_secs_f64(stall_s)),
                    ..LinkFaults::default()
                }),
                Fault::Exception => bank.set_faults(LinkFaults {
                    exception: Some(tokio_modbus::ExceptionCode::ServerDeviceFailure),
                    ..LinkFaults::default()
                }),
                Fault::ReadExceptions => bank.set_faults(LinkFaults {
                    exception: Some(tokio_modbus::ExceptionCode::IllegalDataAddress),
                    exception_on_reads_only: true,
                    ..LinkFaults::default()
                }),
                Fault::ServerKilled => {
                    if let Some(s) = server.take() {
                        s.stop().expect("server");
                    }
                }
                Fault::WrongUnitId => mode.store(1, Ordering::Relaxed),
                Fault::Malformed => mode.store(2, Ordering::Relaxed),
            }
        }
        if !ended && t_s >= STALL_FROM_S + stall_s {
            ended = true;
            bank.set_faults(LinkFaults::default());
            mode.store(0, Ordering::Relaxed);
            if server.is_none() {
                let l = std::net::TcpListener::bind(addr).expect("rebind the port");
                server = Some(sdu_io::server::Background::start(l, bank.clone()).expect("serve"));
            }
        }
        seen.push(Seen {
            t_s,
            io_failed: t.inputs.units.iter().any(|u| !u.io_errors.is_empty()),
            reaction: t.status.reaction,
            outputs: *t.outputs,
            at_plc: at_plc(&bank),
            // One image per tick run, the heartbeat +1 each (the first tick writes 1).
            heartbeat: (t.tick + 1) as u16,
        });
    });
    stop.store(true, Ordering::Relaxed);
    twin.join().expect("twin thread");
    if let Some(s) = server {
        s.stop().expect("server");
    }

    seen
}

/// The fault's handling in a run without stray failures (module docs).
fn check(fault: Fault, pacing: Pacing, seen: &[Seen]) {
    let stall_s = pacing.fault_s();
    let drove = |from: f64, to: f64| {
        seen.iter()
            .filter(|s| (from..to).contains(&s.t_s))
            .any(|s| s.outputs.iter().any(|o| o.throttle_v > 0.05))
    };
    assert!(
        drove(2.0, STALL_FROM_S),
        "{fault:?}: it did not drive before the fault; first failed exchange at {:?} s, reaction at 3 s {:?}",
        seen.iter().find(|s| s.io_failed).map(|s| s.t_s),
        seen.iter().find(|s| s.t_s >= 3.0).map(|s| s.reaction)
    );
    let first_failed = seen
        .iter()
        .position(|s| s.t_s >= STALL_FROM_S && s.io_failed)
        .expect("the stall was seen");
    let first = seen[first_failed];
    assert!(
        first.t_s < STALL_FROM_S + 0.05,
        "{fault:?}: seen at {} s (it began at {STALL_FROM_S} s)",
        first.t_s
    );
    if pacing == Pacing::LockStep {
        // In simulated time the fault is seen by the first exchange after it began (it is
        // set after the 4.00 s tick's exchange: the 4.01 s tick sees it).
        assert!(
            first.t_s < STALL_FROM_S + 0.015,
            "{fault:?}: seen at {} s",
            first.t_s
        );
    }
    // Where the writes reach the PLC, it holds the safe image from the first tick of the
    // outage on, with that tick's heartbeat: the controller's own safe state on the wire, not
    // only the PLC's watchdog 50 ms later.
    if matches!(
        fault,
        Fault::ReadExceptions | Fault::WrongUnitId | Fault::Malformed
    ) {
        for s in seen
            .iter()
            .filter(|s| (first.t_s..STALL_FROM_S + stall_s).contains(&s.t_s))
        {
            assert!(
                s.at_plc.0.iter().all(safe) && s.at_plc.1 == s.heartbeat,
                "{fault:?}: at {} s the PLC holds {:?} (heartbeat {}, the tick wrote {})",
                s.t_s,
                s.at_plc.0,
                s.at_plc.1,
                s.heartbeat
            );
        }
    }
    // The tick that sees it stops: immediate stop, safe outputs, on that very tick.
    assert_eq!(
        first.reaction,
        Reaction::ImmediateStop,
        "{fault:?}: {first:?}"
    );
    assert!(first.outputs.iter().all(safe), "{first:?}");
    // Every tick from then until the reset writes the safe outputs (and nothing drives),
    // while the navigation keeps sending 0.3 m/s.
    for s in seen
        .iter()
        .filter(|s| (first.t_s..RESET_AT_S).contains(&s.t_s))
    {
        assert!(
            s.outputs.iter().all(safe),
            "{fault:?}: not safe at {} s: {s:?}",
            s.t_s
        );
    }
    // The link came back by itself.
    assert!(
        seen.iter()
            .filter(|s| (STALL_FROM_S + stall_s + AFTER_FAULT_S..RESET_AT_S).contains(&s.t_s))
            .all(|s| !s.io_failed),
        "{fault:?}: the link did not recover"
    );
    // After reset and start it drives again.
    assert!(
        drove(RESET_AT_S + 0.6, END_S),
        "{fault:?}: it did not drive after reset and start; failed exchanges after the reset at {:?} s, reactions {:?}",
        seen.iter()
            .filter(|s| s.t_s >= RESET_AT_S && s.io_failed)
            .map(|s| s.t_s)
            .take(5)
            .collect::<Vec<_>>(),
        seen.iter()
            .filter(|s| s.t_s >= RESET_AT_S)
            .step_by(50)
            .map(|s| s.reaction)
            .collect::<Vec<_>>()
    );
}
