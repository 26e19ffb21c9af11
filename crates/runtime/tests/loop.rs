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
}

impl VehicleIo for PlantIo<'_> {
    fn read(&mut self) -> Frame {
        Frame {
            units: self.plant.sense(self.t_s),
            panel: Default::default(),
        }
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
