//! Loader tests: defaults, layering, messages, the controller built from the tree.

use super::*;
use sdu_control::VehicleParams;
use sdu_control::damping::{DampingLaw, Passive, ShAdd};

#[test]
fn default_has_every_schema_key_and_nothing_else() {
    let c = Config::thesis_default().expect("embedded default must load");
    assert_eq!(c.origins.len(), keys::all().len());
    assert_eq!(c.number("unit.sprung_mass_kg"), Some(250.0));
    assert_eq!(c.origin("unit.sprung_mass_kg"), Some(&Origin::Default));
}

#[test]
fn every_default_line_names_its_source() {
    // Each value line of the embedded file carries a comment with the unit and the source.
    for line in THESIS_UNIT_TOML.lines() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') || l.starts_with('[') {
            continue;
        }
        let comment = l.split_once('#').map(|(_, c)| c).unwrap_or("");
        assert!(
            comment.contains("thesis")
                || comment.contains("assumed")
                || comment.contains("SPEC")
                || comment.contains("ISO")
                || comment.contains("Modbus")
                || comment.contains("S7-1200")
                || comment.contains("Siemens"),
            "line without source: {l}"
        );
    }
}

/// `configs/thesis-unit.toml` is generated from the declarations: it must be what they
/// give today. `SDU_REGEN_THESIS_UNIT=1` writes it instead (`scripts/regen-thesis-unit.sh`).
#[test]
fn the_embedded_file_is_generated_from_the_declarations() {
    let generated = crate::generate::thesis_unit_toml();
    if std::env::var_os("SDU_REGEN_THESIS_UNIT").is_some() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/thesis-unit.toml");
        std::fs::write(path, &generated).expect("write thesis-unit.toml");
        return;
    }
    if generated != THESIS_UNIT_TOML {
        let first = generated
            .lines()
            .zip(THESIS_UNIT_TOML.lines())
            .position(|(a, b)| a != b)
            .map_or(
                generated
                    .lines()
                    .count()
                    .min(THESIS_UNIT_TOML.lines().count()),
                |i| i,
            );
        panic!(
            "configs/thesis-unit.toml differs from the declarations from line {}: run scripts/regen-thesis-unit.sh\n  declared: {:?}\n  file:     {:?}",
            first + 1,
            generated.lines().nth(first),
            THESIS_UNIT_TOML.lines().nth(first)
        );
    }
}

/// The embedded file, loaded as any file onto an empty tree, gives exactly the declared
/// defaults: every key present, each value bit for bit.
#[test]
fn the_embedded_file_loads_to_the_declared_defaults() {
    let mut c = Config {
        params: SduParams::default(),
        origins: BTreeMap::new(),
        file_layers: BTreeMap::new(),
        overlays: 0,
        warnings: Vec::new(),
    };
    c.overlay_toml(EMBEDDED_NAME, THESIS_UNIT_TOML)
        .expect("the embedded file loads");
    assert_eq!(c.origins.len(), keys::all().len(), "every key in the file");
    let thesis = SduParams::THESIS;
    for k in keys::all() {
        let (a, b) = (
            sdu_params::get(&c.params, &k.key),
            sdu_params::get(&thesis, &k.key),
        );
        match (a, b) {
            (Some(Value::Real(x)), Some(Value::Real(y))) => {
                assert_eq!(
                    x.to_bits(),
                    y.to_bits(),
                    "{}: file {x}, declared {y}",
                    k.key
                )
            }
            _ => assert_eq!(a, b, "{}", k.key),
        }
    }
    // And the default configuration is the declared tree.
    let d = Config::thesis_default().expect("default");
    assert_eq!(d.params, thesis);
    sdu_params::check_ranges(&thesis).expect("every declared default in its range");
}

/// The values the controller and the design tools take from the unit (`#[param(skip)]`
/// fields, `PlantValues`) are, in their declared defaults, what the loader builds from the
/// unit's defaults: the repeated thesis values cannot drift apart.
#[test]
fn the_shared_defaults_are_the_units() {
    let c = Config::thesis_default().expect("default");
    assert_eq!(c.plant_values(), sdu_control::config::PlantValues::THESIS);
    assert_eq!(
        c.to_control().expect("controller"),
        sdu_control::VehicleParams::THESIS
    );
    assert_eq!(
        c.design_inputs(),
        sdu_design::inputs::DesignInputs::THESIS,
        "the design inputs' shared fields"
    );
    assert_eq!(
        c.params().control,
        sdu_control::config::ControlParams::THESIS
    );
}

