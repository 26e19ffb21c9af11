//! Parameters of the full-vehicle twin, with the thesis defaults.
//!
//! [`VehicleTwinParams`] holds [`sdu_model::UnitParams`] as it is: masses, gravity, roller
//! contact, struts and motion ratio, and its `vehicle`, `wheel` and `drive` parts, each a
//! configuration key (`vehicle.*`, `unit.wheel_*`, `drive.*`; defaults declared on the
//! fields, listed in `docs/vehicle.md`); [`MecanumParams`] and [`DriveParams`] are views of
//! it. Only the motor's full-throttle table is fixed: [`MotorCurve::hpm3000b`] (the same
//! rows as `configs/design/hpm3000b.toml`).

use super::VehicleError;
use sdu_model::UnitParams;
use sdu_model::motor::{Gearbox, MotorCurve};
use sdu_params::Key;

/// Mecanum wheel–floor contact: friction limit, rolling resistance and their smoothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MecanumParams {
    /// Friction limit μ of the roller force along its axis [-]: 0.7, `unit.static_friction`
    /// (thesis App. I; Table 5.1's 0.07 is a typo).
    pub static_friction: f64,
    /// Rolling-resistance coefficient [-]: 0.06, `unit.rolling_friction` (Table 5.1, App. I).
    pub rolling_friction: f64,
    /// Slip velocity along the roller axis at which the traction reaches tanh(1) = 76 % of μ·N
    /// [m/s]: 0.02, `vehicle.slip_reference_velocity_m_s`, assumed (a stiff polyurethane
    /// roller: 96 % of μ·N at 4 cm/s).
    pub slip_reference_velocity_m_s: f64,
    /// Speed over which the rolling resistance builds up from zero at rest [m/s]: 0.01,
    /// `vehicle.rolling_smoothing_velocity_m_s`, assumed (`F = Crr·N·v/√(v² + v₀²)`, 98 % of
    /// Crr·N at 5 cm/s).
    pub rolling_smoothing_velocity_m_s: f64,
    /// Traction utilisation |F|/(μ·N) from which a wheel is reported as slipping [-]: 0.95,
    /// `vehicle.slip_utilisation`, assumed.
    pub slip_utilisation: f64,
}

/// Drive train of one unit: motor, gearbox, spinning inertia, battery.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriveParams {
    /// Full-throttle motor curve (HPM3000B, thesis App. Q; fixed, not a configuration key).
    pub motor: MotorCurve,
    /// Gearbox (1:20, η = 0.82, thesis App. R; blended over 0.1 rad/s, assumed):
    /// `drive.gearbox.ratio`, `drive.gearbox.efficiency`, `drive.gearbox.blend_speed_rad_s`.
    pub gearbox: Gearbox,
    /// Motor rotor inertia [kg·m²]: 1.0e-3, `drive.motor.rotor_inertia_kg_m2`, assumed (App. Q
    /// gives none; typical of a 3 kW BLDC motor).
    pub rotor_inertia_kg_m2: f64,
    /// Gearbox inertia at its input [kg·m²]: 1.07e-4, `drive.gearbox.inertia_kg_m2`, thesis
    /// App. R Table R.2.
    pub gearbox_inertia_kg_m2: f64,
    /// Wheel (hub + rollers) spin inertia [kg·m²]: 0.02, `unit.wheel_inertia_kg_m2`, assumed
    /// (≈ 4.4 kg disc of r = 0.095 m).
    pub wheel_inertia_kg_m2: f64,
    /// Battery bus voltage \[V\]: 48, `drive.motor.voltage_v` (App. Q).
    pub bus_voltage_v: f64,
}

impl DriveParams {
    /// Spin inertia at the wheel [kg·m²]: `J_wheel + i²·(J_rotor + J_gearbox)` (the rotor and
    /// gearbox reflected through the ratio without loss, assumed).
    pub fn wheel_spin_inertia_kg_m2(&self) -> f64 {
        let i = self.gearbox.ratio;
        self.wheel_inertia_kg_m2 + i * i * (self.rotor_inertia_kg_m2 + self.gearbox_inertia_kg_m2)
    }
}

