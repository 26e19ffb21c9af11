//! The VEC200 motor controller as the twin sees it: PLC lines in (throttle, direction,
//! brake LOW/HIGH, e-lock), a motor torque command out, and the fault LED.
//!
//! Direct torque control (thesis App. Q, Table Q.3): the throttle's share of its full scale
//! is the share of the motor's peak torque, in the direction the direction pin selects.
//! The datasheet gives no dynamics and no brake torques, so those are assumed and named
//! here. With the e-lock off the controller is unpowered: no torque, no braking, LED dark —
//! the wheel coasts (the worm gearbox is not self-locking).

use sdu_control::fault::Vec200Fault;
use sdu_hal::UnitOutputs;
use sdu_params::Params;

/// VEC200 behaviour the datasheet does not give (all assumed).
#[derive(Clone, Copy, Debug, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct Vec200Params {
    /// Throttle full scale at the PLC output \[V\]: 10 (the VEC200 sees half, 5 V; thesis
    /// §7.3.1).
    #[param(default = sdu_control::config::THROTTLE_DIVIDER * sdu_model::UnitParams::THESIS.drive.controller_throttle_max_v, skip)]
    pub throttle_full_scale_v: f64,
    /// Torque at full throttle \[N·m\]: 14.2, the HPM3000B's peak (Table Q.2; the
    /// controller's own assumption, `docs/controller.md`).
    #[param(default = 14.2, skip)]
    pub peak_torque_n_m: f64,
    /// First-order lag of the VEC200 torque response (0 = none).
    #[param(
        default = 0.005,
        unit = "s",
        range = "[0, 1]",
        source = "assumed: current loop and throttle filter of a hobby-class BLDC controller"
    )]
    pub torque_time_constant_s: f64,
    /// Motor torque of brake LOW against the motor speed (<= brake_high_n_m).
    #[param(
        default = 4.26,
        unit = "N·m",
        range = "[0, 100]",
        source = "assumed: 30 % of the 14.2 N·m peak (regenerative)"
    )]
    pub brake_low_n_m: f64,
    /// Motor torque of brake HIGH against the motor speed.
    #[param(
        default = 14.2,
        unit = "N·m",
        range = "[0, 100]",
        source = "assumed: 100 % of the 14.2 N·m peak"
    )]
    pub brake_high_n_m: f64,
    /// Motor speed below which the brake torque fades linearly to zero.
    #[param(
        default = 30.0,
        unit = "rad/s",
        range = "(0, 1000]",
        source = "assumed: regenerative braking fades with the back-EMF (≈ 290 rpm)"
    )]
    pub brake_fade_rad_s: f64,
    /// Parking-brake torque at the motor shaft while the VEC200 is unpowered (0 = none
    /// fitted): `drive.parking_brake.*` of the unit.
    #[param(default = 0.0, skip)]
    pub parking_brake_n_m: f64,
    /// Fault LED on time and off time of one blink.
    #[param(
        default = 0.5,
        unit = "s",
        range = "(0, 60]",
        source = "assumed: the fault decoder's assumption (docs/controller.md)"
    )]
    pub blink_phase_s: f64,
    /// Fault LED dark pause between two bursts of blinks.
    #[param(
        default = 2.0,
        unit = "s",
        range = "[0, 60]",
        source = "assumed: the fault decoder's assumption (docs/controller.md)"
    )]
    pub blink_pause_s: f64,
}

impl Default for Vec200Params {
    fn default() -> Self {
        Self::THESIS
    }
}

/// Motor speed below which the parking brake's torque fades to zero \[rad/s\]. Assumed:
/// 5 rad/s (48 rpm), slow enough to hold the vehicle at a creep (0.03 m/s), with a time
/// constant (≈ 17 ms at the thesis unit's inertia) well above the 1 ms tick.
pub const PARKING_BRAKE_SLIP_RAD_S: f64 = 5.0;

/// An injected VEC200 fault: from `from_s` the controller stops driving and blinks `fault`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InjectedMotorFault {
    /// When it appears \[s\].
    pub from_s: f64,
    /// What the LED reports.
    pub fault: Vec200Fault,
    /// Survives a power cycle (a broken part) — otherwise the e-lock cycle clears it.
    pub permanent: bool,
}

