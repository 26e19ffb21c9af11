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
    #[param(default = crate::plant_values::PlantValues::THESIS.max_speed_m_s, skip)]
    pub max_speed_m_s: f64,
    /// Linear acceleration limit \[m/s²\]: 0.65 = 1.3 m/s / 2 s. Thesis Table 5.1
    /// (`vehicle.accel_time_s`).
    #[param(default = crate::plant_values::PlantValues::THESIS.max_speed_m_s / crate::plant_values::PlantValues::THESIS.accel_time_s, skip)]
    pub accel_m_s2: f64,
    /// Linear deceleration of a controlled stop.
    #[param(
        default = 0.65,
        unit = "m/s²",
        range = "[0.001, 20]",
        source = "assumed: as the acceleration (thesis Table 5.1)"
    )]
    pub stop_decel_m_s2: f64,
    /// Maximum yaw rate.
    #[param(default = 1.0, unit = "rad/s", range = "[0, 10]", source = "assumed")]
    pub max_yaw_rate_rad_s: f64,
    /// Yaw acceleration limit.
    #[param(
        default = 0.65,
        unit = "rad/s²",
        range = "[0.001, 20]",
        source = "assumed: 0.65 m/s² at the 1 m lever"
    )]
    pub yaw_accel_rad_s2: f64,
    /// Linear speed limit while degraded (<= vehicle.max_speed_m_s).
    #[param(
        default = 0.3,
        unit = "m/s",
        range = "[0, 10]",
        source = "assumed: walking pace / 4"
    )]
    pub degraded_speed_m_s: f64,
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

#[cfg(test)]
mod tests {
    use super::*;

    const L: TwistLimits = TwistLimits::THESIS;
    /// The drive period \[s\] (100 Hz, `rates`).
    const DT_S: f64 = 0.01;

    #[test]
    fn the_yaw_rate_ramps_at_the_declared_yaw_acceleration() {
        // Pure rotation from rest to the 1 rad/s limit and on to −1 rad/s: the yaw rate moves
        // by yaw_accel·dt = 0.65 rad/s² × 10 ms per period, so it reaches +1 rad/s after
        // 1/0.65 = 1.54 s and −1 rad/s 2/0.65 = 3.08 s later; the linear part stays zero.
        let a = L.yaw_accel_rad_s2;
        let mut r = TwistRamp::new();
        let up = Twist::new(0.0, 0.0, L.max_yaw_rate_rad_s);
        for n in 1..=200 {
            let t = r.step(&up, L.accel_m_s2, a, DT_S);
            let expect = (f64::from(n) * a * DT_S).min(1.0);
            assert!(
                (t.wz_rad_s - expect).abs() < 1e-12,
                "period {n}: {} rad/s, expected {expect}",
                t.wz_rad_s
            );
            assert_eq!((t.vx_m_s, t.vy_m_s), (0.0, 0.0));
        }
        let down = Twist::new(0.0, 0.0, -L.max_yaw_rate_rad_s);
        for n in 1..=400 {
            let t = r.step(&down, L.accel_m_s2, a, DT_S);
            let expect = (1.0 - f64::from(n) * a * DT_S).max(-1.0);
            assert!(
                (t.wz_rad_s - expect).abs() < 1e-12,
                "period {n} down: {} rad/s, expected {expect}",
                t.wz_rad_s
            );
        }
    }

    #[test]
    fn the_binding_limit_sets_the_common_fraction_so_the_twist_moves_in_a_straight_line() {
        // 1.3 m/s forward with 1 rad/s yaw under a 0.25 rad/s² yaw limit: the yaw needs 4 s,
        // the linear part only 2 s, so the yaw limit binds: wz = 0.25 rad/s² · t, and
        // vx = 1.3 · wz along the straight line, at half the linear acceleration limit.
        let yaw_a = 0.25;
        let mut r = TwistRamp::new();
        let target = Twist::new(1.3, 0.0, 1.0);
        for n in 1..=500 {
            let t = r.step(&target, L.accel_m_s2, yaw_a, DT_S);
            let wz = (f64::from(n) * yaw_a * DT_S).min(1.0);
            assert!((t.wz_rad_s - wz).abs() < 1e-12, "period {n}: {t:?}");
            assert!((t.vx_m_s - 1.3 * wz).abs() < 1e-12, "period {n}: {t:?}");
            assert_eq!(t.vy_m_s, 0.0);
        }
        // 0.5 rad/s yaw under the default 0.65 rad/s² limit: now the linear limit binds
        // (2 s against 0.77 s): vx = 0.65 m/s² · t, wz = vx · 0.5/1.3.
        let mut r = TwistRamp::new();
        let target = Twist::new(1.3, 0.0, 0.5);
        for n in 1..=250 {
            let t = r.step(&target, L.accel_m_s2, L.yaw_accel_rad_s2, DT_S);
            let vx = (f64::from(n) * L.accel_m_s2 * DT_S).min(1.3);
            assert!((t.vx_m_s - vx).abs() < 1e-12, "period {n}: {t:?}");
            assert!(
                (t.wz_rad_s - vx * 0.5 / 1.3).abs() < 1e-12,
                "period {n}: {t:?}"
            );
        }
    }

    #[test]
    fn set_forces_the_reference_and_the_ramp_goes_on_from_it() {
        let cruise = Twist::new(1.0, 0.0, 0.2);
        let mut r = TwistRamp::new();
        r.set(cruise);
        assert_eq!(r.current(), cruise);
        // Already at the target: held (from rest it would move by accel·dt only).
        assert_eq!(
            r.step(&cruise, L.accel_m_s2, L.yaw_accel_rad_s2, DT_S),
            cruise
        );
        // Forced back to rest (an immediate stop): the next period starts from zero.
        r.set(Twist::ZERO);
        let t = r.step(
            &Twist::new(1.0, 0.0, 0.0),
            L.accel_m_s2,
            L.yaw_accel_rad_s2,
            DT_S,
        );
        assert!((t.vx_m_s - L.accel_m_s2 * DT_S).abs() < 1e-15, "{t:?}");
    }

    #[test]
    fn a_negative_speed_limit_is_taken_as_zero_and_never_gives_nan() {
        // Standing still (|v| = 0 > −1): stays still, yaw kept within its limit; no 0/0.
        let still = clamp_twist(&Twist::new(0.0, 0.0, 0.5), -1.0, 1.0);
        assert_eq!(still, Twist::new(0.0, 0.0, 0.5));
        // Moving: scaled to a standstill.
        let moving = clamp_twist(&Twist::new(0.3, -0.4, 0.0), -1.0, 1.0);
        assert_eq!((moving.vx_m_s, moving.vy_m_s), (0.0, 0.0));
        // Within the limit: unchanged; beyond it: scaled to it along its direction.
        let slow = Twist::new(0.3, -0.4, 0.0);
        assert_eq!(clamp_twist(&slow, 1.3, 1.0), slow);
        let fast = clamp_twist(&Twist::new(3.0, -4.0, 2.0), 1.3, 1.0);
        assert!((fast.vx_m_s - 0.78).abs() < 1e-12 && (fast.vy_m_s + 1.04).abs() < 1e-12);
        assert_eq!(fast.wz_rad_s, 1.0);
    }
}
