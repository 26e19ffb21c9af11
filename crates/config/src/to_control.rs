//! Conversion of an effective [`Config`] into the controller's parameters (`sdu-control`).
//!
//! The four units are identical. Values the controller shares with the twin come from the
//! twin's keys (orifice and oil: `strut.oleo.*`, `oil.*`; plunger and stepper: `plunger.*`,
//! `stepper.*`, including `stepper.accel_steps_per_s2` as the plunger's step-rate ramp; pot scale: `pot.travel_m / pot.full_scale_v`; levelling target:
//! `strut.oleo.static_stroke_m`; geometry: `unit.wheel_radius_m`, `vehicle.wheelbase_m`,
//! `vehicle.track_m`; limits: `vehicle.max_speed_m_s`, and `vehicle.max_speed_m_s /
//! vehicle.accel_time_s` as the acceleration; hall: `drive.gearbox.ratio`; throttle:
//! [`THROTTLE_DIVIDER`] × `drive.controller.throttle_max_v`; `unit.motion_ratio`); the rest
//! from the `control.*` keys. The result is checked with
//! [`sdu_control::VehicleParams::validate`]; its errors are mapped back onto the keys.

use crate::schema::fmt_num;
use crate::{Config, ConfigError, Location, schema};
use sdu_control::conditioning::{AccelParams, HallParams, PotParams};
use sdu_control::damping::{
    Add, ContinuousSkyhook, DampingLaw, Groundhook, LimitedRelativeDisplacement, ModifiedSkyhook,
    OnOffSkyhook, OrificeParams, Passive, PlungerParams, ShAdd,
};
use sdu_control::drive::{MecanumGeometry, TwistLimits, WheelDriveParams};
use sdu_control::fault::BlinkParams;
use sdu_control::levelling::LevellingParams;
use sdu_control::rates::Rates;
use sdu_control::{UnitParams, VehicleParams};

/// The PLC's 0–10 V throttle output reaches the VEC200's 0–5 V input through a ½ divider
/// (thesis §7.3.1): the controller's full scale is this × `drive.controller.throttle_max_v`.
pub const THROTTLE_DIVIDER: f64 = 2.0;

impl Config {
    /// The controller parameters: four identical units built from the `control.*` keys and
    /// the shared keys (module docs), checked with
    /// [`VehicleParams::validate`](sdu_control::VehicleParams::validate). A rejected value
    /// is reported as [`ConfigError::Controller`] naming the key(s) it comes from, where
    /// they were set, and what is allowed.
    pub fn to_control(&self) -> Result<VehicleParams, ConfigError> {
        let p = build(self)?;
        p.validate()
            .map_err(|e| controller_error(self, &e, &p.units[0].law))?;
        Ok(p)
    }
}

/// The damping law named by `control.damping.law`, with its `control.damping.*` values.
fn law(c: &Config) -> Result<DampingLaw, ConfigError> {
    let g = |k: &'static str| c.get(k);
    let high_n_s_per_m = g("control.damping.high_n_s_per_m")?;
    let low_n_s_per_m = g("control.damping.low_n_s_per_m")?;
    Ok(match c.choice("control.damping.law")? {
        "passive" => DampingLaw::Passive(Passive {
            opening: g("control.damping.passive_opening")?,
        }),
        "limited-relative-displacement" => {
            DampingLaw::LimitedRelativeDisplacement(LimitedRelativeDisplacement {
                threshold_m: g("control.damping.threshold_m")?,
                high_n_s_per_m,
                low_n_s_per_m,
            })
        }
        "on-off-skyhook" => DampingLaw::OnOffSkyhook(OnOffSkyhook {
            high_n_s_per_m,
            low_n_s_per_m,
        }),
        "continuous-skyhook" => DampingLaw::ContinuousSkyhook(ContinuousSkyhook {
            sky_n_s_per_m: g("control.damping.sky_n_s_per_m")?,
            min_n_s_per_m: low_n_s_per_m,
            max_n_s_per_m: g("control.damping.max_n_s_per_m")?,
        }),
        "modified-skyhook" => DampingLaw::ModifiedSkyhook(ModifiedSkyhook {
            high_n_s_per_m,
            low_n_s_per_m,
        }),
        "groundhook" => DampingLaw::Groundhook(Groundhook {
            high_n_s_per_m,
            low_n_s_per_m,
        }),
        "add" => DampingLaw::Add(Add {
            high_n_s_per_m,
            low_n_s_per_m,
        }),
        "sh-add" => DampingLaw::ShAdd(ShAdd {
            high_n_s_per_m,
            low_n_s_per_m,
            crossover_hz: g("control.damping.crossover_hz")?,
        }),
        // The schema admits only the names above (a test builds every one).
        _ => return Err(ConfigError::Missing("control.damping.law")),
    })
}

