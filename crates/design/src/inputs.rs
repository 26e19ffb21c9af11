//! Inputs of the design calculations: plain structs in SI units (angles in degrees, speeds
//! of rotation in rpm where the thesis states them so).
//!
//! The design tools' own parameters (ratings, design targets, divider tolerances) are
//! declared here, each once with its unit, range and source (`#[param(...)]`); the values
//! the calculations share with the twin (masses, geometry, gearbox ratio, pot travel) are
//! the unit's own, read from [`DesignInputs::unit`] ([`DesignInputs::with_unit`]), so each
//! quantity has one truth.
//!
//! Every calculation first checks its inputs ([`DesignInputs::validate`]): each value against
//! its declared range — the same the configuration loader applies, so a value built in code
//! meets the same limit as one loaded from a file, the unit's values against the unit's.
//! A value outside is a [`DesignError::OutOfRange`] naming the key and the declared range;
//! a rule between values (e.g. `damping_ratio_max > damping_ratio_min`) a
//! [`DesignError::Invalid`]; never a panic.

use crate::DesignError;
use sdu_model::UnitParams;
use sdu_params::Params;

/// The vehicle and its wheels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct VehicleInputs {
    /// Duration printed for diagonal constant motion.
    #[param(
        default = 30.0,
        key = "design.drive.diagonal_constant_duration_s",
        unit = "s",
        range = "(0, 1e6]",
        source = "thesis Table 5.4 (App. I code: tim4 = 30)"
    )]
    pub diagonal_constant_duration_s: f64,
    /// Rolling resistance coefficient of the small rollers, where they alone carry the
    /// motion (the idle wheels in diagonal motion).
    #[param(
        default = 0.06,
        key = "design.drive.roller_rolling_friction",
        unit = "-",
        range = "[0, 1]",
        source = "assumed: the wheel's coefficient (unit.rolling_friction, thesis Table 5.1); no datum for the rollers"
    )]
    pub roller_rolling_friction: f64,
    /// Physical method: the diagonal runs at the speed the wheel-speed limit allows, the
    /// gearbox's rating speed over its ratio (`drive.gearbox.rating.input_speed_rpm`, as the
    /// controller's `control.wheel.max_wheel_speed_rad_s` = 3000 rpm / 20): `ω_max·r/√2`
    /// where below the top speed (false: the top speed along the diagonal too, which needs
    /// √2 × the wheel speed and runs the gearbox above its rating; the thesis unit).
    #[param(
        default = false,
        key = "design.drive.diagonal_at_wheel_speed_limit",
        source = "thesis unit: false; true: the controller's wheel saturation caps the diagonal (SPEC §4.4)"
    )]
    pub diagonal_at_wheel_speed_limit: bool,
    /// `control.limits.max_yaw_rate_rad_s`: the rotation state's yaw rate [rad/s].
    #[param(skip, default = 1.0)] // control.limits.max_yaw_rate_rad_s (sdu-config checks)
    pub yaw_rate_rad_s: f64,
    /// `control.limits.yaw_accel_rad_s2`: the rotation state's yaw acceleration [rad/s²].
    #[param(skip, default = 0.65)] // control.limits.yaw_accel_rad_s2 (sdu-config checks)
    pub yaw_accel_rad_s2: f64,
}

/// The duty cycle the continuous ratings are checked over: one mission, each motion
/// segment accelerating from rest, running at full speed for its time and braking to rest
/// (braking counted as the accelerating state: the same inertia, conservative).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct DutyInputs {
    /// Time at full speed forward.
    #[param(
        default = 77.0,
        unit = "s",
        range = "[0, 1e5]",
        source = "assumed: a 100 m leg at 1.3 m/s"
    )]
    pub forward_s: f64,
    /// Time at full speed sideways.
    #[param(
        default = 10.0,
        unit = "s",
        range = "[0, 1e5]",
        source = "assumed: docking moves"
    )]
    pub lateral_s: f64,
    /// Time rotating in place at the yaw-rate limit.
    #[param(
        default = 6.3,
        unit = "s",
        range = "[0, 1e5]",
        source = "assumed: two half turns at 1 rad/s"
    )]
    pub rotation_s: f64,
    /// Time at rest (loading, waiting), drawing no drive power.
    #[param(
        default = 60.0,
        unit = "s",
        range = "[0, 1e6]",
        source = "assumed: loading and unloading"
    )]
    pub standstill_s: f64,
}

