//! Plunger stepper: orifice fraction → step target → rate-limited pulses; homing; position
//! check against the driver's phase-origin monitor.
//!
//! Orifice area vs plunger travel x (SPEC §1, law assumed): linear from the full area at
//! x = 0 (plunger retracted) to `min_area_fraction` of it at x = `travel_m`, never closed:
//! `A/A_full = 1 − (1 − f_min)·x/travel`. Lead screw 2 mm/rev and 200 steps/rev give
//! 0.01 mm per step, 250 steps over the 2.5 mm travel. The step rate follows a trapezoidal
//! profile (jump to the 500 steps/s start/stop rate, then 20 000 steps/s² up to 2000 steps/s,
//! reversals through rest), because a stepper asked to jump to its maximum rate stalls: the
//! full travel takes ≈ 181 ms — four wheel-hop periods (≈ 45 ms) and ≈ 0.6 of a body-mode
//! period (≈ 320 ms). That is the plunger's bandwidth limit.
//!
//! The position is counted open-loop from the emitted pulses, after homing: at start (and
//! after a reset that follows a stepper alarm or a lost position) the plunger is driven
//! `travel + margin` steps towards the open end stop, where it stalls harmlessly, and the
//! count is zeroed.
//!
//! The BS1D200P10 phase-origin monitor (App. O) is active when the excitation is at its
//! origin phase, once every `monitor_period_steps` full steps (4 for two-phase full-step
//! excitation; assumed). The first time it is seen active at rest after homing, its phase
//! is learned; afterwards, at rest, a monitor level that disagrees with the counted
//! position for `monitor_mismatch_ticks` samples means lost steps ("position lost").
//! A monitor that never becomes active (e.g. not wired) leaves the check disarmed.

use sdu_params::Params;
/// Plunger, lead screw and stepper (thesis App. M, N; SPEC §1).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PlungerParams {
    /// Lead-screw lead \[m/rev\]: 0.002. Thesis App. M.
    #[param(default = crate::plant_values::PlantValues::THESIS.lead_m, skip)]
    pub lead_m: f64,
    /// Full steps per revolution \[-\]: 200. Thesis App. N.
    #[param(default = crate::plant_values::PlantValues::THESIS.steps_per_rev, skip)]
    pub steps_per_rev: u32,
    /// Plunger travel from full to minimum area \[m\]: 0.0025. SPEC §1 (law assumed).
    #[param(default = crate::plant_values::PlantValues::THESIS.travel_m, skip)]
    pub travel_m: f64,
    /// Maximum step rate \[steps/s\]: 2000. SPEC §1, assumed.
    #[param(default = crate::plant_values::PlantValues::THESIS.max_rate_steps_per_s, skip)]
    pub max_rate_steps_per_s: f64,
    /// Step-rate acceleration limit \[steps/s²\]: 20 000 (`stepper.accel_steps_per_s2`,
    /// assumed, the twin's pulse-generator ramp). Without a ramp, a jump from rest to the
    /// maximum rate in one 1 ms tick needs 0.094 N·m of rotor torque alone, more than the
    /// 0.083 N·m holding torque (App. N): the stepper stalls (found in the SIL).
    #[param(default = crate::plant_values::PlantValues::THESIS.accel_steps_per_s2, skip)]
    pub accel_steps_per_s2: f64,
    /// Step rate the plunger stepper may jump to from rest (and back) in one tick.
    #[param(
        default = 500.0,
        unit = "steps/s",
        range = "[0, 1000000.0]",
        source = "assumed: the homing rate"
    )]
    pub start_stop_rate_steps_per_s: f64,
    /// Plunger homing step rate.
    #[param(
        default = 500.0,
        unit = "steps/s",
        range = "[1, 1000000.0]",
        source = "assumed: a quarter of the maximum rate"
    )]
    pub homing_rate_steps_per_s: f64,
    /// Extra homing steps beyond the full travel.
    #[param(
        default = 50,
        unit = "steps",
        range = "[0, 1000000.0]",
        source = "assumed: 20 % of the travel"
    )]
    pub homing_margin_steps: u32,
    /// Full steps per phase-origin monitor pulse (thesis App. O).
    #[param(
        default = 4,
        unit = "steps",
        range = "[0, 10000]",
        source = "assumed: 2-phase full step (0 disables the check)"
    )]
    pub monitor_period_steps: u32,
    /// At-rest samples of monitor disagreement before StepperPositionLost.
    #[param(
        default = 20,
        unit = "-",
        range = "[1, 65535]",
        source = "assumed: 20 ms"
    )]
    pub monitor_mismatch_ticks: u16,
}

