//! The controller's parameters and the SIL setup from the effective configuration.
//!
//! The controller's own values are the `control.*` section of the tree
//! ([`sdu_control::config::ControlParams`]); what it takes from the hardware
//! ([`PlantValues`]) is read here from the unit's parameters — one truth, no key strings.
//! [`VehicleParams::validate`](sdu_control::VehicleParams::validate) then checks the
//! result; a rejection is mapped back onto the key(s) a parameter comes from: a declared
//! controller value is `control.<group>.<key>` by construction, a value from the hardware
//! is named in [`PLANT_FIELD_KEYS`], a rule between values in `RULE_KEYS`.

use sdu_control::config::PlantValues;
use sdu_control::damping::OrificeParams;
use sdu_control::drive::MecanumGeometry;
use sdu_control::{ConfigError as ControlError, VehicleParams};

use crate::{Config, ConfigError, Location, Num, keys};

/// The unit's key of every value the controller takes from the hardware, by its field in
/// [`PlantValues`] (the declarations there and the unit's are equal: a test).
pub const PLANT_FIELD_KEYS: &[(&str, &str)] = &[
    ("wheel_radius_m", "unit.wheel_radius_m"),
    ("wheelbase_m", "vehicle.wheelbase_m"),
    ("track_m", "vehicle.track_m"),
    ("max_speed_m_s", "vehicle.max_speed_m_s"),
    ("accel_time_s", "vehicle.accel_time_s"),
    ("gear_ratio", "drive.gearbox.ratio"),
    ("throttle_max_v", "drive.controller.throttle_max_v"),
    ("motion_ratio", "unit.motion_ratio"),
    ("static_stroke_m", "strut.oleo.static_stroke_m"),
    ("piston_radius_m", "strut.oleo.outer_radius_m"),
    ("orifice_radius_m", "strut.oleo.orifice_radius_m"),
    ("orifice_length_m", "strut.oleo.orifice_length_m"),
    ("discharge_coefficient", "strut.oleo.discharge_coefficient"),
    ("oil_density_kg_m3", "oil.density_kg_m3"),
    (
        "oil_kinematic_viscosity_m2_s",
        "oil.kinematic_viscosity_m2_s",
    ),
    ("min_area_fraction", "plunger.min_area_fraction"),
    ("lead_m", "plunger.lead_m"),
    ("steps_per_rev", "stepper.steps_per_rev"),
    ("travel_m", "plunger.travel_m"),
    ("max_rate_steps_per_s", "stepper.max_rate_steps_per_s"),
    ("accel_steps_per_s2", "stepper.accel_steps_per_s2"),
];

/// The keys of the controller's rules between values (by the name `validate` gives them):
/// whether the parameter is the first key's value itself (else it is computed from the
/// keys), and the keys; the others bound it.
const RULE_KEYS: &[(&str, bool, &[&str])] = &[
    (
        "pot.open_below_v",
        true,
        &["control.pot.open_below_v", "control.pot.short_above_v"],
    ),
    (
        "orifice.orifice_radius_m",
        true,
        &["strut.oleo.orifice_radius_m", "strut.oleo.outer_radius_m"],
    ),
    (
        "plunger.travel_steps",
        false,
        &[
            "plunger.travel_m",
            "plunger.lead_m",
            "stepper.steps_per_rev",
        ],
    ),
    (
        "fail_safe_opening",
        true,
        &[
            "control.damping.fail_safe_opening",
            "plunger.min_area_fraction",
        ],
    ),
    (
        "levelling.settle_band_m",
        true,
        &[
            "control.levelling.settle_band_m",
            "control.levelling.deadband_m",
        ],
    ),
    (
        "levelling.min_on_s",
        true,
        &["control.levelling.min_on_s", "control.levelling.max_on_s"],
    ),
    (
        "law.opening",
        true,
        &[
            "control.damping.passive_opening",
            "plunger.min_area_fraction",
        ],
    ),
    (
        "law.min_n_s_per_m",
        true,
        &[
            "control.damping.low_n_s_per_m",
            "control.damping.max_n_s_per_m",
        ],
    ),
    (
        "law.low_n_s_per_m",
        true,
        &[
            "control.damping.low_n_s_per_m",
            "control.damping.high_n_s_per_m",
        ],
    ),
    (
        "limits.accel_m_s2",
        false,
        &["vehicle.max_speed_m_s", "vehicle.accel_time_s"],
    ),
    (
        "limits.degraded_speed_m_s",
        true,
        &["control.limits.degraded_speed_m_s", "vehicle.max_speed_m_s"],
    ),
];

impl Config {
    /// What the controller takes from the unit's hardware.
    pub fn plant_values(&self) -> PlantValues {
        let u = self.unit();
        PlantValues {
            geometry: MecanumGeometry {
                wheel_radius_m: u.wheel.radius_m,
                wheelbase_m: u.vehicle.wheelbase_m,
                track_m: u.vehicle.track_m,
            },
            max_speed_m_s: u.vehicle.max_speed_m_s,
            accel_time_s: u.vehicle.accel_time_s,
            gear_ratio: u.drive.gearbox_ratio,
            throttle_max_v: u.drive.controller_throttle_max_v,
            motion_ratio: u.motion_ratio,
            static_stroke_m: u.oleo.static_stroke_m,
            orifice: OrificeParams {
                // The load-bearing, oil-displacing piston is the outer bore (SPEC §2.4).
                piston_radius_m: u.oleo.outer_radius_m,
                orifice_radius_m: u.oleo.orifice_radius_m,
                orifice_length_m: u.oleo.orifice_length_m,
                discharge_coefficient: u.oleo.discharge_coefficient,
                oil_density_kg_m3: u.oil.density_kg_m3,
                oil_kinematic_viscosity_m2_s: u.oil.kinematic_viscosity_m2_s,
                min_area_fraction: u.plunger.min_area_fraction,
            },
            lead_m: u.plunger.lead_m,
            // A whole number in 1 ..= 1e5 by its declaration.
            steps_per_rev: u.plunger.steps_per_rev as u32,
            travel_m: u.plunger.travel_m,
            max_rate_steps_per_s: u.plunger.max_rate_steps_per_s,
            accel_steps_per_s2: u.plunger.accel_steps_per_s2,
        }
    }

