//! The PLC program's behaviour that SDU assumes (docs/io.md), as a model: the watchdog on
//! the controller's heartbeat and the release of stepper pulses on a new heartbeat. The HIL
//! server runs it between the registers and the twin; a real PLC program must do the same.

use crate::map::{PlcParams, UNITS};
use sdu_hal::UnitOutputs;

/// The outputs a PLC holds when its watchdog has tripped: throttle 0, brake HIGH, e-lock
/// off, valves closed, no pulses (the stepper driver stays enabled, holding the plunger).
pub const WATCHDOG_OUTPUTS: UnitOutputs = UnitOutputs::IMMEDIATE_STOP;

/// The PLC's side of one cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlcProgram {
    params: PlcParams,
    last_heartbeat: Option<u16>,
    last_change_s: f64,
    /// Times the watchdog tripped.
    pub trips: u64,
    tripped: bool,
}

impl PlcProgram {
    /// A PLC just powered up: tripped until the first heartbeat.
    pub fn new(params: PlcParams) -> Self {
        Self {
            params,
            last_heartbeat: None,
            last_change_s: f64::NEG_INFINITY,
            trips: 0,
            tripped: true,
        }
    }

    /// The outputs to apply this cycle at `t_s`, from the output image's `written` outputs
    /// and `heartbeat`: the watchdog's safe outputs while the heartbeat stands still longer
    /// than the timeout; otherwise the written ones, with the pulses released only on a new
    /// heartbeat (once per controller tick).
    pub fn cycle(
        &mut self,
        t_s: f64,
        written: &[UnitOutputs; UNITS],
        heartbeat: u16,
    ) -> [UnitOutputs; UNITS] {
        let fresh = self.last_heartbeat != Some(heartbeat);
        if fresh {
            self.last_heartbeat = Some(heartbeat);
            self.last_change_s = t_s;
        }
        let stale = t_s - self.last_change_s > self.params.watchdog_timeout_s;
        if stale && !self.tripped {
            self.trips += 1;
        }
        self.tripped = stale || self.last_heartbeat.is_none();
        if self.tripped {
            return [WATCHDOG_OUTPUTS; UNITS];
        }
        let mut out = *written;
        if !fresh {
            for o in &mut out {
                o.stepper_pulses = 0;
            }
        }
        out
    }

    /// The watchdog holds the outputs safe now.
    pub fn tripped(&self) -> bool {
        self.tripped
    }

    /// The last heartbeat seen (0 before the first).
    pub fn heartbeat_echo(&self) -> u16 {
        self.last_heartbeat.unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_watchdog_trips_when_the_heartbeat_stops_and_releases_pulses_once() {
        let mut plc = PlcProgram::new(PlcParams {
            cycle_s: 0.001,
            watchdog_timeout_s: 0.05,
        });
        let mut w = [UnitOutputs::OFF; UNITS];
        w[0].throttle_v = 3.0;
        w[0].stepper_pulses = 4;
        w[0].e_lock = true;
        let out = plc.cycle(0.0, &w, 1);
        assert!(!plc.tripped());
        assert_eq!(
            out[0].stepper_pulses, 4,
            "a new heartbeat releases the pulses"
        );
        let out = plc.cycle(0.001, &w, 1);
        assert_eq!(out[0].stepper_pulses, 0, "once");
        assert_eq!(out[0].throttle_v, 3.0);
        // The heartbeat stands still: safe after the timeout, not before.
        assert!(!plc.tripped());
        let out = plc.cycle(0.0505, &w, 1);
        assert!(plc.tripped());
        assert_eq!(out, [WATCHDOG_OUTPUTS; UNITS]);
        assert_eq!(plc.trips, 1);
        // It moves again: released.
        let out = plc.cycle(0.06, &w, 2);
        assert!(!plc.tripped());
        assert_eq!(out[0].throttle_v, 3.0);
        assert_eq!(plc.heartbeat_echo(), 2);
    }
}
