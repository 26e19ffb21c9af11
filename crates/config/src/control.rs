//! The controller's parameters and the SIL setup from the effective configuration.
//!
//! The controller's own values are the `control.*` section of the tree
//! ([`sdu_control::config::ControlParams`]); what it takes from the hardware
//! ([`PlantValues`]) is read here from the unit's parameters — one truth, no key strings.
//! [`VehicleParams::validate`](sdu_control::VehicleParams::validate) then checks the
//! result; a rejection is mapped back onto the key(s) a parameter comes from: a declared
//! controller value is `control.<group>.<key>` by construction, a value from the hardware
//! is named in [`PLANT_KEYS`], a rule between values ([`sdu_control::Rule`]) in `rule_keys`.

use sdu_control::config::PlantValues;
use sdu_control::damping::OrificeParams;
use sdu_control::drive::MecanumGeometry;
use sdu_control::{ConfigError as ControlError, Group, Rule, VehicleParams};
use sdu_params::Key;

use crate::keys::key;
use crate::{Config, ConfigError, Location, Num, keys};

/// The unit's key of every value the controller takes from the hardware, by its key in
/// [`PlantValues`] (the declarations there and the unit's are equal: a test).
pub const PLANT_KEYS: &[(Key, Key)] = {
    let p = PlantValues::KEYS;
    &[
        (p.geometry.wheel_radius_m, key!(unit.wheel.radius_m)),
        (p.geometry.wheelbase_m, key!(unit.vehicle.wheelbase_m)),
        (p.geometry.track_m, key!(unit.vehicle.track_m)),
        (p.max_speed_m_s, key!(unit.vehicle.max_speed_m_s)),
        (p.accel_time_s, key!(unit.vehicle.accel_time_s)),
        (p.gear_ratio, key!(unit.drive.gearbox_ratio)),
        (p.throttle_max_v, key!(unit.drive.controller_throttle_max_v)),
        (p.motion_ratio, key!(unit.motion_ratio)),
        (p.static_stroke_m, key!(unit.oleo.static_stroke_m)),
        (p.orifice.piston_radius_m, key!(unit.oleo.outer_radius_m)),
        (p.orifice.orifice_radius_m, key!(unit.oleo.orifice_radius_m)),
        (p.orifice.orifice_length_m, key!(unit.oleo.orifice_length_m)),
        (
            p.orifice.discharge_coefficient,
            key!(unit.oleo.discharge_coefficient),
        ),
        (p.orifice.oil_density_kg_m3, key!(unit.oil.density_kg_m3)),
        (
            p.orifice.oil_kinematic_viscosity_m2_s,
            key!(unit.oil.kinematic_viscosity_m2_s),
        ),
        (
            p.orifice.min_area_fraction,
            key!(unit.plunger.min_area_fraction),
        ),
        (p.lead_m, key!(unit.plunger.lead_m)),
        (p.steps_per_rev, key!(unit.plunger.steps_per_rev)),
        (p.travel_m, key!(unit.plunger.travel_m)),
        (
            p.max_rate_steps_per_s,
            key!(unit.plunger.max_rate_steps_per_s),
        ),
        (p.accel_steps_per_s2, key!(unit.plunger.accel_steps_per_s2)),
    ]
};

/// The keys of the controller's rule `rule` between values: whether the parameter is the
/// first key's value itself (else it is computed from the keys), and the keys; the others
/// bound it.
fn rule_keys(rule: Rule) -> (bool, Vec<Key>) {
    match rule {
        Rule::PotOpenBelow => (
            true,
            vec![
                key!(control.pot.open_below_v),
                key!(control.pot.short_above_v),
            ],
        ),
        Rule::OrificeRadius => (
            true,
            vec![
                key!(unit.oleo.orifice_radius_m),
                key!(unit.oleo.outer_radius_m),
            ],
        ),
        Rule::PlungerTravelSteps => (
            false,
            vec![
                key!(unit.plunger.travel_m),
                key!(unit.plunger.lead_m),
                key!(unit.plunger.steps_per_rev),
            ],
        ),
        Rule::FailSafeOpening => (
            true,
            vec![
                key!(control.damping.fail_safe_opening),
                key!(unit.plunger.min_area_fraction),
            ],
        ),
        Rule::LevellingSettleBand => (
            true,
            vec![
                key!(control.levelling.settle_band_m),
                key!(control.levelling.deadband_m),
            ],
        ),
        Rule::LevellingMinOn => (
            true,
            vec![
                key!(control.levelling.min_on_s),
                key!(control.levelling.max_on_s),
            ],
        ),
        Rule::LawOpening => (
            true,
            vec![
                key!(control.damping.passive_opening),
                key!(unit.plunger.min_area_fraction),
            ],
        ),
        Rule::LawMinDamping => (
            true,
            vec![
                key!(control.damping.low_n_s_per_m),
                key!(control.damping.max_n_s_per_m),
            ],
        ),
        Rule::LawLowDamping => (
            true,
            vec![
                key!(control.damping.low_n_s_per_m),
                key!(control.damping.high_n_s_per_m),
            ],
        ),
        Rule::LimitsAccel => (
            false,
            vec![
                key!(unit.vehicle.max_speed_m_s),
                key!(unit.vehicle.accel_time_s),
            ],
        ),
        Rule::LimitsDegradedSpeed => (
            true,
            vec![
                key!(control.limits.degraded_speed_m_s),
                key!(unit.vehicle.max_speed_m_s),
            ],
        ),
    }
}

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
                    Group::Control => format!("control.{key}"),
                    Group::Plant => PLANT_KEYS
                        .iter()
                        .find(|(p, _)| p.field().key == key)
                        .map_or(format!("control.plant.{key}"), |(_, k)| k.to_string()),
                    _ => format!("control.{}.{key}", group.name()),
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
                rule,
                value,
                min,
                max,
            } => {
                let name = rule.name();
                let (is_value, typed) = rule_keys(rule);
                let keys = keys::names(&typed);
                let allowed = format!("{} <= value <= {}", Num(min), Num(max));
                let message = match (keys.first(), typed.first()) {
                    // The parameter is the value of the first key itself (same name, same
                    // value): name it with its unit.
                    (Some(k), Some(first)) if is_value && self.number(k) == Some(value) => {
                        let unit = first.unit();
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
                    (Some(_), _) => format!(
                        "the controller parameter `{name}` = {} built from {} is out of range; allowed: {allowed}",
                        Num(value),
                        quoted(&keys)
                    ),
                    (None, _) => format!(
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
                let (law_k, fitted_k) = (key!(control.damping.law), key!(control.accel.fitted));
                let keys = keys::names(&[law_k, fitted_k]);
                ConfigError::Controller {
                    at: self.blame(&keys),
                    keys,
                    message: format!(
                        "key `{law_k}` = \"{}\" needs the body accelerometer, but `{fitted_k}` = false; allowed without it: passive, limited-relative-displacement",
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