/// Build the parameters without the controller's own checks. Integer keys are whole and
/// inside the target type by their schema ranges.
fn build(c: &Config) -> Result<VehicleParams, ConfigError> {
    let g = |k: &'static str| c.get(k);
    let rates = Rates {
        tick_period_s: g("control.rates.tick_period_s")?,
        drive_divider: g("control.rates.drive_divider")? as u32,
        levelling_divider: g("control.rates.levelling_divider")? as u32,
        overrun_factor: g("control.rates.overrun_factor")?,
        persistent_overruns: g("control.rates.persistent_overruns")? as u32,
    };
    let accel = if c.flag("control.accel.fitted")? {
        let (low, high) = (
            g("control.accel.window_low_v")?,
            g("control.accel.window_high_v")?,
        );
        if low >= high {
            let keys = ["control.accel.window_low_v", "control.accel.window_high_v"];
            return Err(ConfigError::Inconsistent {
                at: c.blame(&keys),
                keys: keys.to_vec(),
                message: format!(
                    "the accelerometer window low edge ({} V) must be below its high edge ({} V)",
                    fmt_num(low),
                    fmt_num(high)
                ),
            });
        }
        Some(AccelParams {
            zero_v: g("control.accel.zero_v")?,
            sensitivity_v_per_m_s2: g("control.accel.sensitivity_v_per_m_s2")?,
            window_low_v: low,
            window_high_v: high,
            window_samples: g("control.accel.window_samples")? as u16,
            high_pass_tau_s: g("control.accel.high_pass_tau_s")?,
            jerk_tau_s: g("control.accel.jerk_tau_s")?,
            velocity_tau_s: g("control.accel.velocity_tau_s")?,
        })
    } else {
        None
    };
    let unit = UnitParams {
        rates,
        pot: PotParams {
            stroke_per_volt_m_per_v: g("pot.travel_m")? / g("pot.full_scale_v")?,
            zero_stroke_v: g("control.pot.zero_stroke_v")?,
            open_below_v: g("control.pot.open_below_v")?,
            short_above_v: g("control.pot.short_above_v")?,
            window_samples: g("control.pot.window_samples")? as u16,
            max_stroke_rate_m_s: g("control.pot.max_stroke_rate_m_s")?,
            jump_noise_m: g("control.pot.jump_noise_m")?,
            implausible_samples: g("control.pot.implausible_samples")? as u16,
            rate_filter_tau_s: g("control.pot.rate_filter_tau_s")?,
        },
        accel,
        hall: HallParams {
            edges_per_motor_rev: g("control.hall.edges_per_motor_rev")?,
            gear_ratio: g("drive.gearbox.ratio")?,
            window_periods: g("control.hall.window_periods")? as usize,
        },
        orifice: OrificeParams {
            piston_radius_m: g("strut.oleo.inner_radius_m")?,
            orifice_radius_m: g("strut.oleo.orifice_radius_m")?,
            orifice_length_m: g("strut.oleo.orifice_length_m")?,
            discharge_coefficient: g("strut.oleo.discharge_coefficient")?,
            oil_density_kg_m3: g("oil.density_kg_m3")?,
            oil_kinematic_viscosity_m2_s: g("oil.kinematic_viscosity_m2_s")?,
            min_area_fraction: g("plunger.min_area_fraction")?,
        },
        plunger: PlungerParams {
            lead_m: g("plunger.lead_m")?,
            steps_per_rev: g("stepper.steps_per_rev")? as u32,
            travel_m: g("plunger.travel_m")?,
            max_rate_steps_per_s: g("stepper.max_rate_steps_per_s")?,
            accel_steps_per_s2: g("stepper.accel_steps_per_s2")?,
            start_stop_rate_steps_per_s: g("control.plunger.start_stop_rate_steps_per_s")?,
            homing_rate_steps_per_s: g("control.plunger.homing_rate_steps_per_s")?,
            homing_margin_steps: g("control.plunger.homing_margin_steps")? as u32,
            monitor_period_steps: g("control.plunger.monitor_period_steps")? as u32,
            monitor_mismatch_ticks: g("control.plunger.monitor_mismatch_ticks")? as u16,
        },
        law: law(c)?,
        fail_safe_opening: g("control.damping.fail_safe_opening")?,
        motion_ratio: g("unit.motion_ratio")?,
        levelling: LevellingParams {
            target_stroke_m: g("strut.oleo.static_stroke_m")?,
            filter_tau_s: g("control.levelling.filter_tau_s")?,
            deadband_m: g("control.levelling.deadband_m")?,
            settle_band_m: g("control.levelling.settle_band_m")?,
            confirm_s: g("control.levelling.confirm_s")?,
            fill_s_per_m: g("control.levelling.fill_s_per_m")?,
            vent_s_per_m: g("control.levelling.vent_s_per_m")?,
            min_on_s: g("control.levelling.min_on_s")?,
            max_on_s: g("control.levelling.max_on_s")?,
            min_off_s: g("control.levelling.min_off_s")?,
            timeout_s: g("control.levelling.timeout_s")?,
        },
        wheel: WheelDriveParams {
            max_wheel_speed_rad_s: g("control.wheel.max_wheel_speed_rad_s")?,
            throttle_full_scale_v: THROTTLE_DIVIDER * g("drive.controller.throttle_max_v")?,
            kp_per_rad_s: g("control.wheel.kp_per_rad_s")?,
            ki_per_rad: g("control.wheel.ki_per_rad")?,
            rolling_feedforward: g("control.wheel.rolling_feedforward")?,
            standstill_rad_s: g("control.wheel.standstill_rad_s")?,
            brake_threshold: g("control.wheel.brake_threshold")?,
            reverse_mounting: c.flag("control.wheel.reverse_mounting")?,
        },
        blink: BlinkParams {
            min_phase_s: g("control.blink.min_phase_s")?,
            burst_gap_s: g("control.blink.burst_gap_s")?,
            steady_on_s: g("control.blink.steady_on_s")?,
            clear_after_s: g("control.blink.clear_after_s")?,
        },
        stepper_alarm_samples: g("control.stepper_alarm_samples")? as u16,
    };
    let max_speed_m_s = g("vehicle.max_speed_m_s")?;
    Ok(VehicleParams {
        rates,
        geometry: MecanumGeometry {
            wheel_radius_m: g("unit.wheel_radius_m")?,
            wheelbase_m: g("vehicle.wheelbase_m")?,
            track_m: g("vehicle.track_m")?,
        },
        limits: TwistLimits {
            max_speed_m_s,
            accel_m_s2: max_speed_m_s / g("vehicle.accel_time_s")?,
            stop_decel_m_s2: g("control.limits.stop_decel_m_s2")?,
            max_yaw_rate_rad_s: g("control.limits.max_yaw_rate_rad_s")?,
            yaw_accel_rad_s2: g("control.limits.yaw_accel_rad_s2")?,
            degraded_speed_m_s: g("control.limits.degraded_speed_m_s")?,
        },
        command_timeout_s: g("control.command_timeout_s")?,
        units: [unit; 4],
    })
}