#[test]
fn show_round_trips() {
    let mut c = Config::thesis_default().expect("default");
    for s in [
        "unit.sprung_mass_kg=180",
        "control.damping.law=sh-add",
        "control.accel.fitted=false",
        "control.wheel.reverse_mounting=true",
        "control.hall.window_periods=8",
        "vehicle.cg_offset_x_m=0.05",
    ] {
        c.set(s).unwrap_or_else(|e| panic!("{s}: {e}"));
    }
    let text = c.to_toml(false);
    for line in [
        "law = \"sh-add\"",
        "fitted = false",
        "reverse_mounting = true",
        "window_periods = 8",
    ] {
        assert!(text.contains(line), "show lacks `{line}`");
    }
    // From the shown text alone (a fresh default overlaid, and the text as the only file).
    let mut d = Config::thesis_default().expect("default");
    d.overlay_str("shown.toml", &text)
        .expect("shown config must load back");
    for k in c.iter() {
        assert_eq!(d.get(k), c.get(k), "{k}");
        assert_eq!(d.value_text(k), c.value_text(k), "{k}");
    }
    assert_eq!(d.params(), c.params());
    assert_eq!(
        d.value_text("control.damping.law").as_deref(),
        Some("\"sh-add\"")
    );
    assert_eq!(d.get("control.accel.fitted"), Some(Value::Boolean(false)));
}

#[test]
fn choice_and_boolean_values() {
    let mut c = Config::thesis_default().expect("default");
    assert_eq!(c.choice("control.damping.law"), Some("on-off-skyhook"));
    assert_eq!(c.get("control.damping.law"), Some(Value::Choice(2)));
    assert_eq!(c.flag("control.accel.fitted"), Some(true));
    // Quoted on --set works as well as bare.
    c.set("control.damping.law=\"groundhook\"")
        .expect("quoted name");
    assert_eq!(c.choice("control.damping.law"), Some("groundhook"));
    c.set("control.damping.law=add").expect("bare name");
    assert_eq!(c.choice("control.damping.law"), Some("add"));
    // Accessors of the wrong kind are refused, not guessed.
    assert!(c.choice("control.accel.fitted").is_none());
    assert!(c.flag("control.damping.law").is_none());
    assert!(c.choice("vehicle.mass_kg").is_none());
    // Every choice key's range lists its names.
    let d = keys::find("control.damping.law").expect("key");
    assert_eq!(
        d.leaf.allowed().to_string(),
        "one of passive, limited-relative-displacement, on-off-skyhook, continuous-skyhook, modified-skyhook, groundhook, add, sh-add"
    );
}

#[test]
fn a_bad_choice_names_the_place_the_key_and_the_allowed_names() {
    let mut c = Config::thesis_default().expect("default");
    let e = c
        .overlay_str(
            "my.toml",
            "[control]\n\n[control.damping]\nlaw = \"skyhook\"\n",
        )
        .expect_err("not a law");
    let m = e.to_string();
    assert!(matches!(e, ConfigError::BadChoice { .. }), "{m}");
    assert!(
        m.starts_with("my.toml:4: key `control.damping.law` = \"skyhook\" is not allowed")
            && m.contains("allowed: one of passive, limited-relative-displacement, on-off-skyhook")
            && m.contains("sh-add"),
        "{m}"
    );
    let e = c.set("control.damping.law=skyhook").expect_err("not a law");
    let m = e.to_string();
    assert!(
        m.starts_with("--set control.damping.law=skyhook: key `control.damping.law`")
            && m.contains("on-off-skyhook"),
        "{m}"
    );
    // A number is not a name, and a law is not a number.
    let e = c
        .overlay_str("my.toml", "[control.damping]\nlaw = 2\n")
        .expect_err("a number");
    let m = e.to_string();
    assert!(
        m.contains("my.toml:2") && m.contains("must be a name") && m.contains("sh-add"),
        "{m}"
    );
    let e = c.set("control.accel.fitted=1").expect_err("not a boolean");
    let m = e.to_string();
    assert!(
        m.contains("`control.accel.fitted` must be true or false"),
        "{m}"
    );
    let e = c
        .set("control.damping.high_n_s_per_m=\"high\"")
        .expect_err("a string");
    assert!(e.to_string().contains("must be a number"), "{e}");
    // The failed calls left the configuration unchanged.
    assert_eq!(c.choice("control.damping.law"), Some("on-off-skyhook"));
}

