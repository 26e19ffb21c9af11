//! The drive motor (HPM3000B BLDC, 48 V) and the worm gearbox (1:20, η = 0.82) of one unit
//! (thesis App. Q, App. R; SPEC §1, §2.6).
//!
//! ## Source
//! [`HPM3000B_FULL_THROTTLE`] is the full-throttle load test of thesis App. Q, Tables Q.1 and
//! Q.2 (rows 1–20, 48 V supply), as printed except row 6: the thesis prints 1.8 N·m there, a
//! copy of row 5; `P_out/ω = 1227 W / (4566 rpm · 2π/60) = 2.57 N·m` is used instead (the same
//! correction as `configs/design/hpm3000b.toml`). Rows 13–20 sit at ≈ 90 A: the VEC200's
//! current limit. [`GEARBOX_RATIO`] and [`GEARBOX_EFFICIENCY`] are App. R Table R.2 (config keys
//! `drive.gearbox.ratio`, `drive.gearbox.efficiency`).
//!
//! ## Model ([`MotorCurve`])
//! - **Available torque** at motor speed `n`: `T_max(n)`, linear in speed between the rows.
//!   Below the slowest row (2135 rpm, 14.2 N·m) that torque is held down to stall (assumed: the
//!   controller's current limit, which already shapes rows 13–20, holds). Above the fastest
//!   row (4757 rpm, 0.2 N·m) it falls linearly to zero at the no-load speed extrapolated from
//!   rows 1–2 (4776 rpm).
//! - **Bus current** (48 V battery) at torque `T` and speed `n`: the full-throttle current at
//!   that speed `I_ft(n)` (interpolated in speed like `T_max`) scaled linearly by the torque,
//!   `I = I_ft(n)·|T|/T_max(n)`. This "interpolation by torque at speed" is an approximation:
//!   the table has only full-throttle points, so no-load losses (row 1: 9 A at 0.2 N·m) are
//!   not represented at part load, and the current through zero torque is zero. Below the
//!   slowest row `I_ft` falls linearly with speed from 80.75 A (2135 rpm) to the stall value
//!   `(P_in − P_out)/V` of that row, 615 W / 47.58 V = 12.9 A (assumed: the losses at the same
//!   phase current stay, the shaft power vanishes). Above the fastest row `I_ft` is held at
//!   9.09 A. When the wheel back-drives the motor (`T·ω < 0`) the current is reported as 0:
//!   the VEC200 data (App. Q) do not state regeneration (assumed).
//! - **Gearbox** ([`Gearbox`]): `T_wheel = i·η·T_m` while the motor drives the wheel (power from
//!   the motor), `T_wheel = i·T_m/η` while the wheel back-drives the motor (the same η both
//!   ways, assumed; a worm gear's back-driving efficiency is usually lower), blended over the
//!   first [`Gearbox::blend_speed_rad_s`] of back-driving so the torque stays continuous.

/// One row of the full-throttle load test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorPoint {
    /// Supply voltage \[V\].
    pub voltage_v: f64,
    /// Supply (bus) current \[A\].
    pub current_a: f64,
    /// Electrical input power \[W\].
    pub power_in_w: f64,
    /// Shaft torque [N·m].
    pub torque_n_m: f64,
    /// Shaft speed \[rpm\].
    pub speed_rpm: f64,
    /// Shaft power \[W\].
    pub power_out_w: f64,
    /// Efficiency [%].
    pub efficiency_pct: f64,
}

const fn row(
    voltage_v: f64,
    current_a: f64,
    power_in_w: f64,
    torque_n_m: f64,
    speed_rpm: f64,
    power_out_w: f64,
    efficiency_pct: f64,
) -> MotorPoint {
    MotorPoint {
        voltage_v,
        current_a,
        power_in_w,
        torque_n_m,
        speed_rpm,
        power_out_w,
        efficiency_pct,
    }
}