/// The worm gearbox (App. R).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct GearboxInputs {
    /// Gearbox rated output torque.
    #[param(
        default = 61.53,
        unit = "N·m",
        range = "(0, 100000]",
        source = "thesis App. R"
    )]
    pub rated_output_torque_n_m: f64,
    /// Gearbox service factor.
    #[param(
        default = 1.8,
        unit = "-",
        range = "(0, 100]",
        source = "thesis App. R"
    )]
    pub service_factor: f64,
    /// Input power the gearbox rating is stated for (design checks).
    #[param(
        default = 1100.0,
        key = "rating.requested_power_w",
        unit = "W",
        range = "(0, 1e7]",
        source = "thesis App. R Table R.1"
    )]
    pub requested_power_w: f64,
    /// Gearbox thermal power rating (design checks).
    #[param(
        default = 1930.0,
        key = "rating.thermal_power_w",
        unit = "W",
        range = "(0, 1e7]",
        source = "thesis App. R Table R.1"
    )]
    pub thermal_power_w: f64,
    /// Input speed the gearbox's ratings are quoted at (design checks: above it they are not checkable).
    #[param(
        default = 3000.0,
        key = "rating.input_speed_rpm",
        unit = "rpm",
        range = "(0, 100000]",
        source = "thesis App. R Table R.1"
    )]
    pub input_speed_rpm: f64,
}

/// Motor and controller ratings beyond the motor table.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct MotorInputs {
    /// Motor controller rated current (design checks).
    #[param(
        default = 70.0,
        key = "drive.controller.rating.rated_current_a",
        unit = "A",
        range = "(0, 10000]",
        source = "thesis App. Q Table Q.3"
    )]
    pub controller_rated_current_a: f64,
}

/// Hydraulic coupling (App. K).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct HydraulicInputs {
    /// Hydraulic coupling efficiency e of eq. K.2.
    #[param(
        default = 0.7,
        unit = "-",
        range = "(0, 1]",
        source = "SPEC §3 (reproduces thesis Table 5.8)"
    )]
    pub efficiency: f64,
    /// Hydraulic fluid-friction pressure loss.
    #[param(
        default = 5.0e5,
        unit = "Pa",
        range = "[0, 1e8]",
        source = "SPEC §3 (reproduces thesis Table 5.8)"
    )]
    pub pressure_loss_pa: f64,
    /// Hydraulic motor displacement (89 cc).
    #[param(
        default = 89.0e-6,
        unit = "m³/rev",
        range = "(0, 1]",
        source = "thesis Table 5.8"
    )]
    pub motor_displacement_m3: f64,
    /// Electric motor = hydraulic pump speed.
    #[param(
        default = 3000.0,
        unit = "rpm",
        range = "(0, 100000]",
        source = "thesis Table 5.8"
    )]
    pub pump_speed_rpm: f64,
}

/// Basic ratings of one bearing (the values are each bearing's: `BearingInputs`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
#[param(defaults_per_use)]
pub struct BearingRating {
    /// Basic dynamic load rating C.
    #[param(
        unit = "N",
        range = "(0, 1e8]",
        source = "assumed: SKF product data (bearing A: YAR 204-2F insert of FY 20 TF; bearing B: YAR 205-2F of FY 25 TF; units named in thesis §7.2.2)"
    )]
    pub dynamic_rating_n: f64,
    /// Basic static load rating C0.
    #[param(
        unit = "N",
        range = "(0, 1e8]",
        source = "assumed: SKF product data (YAR 204-2F / YAR 205-2F)"
    )]
    pub static_rating_n: f64,
    /// SKF calculation factor f0.
    #[param(
        unit = "-",
        range = "(0, 100]",
        source = "assumed: SKF product data (YAR 204-2F / YAR 205-2F)"
    )]
    pub calc_factor_f0: f64,
}