/// One VEC200 with its motor-side state.
#[derive(Clone, Debug)]
pub struct Vec200 {
    p: Vec200Params,
    lines: UnitOutputs,
    torque_n_m: f64,
    injected: Option<InjectedMotorFault>,
    fault_since_s: Option<f64>,
    was_powered: bool,
}

impl Vec200 {
    /// A controller with every line off.
    pub fn new(p: Vec200Params) -> Self {
        Self {
            p,
            lines: UnitOutputs::OFF,
            torque_n_m: 0.0,
            injected: None,
            fault_since_s: None,
            was_powered: false,
        }
    }

    /// Schedule a fault.
    pub fn inject(&mut self, f: InjectedMotorFault) {
        self.injected = Some(f);
    }

    /// Latch the PLC lines written this tick.
    pub fn write_lines(&mut self, out: &UnitOutputs) {
        self.lines = *out;
    }

    /// Whether the controller is faulted at `t_s` (torque cut, LED blinking).
    pub fn faulted(&self) -> bool {
        self.fault_since_s.is_some()
    }

    fn update_fault(&mut self, t_s: f64) {
        let powered = self.lines.e_lock;
        if let Some(f) = self.injected
            && t_s >= f.from_s
            && powered
            && self.fault_since_s.is_none()
        {
            self.fault_since_s = Some(t_s);
        }
        if !powered && self.was_powered {
            // Power cycle: a transient fault is gone, a permanent one returns at power-up.
            if let Some(f) = self.injected.as_mut()
                && self.fault_since_s.is_some()
                && !f.permanent
            {
                self.injected = None;
            }
            self.fault_since_s = None;
        }
        self.was_powered = powered;
    }

    /// The LED line at `t_s` (active = lit).
    pub fn led(&mut self, t_s: f64) -> bool {
        self.update_fault(t_s);
        let (Some(t0), Some(f)) = (self.fault_since_s, self.injected) else {
            return false;
        };
        let n = f.fault.blinks();
        if n == 0 {
            return true; // steadily lit
        }
        let ph = self.p.blink_phase_s;
        let period = 2.0 * ph * f64::from(n) + self.p.blink_pause_s;
        let tau = (t_s - t0).rem_euclid(period);
        tau < 2.0 * ph * f64::from(n) && tau.rem_euclid(2.0 * ph) < ph
    }

    /// Advance the torque over one tick of `dt_s` at motor speed `motor_rad_s` (signed, +
    /// forward) and return the shaft torque command for the tick \[N·m\].
    pub fn torque_n_m(&mut self, t_s: f64, dt_s: f64, motor_rad_s: f64) -> f64 {
        self.update_fault(t_s);
        let l = &self.lines;
        let target = if !l.e_lock || self.faulted() {
            0.0
        } else if l.brake_high || l.brake_low {
            let t_b = if l.brake_high {
                self.p.brake_high_n_m
            } else {
                self.p.brake_low_n_m
            };
            -t_b * (motor_rad_s / self.p.brake_fade_rad_s).clamp(-1.0, 1.0)
        } else {
            let share = (l.throttle_v / self.p.throttle_full_scale_v).clamp(0.0, 1.0);
            let sign = if l.motor_reverse { -1.0 } else { 1.0 };
            sign * share * self.p.peak_torque_n_m
        };
        if !l.e_lock || self.faulted() {
            // Unpowered or tripped: the output stage is off at once.
            self.torque_n_m = 0.0;
        } else {
            let a = 1.0 - (-dt_s / self.p.torque_time_constant_s).exp();
            self.torque_n_m += a * (target - self.torque_n_m);
        }
        self.torque_n_m + self.parking_brake_torque_n_m(motor_rad_s)
    }

