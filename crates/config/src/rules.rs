//! Cross-key rules, in one place: values that are each inside their declared range but
//! contradict each other, and the quantities that have one truth.
//!
//! One truth per quantity:
//! - **Sprung mass.** The vehicle's mass is the truth (`vehicle.mass_kg`; the thesis's
//!   quarter car carries a quarter of it, Table 4.2: 250 kg of 1000 kg). The quarter-car
//!   key `unit.sprung_mass_kg` is that quarter: the one set at the higher layer (`--set`
//!   over a file over the default) determines the other (its origin reads "derived from
//!   ..."); two set at the same layer must agree, or the configuration is refused naming
//!   both. (A file written by `config show` holds both; a `--set` of one then wins.) So `sdu sil --set unit.sprung_mass_kg=180` runs
//!   a 720 kg vehicle, as `simulate` runs a 180 kg quarter car.
//! - **Wheel speed limit.** The controller's `control.wheel.max_wheel_speed_rad_s` may not
//!   exceed the gearbox's rated input speed through its ratio
//!   (`drive.gearbox.rating.input_speed_rpm / drive.gearbox.ratio`, thesis Table 7.4): a
//!   changed ratio without a new limit is refused.
//! - The wheel radius, the gearbox ratio, the orifice and oil, the plunger and stepper and
//!   the levelling target are single keys the controller reads as they are
//!   ([`crate::Config::to_control`]); the HPM3000B table has one source
//!   (`sdu_model::motor`, tied to `configs/design/hpm3000b.toml` by a test).

use sdu_params::Key;

use crate::keys::{at, key};
use crate::{Config, ConfigError, Location, Origin, SduParams, Value, keys};

/// The relative tolerance of "agree" for a derived pair.
const AGREE_REL: f64 = 1e-9;

/// The quarter-car sprung mass per kilogram of vehicle (thesis Table 4.2: 250 of 1000 kg).
const CORNERS: f64 = 4.0;

/// The derived pair: the vehicle's mass (the whole) and the quarter car's sprung mass (a
/// part), `whole = part × CORNERS`.
const WHOLE: Key = key!(unit.vehicle.mass_kg);
const PART: Key = key!(unit.sprung_mass_kg);

/// Apply the derivations and check the rules on the effective configuration.
pub(crate) fn resolve(c: &mut Config) -> Result<(), ConfigError> {
    // Before the defaults are complete (while loading them) there is nothing to resolve.
    if keys::all()
        .iter()
        .any(|k| !c.origins.contains_key(k.key.as_str()))
    {
        return Ok(());
    }
    let (whole, part) = (
        at!(c.params, unit.vehicle.mass_kg),
        at!(c.params, unit.sprung_mass_kg),
    );
    derive_pair(c, whole, part, CORNERS)?;
    check(c)
}

/// `whole = per_part × parts`: the one set at the higher layer (`--set` over a later file
/// over an earlier one over the default) determines the other; two set at the same layer
/// must agree. Each of `whole` and `part` is a value and its key.
fn derive_pair(
    c: &mut Config,
    (w, whole): (f64, Key),
    (p, part): (f64, Key),
    parts: f64,
) -> Result<(), ConfigError> {
    let (rw, rp) = (c.layer(keys::name(&whole)), c.layer(keys::name(&part)));
    if rw > rp {
        return set_derived(c, part, w / parts, whole);
    }
    if rp > rw {
        return set_derived(c, whole, p * parts, part);
    }
    if (w - p * parts).abs() > AGREE_REL * w.abs().max(1.0) {
        let keys = keys::names(&[part, whole]);
        return Err(ConfigError::Inconsistent {
            at: c.blame(&keys),
            keys,
            message: format!(
                "`{part}` ({}) must be 1/{parts} of `{whole}` ({}): the quarter car carries a quarter of the vehicle (thesis Table 4.2); set one of them and the other follows",
                crate::Num(p),
                crate::Num(w)
            ),
        });
    }
    Ok(())
}

fn set_derived(c: &mut Config, key: Key, v: f64, from: Key) -> Result<(), ConfigError> {
    let info = keys::find(&key.to_string()).ok_or(ConfigError::Missing(keys::name(&key)))?;
    let from = keys::name(&from);
    let at = c.location_of(from);
    c.store(info, Value::Real(v), Origin::Derived { from }, &at)
        .map_err(|e| match e {
            ConfigError::OutOfRange {
                at,
                key,
                value,
                allowed,
                unit,
            } => ConfigError::Inconsistent {
                at,
                keys: vec![from, info.key.as_str()],
                message: format!(
                    "`{from}` makes `{key}` = {} [{unit}], outside its allowed {allowed} [{unit}]",
                    crate::Num(value)
                ),
            },
            other => other,
        })
}

