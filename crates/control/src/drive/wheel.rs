//! Per-wheel speed control and the VEC200 interface (thesis §7.3.1, App. Q).
//!
//! The VEC200 does direct torque control (Table Q.3): the throttle commands torque, so a
//! speed loop is closed here on the hall speed. The PI output `u ∈ \[−1, 1\]` is a signed
//! torque demand as a fraction of the throttle's full scale. Its mapping onto the VEC200's
//! inputs (throttle 0–5 V, direction, brake LOW/HIGH, e-lock):
//!
//! | situation | throttle | direction | brake LOW | brake HIGH | e-lock |
//! |---|---|---|---|---|---|
//! | `u` drives the wheel the way it turns (or it is at rest) | `|u|·full scale` | sign of motion (at rest: of the target) | off | off | on |
//! | `u` opposes the motion, `|u|` > brake threshold | 0 | unchanged | on (regenerative) | off | on |
//! | `u` opposes the motion, small | 0 | unchanged | off | off | on (coast) |
//! | hold (target 0 and at rest; stopped, ready) | 0 | unchanged | on | off | on |
//! | immediate stop | 0 | unchanged | off | on | **off** |
//! | motor-controller power cycle (reset of a VEC200 fault) | 0 | unchanged | on | off | off |
//!
//! The direction pin never changes while the wheel turns faster than the standstill
//! threshold: a reversal is a braking phase to rest, then drive the other way.
//! Note: with the e-lock off the VEC200 is unpowered, so brake HIGH only matters for the
//! instant before the relay drops; holding the vehicle after an immediate stop needs a
//! mechanical parking brake, which the thesis unit does not have (worm gearbox 1:20 with
//! 0.82 efficiency is not self-locking).

use sdu_params::Params;
/// Wheel drive parameters.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WheelDriveParams {
    /// Highest wheel speed (wheel saturation).
    #[param(
        default = 15.707963267948966,
        unit = "rad/s",
        range = "[0.1, 1000]",
        source = "thesis Table 7.4, App. R: 3000 rpm / 20"
    )]
    pub max_wheel_speed_rad_s: f64,
    /// Throttle full scale at the PLC output \[V\]: 10 (the VEC200 sees 5 V through the ½
    /// divider). Thesis §7.3.1.
    #[param(default = crate::config::THROTTLE_DIVIDER * crate::plant_values::PlantValues::THESIS.throttle_max_v, skip)]
    pub throttle_full_scale_v: f64,
    /// Wheel speed PI proportional gain, throttle fraction per rad/s.
    #[param(
        default = 0.1,
        unit = "1/(rad/s)",
        range = "[0, 100]",
        source = "assumed: ≈ 10 rad/s speed loop"
    )]
    pub kp_per_rad_s: f64,
    /// Wheel speed PI integral gain, throttle fraction per rad.
    #[param(
        default = 0.3,
        unit = "1/rad",
        range = "[0, 1000]",
        source = "assumed: PI zero at 3 rad/s"
    )]
    pub ki_per_rad: f64,
    /// Rolling-resistance feed-forward, throttle fraction.
    #[param(
        default = 0.06,
        unit = "-",
        range = "[0, 1]",
        source = "assumed: 0.06·250 kg·9.8 at r through 20 x 0.82 over 14.2 N·m"
    )]
    pub rolling_feedforward: f64,
    /// Below this wheel speed the wheel is at rest.
    #[param(
        default = 0.3,
        unit = "rad/s",
        range = "[0, 100]",
        source = "assumed: ≈ one hall edge per 50 ms"
    )]
    pub standstill_rad_s: f64,
    /// Braking demand (throttle fraction) that applies brake LOW.
    #[param(default = 0.05, unit = "-", range = "[0, 1]", source = "assumed")]
    pub brake_threshold: f64,
    /// The motor's forward turns the wheel backwards (mirrored mounting).
    #[param(default = false, source = "assumed")]
    pub reverse_mounting: bool,
    /// Acceleration feed-forward: throttle fraction per rad/s² of the wheel-speed target's
    /// rate of change (0 = none, the thesis unit). With it the PI's integrator need not
    /// charge to follow the ramp, so it has nothing to unwind (the overshoot) when the ramp
    /// ends at the limit. Sized as the inertia at the wheel over the full-throttle wheel
    /// torque, `J_wheel/(T_full·i·η)` (docs/improved-unit.md).
    #[param(
        default = 0.0,
        unit = "1/(rad/s²)",
        range = "[0, 10]",
        source = "thesis unit: none; sized in docs/improved-unit.md (Drive)"
    )]
    pub accel_feedforward_s2: f64,
    /// Immediate stop: brake HIGH with the e-lock still on for this long, or until the
    /// wheel is at rest, before the VEC200 loses power (0 = power off at once, the thesis
    /// unit: stop category 0).
    #[param(
        default = 0.0,
        unit = "s",
        range = "[0, 10]",
        source = "thesis unit: 0 (category 0); > 0 is IEC 60204-1 §9.2.2 stop category 1 (power removed once stopped)"
    )]
    pub stop_brake_s: f64,
    /// Wheel-speed plausibility: the wheel lagging its target by more than this while the
    /// demand drives it towards the target is a motor-controller fault (0 = off, the thesis
    /// unit: the VEC200 fault is seen only from its LED).
    #[param(
        default = 0.0,
        unit = "rad/s",
        range = "[0, 1000]",
        source = "thesis unit: off; sized in docs/improved-unit.md (Faults)"
    )]
    pub plausibility_error_rad_s: f64,
    /// Wheel-speed plausibility: how long the lag must last before the fault.
    #[param(
        default = 0.1,
        unit = "s",
        range = "[0, 10]",
        source = "assumed: 10 drive periods, longer than the speed loop's lag after a step"
    )]
    pub plausibility_time_s: f64,
}

