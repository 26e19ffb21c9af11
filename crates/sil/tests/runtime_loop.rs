//! The runtime's loop with its sources and sinks swapped (copper-rs): the SIL plant (the
//! full-vehicle twin behind its sensor and actuator models, `PlantIo`) as the vehicle's I/O
//! on the twin's clock, a command script — the same loop and controller as on the vehicle.
//! What it must show: the loop drives the twin the scripted distance and always ends with
//! the safe outputs; a bridged stall of the link holds the outputs and does not wind the
//! speed loop up; and the rig (`sdu sil`) is that loop: the same run through `Rig` and
//! through `Runtime::run_ticks` is the same run, number for number.

use sdu_hal::UnitOutputs;
use sdu_runtime::{CommandScript, Ended, Frame, Runtime, SharedClock, VehicleIo};
use sdu_sil::{Action, Navigation, Plant, PlantIo, Rig, Scheduled, SilSetup};
use sdu_sim::vehicle::{Floor, InitialConditions, Suspension};
use std::time::Duration;

fn setup() -> SilSetup {
    SilSetup::thesis(1)
}

/// The plant as the loop's I/O, with the reads in `lost` (of the clock's time) lost and
/// bridged by the link: the last good frame again, held (`mark_held`, as `ModbusUnitIo`
/// marks it) or not (what the loop stepped on before holding). Its writes are kept.
struct Lossy<'a> {
    io: PlantIo<'a>,
    clock: SharedClock,
    lost: std::ops::Range<f64>,
    mark_held: bool,
    last: Option<Frame>,
    writes: Vec<[UnitOutputs; 4]>,
}

impl VehicleIo for Lossy<'_> {
    fn read(&mut self) -> Frame {
        if self.lost.contains(&self.clock.time().as_secs_f64())
            && let Some(f) = self.last
        {
            return Frame {
                held: self.mark_held,
                ..f
            };
        }
        let f = self.io.read();
        self.last = Some(f);
        f
    }

    fn write(&mut self, outputs: &[UnitOutputs; 4]) {
        self.writes.push(*outputs);
        self.io.write(outputs);
    }
}

fn lossy<'a>(
    setup: &'a SilSetup,
    floor: &'a Floor,
    lost: std::ops::Range<f64>,
    mark_held: bool,
) -> (Lossy<'a>, SharedClock, Duration) {
    let dt_s = setup.control.rates.tick_period_s;
    let plant = Plant::new(
        setup,
        Suspension::default(),
        floor,
        &InitialConditions::default(),
        dt_s,
    )
    .expect("plant");
    let clock = SharedClock::default();
    let period = Duration::from_secs_f64(dt_s);
    let io = Lossy {
        io: PlantIo::new(plant, clock.clone(), period, dt_s, Vec::new()),
        clock: clock.clone(),
        lost,
        mark_held,
        last: None,
        writes: Vec::new(),
    };
    (io, clock, period)
}

#[test]
fn the_loop_drives_the_twin_the_scripted_distance_and_ends_safe() {
    let setup = setup();
    let floor = Floor::flat();
    let (io, clock, period) = lossy(&setup, &floor, 0.0..0.0, true);
    let controller =
        sdu_control::vehicle::VehicleController::new(setup.control).expect("controller");
    let mut rt = Runtime::new(controller, io, clock, period);
    let mut script =
        CommandScript::parse("0s:vx=0; 1s:start; 1.5s:vx=0.4; 4.5s:vx=0").expect("script");
    let mut ticks = 0u64;
    let ended = rt.run(&mut script, Some(Duration::from_secs(6)), |t| {
        ticks += 1;
        assert_eq!(t.woke, t.deadline, "the twin's clock wakes on time");
    });
    assert_eq!(ended, Ended::Duration);
    assert_eq!(ticks, 6000);
    assert_eq!(rt.stats.ticks, 6000);
    assert_eq!(rt.stats.overruns, 0);
    // 0.4 m/s for 3 s with ramps at both ends: the body travelled about 1.2 m forward.
    let x = rt.io.io.plant().signals().position_m[0];
    assert!(
        (0.9..1.3).contains(&x),
        "travelled {x} m; status {:?}",
        rt.controller.status()
    );
    // The last two writes: the immediate stop, then everything off.
    let n = rt.io.writes.len();
    assert_eq!(rt.io.writes[n - 2], [UnitOutputs::IMMEDIATE_STOP; 4]);
    assert_eq!(rt.io.writes[n - 1], [UnitOutputs::OFF; 4]);
}

/// One tick as a test sees it: deadline, held, FL's outputs, the controller's tick.
type Seen = (f64, bool, UnitOutputs, u64);

