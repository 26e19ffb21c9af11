//! `--method thesis` reproduces every number of Tables 5.2–5.8, 6.1, 6.2, 7.2, 7.5, App. J,
//! K, M and eq. 7.4 to the printed precision. The expected values below are typed from the
//! thesis (reference/suspension-drive-unit-thesis.txt), not from our output.
//!
//! "To the printed precision": |ours − printed| ≤ half a unit of the last printed digit
//! (plus 1e-9 for binary representation; e.g. 13.965 is stored as 13.96499…).

use sdu_design::{Calc, DesignData, DesignInputs, External, Method, Report, run};

/// The thesis unit's design inputs (the declared defaults, as the embedded configuration
/// gives them).
fn inputs() -> DesignInputs {
    DesignInputs::THESIS.with_unit(&sdu_model::UnitParams::THESIS)
}

fn report(calc: Calc) -> Report {
    let data = DesignData::embedded().expect("data");
    run(calc, Method::Thesis, &inputs(), &data, &External::default()).expect("calc")
}

/// Assert row `key` equals `printed` to `decimals` decimals.
#[track_caller]
fn printed(r: &Report, key: &str, printed: f64, decimals: i32) {
    let v = r
        .num(key)
        .unwrap_or_else(|| panic!("{}: no numeric row `{key}`", r.calc));
    let tol = 0.5 * 10f64.powi(-decimals) + 1e-9;
    assert!(
        (v - printed).abs() <= tol,
        "{} `{key}` = {v}, thesis prints {printed} (±{tol})",
        r.calc
    );
}

#[test]
fn tables_5_2_to_5_5_drive_requirements() {
    let r = report(Calc::Drive);
    // Table 5.2
    printed(&r, "straight_constant.wheel_rpm", 130.67, 2);
    printed(&r, "straight_constant.wheel_torque", 13.97, 2);
    printed(&r, "straight_constant.radial_force", 2452.20, 2);
    printed(&r, "straight_constant.radial_force_horizontal", 103.94, 2);
    printed(&r, "straight_constant.radial_force_vertical", 2450.00, 2);
    printed(&r, "straight_constant.thrust", 103.94, 2);
    assert_eq!(
        r.row("straight_constant.duration").map(|x| x.value.clone()),
        Some(sdu_design::Value::Text("continuous".into()))
    );
    // Table 5.3
    printed(&r, "straight_accelerating.duration", 2.0, 0);
    printed(&r, "straight_accelerating.wheel_rpm", 130.67, 2);
    printed(&r, "straight_accelerating.wheel_torque", 29.40, 2);
    // Table 5.4
    printed(&r, "diagonal_constant.duration", 30.0, 0);
    printed(&r, "diagonal_constant.wheel_rpm", 130.67, 2);
    printed(&r, "diagonal_constant.wheel_torque", 125.08, 2);
    // Table 5.5
    printed(&r, "diagonal_accelerating.duration", 2.0, 0);
    printed(&r, "diagonal_accelerating.wheel_rpm", 130.67, 2);
    printed(&r, "diagonal_accelerating.wheel_torque", 146.91, 2);
    printed(&r, "diagonal_accelerating.radial_force", 2682.95, 2);
    printed(
        &r,
        "diagonal_accelerating.radial_force_horizontal",
        1093.50,
        2,
    );
    printed(
        &r,
        "diagonal_accelerating.radial_force_vertical",
        2450.00,
        2,
    );
    printed(&r, "diagonal_accelerating.thrust", 1093.50, 2);
    // The blank cells of Tables 5.3/5.4, by the same rule as Table 5.2/5.5 (written out):
    // horizontal = thrust = (T/r)·cos 45°, vertical = m·g/4, sum = hypot.
    let c45 = std::f64::consts::FRAC_1_SQRT_2;
    let h3 = (4.0 * 0.06 * 2450.0 + 1000.0 * 0.65) / 4.0 * c45;
    printed(&r, "straight_accelerating.radial_force_horizontal", h3, 6);
    printed(
        &r,
        "straight_accelerating.radial_force",
        h3.hypot(2450.0),
        6,
    );
    let h4 = (2.0 * 0.7 * 2450.0 + 2.0 * 0.06 * 2450.0) / 2.0 * c45 * c45;
    printed(&r, "diagonal_constant.thrust", h4, 6);
}

