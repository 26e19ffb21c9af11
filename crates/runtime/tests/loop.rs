//! The runtime's loop with its sources and sinks swapped (copper-rs): the SIL plant (the
//! full-vehicle twin behind its sensor and actuator models) as the vehicle's I/O, a
//! stepped clock, a command script — the same controller as on the vehicle. What it must
//! show: the loop reads, steps and writes at its deadlines (the vehicle drives the scripted
//! distance), counts overruns, and always ends with the safe outputs.

use sdu_hal::UnitOutputs;
use sdu_runtime::{CommandScript, Ended, Frame, Runtime, SteppedClock, VehicleIo};
use sdu_sil::{Plant, SilSetup};
use sdu_sim::vehicle::{Floor, InitialConditions, Suspension};
use std::time::Duration;

/// The plant in lock-step with the loop: a read senses the twin now, a write actuates it
/// and integrates one period.
struct PlantIo<'a> {
    plant: Plant<'a>,
    t_s: f64,
    dt_s: f64,
    writes: Vec<[UnitOutputs; 4]>,
    /// Reads in this window of the plant's time are lost and bridged by the link: the
    /// last good frame again, held.
    lost: std::ops::Range<f64>,
    last: Option<Frame>,
    /// Mark the bridged frames held (as `ModbusUnitIo` does); without, the loop steps on
    /// them as on fresh ones (what it did before holding).
    mark_held: bool,
}

impl VehicleIo for PlantIo<'_> {
    fn read(&mut self) -> Frame {
        if self.lost.contains(&self.t_s)
            && let Some(f) = self.last
        {
            return Frame {
                held: self.mark_held,
                ..f
            };
        }
        let f = Frame {
            units: self.plant.sense(self.t_s),
            panel: Default::default(),
            plc: sdu_hal::PlcLink::HEALTHY,
            held: false,
            fresh: true,
        };
        self.last = Some(f);
        f
    }

    fn write(&mut self, outputs: &[UnitOutputs; 4]) {
        self.writes.push(*outputs);
        self.plant.actuate(outputs).expect("actuate");
        self.t_s += self.dt_s;
        self.plant.advance_to(self.t_s).expect("integrate");
    }
}

fn setup() -> SilSetup {
    sdu_config::Config::thesis_default()
        .expect("default")
        .sil_setup(1)
        .expect("setup")
}

