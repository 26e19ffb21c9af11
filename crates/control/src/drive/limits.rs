//! Speed and acceleration limits on the body twist (SPEC §4.4, thesis Table 5.1).
//!
//! The linear part is limited as a *vector*: its magnitude to the speed limit (scaled, so
//! the direction is kept) and its change per period to `accel·dt` (again as a vector, so a
//! diagonal ramps along the diagonal); the yaw rate's change to `yaw_accel·dt`; one common
//! fraction of the remaining change is taken, so the twist moves along a straight line.
//! Hence `|v(t)| ≤ accel·t` from rest: with the default `accel = 1.3 m/s / 2 s` the
//! 0→1.3 m/s step takes 2 s, never less.
//!
//! A jerk limit (`jerk_m_s3 > 0`; the thesis unit has none) makes the ramp an S-curve: the
//! acceleration along the line rises and falls by at most `jerk·dt` per period, and falls
//! back to zero as the reference reaches its target (it starts doing so when what is left
//! of the change is what a fall at the jerk limit covers, `a²/(2·jerk)`). Why: a step in
//! the acceleration sets the body swaying on its suspension, and the sway carries the body
//! (and the load) past the wheels' speed; a soft suspension sways more (docs/improved-unit.md).
//! The limit acts on the magnitude of the acceleration along the line: a target that turns
//! the line mid-ramp turns the acceleration at once (not limited). The vehicle applies it
//! only while the speed rises or holds (`VehicleController`): a stop, or a slowdown to a
//! degraded limit, decelerates at its rate at once, as short as without the limit.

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
    /// Jerk limit of the linear ramp (and of the yaw rate's, in proportion): the
    /// acceleration rises to its limit and falls back to zero at the target by at most this
    /// per second (0 = none: the acceleration steps, the thesis unit).
    #[param(
        default = 0.0,
        unit = "m/s³",
        range = "[0, 1000]",
        source = "thesis unit: none (the acceleration steps); > 0 sized in docs/improved-unit.md (Drive)"
    )]
    pub jerk_m_s3: f64,
}