/// Wheel-shaft bearings (§7.2.2, App. P).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct BearingInputs {
    /// Axial distance from bearing A to the wheel plane.
    #[param(
        default = 0.221,
        key = "design.bearings.wheel_plane_from_a_m",
        unit = "m",
        range = "(0, 10]",
        source = "derived from thesis Table 7.2 (docs/design.md)"
    )]
    pub wheel_plane_from_a_m: f64,
    /// Axial distance between the wheel-shaft bearings A and B.
    #[param(
        default = 0.280,
        key = "design.bearings.spacing_m",
        unit = "m",
        range = "(0, 10]",
        source = "derived from thesis Table 7.2 (docs/design.md)"
    )]
    pub spacing_m: f64,
    /// Required static safety C0/P0 of the wheel-shaft bearings.
    #[param(
        default = 1.0,
        key = "design.bearings.static_safety_factor_min",
        unit = "-",
        range = "(0, 100]",
        source = "assumed: SKF s0 >= 1 for normal demands"
    )]
    pub static_safety_factor_min: f64,
    /// `bearings.radial.*`: bearing A, FY 20 TF (YAR 204-2F insert).
    #[param(
        group,
        key = "bearings.radial",
        default = BearingRating {
            dynamic_rating_n: 12700.0,
            static_rating_n: 6550.0,
            calc_factor_f0: 13.0,
        }
    )]
    pub radial: BearingRating,
    /// `bearings.thrust.*`: bearing B, FY 25 TF (YAR 205-2F insert).
    #[param(
        group,
        key = "bearings.thrust",
        default = BearingRating {
            dynamic_rating_n: 14000.0,
            static_rating_n: 7800.0,
            calc_factor_f0: 14.0,
        }
    )]
    pub thrust: BearingRating,
}

/// Plunger stepper (App. M).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct StepperInputs {
    /// Fluid velocity at the plunger head for the drag load.
    #[param(
        default = 3.0,
        unit = "m/s",
        range = "[0, 100]",
        source = "thesis App. M (Fig. 4.29)"
    )]
    pub fluid_velocity_m_s: f64,
    /// E of the (1 + e) torque multiplier of the thesis method.
    #[param(
        default = 0.42,
        unit = "-",
        range = "[0, 10]",
        source = "thesis App. M eq. M.14"
    )]
    pub thesis_efficiency_factor: f64,
}