/// HPM3000B full-throttle load test at 48 V: thesis App. Q, Table Q.1 (rows 1–8) and Table
/// Q.2 (rows 9–20), in printed order (speed falling). Row 6 torque corrected, see the module
/// docs.
pub const HPM3000B_FULL_THROTTLE: [MotorPoint; 20] = [
    row(48.19, 9.086, 437.9, 0.2, 4757.0, 98.37, 22.5),
    row(48.19, 11.55, 557.0, 0.4, 4738.0, 228.6, 41.0),
    row(48.17, 14.44, 696.1, 0.7, 4711.0, 389.6, 56.0),
    row(48.16, 19.03, 916.6, 1.2, 4673.0, 612.2, 66.8),
    row(48.12, 25.04, 1205.0, 1.8, 4626.0, 893.3, 74.1),
    // Printed 1.8 N·m (copy of row 5); 1227 W / (4566 rpm·2π/60) = 2.57 N·m.
    row(48.1, 31.8, 1529.0, 2.57, 4566.0, 1227.0, 80.2),
    row(48.06, 40.26, 1935.0, 3.4, 4488.0, 1609.0, 83.2),
    row(48.02, 48.49, 2329.0, 4.3, 4399.0, 2001.0, 85.9),
    row(47.98, 57.47, 2758.0, 5.3, 4309.0, 2408.0, 87.3),
    row(47.93, 66.9, 3207.0, 6.3, 4214.0, 2788.0, 86.9),
    row(47.88, 76.25, 3651.0, 7.3, 4123.0, 3185.0, 87.2),
    row(47.84, 85.58, 4094.0, 8.4, 4025.0, 3578.0, 87.4),
    row(47.78, 89.89, 4295.0, 9.4, 3860.0, 3831.0, 89.2),
    row(47.7, 90.02, 4294.0, 10.4, 3563.0, 3917.0, 91.2),
    row(47.62, 90.05, 4288.0, 11.1, 3243.0, 3777.0, 88.1),
    row(47.59, 89.72, 4270.0, 11.9, 2965.0, 3727.0, 87.3),
    row(47.57, 89.46, 4256.0, 12.6, 2737.0, 3622.0, 85.1),
    row(47.55, 89.38, 4250.0, 13.3, 2548.0, 3583.0, 84.3),
    row(47.55, 88.09, 4189.0, 13.9, 2374.0, 3468.0, 82.8),
    row(47.58, 80.75, 3842.0, 14.2, 2135.0, 3227.0, 84.0),
];

/// Worm gearbox ratio (motor turns per wheel turn): thesis App. R Table R.2, config key
/// `drive.gearbox.ratio`.
pub const GEARBOX_RATIO: f64 = 20.0;

/// Worm gearbox efficiency: thesis App. R Table R.2, config key `drive.gearbox.efficiency`.
pub const GEARBOX_EFFICIENCY: f64 = 0.82;

/// Most rows a [`MotorCurve`] holds.
pub const MAX_MOTOR_POINTS: usize = 32;

/// Why a motor table was rejected.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum MotorCurveError {
    /// Fewer than 2 or more than [`MAX_MOTOR_POINTS`] rows.
    #[error("motor table has {0} rows; allowed 2 to {MAX_MOTOR_POINTS}")]
    RowCount(usize),
    /// Row `index` has a non-finite, negative or zero value where a positive one is needed.
    #[error("motor table row {}: voltage, current, torque and speed must be finite and > 0", .0 + 1)]
    InvalidRow(usize),
    /// Speeds must fall strictly from row to row (the load test's order); row `index` does not.
    #[error("motor table row {}: speeds must fall strictly from row to row", .0 + 1)]
    NotDecreasingSpeed(usize),
}

/// A full-throttle torque–speed–current curve (fixed storage, `Copy`, no allocation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorCurve {
    points: [MotorPoint; MAX_MOTOR_POINTS],
    len: usize,
}

impl MotorCurve {
    /// The HPM3000B of thesis App. Q.
    pub fn hpm3000b() -> Self {
        match Self::new(&HPM3000B_FULL_THROTTLE) {
            Ok(c) => c,
            // The embedded table is valid (a unit test checks it); never reached.
            Err(_) => Self {
                points: [HPM3000B_FULL_THROTTLE[0]; MAX_MOTOR_POINTS],
                len: 1,
            },
        }
    }

    /// A curve from full-throttle rows ordered by falling speed.
    pub fn new(rows: &[MotorPoint]) -> Result<Self, MotorCurveError> {
        if rows.len() < 2 || rows.len() > MAX_MOTOR_POINTS {
            return Err(MotorCurveError::RowCount(rows.len()));
        }
        let pos = |v: f64| v.is_finite() && v > 0.0;
        for (i, r) in rows.iter().enumerate() {
            let valid = pos(r.voltage_v)
                && pos(r.current_a)
                && pos(r.torque_n_m)
                && pos(r.speed_rpm)
                && r.power_in_w.is_finite()
                && r.power_out_w.is_finite();
            if !valid {
                return Err(MotorCurveError::InvalidRow(i));
            }
            if i > 0 && r.speed_rpm >= rows[i - 1].speed_rpm {
                return Err(MotorCurveError::NotDecreasingSpeed(i));
            }
        }
        let mut points = [rows[0]; MAX_MOTOR_POINTS];
        points[..rows.len()].copy_from_slice(rows);
        Ok(Self {
            points,
            len: rows.len(),
        })
    }