/// A broken rule between keys that are each valid: the keys and why.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Violation {
    /// A rule between these keys.
    Rule {
        /// The keys the rule is between.
        keys: Vec<Key>,
        /// What is wrong.
        message: String,
    },
    /// The register map as a whole (its keys are named by what the configuration changed).
    Map(String),
}

/// The rules between keys that are each valid, on the effective configuration.
fn check(c: &Config) -> Result<(), ConfigError> {
    match check_params(&c.params, true) {
        Ok(()) => Ok(()),
        Err(Violation::Rule { keys, message }) => {
            let keys = keys::names(&keys);
            Err(ConfigError::Inconsistent {
                at: c.blame(&keys),
                keys,
                message,
            })
        }
        Err(Violation::Map(e)) => {
            let map_keys: Vec<&'static str> = keys::all()
                .iter()
                .map(|k| k.key.as_str())
                .filter(|k| k.starts_with("io.map."))
                .collect();
            // Name the map keys this configuration changed (all of them if none was).
            let changed: Vec<&'static str> = map_keys
                .iter()
                .copied()
                .filter(|k| c.origin(k) != Some(&Origin::Default))
                .collect();
            let keys = if changed.is_empty() {
                map_keys
            } else {
                changed
            };
            Err(ConfigError::Inconsistent {
                at: c.blame(&keys),
                keys,
                message: format!("the register map cannot work: {e}"),
            })
        }
    }
}

/// A sweep's run: the swept key of a derived pair determines the other (a `--param` is the
/// highest layer); both swept must agree.
pub(crate) fn derive_swept(
    p: &mut SduParams,
    keys: &crate::SweepKeys,
    at: &dyn Fn() -> Location,
) -> Result<(), ConfigError> {
    let (whole, part) = (WHOLE, PART);
    let swept = |k: Key| keys.keys().any(|x| k.is(x));
    let (w, q) = (p.unit.vehicle.mass_kg, p.unit.sprung_mass_kg);
    let (key, v, from) = match (swept(whole), swept(part)) {
        (true, true) => {
            if (w - q * CORNERS).abs() > AGREE_REL * w.abs().max(1.0) {
                return Err(ConfigError::Inconsistent {
                    at: at(),
                    keys: keys::names(&[part, whole]),
                    message: format!(
                        "`{part}` ({}) must be 1/{CORNERS} of `{whole}` ({}): sweep one of them",
                        crate::Num(q),
                        crate::Num(w)
                    ),
                });
            }
            return Ok(());
        }
        (true, false) => (part, w / CORNERS, whole),
        (false, true) => (whole, q * CORNERS, part),
        (false, false) => return Ok(()),
    };
    sdu_params::set(p, &key.to_string(), Value::Real(v)).map_err(|_| {
        let (unit, allowed) = (key.unit(), key.leaf().allowed());
        ConfigError::Inconsistent {
            at: at(),
            keys: keys::names(&[from, key]),
            message: format!(
                "`{from}` makes `{key}` = {} [{unit}], outside its allowed {allowed} [{unit}]",
                crate::Num(v)
            ),
        }
    })
}

/// A sweep's run (`sdu sweep --param`): the rules on its typed tree, an error located at
/// `at` (the swept values); the register map only when `map` (a swept key is one of the
/// map's, `io.*`: the loaded base configuration's map was checked, and nothing else feeds it).
pub(crate) fn check_swept(p: &SduParams, at: &Location, map: bool) -> Result<(), ConfigError> {
    check_params(p, map).map_err(|v| match v {
        Violation::Rule { keys, message } => ConfigError::Inconsistent {
            at: at.clone(),
            keys: keys::names(&keys),
            message,
        },
        Violation::Map(e) => ConfigError::Inconsistent {
            at: at.clone(),
            keys: Vec::new(),
            message: format!("the register map cannot work: {e}"),
        },
    })
}

