//! The loop contract: one tick counter drives every task; rates are integer dividers of the
//! tick; the measured tick length (`dt`, injected) is checked for overruns.
//!
//! | task | rate | runs when |
//! |---|---|---|
//! | conditioning, damping law, inverse strut, stepper pulses, valve timing, fault detection, supervisor | 1 kHz (every tick) | always |
//! | wheel speed (hall), speed PI, VEC200 outputs, twist limits, kinematics, odometry | 100 Hz | `tick % 10 == 0` |
//! | levelling decision | 10 Hz | `tick % 100 == 0` |
//!
//! Slower tasks use the time actually elapsed since their previous run (the sum of the
//! injected `dt` values), not a nominal period, so a late tick does not distort them.
//! Safety reactions (immediate stop, hold) take effect on the tick they are decided, not at
//! the next drive tick.

use sdu_params::Params;
/// Loop rates.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Rates {
    /// Nominal controller tick period (1 kHz).
    #[param(
        default = 0.001,
        unit = "s",
        range = "[1e-05, 0.1]",
        source = "assumed: damping-law rate, 2 plunger steps per tick"
    )]
    pub tick_period_s: f64,
    /// Drive tasks (hall speed, wheel PI, kinematics, odometry) every this many ticks.
    #[param(default = 10, unit = "-", range = "[1, 1000]", source = "assumed")]
    pub drive_divider: u32,
    /// Levelling decisions every this many ticks.
    #[param(default = 100, unit = "-", range = "[1, 100000]", source = "assumed")]
    pub levelling_divider: u32,
    /// A tick longer than this multiple of the period is an overrun.
    #[param(default = 1.5, unit = "-", range = "[1, 100]", source = "assumed")]
    pub overrun_factor: f64,
    /// Consecutive overruns that make a persistent overrun (controlled stop).
    #[param(default = 5, unit = "-", range = "[1, 1000000.0]", source = "assumed")]
    pub persistent_overruns: u32,
}

impl Rates {
    /// These rates with the tick at `rate_hz`, the slower tasks keeping their periods (the
    /// drive tasks every `tick_period_s × drive_divider`, 10 ms by default; levelling every
    /// `tick_period_s × levelling_divider`, 100 ms): what a runtime on a slower link (or a
    /// faster machine) runs. Refused when a task period is not a whole number of ticks, or
    /// the tick leaves the declared range of `tick_period_s`.
    pub fn at_rate_hz(&self, rate_hz: f64) -> Result<Rates, RateError> {
        let err = RateError {
            rate_hz,
            drive_period_s: self.tick_period_s * self.drive_divider as f64,
            levelling_period_s: self.tick_period_s * self.levelling_divider as f64,
        };
        // A rate that is not positive and finite gives a tick outside the range too.
        let tick = 1.0 / rate_hz;
        let (lo, hi) = (1e-5, 0.1); // the declared range of `tick_period_s`
        if !(lo..=hi).contains(&tick) {
            return Err(err);
        }
        let divider = |period_s: f64| -> Option<u32> {
            let n = period_s / tick;
            if !(0.5..=u32::MAX as f64).contains(&n) {
                return None;
            }
            let whole = (n + 0.5) as u32;
            let off = whole as f64 * tick - period_s;
            (off.abs() <= 1e-9 * period_s).then_some(whole)
        };
        match (divider(err.drive_period_s), divider(err.levelling_period_s)) {
            (Some(d), Some(l)) => Ok(Rates {
                tick_period_s: tick,
                drive_divider: d,
                levelling_divider: l,
                ..*self
            }),
            _ => Err(err),
        }
    }

    /// Which tasks run at `tick`.
    pub const fn schedule(&self, tick: u64) -> Schedule {
        Schedule {
            tick,
            drive: self.drive_divider == 0 || tick.is_multiple_of(self.drive_divider as u64),
            levelling: self.levelling_divider == 0
                || tick.is_multiple_of(self.levelling_divider as u64),
        }
    }
}

/// A tick rate the controller cannot run at.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error(
    "the controller cannot tick at {} Hz: its drive period ({} s) and levelling period ({} s) must be whole numbers of ticks, and the tick within 1e-05 ..= 0.1 s (rates that work: multiples of {} Hz)",
    sdu_params::Num(*.rate_hz),
    sdu_params::Num(*.drive_period_s),
    sdu_params::Num(*.levelling_period_s),
    sdu_params::Num(1.0 / *.drive_period_s)
)]
pub struct RateError {
    /// The rate asked for \[Hz\].
    pub rate_hz: f64,
    /// The drive tasks' period \[s\].
    pub drive_period_s: f64,
    /// The levelling decision's period \[s\].
    pub levelling_period_s: f64,
}