impl PlungerParams {
    /// Plunger travel per step \[m\].
    pub fn step_m(&self) -> f64 {
        self.lead_m / self.steps_per_rev as f64
    }

    /// Steps over the full travel.
    pub fn travel_steps(&self) -> i32 {
        libm::round(self.travel_m / self.step_m()) as i32
    }

    /// Step position (0 = full open) for an area fraction, with `min_fraction` at full travel.
    pub fn steps_for_fraction(&self, fraction: f64, min_fraction: f64) -> i32 {
        let span = 1.0 - min_fraction;
        let f = if fraction.is_nan() { 1.0 } else { fraction };
        let x = ((1.0 - f) / span).clamp(0.0, 1.0);
        libm::round(x * self.travel_steps() as f64) as i32
    }

    /// Area fraction at a step position.
    pub fn fraction_for_steps(&self, steps: i32, min_fraction: f64) -> f64 {
        let x = (steps as f64 / self.travel_steps() as f64).clamp(0.0, 1.0);
        1.0 - (1.0 - min_fraction) * x
    }
}

/// What the stepper outputs do this tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepperCommand {
    /// Pulses to emit during the tick.
    pub pulses: u16,
    /// Direction: `true` = closing (plunger in).
    pub closing: bool,
    /// Pulse rate \[steps/s\].
    pub rate_steps_per_s: f64,
    /// Driver activation.
    pub enable: bool,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    /// Steps still to go towards the open stop (`None`: not yet started).
    Homing {
        remaining: Option<u32>,
    },
    Ready,
    Disabled,
}

/// Stepper drive state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepperDrive {
    /// Parameters.
    pub params: PlungerParams,
    phase: Phase,
    position_steps: i32,
    budget_steps: f64,
    rate_steps_per_s: f64,
    last_pulses: u16,
    learned_phase: Option<u32>,
    mismatch_ticks: u16,
    position_lost: bool,
}

impl StepperDrive {
    /// A drive that starts by homing.
    pub const fn new(params: PlungerParams) -> Self {
        Self {
            params,
            phase: Phase::Homing { remaining: None },
            position_steps: 0,
            budget_steps: 0.0,
            rate_steps_per_s: 0.0,
            last_pulses: 0,
            learned_phase: None,
            mismatch_ticks: 0,
            position_lost: false,
        }
    }

    /// Start (or restart) homing; clears "position lost".
    pub fn start_homing(&mut self) {
        self.phase = Phase::Homing { remaining: None };
        self.position_lost = false;
        self.learned_phase = None;
        self.mismatch_ticks = 0;
    }

    /// True once homed and not disabled.
    pub fn is_homed(&self) -> bool {
        matches!(self.phase, Phase::Ready)
    }

    /// True while homing.
    pub fn is_homing(&self) -> bool {
        matches!(self.phase, Phase::Homing { .. })
    }

    /// The counted plunger position \[steps\] (0 = full open).
    pub const fn position_steps(&self) -> i32 {
        self.position_steps
    }

    /// True when the monitor check found lost steps (cleared by homing).
    pub const fn position_lost(&self) -> bool {
        self.position_lost
    }

