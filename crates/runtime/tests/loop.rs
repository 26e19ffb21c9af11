//! The runtime's loop against fake I/O on a stepped clock: it reads, steps and writes at its
//! deadlines, counts overruns and skips the deadlines they missed, exchanges at a lower
//! rate when asked, and always ends with the safe outputs. (The loop with the SIL's plant
//! as its I/O: `crates/sil/tests/runtime_loop.rs`.)

use sdu_hal::UnitOutputs;
use sdu_runtime::{CommandScript, Ended, Frame, Runtime, SteppedClock, VehicleIo};
use std::time::Duration;

fn controller() -> sdu_control::vehicle::VehicleController {
    sdu_control::vehicle::VehicleController::new(sdu_control::VehicleParams::THESIS)
        .expect("controller")
}

/// An I/O that records writes and reads at rest.
#[derive(Default)]
struct Null {
    writes: Vec<[UnitOutputs; 4]>,
}

impl VehicleIo for Null {
    fn read(&mut self) -> Frame {
        Frame::at_rest(2.0)
    }
    fn write(&mut self, o: &[UnitOutputs; 4]) {
        self.writes.push(*o);
    }
}

#[test]
fn late_wake_ups_are_counted_and_missed_deadlines_skipped_not_caught_up() {
    let controller = controller();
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
    let controller = controller();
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

/// An I/O that counts its reads and keeps its writes.
#[derive(Default)]
struct Counting {
    reads: u64,
    writes: Vec<[UnitOutputs; 4]>,
}

impl VehicleIo for Counting {
    fn read(&mut self) -> Frame {
        self.reads += 1;
        Frame::at_rest(5.0)
    }
    fn write(&mut self, o: &[UnitOutputs; 4]) {
        self.writes.push(*o);
    }
}

#[test]
fn exchanging_every_fourth_tick_reads_and_writes_once_per_four_and_the_controller_keeps_its_rate() {
    let controller = controller();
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

/// What the fakes saw, in order.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Seen {
    /// The clock asked to sleep until (ms).
    Sleep(u64),
    /// A read at (ms).
    Read(u64),
    /// The commands polled for the deadline (ms).
    Poll(u64),
    /// A write at (ms) of FL's outputs.
    Write(u64, UnitOutputs),
    /// The caller's `each` after the tick: its deadline (ms), its dt (ms).
    Each(u64, u64),
}

type Log = std::rc::Rc<std::cell::RefCell<(Duration, Vec<Seen>)>>;

fn ms(d: Duration) -> u64 {
    u64::try_from(d.as_millis()).expect("ms")
}

/// A clock that jumps to each deadline, sharing its time with the I/O.
struct FakeClock(Log);

impl sdu_runtime::Clock for FakeClock {
    fn now(&mut self) -> Duration {
        self.0.borrow().0
    }
    fn sleep_until(&mut self, deadline: Duration) {
        let mut l = self.0.borrow_mut();
        l.1.push(Seen::Sleep(ms(deadline)));
        l.0 = l.0.max(deadline);
    }
}

/// An I/O whose write at `slow_at` takes `slow_by` of the clock's time.
struct FakeIo {
    log: Log,
    slow_at: Duration,
    slow_by: Duration,
}

impl VehicleIo for FakeIo {
    fn read(&mut self) -> Frame {
        let mut l = self.log.borrow_mut();
        let now = l.0;
        l.1.push(Seen::Read(ms(now)));
        Frame::at_rest(5.0)
    }
    fn write(&mut self, o: &[UnitOutputs; 4]) {
        let mut l = self.log.borrow_mut();
        let now = l.0;
        l.1.push(Seen::Write(ms(now), o[0]));
        if now == self.slow_at {
            l.0 += self.slow_by;
        }
    }
}

struct FakeCommands(Log);

impl sdu_runtime::CommandSource for FakeCommands {
    fn poll(&mut self, t: Duration) -> sdu_runtime::Polled {
        self.0.borrow_mut().1.push(Seen::Poll(ms(t)));
        sdu_runtime::Polled::default()
    }
}

#[test]
fn each_tick_sleeps_to_its_deadline_reads_steps_writes_and_an_overrun_skips_the_deadlines_it_missed()
 {
    let period = Duration::from_millis(10);
    let log: Log = Default::default();
    let io = FakeIo {
        log: log.clone(),
        // The write of the tick at 30 ms takes 25 ms: it ends at 55 ms, past the deadlines
        // at 40 and 50 ms.
        slow_at: Duration::from_millis(30),
        slow_by: Duration::from_millis(25),
    };
    let mut rt = Runtime::new(controller(), io, FakeClock(log.clone()), period);
    let mut commands = FakeCommands(log.clone());
    let each_log = log.clone();
    let ended = rt.run(&mut commands, Some(Duration::from_millis(80)), |t| {
        each_log
            .borrow_mut()
            .1
            .push(Seen::Each(ms(t.deadline), (t.dt_s * 1000.0).round() as u64));
        // The controller was stepped once per tick, before the write.
        assert_eq!(t.status.tick, t.tick);
    });
    assert_eq!(ended, Ended::Duration);
    let seen = log.borrow().1.clone();
    let mut want = Vec::new();
    let mut prev = None;
    for d in [0u64, 10, 20, 30, 60, 70] {
        want.push(Seen::Sleep(d));
        want.push(Seen::Read(d));
        want.push(Seen::Poll(d));
        // The write's outputs are the controller's (checked below); the order is the point.
        let w = seen
            .iter()
            .find_map(|s| match s {
                Seen::Write(t, o) if *t == d => Some(*o),
                _ => None,
            })
            .expect("a write at each deadline");
        want.push(Seen::Write(d, w));
        // The first step is given one period; the one after the overrun the 30 ms since
        // the last.
        want.push(Seen::Each(d, prev.map_or(10, |p| d - p)));
        prev = Some(d);
    }
    // The shutdown: the immediate stop at once, one period, then everything off.
    want.push(Seen::Write(70, UnitOutputs::IMMEDIATE_STOP));
    want.push(Seen::Sleep(80));
    want.push(Seen::Write(80, UnitOutputs::OFF));
    assert_eq!(seen, want);
    assert_eq!(rt.stats.ticks, 6);
    assert_eq!(rt.stats.overruns, 1);
    assert_eq!(rt.stats.skipped, 2, "the deadlines at 40 and 50 ms");
    // The controller saw its long tick too.
    assert!(rt.controller.status().overruns > 0);
}