impl TwistLimits {
    /// How long the vehicle's ramp takes from rest to the speed `v_m_s` \[s\]: `v/a`, and
    /// with a jerk limit the S-curve's `v/a + a/J` (`2·√(v/J)` below `v = a²/J`, where the
    /// acceleration never reaches its limit). Either covers `v·t/2` (the rise is symmetric
    /// about its middle): the scenarios time their windows and distances by it. Without a
    /// jerk limit exactly `v/a`.
    pub fn rise_time_s(&self, v_m_s: f64) -> f64 {
        let (v, a, jerk) = (v_m_s.abs(), self.accel_m_s2, self.jerk_m_s3);
        if jerk > 0.0 && jerk.is_finite() {
            if v >= a * a / jerk {
                v / a + a / jerk
            } else {
                2.0 * libm::sqrt(v / jerk)
            }
        } else {
            v / a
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
    /// The acceleration along the line in the last period \[m/s²\] (with a jerk limit; zero
    /// at rest, at the target and after [`TwistRamp::set`]).
    accel_m_s2: f64,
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
            accel_m_s2: 0.0,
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
        self.step_jerk(target, accel_m_s2, yaw_accel_rad_s2, 0.0, dt_s)
    }

    /// [`TwistRamp::step`] with a jerk limit `jerk_m_s3` (0, or not finite: none, exactly
    /// `step`): the acceleration along the line moves by at most `jerk·dt` per period, up
    /// to the limits, and back down to zero as the reference reaches `target`.
    pub fn step_jerk(
        &mut self,
        target: &Twist,
        accel_m_s2: f64,
        yaw_accel_rad_s2: f64,
        jerk_m_s3: f64,
        dt_s: f64,
    ) -> Twist {
        let dt = if dt_s.is_finite() { dt_s.max(0.0) } else { 0.0 };
        let dvx = target.vx_m_s - self.current.vx_m_s;
        let dvy = target.vy_m_s - self.current.vy_m_s;
        let dw = target.wz_rad_s - self.current.wz_rad_s;
        let dv = libm::hypot(dvx, dvy);
        let a_max = accel_m_s2.max(0.0);
        let yaw_max = yaw_accel_rad_s2.max(0.0);
        // The fraction of the acceleration limits this period may use: 1 without a jerk limit.
        let fraction = if jerk_m_s3 > 0.0 && jerk_m_s3.is_finite() && a_max > 0.0 {
            // What is left of the change in the linear part's units (the yaw's at the rate
            // the common fraction gives it when the yaw limit binds).
            let left = if yaw_max > 0.0 {
                dv.max(dw.abs() * a_max / yaw_max)
            } else {
                dv
            };
            let a = self.accel_m_s2;
            let change = jerk_m_s3 * dt;
            // The largest of rising by one jerk step, holding and falling by one after which
            // a fall at the jerk limit still ends at the target: from x the fall's periods
            // use x − c, x − 2c, …, c (c = jerk·dt) and cover (x² − x·c)/(2·jerk), this
            // period x·dt. The floor of one step keeps the last periods moving (the target
            // is reached, not approached for ever).
            let fits = |x: f64| x * dt + (x * x - x * change) / (2.0 * jerk_m_s3) <= left;
            let rise = (a + change).min(a_max);
            let next = if fits(rise) {
                rise
            } else if fits(a) {
                a
            } else {
                (a - change).max(change.min(a_max))
            };
            self.accel_m_s2 = next;
            next / a_max
        } else {
            // Without the limit the acceleration steps: a jerk-limited ramp that follows
            // starts from zero.
            self.accel_m_s2 = 0.0;
            1.0
        };
        let max_dv = a_max * fraction * dt;
        let max_dw = yaw_max * fraction * dt;
        let mut s: f64 = 1.0;
        if dv > max_dv {
            s = s.min(max_dv / dv);
        }
        if dw.abs() > max_dw {
            s = s.min(max_dw / dw.abs());
        }
        if s >= 1.0 {
            // At the target: the acceleration is over.
            self.accel_m_s2 = 0.0;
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

    /// Force the reference (e.g. to the scaled value after wheel saturation, or to rest
    /// under an immediate stop); the acceleration starts again from zero.
    pub fn set(&mut self, t: Twist) {
        self.current = t;
        self.accel_m_s2 = 0.0;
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

    /// The S-curve from rest to 1.3 m/s at 0.65 m/s² and 2 m/s³: the acceleration (the
    /// change per period over dt) rises and falls by at most jerk·dt per period, never
    /// passes the limit, the speed never passes the target, and the ramp takes the closed
    /// form's v/a + a/J (2 s + 0.325 s; the acceleration's plateau exists since v > a²/J),
    /// within two periods; back to rest alike.
    #[test]
    fn a_jerk_limit_gives_the_s_curve_of_the_closed_form() {
        let (a_max, jerk) = (L.accel_m_s2, 2.0);
        for (from, to) in [(0.0, 1.3), (1.3, 0.0)] {
            let mut r = TwistRamp::new();
            r.set(Twist::new(from, 0.0, 0.0));
            let target = Twist::new(to, 0.0, 0.0);
            let (mut v, mut a, mut n) = (from, 0.0f64, 0u32);
            let mut peak_a = 0.0f64;
            while v != to {
                n += 1;
                assert!(n < 1000, "never reached {to}: {v}");
                let t = r.step_jerk(&target, a_max, L.yaw_accel_rad_s2, jerk, DT_S);
                let a_now = (t.vx_m_s - v).abs() / DT_S;
                assert!(a_now <= a_max * (1.0 + 1e-12), "period {n}: {a_now} m/s²");
                assert!(
                    (a_now - a).abs() <= jerk * DT_S * (1.0 + 1e-9),
                    "period {n}: the acceleration moved from {a} to {a_now}"
                );
                assert!(
                    t.vx_m_s >= from.min(to) && t.vx_m_s <= from.max(to),
                    "period {n}: {} past {to}",
                    t.vx_m_s
                );
                peak_a = peak_a.max(a_now);
                (v, a) = (t.vx_m_s, a_now);
            }
            let took_s = f64::from(n) * DT_S;
            let closed = 1.3 / a_max + a_max / jerk;
            let limits = TwistLimits {
                jerk_m_s3: jerk,
                ..L
            };
            assert_eq!(limits.rise_time_s(1.3), closed);
            assert!(
                (took_s - closed).abs() <= 2.0 * DT_S,
                "{from} → {to}: {took_s} s against {closed} s"
            );
            assert!((peak_a - a_max).abs() < 1e-9, "the plateau: {peak_a}");
            // Held at the target, and the next ramp starts from zero acceleration.
            assert_eq!(
                r.step_jerk(&target, a_max, L.yaw_accel_rad_s2, jerk, DT_S),
                target
            );
            let t = r.step_jerk(&Twist::new(from, 0.0, 0.0), a_max, 1.0, jerk, DT_S);
            assert!(
                ((t.vx_m_s - to).abs() / DT_S - jerk * DT_S).abs() < 1e-9,
                "{t:?}"
            );
        }
    }

    /// Without a jerk limit (0, or not finite) `step_jerk` is `step`, bit for bit.
    #[test]
    fn no_jerk_limit_is_the_plain_ramp() {
        for jerk in [0.0, f64::INFINITY, f64::NAN, -1.0] {
            let (mut a, mut b) = (TwistRamp::new(), TwistRamp::new());
            let target = Twist::new(1.3, -0.4, 0.7);
            for _ in 0..300 {
                let x = a.step(&target, L.accel_m_s2, L.yaw_accel_rad_s2, DT_S);
                let y = b.step_jerk(&target, L.accel_m_s2, L.yaw_accel_rad_s2, jerk, DT_S);
                assert_eq!(x, y, "jerk {jerk}");
            }
        }
    }

    /// With the jerk limit the twist still moves along the straight line to its target
    /// (the yaw in proportion), and reaches it.
    #[test]
    fn the_jerk_limited_ramp_keeps_the_straight_line() {
        let mut r = TwistRamp::new();
        let target = Twist::new(0.9, 0.6, 0.5);
        let mut reached = false;
        for _ in 0..500 {
            let t = r.step_jerk(&target, L.accel_m_s2, L.yaw_accel_rad_s2, 1.5, DT_S);
            let k = t.vx_m_s / 0.9;
            assert!((t.vy_m_s - 0.6 * k).abs() < 1e-12 && (t.wz_rad_s - 0.5 * k).abs() < 1e-12);
            reached |= t == target;
        }
        assert!(reached);
    }

    /// The rise time: `v/a` without a jerk limit (bit for bit), and below `a²/J` the
    /// triangular S-curve `2·√(v/J)`, which the ramp takes within two periods.
    #[test]
    fn the_rise_time_is_the_ramps() {
        assert_eq!(L.rise_time_s(1.3), 1.3 / L.accel_m_s2);
        let limits = TwistLimits {
            jerk_m_s3: 2.0,
            ..L
        };
        // a²/J = 0.21 m/s: 0.1 m/s never reaches the acceleration limit.
        let v = 0.1;
        let mut r = TwistRamp::new();
        let mut n = 0u32;
        while r.current().vx_m_s != v {
            n += 1;
            assert!(n < 1000);
            r.step_jerk(
                &Twist::new(v, 0.0, 0.0),
                L.accel_m_s2,
                L.yaw_accel_rad_s2,
                2.0,
                DT_S,
            );
        }
        let closed = 2.0 * libm::sqrt(v / 2.0);
        assert!((limits.rise_time_s(v) - closed).abs() < 1e-15);
        // Just above a²/J the plateau form holds (v/a + a/J), not the triangle's.
        let above = 0.3;
        assert_eq!(
            limits.rise_time_s(above),
            above / L.accel_m_s2 + L.accel_m_s2 / 2.0
        );
        assert!(
            (f64::from(n) * DT_S - closed).abs() <= 2.0 * DT_S,
            "{n} periods against {closed} s"
        );
    }

    /// A pure rotation under the jerk limit: what is left is counted at the yaw's rate, so
    /// the yaw rate's S-curve takes ω/α + a/J (the fraction of the limits rises at J/a per
    /// second), never passes its target, and its acceleration moves by at most
    /// α·(J/a)·dt per period.
    #[test]
    fn a_rotation_under_the_jerk_limit_is_an_s_curve_at_the_yaw_rate() {
        let (a, yaw_a, jerk, w) = (L.accel_m_s2, 0.5, 2.0, 1.0);
        let mut r = TwistRamp::new();
        let target = Twist::new(0.0, 0.0, w);
        let (mut prev, mut acc, mut n) = (0.0f64, 0.0f64, 0u32);
        while r.current().wz_rad_s != w {
            n += 1;
            assert!(n < 1000, "never reached: {:?}", r.current());
            let t = r.step_jerk(&target, a, yaw_a, jerk, DT_S);
            assert!(t.wz_rad_s <= w && t.wz_rad_s >= prev, "period {n}: {t:?}");
            let acc_now = (t.wz_rad_s - prev) / DT_S;
            assert!(acc_now <= yaw_a * (1.0 + 1e-12), "period {n}: {acc_now}");
            assert!(
                (acc_now - acc).abs() <= yaw_a * jerk / a * DT_S * (1.0 + 1e-9),
                "period {n}: {acc} → {acc_now} rad/s²"
            );
            (prev, acc) = (t.wz_rad_s, acc_now);
        }
        let closed = w / yaw_a + a / jerk;
        assert!(
            (f64::from(n) * DT_S - closed).abs() <= 2.0 * DT_S,
            "{n} periods against {closed} s"
        );
    }

    /// No acceleration allowed (a limit of zero, which the controller's rules refuse): the
    /// jerk-limited ramp does not move either, as the plain one does not.
    #[test]
    fn a_zero_acceleration_limit_holds_the_reference_with_a_jerk_limit_too() {
        let mut r = TwistRamp::new();
        for _ in 0..10 {
            let t = r.step_jerk(&Twist::new(1.0, 0.0, 0.0), 0.0, 0.0, 2.0, DT_S);
            assert_eq!(t, Twist::ZERO);
        }
    }
}
