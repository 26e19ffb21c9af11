//! The PLC program's behaviour that SDU assumes (docs/io.md), as a model: the watchdog on
//! the controller's heartbeat, and the pulse-train output of each stepper — a new heartbeat
//! starts that tick's burst (`pulses` at `rate`), which the PTO then emits over the PLC
//! cycles it takes; a request that comes while a burst still runs waits for it (each burst
//! keeps its own direction and rate, as motion commands with buffer mode "queue" do). The HIL server runs
//! it between the registers and the twin; a real PLC program must do the same.

use crate::map::{PlcParams, UNITS};
use sdu_hal::UnitOutputs;

/// The outputs a PLC holds when its watchdog has tripped: throttle 0, brake HIGH, e-lock
/// off, valves closed, no pulses (the stepper driver stays enabled, holding the plunger).
pub const WATCHDOG_OUTPUTS: UnitOutputs = UnitOutputs::IMMEDIATE_STOP;

/// One burst: pulses left, in which direction, at which rate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Burst {
    remaining: u32,
    rate_steps_per_s: f64,
    closing: bool,
}

/// One stepper's pulse-train output: the burst running and those waiting.
#[derive(Clone, Debug, Default, PartialEq)]
struct Pto {
    queue: std::collections::VecDeque<Burst>,
    /// Pulses due but not whole yet (a rate × cycle that is not an integer).
    carry: f64,
    /// The direction and the frequency now (held between bursts).
    closing: bool,
    rate_steps_per_s: f64,
}

/// The most bursts a pulse-train output queues (a controller that asks faster than the
/// pulses go loses the oldest; its monitor check sees it).
const MAX_QUEUED: usize = 16;

impl Pto {
    fn push(&mut self, b: Burst) {
        if b.remaining == 0 {
            return;
        }
        if self.queue.len() == MAX_QUEUED {
            self.queue.pop_front();
        }
        self.queue.push_back(b);
    }

    /// The pulses this cycle of `cycle_s` emits: the running burst at its rate, and when it
    /// ends inside the cycle the next ones for the rest of the cycle, as long as they go in
    /// the same direction (a cycle's outputs carry one direction).
    fn emit(&mut self, cycle_s: f64, accel_steps_per_s2: f64, start_stop_steps_per_s: f64) -> u16 {
        let mut left_s = cycle_s;
        let mut emitted: u32 = 0;
        let mut ramped = false;
        while let Some(b) = self.queue.front_mut() {
            if emitted > 0 && b.closing != self.closing {
                break;
            }
            // The frequency: from rest or at a reversal at most the start/stop rate, then
            // ramped towards the burst's (once per cycle).
            if self.rate_steps_per_s <= 0.0 || b.closing != self.closing {
                self.rate_steps_per_s = b.rate_steps_per_s.min(start_stop_steps_per_s);
                ramped = true;
            } else if !ramped {
                let dv = accel_steps_per_s2 * cycle_s;
                self.rate_steps_per_s = b
                    .rate_steps_per_s
                    .clamp(self.rate_steps_per_s - dv, self.rate_steps_per_s + dv);
                ramped = true;
            }
            self.closing = b.closing;
            let rate = self.rate_steps_per_s;
            if rate <= 0.0 {
                self.queue.pop_front();
                continue;
            }
            let needed_s = (f64::from(b.remaining) - self.carry).max(0.0) / rate;
            if needed_s <= left_s {
                emitted += b.remaining;
                left_s -= needed_s;
                self.carry = 0.0;
                self.queue.pop_front();
                continue;
            }
            let due = self.carry + rate * left_s;
            let whole = (due.floor() as u32).min(b.remaining);
            self.carry = due - f64::from(whole);
            b.remaining -= whole;
            emitted += whole;
            break;
        }
        if self.queue.is_empty() {
            self.carry = 0.0;
            if emitted == 0 {
                // Nothing to emit: the output stands (the next burst starts from rest).
                self.rate_steps_per_s = 0.0;
            }
        }
        emitted.min(u32::from(u16::MAX)) as u16
    }
}