/// The rules between keys, on a typed tree (one declaration for the loader and the sweeps),
/// and the register map as a whole where `map`.
pub(crate) fn check_params(p: &SduParams, map: bool) -> Result<(), Violation> {
    // The message is built only for a broken rule (a sweep checks the rules on every run).
    let rule = |ok: bool, keys: &[Key], message: &dyn Fn() -> String| -> Result<(), Violation> {
        if ok {
            return Ok(());
        }
        Err(Violation::Rule {
            keys: keys.to_vec(),
            message: message(),
        })
    };
    let n = crate::Num;
    let (inner, inner_k) = at!(p, unit.oleo.inner_radius_m);
    let (outer, outer_k) = at!(p, unit.oleo.outer_radius_m);
    let (orifice, orifice_k) = at!(p, unit.oleo.orifice_radius_m);
    rule(inner < outer, &[inner_k, outer_k], &|| {
        "the inner cylinder radius must be smaller than the outer cylinder radius".into()
    })?;
    rule(orifice < inner, &[orifice_k, inner_k], &|| {
        "the orifice radius must be smaller than the inner cylinder radius".into()
    })?;
    let (stat, stat_k) = at!(p, unit.oleo.static_stroke_m);
    let (max, max_k) = at!(p, unit.oleo.stroke_max_m);
    rule(stat < max, &[stat_k, max_k], &|| {
        "the static stroke must lie inside the usable stroke (0 < static < max)".into()
    })?;
    // A gas column shorter than the travel to the bump stop is no contradiction: the floating
    // piston then closes the chamber first and the strut stops there (a hydraulic stop,
    // `sdu_model::strut::actuated::compression_stop_m`), as the thesis unit's does.
    // The controller's wheel-speed limit against the gearbox rating (one truth, module docs).
    let (rpm, rpm_k) = at!(p, design.gearbox.input_speed_rpm);
    let (ratio, ratio_k) = at!(p, unit.drive.gearbox_ratio);
    let (wheel, wheel_k) = at!(p, control.wheel.max_wheel_speed_rad_s);
    let rated_wheel_rad_s = rpm * core::f64::consts::TAU / 60.0 / ratio;
    rule(
        wheel <= rated_wheel_rad_s * (1.0 + AGREE_REL),
        &[wheel_k, ratio_k, rpm_k],
        &|| {
            format!(
                "the controller's wheel-speed limit ({} rad/s) exceeds the gearbox's rated input speed through its ratio ({} rad/s = {rpm_k} × 2π/60 / {ratio_k})",
                n(wheel),
                n(rated_wheel_rad_s)
            )
        },
    )?;
    let (low, low_k) = at!(p, control.accel.sensor.window_low_v);
    let (high, high_k) = at!(p, control.accel.sensor.window_high_v);
    rule(low < high, &[low_k, high_k], &|| {
        format!(
            "the accelerometer window low edge ({} V) must be below its high edge ({} V)",
            n(low),
            n(high)
        )
    })?;
    // SIL hardware models (sdu-sil): what the rig would reject or silently clamp.
    let (period, period_k) = at!(p, sil.command_period_s);
    let (tick, tick_k) = at!(p, control.rates.tick_period_s);
    let (timeout, timeout_k) = at!(p, control.command_timeout_s);
    rule(period >= tick, &[period_k, tick_k], &|| {
        format!(
            "the navigation's command period must be at least one controller tick ({} s)",
            n(tick)
        )
    })?;
    rule(period < timeout, &[period_k, timeout_k], &|| {
        format!(
            "the navigation's command period must be shorter than the command timeout ({} s), or every period would be a lost link",
            n(timeout)
        )
    })?;
    let (travel, travel_k) = at!(p, unit.plunger.travel_m);
    let (lead, lead_k) = at!(p, unit.plunger.lead_m);
    let (steps, steps_k) = at!(p, unit.plunger.steps_per_rev);
    let (start, start_k) = at!(p, sil.plunger_start_steps);
    let travel_steps = (travel / (lead / steps) + 1e-9).floor();
    rule(
        start <= travel_steps,
        &[start_k, travel_k, lead_k, steps_k],
        &|| {
            format!(
                "the plunger's power-up position must lie on its travel, 0 ..= {travel_steps} steps ({travel_k} / {lead_k} x {steps_k})"
            )
        },
    )?;
    let (brake_low, brake_low_k) = at!(p, sil.vec200.brake_low_n_m);
    let (brake_high, brake_high_k) = at!(p, sil.vec200.brake_high_n_m);
    rule(
        brake_low <= brake_high,
        &[brake_low_k, brake_high_k],
        &|| {
            format!(
                "brake LOW must not brake harder than brake HIGH ({} N·m)",
                n(brake_high)
            )
        },
    )?;
    // The register map as a whole (sdu-io): every point in the register space, none on
    // another, the images apart.
    if map && let Err(e) = p.io.map.validate() {
        return Err(Violation::Map(e.to_string()));
    }
    Ok(())
}
