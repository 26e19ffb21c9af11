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

/// Speed PI with anti-windup and the VEC200 mapping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelSpeedController {
    /// Parameters.
    pub params: WheelDriveParams,
    integral: f64,
    direction: f64,
    demand: f64,
    last: DriveOutput,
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
        }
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
        let out = match mode {
            DriveMode::ImmediateStop => {
                self.integral = 0.0;
                self.demand = 0.0;
                DriveOutput {
                    brake_low: false,
                    brake_high: true,
                    e_lock: false,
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
        let e = target - measured;
        let ff = if target != 0.0 {
            p.rolling_feedforward * target.signum()
        } else {
            0.0
        };
        let u_raw = ff + p.kp_per_rad_s * e + self.integral;
        // Conditional integration: do not wind further into saturation.
        if !(u_raw.abs() >= 1.0 && e * u_raw > 0.0) {
            self.integral = (self.integral + p.ki_per_rad * e * dt).clamp(-1.0, 1.0);
        }
        let u = u_raw.clamp(-1.0, 1.0);
        self.demand = u;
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
