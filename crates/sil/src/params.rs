//! The SIL's own parameters, declared once: the world around the controller (`sil.*`:
//! navigation command period, the PLC's analogue input, sensor noise, the VEC200 motor
//! controllers) and the twin's sensor hardware as it is (`plant.*`).
//!
//! Why `plant.*`: the controller's calibration (`control.pot.*`, `control.accel.*`,
//! `control.hall.*`, `control.plunger.monitor_period_steps`) is what it *believes* about its
//! sensors; `plant.*` and the hardware keys of the unit (`pot.*`) are what the sensors *are*.
//! They agree by default, and a miscalibration is a difference between the two, which
//! the SIL then shows (a pot gain error moves the levelled ride height, a wrong hall count
//! the odometry).
//!
//! [`crate::SilSetup::from_params`] builds a run's setup from these, the unit's parameters and the
//! controller's; nothing else in SDU maps them.

use sdu_params::Params;

use crate::vec200::Vec200Params;

/// The PLC's analogue input (`sil.adc.*`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct AdcParams {
    /// PLC analogue input resolution over 0 ..= design.divider.plc_input_max_v; 0 = ideal (no quantisation).
    #[param(
        default = 12,
        unit = "bit",
        range = "[0, 24]",
        source = "assumed: issue 6, S7-1200 SM 1231 class"
    )]
    pub bits: u32,
}

/// Noise of one analogue sensor (the values are each sensor's: `SilParams`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
#[param(defaults_per_use)]
pub struct NoiseParams {
    /// Output noise, standard deviation.
    #[param(
        unit = "V",
        range = "[0, 1]",
        source = "assumed: pot ≈ 1 LSB of the 12-bit input; accelerometer: typical analogue MEMS sensor, 1 kHz band (≈ 0.1 m/s² at ±5 g)"
    )]
    pub noise_v: f64,
}

/// The world around the controller in a SIL run (`sil.*`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct SilParams {
    /// Navigation twist command period, rounded to whole ticks (at least one controller tick, below control.command_timeout_s).
    #[param(
        default = 0.05,
        unit = "s",
        range = "[0.001, 1]",
        source = "assumed: 20 Hz navigation"
    )]
    pub command_period_s: f64,
    /// Plunger position at power-up from the open end (on the travel).
    #[param(
        default = 40,
        unit = "steps",
        range = "[0, 100000]",
        source = "assumed: unknown, homing must find the end"
    )]
    pub plunger_start_steps: i64,
    /// The PLC's analogue input.
    #[param(group)]
    pub adc: AdcParams,
    /// Stroke pot noise.
    #[param(group, default = NoiseParams { noise_v: 0.002 })]
    pub pot: NoiseParams,
    /// Accelerometer noise.
    #[param(group, default = NoiseParams { noise_v: 0.01 })]
    pub accel: NoiseParams,
    /// The VEC200 motor controllers.
    #[param(group)]
    pub vec200: Vec200Params,
}

/// The stroke pot's electrical zero as built.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct PlantPot {
    /// Pot output at zero stroke (fully extended); its gain is pot.full_scale_v / pot.travel_m.
    #[param(
        default = 0.0,
        unit = "V",
        range = "[0, 10]",
        source = "assumed: as the controller's calibration (control.pot.zero_stroke_v)"
    )]
    pub zero_stroke_v: f64,
}

/// The body accelerometer as built.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct PlantAccel {
    /// Accelerometer output at 0 m/s².
    #[param(
        default = 5.0,
        unit = "V",
        range = "[0, 24]",
        source = "assumed: as the controller's calibration (control.accel.zero_v)"
    )]
    pub zero_v: f64,
    /// Accelerometer sensitivity.
    #[param(
        default = 0.1019367991845056,
        unit = "V/(m/s²)",
        range = "[1e-6, 100]",
        source = "assumed: as the controller's calibration (control.accel.sensitivity_v_per_m_s2)"
    )]
    pub sensitivity_v_per_m_s2: f64,
}

/// The motor's hall sensors as built.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct PlantHall {
    /// Hall edges per motor revolution.
    #[param(
        default = 24.0,
        integer,
        unit = "-",
        range = "[1, 10000]",
        source = "assumed: as the controller's calibration (control.hall.edges_per_motor_rev)"
    )]
    pub edges_per_motor_rev: f64,
}

/// The stepper driver's phase-origin monitor as built.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct PlantStepper {
    /// Full steps per phase-origin monitor pulse (thesis App. O; 0: the driver has no monitor output).
    #[param(
        default = 4,
        unit = "steps",
        range = "[0, 10000]",
        source = "assumed: as the controller's calibration (control.plunger.monitor_period_steps), 2-phase full step"
    )]
    pub monitor_period_steps: u32,
}

/// The twin's sensor hardware as it is (`plant.*`), apart from the controller's belief.
#[derive(Clone, Copy, Debug, Default, PartialEq, Params, serde::Serialize, serde::Deserialize)]
pub struct PlantParams {
    /// Stroke pot.
    #[param(group)]
    pub pot: PlantPot,
    /// Body accelerometer.
    #[param(group)]
    pub accel: PlantAccel,
    /// Hall sensors.
    #[param(group)]
    pub hall: PlantHall,
    /// Stepper driver.
    #[param(group)]
    pub stepper: PlantStepper,
}
