//! What a run is made of apart from its floor and script: the twin, the controller, the
//! sensors and motor controllers as built, the world's settings ([`SilSetup`]), and how a
//! run's setup follows from the parameters ([`SilSetup::from_params`]).

use sdu_model::UnitParams;
use sdu_sim::vehicle::{VehicleSimOptions, VehicleTwinParams};

use crate::params::{PlantAccel, PlantHall, PlantParams, PlantPot, PlantStepper, SilParams};
use crate::sensors::{Adc, SensorSpec};
use crate::vec200::Vec200Params;

/// Everything a run is made of, apart from its floor and script.
#[derive(Clone, Debug)]
pub struct SilSetup {
    /// The twin (its `unit` is the model's unit).
    pub twin: VehicleTwinParams,
    /// The controller.
    pub control: sdu_control::vehicle::VehicleParams,
    /// Sensor imperfections.
    pub sensors: SensorSpec,
    /// The motor controllers.
    pub vec200: Vec200Params,
    /// Noise seed of the run.
    pub seed: u64,
    /// Period of the twist commands from the navigation \[s\]: 0.05 (20 Hz). Assumed.
    pub command_period_s: f64,
    /// Plunger position at power-up \[steps from the open end\]: 40. Assumed (unknown;
    /// homing must find the end).
    pub plunger_start_steps: i64,
    /// Integrator settings of the twin.
    pub sim: VehicleSimOptions,
    /// The sensors as built (the controller's calibration is its belief about them).
    pub plant: PlantParams,
}

impl SilSetup {
    /// A setup for a twin and a controller, with default sensors and VEC200s.
    /// The sensors are built as the controller believes them to be (`plant` = its
    /// calibration).
    pub fn new(twin: VehicleTwinParams, control: sdu_control::vehicle::VehicleParams) -> Self {
        let u = &control.units[0];
        let accel = u
            .accel
            .unwrap_or(sdu_control::conditioning::AccelParams::THESIS);
        let plant = PlantParams {
            pot: PlantPot {
                zero_stroke_v: u.pot.zero_stroke_v,
            },
            accel: PlantAccel {
                zero_v: accel.zero_v,
                sensitivity_v_per_m_s2: accel.sensitivity_v_per_m_s2,
            },
            hall: PlantHall {
                edges_per_motor_rev: u.hall.edges_per_motor_rev,
            },
            stepper: PlantStepper {
                monitor_period_steps: u.plunger.monitor_period_steps,
            },
        };
        Self {
            plant,
            twin,
            control,
            sensors: SensorSpec::THESIS,
            vec200: Vec200Params::THESIS,
            seed: 1,
            command_period_s: 0.05,
            plunger_start_steps: 40,
            sim: VehicleSimOptions::default(),
        }
    }
}

impl SilSetup {
    /// The thesis unit's setup of a run with noise seed `seed`, from the declared defaults
    /// ([`SilSetup::from_params`] of the `THESIS` constants): what the embedded
    /// configuration gives (`sdu_config::Config::sil_setup`, a test there).
    pub fn thesis(seed: u64) -> Self {
        Self::from_params(
            &UnitParams::THESIS,
            sdu_control::VehicleParams::THESIS,
            &SilParams::THESIS,
            &PlantParams::THESIS,
            sdu_design::inputs::DesignInputs::THESIS
                .divider
                .plc_input_max_v,
            seed,
        )
    }

    /// A run's setup: the twin from the unit's parameters, the controller as given, the
    /// sensors from the unit's hardware (`pot.*`) and `plant`, the world from `sil`.
    /// `adc_full_scale_v` is the PLC input span (the pot divider's design value); the
    /// VEC200's full-throttle torque is the HPM3000B's peak of the unit's motor table, or the
    /// controller's current limit (`drive.controller.torque_limit_n_m`) where lower.
    pub fn from_params(
        unit: &UnitParams,
        control: sdu_control::VehicleParams,
        sil: &SilParams,
        plant: &PlantParams,
        adc_full_scale_v: f64,
        seed: u64,
    ) -> Self {
        let twin = VehicleTwinParams::thesis_default(unit);
        let mut setup = SilSetup::new(twin, control);
        setup.sensors = SensorSpec {
            adc: (sil.adc.bits > 0).then_some(Adc {
                bits: sil.adc.bits,
                full_scale_v: adc_full_scale_v,
            }),
            pot_noise_v: sil.pot.noise_v,
            pot_linearity: unit.pot.linearity_pct / 100.0,
            accel_noise_v: sil.accel.noise_v,
        };
        setup.vec200 = Vec200Params {
            throttle_full_scale_v: control.units[0].wheel.throttle_full_scale_v,
            // The motor's peak, or less where the VEC200's current limit holds it lower.
            peak_torque_n_m: sdu_model::motor::HPM3000B_FULL_THROTTLE
                .iter()
                .map(|p| p.torque_n_m)
                .fold(0.0, f64::max)
                .min(unit.drive.controller_torque_limit_n_m),
            brake_low_n_m: sil
                .vec200
                .brake_low_n_m
                .min(unit.drive.controller_torque_limit_n_m),
            brake_high_n_m: sil
                .vec200
                .brake_high_n_m
                .min(unit.drive.controller_torque_limit_n_m),
            parking_brake_n_m: if unit.drive.parking_brake_fitted {
                unit.drive.parking_brake_torque_n_m
            } else {
                0.0
            },
            ..sil.vec200
        };
        setup.plant = *plant;
        setup.command_period_s = sil.command_period_s;
        setup.plunger_start_steps = sil.plunger_start_steps;
        setup.seed = seed;
        setup
    }
}
