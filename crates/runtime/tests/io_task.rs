//! The exchange on its own thread (`IoTask`): what the loop posts reaches the I/O — the
//! stepper bursts of the ticks between two exchanges merged, none lost or sent twice — a
//! flush returns once it has, and the loop takes each new frame once. The checks are on
//! outcomes (what was written, how often), not on how long anything took: the I/O thread
//! runs on the wall clock and the machine may be loaded.

use sdu_hal::UnitOutputs;
use sdu_runtime::{Frame, IoTask, VehicleIo};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// An I/O that counts its reads and keeps its writes (shared with the test).
#[derive(Clone, Default)]
struct Seen {
    reads: Arc<AtomicU64>,
    writes: Arc<Mutex<Vec<[UnitOutputs; 4]>>>,
}

impl VehicleIo for Seen {
    fn read(&mut self) -> Frame {
        self.reads.fetch_add(1, Ordering::SeqCst);
        Frame::at_rest(5.0)
    }
    fn write(&mut self, o: &[UnitOutputs; 4]) {
        self.writes.lock().expect("writes").push(*o);
    }
}

fn burst(pulses: u16) -> [UnitOutputs; 4] {
    let mut o = [UnitOutputs::OFF; 4];
    o[2].stepper_pulses = pulses;
    o[2].stepper_closing = true;
    o[2].stepper_rate_steps_per_s = 1000.0;
    o[2].throttle_v = 1.5;
    o
}

#[test]
fn what_the_loop_posts_reaches_the_io_with_every_burst_once_and_flush_waits_for_it() {
    let seen = Seen::default();
    let mut task = IoTask::start(seen.clone(), Duration::from_millis(5), true).expect("start");
    let first = task.read();
    assert!(first.fresh, "the first frame is new");
    let mut fresh = 1;
    for k in 1..=30u16 {
        task.write(&burst(k));
        if task.read().fresh {
            fresh += 1;
        }
    }
    task.flush();
    let writes = seen.writes.lock().expect("writes").clone();
    let pulses: u32 = writes.iter().map(|w| u32::from(w[2].stepper_pulses)).sum();
    assert_eq!(pulses, (1..=30).sum::<u32>(), "every burst once, merged");
    let last = writes.last().expect("a write");
    assert_eq!(last[2].throttle_v, 1.5, "the newest outputs written");
    assert!(writes.iter().all(|w| w[2].stepper_closing));
    // Each new frame taken once: no more fresh frames than reads of the link.
    assert!(fresh <= seen.reads.load(Ordering::SeqCst), "{fresh} fresh");
    // Finishing writes once more (the last posted outputs, their bursts already sent).
    let n = writes.len();
    let io = task.finish().expect("the I/O back");
    let writes = io.writes.lock().expect("writes").clone();
    assert!(writes.len() > n);
    assert_eq!(writes.last().expect("a write")[2].stepper_pulses, 0);
}

#[test]
fn a_read_only_task_reads_and_never_writes() {
    let seen = Seen::default();
    let mut task = IoTask::start(seen.clone(), Duration::from_millis(2), false).expect("start");
    for k in 1..=10u16 {
        task.write(&burst(k));
        let _ = task.read();
    }
    task.flush();
    let io = task.finish().expect("the I/O back");
    assert!(io.reads.load(Ordering::SeqCst) >= 2, "it read");
    assert!(
        io.writes.lock().expect("writes").is_empty(),
        "a dry run writes nothing"
    );
}