    /// The rows.
    pub fn points(&self) -> &[MotorPoint] {
        &self.points[..self.len]
    }

    fn first(&self) -> &MotorPoint {
        &self.points[0]
    }
    fn last(&self) -> &MotorPoint {
        &self.points[self.len.saturating_sub(1)]
    }

    /// No-load speed \[rpm\]: the torque of the two fastest rows extrapolated to zero.
    pub fn no_load_speed_rpm(&self) -> f64 {
        let (a, b) = (&self.points[0], &self.points[1]);
        let slope = (b.torque_n_m - a.torque_n_m) / (a.speed_rpm - b.speed_rpm); // N·m per rpm drop
        if slope > 0.0 {
            a.speed_rpm + a.torque_n_m / slope
        } else {
            a.speed_rpm
        }
    }

    /// Linear interpolation of `f(row)` in speed inside the table; `None` outside it.
    fn interpolate(&self, speed_rpm: f64, f: impl Fn(&MotorPoint) -> f64) -> Option<f64> {
        let pts = self.points();
        crate::table::interpolate(
            pts.len(),
            |i| (pts[i].speed_rpm, f(&pts[i])),
            speed_rpm,
            crate::table::Outside::Refuse,
        )
    }

    /// Torque available at full throttle at `speed_rpm` (either sign) [N·m].
    pub fn max_torque_n_m(&self, speed_rpm: f64) -> f64 {
        let n = crate::math::fabs(speed_rpm);
        if let Some(t) = self.interpolate(n, |p| p.torque_n_m) {
            return t;
        }
        if n < self.last().speed_rpm {
            return self.last().torque_n_m;
        }
        // Above the fastest row: linear to zero at the no-load speed.
        let n0 = self.no_load_speed_rpm();
        let a = self.first();
        if n0 > a.speed_rpm {
            (a.torque_n_m * (n0 - n) / (n0 - a.speed_rpm)).max(0.0)
        } else {
            0.0
        }
    }

    /// Bus current at full throttle at `speed_rpm` (either sign) \[A\].
    pub fn full_throttle_current_a(&self, speed_rpm: f64) -> f64 {
        let n = crate::math::fabs(speed_rpm);
        if let Some(i) = self.interpolate(n, |p| p.current_a) {
            return i;
        }
        let last = self.last();
        if n < last.speed_rpm {
            let stall = ((last.power_in_w - last.power_out_w) / last.voltage_v).max(0.0);
            return stall + (last.current_a - stall) * n / last.speed_rpm;
        }
        self.first().current_a
    }

    /// Bus current \[A\] at shaft torque `torque_n_m` and speed `speed_rpm` while the motor
    /// drives (see the module docs: linear in torque at the given speed). `torque_n_m` above
    /// the available torque is taken at the available torque.
    pub fn bus_current_a(&self, torque_n_m: f64, speed_rpm: f64) -> f64 {
        let t_max = self.max_torque_n_m(speed_rpm);
        if t_max <= 0.0 {
            return 0.0;
        }
        let frac = (crate::math::fabs(torque_n_m) / t_max).min(1.0);
        self.full_throttle_current_a(speed_rpm) * frac
    }
}

/// A speed reducer with an efficiency.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gearbox {
    /// Ratio, input turns per output turn [-].
    pub ratio: f64,
    /// Efficiency [-] (0..1].
    pub efficiency: f64,
    /// Back-driving output speed over which the driving law blends into the back-driving
    /// law [rad/s].
    pub blend_speed_rad_s: f64,
}

impl Gearbox {
    /// The worm gearbox of thesis App. R (1:20, 0.82), blended over 0.1 rad/s (assumed).
    pub const fn thesis_default() -> Self {
        Self {
            ratio: GEARBOX_RATIO,
            efficiency: GEARBOX_EFFICIENCY,
            blend_speed_rad_s: 0.1,
        }
    }