/// What the wheel drive should do this period.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DriveMode {
    /// Track the wheel-speed target.
    Run,
    /// Throttle 0, brake LOW, e-lock on.
    Hold,
    /// Throttle 0, brake HIGH, e-lock off.
    ImmediateStop,
    /// Throttle 0, brake LOW, e-lock off (VEC200 power cycle).
    PowerCycle,
}

/// The VEC200 lines.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriveOutput {
    /// Throttle at the PLC output \[V\].
    pub throttle_v: f64,
    /// Direction pin (true = reverse).
    pub motor_reverse: bool,
    /// Brake LOW.
    pub brake_low: bool,
    /// Brake HIGH.
    pub brake_high: bool,
    /// E-lock.
    pub e_lock: bool,
}

/// Targets kept for the reference model: the hall window's longest (8 periods) + 1.
const HISTORY: usize = 9;

/// Speed PI with anti-windup and the VEC200 mapping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelSpeedController {
    /// Parameters.
    pub params: WheelDriveParams,
    integral: f64,
    direction: f64,
    demand: f64,
    last: DriveOutput,
    prev_target: f64,
    /// The last targets, newest first (the reference model of the feed-forward).
    history: [f64; HISTORY],
    window: usize,
    stop_s: f64,
    lag_s: f64,
    implausible: bool,
}

impl WheelSpeedController {
    /// At rest, direction forward.
    pub const fn new(params: WheelDriveParams) -> Self {
        Self {
            params,
            integral: 0.0,
            direction: 1.0,
            demand: 0.0,
            last: DriveOutput {
                throttle_v: 0.0,
                motor_reverse: params.reverse_mounting,
                brake_low: true,
                brake_high: false,
                e_lock: true,
            },
            prev_target: 0.0,
            history: [0.0; HISTORY],
            window: 1,
            stop_s: 0.0,
            lag_s: 0.0,
            implausible: false,
        }
    }

    /// The measured speed is a mean over `periods` drive periods (the hall window,
    /// `control.hall.window_periods`): the feed-forward's reference model averages the
    /// same way. At most 8; 1 by default.
    #[must_use]
    pub const fn with_measurement_window(mut self, periods: usize) -> Self {
        self.window = if periods < 1 {
            1
        } else if periods > HISTORY - 1 {
            HISTORY - 1
        } else {
            periods
        };
        self
    }

    /// The reference model's speed: what the hall estimate reads when the wheel follows the
    /// target one drive period late (the feed-forward's aim): the mean over the window of
    /// the delayed target, linear within each period (a trapezoid over the last targets).
    fn model_rad_s(&self) -> f64 {
        let n = self.window;
        let h = &self.history;
        let sum: f64 = (0..n).map(|j| 0.5 * (h[j] + h[j + 1])).sum();
        sum / n as f64
    }

