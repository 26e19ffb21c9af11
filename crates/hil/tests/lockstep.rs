//! The HIL in process and in lock-step (no TCP, no wall clock): the controller reads and
//! writes the register bank through the same codec as `ModbusUnitIo`, one controller tick
//! per `tick / cycle` PLC cycles. Deterministic: what it shows is the PLC model and the
//! asynchronous rates, not the network.

use sdu_control::vehicle::{VehicleController, VehicleInputs};
use sdu_hil::{Hil, world_setup};
use sdu_io::server::RegisterBank;
use sdu_sil::{Mode, ScenarioName};

/// Run `name`'s world for `seconds` with the controller at `rate_hz` and the PLC cycling
/// every `cycle_s`; the faults that appeared, with their first time.
fn run(
    name: ScenarioName,
    rate_hz: f64,
    seconds: f64,
    cycle_s: f64,
) -> (VehicleController, Vec<String>) {
    let mut cfg = sdu_config::Config::thesis_default().expect("default");
    cfg.set_control_rate_hz(rate_hz, "test").expect("rate");
    let r = cfg.params().control.rates;
    cfg.set(&format!("io.plc.cycle_s={cycle_s}"))
        .expect("cycle");
    let io = *cfg.io();
    let base = cfg.sil_setup(1).expect("setup");
    let world = sdu_sil::scenario::world(name, &base, Mode::Reduced).expect("world");
    let setup = world_setup(&base, &world);
    let bank = RegisterBank::default();
    let mut hil = Hil::new(&setup, &world, &io, bank.clone()).expect("hil");
    let mut ctl = VehicleController::new(setup.control).expect("controller");
    let script = sdu_runtime::CommandScript::parse(&world.command_script()).expect("script");
    let mut script = script;
    let (ispan, ospan) = io.map.images();
    let per_tick = (r.tick_period_s / io.plc.cycle_s).round() as u64;
    let mut hb: u16 = 0;
    let mut notes = Vec::new();
    let ticks = (seconds / r.tick_period_s) as u64;
    for k in 0..ticks {
        let t = k as f64 * r.tick_period_s;
        let inputs = bank.with(|regs| {
            let at = usize::from(ispan.start);
            io.map
                .decode_inputs(ispan.start, &regs[at..at + ispan.count as usize], true)
        });
        use sdu_runtime::CommandSource;
        let p = script.poll(std::time::Duration::from_secs_f64(t));
        let mut vi = VehicleInputs::at_rest(0.0);
        vi.units = inputs.units;
        vi.command = p.command;
        vi.start = p.start;
        let out = ctl.step(&vi, r.tick_period_s);
        for u in 0..4 {
            if let Some(unit) = ctl.unit(u) {
                for c in unit.faults().active() {
                    let s = format!("{u}:{c:?}");
                    if !notes.iter().any(|n: &String| n.ends_with(&s)) {
                        notes.push(format!("t={t:.3} {s}"));
                    }
                }
            }
        }
        hb = hb.wrapping_add(1);
        bank.with(|regs| {
            let at = usize::from(ospan.start);
            io.map.encode_outputs(
                ospan.start,
                &mut regs[at..at + ospan.count as usize],
                &out.units,
                hb,
            )
        });
        for _ in 0..per_tick {
            hil.cycle().expect("cycle");
        }
    }
    (ctl, notes)
}

// These found two controller bugs that the in-process SIL at 1 kHz hid: at a 10 ms tick
// the plunger planner braked past the open end (pulses lost against the stop), and a step
// carried over a reversal went out at 0 Hz (a pulse train emits nothing at 0 Hz).

#[test]
fn twist_at_100_hz_behind_a_1_khz_plc_has_no_faults() {
    let (ctl, notes) = run(ScenarioName::Twist, 100.0, 12.0, 0.001);
    assert!(notes.is_empty(), "{notes:?}");
    assert!(
        ctl.status().odometry.pose.x_m > 4.5,
        "{:?}",
        ctl.status().odometry
    );
}

#[test]
fn twist_at_100_hz_with_the_plc_cycle_equal_to_the_tick_has_no_faults() {
    let (_ctl, notes) = run(ScenarioName::Twist, 100.0, 12.0, 0.01);
    assert!(notes.is_empty(), "{notes:?}");
}

#[test]
fn load_change_at_200_hz_has_no_faults() {
    let (_ctl, notes) = run(ScenarioName::LoadChange, 200.0, 12.0, 0.001);
    assert!(notes.is_empty(), "{notes:?}");
}

#[test]
fn bump_accelerate_iso_floor_and_lateral_drift_at_100_hz_behind_the_plc_have_no_faults() {
    for name in [
        ScenarioName::Bump,
        ScenarioName::Accelerate,
        ScenarioName::IsoFloor,
        ScenarioName::LateralDrift,
    ] {
        let (ctl, notes) = run(name, 100.0, 6.0, 0.001);
        assert!(notes.is_empty(), "{name:?}: {notes:?}");
        let p = ctl.status().odometry.pose;
        assert!(p.x_m.hypot(p.y_m) > 2.0, "{name:?}: drove {p:?}");
    }
}

#[test]
fn the_faults_world_breaks_the_fl_pot_wire_and_only_fl_sees_it() {
    let (_ctl, notes) = run(ScenarioName::Faults, 100.0, 6.0, 0.001);
    assert!(notes.iter().any(|n| n.ends_with("0:PotOpen")), "{notes:?}");
    assert!(
        notes.iter().all(|n| n.contains(" 0:")),
        "a fault at another unit: {notes:?}"
    );
}
