//! `configs/improved-drive.toml` (issue 23, item 4) through the binary: the overlay meets
//! the accelerate criteria it targets (every one but the diagonal's 95 % of 1.3 m/s, which
//! the 3000 rpm wheel-speed limit caps at 1.055 m/s: docs/improved-unit.md), the `faults`
//! scenario passes, and `sdu design checks` passes the gearbox and pot checks the thesis
//! unit fails or cannot make. The thesis unit's verdicts are checked alongside.

use crate::common::{TempDir, sdu};
use serde_json::Value;

const OVERLAY: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../configs/improved-drive.toml"
);

/// The criteria of one scenario's run: (name, pass).
fn criteria(j: &Value) -> Vec<(String, bool)> {
    j["scenarios"][0]["criteria"]
        .as_array()
        .expect("criteria")
        .iter()
        .map(|c| {
            (
                c["name"].as_str().expect("name").to_string(),
                c["pass"].as_bool().expect("pass"),
            )
        })
        .collect()
}

fn sil(scenario: &str, overlay: bool) -> Value {
    sil_with(scenario, overlay, &[])
}

fn sil_with(scenario: &str, overlay: bool, set: &[&str]) -> Value {
    let t = TempDir::new(&format!("improved-{scenario}-{overlay}-{}", set.len()));
    let out = t.arg("");
    let mut args = vec![
        "sil",
        "--scenario",
        scenario,
        "--format",
        "json",
        "--out",
        &out,
    ];
    if overlay {
        args.extend(["--config", OVERLAY]);
    }
    for kv in set {
        args.extend(["--set", kv]);
    }
    sdu(&args).json()
}

/// The vehicle travels what was commanded sideways: with the thesis's 5 % brake threshold
/// the non-overshooting speed loop over-brakes on the decel ramp (brake LOW is a fixed
/// 114 % of the limited throttle) and falls short of the 99 % bound; with 0.3 it does not.
#[test]
fn with_the_overlays_brake_threshold_the_vehicle_travels_the_commanded_distance() {
    let travel = |j: &Value| {
        j["scenarios"][0]["metrics"]["oleo_lateral_travel_m"]
            .as_f64()
            .expect("travel")
    };
    let with = sil("lateral-drift", true);
    assert_eq!(
        with["scenarios"][0]["pass"], true,
        "{}",
        with["scenarios"][0]["criteria"]
    );
    // Commanded: 4 m at 1.3 m/s with 0.65 m/s² ramps on a 1 ms tick, 4.004 m.
    assert!((travel(&with) - 4.004).abs() < 0.02, "{}", travel(&with));
    let thesis_threshold = sil_with(
        "lateral-drift",
        true,
        &["control.wheel.brake_threshold=0.05"],
    );
    assert_eq!(thesis_threshold["scenarios"][0]["pass"], false);
    assert!(
        travel(&thesis_threshold) < 0.99 * 4.0,
        "{}",
        travel(&thesis_threshold)
    );
}

#[test]
fn the_overlay_stays_within_the_speed_and_gearbox_limits_while_accelerating() {
    let failing = |j: &Value| -> Vec<String> {
        criteria(j)
            .into_iter()
            .filter(|(_, pass)| !pass)
            .map(|(n, _)| n)
            .collect()
    };
    let with = sil("accelerate", true);
    assert_eq!(
        failing(&with),
        ["diagonal: speed reached within 2.5 s of the command"],
        "only the diagonal's unreachable 95 % of 1.3 m/s fails"
    );
    let m = &with["scenarios"][0]["metrics"];
    for k in ["forward", "lateral"] {
        let v = m[format!("{k}_peak_speed_m_s")].as_f64().expect("peak");
        assert!((0.95 * 1.3..=1.3).contains(&v), "{k}: {v} m/s");
    }
    let rpm = m["diagonal_peak_motor_speed_rpm"].as_f64().expect("rpm");
    assert!(rpm <= 3000.0, "diagonal: {rpm} rpm");
    // The thesis unit overshoots the limit forward, sideways and at the gearbox.
    let thesis = failing(&sil("accelerate", false));
    for name in [
        "forward: peak speed within the speed limit",
        "lateral: peak speed within the speed limit",
        "diagonal: gearbox input speed within its rating",
    ] {
        assert!(thesis.iter().any(|n| n == name), "{name} in {thesis:?}");
    }
}