#[test]
fn an_out_of_range_control_value_names_the_key_and_the_range() {
    let mut c = Config::thesis_default().expect("default");
    let e = c
        .set("control.rates.tick_period_s=0.5")
        .expect_err("2 Hz is too slow");
    let m = e.to_string();
    assert!(
            m.starts_with("--set control.rates.tick_period_s=0.5: key `control.rates.tick_period_s` = 0.5 [s] is out of range")
                && m.contains("1e-5 <= value <= 0.1"),
            "{m}"
        );
    let e = c
        .overlay_str("v.toml", "[vehicle]\nslip_utilisation = 1.5\n")
        .expect_err("above 1");
    let m = e.to_string();
    assert!(
        m.starts_with("v.toml:2: key `vehicle.slip_utilisation` = 1.5")
            && m.contains("0 < value <= 1"),
        "{m}"
    );
    let e = c
        .set("control.hall.window_periods=9")
        .expect_err("above HALL_WINDOW_MAX");
    assert!(e.to_string().contains("1 <= value <= 8"), "{e}");
}

#[test]
fn twin_keys_reach_the_model() {
    let mut c = Config::thesis_default().expect("default");
    for s in [
        "vehicle.cg_offset_y_m=-0.1",
        "vehicle.body_width_m=0.9",
        "unit.wheel_inertia_kg_m2=0.03",
        "unit.static_friction=0.5",
        "drive.gearbox.blend_speed_rad_s=0.2",
        "drive.motor.rotor_inertia_kg_m2=2e-3",
    ] {
        c.set(s).unwrap_or_else(|e| panic!("{s}: {e}"));
    }
    let p = c.unit();
    assert_eq!(p.vehicle.cg_offset_y_m, -0.1);
    assert_eq!(p.vehicle.body_width_m, 0.9);
    assert_eq!(p.wheel.inertia_kg_m2, 0.03);
    assert_eq!(p.wheel.static_friction, 0.5);
    assert_eq!(p.drive.gearbox_blend_speed_rad_s, 0.2);
    assert_eq!(p.drive.motor_rotor_inertia_kg_m2, 2e-3);
    // Untouched keys keep their defaults.
    assert_eq!(p.vehicle.cg_offset_x_m, 0.0);
    assert_eq!(p.drive.gearbox_ratio, 20.0);
}

#[test]
fn number_texts() {
    assert_eq!(parse_number_text("43_200", true, 10), Some(43200.0));
    assert_eq!(parse_number_text("10", true, 16), Some(16.0));
    assert_eq!(parse_number_text("1F4", true, 16), Some(500.0));
    assert_eq!(parse_number_text("17", true, 8), Some(15.0));
    assert_eq!(
        parse_number_text("99999999999999999999", true, 10),
        Some(1e20)
    );
    assert_eq!(parse_number_text("-5", true, 10), Some(-5.0));
    assert_eq!(parse_number_text("3.2e-5", false, 10), Some(3.2e-5));
    assert!(parse_number_text("nan", false, 10).is_some_and(f64::is_nan));
    assert!(parse_number_text("+inf", false, 10).is_some_and(f64::is_infinite));
}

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
    assert_eq!(p, VehicleParams::THESIS);
}