    /// The controller parameters: four identical units from the `control.*` keys and the
    /// hardware values ([`Config::plant_values`]), checked with
    /// [`VehicleParams::validate`]. A rejected value is reported as
    /// [`ConfigError::Controller`] naming the key(s) it comes from, where they were set, and
    /// what is allowed.
    pub fn to_control(&self) -> Result<VehicleParams, ConfigError> {
        let p =
            sdu_control::VehicleParams::from_control(&self.params.control, &self.plant_values());
        p.validate().map_err(|e| self.controller_error(&e))?;
        Ok(p)
    }

    /// The SIL setup of a run with noise seed `seed`: the twin from the unit, the
    /// controller ([`Config::to_control`]), the world (`sil.*`) and the sensors as built
    /// (`plant.*`). The PLC input span is the pot divider's `design.divider.plc_input_max_v`.
    pub fn sil_setup(&self, seed: u64) -> Result<sdu_sil::SilSetup, ConfigError> {
        let control = self.to_control()?;
        Ok(sdu_sil::SilSetup::from_params(
            self.unit(),
            control,
            &self.params.sil,
            &self.params.plant,
            self.params.design.divider.plc_input_max_v,
            seed,
        ))
    }

    fn controller_error(&self, e: &ControlError) -> ConfigError {
        let quoted = |keys: &[&str]| {
            keys.iter()
                .map(|k| format!("`{k}`"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        match *e {
            ControlError::Declared {
                group,
                key,
                value,
                leaf,
            } => {
                let full = match group {
                    "" => format!("control.{key}"),
                    "plant" => PLANT_FIELD_KEYS
                        .iter()
                        .find(|(f, _)| *f == key)
                        .map_or(format!("control.plant.{key}"), |(_, k)| k.to_string()),
                    _ => format!("control.{group}.{key}"),
                };
                let k = keys::find(&full).map(|i| i.key.as_str());
                ConfigError::Controller {
                    at: k.map_or(Location::Effective, |k| self.location_of(k)),
                    keys: k.into_iter().collect(),
                    message: format!(
                        "key `{full}` = {} [{}] is out of range for the controller; allowed: {} [{}]",
                        Num(value),
                        leaf.unit,
                        leaf.allowed(),
                        leaf.unit
                    ),
                }
            }
            ControlError::OutOfRange {
                name,
                value,
                min,
                max,
            } => {
                let rule = RULE_KEYS.iter().find(|(n, _, _)| *n == name);
                let is_value = rule.is_some_and(|(_, v, _)| *v);
                let keys: Vec<&'static str> = rule
                    .map(|(_, _, ks)| {
                        ks.iter()
                            .filter_map(|k| keys::find(k).map(|i| i.key.as_str()))
                            .collect()
                    })
                    .unwrap_or_default();
                let allowed = format!("{} <= value <= {}", Num(min), Num(max));
                let message = match keys.first() {
                    // The parameter is the value of the first key itself (same name, same
                    // value): name it with its unit.
                    Some(k) if is_value && self.number(k) == Some(value) => {
                        let unit = keys::find(k).map_or("-", |i| i.leaf.unit);
                        format!(
                            "key `{k}` = {} [{unit}] is out of range for the controller; allowed: {allowed} [{unit}] (controller parameter `{name}`{})",
                            Num(value),
                            if keys.len() > 1 {
                                format!(", bound by {}", quoted(&keys[1..]))
                            } else {
                                String::new()
                            }
                        )
                    }
                    Some(_) => format!(
                        "the controller parameter `{name}` = {} built from {} is out of range; allowed: {allowed}",
                        Num(value),
                        quoted(&keys)
                    ),
                    None => format!(
                        "the controller parameter `{name}` = {} is out of range; allowed: {allowed}",
                        Num(value)
                    ),
                };
                ConfigError::Controller {
                    at: self.blame(&keys),
                    keys,
                    message,
                }
            }
            ControlError::LawNeedsAccelerometer { law } => {
                let keys = vec!["control.damping.law", "control.accel.fitted"]
                    .into_iter()
                    .filter_map(|k| keys::find(k).map(|i| i.key.as_str()))
                    .collect::<Vec<_>>();
                ConfigError::Controller {
                    at: self.blame(&keys),
                    keys,
                    message: format!(
                        "key `control.damping.law` = \"{}\" needs the body accelerometer, but `control.accel.fitted` = false; allowed without it: passive, limited-relative-displacement",
                        law.replace('_', "-")
                    ),
                }
            }
            ControlError::Inconsistent { what } => ConfigError::Controller {
                at: Location::Effective,
                keys: Vec::new(),
                message: format!("the controller rejects the parameters: {what}"),
            },
        }
    }
}