/// Everything the full-vehicle twin needs: the unit's parameters as they are (its
/// `vehicle`, `wheel` and `drive` parts, the masses, gravity, roller contact, struts and
/// motion ratio, each declared once in `sdu-model` with its range) and the motor's table.
/// The unit's `sprung_mass_kg` is not used: each corner's sprung load follows from the
/// vehicle mass and the CG position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VehicleTwinParams {
    /// The unit and the vehicle around it.
    pub unit: UnitParams,
    /// Full-throttle motor curve (HPM3000B, thesis App. Q; fixed, not a configuration key).
    pub motor: MotorCurve,
}

impl VehicleTwinParams {
    /// The vehicle around the unit `unit`, the motor table from [`MotorCurve::hpm3000b`].
    /// With the embedded configuration this is the thesis vehicle.
    pub fn thesis_default(unit: &UnitParams) -> Self {
        Self {
            unit: *unit,
            motor: MotorCurve::hpm3000b(),
        }
    }

    /// The wheel–floor contact, from the unit's `wheel` and `vehicle` parts.
    pub fn mecanum(&self) -> MecanumParams {
        let (v, w) = (&self.unit.vehicle, &self.unit.wheel);
        MecanumParams {
            static_friction: w.static_friction,
            rolling_friction: w.rolling_friction,
            slip_reference_velocity_m_s: v.slip_reference_velocity_m_s,
            rolling_smoothing_velocity_m_s: v.rolling_smoothing_velocity_m_s,
            slip_utilisation: v.slip_utilisation,
        }
    }

    /// The drive train, from the unit's `drive` and `wheel` parts and the motor table.
    pub fn drive(&self) -> DriveParams {
        let (d, w) = (&self.unit.drive, &self.unit.wheel);
        DriveParams {
            motor: self.motor,
            gearbox: Gearbox {
                ratio: d.gearbox_ratio,
                efficiency: d.gearbox_efficiency,
                blend_speed_rad_s: d.gearbox_blend_speed_rad_s,
            },
            rotor_inertia_kg_m2: d.motor_rotor_inertia_kg_m2,
            gearbox_inertia_kg_m2: d.gearbox_inertia_kg_m2,
            wheel_inertia_kg_m2: w.inertia_kg_m2,
            bus_voltage_v: d.motor_voltage_v,
        }
    }

    /// Sprung (body) mass: the vehicle mass less the four unsprung masses \[kg\].
    pub fn body_mass_kg(&self) -> f64 {
        self.unit.vehicle.mass_kg - 4.0 * self.unit.unsprung_mass_kg
    }