/// Drive at 100 Hz (sdu run's rate) to 0.6 m/s with the reads in `lost` bridged.
fn drive_with_lost_reads(
    lost: std::ops::Range<f64>,
    mark_held: bool,
) -> (Vec<Seen>, u64, &'static str) {
    let mut setup = setup();
    setup.control.rates.tick_period_s = 0.01;
    setup.control.rates.drive_divider = 1;
    setup.control.rates.levelling_divider = 10;
    for u in &mut setup.control.units {
        u.rates = setup.control.rates;
    }
    let floor = Floor::flat();
    let (io, clock, period) = lossy(&setup, &floor, lost, mark_held);
    let controller =
        sdu_control::vehicle::VehicleController::new(setup.control).expect("controller");
    let mut rt = Runtime::new(controller, io, clock, period);
    let mut script = CommandScript::parse("0s:vx=0; 1s:start; 1.2s:vx=0.6").expect("script");
    let mut seen = Vec::new();
    rt.run(&mut script, Some(Duration::from_secs(3)), |t| {
        seen.push((
            t.deadline.as_secs_f64(),
            t.held,
            t.outputs[0],
            t.status.tick,
        ));
    });
    (seen, rt.stats.held, rt.controller.status().reaction.name())
}
#[test]
fn a_bridged_stall_holds_the_outputs_and_the_speed_loop_does_not_wind_up() {
    // 50 ms of lost reads (io.modbus.hold_s's largest value), while accelerating.
    let (from, to) = (2.0, 2.05);
    let lost = from - 1e-9..to - 1e-9;
    let (seen, held_ticks, reaction) = drive_with_lost_reads(lost.clone(), true);
    let (clean, _, _) = drive_with_lost_reads(0.0..0.0, true);
    let (stepped, _, _) = drive_with_lost_reads(lost, false);
    let held: Vec<_> = seen.iter().filter(|s| s.1).collect();
    assert_eq!(held.len(), 5, "five ticks of 10 ms held");
    assert_eq!(held_ticks, 5);
    let before = seen
        .iter()
        .rev()
        .find(|s| !s.1 && s.0 < from)
        .expect("a tick before");
    assert!(before.2.throttle_v > 0.1, "driving: {:?}", before.2);
    for h in &held {
        // The throttle (and every other output) as the last stepped tick wrote it, no new
        // stepper burst, and the controller not stepped.
        let mut want = before.2;
        want.stepper_pulses = 0;
        assert_eq!(h.2, want, "held at {} s", h.0);
        assert_eq!(h.3, before.3, "the controller did not step at {} s", h.0);
    }
    // After the stall the controller steps again on fresh counts. The vehicle accelerated
    // less while the throttle was held, so the loop asks for a little more than the run
    // without a stall (measured: 1.57 against 1.43 V); a loop stepped on the frozen hall count
    // instead reads a stopped wheel for 50 ms and winds up far beyond (measured: 7.46 V).
    let at = |run: &[Seen], t: f64| {
        run.iter()
            .find(|s| (s.0 - t).abs() < 1e-9)
            .map(|s| s.2.throttle_v)
            .expect("the tick")
    };
    let after = seen
        .iter()
        .find(|s| !s.1 && s.0 >= to)
        .expect("a tick after")
        .0;
    let (held_v, clean_v) = (at(&seen, after), at(&clean, after));
    let wound_v = stepped
        .iter()
        .filter(|s| (from - 1e-9..after + 1e-9).contains(&s.0))
        .map(|s| s.2.throttle_v)
        .fold(0.0, f64::max);
    assert!(
        (held_v - clean_v).abs() <= 0.15 * clean_v,
        "throttle {held_v} V after the stall, {clean_v} V at that time without it"
    );
    assert!(
        wound_v - clean_v > 3.0 * (held_v - clean_v).abs(),
        "stepping on the frozen count: {wound_v} V; held {held_v} V; no stall {clean_v} V"
    );
    assert_eq!(reaction, "none");
}

#[test]
fn the_rig_is_the_runtimes_loop_on_the_twins_clock() {
    // `sdu sil`'s rig and the runtime's loop (`sdu run`'s `run_ticks`) turned by hand with the
    // plant as its I/O and the script's navigation as its commands: the same run, number for
    // number — the rig adds only its fault log.
    let setup = setup();
    let floor = Floor::flat();
    let twist = sdu_control::drive::Twist {
        vx_m_s: 0.3,
        vy_m_s: 0.1,
        wz_rad_s: 0.0,
    };
    let script = vec![
        Scheduled::at(0.0, Action::Command(sdu_control::drive::Twist::default())),
        Scheduled::at(1.0, Action::Start),
        Scheduled::at(1.5, Action::Command(twist)),
        Scheduled::at(2.0, Action::Payload(150.0)),
    ];
    let end_s = 4.0;
    let mut rig = Rig::new(
        &setup,
        Suspension::default(),
        &floor,
        &InitialConditions::default(),
        script.clone(),
    )
    .expect("rig");
    rig.run_until(end_s, |_| {}).expect("runs");

    let dt_s = setup.control.rates.tick_period_s;
    let period = Duration::from_secs_f64(dt_s);
    let plant = Plant::new(
        &setup,
        Suspension::default(),
        &floor,
        &InitialConditions::default(),
        dt_s,
    )
    .expect("plant");
    let (on_plant, commands): (Vec<_>, Vec<_>) =
        script.into_iter().partition(|s| s.action.acts_on_plant());
    let clock = SharedClock::default();
    let io = PlantIo::new(plant, clock.clone(), period, dt_s, on_plant);
    let every = (setup.command_period_s / dt_s).round() as u64;
    let mut navigation = Navigation::new(commands, period, dt_s, every);
    let controller =
        sdu_control::vehicle::VehicleController::new(setup.control).expect("controller");
    let mut rt = Runtime::new(controller, io, clock, period);
    let ended = rt.run_ticks(
        &mut navigation,
        Some(Duration::from_secs_f64(end_s)),
        |_| {},
    );
    assert_eq!(ended, Ended::Duration);

    assert_eq!(rig.status(), rt.controller.status());
    assert_eq!(rig.unit_outputs(), rt.outputs());
    assert_eq!(rig.signals(), rt.io.plant().signals());
    assert_eq!(rig.sim().time_s(), rt.io.plant().sim().time_s());
    // It drove, and the load went on.
    assert!(rig.signals().position_m[0] > 0.1, "{:?}", rig.signals());
    assert_eq!(rig.payload_kg(), 150.0);
}