/// The PLC's side of one cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct PlcProgram {
    params: PlcParams,
    pto: [Pto; UNITS],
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
            pto: Default::default(),
            last_heartbeat: None,
            last_change_s: f64::NEG_INFINITY,
            trips: 0,
            tripped: true,
        }
    }

    /// The outputs to apply this cycle at `t_s`, from the output image's `written` outputs
    /// and `heartbeat`: the watchdog's safe outputs while the heartbeat stands still longer
    /// than the timeout; otherwise the written ones, each stepper's pulses being what its
    /// pulse-train output emits in this cycle (a new heartbeat starts a new burst).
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
            self.pto = Default::default();
            return [WATCHDOG_OUTPUTS; UNITS];
        }
        let mut out = *written;
        for (o, pto) in out.iter_mut().zip(self.pto.iter_mut()) {
            if fresh {
                pto.push(Burst {
                    remaining: u32::from(o.stepper_pulses),
                    rate_steps_per_s: o.stepper_rate_steps_per_s,
                    closing: o.stepper_closing,
                });
            }
            o.stepper_pulses = pto.emit(
                self.params.cycle_s,
                self.params.pulse_accel_steps_per_s2,
                self.params.pulse_start_stop_rate_steps_per_s,
            );
            // The pulse-train output's direction and frequency hold until the next burst.
            o.stepper_rate_steps_per_s = pto.rate_steps_per_s;
            o.stepper_closing = pto.closing;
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
    fn the_pulse_train_spreads_a_burst_over_the_cycles_at_its_rate() {
        let mut plc = PlcProgram::new(PlcParams {
            cycle_s: 0.001,
            watchdog_timeout_s: 0.05,
            pulse_accel_steps_per_s2: 1e7,
            pulse_start_stop_rate_steps_per_s: 1e6,
        });
        let mut w = [UnitOutputs::OFF; UNITS];
        w[0].stepper_pulses = 6;
        w[0].stepper_rate_steps_per_s = 2500.0; // 2.5 pulses per 1 ms cycle
        let emitted: Vec<u16> = (0..5)
            .map(|k| plc.cycle(k as f64 * 0.001, &w, 1)[0].stepper_pulses)
            .collect();
        assert_eq!(
            emitted,
            vec![2, 3, 1, 0, 0],
            "6 pulses at 2.5 per cycle, then done"
        );
        // A request while a burst runs waits for it, in its own direction.
        w[0].stepper_pulses = 10;
        assert_eq!(plc.cycle(0.005, &w, 2)[0].stepper_pulses, 2);
        w[0].stepper_closing = true;
        w[0].stepper_pulses = 3;
        let bursts: Vec<(u16, bool)> = (0..10)
            .map(|k| {
                let o = plc.cycle(0.006 + k as f64 * 0.001, &w, 3)[0];
                (o.stepper_pulses, o.stepper_closing)
            })
            .collect();
        let opening: u16 = bursts.iter().filter(|b| !b.1).map(|b| b.0).sum();
        let closing: u16 = bursts.iter().filter(|b| b.1).map(|b| b.0).sum();
        assert_eq!((opening, closing), (8, 3), "{bursts:?}");
    }

    #[test]
    fn the_pulse_frequency_ramps_while_turning_and_jumps_from_rest() {
        let mut plc = PlcProgram::new(PlcParams {
            cycle_s: 0.01,
            watchdog_timeout_s: 0.05,
            pulse_accel_steps_per_s2: 20_000.0,
            pulse_start_stop_rate_steps_per_s: 500.0,
        });
        let mut w = [UnitOutputs::OFF; UNITS];
        w[0].stepper_pulses = 5; // 10 ms at 500 steps/s: one cycle
        w[0].stepper_rate_steps_per_s = 500.0;
        let o = plc.cycle(0.0, &w, 1)[0];
        assert_eq!(o.stepper_rate_steps_per_s, 500.0, "from rest: at once");
        assert_eq!(o.stepper_pulses, 5);
        // Asked for 2000 steps/s while turning: 200 steps/s more per 10 ms cycle.
        w[0].stepper_rate_steps_per_s = 2000.0;
        let rates: Vec<f64> = (1..4)
            .map(|k| plc.cycle(k as f64 * 0.01, &w, 1 + k as u16)[0].stepper_rate_steps_per_s)
            .collect();
        assert_eq!(rates, vec![700.0, 900.0, 1100.0]);
        // After a pause (nothing queued) it starts again from the start/stop rate.
        w[0].stepper_pulses = 0;
        plc.cycle(0.04, &w, 5);
        plc.cycle(0.05, &w, 6);
        w[0].stepper_pulses = 20;
        let o = plc.cycle(0.06, &w, 7)[0];
        assert_eq!(o.stepper_rate_steps_per_s, 500.0);
    }

    #[test]
    fn the_watchdog_trips_when_the_heartbeat_stops() {
        let mut plc = PlcProgram::new(PlcParams {
            cycle_s: 0.001,
            watchdog_timeout_s: 0.05,
            pulse_accel_steps_per_s2: 1e7,
            pulse_start_stop_rate_steps_per_s: 1e6,
        });
        let mut w = [UnitOutputs::OFF; UNITS];
        w[0].throttle_v = 3.0;
        w[0].e_lock = true;
        assert!(plc.tripped(), "tripped until the first heartbeat");
        let out = plc.cycle(0.0, &w, 1);
        assert!(!plc.tripped());
        assert_eq!(out[0].throttle_v, 3.0);
        // The heartbeat stands still: safe after the timeout, not before.
        plc.cycle(0.0495, &w, 1);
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