#[test]
fn the_loop_drives_the_twin_the_scripted_distance_and_ends_safe() {
    let setup = setup();
    let floor = Floor::flat();
    let dt_s = setup.control.rates.tick_period_s;
    let plant = Plant::new(
        &setup,
        Suspension::default(),
        &floor,
        &InitialConditions::default(),
        dt_s,
    )
    .expect("plant");
    let io = PlantIo {
        plant,
        t_s: 0.0,
        dt_s,
        writes: Vec::new(),
        lost: 0.0..0.0,
        last: None,
        mark_held: true,
    };
    let controller =
        sdu_control::vehicle::VehicleController::new(setup.control).expect("controller");
    let period = Duration::from_secs_f64(dt_s);
    let mut rt = Runtime::new(controller, io, SteppedClock::default(), period);
    let mut script =
        CommandScript::parse("0s:vx=0; 1s:start; 1.5s:vx=0.4; 4.5s:vx=0").expect("script");
    let mut ticks = 0u64;
    let ended = rt.run(&mut script, Some(Duration::from_secs(6)), |t| {
        ticks += 1;
        assert_eq!(t.woke, t.deadline, "a stepped clock wakes on time");
    });
    assert_eq!(ended, Ended::Duration);
    assert_eq!(ticks, 6000);
    assert_eq!(rt.stats.ticks, 6000);
    assert_eq!(rt.stats.overruns, 0);
    // 0.4 m/s for 3 s with ramps at both ends: the body travelled about 1.2 m forward.
    let x = rt.io.plant.signals().position_m[0];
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

/// An I/O that records writes and reads at rest.
#[derive(Default)]
struct Null {
    writes: Vec<[UnitOutputs; 4]>,
}

impl VehicleIo for Null {
    fn read(&mut self) -> Frame {
        Frame {
            units: [sdu_hal::UnitInputs::at_rest(2.0); 4],
            panel: Default::default(),
            plc: sdu_hal::PlcLink::HEALTHY,
            held: false,
            fresh: true,
        }
    }
    fn write(&mut self, o: &[UnitOutputs; 4]) {
        self.writes.push(*o);
    }
}

#[test]
fn late_wake_ups_are_counted_and_missed_deadlines_skipped_not_caught_up() {
    let setup = setup();
    let controller =
        sdu_control::vehicle::VehicleController::new(setup.control).expect("controller");
    let period = Duration::from_millis(1);
    // Every wake-up 2.5 periods late: each tick ends past two more deadlines.
    let clock = SteppedClock {
        now: Duration::ZERO,
        lag: Duration::from_micros(2500),
    };
    let mut rt = Runtime::new(controller, Null::default(), clock, period);
    let mut script = CommandScript::parse("0s:vx=0").expect("script");
    rt.run(&mut script, Some(Duration::from_millis(100)), |_| {});
    assert!(rt.stats.overruns > 0);
    assert_eq!(rt.stats.max_latency(), Duration::from_micros(2500));
    // 100 deadlines, each tick covering three of them.
    assert!(rt.stats.ticks < 40, "{} ticks", rt.stats.ticks);
    let covered = rt.stats.ticks + rt.stats.skipped;
    assert!((100..=103).contains(&covered), "{:?}", rt.stats);
    // The controller saw the long ticks as overruns too.
    assert!(rt.controller.status().overruns > 0);
}

#[test]
fn a_stop_request_ends_the_loop_with_the_safe_outputs() {
    let setup = setup();
    let controller =
        sdu_control::vehicle::VehicleController::new(setup.control).expect("controller");
    let mut rt = Runtime::new(
        controller,
        Null::default(),
        SteppedClock::default(),
        Duration::from_millis(1),
    );
    let flag = rt.stop_flag();
    let mut script = CommandScript::parse("0s:vx=0").expect("script");
    let mut n = 0;
    let ended = rt.run(&mut script, None, |_| {
        n += 1;
        if n == 50 {
            flag.store(true, std::sync::atomic::Ordering::Relaxed);
        }
    });
    assert_eq!(ended, Ended::StopRequested);
    assert_eq!(rt.stats.ticks, 50);
    let w = &rt.io.writes;
    assert_eq!(w.len(), 52);
    assert_eq!(w[50], [UnitOutputs::IMMEDIATE_STOP; 4]);
    assert_eq!(w[51], [UnitOutputs::OFF; 4]);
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
    let dt_s = setup.control.rates.tick_period_s;
    let plant = Plant::new(
        &setup,
        Suspension::default(),
        &floor,
        &InitialConditions::default(),
        dt_s,
    )
    .expect("plant");
    let io = PlantIo {
        plant,
        t_s: 0.0,
        dt_s,
        writes: Vec::new(),
        lost,
        last: None,
        mark_held,
    };
    let controller =
        sdu_control::vehicle::VehicleController::new(setup.control).expect("controller");
    let mut rt = Runtime::new(
        controller,
        io,
        SteppedClock::default(),
        Duration::from_secs_f64(dt_s),
    );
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

/// An I/O that counts its reads and keeps its writes.
#[derive(Default)]
struct Counting {
    reads: u64,
    writes: Vec<[UnitOutputs; 4]>,
}

impl VehicleIo for Counting {
    fn read(&mut self) -> Frame {
        self.reads += 1;
        Frame {
            units: [sdu_hal::UnitInputs::at_rest(5.0); 4],
            panel: Default::default(),
            plc: sdu_hal::PlcLink::HEALTHY,
            held: false,
            fresh: true,
        }
    }
    fn write(&mut self, o: &[UnitOutputs; 4]) {
        self.writes.push(*o);
    }
}

#[test]
fn exchanging_every_fourth_tick_reads_and_writes_once_per_four_and_the_controller_keeps_its_rate() {
    let setup = setup();
    let controller =
        sdu_control::vehicle::VehicleController::new(setup.control).expect("controller");
    let mut rt = Runtime::new(
        controller,
        Counting::default(),
        SteppedClock::default(),
        Duration::from_millis(1),
    )
    .with_exchange_every(4);
    let mut script = CommandScript::parse("0s:vx=0").expect("script");
    let mut fresh = Vec::new();
    rt.run(&mut script, Some(Duration::from_millis(100)), |t| {
        fresh.push(t.inputs.fresh);
    });
    // 100 ticks stepped (the controller's rate), 25 exchanges, plus the stop's two writes.
    assert_eq!(fresh.len(), 100);
    assert_eq!(rt.controller.tick(), 100);
    assert_eq!(rt.io.reads, 25);
    assert_eq!(rt.io.writes.len(), 25 + 2);
    for (k, f) in fresh.iter().enumerate() {
        assert_eq!(*f, k % 4 == 0, "tick {k}");
    }
}
