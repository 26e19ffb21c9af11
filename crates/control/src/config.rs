//! The controller's own parameters (the `control.*` keys), declared once, and the vehicle
//! parameters built from them and from the values the controller takes from the hardware.
//!
//! Why two kinds of input: most of what the controller needs is its own (rates, filter
//! constants, gains, thresholds, its calibration of the pot) and is declared here and in
//! the parameter structs of its modules, each field with its unit, range and source
//! (`sdu-params`). What it shares with the unit's hardware — geometry, the gearbox ratio,
//! the orifice and oil of its inverse strut model, the plunger's screw and stepper, the
//! speed limit, the levelling target — has one truth, the unit's own parameters, and comes
//! in as [`PlantValues`] (filled by whoever holds the unit's parameters: `sdu-config`).
//!
//! [`crate::VehicleParams::from_control`] builds the runtime parameters (four identical
//! units, each [`crate::UnitParams::from_control`]) without allocation, so a target with its
//! parameters in flash can do the same.

use sdu_params::{Choice, Params};

use crate::conditioning::{AccelParams, HallParams, PotParams};
use crate::damping::{
    Add, ContinuousSkyhook, DampingLaw, Groundhook, LimitedRelativeDisplacement, ModifiedSkyhook,
    OnOffSkyhook, PacingParams, Passive, PlungerParams, ShAdd,
};
use crate::drive::{TwistLimits, WheelDriveParams};
use crate::fault::BlinkParams;
use crate::levelling::LevellingParams;
pub use crate::plant_values::PlantValues;
use crate::rates::Rates;

/// The PLC's 0–10 V throttle output reaches the VEC200's 0–5 V input through a ½ divider
/// (thesis §7.3.1): the controller's full scale is this × the VEC200's full-throttle input.
pub const THROTTLE_DIVIDER: f64 = 2.0;

/// The semi-active damping laws of SPEC §4.3 by name (`control.damping.law`), in the order
/// of [`DampingLaw::ALL_DEFAULTS`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Choice)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum LawName {
    /// Fixed orifice opening (thesis §3.2.5 passive reference).
    Passive,
    /// Limited relative displacement (eq. 3.7).
    LimitedRelativeDisplacement,
    /// On-off skyhook (eq. 3.8), the thesis's choice for industrial use.
    #[default]
    OnOffSkyhook,
    /// Continuous skyhook (eq. 3.12).
    ContinuousSkyhook,
    /// Modified skyhook.
    ModifiedSkyhook,
    /// Groundhook.
    Groundhook,
    /// Acceleration-driven damper (Savaresi et al.).
    Add,
    /// Skyhook-ADD mix with a crossover frequency (Savaresi & Spelta 2007).
    ShAdd,
}

/// The damping law of every unit and its coefficients (`control.damping.*`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DampingConfig {
    /// Semi-active damping law of every unit.
    #[param(
        default = LawName::OnOffSkyhook,
        choice,
        source = "thesis §3.2.5 (on-off skyhook chosen for industrial use)"
    )]
    pub law: LawName,
    /// Fail-safe orifice opening, fraction of the full area (at least plunger.min_area_fraction).
    #[param(
        default = 1.0,
        unit = "-",
        range = "(0, 1]",
        source = "assumed: full open is the softest setting"
    )]
    pub fail_safe_opening: f64,
    /// Orifice opening of the passive law (at least plunger.min_area_fraction).
    #[param(
        default = 1.0,
        unit = "-",
        range = "(0, 1]",
        source = "thesis Table 4.7 (full 5 mm orifice)"
    )]
    pub passive_opening: f64,
    /// High damping state B_max of the on-off laws, at the wheel.
    #[param(
        default = 10000.0,
        unit = "N·s/m",
        range = "[0, 1e7]",
        source = "assumed: ≈ critical for 94.7 kN/m and 250 kg"
    )]
    pub high_n_s_per_m: f64,
    /// Low damping state B_min (continuous skyhook: its lowest coefficient).
    #[param(
        default = 0.0,
        unit = "N·s/m",
        range = "[0, 1e7]",
        source = "thesis eq. 3.7, 3.8 (as close to zero as possible)"
    )]
    pub low_n_s_per_m: f64,
    /// Set value alpha of limited relative displacement (eq. 3.7).
    #[param(
        default = 0.005,
        unit = "m",
        range = "[0, 0.1]",
        source = "assumed: half the 10 mm deviation (thesis §2.4 obj. 3)"
    )]
    pub threshold_m: f64,
    /// Skyhook gain B_sky of continuous skyhook (eq. 3.12).
    #[param(
        default = 5000.0,
        unit = "N·s/m",
        range = "[0, 1e7]",
        source = "assumed: zeta ≈ 0.5 of the body mode"
    )]
    pub sky_n_s_per_m: f64,
    /// Highest coefficient of continuous skyhook.
    #[param(
        default = 20000.0,
        unit = "N·s/m",
        range = "[0, 1e7]",
        source = "assumed: 2x the on-off high state"
    )]
    pub max_n_s_per_m: f64,
    /// SH-ADD crossover frequency.
    #[param(
        default = 3.1,
        unit = "Hz",
        range = "[0.01, 1000]",
        source = "assumed: body mode (Savaresi & Spelta 2007)"
    )]
    pub crossover_hz: f64,
    /// The plunger's rest band and dwell (`crate::damping::Pacer`).
    #[param(group, key = "")]
    pub pacing: PacingParams,
}