    /// One drive period: wheel-speed `target_rad_s`, hall `measured_rad_s`, `mode`, `dt_s`.
    pub fn update(
        &mut self,
        target_rad_s: f64,
        measured_rad_s: f64,
        mode: DriveMode,
        dt_s: f64,
    ) -> DriveOutput {
        let p = self.params;
        let pin = |dir: f64| (dir < 0.0) != p.reverse_mounting;
        let still = DriveOutput {
            throttle_v: 0.0,
            motor_reverse: pin(self.direction),
            brake_low: true,
            brake_high: false,
            e_lock: true,
        };
        let dt = if dt_s.is_finite() { dt_s.max(0.0) } else { 0.0 };
        if mode == DriveMode::ImmediateStop {
            self.stop_s += dt;
        } else {
            self.stop_s = 0.0;
        }
        if mode != DriveMode::Run {
            self.lag_s = 0.0;
            self.implausible = false;
            self.prev_target = 0.0;
            self.history = [0.0; HISTORY];
        }
        let out = match mode {
            DriveMode::ImmediateStop => {
                self.integral = 0.0;
                self.demand = 0.0;
                // Stop category 1: brake while the VEC200 is still powered, then cut it.
                let at_rest =
                    measured_rad_s.is_finite() && measured_rad_s.abs() <= p.standstill_rad_s;
                let braking =
                    p.stop_brake_s > 0.0 && self.stop_s <= p.stop_brake_s + 1e-9 && !at_rest;
                if !braking {
                    // Once cut, the power stays off until the mode changes.
                    self.stop_s = f64::INFINITY;
                }
                DriveOutput {
                    brake_low: false,
                    brake_high: true,
                    e_lock: braking,
                    ..still
                }
            }
            DriveMode::PowerCycle => {
                self.integral = 0.0;
                self.demand = 0.0;
                DriveOutput {
                    e_lock: false,
                    ..still
                }
            }
            DriveMode::Hold => {
                self.integral = 0.0;
                self.demand = 0.0;
                still
            }
            DriveMode::Run => self.run(target_rad_s, measured_rad_s, dt_s, still),
        };
        self.last = out;
        out
    }

    fn run(&mut self, target: f64, measured: f64, dt_s: f64, still: DriveOutput) -> DriveOutput {
        let p = self.params;
        let target = if target.is_finite() {
            target.clamp(-p.max_wheel_speed_rad_s, p.max_wheel_speed_rad_s)
        } else {
            0.0
        };
        let measured = if measured.is_finite() { measured } else { 0.0 };
        let dt = if dt_s.is_finite() { dt_s.max(0.0) } else { 0.0 };
        let moving = measured.abs() > p.standstill_rad_s;
        if target == 0.0 && !moving {
            self.integral = 0.0;
            self.demand = 0.0;
            return still;
        }
        // With the feed-forward the loop follows a reference model: the target one drive
        // period late (where the feed-forward puts the wheel), seen through the hall
        // window; without it (the thesis unit) the target itself.
        let feedforward = p.accel_feedforward_s2 > 0.0;
        let e = if feedforward {
            self.model_rad_s() - measured
        } else {
            target - measured
        };
        let ramping = target != self.prev_target;
        let ff = if target != 0.0 {
            p.rolling_feedforward * target.signum()
        } else {
            0.0
        };
        // The target's rate over the drive period (the ramp's acceleration) feeds forward.
        let accel_ff = if dt > 0.0 {
            p.accel_feedforward_s2 * (target - self.prev_target) / dt
        } else {
            0.0
        };
        self.prev_target = target;
        self.history.copy_within(0..HISTORY - 1, 1);
        self.history[0] = target;
        let u_raw = ff + accel_ff + p.kp_per_rad_s * e + self.integral;
        // Conditional integration: do not wind further into saturation; with the
        // feed-forward, not while the target ramps either (the feed-forward carries the
        // ramp; an integral charged on it would overshoot the limit where the ramp ends).
        let winding = u_raw.abs() >= 1.0 && e * u_raw > 0.0;
        if !(winding || (feedforward && ramping)) {
            self.integral = (self.integral + p.ki_per_rad * e * dt).clamp(-1.0, 1.0);
        }
        let u = u_raw.clamp(-1.0, 1.0);
        self.demand = u;
        // Plausibility: the wheel lags its target while the demand drives it that way.
        let lagging = p.plausibility_error_rad_s > 0.0
            && target != 0.0
            && e * target.signum() > p.plausibility_error_rad_s
            && u * target.signum() > 0.0;
        self.lag_s = if lagging { self.lag_s + dt } else { 0.0 };
        self.implausible = lagging && self.lag_s >= p.plausibility_time_s - 1e-12;
        if moving {
            self.direction = measured.signum();
        } else if target != 0.0 {
            self.direction = target.signum();
        }
        let reverse = (self.direction < 0.0) != p.reverse_mounting;
        if u * self.direction > 0.0 {
            DriveOutput {
                throttle_v: u.abs() * p.throttle_full_scale_v,
                motor_reverse: reverse,
                brake_low: false,
                brake_high: false,
                e_lock: true,
            }
        } else {
            DriveOutput {
                throttle_v: 0.0,
                motor_reverse: reverse,
                brake_low: u.abs() > p.brake_threshold,
                brake_high: false,
                e_lock: true,
            }
        }
    }

