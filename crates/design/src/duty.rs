//! The duty cycle the continuous ratings are checked over (`design.duty.*`): the mean
//! gearbox input power (against the thermal rating) and the RMS supply current of one
//! unit's motor (against the controller's rated current).
//!
//! Why a duty cycle: a continuous rating (a gearbox's thermal power, a controller's rated
//! current) bounds what the unit does on average over its mission, not in one state — a
//! 2 s acceleration or a 30 s diagonal run compared with it passes or fails by accident.
//!
//! The mission: forward, lateral, diagonal and rotation segments, each accelerating from
//! rest, running at full speed for its time and braking to rest, then a standstill. The
//! braking ramp is counted as the accelerating state (the same inertia; the rolling
//! resistance then helps, so this is conservative). On a ramp the torque is that of the
//! accelerating state and the speed rises linearly from zero. Each wheel is followed on
//! its own; the wheel with the largest figure governs.
//!
//! The supply current at shaft torque `T` and speed `ω`: `(T·ω + P_loss(T))/U`, the losses
//! those the motor's load test measured at the same torque (copper losses follow the
//! torque; the speed-dependent losses, taken at the test's higher speed, are overstated:
//! conservative). It holds an idle wheel too (`ω = 0`), which an efficiency-based
//! current `T·ω/(η·U)` would call free.

use crate::data::MotorTable;
use crate::drive::{DriveResult, MotionState, StateResult};
use crate::{DesignInputs, Method};
use core::f64::consts::PI;

/// One segment of the mission.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// `forward`, `lateral`, `diagonal`, `rotation`.
    pub motion: &'static str,
    /// The constant-speed case and the accelerating one.
    pub constant: StateResult,
    /// The accelerating case (also the braking ramp).
    pub ramp: StateResult,
    /// Time at full speed \[s\].
    pub constant_s: f64,
    /// One ramp's time \[s\] (there are two: accelerating and braking).
    pub ramp_s: f64,
}

/// The figures of the duty cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Duty {
    /// The whole mission \[s\].
    pub cycle_s: f64,
    /// The largest mean gearbox input (motor shaft) power of any wheel \[W\].
    pub mean_input_power_w: f64,
    /// Its wheel (FL, FR, RL, RR = 0..4).
    pub power_wheel: usize,
    /// The largest RMS supply current of any wheel's motor \[A\]; `None` when a torque lies
    /// above the motor table.
    pub rms_current_a: Option<f64>,
    /// Its wheel.
    pub current_wheel: usize,
    /// The highest motor speed in the mission \[rpm\].
    pub max_motor_rpm: f64,
}

/// The supply current of a motor at shaft torque `torque_n_m` and `rpm` (module docs);
/// `None` above the table.
pub fn supply_current_a(table: &MotorTable, torque_n_m: f64, rpm: f64, volts: f64) -> Option<f64> {
    let loss = table.loss_at_torque(torque_n_m.abs())?;
    Some((torque_n_m.abs() * rpm * 2.0 * PI / 60.0 + loss) / volts)
}

/// The mission's segments for `d` (the thesis method has no lateral or rotation state of
/// its own: both run as its straight state).
pub fn segments(inp: &DesignInputs, d: &DriveResult) -> [Segment; 4] {
    let v = inp;
    let du = &inp.duty;
    let find = |state: MotionState, dir: &str| {
        d.cases
            .iter()
            .find(|c| c.state == state && (c.direction == dir || d.method == Method::Thesis))
            .copied()
            .unwrap_or(*d.state(state))
    };
    let straight = |dir: &'static str, t: f64| Segment {
        motion: dir,
        constant: find(MotionState::StraightConstant, dir),
        ramp: find(MotionState::StraightAccelerating, dir),
        constant_s: t,
        ramp_s: v.unit.vehicle.accel_time_s,
    };
    let rotation = match d.method {
        Method::Physical => Segment {
            motion: "rotation",
            constant: *d.state(MotionState::RotationConstant),
            ramp: *d.state(MotionState::RotationAccelerating),
            constant_s: du.rotation_s,
            ramp_s: v.vehicle.yaw_rate_rad_s / v.vehicle.yaw_accel_rad_s2,
        },
        Method::Thesis => Segment {
            motion: "rotation",
            ..straight("forward", du.rotation_s)
        },
    };
    [
        straight("forward", du.forward_s),
        straight("lateral", du.lateral_s),
        Segment {
            motion: "diagonal",
            constant: *d.state(MotionState::DiagonalConstant),
            ramp: *d.state(MotionState::DiagonalAccelerating),
            constant_s: v.vehicle.diagonal_constant_duration_s,
            ramp_s: v.unit.vehicle.accel_time_s,
        },
        rotation,
    ]
}