    /// The parking brake's torque on the motor shaft: applied while the e-lock is off (a
    /// power-off brake), against the motion, fading linearly below
    /// [`PARKING_BRAKE_SLIP_RAD_S`] (Coulomb friction made continuous so the tick's
    /// zero-order hold cannot chatter).
    fn parking_brake_torque_n_m(&self, motor_rad_s: f64) -> f64 {
        if self.p.parking_brake_n_m <= 0.0 || self.lines.e_lock {
            return 0.0;
        }
        -self.p.parking_brake_n_m * (motor_rad_s / PARKING_BRAKE_SLIP_RAD_S).clamp(-1.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(throttle_v: f64, reverse: bool) -> UnitOutputs {
        UnitOutputs {
            throttle_v,
            motor_reverse: reverse,
            e_lock: true,
            ..UnitOutputs::OFF
        }
    }

    #[test]
    fn throttle_share_is_torque_share_with_a_first_order_response() {
        let mut v = Vec200::new(Vec200Params::THESIS);
        v.write_lines(&lines(5.0, false));
        let mut t = 0.0;
        let mut tq = 0.0;
        while t < 0.005 - 1e-12 {
            tq = v.torque_n_m(t, 1e-3, 0.0);
            t += 1e-3;
        }
        // After one time constant: 1 − e⁻¹ of 7.1 N·m.
        assert!((tq - 7.1 * (1.0 - (-1.0f64).exp())).abs() < 1e-9, "{tq}");
        for _ in 0..100 {
            tq = v.torque_n_m(t, 1e-3, 0.0);
        }
        assert!((tq - 7.1).abs() < 1e-6);
        v.write_lines(&lines(10.0, true));
        for _ in 0..100 {
            tq = v.torque_n_m(t, 1e-3, 0.0);
        }
        assert!((tq + 14.2).abs() < 1e-6);
    }

    #[test]
    fn brakes_oppose_motion_and_fade_at_standstill() {
        let mut v = Vec200::new(Vec200Params::THESIS);
        v.write_lines(&UnitOutputs {
            brake_low: true,
            throttle_v: 10.0,
            ..lines(10.0, false)
        });
        let mut tq = 0.0;
        for _ in 0..200 {
            tq = v.torque_n_m(0.0, 1e-3, 100.0);
        }
        assert!((tq + 0.3 * 14.2).abs() < 1e-6, "{tq}");
        for _ in 0..200 {
            tq = v.torque_n_m(0.0, 1e-3, -15.0);
        }
        assert!((tq - 0.3 * 14.2 * 0.5).abs() < 1e-6, "{tq}");
        for _ in 0..200 {
            tq = v.torque_n_m(0.0, 1e-3, 0.0);
        }
        assert!(tq.abs() < 1e-6);
    }

    #[test]
    fn e_lock_off_is_no_torque_even_with_brake_high() {
        let mut v = Vec200::new(Vec200Params::THESIS);
        v.write_lines(&UnitOutputs::IMMEDIATE_STOP);
        assert_eq!(v.torque_n_m(0.0, 1e-3, 200.0), 0.0);
    }

    #[test]
    fn an_injected_fault_cuts_torque_blinks_its_code_and_clears_on_a_power_cycle() {
        let mut v = Vec200::new(Vec200Params::THESIS);
        v.inject(InjectedMotorFault {
            from_s: 1.0,
            fault: Vec200Fault::MotorOverCurrent,
            permanent: false,
        });
        v.write_lines(&lines(10.0, false));
        assert!(v.torque_n_m(0.5, 1e-3, 0.0) > 0.0);
        assert!(!v.led(0.9));
        assert_eq!(v.torque_n_m(1.0, 1e-3, 0.0), 0.0);
        // Count rising edges over one 5 s period (3 × 1 s + 2 s pause).
        let mut edges = 0;
        let mut prev = false;
        for k in 0..5000 {
            let on = v.led(1.0 + k as f64 * 1e-3);
            if on && !prev {
                edges += 1;
            }
            prev = on;
        }
        assert_eq!(edges, 3);
        v.write_lines(&UnitOutputs::IMMEDIATE_STOP);
        assert!(!v.led(7.0));
        v.write_lines(&lines(10.0, false));
        assert!(!v.led(8.0));
        let _ = v.torque_n_m(8.0, 1e-3, 0.0);
        assert!(
            v.torque_n_m(8.001, 1e-3, 0.0) > 0.0,
            "powered again, fault gone"
        );
    }
}
