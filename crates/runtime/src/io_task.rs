//! The exchange on a thread of its own, with its own deadline (`sdu run --io-rate-hz` on the
//! wall clock): for a PLC that answers in one of its own 10–20 ms cycles, a read and a write
//! take longer than the controller's 10 ms tick, and on the loop's thread they would make it
//! miss its deadlines. Here the I/O thread exchanges every I/O period on absolute deadlines of
//! its own (read the input image, write the outputs last posted), and the control loop never
//! waits for the link: each tick takes the newest frame (fresh once, then marked not fresh:
//! `UnitController::sense` takes each sample once) and posts its outputs; stepper bursts
//! posted between two exchanges go out merged in the next write.
//!
//! The price: the inputs are up to one I/O period (plus the read) old, and an output reaches
//! the PLC up to one I/O period (plus the write) after the tick that computed it. A stop
//! request writes through ([`VehicleIo::flush`] waits until the posted outputs are written).
//! In lock step the exchange stays on the loop's thread (deterministic): see
//! [`crate::Runtime::with_exchange_every`].

use crate::clock::{Clock, MonotonicClock};
use crate::runloop::{Frame, LinkCounters, VehicleIo, merge_bursts};
use crate::stats::Histogram;
use sdu_hal::UnitOutputs;
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::Duration;

/// What the two threads share.
#[derive(Debug)]
struct Shared {
    frame: Frame,
    /// Frames published so far.
    seq: u64,
    /// The outputs to write next: the newest posted, with the bursts not yet written.
    outputs: [UnitOutputs; 4],
    /// Outputs posted so far, and of them written.
    posted: u64,
    written: u64,
    link: LinkCounters,
    last_error: Option<String>,
    stop: bool,
    /// How long the reads and the writes took on the I/O thread.
    read: Histogram,
    write: Histogram,
}

/// The I/O on its own thread (module docs).
#[derive(Debug)]
pub struct IoTask<I> {
    shared: Arc<(Mutex<Shared>, Condvar)>,
    thread: Option<JoinHandle<I>>,
    seen: u64,
    last_error: Option<String>,
    /// How long [`VehicleIo::flush`] waits for the write at most.
    flush_limit: Duration,
}

fn lock(m: &Mutex<Shared>) -> std::sync::MutexGuard<'_, Shared> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

impl<I: VehicleIo + Send + 'static> IoTask<I> {
    /// Read `io` once (the first frame), then exchange every `period` on a thread of its own,
    /// writing what was posted (the immediate stop until the controller posts) — or, with
    /// `writes` false (`sdu run --dry-run`), only reading: nothing is ever written.
    pub fn start(mut io: I, period: Duration, writes: bool) -> std::io::Result<Self> {
        let first = io.read();
        let shared = Arc::new((
            Mutex::new(Shared {
                frame: first,
                seq: 1,
                outputs: [UnitOutputs::IMMEDIATE_STOP; 4],
                posted: 0,
                written: 0,
                link: io.link(),
                last_error: io.last_error().map(String::from),
                stop: false,
                read: Histogram::default(),
                write: Histogram::default(),
            }),
            Condvar::new(),
        ));
        let s = shared.clone();
        let thread = std::thread::Builder::new()
            .name("sdu-io".into())
            .spawn(move || {
                let mut clock = MonotonicClock;
                let origin = clock.now();
                let period_ns = u64::try_from(period.as_nanos()).unwrap_or(u64::MAX).max(1);
                let mut k: u64 = 1;
                loop {
                    clock.sleep_until(origin + Duration::from_nanos(period_ns.saturating_mul(k)));
                    let (outputs, upto, stop) = {
                        let mut g = lock(&s.0);
                        let o = g.outputs;
                        for u in &mut g.outputs {
                            u.stepper_pulses = 0;
                        }
                        (o, g.posted, g.stop)
                    };
                    let t0 = clock.now();
                    let frame = io.read();
                    let t1 = clock.now();
                    if writes {
                        io.write(&outputs);
                    }
                    let t2 = clock.now();
                    {
                        let mut g = lock(&s.0);
                        g.read.add(t1.saturating_sub(t0));
                        if writes {
                            g.write.add(t2.saturating_sub(t1));
                        }
                        g.frame = frame;
                        g.seq += 1;
                        g.written = upto;
                        g.link = io.link();
                        g.last_error = io.last_error().map(String::from);
                    }
                    s.1.notify_all();
                    if stop {
                        break;
                    }
                    // The next deadline still ahead (a late exchange skips, as the loop does).
                    let done = clock.now().saturating_sub(origin).as_nanos();
                    k = (k + 1)
                        .max(u64::try_from(done / u128::from(period_ns) + 1).unwrap_or(k + 1));
                }
                io
            })?;
        Ok(Self {
            shared,
            thread: Some(thread),
            seen: 0,
            last_error: None,
            flush_limit: period * 4 + Duration::from_secs(1),
        })
    }

    /// How long the reads and the writes took on the I/O thread, so far.
    pub fn exchange_times(&self) -> (Histogram, Histogram) {
        let g = lock(&self.shared.0);
        (g.read.clone(), g.write.clone())
    }

    /// Stop the thread after one more exchange (the last posted outputs written) and give
    /// the I/O back.
    pub fn finish(mut self) -> Option<I> {
        lock(&self.shared.0).stop = true;
        self.thread.take().and_then(|t| t.join().ok())
    }
}

impl<I> VehicleIo for IoTask<I> {
    fn read(&mut self) -> Frame {
        let g = lock(&self.shared.0);
        let fresh = g.seq != self.seen;
        self.seen = g.seq;
        self.last_error.clone_from(&g.last_error);
        Frame {
            fresh: fresh && g.frame.fresh,
            ..g.frame
        }
    }

    fn write(&mut self, outputs: &[UnitOutputs; 4]) {
        let mut g = lock(&self.shared.0);
        g.outputs = merge_bursts(&g.outputs, outputs);
        g.posted += 1;
    }

    fn flush(&mut self) {
        let (m, cv) = &*self.shared;
        let g = lock(m);
        let want = g.posted;
        // Bounded: a link that hangs longer is the link's fault, reported by its counters.
        let _ = cv
            .wait_timeout_while(g, self.flush_limit, |g| g.written < want)
            .map_err(PoisonError::into_inner);
    }

    fn link(&self) -> LinkCounters {
        lock(&self.shared.0).link
    }

    fn last_error(&self) -> Option<&str> {
        self.last_error.as_deref()
    }
}

impl<I> Drop for IoTask<I> {
    fn drop(&mut self) {
        lock(&self.shared.0).stop = true;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