#[test]
fn every_law_name_builds_its_law_with_the_thesis_values() {
    assert_eq!(
        <sdu_control::config::LawName as sdu_params::Choice>::NAMES.len(),
        DampingLaw::ALL_DEFAULTS.len()
    );
    for (name, expected) in <sdu_control::config::LawName as sdu_params::Choice>::NAMES
        .iter()
        .zip(DampingLaw::ALL_DEFAULTS)
    {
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
        "control.wheel.max_wheel_speed_rad_s=12",
        "drive.gearbox.ratio=25",
        "drive.controller.throttle_max_v=4",
        "strut.oleo.static_stroke_m=0.03",
        "stepper.steps_per_rev=400",
    ]);
    let p = c.to_control().expect("valid");
    let t = VehicleParams::THESIS;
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
    // A hardware value outside what the controller needs is refused at load, by the one
    // declared range (12 V at the PLC through the ½ divider).
    let e = default()
        .set("drive.controller.throttle_max_v=6")
        .expect_err("above 5 V");
    assert!(e.to_string().contains("0.05 <= value <= 5 [V]"), "{e}");
    // Built in code, the controller's own validation holds it to the same range.
    let c = default();
    let mut plant = c.plant_values();
    plant.orifice.discharge_coefficient = 0.05;
    let err = sdu_control::VehicleParams::from_control(&c.params().control, &plant)
        .validate()
        .expect_err("Cd below 0.1");
    assert!(
        matches!(
            err,
            sdu_control::ConfigError::Declared {
                group: sdu_control::Group::Plant,
                key: "discharge_coefficient",
                ..
            }
        ),
        "{err:?}"
    );
    assert!(
        default()
            .set("strut.oleo.discharge_coefficient=0.05")
            .is_err()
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
    // The speed limit: one range for the twin and the controller.
    let e = default()
        .set("vehicle.max_speed_m_s=15")
        .expect_err("too fast for the controller");
    assert!(
        e.to_string().contains(
            "key `vehicle.max_speed_m_s` = 15 [m/s] is out of range; allowed: 0 < value <= 10"
        ),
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
    let e = default()
        .set("control.accel.window_low_v=9.8")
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
    for d in keys::all().iter().filter(|d| d.key.starts_with("control.")) {
        let v = default().number(&d.key).expect("key");
        let r = d.leaf.range;
        let other = match d.leaf.kind {
            Kind::Boolean => 1.0 - v,
            Kind::Choice(names) => (v + 1.0) % names.len() as f64,
            Kind::Integer if r.contains(v + 1.0) => v + 1.0,
            Kind::Integer => v - 1.0,
            _ if v != 0.0 && r.contains(v * 0.5) => v * 0.5,
            _ if r.contains(v + 1.0) => v + 1.0,
            _ => r.min + if r.min_exclusive { 1e-3 } else { 0.0 },
        };
        let mut c = default();
        c.set_number(&d.key, other, "test")
            .unwrap_or_else(|e| panic!("{}: {e}", d.key));
        // Law-specific values only matter for their law.
        let law = match d.key.as_str() {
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

// The SIL setup (`Config::sil_setup`).
use sdu_sil::SilSetup;
use sdu_sil::sensors::{Adc, SensorSpec};
use sdu_sil::vec200::Vec200Params;

fn setup_with(sets: &[&str]) -> SilSetup {
    let mut c = Config::thesis_default().expect("embedded default");
    for s in sets {
        c.set(s).unwrap_or_else(|e| panic!("{s}: {e}"));
    }
    c.sil_setup(7).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_embedded_config_maps_to_exactly_the_code_defaults_of_sdu_sil() {
    // The library's defaults (its tests use them) and the embedded configuration must
    // not drift apart: equality, not closeness.
    let s = setup_with(&[]);
    assert_eq!(s.sensors, SensorSpec::THESIS);
    assert_eq!(s.vec200, Vec200Params::THESIS);
    let c = Config::thesis_default().expect("default");
    let unit = *c.unit();
    let d = SilSetup::new(
        sdu_sim::vehicle::VehicleTwinParams::thesis_default(&unit),
        c.to_control().expect("control"),
    );
    assert_eq!(s.command_period_s, d.command_period_s);
    assert_eq!(s.plunger_start_steps, d.plunger_start_steps);
    assert_eq!(
        s.sim, d.sim,
        "the integrator options keep their code defaults"
    );
    assert_eq!(s.seed, 7);
}

#[test]
fn every_sil_key_and_every_derived_key_reaches_the_setup() {
    let s = setup_with(&[
        "sil.command_period_s=0.1",
        "sil.plunger_start_steps=0",
        "sil.adc.bits=16",
        "design.divider.plc_input_max_v=5",
        "sil.pot.noise_v=0.005",
        "pot.linearity_pct=2",
        "sil.accel.noise_v=0.02",
        "sil.vec200.torque_time_constant_s=0.01",
        "sil.vec200.brake_low_n_m=3",
        "sil.vec200.brake_high_n_m=12",
        "sil.vec200.brake_fade_rad_s=40",
        "sil.vec200.blink_phase_s=0.25",
        "sil.vec200.blink_pause_s=1.5",
        "drive.controller.throttle_max_v=4",
    ]);
    assert_eq!(
        s.sensors,
        SensorSpec {
            adc: Some(Adc {
                bits: 16,
                full_scale_v: 5.0
            }),
            pot_noise_v: 0.005,
            pot_linearity: 0.02,
            accel_noise_v: 0.02,
        }
    );
    assert_eq!(
        s.vec200,
        Vec200Params {
            throttle_full_scale_v: 8.0,
            peak_torque_n_m: 14.2,
            torque_time_constant_s: 0.01,
            brake_low_n_m: 3.0,
            brake_high_n_m: 12.0,
            brake_fade_rad_s: 40.0,
            parking_brake_n_m: 0.0,
            blink_phase_s: 0.25,
            blink_pause_s: 1.5,
        }
    );
    assert_eq!(s.command_period_s, 0.1);
    assert_eq!(s.plunger_start_steps, 0);
    assert_eq!(
        setup_with(&["sil.adc.bits=0"]).sensors.adc,
        None,
        "0 = ideal"
    );
}

#[test]
fn sil_values_the_rig_would_reject_or_clamp_are_bad_input_naming_the_keys() {
    let mut c = Config::thesis_default().expect("default");
    for (set, needles) in [
        (
            "sil.pot.noise_v=-1",
            &["sil.pot.noise_v", "0 <= value <= 1"][..],
        ),
        (
            "sil.command_period_s=0.5",
            &["sil.command_period_s", "control.command_timeout_s"][..],
        ),
        (
            "sil.plunger_start_steps=251",
            &["sil.plunger_start_steps", "0 ..= 250 steps"][..],
        ),
        (
            "sil.vec200.brake_low_n_m=20",
            &["sil.vec200.brake_low_n_m", "sil.vec200.brake_high_n_m"][..],
        ),
        ("sil.adc.bits=12.5", &["sil.adc.bits", "whole number"][..]),
        ("sil.vec200.brake_fade_rad_s=0", &["0 < value <= 1000"][..]),
    ] {
        let e = c.set(set).expect_err(set).to_string();
        for n in needles {
            assert!(e.contains(n), "{set}: `{e}` lacks `{n}`");
        }
    }
    c.set("control.rates.tick_period_s=0.1")
        .expect_err("the 50 ms command period is shorter than a 100 ms tick");
}

// One truth per quantity (`rules`).

#[test]
fn the_sprung_mass_and_the_vehicle_mass_are_one_quantity() {
    // Set the quarter car's mass: the vehicle (and so the SIL twin) follows.
    let c = with(&["unit.sprung_mass_kg=180"]);
    assert_eq!(c.number("vehicle.mass_kg"), Some(720.0));
    assert_eq!(
        c.origin("vehicle.mass_kg"),
        Some(&Origin::Derived {
            from: "unit.sprung_mass_kg"
        })
    );
    let s = c.sil_setup(1).expect("setup");
    assert_eq!(
        s.twin.unit.vehicle.mass_kg, 720.0,
        "sdu sil runs the lighter vehicle"
    );
    assert_eq!(c.design_inputs().unit.vehicle.mass_kg, 720.0);
    // Set the vehicle's mass: the quarter car follows.
    let c = with(&["vehicle.mass_kg=800"]);
    assert_eq!(c.number("unit.sprung_mass_kg"), Some(200.0));
    // Both, agreeing: accepted; both, contradicting: refused naming both keys.
    with(&["vehicle.mass_kg=800", "unit.sprung_mass_kg=200"]);
    let mut c = with(&["vehicle.mass_kg=800"]);
    let e = c.set("unit.sprung_mass_kg=180").expect_err("contradicts");
    let m = e.to_string();
    assert!(
        m.contains("--set unit.sprung_mass_kg=180")
            && m.contains("`unit.sprung_mass_kg` (180) must be 1/4 of `vehicle.mass_kg` (800)"),
        "{m}"
    );
    // A higher layer wins: a file holding both (as `config show` writes it) and a --set.
    let mut c = default();
    c.overlay_str(
        "full.toml",
        "[vehicle]\nmass_kg = 1000.0\n\n[unit]\nsprung_mass_kg = 250.0\n",
    )
    .expect("agree");
    c.set("unit.sprung_mass_kg=180")
        .expect("--set over the file");
    assert_eq!(c.number("vehicle.mass_kg"), Some(720.0));
    // A later file is a higher layer too.
    let mut c = default();
    c.overlay_str("a.toml", "[vehicle]\nmass_kg = 1000.0\n")
        .expect("a");
    c.overlay_str("b.toml", "[unit]\nsprung_mass_kg = 300.0\n")
        .expect("the later file wins");
    assert_eq!(c.number("vehicle.mass_kg"), Some(1200.0));
    // In one file they must agree.
    let e = default()
        .overlay_str(
            "m.toml",
            "[vehicle]\nmass_kg = 800.0\n\n[unit]\nsprung_mass_kg = 250.0\n",
        )
        .expect_err("contradicts");
    assert!(
        matches!(&e, ConfigError::Inconsistent { keys, .. } if keys == &["unit.sprung_mass_kg", "vehicle.mass_kg"]),
        "{e}"
    );
    // A derived value outside its own range is refused naming the key that caused it.
    let e = default()
        .set("unit.sprung_mass_kg=50000")
        .expect_err("vehicle above 1e5 kg");
    assert!(e.to_string().contains("vehicle.mass_kg"), "{e}");
}

#[test]
fn the_wheel_radius_and_the_gear_ratio_have_one_truth_for_twin_and_controller() {
    let c = with(&[
        "unit.wheel_radius_m=0.1",
        "drive.gearbox.ratio=15",
        "drive.gearbox.rating.input_speed_rpm=3000",
    ]);
    let p = c.to_control().expect("valid");
    let s = c.sil_setup(1).expect("setup");
    assert_eq!(p.geometry.wheel_radius_m, 0.1);
    assert_eq!(s.twin.unit.wheel.radius_m, 0.1);
    assert_eq!(c.design_inputs().unit.wheel.radius_m, 0.1);
    for u in &p.units {
        assert_eq!(u.hall.gear_ratio, 15.0);
    }
    assert_eq!(s.twin.drive().gearbox.ratio, 15.0);
    assert_eq!(c.design_inputs().unit.drive.gearbox_ratio, 15.0);
    // The controller's wheel-speed limit may not exceed the gearbox's rated speed.
    let e = default()
        .set("drive.gearbox.ratio=25")
        .expect_err("limit too high");
    let m = e.to_string();
    assert!(
        m.contains("control.wheel.max_wheel_speed_rad_s") && m.contains("drive.gearbox.ratio"),
        "{m}"
    );
    with(&[
        "control.wheel.max_wheel_speed_rad_s=12",
        "drive.gearbox.ratio=25",
    ]);
}

#[test]
fn the_sensors_as_built_default_to_the_controllers_calibration() {
    let c = default();
    let s = c.sil_setup(1).expect("setup");
    let u = &s.control.units[0];
    let a = u.accel.expect("fitted");
    assert_eq!(s.plant.pot.zero_stroke_v, u.pot.zero_stroke_v);
    assert_eq!(s.plant.accel.zero_v, a.zero_v);
    assert_eq!(
        s.plant.accel.sensitivity_v_per_m_s2,
        a.sensitivity_v_per_m_s2
    );
    assert_eq!(s.plant.hall.edges_per_motor_rev, u.hall.edges_per_motor_rev);
    assert_eq!(
        s.plant.stepper.monitor_period_steps,
        u.plunger.monitor_period_steps
    );
    assert_eq!(
        c.unit().pot.travel_m / c.unit().pot.full_scale_v,
        u.pot.stroke_per_volt_m_per_v
    );
    // ... and are set apart from it.
    let s = with(&[
        "plant.stepper.monitor_period_steps=8",
        "plant.accel.zero_v=5.1",
    ])
    .sil_setup(1)
    .expect("setup");
    assert_eq!(s.plant.stepper.monitor_period_steps, 8);
    assert_eq!(s.control.units[0].plunger.monitor_period_steps, 4);
    assert_eq!(s.plant.accel.zero_v, 5.1);
    assert_eq!(s.control.units[0].accel.map(|a| a.zero_v), Some(5.0));
}

/// Every range of the controller's own values is the declared one: a value just outside
/// the declaration is rejected by `VehicleParams::validate` (not only by the loader), and
/// the loader's message names the key. (A value inside may still break a cross-key rule.)
#[test]
fn the_controllers_validation_applies_the_declared_ranges() {
    use sdu_params::{Schema, Value as V};
    let base = default();
    let mut checked = 0;
    for k in keys::all().iter().filter(|k| k.key.starts_with("control.")) {
        let rel = &k.key["control.".len()..];
        let r = k.leaf.range;
        let outside = [
            if r.max_exclusive {
                r.max
            } else {
                r.max + r.max.abs().max(1.0) * 1e-3
            },
            if r.min_exclusive {
                r.min
            } else {
                r.min - r.min.abs().max(1.0) * 1e-3
            },
        ];
        let law = match rel {
            "damping.threshold_m" => {
                Some(sdu_control::config::LawName::LimitedRelativeDisplacement)
            }
            "damping.sky_n_s_per_m" | "damping.max_n_s_per_m" => {
                Some(sdu_control::config::LawName::ContinuousSkyhook)
            }
            "damping.crossover_hz" => Some(sdu_control::config::LawName::ShAdd),
            "damping.passive_opening" => Some(sdu_control::config::LawName::Passive),
            _ => None,
        };
        for v in outside {
            let value = match k.leaf.kind {
                Kind::Real => V::Real(v),
                Kind::Integer if v.fract() == 0.0 => V::Integer(v as i64),
                Kind::Integer => V::Integer(if v > r.max { v.ceil() } else { v.floor() } as i64),
                _ => continue,
            };
            let mut cp = base.params().control;
            if let Some(l) = law {
                cp.damping.law = l;
            }
            if sdu_params::set_unchecked(&mut cp, rel, value).is_err() {
                continue; // beyond the field's integer type: cannot be built at all
            }
            let p = sdu_control::VehicleParams::from_control(&cp, &base.plant_values());
            assert!(
                p.validate().is_err(),
                "{} = {value:?} (outside {}) passes the controller's validation",
                k.key,
                k.leaf.allowed()
            );
            checked += 1;
        }
    }
    assert!(checked > 100, "{checked}");
    assert!(
        sdu_control::config::ControlParams::FIELDS.len() > 10,
        "the controller's tree is declared"
    );
    // A declared-range rejection names the key through the controller's own error.
    let mut cp = base.params().control;
    cp.rates.tick_period_s = 0.5;
    let e = sdu_control::VehicleParams::from_control(&cp, &base.plant_values())
        .validate()
        .expect_err("2 Hz");
    assert!(
        matches!(
            e,
            sdu_control::ConfigError::Declared {
                group: sdu_control::Group::Rates,
                key: "tick_period_s",
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn a_renamed_key_still_works_with_a_warning_naming_the_new_key() {
    let mut c = default();
    assert!(c.warnings().is_empty());
    c.set("unit.deviation_to_absorb_m=0.02")
        .expect("old name accepted");
    assert_eq!(c.number("design.deviation_to_absorb_m"), Some(0.02));
    assert_eq!(c.design_inputs().deviation_to_absorb_m, 0.02);
    assert_eq!(
        c.warnings(),
        [
            "--set unit.deviation_to_absorb_m=0.02: key `unit.deviation_to_absorb_m` is now `design.deviation_to_absorb_m`; the old name is accepted for one release"
        ]
    );
    // In a file too, where the line is named.
    let mut c = default();
    c.overlay_str("old.toml", "[unit]\ndeviation_to_absorb_m = 0.03\n")
        .expect("old name accepted");
    assert_eq!(c.number("design.deviation_to_absorb_m"), Some(0.03));
    assert!(c.warnings()[0].starts_with("old.toml:2: key `unit.deviation_to_absorb_m` is now"));
    // The schema lists the rename.
    assert!(
        crate::schema::text(&c)
            .contains("unit.deviation_to_absorb_m  renamed: now design.deviation_to_absorb_m")
    );
    assert_eq!(
        crate::schema::json(&c)["renames"][0]["to"],
        "design.deviation_to_absorb_m"
    );
}

#[test]
fn the_typed_tree_round_trips_through_serde() {
    let c = with(&[
        "control.damping.law=sh-add",
        "strut.oleo.orifice_radius_m=0.003",
    ]);
    let text = serde_json::to_string(c.params()).expect("serialises");
    assert!(text.contains("\"law\":\"sh-add\""), "choices by name");
    let back: SduParams = serde_json::from_str(&text).expect("deserialises");
    assert_eq!(&back, c.params());
}

/// What the controller needs of a hardware value is what the unit declares for it: one
/// range, whichever path the value takes (the loader, `simulate`, the controller).
#[test]
fn the_controllers_needs_of_the_hardware_equal_the_units_declarations() {
    use sdu_params::Schema;
    let mut n = 0;
    sdu_params::visit_schema(
        sdu_control::config::PlantValues::FIELDS,
        &mut |path, _, leaf| {
            let (_, key) = crate::control::PLANT_KEYS
                .iter()
                .find(|(p, _)| p.path() == path)
                .unwrap_or_else(|| panic!("{path}: no unit key"));
            let unit = keys::find(&key.to_string()).unwrap_or_else(|| panic!("{key}: not a key"));
            assert_eq!(
                unit.leaf.range,
                leaf.range,
                "{key}: the unit declares {}, the controller needs {}",
                unit.leaf.allowed(),
                leaf.allowed()
            );
            assert_eq!(unit.leaf.unit, leaf.unit, "{key}");
            n += 1;
        },
    );
    assert_eq!(n, crate::control::PLANT_KEYS.len());
}

/// Each hardware value the controller takes is the unit key the table names: a changed
/// key changes that value and no other.
#[test]
fn each_plant_value_follows_the_unit_key_the_table_names() {
    let base = default().plant_values();
    for (plant_key, unit_key) in crate::control::PLANT_KEYS {
        let mut c = default();
        let old = c.number(&unit_key.to_string()).expect("a number");
        let new = if matches!(unit_key.leaf().kind, Kind::Integer) {
            old + 1.0
        } else {
            old * 0.999
        };
        let v = Value::from_f64(unit_key.leaf().kind, new).expect("kind");
        sdu_params::set(&mut c.params, &unit_key.to_string(), v).expect("in range");
        let plant = c.plant_values();
        let got = sdu_params::get(&plant, &plant_key.to_string()).expect("a plant key");
        assert_eq!(got.as_f64(), new, "{plant_key} <- {unit_key}");
        let mut changed = 0;
        sdu_params::visit(&plant, &mut |path, _, _, v| {
            if Some(v) != sdu_params::get(&base, &path.to_string()) {
                changed += 1;
            }
        });
        assert_eq!(changed, 1, "{unit_key} changes only {plant_key}");
    }
}

/// The typed keys the rules and the controller's mapping name are the keys of the tree
/// (spelt out here once, against the schema).
#[test]
fn typed_keys_spell_the_tree_keys() {
    use crate::keys::key;
    for (k, want) in [
        (key!(unit.vehicle.mass_kg), "vehicle.mass_kg"),
        (key!(unit.sprung_mass_kg), "unit.sprung_mass_kg"),
        (key!(unit.oleo.inner_radius_m), "strut.oleo.inner_radius_m"),
        (
            key!(design.gearbox.input_speed_rpm),
            "drive.gearbox.rating.input_speed_rpm",
        ),
        (key!(unit.drive.gearbox_ratio), "drive.gearbox.ratio"),
        (
            key!(control.accel.sensor.window_low_v),
            "control.accel.window_low_v",
        ),
        (key!(unit.plunger.steps_per_rev), "stepper.steps_per_rev"),
        (key!(sil.vec200.brake_low_n_m), "sil.vec200.brake_low_n_m"),
        (key!(control.damping.law), "control.damping.law"),
    ] {
        assert_eq!(k.to_string(), want);
        assert_eq!(keys::name(&k), want);
    }
}

/// The design crate's tests build their inputs from the declarations
/// (`DesignInputs::THESIS.with_unit(&UnitParams::THESIS)`): what the embedded configuration
/// gives.
#[test]
fn the_declared_design_inputs_are_the_embedded_configurations() {
    let d = sdu_design::inputs::DesignInputs::THESIS.with_unit(&sdu_model::UnitParams::THESIS);
    assert_eq!(default().design_inputs(), d);
}

/// The design checks judge the pot against the controller's own plausibility window.
#[test]
fn the_design_inputs_carry_the_controllers_pot_window() {
    let d = with(&[
        "control.pot.open_below_v=0.4",
        "control.pot.short_above_v=9.5",
    ])
    .design_inputs();
    assert_eq!(d.divider.controller_open_below_v, 0.4);
    assert_eq!(d.divider.controller_short_above_v, 9.5);
}

/// The SIL's and the runtime's tests build their setup from the declarations
/// (`SilSetup::thesis`): what the embedded configuration gives.
#[test]
fn the_declared_sil_setup_is_the_embedded_configurations() {
    let (c, d) = (default().sil_setup(7).expect("setup"), SilSetup::thesis(7));
    assert_eq!(format!("{c:?}"), format!("{d:?}"));
    assert_eq!(
        default().to_control().expect("control"),
        VehicleParams::THESIS
    );
}