/// Pot voltage divider (eq. 7.3/7.4).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct DividerInputs {
    /// Pot voltage-divider supply.
    #[param(
        default = 24.0,
        unit = "V",
        range = "(0, 1000]",
        source = "thesis §7.3.1"
    )]
    pub supply_v: f64,
    /// Top of the PLC analogue input range.
    #[param(
        default = 10.0,
        unit = "V",
        range = "(0, 1000]",
        source = "thesis §7.3.1"
    )]
    pub plc_input_max_v: f64,
    /// Stroke-pot total resistance.
    #[param(
        default = 1000.0,
        unit = "Ω",
        range = "(0, 1e9]",
        source = "thesis App. S"
    )]
    pub sensor_resistance_ohm: f64,
    /// Divider supply tolerance.
    #[param(
        default = 5.0,
        unit = "%",
        range = "[0, 50]",
        source = "assumed: industrial 24 V supply ±5 %"
    )]
    pub supply_tolerance_pct: f64,
    /// Series resistor tolerance.
    #[param(
        default = 1.0,
        unit = "%",
        range = "[0, 50]",
        source = "assumed: 1 % metal-film resistor"
    )]
    pub resistor_tolerance_pct: f64,
    /// Pot total-resistance tolerance.
    #[param(
        default = 15.0,
        unit = "%",
        range = "[0, 50]",
        source = "assumed: typical conductive-plastic pot (not in App. S)"
    )]
    pub sensor_resistance_tolerance_pct: f64,
    /// Stroke-pot rated dissipation.
    #[param(
        default = 1.5,
        unit = "W",
        range = "(0, 10000]",
        source = "thesis App. S"
    )]
    pub pot_rated_dissipation_w: f64,
    /// Size the series resistor R_1 so that the worst-case pot voltage (supply +, R_1 −,
    /// pot +) reaches the top of the PLC's range, not the nominal one (false: eq. 7.4 as
    /// printed, the thesis unit). The pot's calibration (`pot.full_scale_v`) must then be
    /// the divider's nominal full-stroke voltage (`sdu design divider`).
    #[param(
        default = false,
        source = "thesis unit: eq. 7.4 (nominal); true: the worst case of the tolerances above"
    )]
    pub size_for_worst_case: bool,
    /// A resistor R_2 below the pot, sized with R_1 for the worst case
    /// (`size_for_worst_case` must be on), so that the pot at zero stroke reads above the
    /// controller's open threshold (`control.pot.open_below_v`): a live zero, as the 4 mA
    /// of a 4–20 mA loop, so that a broken wire and a fully extended strut read apart
    /// (false: the pot's foot at 0 V, the thesis unit).
    #[param(
        default = false,
        source = "thesis unit: false (eq. 7.3, the pot's foot at 0 V); true: SPEC §4.5's open threshold at full extension"
    )]
    pub live_zero: bool,
    /// How far inside the controller's plausibility window (`control.pot.open_below_v` …
    /// `short_above_v`) the worst case is sized (with `size_for_worst_case`): the pot's
    /// noise must not trip the debounced open or short fault at an end stop.
    #[param(
        default = 0.05,
        unit = "V",
        range = "[0, 5]",
        source = "assumed: 25 σ of the pot's 2 mV noise (sil.pot.noise_v) and 20 LSB of a 12-bit 0-10 V input"
    )]
    pub window_margin_v: f64,
    /// `control.pot.open_below_v`: the controller's open (wire-break) threshold \[V\].
    #[param(skip, default = 0.25)]
    // control.pot.open_below_v (Config::design_inputs copies it; sdu-config checks)
    pub controller_open_below_v: f64,
    /// `control.pot.short_above_v`: the controller's short threshold \[V\].
    #[param(skip, default = 9.75)]
    // control.pot.short_above_v (Config::design_inputs copies it; sdu-config checks)
    pub controller_short_above_v: f64,
}

/// Orifice sizing targets.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct OrificeInputs {
    /// Low edge of the target damping-ratio band.
    #[param(
        default = 0.2,
        unit = "-",
        range = "(0, 100]",
        source = "assumed: ride-comfort range 0.2-0.4"
    )]
    pub damping_ratio_min: f64,
    /// High edge of the target damping-ratio band.
    #[param(
        default = 0.4,
        unit = "-",
        range = "(0, 100]",
        source = "assumed: ride-comfort range 0.2-0.4"
    )]
    pub damping_ratio_max: f64,
    /// Slowest stroke velocity the orifice must damp.
    #[param(
        default = 0.05,
        unit = "m/s",
        range = "(0, 100]",
        source = "assumed: slow floor undulation"
    )]
    pub stroke_velocity_min_m_s: f64,
    /// Fastest stroke velocity the orifice must damp.
    #[param(
        default = 2.0,
        unit = "m/s",
        range = "(0, 100]",
        source = "assumed: ≈ π·h·v/L = 2.04 m/s of the thesis bump at 1.3 m/s"
    )]
    pub stroke_velocity_max_m_s: f64,
}

/// Inputs of the rating checks not held elsewhere.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct CheckInputs {
    /// Strut peak pressure the thesis expects (9.17 bar), thesis-method valve check.
    #[param(
        default = 9.17e5,
        unit = "Pa",
        range = "[0, 1e9]",
        source = "thesis §7.2.3"
    )]
    pub thesis_peak_pressure_gauge_pa: f64,
}

