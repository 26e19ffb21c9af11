//! Conversion of an effective [`Config`] into the typed parameters of `sdu-model`.

use crate::{Config, ConfigError};
use sdu_model::params::*;
use sdu_model::plunger::PlungerParams;

/// Build the model parameters. Every key used here exists in the schema (a unit test builds
/// the default), so `Missing` signals a bug rather than bad input.
pub fn to_model(c: &Config) -> Result<UnitParams, ConfigError> {
    let g = |k: &'static str| c.get(k);
    Ok(UnitParams {
        sprung_mass_kg: g("unit.sprung_mass_kg")?,
        unsprung_mass_kg: g("unit.unsprung_mass_kg")?,
        gravity_m_s2: g("unit.gravity_m_s2")?,
        motion_ratio: g("unit.motion_ratio")?,
        roller: RollerParams {
            contact_stiffness_n_per_m: g("unit.roller.contact_stiffness_n_per_m")?,
            contact_damping_n_s_per_m: g("unit.roller.contact_damping_n_s_per_m")?,
        },
        wheel: WheelParams {
            radius_m: g("unit.wheel_radius_m")?,
            inertia_kg_m2: g("unit.wheel_inertia_kg_m2")?,
            static_friction: g("unit.static_friction")?,
            rolling_friction: g("unit.rolling_friction")?,
        },
        atmosphere_abs_pa: g("atmosphere.pressure_abs_pa")?,
        oil: OilParams {
            density_kg_m3: g("oil.density_kg_m3")?,
            kinematic_viscosity_m2_s: g("oil.kinematic_viscosity_m2_s")?,
        },
        bump: BumpParams {
            height_m: g("road.bump.height_m")?,
            length_m: g("road.bump.length_m")?,
        },
        coilover: LinearStrutParams {
            stiffness_n_per_m: g("strut.coilover.stiffness_n_per_m")?,
            damping_n_s_per_m: g("strut.coilover.damping_n_s_per_m")?,
        },
        airspring: AirspringParams {
            stiffness_n_per_m: g("strut.airspring.stiffness_n_per_m")?,
            damping_n_s_per_m: g("strut.airspring.damping_n_s_per_m")?,
            design_height_m: g("strut.airspring.design_height_m")?,
            polytropic_exponent: g("strut.airspring.polytropic_exponent")?,
        },
        servo: ServoParams {
            spring_stiffness_n_per_m: g("strut.servo.spring_stiffness_n_per_m")?,
            motor_damping_n_m_s_per_rad: g("strut.servo.motor_damping_n_m_s_per_rad")?,
            motor_inertia_kg_m2: g("strut.servo.motor_inertia_kg_m2")?,
            armature_inductance_h: g("strut.servo.armature_inductance_h")?,
            armature_resistance_ohm: g("strut.servo.armature_resistance_ohm")?,
            torque_constant_n_m_per_a: g("strut.servo.torque_constant_n_m_per_a")?,
            back_emf_v_s_per_rad: g("strut.servo.back_emf_v_s_per_rad")?,
            amplifier_gain: g("strut.servo.amplifier_gain")?,
            current_limit_a: g("strut.servo.current_limit_a")?,
            plc_voltage_limit_v: g("strut.servo.plc_voltage_limit_v")?,
            pot_gain_v_per_m: g("strut.servo.pot_gain_v_per_m")?,
            pinion_radius_m: g("strut.servo.pinion_radius_m")?,
            kp: g("strut.servo.kp")?,
            ki: g("strut.servo.ki")?,
            kd: g("strut.servo.kd")?,
            derivative_filter_time_s: g("strut.servo.derivative_filter_time_s")?,
        },
        hydropneumatic: HydroParams {
            bladder_stiffness_n_per_m: g("strut.hydropneumatic.bladder_stiffness_n_per_m")?,
            cylinder_radius_m: g("strut.hydropneumatic.cylinder_radius_m")?,
            bladder_cylinder_radius_m: g("strut.hydropneumatic.bladder_cylinder_radius_m")?,
            reservoir_radius_m: g("strut.hydropneumatic.reservoir_radius_m")?,
            pipe1_length_m: g("strut.hydropneumatic.pipe1_length_m")?,
            pipe2_length_m: g("strut.hydropneumatic.pipe2_length_m")?,
            pipe1_radius_m: g("strut.hydropneumatic.pipe1_radius_m")?,
            pipe2_radius_m: g("strut.hydropneumatic.pipe2_radius_m")?,
            throttle_resistance: g("strut.hydropneumatic.throttle_resistance")?,
            polytropic_exponent: g("strut.hydropneumatic.polytropic_exponent")?,
        },
        oleo: OleoParams {
            outer_radius_m: g("strut.oleo.outer_radius_m")?,
            inner_radius_m: g("strut.oleo.inner_radius_m")?,
            gas_column_m: g("strut.oleo.gas_column_m")?,
            orifice_radius_m: g("strut.oleo.orifice_radius_m")?,
            orifice_length_m: g("strut.oleo.orifice_length_m")?,
            flow_type_coefficient: g("strut.oleo.flow_type_coefficient")?,
            discharge_coefficient: g("strut.oleo.discharge_coefficient")?,
            polytropic_exponent: g("strut.oleo.polytropic_exponent")?,
            seal_friction_n: g("strut.oleo.seal_friction_n")?,
            friction_smoothing_velocity_m_s: g("strut.oleo.friction_smoothing_velocity_m_s")?,
            stroke_max_m: g("strut.oleo.stroke_max_m")?,
            static_stroke_m: g("strut.oleo.static_stroke_m")?,
            end_stop_stiffness_n_per_m: g("strut.oleo.end_stop_stiffness_n_per_m")?,
            end_stop_damping_n_s_per_m: g("strut.oleo.end_stop_damping_n_s_per_m")?,
            vapour_pressure_abs_pa: g("strut.oleo.vapour_pressure_abs_pa")?,
            orifice_opening: g("strut.oleo.orifice_opening")?,
            thesis_linearisation_point_m: g("strut.oleo.thesis_linearisation_point_m")?,
            thesis_fit_velocity_max_m_s: g("strut.oleo.thesis_fit_velocity_max_m_s")?,
            // Integer kind and range 2..1e6 are enforced by the schema.
            thesis_fit_samples: g("strut.oleo.thesis_fit_samples")? as usize,
        },
        vehicle: VehicleParams {
            mass_kg: g("vehicle.mass_kg")?,
            max_speed_m_s: g("vehicle.max_speed_m_s")?,
            accel_time_s: g("vehicle.accel_time_s")?,
            wheelbase_m: g("vehicle.wheelbase_m")?,
            track_m: g("vehicle.track_m")?,
            cg_height_m: g("vehicle.cg_height_m")?,
            cg_offset_x_m: g("vehicle.cg_offset_x_m")?,
            cg_offset_y_m: g("vehicle.cg_offset_y_m")?,
            body_length_m: g("vehicle.body_length_m")?,
            body_width_m: g("vehicle.body_width_m")?,
            body_height_m: g("vehicle.body_height_m")?,
            slip_reference_velocity_m_s: g("vehicle.slip_reference_velocity_m_s")?,
            rolling_smoothing_velocity_m_s: g("vehicle.rolling_smoothing_velocity_m_s")?,
            slip_utilisation: g("vehicle.slip_utilisation")?,
        },
        drive: DrivetrainParams {
            motor_voltage_v: g("drive.motor.voltage_v")?,
            motor_rotor_inertia_kg_m2: g("drive.motor.rotor_inertia_kg_m2")?,
            gearbox_ratio: g("drive.gearbox.ratio")?,
            gearbox_efficiency: g("drive.gearbox.efficiency")?,
            gearbox_inertia_kg_m2: g("drive.gearbox.inertia_kg_m2")?,
            gearbox_blend_speed_rad_s: g("drive.gearbox.blend_speed_rad_s")?,
        },
        plunger: PlungerParams {
            lead_m: g("plunger.lead_m")?,
            screw_major_diameter_m: g("plunger.screw_major_diameter_m")?,
            screw_friction: g("plunger.screw_friction")?,
            travel_m: g("plunger.travel_m")?,
            min_area_fraction: g("plunger.min_area_fraction")?,
            steps_per_rev: g("stepper.steps_per_rev")?,
            holding_torque_n_m: g("stepper.holding_torque_n_m")?,
            max_rate_steps_per_s: g("stepper.max_rate_steps_per_s")?,
            accel_steps_per_s2: g("stepper.accel_steps_per_s2")?,
            pull_out_zero_rate_steps_per_s: g("stepper.pull_out_zero_rate_steps_per_s")?,
            inertia_kg_m2: g("stepper.inertia_kg_m2")?,
            plunger_mass_kg: g("plunger.mass_kg")?,
            motor_mass_kg: g("stepper.mass_kg")?,
            head_diameter_m: g("plunger.head_diameter_m")?,
            drag_coefficient: g("plunger.drag_coefficient")?,
            rod_diameter_m: g("plunger.rod_diameter_m")?,
        },
        pneumatics: PneumaticsParams {
            valve_nominal_flow_l_min: g("valve.nominal_flow_l_min")?,
            valve_critical_ratio: g("valve.critical_pressure_ratio")?,
            valve_on_delay_s: g("valve.on_delay_s")?,
            valve_off_delay_s: g("valve.off_delay_s")?,
            valve_max_pressure_gauge_pa: g("valve.max_pressure_gauge_pa")?,
            reservoir_pressure_gauge_pa: g("reservoir.pressure_gauge_pa")?,
            reservoir_volume_m3: g("reservoir.volume_m3")?,
            temperature_k: g("atmosphere.temperature_k")?,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_converts() {
        let c = Config::thesis_default().expect("default");
        let p = to_model(&c).expect("all keys present");
        assert_eq!(p.oleo.inner_radius_m, 0.035);
        assert_eq!(p.oleo.thesis_fit_samples, 1001);
        assert_eq!(p.servo.kd, 500.0);
    }
}