    /// Output (wheel) torque [N·m] for input (motor) torque `motor_torque_n_m` at output speed
    /// `output_speed_rad_s`: `i·η·T` while the motor drives or starts the wheel (`T·ω ≥ 0`),
    /// `i·T/η` while it is back-driven (`T·ω < 0`), reached through a `tanh` blend over the
    /// first [`Gearbox::blend_speed_rad_s`] of back-driving (continuous in speed and torque).
    pub fn output_torque_n_m(&self, motor_torque_n_m: f64, output_speed_rad_s: f64) -> f64 {
        let eta = self.efficiency;
        let s = if motor_torque_n_m >= 0.0 { 1.0 } else { -1.0 };
        let x = s * output_speed_rad_s / self.blend_speed_rad_s.max(f64::MIN_POSITIVE);
        // 1 while driving (x ≥ 0), falling to 0 as back-driving sets in.
        let driving = 1.0 + crate::math::tanh(x.min(0.0));
        self.ratio * motor_torque_n_m * (driving * eta + (1.0 - driving) / eta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_table_is_valid_and_row_6_is_corrected() {
        let c = MotorCurve::hpm3000b();
        assert_eq!(c.points().len(), 20);
        // Row 6 torque from its printed powers: P_out/ω.
        let r6 = c.points()[5];
        let w = r6.speed_rpm * 2.0 * core::f64::consts::PI / 60.0;
        assert!((r6.power_out_w / w - r6.torque_n_m).abs() < 0.01);
        // Every row: P_out ≈ T·ω within the table's torque resolution (largest gap: row 20,
        // 3227 W / 223.6 rad/s = 14.43 N·m against the printed 14.2).
        for p in c.points() {
            let w = p.speed_rpm * 2.0 * core::f64::consts::PI / 60.0;
            assert!((p.power_out_w / w - p.torque_n_m).abs() < 0.25, "{p:?}");
        }
    }

    #[test]
    fn torque_interpolates_holds_below_and_falls_above() {
        let c = MotorCurve::hpm3000b();
        // Exact rows.
        assert_eq!(c.max_torque_n_m(4025.0), 8.4);
        assert_eq!(c.max_torque_n_m(-2135.0), 14.2);
        // Midway between rows 17 (2737, 12.6) and 18 (2548, 13.3).
        let mid = 0.5 * (2737.0 + 2548.0);
        assert!((c.max_torque_n_m(mid) - 12.95).abs() < 1e-12);
        // Held below the table, zero past the no-load speed.
        assert_eq!(c.max_torque_n_m(0.0), 14.2);
        assert!((c.no_load_speed_rpm() - 4776.0).abs() < 1e-9);
        assert_eq!(c.max_torque_n_m(5000.0), 0.0);
        assert!((c.max_torque_n_m(4766.5) - 0.1).abs() < 1e-12);
    }

    #[test]
    fn current_reproduces_rows_and_scales_with_torque() {
        let c = MotorCurve::hpm3000b();
        for p in c.points() {
            assert!((c.bus_current_a(p.torque_n_m, p.speed_rpm) - p.current_a).abs() < 1e-9);
        }
        // Half the available torque at a row speed: half its current.
        assert!((c.bus_current_a(4.2, 4025.0) - 0.5 * 85.58).abs() < 1e-9);
        // Stall: the slowest row's losses at 48 V-ish.
        let stall = (3842.0 - 3227.0) / 47.58;
        assert!((c.full_throttle_current_a(0.0) - stall).abs() < 1e-9);
    }

    #[test]
    fn gearbox_loses_power_both_ways() {
        let g = Gearbox::thesis_default();
        // Driving: 20 · 0.82 · 1 N·m.
        assert!((g.output_torque_n_m(1.0, 10.0) - 16.4).abs() < 1e-9);
        assert!((g.output_torque_n_m(1.0, 0.0) - 16.4).abs() < 1e-12);
        // Back-driven (braking a forward-turning wheel): 20 · 1 / 0.82.
        assert!((g.output_torque_n_m(-1.0, 10.0) + 20.0 / 0.82).abs() < 1e-6);
        // Continuous through standstill.
        assert!((g.output_torque_n_m(1.0, -1e-9) - 16.4).abs() < 1e-6);
        assert!((g.output_torque_n_m(-1.0, 1e-9) + 16.4).abs() < 1e-6);
        assert!(
            MotorCurve::new(&HPM3000B_FULL_THROTTLE[..1]).is_err()
                && MotorCurve::new(&[HPM3000B_FULL_THROTTLE[1], HPM3000B_FULL_THROTTLE[0]])
                    .is_err()
        );
    }
}