/// Everything the design calculations read.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct DesignInputs {
    /// Vehicle and wheels.
    #[param(group, key = "")]
    pub vehicle: VehicleInputs,
    /// Gearbox.
    #[param(group, key = "drive.gearbox")]
    pub gearbox: GearboxInputs,
    /// Motor and controller ratings.
    #[param(group, key = "")]
    pub motor: MotorInputs,
    /// Hydraulic coupling.
    #[param(group, key = "design.hydraulic")]
    pub hydraulic: HydraulicInputs,
    /// Bearings.
    #[param(group, key = "")]
    pub bearings: BearingInputs,
    /// Stepper.
    #[param(group, key = "design.stepper")]
    pub stepper: StepperInputs,
    /// Divider.
    #[param(group, key = "design.divider")]
    pub divider: DividerInputs,
    /// Orifice sizing.
    #[param(group, key = "design.orifice")]
    pub orifice: OrificeInputs,
    /// Check inputs.
    #[param(group, key = "design.checks")]
    pub checks: CheckInputs,
    /// The duty cycle (the diagonal segment: `design.drive.diagonal_constant_duration_s`).
    #[param(group, key = "design.duty")]
    pub duty: DutyInputs,
    /// The unit's model parameters: the values the design tools share with the twin
    /// (masses, geometry, wheel, gearbox, motor voltage, pot travel) and the strut, plunger,
    /// stepper and valves.
    #[param(skip, default = UnitParams::THESIS)]
    pub unit: UnitParams,
    /// Floor deviation the suspension must absorb (a design target, not a property of the unit).
    #[param(
        default = 0.01,
        key = "design.deviation_to_absorb_m",
        renamed_from = "unit.deviation_to_absorb_m",
        unit = "m",
        range = "(0, 1]",
        source = "thesis §2.4 obj. 3"
    )]
    pub deviation_to_absorb_m: f64,
}

impl DesignInputs {
    /// These design parameters for `unit`: the calculations read the values they share
    /// with the twin (masses, geometry, gearbox, motor voltage, pot travel) from `unit`
    /// itself ([`DesignInputs::unit`]), so each quantity has one truth.
    pub fn with_unit(mut self, unit: &UnitParams) -> Self {
        self.unit = *unit;
        self
    }
}

/// `value` must satisfy `ok`; otherwise an error naming `key` (a typed key,
/// `DesignInputs::KEYS…`, or an option's name) and `allowed`.
pub(crate) fn require(
    ok: bool,
    key: impl core::fmt::Display,
    value: f64,
    allowed: &'static str,
) -> Result<(), DesignError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(DesignError::Invalid {
            key: key.to_string(),
            value,
            allowed,
        })
    }
}

pub(crate) fn positive(key: impl core::fmt::Display, v: f64) -> Result<(), DesignError> {
    require(v > 0.0, key, v, "> 0")
}

impl DesignInputs {
    /// Check every input against its declared range — the design tools' own and the unit's.
    /// The rules between values are the calculations' own.
    pub fn validate(&self) -> Result<(), DesignError> {
        sdu_params::check_ranges(self).map_err(declared)?;
        sdu_params::check_ranges(&self.unit).map_err(declared)?;
        // The controller's limits (Config::design_inputs copies them).
        require(
            self.vehicle.yaw_rate_rad_s >= 0.0,
            "control.limits.max_yaw_rate_rad_s",
            self.vehicle.yaw_rate_rad_s,
            ">= 0 (the controller's yaw-rate limit)",
        )?;
        positive(
            "control.limits.yaw_accel_rad_s2",
            self.vehicle.yaw_accel_rad_s2,
        )?;
        Ok(())
    }
}

/// A declared-range violation as a design error (the key is the full configuration key:
/// the design and unit trees sit at the root of the configuration).
fn declared(e: sdu_params::RangeError) -> DesignError {
    DesignError::OutOfRange {
        key: e.key.to_string(),
        value: e.value,
        unit: e.leaf.unit,
        allowed: e.leaf.allowed().to_string(),
    }
}