    /// The wheel has lagged its target for the plausibility time while driven towards it
    /// (the motor controller is not giving the torque asked of it).
    pub const fn implausible(&self) -> bool {
        self.implausible
    }

    /// The last signed torque demand `u` \[throttle fraction\].
    pub const fn demand(&self) -> f64 {
        self.demand
    }

    /// The last output.
    pub const fn last(&self) -> DriveOutput {
        self.last
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn max_speed_is_150_rpm_at_the_wheel() {
        let p = WheelDriveParams::THESIS;
        assert!(
            (p.max_wheel_speed_rad_s * 60.0 / (2.0 * core::f64::consts::PI) - 150.0).abs() < 1e-9
        );
    }

    #[test]
    fn drives_brakes_and_never_reverses_at_speed() {
        let mut w = WheelSpeedController::new(WheelDriveParams::THESIS);
        // Forward from rest.
        let o = w.update(5.0, 0.0, DriveMode::Run, 0.01);
        assert!(o.throttle_v > 0.0 && !o.motor_reverse && !o.brake_low && o.e_lock);
        // Feed-forward + proportional part: 0.06 + 0.1·5 = 0.56 of 10 V (the integral
        // starts charging after this period).
        assert!(
            (o.throttle_v - 10.0 * 0.56).abs() < 1e-9,
            "{}",
            o.throttle_v
        );
        let o = w.update(5.0, 0.0, DriveMode::Run, 0.01);
        assert!((o.throttle_v - 10.0 * (0.56 + 0.3 * 5.0 * 0.01)).abs() < 1e-9);
        // Moving forward at 8 rad/s, asked for −5: brake, direction stays forward.
        let o = w.update(-5.0, 8.0, DriveMode::Run, 0.01);
        assert!(o.throttle_v == 0.0 && o.brake_low && !o.motor_reverse);
        // At rest, asked for −5: reverse.
        let o = w.update(-5.0, 0.1, DriveMode::Run, 0.01);
        assert!(o.throttle_v > 0.0 && o.motor_reverse && !o.brake_low);
        // Target 0 at rest: hold.
        let o = w.update(0.0, 0.0, DriveMode::Run, 0.01);
        assert!(o.throttle_v == 0.0 && o.brake_low && o.e_lock);
    }

    #[test]
    fn safe_modes() {
        let mut w = WheelSpeedController::new(WheelDriveParams::THESIS);
        w.update(5.0, 0.0, DriveMode::Run, 0.01);
        let o = w.update(5.0, 3.0, DriveMode::ImmediateStop, 0.01);
        assert_eq!(
            (o.throttle_v, o.brake_high, o.brake_low, o.e_lock),
            (0.0, true, false, false)
        );
        let o = w.update(5.0, 3.0, DriveMode::PowerCycle, 0.01);
        assert_eq!((o.throttle_v, o.brake_low, o.e_lock), (0.0, true, false));
        let o = w.update(5.0, 3.0, DriveMode::Hold, 0.01);
        assert_eq!((o.throttle_v, o.brake_low, o.e_lock), (0.0, true, true));
    }

    #[test]
    fn saturation_does_not_wind_up() {
        let mut w = WheelSpeedController::new(WheelDriveParams::THESIS);
        for _ in 0..1000 {
            let o = w.update(15.0, 0.0, DriveMode::Run, 0.01);
            assert!(o.throttle_v <= 10.0);
        }
        // Error reversed: the demand leaves saturation within a few periods, because the
        // integrator was not charged while saturated.
        let mut n = 0;
        while w.update(15.0, 16.0, DriveMode::Run, 0.01).throttle_v >= 10.0 {
            n += 1;
            assert!(n < 3);
        }
    }

    /// A wheel on the thesis vehicle as a rigid first-order plant, `J·ω' = G·u − d`: a
    /// quarter of 1000 kg at r = 0.095 m plus the rotor and gearbox inertia reflected
    /// through 1:20 at η = 0.82 (`(1e-3 + 1.07e-4)·20²/0.82`), the full-throttle torque
    /// `G = 14.2·20·0.82` and the rolling torque `0.06·250·9.81·r`.
    struct Plant {
        j: f64,
        g: f64,
        d: f64,
    }

    const PLANT: Plant = Plant {
        j: 250.0 * 0.095 * 0.095 + (1e-3 + 1.07e-4) * 400.0 / 0.82,
        g: 14.2 * 20.0 * 0.82,
        d: 0.06 * 250.0 * 9.81 * 0.095,
    };

    /// The vehicle's ramp to 1.3 m/s at 0.65 m/s² as wheel-speed targets at 100 Hz (one
    /// period late, as the vehicle gives them), the plant integrated at 1 kHz and measured
    /// as the hall estimator does (the mean over the last `window` drive periods); returns
    /// the peak true speed over the limit − 1 and the speed at the end.
    fn ramp_to_the_limit(p: WheelDriveParams, plant: &Plant, window: usize) -> (f64, f64) {
        let limit = 1.3 / 0.095;
        let alpha = 0.65 / 0.095;
        let mut w = WheelSpeedController::new(p).with_measurement_window(window);
        let (mut omega, mut u, mut peak) = (0.0f64, 0.0f64, 0.0f64);
        let mut means = [0.0f64; 8];
        let mut acc = 0.0;
        for n in 0..8000u32 {
            if n % 10 == 0 {
                // The window's mean speed (each period's mean of the 1 kHz samples).
                means.copy_within(0..7, 1);
                means[0] = acc / 10.0;
                acc = 0.0;
                let measured = means[..window].iter().sum::<f64>() / window as f64;
                let t = f64::from(n) * 1e-3;
                let target = (alpha * (t - 0.01).max(0.0)).min(limit);
                w.update(target, measured, DriveMode::Run, 0.01);
                u = w.demand();
            }
            omega += (plant.g * u - plant.d) / plant.j * 1e-3;
            acc += omega;
            peak = peak.max(omega);
        }
        (peak / limit - 1.0, omega / limit - 1.0)
    }

    /// The feed-forward gain of the plant: its inertia over the full-throttle torque.
    fn matched(plant: &Plant) -> WheelDriveParams {
        WheelDriveParams {
            accel_feedforward_s2: plant.j / plant.g,
            ..WheelDriveParams::THESIS
        }
    }

    #[test]
    fn the_thesis_pi_overshoots_a_ramp_that_ends_at_the_limit() {
        // The type-2 loop (PI on an integrating plant) charges its integrator to follow
        // the ramp and must unwind it past the target: the SIL's 1.362 m/s of 1.3.
        let (over, _) = ramp_to_the_limit(WheelDriveParams::THESIS, &PLANT, 5);
        assert!(over > 0.03, "overshoot {over}");
    }

    #[test]
    fn with_the_matched_feed_forward_the_speed_never_passes_the_limit() {
        // Closed form: with u_ff = ff + (J/G)·α the plant follows the target one period
        // late, which the reference model predicts, so the error and the integral stay
        // zero and ω(t) ≤ ω_limit; the rolling feed-forward (0.06·G = 13.97 N·m) matches
        // d = 13.98 N·m to 0.1 %, which the integral takes after the ramp.
        for window in [1, 5, 8] {
            let (over, end) = ramp_to_the_limit(matched(&PLANT), &PLANT, window);
            assert!(over <= 1e-4, "window {window}: overshoot {over}");
            assert!(
                end.abs() < 1e-3,
                "window {window}: settles at the limit ({end})"
            );
        }
    }

    #[test]
    fn a_heavier_plant_than_the_feed_forward_assumes_does_not_overshoot_either() {
        // 20 % more inertia: the wheel lags, the P term catches up, the integrator waits
        // for the end of the ramp, and the approach to the limit is from below (0.3 %).
        let heavy = Plant {
            j: 1.2 * PLANT.j,
            ..PLANT
        };
        let (over, end) = ramp_to_the_limit(matched(&PLANT), &heavy, 5);
        assert!(over <= 5e-3, "overshoot {over}");
        assert!(end.abs() < 2e-3, "{end}");
    }

    #[test]
    fn the_immediate_stop_brakes_powered_until_rest_or_the_delay_then_cuts_the_power() {
        let p = WheelDriveParams {
            stop_brake_s: 0.5,
            ..WheelDriveParams::THESIS
        };
        let mut w = WheelSpeedController::new(p);
        // Moving: brake HIGH with the e-lock on, every tick of the delay.
        for _ in 0..400 {
            let o = w.update(0.0, 10.0, DriveMode::ImmediateStop, 1e-3);
            assert!(o.brake_high && o.e_lock && o.throttle_v == 0.0);
        }
        // At rest: the power goes, and stays off even if the wheel rolls again.
        let o = w.update(0.0, 0.1, DriveMode::ImmediateStop, 1e-3);
        assert!(o.brake_high && !o.e_lock);
        let o = w.update(0.0, 10.0, DriveMode::ImmediateStop, 1e-3);
        assert!(!o.e_lock, "cut for good");
        // Still moving at the end of the delay: cut then.
        let mut w = WheelSpeedController::new(p);
        let mut n = 0;
        while w.update(0.0, 10.0, DriveMode::ImmediateStop, 1e-3).e_lock {
            n += 1;
        }
        assert_eq!(n, 500, "0.5 s of 1 ms ticks");
        // The thesis unit: cut at once.
        let mut w = WheelSpeedController::new(WheelDriveParams::THESIS);
        assert!(!w.update(0.0, 10.0, DriveMode::ImmediateStop, 1e-3).e_lock);
    }

    #[test]
    fn a_wheel_that_lags_while_driven_is_implausible_after_the_set_time() {
        let p = WheelDriveParams {
            plausibility_error_rad_s: 3.0,
            plausibility_time_s: 0.1,
            ..WheelDriveParams::THESIS
        };
        let mut w = WheelSpeedController::new(p);
        // Tracking within 3 rad/s: never.
        for _ in 0..100 {
            w.update(13.0, 11.0, DriveMode::Run, 0.01);
            assert!(!w.implausible());
        }
        // 5 rad/s behind and driven forward: after 10 periods (0.1 s), not before.
        for k in 1..=10 {
            w.update(13.0, 8.0, DriveMode::Run, 0.01);
            assert_eq!(w.implausible(), k == 10, "period {k}");
        }
        // Braking (target below the speed) is not a lag.
        let mut w = WheelSpeedController::new(p);
        for _ in 0..50 {
            w.update(0.5, 8.0, DriveMode::Run, 0.01);
        }
        assert!(!w.implausible());
        // Off by default (the thesis unit).
        let mut w = WheelSpeedController::new(WheelDriveParams::THESIS);
        for _ in 0..50 {
            w.update(13.0, 0.0, DriveMode::Run, 0.01);
        }
        assert!(!w.implausible());
    }

    #[test]
    fn the_measurement_window_is_clamped_to_one_to_eight_periods() {
        let w = |n: usize| {
            WheelSpeedController::new(WheelDriveParams::THESIS)
                .with_measurement_window(n)
                .window
        };
        assert_eq!(w(0), 1);
        assert_eq!(w(1), 1);
        assert_eq!(w(5), 5);
        assert_eq!(w(HISTORY - 1), HISTORY - 1);
        assert_eq!(w(HISTORY), HISTORY - 1);
        assert_eq!(w(usize::MAX), HISTORY - 1);
    }

    #[test]
    fn holding_keeps_the_direction_pin_of_the_last_drive_and_the_mounting_inverts_it() {
        for reverse_mounting in [false, true] {
            let p = WheelDriveParams {
                reverse_mounting,
                ..WheelDriveParams::THESIS
            };
            let mut w = WheelSpeedController::new(p);
            // Held from the start: forward, as mounted.
            assert_eq!(
                w.update(0.0, 0.0, DriveMode::Hold, 0.01).motor_reverse,
                reverse_mounting
            );
            // After driving backwards from rest, holding keeps the reverse pin.
            w.update(-5.0, 0.0, DriveMode::Run, 0.01);
            let held = w.update(0.0, 0.0, DriveMode::Hold, 0.01);
            assert_eq!(
                held.motor_reverse, !reverse_mounting,
                "mounted reversed: {reverse_mounting}"
            );
            assert!(held.throttle_v == 0.0 && held.brake_low && held.e_lock);
        }
    }

    #[test]
    fn reverse_mounting_inverts_the_pin() {
        let p = WheelDriveParams {
            reverse_mounting: true,
            ..WheelDriveParams::THESIS
        };
        let mut w = WheelSpeedController::new(p);
        assert!(w.update(5.0, 0.0, DriveMode::Run, 0.01).motor_reverse);
        let mut w = WheelSpeedController::new(p);
        assert!(!w.update(-5.0, 0.0, DriveMode::Run, 0.01).motor_reverse);
    }
}
