//! Time for the loop, injected: the loop asks a [`Clock`] for the time and to sleep until a
//! deadline; the real one is the kernel's monotonic clock with absolute-deadline sleeps
//! (`clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME)`), so a late wake-up never shifts the
//! following deadlines; a test's clock advances by itself.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

/// A monotonic clock the loop sleeps on.
pub trait Clock {
    /// Time since the clock's origin.
    fn now(&mut self) -> Duration;
    /// Return at `deadline` or later (at once if it has passed).
    fn sleep_until(&mut self, deadline: Duration);
}

/// The kernel's `CLOCK_MONOTONIC`, with absolute-deadline sleeps.
#[derive(Clone, Copy, Debug, Default)]
pub struct MonotonicClock;

impl Clock for MonotonicClock {
    fn now(&mut self) -> Duration {
        use nix::time::{ClockId, clock_gettime};
        // CLOCK_MONOTONIC cannot fail on Linux for a valid clock id; zero if it ever did.
        clock_gettime(ClockId::CLOCK_MONOTONIC).map_or(Duration::ZERO, Duration::from)
    }

    fn sleep_until(&mut self, deadline: Duration) {
        use nix::errno::Errno;
        use nix::sys::time::TimeSpec;
        use nix::time::{ClockId, ClockNanosleepFlags, clock_nanosleep};
        let at = TimeSpec::from(deadline);
        loop {
            match clock_nanosleep(
                ClockId::CLOCK_MONOTONIC,
                ClockNanosleepFlags::TIMER_ABSTIME,
                &at,
            ) {
                // A signal woke it: the deadline is absolute, sleep again.
                Err(Errno::EINTR) => continue,
                _ => return,
            }
        }
    }
}

/// A clock that jumps to each deadline (and `lag` past it): a loop on it runs as fast as
/// the machine allows, for tests and replays.
#[derive(Clone, Copy, Debug, Default)]
pub struct SteppedClock {
    /// Now.
    pub now: Duration,
    /// How late each wake-up is.
    pub lag: Duration,
}

impl Clock for SteppedClock {
    fn now(&mut self) -> Duration {
        self.now
    }

    fn sleep_until(&mut self, deadline: Duration) {
        if deadline > self.now {
            self.now = deadline + self.lag;
        }
    }
}

/// A stepped clock whose time others can read: the simulated time of a software-in-the-loop
/// run, which the plant reads to know the tick it is sensed and actuated at (copper-rs's
/// simulation mode: the loop is the vehicle's, the clock the simulation's). Clones share
/// one time.
#[derive(Clone, Debug, Default)]
pub struct SharedClock(Arc<AtomicU64>);

impl SharedClock {
    /// Now, as every clone reads it.
    pub fn time(&self) -> Duration {
        Duration::from_nanos(self.0.load(Ordering::Relaxed))
    }
}

impl Clock for SharedClock {
    fn now(&mut self) -> Duration {
        self.time()
    }

    fn sleep_until(&mut self, deadline: Duration) {
        let ns = u64::try_from(deadline.as_nanos()).unwrap_or(u64::MAX);
        self.0.fetch_max(ns, Ordering::Relaxed);
    }
}

/// The clock a run was given: the kernel's, or a simulated one (lock step with a HIL on
/// loopback: each tick starts when the previous one has ended, its deadline the
/// simulated time; `sdu run --lockstep`).
#[derive(Clone, Copy, Debug)]
pub enum RunClock {
    /// `CLOCK_MONOTONIC`.
    Monotonic(MonotonicClock),
    /// Jumps to each deadline.
    Simulated(SteppedClock),
}

impl Clock for RunClock {
    fn now(&mut self) -> Duration {
        match self {
            RunClock::Monotonic(c) => c.now(),
            RunClock::Simulated(c) => c.now(),
        }
    }

    fn sleep_until(&mut self, deadline: Duration) {
        match self {
            RunClock::Monotonic(c) => c.sleep_until(deadline),
            RunClock::Simulated(c) => c.sleep_until(deadline),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_monotonic_clock_sleeps_until_an_absolute_deadline() {
        let mut c = MonotonicClock;
        let t0 = c.now();
        let deadline = t0 + Duration::from_millis(5);
        c.sleep_until(deadline);
        let t1 = c.now();
        assert!(
            t1 >= deadline,
            "woke before the deadline: {t1:?} < {deadline:?}"
        );
        // A passed deadline returns at once (the bound only tells "at once" from "never": a
        // loaded machine may take its time to schedule the thread again).
        c.sleep_until(t0);
        assert!(c.now() - t1 < Duration::from_secs(5));
    }

    #[test]
    fn a_shared_clock_jumps_to_each_deadline_and_every_clone_reads_it() {
        let mut c = SharedClock::default();
        let reader = c.clone();
        c.sleep_until(Duration::from_millis(3));
        assert_eq!(reader.time(), Duration::from_millis(3));
        // A passed deadline does not turn it back.
        c.sleep_until(Duration::from_millis(1));
        assert_eq!(c.now(), Duration::from_millis(3));
    }
}