/// The tasks due in one tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Schedule {
    /// The tick number.
    pub tick: u64,
    /// The 100 Hz drive tasks run.
    pub drive: bool,
    /// The 10 Hz levelling decision runs.
    pub levelling: bool,
}

/// Tick-length check.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LoopTimer {
    overruns: u32,
    consecutive: u32,
}

/// Result of one tick-length check.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickTiming {
    /// The `dt` to use \[s\] (the nominal period when the given one is not usable).
    pub dt_s: f64,
    /// This tick overran (or its `dt` was invalid).
    pub overrun: bool,
    /// `persistent_overruns` consecutive overruns.
    pub persistent: bool,
}

impl LoopTimer {
    /// No overrun yet.
    pub const fn new() -> Self {
        Self {
            overruns: 0,
            consecutive: 0,
        }
    }

    /// Check the injected tick length. A non-finite or non-positive `dt` counts as an
    /// overrun and is replaced by the nominal period; a `dt` above 100 periods is clamped
    /// there (the filters stay bounded after a long stall).
    pub fn check(&mut self, rates: &Rates, dt_s: f64) -> TickTiming {
        let nominal = rates.tick_period_s;
        let valid = dt_s.is_finite() && dt_s > 0.0;
        let overrun = !valid || dt_s > rates.overrun_factor * nominal;
        if overrun {
            self.overruns = self.overruns.saturating_add(1);
            self.consecutive = self.consecutive.saturating_add(1);
        } else {
            self.consecutive = 0;
        }
        TickTiming {
            dt_s: if valid {
                dt_s.min(100.0 * nominal)
            } else {
                nominal
            },
            overrun,
            persistent: self.consecutive >= rates.persistent_overruns.max(1),
        }
    }

    /// Overruns counted since start.
    pub const fn overruns(&self) -> u32 {
        self.overruns
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    extern crate std;
    use std::format;

    #[test]
    fn another_tick_rate_keeps_the_task_periods_or_is_refused() {
        let base = Rates::THESIS;
        let r = base.at_rate_hz(100.0).expect("100 Hz");
        assert_eq!((r.drive_divider, r.levelling_divider), (1, 10));
        assert!((r.tick_period_s - 0.01).abs() < 1e-15);
        let r = base.at_rate_hz(500.0).expect("500 Hz");
        assert_eq!((r.drive_divider, r.levelling_divider), (5, 50));
        assert_eq!(base.at_rate_hz(1000.0), Ok(base));
        // Not a whole number of ticks per drive period by a hair: still refused.
        assert!(base.at_rate_hz(100.0001).is_err());
        for bad in [
            50.0,
            150.0,
            333.0,
            0.0,
            -100.0,
            f64::NAN,
            f64::INFINITY,
            1e6,
        ] {
            let e = base.at_rate_hz(bad).expect_err("refused");
            assert!(format!("{e}").contains("multiples of 100 Hz"), "{e}");
        }
    }

    #[test]
    fn schedule_dividers() {
        let r = Rates::THESIS;
        let drive = (0..1000).filter(|&t| r.schedule(t).drive).count();
        let lev = (0..1000).filter(|&t| r.schedule(t).levelling).count();
        assert_eq!((drive, lev), (100, 10));
        assert!(r.schedule(0).drive && r.schedule(0).levelling);
        assert!(!r.schedule(5).drive);
    }

    #[test]
    fn overruns_are_counted_and_become_persistent() {
        let r = Rates::THESIS;
        let mut t = LoopTimer::new();
        assert!(!t.check(&r, 0.001).overrun);
        assert!(!t.check(&r, 0.0015).overrun, "1.5× is the limit, inclusive");
        for k in 1..=5 {
            let c = t.check(&r, 0.002);
            assert!(c.overrun && c.persistent == (k >= 5));
        }
        assert!(!t.check(&r, 0.001).persistent);
        let c = t.check(&r, f64::NAN);
        assert!(c.overrun && c.dt_s == 0.001);
        assert_eq!(t.check(&r, 1.0).dt_s, 0.1);
        assert_eq!(t.overruns(), 7);
    }
}