#[test]
fn with_the_overlay_the_faults_scenario_passes_and_detects_the_motor_fault_in_under_a_second() {
    let with = sil("faults", true);
    assert_eq!(with["pass"], true, "{:?}", criteria(&with));
    let m = &with["scenarios"][0]["metrics"];
    let detect = m["motor_detection_s"].as_f64().expect("detection");
    assert!(detect < 1.0, "detected after {detect} s");
    let lane = m["motor_max_lateral_deviation_driving_m"]
        .as_f64()
        .expect("lane");
    assert!(lane <= 0.1, "{lane} m");
    let stop = m["motor_stopping_distance_m"].as_f64().expect("stop");
    // Within the controlled stop's v²/(2·0.65 m/s²) from 1.3 m/s.
    assert!(stop <= 1.3 * 1.3 / 1.3, "{stop} m");
    let thesis = sil("faults", false);
    assert_eq!(thesis["pass"], false);
}

#[test]
fn with_the_overlay_the_gearbox_and_pot_rating_checks_pass() {
    let status = |overlay: bool| -> Vec<(String, String)> {
        let mut args = vec!["design", "checks", "--format", "json"];
        if overlay {
            args.extend(["--config", OVERLAY]);
        }
        let j = sdu(&args).json();
        let checks = j["checks"]
            .as_array()
            .or_else(|| j["reports"][0]["checks"].as_array())
            .cloned()
            .unwrap_or_else(|| panic!("no checks in {j}"));
        checks
            .iter()
            .map(|c| {
                (
                    c["key"].as_str().expect("key").to_string(),
                    c["status"].as_str().expect("status").to_string(),
                )
            })
            .collect()
    };
    let of = |v: &[(String, String)], key: &str| {
        v.iter()
            .find(|(k, _)| k == key)
            .map(|(_, s)| s.clone())
            .unwrap_or_else(|| panic!("{key} missing"))
    };
    let with = status(true);
    let thesis = status(false);
    for key in [
        "gearbox.output_torque",
        "gearbox.output_torque_service_factor",
        "gearbox.rating_speed",
        "gearbox.motor_peak_torque",
        "gearbox.thermal_power",
        "pot.plc_range_worst_case",
        "pot.short_threshold_worst_case",
        "pot.open_threshold_worst_case",
    ] {
        assert_eq!(of(&with, key), "PASS", "{key} with the overlay");
        assert_ne!(of(&thesis, key), "PASS", "{key} on the thesis unit");
    }
    assert!(
        with.iter().all(|(_, s)| s != "FAIL"),
        "no check fails: {with:?}"
    );
}

/// The levelling gains retuned for the hardware areas (`configs/improved-unit.toml`), on
/// the gas spring they were tuned for (the thesis's 30 mm column with the first strut
/// sizing, configs/improved-strut.toml; the comfort search's 0.12 m column came after and
/// under-corrects with them, docs/improved-unit.md): on loading, one valve pulse per unit
/// levels the vehicle; with the thesis unit's 8 s/m the fill over-corrects and more pulses
/// follow, and it takes longer.
#[test]
fn the_retuned_levelling_settles_a_load_in_one_pulse_per_unit() {
    let unit = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../configs/improved-unit.toml"
    );
    let run = |set: &[&str]| -> Value {
        let t = TempDir::new(&format!("improved-levelling-{}", set.len()));
        let out = t.arg("");
        let mut args = vec![
            "sil",
            "--scenario",
            "load-change",
            "--format",
            "json",
            "--out",
            &out,
            "--config",
            unit,
        ];
        let first_sizing = [
            "strut.oleo.gas_column_m=0.03",
            "strut.oleo.orifice_radius_m=0.0025",
            "strut.oleo.relief_cracking_pressure_pa=3e5",
            "strut.oleo.relief_rebound_cracking_pressure_pa=0.5e5",
            "strut.oleo.relief_flow_gain_m3_per_s_pa=5e-8",
        ];
        for kv in first_sizing.iter().chain(set) {
            args.extend(["--set", kv]);
        }
        sdu(&args).json()["scenarios"][0]["metrics"].clone()
    };
    let tuned = run(&[]);
    let thesis_gains = run(&[
        "control.levelling.fill_s_per_m=8",
        "control.levelling.vent_s_per_m=8",
    ]);
    let f = |m: &Value, k: &str| m[k].as_f64().unwrap_or_else(|| panic!("{k} in {m}"));
    assert_eq!(f(&tuned, "load_valve_pulses"), 4.0, "{tuned}");
    assert!(
        f(&thesis_gains, "load_valve_pulses") > 4.0,
        "{thesis_gains}"
    );
    assert!(f(&tuned, "load_settle_time_s") < f(&thesis_gains, "load_settle_time_s"));
}
