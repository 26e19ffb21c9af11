//! The PLC's own evidence, end to end through the HIL's PLC model (`sdu_io::plc`): the
//! controller and `ModbusUnitIo` over loopback TCP to the HIL's register bank, the twin
//! cycled by the test (ten 1 ms PLC cycles per 10 ms controller tick, in lock step: no wall
//! clock decides anything). Two ways the PLC's side can fail while the vehicle drives:
//! - the heartbeat stops reaching the PLC program (the writes lost before it: the test
//!   withholds them) — the PLC's watchdog trips after `io.plc.watchdog_timeout_s` and says
//!   so: `PlcWatchdog`, an immediate stop, latched;
//! - the PLC program stops cycling while its server still answers with the last image — its
//!   echo freezes: `PlcHeartbeatLost` after `io.modbus.echo_lag_max_ticks` ticks.

use sdu_control::fault::FaultCode;
use sdu_control::vehicle::{VehicleController, VehicleInputs};
use sdu_control::{Reaction, UnitState};
use sdu_hil::{Hil, world_setup};
use sdu_io::ModbusUnitIo;
use sdu_io::server::{Background, RegisterBank};
use sdu_runtime::CommandSource;

/// What goes wrong from `FROM_TICK` on.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Failure {
    /// The test stops writing (the heartbeat never reaches the PLC).
    WritesLost,
    /// The PLC stops cycling (its server answers the last image).
    PlcStops,
}

const FROM_TICK: u64 = 300;

/// Drive at 0.3 m/s, fail as `failure` says at 3 s; the tick the vehicle fault appeared and
/// the controller.
fn run(failure: Failure) -> (Option<u64>, VehicleController) {
    let mut cfg = sdu_config::Config::thesis_default().expect("default");
    cfg.set_control_rate_hz(100.0, "test").expect("rate");
    let r = cfg.params().control.rates;
    let mut io = *cfg.io();
    // Generous: a loaded machine must not fail an exchange (nothing here is about timing).
    io.modbus.timeout_s = 2.0;
    let base = cfg.sil_setup(1).expect("setup");
    let world = sdu_sil::World {
        name: "flat",
        floor: sdu_sim::vehicle::Floor::flat(),
        mass_kg: base.twin.unit.vehicle.mass_kg,
        script: Vec::new(),
        duration_s: 10.0,
        step_cap_s: f64::INFINITY,
    };
    let setup = world_setup(&base, &world);
    let bank = RegisterBank::default();
    let mut hil = Hil::new(&setup, &world, &io, bank.clone()).expect("hil");
    let server = Background::start(
        std::net::TcpListener::bind("127.0.0.1:0").expect("bind"),
        bank,
    )
    .expect("serve");
    let mut link = ModbusUnitIo::connect(server.addr(), io.modbus, io.map, true).expect("link");
    let mut ctl = VehicleController::new(setup.control).expect("controller");
    let mut script =
        sdu_runtime::CommandScript::parse("0s:vx=0; 0.5s:reset; 1s:start; 1.5s:vx=0.3")
            .expect("script");
    let per_tick = (r.tick_period_s / io.plc.cycle_s).round() as u64;
    let mut vi = VehicleInputs::at_rest(0.0);
    let mut seen = None;
    for k in 0..600u64 {
        let t = std::time::Duration::from_secs_f64(k as f64 * r.tick_period_s);
        let frame = *link.read_all();
        let p = script.poll(t);
        vi.units = frame.units;
        vi.command = p.command;
        vi.reset = p.reset;
        vi.start = p.start;
        vi.plc = link.plc_link();
        let out = ctl.step(&vi, r.tick_period_s);
        let failing = k >= FROM_TICK;
        if !(failing && failure == Failure::WritesLost) {
            for (u, o) in out.units.iter().enumerate() {
                link.stage(u, o);
            }
            link.write_all().expect("written");
        }
        if !(failing && failure == Failure::PlcStops) {
            for _ in 0..per_tick {
                hil.cycle().expect("cycle");
            }
        }
        let fault = match failure {
            Failure::WritesLost => FaultCode::PlcWatchdog,
            Failure::PlcStops => FaultCode::PlcHeartbeatLost,
        };
        if seen.is_none() && ctl.faults().is_active(fault) {
            seen = Some(k);
        }
        if k == FROM_TICK - 1 {
            assert_eq!(ctl.status().state, UnitState::Running, "driving before it");
            assert!(out.units.iter().any(|o| o.throttle_v > 0.05));
        }
    }
    server.stop().expect("server");
    (seen, ctl)
}

#[test]
fn a_tripped_plc_watchdog_while_driving_stops_the_vehicle_and_stays_latched() {
    let (seen, ctl) = run(Failure::WritesLost);
    let k = seen.expect("PlcWatchdog raised");
    // The last heartbeat reached the PLC with tick FROM_TICK − 1's write (its cycle at
    // 2.99 s); its watchdog trips 50 ms later (io.plc.watchdog_timeout_s: the cycle at 3.04
    // s, among tick FROM_TICK + 4's), and the read of tick FROM_TICK + 5 sees it.
    assert_eq!(k, FROM_TICK + 5, "PlcWatchdog at tick {k}");
    assert_eq!(ctl.status().reaction, Reaction::ImmediateStop);
    assert_eq!(
        ctl.status().state,
        UnitState::Fault,
        "latched until a reset"
    );
    assert!(
        !ctl.faults().is_active(FaultCode::PlcHeartbeatLost),
        "no image was written: no echo to lag"
    );
}

#[test]
fn a_plc_that_stops_cycling_freezes_its_echo_and_the_vehicle_stops() {
    let (seen, ctl) = run(Failure::PlcStops);
    let k = seen.expect("PlcHeartbeatLost raised");
    // The echo froze at the heartbeat written at tick FROM_TICK − 1 (read back on FROM_TICK,
    // no lag); each tick after lags one more, and the bound is 5: the sixth is the fault.
    assert_eq!(k, FROM_TICK + 6, "PlcHeartbeatLost at tick {k}");
    assert_eq!(ctl.status().reaction, Reaction::ImmediateStop);
    assert_eq!(ctl.status().state, UnitState::Fault);
}