    /// One tick: `target_steps` (ignored while homing), `enable` false on a stepper alarm
    /// (the driver is switched off and the position is no longer trusted), the monitor level
    /// sampled this tick, and `dt_s`.
    pub fn update(
        &mut self,
        target_steps: i32,
        enable: bool,
        monitor: bool,
        dt_s: f64,
    ) -> StepperCommand {
        let p = self.params;
        let dt = if dt_s.is_finite() { dt_s.max(0.0) } else { 0.0 };
        if !enable {
            self.phase = Phase::Disabled;
            self.last_pulses = 0;
            self.budget_steps = 0.0;
            self.rate_steps_per_s = 0.0;
            return StepperCommand::default();
        }
        match self.phase {
            Phase::Disabled => {
                // Enabled again (alarm cleared): hold still until homing is requested.
                self.last_pulses = 0;
                StepperCommand {
                    enable: true,
                    ..StepperCommand::default()
                }
            }
            Phase::Homing { remaining } => {
                let remaining =
                    remaining.unwrap_or(p.travel_steps().max(0) as u32 + p.homing_margin_steps);
                let n = self.take_budget(p.homing_rate_steps_per_s, dt, remaining);
                let left = remaining - n;
                self.phase = if left == 0 {
                    self.position_steps = 0;
                    self.budget_steps = 0.0;
                    Phase::Ready
                } else {
                    Phase::Homing {
                        remaining: Some(left),
                    }
                };
                self.last_pulses = n as u16;
                // The homing pulse train runs at its rate throughout, also in a tick that
                // carries no whole pulse (500 steps/s at 1 ms is a pulse every other tick):
                // the motor keeps turning, as in the Ready phase below.
                StepperCommand {
                    pulses: n as u16,
                    closing: false,
                    rate_steps_per_s: p.homing_rate_steps_per_s,
                    enable: true,
                }
            }
            Phase::Ready => {
                self.check_monitor(monitor);
                let target = target_steps.clamp(0, p.travel_steps());
                let diff = target - self.position_steps;
                let v = self.next_rate(diff, dt);
                self.rate_steps_per_s = v;
                // Still moving the other way (braking after a target reversal) or towards
                // the target: pulses go in the direction of the rate. At rest (the tick a
                // reversal passes through) towards the target, either way: a step carried
                // in the budget may go out (at the start/stop rate, below).
                let closing = v > 0.0 || (v == 0.0 && diff > 0);
                let wanted = if diff != 0 && (v == 0.0 || (v > 0.0) == (diff > 0)) {
                    diff.unsigned_abs()
                } else if v != 0.0 {
                    u32::from(u16::MAX)
                } else {
                    0
                };
                // An overshoot (braking past the target, which a long tick cannot avoid)
                // stops at the travel's ends: pulses beyond them would stall against the
                // stop and be lost, and the count would no longer be the position.
                let room = if closing {
                    p.travel_steps() - self.position_steps
                } else {
                    self.position_steps
                };
                let wanted = wanted.min(room.max(0).unsigned_abs());
                let n = self.take_budget(libm::fabs(v), dt, wanted);
                if closing {
                    self.position_steps += n as i32;
                } else {
                    self.position_steps -= n as i32;
                }
                self.last_pulses = n as u16;
                // The pulse-train frequency runs while the motor moves, also in a tick that
                // happens to carry no whole pulse; a pulse from rest (the budget's carried
                // step at a reversal) goes out at the start/stop rate — a pulse train at
                // 0 Hz emits nothing.
                let vss = p.start_stop_rate_steps_per_s.min(p.max_rate_steps_per_s);
                let rate = if n > 0 {
                    libm::fabs(v).max(vss)
                } else {
                    libm::fabs(v)
                };
                StepperCommand {
                    pulses: n as u16,
                    closing,
                    rate_steps_per_s: rate,
                    enable: true,
                }
            }
        }
    }

    /// The signed step rate for this tick: towards the rate that stops exactly at the
    /// target (`√(2·a·|diff|)`, at least the start/stop rate, at most the maximum), changed
    /// by at most `a·dt` — except inside the start/stop band, where it may jump.
    fn next_rate(&self, diff: i32, dt: f64) -> f64 {
        let p = self.params;
        let vss = p.start_stop_rate_steps_per_s.min(p.max_rate_steps_per_s);
        let d = diff as f64;
        let goal = if diff == 0 {
            0.0
        } else {
            let mag = libm::sqrt(2.0 * p.accel_steps_per_s2 * libm::fabs(d))
                .clamp(vss, p.max_rate_steps_per_s);
            if d > 0.0 { mag } else { -mag }
        };
        let v = self.rate_steps_per_s;
        let dv = p.accel_steps_per_s2 * dt;
        let ramped = goal.clamp(v - dv, v + dv);
        // A reversal passes through rest (one tick at 0): no jump across zero.
        let (lo, hi) = if v > 0.0 {
            (0.0, vss)
        } else if v < 0.0 {
            (-vss, 0.0)
        } else {
            (-vss, vss)
        };
        let banded = goal.clamp(lo, hi);
        // The band is reachable when ramping can get into it this tick; then the rate may
        // take any value in it. The closest reachable rate to the goal wins.
        let band_reachable = v - dv <= vss && v + dv >= -vss;
        if band_reachable && libm::fabs(goal - banded) < libm::fabs(goal - ramped) {
            banded
        } else {
            ramped
        }
    }