#[test]
fn table_5_6_and_eq_5_1_to_5_3() {
    let r = report(Calc::Gearbox);
    printed(&r, "design.wheel_power", 2010.28, 2); // eq. 5.1
    printed(&r, "configured.motor_torque", 7.35, 2); // eq. 5.2
    printed(&r, "configured.motor_rpm", 2613.4, 1); // eq. 5.3
    for (i, rpm, t) in [
        (5, 653.35, 29.38),
        (7, 914.69, 20.99),
        (10, 1306.70, 14.69),
        (15, 1960.05, 9.79),
        (20, 2613.40, 7.35),
        (28, 3658.76, 5.25),
        (40, 5226.80, 3.67),
        (49, 6402.83, 3.00),
    ] {
        printed(&r, &format!("ratio_{i}.motor_rpm"), rpm, 2);
        printed(&r, &format!("ratio_{i}.motor_torque"), t, 2);
    }
}

#[test]
fn table_7_5_pairing_and_table_7_3() {
    let r = report(Calc::Pairing);
    printed(&r, "required.wheel_rpm", 130.67, 2);
    printed(&r, "required.wheel_torque", 146.91, 2);
    // Table 7.3 prints 2010.27, eq. 5.1 2010.28 for the same product (2010.2775): 0.01.
    printed(&r, "required.motor_power", 2010.27, 1);
    for (m, i, rpm, t, unused) in [
        ("eth_2_4_4_5_23_04", 15.0, 153.33, 149.40, 390.0),
        ("ret_30", 15.0, 166.67, 570.0, 7990.0),
        ("hpm3000b", 20.0, 150.0, 200.0, 990.0),
        ("zd2973a", 15.0, 173.33, 165.0, 990.0),
        ("dc48_3_28", 20.0, 140.0, 204.0, 990.0),
    ] {
        printed(&r, &format!("{m}.ratio"), i, 0);
        printed(&r, &format!("{m}.output_rpm"), rpm, 2);
        printed(&r, &format!("{m}.output_torque"), t, 2);
        // "≈ 390 W": to 10 W.
        let v = r.num(&format!("{m}.unused_power")).expect("row");
        assert!((v - unused).abs() <= 5.0, "{m}: {v} vs ≈{unused}");
    }
}

#[test]
fn table_5_7_cv_joint_app_j() {
    let r = report(Calc::CvJoint);
    printed(&r, "stroke", 20.0, 2);
    printed(&r, "max_joint_angle", 22.50, 2);
    printed(&r, "alpha", 67.50, 2);
    printed(&r, "rod_length_max", 52.26, 2);
    printed(&r, "rod_length_min", 48.28, 2);
    printed(&r, "rod_length_difference", 3.98, 2);
}

#[test]
fn table_5_8_hydraulic_app_k() {
    let r = report(Calc::Hydraulic);
    printed(&r, "general.flow", 11.63, 2);
    printed(&r, "general.pressure", 134.83, 2);
    printed(&r, "general.power_lost", 699.99, 2);
    printed(&r, "pump.rpm", 3000.0, 0);
    printed(&r, "pump.torque", 8.63, 2);
    printed(&r, "pump.power", 2710.27, 2);
    printed(&r, "pump.displacement", 3.88, 2);
    printed(&r, "motor.rpm", 130.67, 2);
    printed(&r, "motor.torque", 146.91, 2);
    printed(&r, "motor.power", 2010.28, 2);
    printed(&r, "motor.displacement", 89.00, 2);
}

