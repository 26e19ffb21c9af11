//! Speed and acceleration limits on the body twist (SPEC §4.4, thesis Table 5.1).
//!
//! The linear part is limited as a *vector*: its magnitude to the speed limit (scaled, so
//! the direction is kept) and its change per period to `accel·dt` (again as a vector, so a
//! diagonal ramps along the diagonal); the yaw rate's change to `yaw_accel·dt`; one common
//! fraction of the remaining change is taken, so the twist moves along a straight line.
//! Hence `|v(t)| ≤ accel·t` from rest: with the default `accel = 1.3 m/s / 2 s` the
//! 0→1.3 m/s step takes 2 s, never less.

use super::Twist;
use sdu_params::Params;

/// Twist limits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TwistLimits {
    /// Maximum linear speed \[m/s\]: 1.3. Thesis Table 5.1 (`vehicle.max_speed_m_s`).
    #[param(skip)]
    pub max_speed_m_s: f64,
    /// Linear acceleration limit \[m/s²\]: 0.65 = 1.3 m/s / 2 s. Thesis Table 5.1
    /// (`vehicle.accel_time_s`).
    #[param(skip)]
    pub accel_m_s2: f64,
    /// Linear deceleration of a controlled stop.
    #[param(
        unit = "m/s²",
        range = "[0.001, 20]",
        source = "assumed: as the acceleration (thesis Table 5.1)"
    )]
    pub stop_decel_m_s2: f64,
    /// Maximum yaw rate.
    #[param(unit = "rad/s", range = "[0, 10]", source = "assumed")]
    pub max_yaw_rate_rad_s: f64,
    /// Yaw acceleration limit.
    #[param(
        unit = "rad/s²",
        range = "[0.001, 20]",
        source = "assumed: 0.65 m/s² at the 1 m lever"
    )]
    pub yaw_accel_rad_s2: f64,
    /// Linear speed limit while degraded (<= vehicle.max_speed_m_s).
    #[param(unit = "m/s", range = "[0, 10]", source = "assumed: walking pace / 4")]
    pub degraded_speed_m_s: f64,
}

impl TwistLimits {
    /// Thesis Table 5.1 values and the assumptions above.
    pub const fn thesis_default() -> Self {
        Self {
            max_speed_m_s: 1.3,
            accel_m_s2: 1.3 / 2.0,
            stop_decel_m_s2: 1.3 / 2.0,
            max_yaw_rate_rad_s: 1.0,
            yaw_accel_rad_s2: 0.65,
            degraded_speed_m_s: 0.3,
        }
    }
}

/// Clamp the linear speed to `max_speed` (vector scaling) and the yaw rate to `max_yaw`.
pub fn clamp_twist(t: &Twist, max_speed_m_s: f64, max_yaw_rad_s: f64) -> Twist {
    let v = t.speed_m_s();
    let s = if v > max_speed_m_s && v > 0.0 {
        max_speed_m_s.max(0.0) / v
    } else {
        1.0
    };
    Twist::new(
        t.vx_m_s * s,
        t.vy_m_s * s,
        t.wz_rad_s.clamp(-max_yaw_rad_s, max_yaw_rad_s),
    )
}

/// The rate-limited reference twist.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwistRamp {
    current: Twist,
}

impl Default for TwistRamp {
    fn default() -> Self {
        Self::new()
    }
}

impl TwistRamp {
    /// At rest.
    pub const fn new() -> Self {
        Self {
            current: Twist::ZERO,
        }
    }

    /// Move towards `target` along the straight line in twist space, by at most
    /// `accel·dt` in the linear part (as a vector) and `yaw_accel·dt` in the yaw rate: one
    /// common fraction of the remaining change is taken, so a reference that starts parallel
    /// to the target stays parallel (the direction of motion is kept while ramping).
    pub fn step(
        &mut self,
        target: &Twist,
        accel_m_s2: f64,
        yaw_accel_rad_s2: f64,
        dt_s: f64,
    ) -> Twist {
        let dt = if dt_s.is_finite() { dt_s.max(0.0) } else { 0.0 };
        let dvx = target.vx_m_s - self.current.vx_m_s;
        let dvy = target.vy_m_s - self.current.vy_m_s;
        let dw = target.wz_rad_s - self.current.wz_rad_s;
        let dv = libm::hypot(dvx, dvy);
        let max_dv = accel_m_s2.max(0.0) * dt;
        let max_dw = yaw_accel_rad_s2.max(0.0) * dt;
        let mut s: f64 = 1.0;
        if dv > max_dv {
            s = s.min(max_dv / dv);
        }
        if dw.abs() > max_dw {
            s = s.min(max_dw / dw.abs());
        }
        self.current = Twist::new(
            self.current.vx_m_s + dvx * s,
            self.current.vy_m_s + dvy * s,
            self.current.wz_rad_s + dw * s,
        );
        self.current
    }

    /// The present reference.
    pub const fn current(&self) -> Twist {
        self.current
    }

    /// Force the reference (e.g. to the scaled value after wheel saturation).
    pub fn set(&mut self, t: Twist) {
        self.current = t;
    }
}