/// The duty figures of `d` over the mission of `inp`.
pub fn duty(inp: &DesignInputs, d: &DriveResult, table: &MotorTable) -> Duty {
    let segs = segments(inp, d);
    let i = inp.unit.drive.gearbox_ratio;
    let volts = inp.unit.drive.motor_voltage_v;
    let cycle_s = inp.duty.standstill_s
        + segs
            .iter()
            .map(|s| s.constant_s + 2.0 * s.ramp_s)
            .sum::<f64>();
    let mut out = Duty {
        cycle_s,
        mean_input_power_w: 0.0,
        power_wheel: 0,
        rms_current_a: Some(0.0),
        current_wheel: 0,
        max_motor_rpm: 0.0,
    };
    let omega = |rpm: f64| rpm * 2.0 * PI / 60.0;
    for k in 0..4 {
        let (mut energy_j, mut charge2, mut known) = (0.0, 0.0, true);
        for s in &segs {
            let (c, r) = (s.constant.wheels[k], s.ramp.wheels[k]);
            let (nc, nr) = (c.wheel_rpm * i, r.wheel_rpm * i);
            out.max_motor_rpm = out.max_motor_rpm.max(nc).max(nr);
            // Constant speed: power and current steady.
            let pc = c.motor_torque_n_m.abs() * omega(nc);
            energy_j += pc * s.constant_s;
            // A ramp: power rises linearly from 0 to its top (mean half of it); the
            // current I(t) = (P(t) + L)/U, whose mean square is (P²/3 + P·L + L²)/U².
            let pr = r.motor_torque_n_m.abs() * omega(nr);
            energy_j += pr / 2.0 * 2.0 * s.ramp_s;
            match (
                table.loss_at_torque(c.motor_torque_n_m.abs()),
                table.loss_at_torque(r.motor_torque_n_m.abs()),
            ) {
                (Some(lc), Some(lr)) => {
                    charge2 += ((pc + lc) / volts).powi(2) * s.constant_s;
                    charge2 +=
                        (pr * pr / 3.0 + pr * lr + lr * lr) / (volts * volts) * 2.0 * s.ramp_s;
                }
                _ => known = false,
            }
        }
        let mean = if cycle_s > 0.0 {
            energy_j / cycle_s
        } else {
            0.0
        };
        if mean > out.mean_input_power_w {
            out.mean_input_power_w = mean;
            out.power_wheel = k;
        }
        let rms = known.then(|| {
            if cycle_s > 0.0 {
                (charge2 / cycle_s).sqrt()
            } else {
                0.0
            }
        });
        out.rms_current_a = match (out.rms_current_a, rms) {
            (Some(a), Some(b)) if b > a => {
                out.current_wheel = k;
                Some(b)
            }
            (Some(a), Some(_)) => Some(a),
            _ => None,
        };
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::MotorPoint;

    fn table() -> MotorTable {
        let p = |t: f64, n: f64, i: f64, pin: f64, pout: f64| MotorPoint {
            voltage_v: 48.0,
            current_a: i,
            power_in_w: pin,
            torque_n_m: t,
            speed_rpm: n,
            power_out_w: pout,
            efficiency_pct: 100.0 * pout / pin,
        };
        MotorTable {
            designation: "test".into(),
            points: vec![
                p(1.0, 3000.0, 10.0, 480.0, 314.0),
                p(3.0, 2000.0, 20.0, 960.0, 628.0),
            ],
        }
    }

    #[test]
    fn the_supply_current_is_power_plus_the_losses_at_that_torque() {
        let t = table();
        // At 2 N·m the losses interpolate to (166 + 332)/2 = 249 W.
        let i = supply_current_a(&t, 2.0, 1000.0, 48.0).expect("in table");
        let want = (2.0 * 1000.0 * 2.0 * PI / 60.0 + 249.0) / 48.0;
        assert!((i - want).abs() < 1e-12, "{i} {want}");
        // Holding at rest costs the losses alone; below the table the lowest point's.
        let hold = supply_current_a(&t, 0.5, 0.0, 48.0).expect("below: lowest");
        assert!((hold - 166.0 / 48.0).abs() < 1e-12);
        assert_eq!(supply_current_a(&t, 3.5, 0.0, 48.0), None);
    }
}
