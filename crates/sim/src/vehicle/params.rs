//! Parameters of the full-vehicle twin, with the thesis defaults.
//!
//! [`VehicleTwinParams::thesis_default`] builds them from [`sdu_model::UnitParams`]: masses,
//! gravity, roller contact, struts and motion ratio, and its `vehicle`, `wheel` and `drive`
//! parts, each from a configuration key (`vehicle.*`, `unit.wheel_*`, `drive.*`; defaults in
//! `configs/thesis-unit.toml`, listed in `docs/vehicle.md`). Only the motor's full-throttle
//! table is fixed: [`MotorCurve::hpm3000b`] (the same rows as `configs/design/hpm3000b.toml`).

use super::VehicleError;
use sdu_model::UnitParams;
use sdu_model::motor::{Gearbox, MotorCurve};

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

/// Everything the full-vehicle twin needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VehicleTwinParams {
    /// The unit: unsprung mass, gravity, motion ratio, roller contact, strut parameters. Its
    /// `sprung_mass_kg` is not used: each corner's sprung load follows from the vehicle mass
    /// and the CG position.
    pub unit: UnitParams,
    /// Vehicle mass incl. payload and the four units \[kg\]: 1000, `vehicle.mass_kg` (§2.4).
    pub mass_kg: f64,
    /// Front–rear axle distance \[m\]: 1.2, `vehicle.wheelbase_m` (assumed).
    pub wheelbase_m: f64,
    /// Left–right wheel distance \[m\]: 0.8, `vehicle.track_m` (assumed).
    pub track_m: f64,
    /// Height of the vehicle's (total) centre of gravity above the floor \[m\]: 0.4,
    /// `vehicle.cg_height_m` (assumed).
    pub cg_height_m: f64,
    /// CG ahead of the centre of the wheel rectangle \[m\]: 0, `vehicle.cg_offset_x_m` (assumed;
    /// the lever rule sets the front/rear split).
    pub cg_offset_x_m: f64,
    /// CG left of the centre of the wheel rectangle \[m\]: 0, `vehicle.cg_offset_y_m` (assumed).
    pub cg_offset_y_m: f64,
    /// Inertia box length \[m\]: 1.6, `vehicle.body_length_m` (SPEC §1, assumed).
    pub box_length_m: f64,
    /// Inertia box width \[m\]: 1.0, `vehicle.body_width_m`.
    pub box_width_m: f64,
    /// Inertia box height \[m\]: 0.6, `vehicle.body_height_m`.
    pub box_height_m: f64,
    /// Wheel radius \[m\]: 0.095, `unit.wheel_radius_m` (§5, Table 5.1).
    pub wheel_radius_m: f64,
    /// Wheel–floor contact.
    pub mecanum: MecanumParams,
    /// Drive train.
    pub drive: DriveParams,
}

impl VehicleTwinParams {
    /// The vehicle around the unit `unit`: every value from `unit` (its `vehicle`, `wheel`
    /// and `drive` parts; the configuration keys are named in the field docs), the motor
    /// table from [`MotorCurve::hpm3000b`]. With the embedded configuration this is the
    /// thesis vehicle.
    pub fn thesis_default(unit: &UnitParams) -> Self {
        let (v, w, d) = (&unit.vehicle, &unit.wheel, &unit.drive);
        Self {
            unit: *unit,
            mass_kg: v.mass_kg,
            wheelbase_m: v.wheelbase_m,
            track_m: v.track_m,
            cg_height_m: v.cg_height_m,
            cg_offset_x_m: v.cg_offset_x_m,
            cg_offset_y_m: v.cg_offset_y_m,
            box_length_m: v.body_length_m,
            box_width_m: v.body_width_m,
            box_height_m: v.body_height_m,
            wheel_radius_m: w.radius_m,
            mecanum: MecanumParams {
                static_friction: w.static_friction,
                rolling_friction: w.rolling_friction,
                slip_reference_velocity_m_s: v.slip_reference_velocity_m_s,
                rolling_smoothing_velocity_m_s: v.rolling_smoothing_velocity_m_s,
                slip_utilisation: v.slip_utilisation,
            },
            drive: DriveParams {
                motor: MotorCurve::hpm3000b(),
                gearbox: Gearbox {
                    ratio: d.gearbox_ratio,
                    efficiency: d.gearbox_efficiency,
                    blend_speed_rad_s: d.gearbox_blend_speed_rad_s,
                },
                rotor_inertia_kg_m2: d.motor_rotor_inertia_kg_m2,
                gearbox_inertia_kg_m2: d.gearbox_inertia_kg_m2,
                wheel_inertia_kg_m2: w.inertia_kg_m2,
                bus_voltage_v: d.motor_voltage_v,
            },
        }
    }

