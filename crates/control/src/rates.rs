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
        unit = "s",
        range = "[1e-05, 0.1]",
        source = "assumed: damping-law rate, 2 plunger steps per tick"
    )]
    pub tick_period_s: f64,
    /// Drive tasks (hall speed, wheel PI, kinematics, odometry) every this many ticks.
    #[param(unit = "-", range = "[1, 1000]", source = "assumed")]
    pub drive_divider: u32,
    /// Levelling decisions every this many ticks.
    #[param(unit = "-", range = "[1, 100000]", source = "assumed")]
    pub levelling_divider: u32,
    /// A tick longer than this multiple of the period is an overrun.
    #[param(unit = "-", range = "[1, 100]", source = "assumed")]
    pub overrun_factor: f64,
    /// Consecutive overruns that make a persistent overrun (controlled stop).
    #[param(unit = "-", range = "[1, 1000000.0]", source = "assumed")]
    pub persistent_overruns: u32,
}

impl Rates {
    /// 1 kHz / 100 Hz / 10 Hz.
    pub const fn thesis_default() -> Self {
        Self {
            tick_period_s: 0.001,
            drive_divider: 10,
            levelling_divider: 100,
            overrun_factor: 1.5,
            persistent_overruns: 5,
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

    #[test]
    fn schedule_dividers() {
        let r = Rates::thesis_default();
        let drive = (0..1000).filter(|&t| r.schedule(t).drive).count();
        let lev = (0..1000).filter(|&t| r.schedule(t).levelling).count();
        assert_eq!((drive, lev), (100, 10));
        assert!(r.schedule(0).drive && r.schedule(0).levelling);
        assert!(!r.schedule(5).drive);
    }

    #[test]
    fn overruns_are_counted_and_become_persistent() {
        let r = Rates::thesis_default();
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