/// The configuration keys a controller parameter (as `validate` names it) is built from.
/// Empty for a name this table does not know (the message then names the parameter).
fn keys_of(name: &str, law: &DampingLaw) -> &'static [&'static str] {
    let continuous = matches!(law, DampingLaw::ContinuousSkyhook(_));
    match name {
        "rates.tick_period_s" => &["control.rates.tick_period_s"],
        "rates.drive_divider" => &["control.rates.drive_divider"],
        "rates.levelling_divider" => &["control.rates.levelling_divider"],
        "rates.overrun_factor" => &["control.rates.overrun_factor"],
        "rates.persistent_overruns" => &["control.rates.persistent_overruns"],
        "pot.stroke_per_volt_m_per_v" => &["pot.travel_m", "pot.full_scale_v"],
        "pot.zero_stroke_v" => &["control.pot.zero_stroke_v"],
        "pot.open_below_v" => &["control.pot.open_below_v", "control.pot.short_above_v"],
        "pot.short_above_v" => &["control.pot.short_above_v", "control.pot.open_below_v"],
        "pot.window_samples" => &["control.pot.window_samples"],
        "pot.max_stroke_rate_m_s" => &["control.pot.max_stroke_rate_m_s"],
        "pot.jump_noise_m" => &["control.pot.jump_noise_m"],
        "pot.implausible_samples" => &["control.pot.implausible_samples"],
        "pot.rate_filter_tau_s" => &["control.pot.rate_filter_tau_s"],
        "accel.zero_v" => &["control.accel.zero_v"],
        "accel.sensitivity_v_per_m_s2" => &["control.accel.sensitivity_v_per_m_s2"],
        "accel.window_low_v" => &["control.accel.window_low_v"],
        "accel.window_high_v" => &["control.accel.window_high_v"],
        "accel.window_samples" => &["control.accel.window_samples"],
        "accel.high_pass_tau_s" => &["control.accel.high_pass_tau_s"],
        "accel.jerk_tau_s" => &["control.accel.jerk_tau_s"],
        "accel.velocity_tau_s" => &["control.accel.velocity_tau_s"],
        "hall.edges_per_motor_rev" => &["control.hall.edges_per_motor_rev"],
        "hall.gear_ratio" => &["drive.gearbox.ratio"],
        "hall.window_periods" => &["control.hall.window_periods"],
        "orifice.piston_radius_m" => &["strut.oleo.inner_radius_m"],
        "orifice.orifice_radius_m" => &["strut.oleo.orifice_radius_m", "strut.oleo.inner_radius_m"],
        "orifice.orifice_length_m" => &["strut.oleo.orifice_length_m"],
        "orifice.discharge_coefficient" => &["strut.oleo.discharge_coefficient"],
        "orifice.oil_density_kg_m3" => &["oil.density_kg_m3"],
        "orifice.oil_kinematic_viscosity_m2_s" => &["oil.kinematic_viscosity_m2_s"],
        "orifice.min_area_fraction" => &["plunger.min_area_fraction"],
        "plunger.lead_m" => &["plunger.lead_m"],
        "plunger.steps_per_rev" => &["stepper.steps_per_rev"],
        "plunger.travel_m" => &["plunger.travel_m"],
        "plunger.travel_steps" => &[
            "plunger.travel_m",
            "plunger.lead_m",
            "stepper.steps_per_rev",
        ],
        "plunger.max_rate_steps_per_s" => &["stepper.max_rate_steps_per_s"],
        "plunger.accel_steps_per_s2" => &["stepper.accel_steps_per_s2"],
        "plunger.start_stop_rate_steps_per_s" => &["control.plunger.start_stop_rate_steps_per_s"],
        "plunger.homing_rate_steps_per_s" => &["control.plunger.homing_rate_steps_per_s"],
        "plunger.homing_margin_steps" => &["control.plunger.homing_margin_steps"],
        "plunger.monitor_period_steps" => &["control.plunger.monitor_period_steps"],
        "plunger.monitor_mismatch_ticks" => &["control.plunger.monitor_mismatch_ticks"],
        "fail_safe_opening" => &[
            "control.damping.fail_safe_opening",
            "plunger.min_area_fraction",
        ],
        "motion_ratio" => &["unit.motion_ratio"],
        "stepper_alarm_samples" => &["control.stepper_alarm_samples"],
        "levelling.target_stroke_m" => &["strut.oleo.static_stroke_m"],
        "levelling.filter_tau_s" => &["control.levelling.filter_tau_s"],
        "levelling.deadband_m" => &["control.levelling.deadband_m"],
        "levelling.settle_band_m" => &[
            "control.levelling.settle_band_m",
            "control.levelling.deadband_m",
        ],
        "levelling.confirm_s" => &["control.levelling.confirm_s"],
        "levelling.fill_s_per_m" => &["control.levelling.fill_s_per_m"],
        "levelling.vent_s_per_m" => &["control.levelling.vent_s_per_m"],
        "levelling.min_on_s" => &["control.levelling.min_on_s", "control.levelling.max_on_s"],
        "levelling.max_on_s" => &["control.levelling.max_on_s"],
        "levelling.min_off_s" => &["control.levelling.min_off_s"],
        "levelling.timeout_s" => &["control.levelling.timeout_s"],
        "wheel.max_wheel_speed_rad_s" => &["control.wheel.max_wheel_speed_rad_s"],
        "wheel.throttle_full_scale_v" => &["drive.controller.throttle_max_v"],
        "wheel.kp_per_rad_s" => &["control.wheel.kp_per_rad_s"],
        "wheel.ki_per_rad" => &["control.wheel.ki_per_rad"],
        "wheel.rolling_feedforward" => &["control.wheel.rolling_feedforward"],
        "wheel.standstill_rad_s" => &["control.wheel.standstill_rad_s"],
        "wheel.brake_threshold" => &["control.wheel.brake_threshold"],
        "law.opening" => &[
            "control.damping.passive_opening",
            "plunger.min_area_fraction",
        ],
        "law.threshold_m" => &["control.damping.threshold_m"],
        "law.sky_n_s_per_m" => &["control.damping.sky_n_s_per_m"],
        "law.crossover_hz" => &["control.damping.crossover_hz"],
        "law.low_n_s_per_m" if continuous => &[
            "control.damping.low_n_s_per_m",
            "control.damping.max_n_s_per_m",
        ],
        "law.high_n_s_per_m" if continuous => &[
            "control.damping.max_n_s_per_m",
            "control.damping.low_n_s_per_m",
        ],
        "law.low_n_s_per_m" => &[
            "control.damping.low_n_s_per_m",
            "control.damping.high_n_s_per_m",
        ],
        "law.high_n_s_per_m" => &[
            "control.damping.high_n_s_per_m",
            "control.damping.low_n_s_per_m",
        ],
        "geometry.wheel_radius_m" => &["unit.wheel_radius_m"],
        "geometry.wheelbase_m" => &["vehicle.wheelbase_m"],
        "geometry.track_m" => &["vehicle.track_m"],
        "limits.max_speed_m_s" => &["vehicle.max_speed_m_s"],
        "limits.accel_m_s2" => &["vehicle.max_speed_m_s", "vehicle.accel_time_s"],
        "limits.stop_decel_m_s2" => &["control.limits.stop_decel_m_s2"],
        "limits.max_yaw_rate_rad_s" => &["control.limits.max_yaw_rate_rad_s"],
        "limits.yaw_accel_rad_s2" => &["control.limits.yaw_accel_rad_s2"],
        "limits.degraded_speed_m_s" => {
            &["control.limits.degraded_speed_m_s", "vehicle.max_speed_m_s"]
        }
        "command_timeout_s" => &["control.command_timeout_s"],
        _ => &[],
    }
}

