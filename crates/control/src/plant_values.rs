//! What the controller takes from the unit's hardware ([`PlantValues`]), in a module of its
//! own: the parameter structs of the controller's modules default their hardware fields to
//! it, and the controller's parameters ([`crate::config`]) and the built vehicle parameters
//! are made from it, so it depends on none of them.

use sdu_params::Params;

use crate::damping::OrificeParams;
use crate::drive::MecanumGeometry;

/// The values the controller takes from the unit's hardware: one truth, the unit's own
/// parameters (in SDU: the `unit.*`, `vehicle.*`, `drive.*`, `strut.oleo.*`, `oil.*`,
/// `plunger.*`, `stepper.*` keys). The ranges declared here are what the controller's
/// models need of the hardware; [`crate::VehicleParams::validate`] holds a built parameter set to
/// them, and the unit's own declarations of the same quantities are equal (a test in
/// `sdu-config` walks both).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PlantValues {
    /// Mecanum geometry.
    #[param(group, key = "")]
    pub geometry: MecanumGeometry,
    /// Top speed of the vehicle.
    #[param(
        default = 1.3,
        unit = "m/s",
        range = "(0, 10]",
        source = "thesis Table 5.1"
    )]
    pub max_speed_m_s: f64,
    /// Time from rest to top speed (the acceleration limit is their ratio).
    #[param(
        default = 2.0,
        unit = "s",
        range = "(0, 600]",
        source = "thesis Table 5.1"
    )]
    pub accel_time_s: f64,
    /// Gearbox ratio, motor turns per wheel turn.
    #[param(
        default = 20.0,
        unit = "-",
        range = "[0.01, 1000]",
        source = "thesis App. R"
    )]
    pub gear_ratio: f64,
    /// VEC200 throttle input at full throttle (the PLC's 0–10 V through the ½ divider).
    #[param(
        default = 5.0,
        unit = "V",
        range = "[0.05, 5]",
        source = "thesis §7.3.1, App. Q"
    )]
    pub throttle_max_v: f64,
    /// Strut stroke per wheel travel.
    #[param(
        default = 1.0,
        unit = "-",
        range = "[0.1, 10]",
        source = "thesis §3.2.2; assumed"
    )]
    pub motion_ratio: f64,
    /// Stroke at static load, the levelling target.
    #[param(
        default = 0.025,
        unit = "m",
        range = "(0, 0.2]",
        source = "assumed: mid travel"
    )]
    pub static_stroke_m: f64,
    /// Orifice and oil of the inverse strut model.
    #[param(group, key = "")]
    pub orifice: OrificeParams,
    /// Lead-screw lead.
    #[param(
        default = 0.002,
        unit = "m/rev",
        range = "[1e-5, 0.1]",
        source = "thesis App. M"
    )]
    pub lead_m: f64,
    /// Stepper full steps per revolution.
    #[param(
        default = 200,
        unit = "steps/rev",
        range = "[1, 100000]",
        source = "thesis App. N"
    )]
    pub steps_per_rev: u32,
    /// Plunger travel.
    #[param(
        default = 0.0025,
        unit = "m",
        range = "[1e-5, 0.1]",
        source = "SPEC §1; law assumed"
    )]
    pub travel_m: f64,
    /// Highest step rate of the pulse generator.
    #[param(
        default = 2000.0,
        unit = "steps/s",
        range = "[1, 1e6]",
        source = "assumed"
    )]
    pub max_rate_steps_per_s: f64,
    /// Step-rate ramp.
    #[param(
        default = 20_000.0,
        unit = "steps/s²",
        range = "(0, 1e8]",
        source = "assumed"
    )]
    pub accel_steps_per_s2: f64,
}