    /// Check every value: each within its declared range (the declarations of
    /// [`UnitParams`], the ranges the configuration applies), then the rules between them
    /// that the twin needs; the first bad one is named.
    pub fn validate(&self) -> Result<(), VehicleError> {
        let u = &self.unit;
        sdu_params::check_ranges(u).map_err(|e| VehicleError::OutOfRange(Box::new(e)))?;
        let k = UnitParams::KEYS;
        let bad = |key: Key, value: f64, reason: &'static str| {
            Err(VehicleError::InvalidParameter {
                key: Box::new(key),
                value,
                reason,
            })
        };
        let v = &u.vehicle;
        if self.drive().wheel_spin_inertia_kg_m2() <= 0.0 {
            return bad(
                k.wheel.inertia_kg_m2,
                u.wheel.inertia_kg_m2,
                "the wheel's spin inertia (wheel + reflected rotor and gearbox) must be > 0",
            );
        }
        if self.body_mass_kg() <= 0.0 {
            return bad(
                k.vehicle.mass_kg,
                v.mass_kg,
                "must exceed four unsprung masses (the body mass is the rest)",
            );
        }
        if v.cg_height_m <= u.wheel.radius_m {
            return bad(
                k.vehicle.cg_height_m,
                v.cg_height_m,
                "must be above the wheel centre (unit.wheel_radius_m)",
            );
        }
        // Every wheel must carry a positive static load (lever rule, `VehicleModel` docs).
        let (ax, by) = (0.5 * v.wheelbase_m, 0.5 * v.track_m);
        let share =
            |sx: f64, sy: f64| 0.25 * (1.0 + v.cg_offset_x_m * sx / ax + v.cg_offset_y_m * sy / by);
        for (sx, sy) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
            let n = share(sx, sy) * v.mass_kg * u.gravity_m_s2;
            if n <= u.unsprung_mass_kg * u.gravity_m_s2 {
                return bad(
                    k.vehicle.cg_offset_x_m,
                    v.cg_offset_x_m,
                    "the CG is so far off centre that a corner's static load does not exceed its unsprung weight",
                );
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_thesis_unit_gives_the_thesis_vehicle() {
        // The values this function hard-coded before the keys existed.
        let p = VehicleTwinParams::thesis_default(&UnitParams::THESIS);
        let v = &p.unit.vehicle;
        let got = [
            v.mass_kg,
            v.wheelbase_m,
            v.track_m,
            v.cg_height_m,
            v.cg_offset_x_m,
            v.cg_offset_y_m,
            v.body_length_m,
            v.body_width_m,
            v.body_height_m,
            p.unit.wheel.radius_m,
        ];
        assert_eq!(got, [1000.0, 1.2, 0.8, 0.4, 0.0, 0.0, 1.6, 1.0, 0.6, 0.095]);
        assert_eq!(
            p.mecanum(),
            MecanumParams {
                static_friction: 0.7,
                rolling_friction: 0.06,
                slip_reference_velocity_m_s: 0.02,
                rolling_smoothing_velocity_m_s: 0.01,
                slip_utilisation: 0.95,
            }
        );
        assert_eq!(
            p.drive(),
            DriveParams {
                motor: MotorCurve::hpm3000b(),
                gearbox: Gearbox::thesis_default(),
                rotor_inertia_kg_m2: 1.0e-3,
                gearbox_inertia_kg_m2: 1.07e-4,
                wheel_inertia_kg_m2: 0.02,
                bus_voltage_v: 48.0,
            }
        );
        assert!(p.validate().is_ok());
    }

    #[test]
    fn every_view_value_follows_the_unit() {
        let mut u = UnitParams::THESIS;
        u.vehicle.slip_reference_velocity_m_s = 0.03;
        u.vehicle.rolling_smoothing_velocity_m_s = 0.02;
        u.vehicle.slip_utilisation = 0.9;
        u.wheel.inertia_kg_m2 = 0.03;
        u.wheel.static_friction = 0.6;
        u.wheel.rolling_friction = 0.05;
        u.drive.motor_voltage_v = 36.0;
        u.drive.motor_rotor_inertia_kg_m2 = 2e-3;
        u.drive.gearbox_ratio = 25.0;
        u.drive.gearbox_efficiency = 0.8;
        u.drive.gearbox_inertia_kg_m2 = 2e-4;
        u.drive.gearbox_blend_speed_rad_s = 0.2;
        let p = VehicleTwinParams::thesis_default(&u);
        let (m, d) = (p.mecanum(), p.drive());
        let got = [
            m.slip_reference_velocity_m_s,
            m.rolling_smoothing_velocity_m_s,
            m.slip_utilisation,
            d.wheel_inertia_kg_m2,
            m.static_friction,
            m.rolling_friction,
            d.bus_voltage_v,
            d.rotor_inertia_kg_m2,
            d.gearbox.ratio,
            d.gearbox.efficiency,
            d.gearbox_inertia_kg_m2,
            d.gearbox.blend_speed_rad_s,
        ];
        let want = [
            0.03, 0.02, 0.9, 0.03, 0.6, 0.05, 36.0, 2e-3, 25.0, 0.8, 2e-4, 0.2,
        ];
        assert_eq!(got, want);
        assert_eq!(d.motor, MotorCurve::hpm3000b());
        assert!(p.validate().is_ok());
    }

    #[test]
    fn a_value_outside_its_declaration_or_the_rules_is_named_by_its_key() {
        let mut u = UnitParams::THESIS;
        u.vehicle.slip_utilisation = 1.5;
        let e = VehicleTwinParams::thesis_default(&u)
            .validate()
            .expect_err("out of range");
        assert!(
            matches!(&e, VehicleError::OutOfRange(r) if r.key == *UnitParams::KEYS.vehicle.slip_utilisation.path()),
            "{e}"
        );
        let mut u = UnitParams::THESIS;
        u.vehicle.cg_height_m = 0.05;
        let e = VehicleTwinParams::thesis_default(&u)
            .validate()
            .expect_err("below the wheel centre");
        assert_eq!(
            e.to_string(),
            "vehicle parameter `vehicle.cg_height_m` = 0.05: must be above the wheel centre (unit.wheel_radius_m)"
        );
    }
}