#[test]
fn table_7_2_bearings_app_p() {
    let r = report(Calc::Bearings);
    // Table 7.1
    printed(&r, "input.thrust", 1093.5, 1);
    printed(&r, "input.gravity", 2450.0, 0);
    printed(&r, "input.drive", 1093.5, 1);
    // Table 7.2
    printed(&r, "a.force_x", -230.42, 2);
    printed(&r, "a.force_y", -887.26, 2);
    printed(&r, "a.force_z", 0.0, 0);
    printed(&r, "a.radial", 916.69, 2);
    printed(&r, "a.thrust", 0.0, 0);
    printed(&r, "b.force_x", -863.08, 2);
    printed(&r, "b.force_y", -1562.74, 2);
    printed(&r, "b.force_z", 1093.50, 2);
    printed(&r, "b.radial", 1785.24, 2);
    printed(&r, "b.thrust", 1093.50, 2);
}

#[test]
fn app_m_stepper_torque() {
    let r = report(Calc::Stepper);
    printed(&r, "head_area", 4.52e-4, 6); // eq. M.5
    printed(&r, "drag", 1.94, 2); // M.6
    printed(&r, "motor_weight", 0.84, 2); // M.7
    printed(&r, "plunger_weight", 1.18, 2); // M.8
    printed(&r, "total_force", 3.96, 2); // M.9
    printed(&r, "mean_diameter", 9.0, 1); // M.11 [mm]
    printed(&r, "lead", 2.0, 1); // M.12 [mm]
    printed(&r, "screw_torque", 7.32e-3, 5); // M.13
    printed(&r, "motor_torque", 0.010, 3); // M.14
}

#[test]
fn eq_7_4_divider() {
    let r = report(Calc::Divider);
    printed(&r, "r1", 1400.0, 0); // "1.4 kΩ"
    printed(&r, "v_out", 10.0, 2);
}

#[test]
fn tables_6_1_and_6_2_merit() {
    let r = report(Calc::Merit);
    for (o, t, rt) in [
        ("swing_axle", 19.2, 57.31),
        ("trailing_arm", 28.7, 85.67),
        ("mcpherson_strut", 25.6, 76.42),
        ("inline", 28.2, 84.18),
        ("double_wishbone", 20.4, 60.90),
        ("multi_link", 20.4, 60.90),
    ] {
        printed(&r, &format!("suspension_geometry.{o}.total"), t, 1);
        printed(&r, &format!("suspension_geometry.{o}.rating"), rt, 2);
    }
    for (o, t, rt) in [
        ("pure_mechanical", 28.4, 72.82),
        ("air_spring_mechanical", 23.6, 60.51),
        ("servo_actuated", 21.9, 56.15),
        ("hydro_pneumatic", 19.9, 51.03),
        ("oleo", 28.8, 73.85),
    ] {
        printed(&r, &format!("spring_damper.{o}.total"), t, 1);
        printed(&r, &format!("spring_damper.{o}.rating"), rt, 2);
    }
    let w = |k: &str| r.row(k).map(|x| x.value.clone());
    assert_eq!(w("suspension_geometry.winner"), Some("Trailing arm".into()));
    assert_eq!(w("spring_damper.winner"), Some("Oleo".into()));
}