/// A controller `ConfigError` as a configuration error naming the key(s).
fn controller_error(c: &Config, e: &sdu_control::ConfigError, law: &DampingLaw) -> ConfigError {
    let quoted = |keys: &[&str]| {
        keys.iter()
            .map(|k| format!("`{k}`"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    match *e {
        sdu_control::ConfigError::OutOfRange {
            name,
            value,
            min,
            max,
        } => {
            let keys = keys_of(name, law);
            let allowed = format!("{} <= value <= {}", fmt_num(min), fmt_num(max));
            let message = match keys.first() {
                // The parameter is the value of the first key itself: name it with its unit.
                Some(k) if c.get(k).ok() == Some(value) => {
                    let unit = schema::find(k).map_or("-", |d| d.unit);
                    format!(
                        "key `{k}` = {} [{unit}] is out of range for the controller; allowed: {allowed} [{unit}] (controller parameter `{name}`{})",
                        fmt_num(value),
                        if keys.len() > 1 {
                            format!(", bound by {}", quoted(&keys[1..]))
                        } else {
                            String::new()
                        }
                    )
                }
                Some(_) => format!(
                    "the controller parameter `{name}` = {} built from {} is out of range; allowed: {allowed}",
                    fmt_num(value),
                    quoted(keys)
                ),
                None => format!(
                    "the controller parameter `{name}` = {} is out of range; allowed: {allowed}",
                    fmt_num(value)
                ),
            };
            ConfigError::Controller {
                at: c.blame(keys),
                keys: keys.to_vec(),
                message,
            }
        }
        sdu_control::ConfigError::LawNeedsAccelerometer { .. } => {
            let keys = ["control.damping.law", "control.accel.fitted"];
            let law = c.choice("control.damping.law").unwrap_or("?");
            ConfigError::Controller {
                at: c.blame(&keys),
                keys: keys.to_vec(),
                message: format!(
                    "key `control.damping.law` = \"{law}\" needs the body accelerometer, but `control.accel.fitted` = false; allowed without it: passive, limited-relative-displacement"
                ),
            }
        }
        sdu_control::ConfigError::Inconsistent { what } => ConfigError::Controller {
            at: Location::Effective,
            keys: Vec::new(),
            message: format!("the controller rejects the parameters: {what}"),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::DAMPING_LAWS;

    fn default() -> Config {
        Config::thesis_default().expect("default")
    }

    fn with(sets: &[&str]) -> Config {
        let mut c = default();
        for s in sets {
            c.set(s).unwrap_or_else(|e| panic!("{s}: {e}"));
        }
        c
    }

    #[test]
    fn defaults_equal_the_thesis_controller() {
        let p = default().to_control().expect("default converts");
        assert_eq!(p, VehicleParams::thesis_default());
    }

    #[test]
    fn every_law_name_builds_its_law_with_the_thesis_values() {
        assert_eq!(DAMPING_LAWS.len(), DampingLaw::ALL_DEFAULTS.len());
        for (name, expected) in DAMPING_LAWS.iter().zip(DampingLaw::ALL_DEFAULTS) {
            let p = with(&[&format!("control.damping.law={name}")])
                .to_control()
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            for u in &p.units {
                assert_eq!(u.law, expected, "{name}");
            }
            // The config name is the controller's name with hyphens.
            assert_eq!(name.replace('-', "_"), expected.name());
        }
    }

    #[test]
    fn set_and_overlay_change_the_right_fields() {
        let c = with(&[
            "control.damping.law=sh-add",
            "control.damping.crossover_hz=2.5",
            "control.damping.high_n_s_per_m=8000",
            "control.wheel.reverse_mounting=true",
            "control.rates.drive_divider=20",
            "vehicle.max_speed_m_s=1.0",
            "vehicle.accel_time_s=4",
            "drive.gearbox.ratio=25",
            "drive.controller.throttle_max_v=4",
            "strut.oleo.static_stroke_m=0.03",
            "stepper.steps_per_rev=400",
        ]);
        let p = c.to_control().expect("valid");
        let t = VehicleParams::thesis_default();
        assert_eq!(p.rates.drive_divider, 20);
        assert_eq!(p.limits.max_speed_m_s, 1.0);
        assert_eq!(p.limits.accel_m_s2, 0.25);
        for u in &p.units {
            assert_eq!(u.rates, p.rates);
            assert_eq!(
                u.law,
                DampingLaw::ShAdd(ShAdd {
                    high_n_s_per_m: 8000.0,
                    low_n_s_per_m: 0.0,
                    crossover_hz: 2.5
                })
            );
            assert!(u.wheel.reverse_mounting);
            assert_eq!(u.hall.gear_ratio, 25.0);
            assert_eq!(u.wheel.throttle_full_scale_v, 8.0);
            assert_eq!(u.levelling.target_stroke_m, 0.03);
            assert_eq!(u.plunger.steps_per_rev, 400);
            // Untouched fields keep the thesis values.
            assert_eq!(u.pot, t.units[0].pot);
            assert_eq!(u.orifice, t.units[0].orifice);
            assert_eq!(u.blink, t.units[0].blink);
        }
        // A file overlay: a table of control keys.
        let mut c = default();
        c.overlay_str(
            "ctl.toml",
            "[control.damping]\nlaw = \"passive\"\npassive_opening = 0.5\n\n[control.accel]\nfitted = false\n\n[control.levelling]\ntimeout_s = 60.0\n",
        )
        .expect("overlay loads");
        let p = c.to_control().expect("valid");
        for u in &p.units {
            assert_eq!(u.law, DampingLaw::Passive(Passive { opening: 0.5 }));
            assert_eq!(u.accel, None);
            assert_eq!(u.levelling.timeout_s, 60.0);
        }
    }

    #[test]
    fn a_value_the_controller_rejects_names_the_key_and_the_allowed_range() {
        // Inside the schema's range, above the controller's bound short_above_v.
        let e = with(&["control.pot.open_below_v=9.9"])
            .to_control()
            .expect_err("open above short");
        let m = e.to_string();
        assert!(
            m.contains("--set control.pot.open_below_v=9.9")
                && m.contains("key `control.pot.open_below_v` = 9.9 [V]")
                && m.contains("0 <= value <= 9.75"),
            "{m}"
        );
        // A derived value names the key it comes from.
        let e = with(&["drive.controller.throttle_max_v=6"])
            .to_control()
            .expect_err("12 V at the PLC");
        let m = e.to_string();
        assert!(
            m.contains("--set drive.controller.throttle_max_v=6")
                && m.contains("`wheel.throttle_full_scale_v` = 12")
                && m.contains("`drive.controller.throttle_max_v`")
                && m.contains("0.1 <= value <= 10"),
            "{m}"
        );
        // Continuous skyhook: the low state is bound by the ceiling `max_n_s_per_m`.
        let e = with(&[
            "control.damping.law=continuous-skyhook",
            "control.damping.max_n_s_per_m=5000",
            "control.damping.low_n_s_per_m=6000",
        ])
        .to_control()
        .expect_err("low above max");
        let m = e.to_string();
        assert!(
            m.contains("--set control.damping.low_n_s_per_m=6000")
                && m.contains("`control.damping.low_n_s_per_m` = 6000")
                && m.contains("`control.damping.max_n_s_per_m`"),
            "{m}"
        );
        // The speed limit of the twin's key, above the controller's 10 m/s.
        let e = with(&["vehicle.max_speed_m_s=15"])
            .to_control()
            .expect_err("too fast for the controller");
        assert!(
            e.to_string().contains("key `vehicle.max_speed_m_s` = 15"),
            "{e}"
        );
    }

    #[test]
    fn a_law_without_its_accelerometer_names_both_keys() {
        let e = with(&["control.accel.fitted=false"])
            .to_control()
            .expect_err("on-off skyhook needs the accelerometer");
        let m = e.to_string();
        assert!(
            m.contains("--set control.accel.fitted=false")
                && m.contains("`control.damping.law` = \"on-off-skyhook\"")
                && m.contains("passive, limited-relative-displacement"),
            "{m}"
        );
        let p = with(&[
            "control.accel.fitted=false",
            "control.damping.law=limited-relative-displacement",
        ])
        .to_control()
        .expect("no accelerometer needed");
        assert!(p.units.iter().all(|u| u.accel.is_none()));
    }

    #[test]
    fn a_crossed_accelerometer_window_is_rejected() {
        let e = with(&["control.accel.window_low_v=9.8"])
            .to_control()
            .expect_err("low above high");
        assert!(
            matches!(&e, ConfigError::Inconsistent { keys, .. } if keys.contains(&"control.accel.window_high_v")),
            "{e}"
        );
    }

    #[test]
    fn every_control_key_is_used() {
        // Changing a control.* key to another allowed value changes the parameters.
        let base = default().to_control().expect("default");
        for d in crate::SCHEMA
            .iter()
            .filter(|d| d.key.starts_with("control."))
        {
            let v = default().get(d.key).expect("key");
            let other = match d.kind {
                crate::Kind::Boolean => 1.0 - v,
                crate::Kind::Choice => (v + 1.0) % (d.range.max + 1.0),
                _ if d.range.contains(v + 1.0) => v + 1.0,
                _ if v != 0.0 && d.range.contains(v * 0.5) => v * 0.5,
                _ => d.range.min + if d.range.min_exclusive { 1e-3 } else { 0.0 },
            };
            let text = match d.kind {
                crate::Kind::Choice => d.range.name_of(other).unwrap_or("?").to_string(),
                crate::Kind::Boolean => (other != 0.0).to_string(),
                crate::Kind::Integer => format!("{}", other as i64),
                crate::Kind::Real => format!("{other:?}"),
            };
            let mut c = default();
            c.set(&format!("{}={text}", d.key))
                .unwrap_or_else(|e| panic!("{}: {e}", d.key));
            // Law-specific values only matter for their law.
            let law = match d.key {
                "control.damping.threshold_m" => Some("limited-relative-displacement"),
                "control.damping.sky_n_s_per_m" | "control.damping.max_n_s_per_m" => {
                    Some("continuous-skyhook")
                }
                "control.damping.crossover_hz" => Some("sh-add"),
                "control.damping.passive_opening" => Some("passive"),
                _ => None,
            };
            let (changed, reference) = match law {
                Some(l) => {
                    c.set(&format!("control.damping.law={l}")).expect("law");
                    let r = with(&[&format!("control.damping.law={l}")])
                        .to_control()
                        .expect("law");
                    (c.to_control(), r)
                }
                None => (c.to_control(), base),
            };
            match changed {
                Ok(p) => assert!(p != reference, "{} has no effect", d.key),
                // A value the controller rejects is used too.
                Err(ConfigError::Controller { .. }) => {}
                Err(e) => panic!("{}: {e}", d.key),
            }
        }
    }
}