    /// Sprung (body) mass: the vehicle mass less the four unsprung masses \[kg\].
    pub fn body_mass_kg(&self) -> f64 {
        self.mass_kg - 4.0 * self.unit.unsprung_mass_kg
    }

    /// Check every value; the first bad one is named.
    pub fn validate(&self) -> Result<(), VehicleError> {
        let bad = |name: &'static str, value: f64, reason: &'static str| {
            Err(VehicleError::InvalidParameter {
                name,
                value,
                reason,
            })
        };
        let positive = [
            ("vehicle.mass_kg", self.mass_kg),
            ("vehicle.wheelbase_m", self.wheelbase_m),
            ("vehicle.track_m", self.track_m),
            ("vehicle.cg_height_m", self.cg_height_m),
            ("vehicle.body_length_m", self.box_length_m),
            ("vehicle.body_width_m", self.box_width_m),
            ("vehicle.body_height_m", self.box_height_m),
            ("unit.wheel_radius_m", self.wheel_radius_m),
            ("unit.unsprung_mass_kg", self.unit.unsprung_mass_kg),
            ("unit.gravity_m_s2", self.unit.gravity_m_s2),
            ("unit.motion_ratio", self.unit.motion_ratio),
            (
                "unit.roller.contact_stiffness_n_per_m",
                self.unit.roller.contact_stiffness_n_per_m,
            ),
            (
                "vehicle.slip_reference_velocity_m_s",
                self.mecanum.slip_reference_velocity_m_s,
            ),
            (
                "vehicle.rolling_smoothing_velocity_m_s",
                self.mecanum.rolling_smoothing_velocity_m_s,
            ),
            ("drive.gearbox.ratio", self.drive.gearbox.ratio),
            ("drive.gearbox.efficiency", self.drive.gearbox.efficiency),
            (
                "drive.gearbox.blend_speed_rad_s",
                self.drive.gearbox.blend_speed_rad_s,
            ),
            ("drive.motor.voltage_v", self.drive.bus_voltage_v),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return bad(name, v, "must be finite and > 0");
            }
        }
        let non_negative = [
            (
                "unit.roller.contact_damping_n_s_per_m",
                self.unit.roller.contact_damping_n_s_per_m,
            ),
            ("unit.static_friction", self.mecanum.static_friction),
            ("unit.rolling_friction", self.mecanum.rolling_friction),
            (
                "drive.motor.rotor_inertia_kg_m2",
                self.drive.rotor_inertia_kg_m2,
            ),
            (
                "drive.gearbox.inertia_kg_m2",
                self.drive.gearbox_inertia_kg_m2,
            ),
            ("unit.wheel_inertia_kg_m2", self.drive.wheel_inertia_kg_m2),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, v, "must be finite and >= 0");
            }
        }
        if self.drive.gearbox.efficiency > 1.0 {
            return bad(
                "drive.gearbox.efficiency",
                self.drive.gearbox.efficiency,
                "must be <= 1",
            );
        }
        if self.drive.wheel_spin_inertia_kg_m2() <= 0.0 {
            return bad(
                "unit.wheel_inertia_kg_m2",
                self.drive.wheel_inertia_kg_m2,
                "the wheel's spin inertia (wheel + reflected rotor and gearbox) must be > 0",
            );
        }
        let u = self.mecanum.slip_utilisation;
        if !(u > 0.0 && u <= 1.0) {
            return bad("vehicle.slip_utilisation", u, "must be in (0, 1]");
        }
        if self.body_mass_kg() <= 0.0 {
            return bad(
                "vehicle.mass_kg",
                self.mass_kg,
                "must exceed four unsprung masses (the body mass is the rest)",
            );
        }
        if self.cg_height_m <= self.wheel_radius_m {
            return bad(
                "vehicle.cg_height_m",
                self.cg_height_m,
                "must be above the wheel centre (unit.wheel_radius_m)",
            );
        }
        // Every wheel must carry a positive static load (lever rule, `VehicleModel` docs).
        let (ax, by) = (0.5 * self.wheelbase_m, 0.5 * self.track_m);
        for (name, off) in [
            ("vehicle.cg_offset_x_m", self.cg_offset_x_m),
            ("vehicle.cg_offset_y_m", self.cg_offset_y_m),
        ] {
            if !off.is_finite() {
                return bad(name, off, "must be finite");
            }
        }
        let share = |sx: f64, sy: f64| {
            0.25 * (1.0 + self.cg_offset_x_m * sx / ax + self.cg_offset_y_m * sy / by)
        };
        for (sx, sy) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
            let n = share(sx, sy) * self.mass_kg * self.unit.gravity_m_s2;
            if n <= self.unit.unsprung_mass_kg * self.unit.gravity_m_s2 {
                return bad(
                    "vehicle.cg_offset_x_m",
                    self.cg_offset_x_m,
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

    fn config_unit(sets: &[&str]) -> UnitParams {
        let mut c = sdu_config::Config::thesis_default().expect("embedded default loads");
        for s in sets {
            c.set(s).unwrap_or_else(|e| panic!("{s}: {e}"));
        }
        *c.unit()
    }

    #[test]
    fn the_embedded_configuration_gives_the_thesis_vehicle() {
        let unit = config_unit(&[]);
        // The values this function hard-coded before the keys existed.
        let thesis = VehicleTwinParams {
            unit,
            mass_kg: 1000.0,
            wheelbase_m: 1.2,
            track_m: 0.8,
            cg_height_m: 0.4,
            cg_offset_x_m: 0.0,
            cg_offset_y_m: 0.0,
            box_length_m: 1.6,
            box_width_m: 1.0,
            box_height_m: 0.6,
            wheel_radius_m: 0.095,
            mecanum: MecanumParams {
                static_friction: 0.7,
                rolling_friction: 0.06,
                slip_reference_velocity_m_s: 0.02,
                rolling_smoothing_velocity_m_s: 0.01,
                slip_utilisation: 0.95,
            },
            drive: DriveParams {
                motor: MotorCurve::hpm3000b(),
                gearbox: Gearbox::thesis_default(),
                rotor_inertia_kg_m2: 1.0e-3,
                gearbox_inertia_kg_m2: 1.07e-4,
                wheel_inertia_kg_m2: 0.02,
                bus_voltage_v: 48.0,
            },
        };
        let p = VehicleTwinParams::thesis_default(&unit);
        assert_eq!(p, thesis);
        assert!(p.validate().is_ok());
    }

    #[test]
    fn every_twin_value_follows_its_key() {
        let p = VehicleTwinParams::thesis_default(&config_unit(&[
            "vehicle.mass_kg=900",
            "vehicle.wheelbase_m=1.3",
            "vehicle.track_m=0.7",
            "vehicle.cg_height_m=0.5",
            "vehicle.cg_offset_x_m=0.1",
            "vehicle.cg_offset_y_m=-0.05",
            "vehicle.body_length_m=1.5",
            "vehicle.body_width_m=0.9",
            "vehicle.body_height_m=0.7",
            "vehicle.slip_reference_velocity_m_s=0.03",
            "vehicle.rolling_smoothing_velocity_m_s=0.02",
            "vehicle.slip_utilisation=0.9",
            "unit.wheel_radius_m=0.1",
            "unit.wheel_inertia_kg_m2=0.03",
            "unit.static_friction=0.6",
            "unit.rolling_friction=0.05",
            "drive.motor.voltage_v=36",
            "drive.motor.rotor_inertia_kg_m2=2e-3",
            "control.wheel.max_wheel_speed_rad_s=12",
            "drive.gearbox.ratio=25",
            "drive.gearbox.efficiency=0.8",
            "drive.gearbox.inertia_kg_m2=2e-4",
            "drive.gearbox.blend_speed_rad_s=0.2",
        ]));
        let got = [
            p.mass_kg,
            p.wheelbase_m,
            p.track_m,
            p.cg_height_m,
            p.cg_offset_x_m,
            p.cg_offset_y_m,
            p.box_length_m,
            p.box_width_m,
            p.box_height_m,
            p.mecanum.slip_reference_velocity_m_s,
            p.mecanum.rolling_smoothing_velocity_m_s,
            p.mecanum.slip_utilisation,
            p.wheel_radius_m,
            p.drive.wheel_inertia_kg_m2,
            p.mecanum.static_friction,
            p.mecanum.rolling_friction,
            p.drive.bus_voltage_v,
            p.drive.rotor_inertia_kg_m2,
            p.drive.gearbox.ratio,
            p.drive.gearbox.efficiency,
            p.drive.gearbox_inertia_kg_m2,
            p.drive.gearbox.blend_speed_rad_s,
        ];
        let want = [
            900.0, 1.3, 0.7, 0.5, 0.1, -0.05, 1.5, 0.9, 0.7, 0.03, 0.02, 0.9, 0.1, 0.03, 0.6, 0.05,
            36.0, 2e-3, 25.0, 0.8, 2e-4, 0.2,
        ];
        assert_eq!(got, want);
        assert_eq!(p.drive.motor, MotorCurve::hpm3000b());
        assert!(p.validate().is_ok());
    }
}