impl DampingConfig {
    /// The law `law` with these coefficients (whatever [`Self::law`] names).
    pub const fn law_named(&self, law: LawName) -> DampingLaw {
        DampingConfig { law, ..*self }.damping_law()
    }

    /// The law [`Self::law`] names, with its coefficients.
    pub const fn damping_law(&self) -> DampingLaw {
        let (high_n_s_per_m, low_n_s_per_m) = (self.high_n_s_per_m, self.low_n_s_per_m);
        match self.law {
            LawName::Passive => DampingLaw::Passive(Passive {
                opening: self.passive_opening,
            }),
            LawName::LimitedRelativeDisplacement => {
                DampingLaw::LimitedRelativeDisplacement(LimitedRelativeDisplacement {
                    threshold_m: self.threshold_m,
                    high_n_s_per_m,
                    low_n_s_per_m,
                })
            }
            LawName::OnOffSkyhook => DampingLaw::OnOffSkyhook(OnOffSkyhook {
                high_n_s_per_m,
                low_n_s_per_m,
            }),
            LawName::ContinuousSkyhook => DampingLaw::ContinuousSkyhook(ContinuousSkyhook {
                sky_n_s_per_m: self.sky_n_s_per_m,
                min_n_s_per_m: low_n_s_per_m,
                max_n_s_per_m: self.max_n_s_per_m,
            }),
            LawName::ModifiedSkyhook => DampingLaw::ModifiedSkyhook(ModifiedSkyhook {
                high_n_s_per_m,
                low_n_s_per_m,
            }),
            LawName::Groundhook => DampingLaw::Groundhook(Groundhook {
                high_n_s_per_m,
                low_n_s_per_m,
            }),
            LawName::Add => DampingLaw::Add(Add {
                high_n_s_per_m,
                low_n_s_per_m,
            }),
            LawName::ShAdd => DampingLaw::ShAdd(ShAdd {
                high_n_s_per_m,
                low_n_s_per_m,
                crossover_hz: self.crossover_hz,
            }),
        }
    }
}

/// The body accelerometer: whether it is fitted, and its calibration (`control.accel.*`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AccelConfig {
    /// The body accelerometer is fitted (every law except passive and limited relative displacement needs it).
    #[param(default = true, source = "assumed (SPEC §4.1: optional sensor)")]
    pub fitted: bool,
    /// Its calibration and plausibility window.
    #[param(group, key = "")]
    pub sensor: AccelParams,
}

/// Every parameter that is the controller's own (`control.*`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ControlParams {
    /// No valid command for this long: controlled stop.
    #[param(
        default = 0.5,
        unit = "s",
        range = "[0.001, 60]",
        source = "assumed (issue default; ros2_controllers reference timeout)"
    )]
    pub command_timeout_s: f64,
    /// Consecutive stepper-alarm samples before the StepperAlarm fault.
    #[param(default = 3, unit = "-", range = "[1, 65535]", source = "assumed")]
    pub stepper_alarm_samples: u16,
    /// Loop rates.
    #[param(group)]
    pub rates: Rates,
    /// Stroke pot conditioning and calibration.
    #[param(group)]
    pub pot: PotParams,
    /// Body accelerometer.
    #[param(group)]
    pub accel: AccelConfig,
    /// Hall speed measurement.
    #[param(group)]
    pub hall: HallParams,
    /// Damping law.
    #[param(group)]
    pub damping: DampingConfig,
    /// Plunger homing, ramps and monitor.
    #[param(group)]
    pub plunger: PlungerParams,
    /// Ride-height levelling.
    #[param(group)]
    pub levelling: LevellingParams,
    /// Wheel speed control.
    #[param(group)]
    pub wheel: WheelDriveParams,
    /// VEC200 LED decoding.
    #[param(group)]
    pub blink: BlinkParams,
    /// Twist limits.
    #[param(group)]
    pub limits: TwistLimits,
}

#[cfg(test)]
mod tests {
    use super::*;
    use sdu_params::Schema;

    #[test]
    fn the_hall_window_declaration_fits_the_estimators_buffer() {
        let (_, _, leaf) =
            sdu_params::lookup(ControlParams::FIELDS, "hall.window_periods").expect("declared");
        assert_eq!(leaf.range.max, crate::conditioning::HALL_WINDOW_MAX as f64);
    }

    #[test]
    fn law_names_follow_the_controllers_laws() {
        assert_eq!(LawName::NAMES.len(), DampingLaw::ALL_DEFAULTS.len());
        for (i, law) in DampingLaw::ALL_DEFAULTS.iter().enumerate() {
            let name = LawName::from_index(i).expect("index");
            let mut d = DampingConfig {
                law: name,
                ..DampingConfig::default()
            };
            d.high_n_s_per_m = 1.0;
            // The variant, whatever its coefficients.
            assert_eq!(
                core::mem::discriminant(&d.damping_law()),
                core::mem::discriminant(law)
            );
            // The config name is the controller's name with hyphens.
            let n = name.name();
            assert!(
                n.bytes()
                    .zip(law.name().bytes())
                    .all(|(a, b)| a == b || (a == b'-' && b == b'_'))
            );
            assert_eq!(n.len(), law.name().len());
        }
    }
}