#[test]
fn tables_6_3_and_6_4_do_not_follow_from_their_inputs() {
    let r = report(Calc::Merit);
    // Table 6.3 by hand from the printed weights (1, .9, .6, 1, .6, .8, .4, .8, 1, .8, .9;
    // Σ = 8.8, max 44) and scores.
    let swerve = 1.0
        + 0.9 * 2.0
        + 0.6 * 5.0
        + 1.0
        + 0.6
        + 0.8 * 5.0
        + 0.4
        + 0.8
        + 1.0
        + 0.8 * 3.0
        + 0.9 * 4.0;
    let holo = 4.0
        + 0.9 * 4.0
        + 0.6 * 3.0
        + 4.0
        + 0.6 * 3.0
        + 0.8 * 2.0
        + 0.4 * 3.0
        + 0.8 * 4.0
        + 2.0
        + 0.8
        + 0.9 * 4.0;
    let mec = 5.0
        + 0.9 * 4.0
        + 0.6
        + 4.0
        + 0.6 * 5.0
        + 0.8 * 3.0
        + 0.4 * 3.0
        + 0.8 * 5.0
        + 5.0
        + 0.8 * 4.0
        + 0.9 * 5.0;
    printed(&r, "omni_strategy.weight_sum", 8.8, 6);
    printed(&r, "omni_strategy.swerve_drive.total", swerve, 9);
    printed(&r, "omni_strategy.holonomic_drive.total", holo, 9);
    printed(&r, "omni_strategy.mecanum_drive.total", mec, 9);
    printed(
        &r,
        "omni_strategy.mecanum_drive.rating",
        mec / 44.0 * 100.0,
        9,
    );
    // …which differ from the printed 18.6 / 27.1 / 34.8:
    assert!((swerve - 18.6).abs() > 0.5 && (mec - 34.8).abs() > 1.0);
    // The printed ratings imply a maximum of 18.6/0.4429 = 42.0 = 5 × 8.4.
    printed(&r, "omni_strategy.printed_implied_weight_sum", 8.4, 2);
    // Table 6.4: the totals follow (27.1 for the solid shaft) but the printed rating 78.55
    // implies 27.1/0.7855 = 34.5 = 5 × 6.9 while the weights sum to 7.1.
    printed(&r, "drive_train.gearbox_solid_shaft.total", 27.1, 1);
    printed(&r, "drive_train.weight_sum", 7.1, 6);
    printed(
        &r,
        "drive_train.gearbox_solid_shaft.rating",
        27.1 / 35.5 * 100.0,
        9,
    );
    printed(&r, "drive_train.printed_implied_weight_sum", 6.9, 2);
    // Both are explained in the notes; the winners stay the same.
    let notes = r.notes.join("\n");
    assert!(
        notes.contains("Table 6.3 does not follow") && notes.contains("Table 6.4 does not follow"),
        "{notes}"
    );
    assert!(
        notes.contains("42.00") && notes.contains("34.50"),
        "{notes}"
    );
    let w = |k: &str| r.row(k).map(|x| x.value.clone());
    assert_eq!(w("omni_strategy.winner"), Some("Mecanum drive".into()));
    assert_eq!(w("drive_train.winner"), Some("Gearbox: solid shaft".into()));
}

#[test]
fn every_row_has_a_name_unit_and_reference() {
    let data = DesignData::embedded().expect("data");
    for m in [Method::Thesis, Method::Physical] {
        for c in Calc::ALL {
            let r = run(c, m, &inputs(), &data, &External::default()).expect("calc");
            assert!(!r.rows.is_empty(), "{}", c.name());
            for row in &r.rows {
                assert!(!row.key.is_empty() && !row.label.is_empty(), "{row:?}");
                assert!(
                    !row.reference.is_empty(),
                    "{} {}: no reference",
                    c.name(),
                    row.key
                );
                assert!(
                    row.key.chars().all(|ch| ch.is_ascii_lowercase()
                        || ch.is_ascii_digit()
                        || ch == '_'
                        || ch == '.'),
                    "{}",
                    row.key
                );
                if matches!(row.value, sdu_design::Value::Num(_)) {
                    assert!(!row.unit.is_empty(), "{} {}: no unit", c.name(), row.key);
                }
            }
            let mut keys: Vec<&str> = r.rows.iter().map(|x| x.key.as_str()).collect();
            keys.sort_unstable();
            assert!(
                keys.windows(2).all(|w| w[0] != w[1]),
                "{}: duplicate keys",
                c.name()
            );
        }
    }
}