    /// Steps allowed this tick at `rate`, at most `wanted`; the fractional remainder carries
    /// over, but never more than one tick's worth plus one step (no burst after a pause).
    fn take_budget(&mut self, rate: f64, dt: f64, wanted: u32) -> u32 {
        let per_tick = rate.max(0.0) * dt;
        self.budget_steps = (self.budget_steps + per_tick).min(per_tick + 1.0);
        let allowed = libm::floor(self.budget_steps).clamp(0.0, u16::MAX as f64) as u32;
        let n = allowed.min(wanted);
        self.budget_steps -= n as f64;
        if wanted == 0 {
            // Idle: do not bank steps.
            self.budget_steps = self.budget_steps.min(1.0);
        }
        n
    }

    fn check_monitor(&mut self, monitor: bool) {
        let p = self.params;
        if self.last_pulses != 0 || p.monitor_period_steps == 0 {
            return;
        }
        let period = p.monitor_period_steps as i32;
        let phase = self.position_steps.rem_euclid(period) as u32;
        match self.learned_phase {
            None => {
                if monitor {
                    self.learned_phase = Some(phase);
                }
            }
            Some(origin) => {
                let expected = phase == origin;
                if monitor != expected {
                    self.mismatch_ticks = self.mismatch_ticks.saturating_add(1);
                    if self.mismatch_ticks >= p.monitor_mismatch_ticks {
                        self.position_lost = true;
                    }
                } else {
                    self.mismatch_ticks = 0;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 1e-3;

    fn homed() -> StepperDrive {
        let mut s = StepperDrive::new(PlungerParams::THESIS);
        let mut n = 0;
        while !s.is_homed() {
            s.update(0, true, false, DT);
            n += 1;
            assert!(n < 10_000, "homing ends");
        }
        s
    }

    #[test]
    fn geometry_is_250_steps_of_10_um() {
        let p = PlungerParams::THESIS;
        assert!((p.step_m() - 1e-5).abs() < 1e-18);
        assert_eq!(p.travel_steps(), 250);
        assert_eq!(p.steps_for_fraction(1.0, 0.1), 0);
        assert_eq!(p.steps_for_fraction(0.1, 0.1), 250);
        assert_eq!(p.steps_for_fraction(0.55, 0.1), 125);
        assert_eq!(p.steps_for_fraction(0.0, 0.1), 250, "clamped");
        assert!((p.fraction_for_steps(125, 0.1) - 0.55).abs() < 1e-12);
    }

    #[test]
    fn homing_drives_open_travel_plus_margin_at_the_homing_rate() {
        let mut s = StepperDrive::new(PlungerParams::THESIS);
        let mut total = 0u32;
        let mut ticks = 0;
        while !s.is_homed() {
            let c = s.update(200, true, false, DT);
            assert!(!c.closing && c.enable);
            total += c.pulses as u32;
            ticks += 1;
        }
        assert_eq!(total, 300);
        // 300 steps at 500 steps/s = 0.6 s.
        assert!((ticks as f64 * DT - 0.6).abs() <= 2.0 * DT, "{ticks}");
        assert_eq!(s.position_steps(), 0);
    }

    /// A rate change the profile allows: at most a·dt, or into the start/stop band from
    /// within a·dt of it without crossing zero.
    fn allowed(p: &PlungerParams, from: f64, to: f64) -> bool {
        let dv = p.accel_steps_per_s2 * DT + 1e-9;
        let vss = p.start_stop_rate_steps_per_s;
        let same_side = to * from >= 0.0;
        (to - from).abs() <= dv || (same_side && to.abs() <= vss && from.abs() <= vss + dv)
    }

    #[test]
    fn full_travel_follows_the_trapezoidal_rate_profile() {
        let p = PlungerParams::THESIS;
        let mut s = homed();
        let mut ticks = 0;
        let mut prev_rate = 0.0;
        let mut total = 0u32;
        while s.position_steps() < 250 {
            let c = s.update(250, true, false, DT);
            assert!(c.closing && c.pulses <= 3);
            // Outside the start/stop band the rate changes by at most a·dt per tick.
            assert!(
                allowed(&p, prev_rate, c.rate_steps_per_s),
                "{prev_rate} → {c:?}"
            );
            assert!(c.rate_steps_per_s <= p.max_rate_steps_per_s);
            prev_rate = c.rate_steps_per_s;
            total += u32::from(c.pulses);
            ticks += 1;
            assert!(ticks < 1000);
        }
        assert_eq!(total, 250);
        // Closed form: jump to 500, ramp to 2000 at 20 000 steps/s² (93.75 steps,
        // 75 ms), cruise 62.5 steps (31.25 ms), ramp down (75 ms): 181.25 ms.
        let (vss, vmax, a): (f64, f64, f64) = (500.0, 2000.0, 20_000.0);
        let ramp_steps = (vmax * vmax - vss * vss) / (2.0 * a);
        let t = 2.0 * (vmax - vss) / a + (250.0 - 2.0 * ramp_steps) / vmax;
        assert!((t - 0.18125).abs() < 1e-12);
        // The discrete profile decides each tick's rate from the distance left at its
        // start, so it brakes slightly early: within 5 % (+2 ticks) of the closed form.
        let took = ticks as f64 * DT;
        assert!(
            took >= t - 2.0 * DT && took <= 1.05 * t + 2.0 * DT,
            "{ticks}"
        );
        // And back: starting again from rest inside the start/stop band.
        let c = s.update(0, true, false, DT);
        assert!(!c.closing && c.rate_steps_per_s <= p.start_stop_rate_steps_per_s);
    }

    #[test]
    fn a_target_reversal_brakes_before_turning() {
        let p = PlungerParams::THESIS;
        let mut s = homed();
        // Get up to speed towards 250.
        let mut c = StepperCommand::default();
        for _ in 0..60 {
            c = s.update(250, true, false, DT);
        }
        assert!(c.closing && c.rate_steps_per_s > 1500.0, "{c:?}");
        let mut prev = c.rate_steps_per_s;
        let at_reversal = s.position_steps();
        let mut max_pos = at_reversal;
        // Now back to 0: the rate falls at the acceleration limit, through the band, and
        // only then do pulses go the other way.
        for _ in 0..400 {
            c = s.update(0, true, false, DT);
            let signed = if c.closing {
                c.rate_steps_per_s
            } else {
                -c.rate_steps_per_s
            };
            assert!(allowed(&p, prev, signed), "{prev} → {signed}");
            prev = signed;
            max_pos = max_pos.max(s.position_steps());
        }
        assert!(max_pos > at_reversal, "it overshoots while braking");
        assert_eq!(s.position_steps(), 0);
    }

    #[test]
    fn disabled_driver_emits_nothing_and_needs_homing() {
        let mut s = homed();
        let c = s.update(100, false, false, DT);
        assert_eq!(c, StepperCommand::default());
        assert!(!s.is_homed());
        let c = s.update(100, true, false, DT);
        assert_eq!(c.pulses, 0, "no motion until re-homed");
        s.start_homing();
        assert!(s.is_homing());
    }

    #[test]
    fn a_pulse_always_goes_out_at_a_pulse_train_frequency() {
        // Targets that jump about (a damping law's): rates from √(2·a·d) are not whole
        // steps per tick, so the budget carries fractions, and a reversal tick (rate 0)
        // can carry a step — which a pulse train can only emit at a frequency (the
        // start/stop rate). Deterministic pseudo-random targets, 10 ms ticks.
        let dt = 0.01;
        let mut d = homed();
        let vss = d.params.start_stop_rate_steps_per_s;
        let travel = d.params.travel_steps() as u64;
        let mut x: u64 = 12345;
        let mut target = 0;
        for k in 0..5000 {
            if k % 7 == 0 {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                target = ((x >> 33) % (travel + 1)) as i32;
            }
            let c = d.update(target, true, false, dt);
            assert!(
                c.pulses == 0 || c.rate_steps_per_s >= vss,
                "tick {k}: {c:?}"
            );
        }
    }

    #[test]
    fn braking_past_a_target_never_runs_into_the_travel_ends() {
        // A 10 ms tick (100 Hz) cannot brake from the approach rate to rest at the target:
        // the planner overshoots, but not past the open end (nor the closed one).
        for dt in [0.001, 0.01] {
            let mut d = homed();
            let travel = d.params.travel_steps();
            let mut min_pos = i32::MAX;
            let mut max_pos = i32::MIN;
            let vss = d.params.start_stop_rate_steps_per_s;
            for target in [travel, 0, travel, 0, 120, 118, 130, 0] {
                for _ in 0..(2.0 / dt) as usize {
                    let c = d.update(target, true, false, dt);
                    // A pulse train emits at its frequency: pulses never go out at 0 Hz.
                    assert!(c.pulses == 0 || c.rate_steps_per_s >= vss, "{c:?}");
                    min_pos = min_pos.min(d.position_steps());
                    max_pos = max_pos.max(d.position_steps());
                }
                assert_eq!(d.position_steps(), target, "dt {dt}: reaches {target}");
            }
            assert!(
                min_pos >= 0 && max_pos <= travel,
                "dt {dt}: {min_pos}..{max_pos}"
            );
        }
    }

    /// Drive to `target` with ticks of `dt` until at rest on it; returns the ticks
    /// (pulses, rate, closing) of the move.
    fn move_to(d: &mut StepperDrive, target: i32, dt: f64) -> Vec<StepperCommand> {
        let mut ticks = Vec::new();
        loop {
            let c = d.update(target, true, false, dt);
            let at_rest = c.pulses == 0 && c.rate_steps_per_s == 0.0;
            if at_rest && d.position_steps() == target {
                return ticks;
            }
            ticks.push(c);
            assert!(ticks.len() < 10_000, "reaches {target}");
        }
    }

    extern crate std;
    use std::vec::Vec;

    #[test]
    fn homing_reports_itself_and_its_pulse_train_runs_at_the_homing_rate() {
        let p = PlungerParams::THESIS;
        let mut s = StepperDrive::new(p);
        assert!(s.is_homing() && !s.is_homed());
        let mut pulses = 0u32;
        while !s.is_homed() {
            assert!(s.is_homing());
            let c = s.update(0, true, false, DT);
            // 500 steps/s at 1 ms: a pulse every other tick, the train running throughout.
            assert!(c.pulses <= 1 && !c.closing && c.enable, "{c:?}");
            assert_eq!(c.rate_steps_per_s, p.homing_rate_steps_per_s, "{c:?}");
            pulses += u32::from(c.pulses);
        }
        assert_eq!(pulses, 300);
        assert!(!s.is_homing(), "homed");
        s.update(0, false, false, DT);
        assert!(!s.is_homing() && !s.is_homed(), "disabled");
    }

    #[test]
    fn a_re_enabled_driver_holds_energised_until_homing_is_requested() {
        let mut s = homed();
        s.update(100, false, false, DT);
        // The alarm has cleared: the driver is enabled (holding torque) but nothing moves
        // and the position is not trusted until homing.
        for _ in 0..100 {
            let c = s.update(100, true, false, DT);
            assert_eq!(
                c,
                StepperCommand {
                    enable: true,
                    ..StepperCommand::default()
                }
            );
            assert!(!s.is_homed() && !s.is_homing());
        }
    }

    #[test]
    fn opening_and_closing_moves_are_mirror_images() {
        // The profile knows no preferred direction: from the same state at mid travel, a move
        // k steps closing and one k steps opening emit the same pulses at the same rates,
        // and both land on the target. At 1 ms (sub-step budgets) and 10 ms (several steps
        // per tick), short moves inside the start/stop band and long ones at the full rate.
        for dt in [DT, 0.01] {
            let mut mid = homed();
            move_to(&mut mid, 125, dt);
            for k in [1, 2, 3, 5, 9, 30, 60, 124] {
                let (mut close, mut open) = (mid, mid);
                let c = move_to(&mut close, 125 + k, dt);
                let o = move_to(&mut open, 125 - k, dt);
                assert_eq!(c.len(), o.len(), "dt {dt}, ±{k}: ticks");
                for (n, (a, b)) in c.iter().zip(o.iter()).enumerate() {
                    assert_eq!(
                        (a.pulses, a.rate_steps_per_s),
                        (b.pulses, b.rate_steps_per_s),
                        "dt {dt}, ±{k}, tick {n}"
                    );
                    assert!(a.pulses == 0 || a.closing, "dt {dt}, +{k}, tick {n}: {a:?}");
                    assert!(
                        b.pulses == 0 || !b.closing,
                        "dt {dt}, −{k}, tick {n}: {b:?}"
                    );
                }
                let total: u32 = c.iter().map(|t| u32::from(t.pulses)).sum();
                assert_eq!(total, k as u32, "dt {dt}, ±{k}: no overshoot from rest");
            }
        }
    }

    #[test]
    fn a_move_within_one_tick_of_the_start_stop_rate_lands_in_that_tick() {
        // 10 ms at 500 steps/s is 5 steps: a target up to 5 steps away is reached in the
        // first tick, with exactly the steps needed, and the plunger stops there.
        let dt = 0.01;
        let mut mid = homed();
        move_to(&mut mid, 125, dt);
        for k in [-5, -3, -1, 1, 3, 5] {
            let mut d = mid;
            let c = d.update(125 + k, true, false, dt);
            assert_eq!(i32::from(c.pulses), k.abs(), "{k}: {c:?}");
            assert_eq!(c.closing, k > 0);
            assert_eq!(d.position_steps(), 125 + k);
            for _ in 0..10 {
                assert_eq!(d.update(125 + k, true, false, dt).pulses, 0, "{k}: stays");
            }
            assert_eq!(d.position_steps(), 125 + k);
        }
    }

    #[test]
    fn reversals_either_way_brake_through_rest_and_turn_the_direction_line_first() {
        // Up to speed one way, then a target the other way: the signed rate falls at the
        // acceleration limit, passes through a tick at rest — in which the direction line
        // already points at the new target — and only then do pulses go the other way.
        let p = PlungerParams::THESIS;
        for (start, away, back) in [(0, 250, 0), (250, 0, 250)] {
            let mut s = homed();
            move_to(&mut s, start, DT);
            let mut c = StepperCommand::default();
            for _ in 0..60 {
                c = s.update(away, true, false, DT);
            }
            let towards_away = away > start;
            assert!(
                c.closing == towards_away && c.rate_steps_per_s > 1500.0,
                "{start} → {away}: {c:?}"
            );
            let signed = |c: &StepperCommand| {
                if c.closing {
                    c.rate_steps_per_s
                } else {
                    -c.rate_steps_per_s
                }
            };
            let mut prev = signed(&c);
            let mut rest_ticks = 0;
            let mut turned = false;
            for _ in 0..400 {
                let c = s.update(back, true, false, DT);
                let v = signed(&c);
                assert!(
                    allowed(&p, prev, v),
                    "{start} → {away} → {back}: {prev} → {v}"
                );
                if c.pulses > 0 {
                    // Pulses go in the direction of the rate: still away while braking.
                    assert_eq!(c.closing, prev > 0.0 || (prev == 0.0 && back > away));
                }
                if v == 0.0 && !turned {
                    rest_ticks += 1;
                    turned = true;
                    assert_eq!(
                        c.closing,
                        back > away,
                        "{start} → {away} → {back}: rest tick"
                    );
                }
                prev = v;
            }
            assert_eq!(rest_ticks, 1, "{start} → {away} → {back}");
            assert_eq!(s.position_steps(), back);
        }
    }

    #[test]
    fn reversals_are_mirror_images_too() {
        // From the same state at mid travel, away k steps and back, in both directions, with
        // the target turning while the plunger still moves: the same pulses at the same
        // rates, mirrored (the steps carried over a reversal included). 10 ms ticks carry
        // several steps and a fraction; 1 ms ticks less than two.
        for dt in [DT, 0.004, 0.01] {
            let mut mid = homed();
            move_to(&mut mid, 125, dt);
            for (k, ticks_away) in [(60, 3), (100, 7), (100, 12), (30, 5), (124, 20)] {
                let (mut close, mut open) = (mid, mid);
                for n in 0..ticks_away + 300 {
                    let (tc, to) = if n < ticks_away {
                        (125 + k, 125 - k)
                    } else {
                        (125 - k / 2, 125 + k / 2)
                    };
                    let a = close.update(tc, true, false, dt);
                    let b = open.update(to, true, false, dt);
                    assert_eq!(
                        (a.pulses, a.rate_steps_per_s),
                        (b.pulses, b.rate_steps_per_s),
                        "dt {dt}, ±{k}, turning after {ticks_away} ticks, tick {n}"
                    );
                    assert!(
                        a.pulses == 0 || a.closing != b.closing,
                        "tick {n}: {a:?} {b:?}"
                    );
                    assert_eq!(close.position_steps() - 125, 125 - open.position_steps());
                }
                assert_eq!(close.position_steps(), 125 - k / 2, "dt {dt}, ±{k}");
            }
        }
    }

    #[test]
    fn at_100_hz_a_running_pulse_train_carries_pulses_in_every_tick() {
        // 10 ms ticks: at or above the 500 steps/s start/stop rate a tick is worth ≥ 5
        // steps, so a tick that reports such a rate emits pulses — also when braking past a
        // target it reached with speed left (the motor cannot stop within the tick) — except
        // against the ends of the travel. Targets jump about inside the travel.
        let dt = 0.01;
        let mut d = homed();
        let vss = d.params.start_stop_rate_steps_per_s;
        let travel = d.params.travel_steps();
        let mut x: u64 = 987_654_321;
        let mut target = 125;
        let mut overshoots = 0;
        for k in 0..3000 {
            if k % 9 == 0 {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                target = 20 + ((x >> 33) % 211) as i32;
            }
            let before = d.position_steps();
            let c = d.update(target, true, false, dt);
            if c.rate_steps_per_s >= vss && before > 0 && before < travel {
                assert!(c.pulses > 0, "tick {k}: {c:?} at {before} → {target}");
            }
            if before == target && c.pulses > 0 {
                overshoots += 1;
            }
        }
        assert!(overshoots > 0, "the sequence brakes past a reached target");
    }

    #[test]
    fn a_zero_monitor_period_disables_the_position_check() {
        // `monitor_period_steps = 0` disables the check: whatever the monitor line says at
        // rest, the position is never "lost" (and nothing divides by the zero period).
        let p = PlungerParams {
            monitor_period_steps: 0,
            ..PlungerParams::THESIS
        };
        let mut s = StepperDrive::new(p);
        while !s.is_homed() {
            s.update(0, true, false, DT);
        }
        move_to(&mut s, 2, DT);
        for k in 0..200 {
            s.update(2, true, k % 3 == 0, DT);
            s.update(2, true, true, DT);
        }
        assert!(!s.position_lost());
    }

    #[test]
    fn monitor_mismatch_means_lost_steps() {
        let mut s = homed();
        // Settle one tick after the last homing pulse, then the monitor is seen at
        // position 0 → learned phase 0.
        s.update(0, true, false, DT);
        s.update(0, true, true, DT);
        // Move to 2 (not an origin position), settle; a healthy monitor is off there.
        for _ in 0..5 {
            s.update(2, true, false, DT);
        }
        assert_eq!(s.position_steps(), 2);
        for _ in 0..30 {
            s.update(2, true, false, DT);
        }
        assert!(!s.position_lost());
        // A monitor that says "origin" at position 2 for 20 ticks: steps were lost.
        for _ in 0..19 {
            s.update(2, true, true, DT);
        }
        assert!(!s.position_lost());
        s.update(2, true, true, DT);
        assert!(s.position_lost());
        s.start_homing();
        assert!(!s.position_lost());
    }
}
