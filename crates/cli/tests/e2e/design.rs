//! `sdu design`: JSON shape, thesis values through the embedded configuration, exit codes
//! (0 ok, 1 a failed check, 2 bad input), the configuration changing the answers (`sdu
//! sweep` is in `sweep.rs`).

use super::common::*;
use serde_json::Value;

/// The numeric value of row `key` in a report JSON.
fn row(report: &Value, key: &str) -> f64 {
    report["rows"]
        .as_array()
        .and_then(|rows| rows.iter().find(|r| r["key"] == key))
        .and_then(|r| r["value"].as_f64())
        .unwrap_or_else(|| panic!("no numeric row {key} in {}", report["calc"]))
}

fn check<'a>(report: &'a Value, key: &str) -> &'a Value {
    report["checks"]
        .as_array()
        .and_then(|c| c.iter().find(|c| c["key"] == key))
        .unwrap_or_else(|| panic!("no check {key}"))
}

#[test]
fn drive_json_has_the_issue_shape_and_the_thesis_values() {
    let r = sdu(&["design", "drive", "--method", "thesis", "--format", "json"]);
    r.expect_code(0);
    let j = r.json();
    assert_eq!(j["calc"], "drive");
    assert_eq!(j["method"], "thesis");
    let rows = j["rows"].as_array().expect("rows");
    let t = rows
        .iter()
        .find(|x| x["key"] == "diagonal_accelerating.wheel_torque")
        .expect("row");
    assert_eq!(t["unit"], "N·m");
    assert_eq!(t["ref"], "Table 5.5");
    assert!((t["value"].as_f64().expect("num") - 146.91).abs() < 0.005);
    assert_eq!(t["thesis"], 146.91);
    assert!(j["checks"].is_array());
    // Text and Markdown render the same rows.
    let txt = sdu(&["design", "drive", "--method", "thesis"]);
    txt.expect_code(0);
    assert!(
        txt.stdout.contains("diagonal_accelerating.wheel_torque") && txt.stdout.contains("146.91")
    );
    let md = sdu(&["design", "drive", "--format", "markdown"]);
    md.expect_code(0);
    assert!(
        md.stdout
            .contains("| `diagonal_accelerating.wheel_torque` |")
    );
}

#[test]
fn checks_fail_with_exit_1_and_name_the_failures() {
    // Thesis demand: 146.91 N·m against the gearbox's 61.53 N·m.
    let r = sdu(&["design", "checks", "--method", "thesis", "--format", "json"]);
    r.expect_code(1).stderr_has(&["gearbox.output_torque"]);
    let j = r.json();
    let c = check(&j, "gearbox.output_torque");
    assert_eq!(c["status"], "FAIL");
    let demand = c["demand"].as_f64().expect("demand");
    assert!((demand - 146.91).abs() < 0.005, "{c}");
    assert_eq!(c["capacity"], 61.53);
    assert_eq!(c["case"], "diagonal_accelerating (FR)");
    assert_eq!(c["demand_basis"], "short-time 2 s");
    assert_eq!(c["capacity_basis"], "rated at 3000 rpm input (App. R)");
    // margin = capacity/demand − 1
    assert!((c["margin_pct"].as_f64().expect("m") - (61.53 / demand - 1.0) * 100.0).abs() < 1e-9);
    assert_eq!(check(&j, "valve.strut_pressure")["status"], "PASS");
    // Physical method: the bump simulation supplies the strut pressure.
    let p = sdu(&["design", "checks", "--format", "json"]);
    p.expect_code(1);
    let j = p.json();
    // The diagonal runs the gearbox at 3696 rpm, above the 3000 rpm its ratings are
    // quoted at: its torque check cannot be made.
    assert_eq!(
        check(&j, "gearbox.output_torque")["status"],
        "NOT CHECKABLE"
    );
    assert_eq!(check(&j, "gearbox.rating_speed")["status"], "NOT CHECKABLE");
    let note = check(&j, "valve.strut_pressure")["note"]
        .as_str()
        .unwrap_or("")
        .to_string();
    assert!(note.contains("simulation"), "{note}");
    // A calculation without the `checks` table exits 0 even when one of its checks fails.
    sdu(&["design", "drive", "--method", "thesis"]).expect_code(0);
}

#[test]
fn all_is_one_document_with_every_calculation() {
    let r = sdu(&["design", "all", "--method", "thesis", "--format", "json"]);
    r.expect_code(1);
    let j = r.json();
    assert_eq!(j["calc"], "all");
    let calcs: Vec<&str> = j["reports"]
        .as_array()
        .expect("reports")
        .iter()
        .filter_map(|x| x["calc"].as_str())
        .collect();
    for c in [
        "drive",
        "gearbox",
        "pairing",
        "cv-joint",
        "hydraulic",
        "bearings",
        "stepper",
        "divider",
        "merit",
        "orifice",
        "checks",
    ] {
        assert!(calcs.contains(&c), "{c} missing from {calcs:?}");
    }
}

#[test]
fn the_configuration_changes_the_answers() {
    // 2000 kg at 1.0 m/s reached in 3 s: thesis diagonal-accelerating torque
    // ((2·μs·N + 2·μr·N + m·a)/2)·cos 45°·r with N = m·g/4, a = 1/3.
    let r = sdu(&[
        "design",
        "drive",
        "--method",
        "thesis",
        "--format",
        "json",
        "--set",
        "vehicle.mass_kg=2000",
        "--set",
        "vehicle.max_speed_m_s=1.0",
        "--set",
        "vehicle.accel_time_s=3",
    ]);
    r.expect_code(0);
    let j = r.json();
    let n = 2000.0 * 9.8 / 4.0;
    let t = (2.0 * 0.7 * n + 2.0 * 0.06 * n + 2000.0 / 3.0) / 2.0
        * std::f64::consts::FRAC_1_SQRT_2
        * 0.095;
    assert!((row(&j, "diagonal_accelerating.wheel_torque") - t).abs() < 1e-9);
    let rpm = 1.0 / 0.095 * 60.0 / (2.0 * std::f64::consts::PI);
    assert!((row(&j, "diagonal_accelerating.wheel_rpm") - rpm).abs() < 1e-9);
    // A configuration file works the same way.
    let d = TempDir::new("config");
    let f = d.file_arg(
        "heavy.toml",
        "[vehicle]\nmass_kg = 2000.0\nmax_speed_m_s = 1.0\naccel_time_s = 3.0\n",
    );
    let r2 = sdu(&[
        "design", "drive", "--method", "thesis", "--format", "json", "--config", &f,
    ]);
    r2.expect_code(0);
    assert_eq!(
        row(&r2.json(), "diagonal_accelerating.wheel_torque"),
        row(&j, "diagonal_accelerating.wheel_torque")
    );
}

#[test]
fn bad_design_input_exits_2() {
    bad_input(
        &["design", "drive", "--set", "unit.wheel_radius_m=0"],
        &["unit.wheel_radius_m", "allowed"],
    );
    bad_input(
        &["design", "drive", "--set", "vehicle.mass_kg=-5"],
        &["vehicle.mass_kg", "allowed"],
    );
    bad_input(
        &["design", "nonsense"],
        &["unknown calculation", "drive", "checks"],
    );
    bad_input(
        &["design", "drive", "--method", "magic"],
        &["thesis", "physical"],
    );
    bad_input(
        &["design", "drive", "--set", "vehicle.mas_kg=5"],
        &["unknown key", "vehicle.mass_kg"],
    );
    let d = TempDir::new("bad-data");
    let empty = d.file_arg("motors.toml", "standard_ratios = []\nmotor = []\n");
    bad_input(
        &["design", "gearbox", "--motors", &empty],
        &["standard_ratios", "empty"],
    );
    let missing = d.path("nope.toml");
    bad_input(
        &["design", "pairing", "--motors", &missing],
        &["cannot read"],
    );
    let merit = d.file_arg("merit.toml", "[[table]]\nid = \"x\"\ntitle = \"x\"\nref = \"x\"\noptions = [\"a\", \"b\"]\ncriterion = [{ name = \"c\", weight = 1.0, scores = [1] }]\n");
    bad_input(
        &["design", "merit", "--merit", &merit],
        &["1 scores for 2 options"],
    );
}

#[test]
fn an_edited_motor_list_changes_the_pairing() {
    let d = TempDir::new("motors");
    let f = d.file_arg(
        "motors.toml",
        "standard_ratios = [10, 30]\n[[motor]]\ndesignation = \"Test motor\"\nmanufacturer = \"x\"\npower_w = 3000.0\nvoltage_v = 48.0\nspeed_rpm = 4000.0\ntorque_n_m = 6.0\n",
    );
    let r = sdu(&[
        "design", "pairing", "--method", "thesis", "--format", "json", "--motors", &f,
    ]);
    r.expect_code(0);
    let j = r.json();
    // 30 × 130.67 = 3920 rpm ≤ 4000 and 146.91/30 = 4.90 N·m ≤ 6: ratio 30; output 4000/30 rpm.
    assert_eq!(row(&j, "test_motor.ratio"), 30.0);
    assert!((row(&j, "test_motor.output_rpm") - 4000.0 / 30.0).abs() < 1e-9);
    assert!((row(&j, "test_motor.output_torque") - 180.0).abs() < 1e-9);
}

/// A check whose capacity has no value (here the motor's torque at the 5686 rpm the
/// diagonal needs at 2 m/s, above the motor table's 4757 rpm) is NOT CHECKABLE with the
/// reason, never a pass, and `design` exits 1 naming it.
#[test]
fn a_check_without_a_value_is_not_checkable_and_named() {
    let r = sdu(&[
        "design",
        "all",
        "--no-simulation",
        "--format",
        "json",
        "--set",
        "vehicle.max_speed_m_s=2",
    ]);
    r.expect_code(1)
        .stderr_has(&["could not be checked:", "motor.torque_at_speed"]);
    let doc = r.json();
    let checks = doc["reports"]
        .as_array()
        .expect("reports")
        .iter()
        .find(|r| r["calc"] == "checks")
        .expect("the checks report");
    let c = check(checks, "motor.torque_at_speed");
    assert_eq!(c["status"], "NOT CHECKABLE", "{c}");
    assert!(c["capacity"].is_null(), "{c}");
    assert!(
        c["note"]
            .as_str()
            .is_some_and(|n| n.contains("above the tested")),
        "{c}"
    );
    // At the default unit the same check has a value and a verdict.
    let r = sdu(&["design", "checks", "--no-simulation", "--format", "json"]);
    let doc = r.json();
    let c = check(&doc, "motor.torque_at_speed");
    assert!(c["capacity"].is_f64(), "{c}");
    assert!(c["status"] == "PASS" || c["status"] == "FAIL", "{c}");
}

/// `sdu frequency --out DIR`: a Bode plot per output (magnitude on log–log axes above the
/// phase), the stepped sine overlaid where `--amplitude` is given; a 1-DOF run into the same
/// directory leaves no contact-force plot of the earlier 2-DOF run behind.
#[test]
fn frequency_writes_bode_plots() {
    let d = crate::common::TempDir::new("frequency-bode");
    let out = d.path("bode");
    sdu(&[
        "frequency",
        "--concept",
        "coilover",
        "--f-min",
        "1",
        "--f-max",
        "10",
        "--points",
        "3",
        "--amplitude",
        "1mm",
        "--out",
        &out,
    ])
    .expect_code(0);
    let dir = std::path::Path::new(&out);
    for name in [
        "body_acceleration_m_s2",
        "stroke_m",
        "dynamic_contact_force_n",
    ] {
        let svg = std::fs::read_to_string(dir.join(format!("bode_{name}.svg"))).expect("svg");
        assert!(svg.starts_with("<svg"), "{name}");
        for s in [
            "linearised",
            "stepped sine 1 mm",
            "phase [deg]",
            "frequency [Hz]",
        ] {
            assert!(svg.contains(s), "{name}: {s}");
        }
    }
    sdu(&[
        "frequency",
        "--concept",
        "coilover",
        "--frame",
        "1dof",
        "--points",
        "3",
        "--out",
        &out,
    ])
    .expect_code(0);
    assert!(!dir.join("bode_dynamic_contact_force_n.svg").exists());
    let svg = std::fs::read_to_string(dir.join("bode_stroke_m.svg")).expect("svg");
    assert!(!svg.contains("stepped sine"));
}

/// `sdu frequency --floor-class`: the band indices and the RMS response over an ISO 8608
/// floor in the JSON; a linear model's RMS doubles from class C to D (each class is 4× the
/// PSD of the one before, ISO 8608 Table 3); `--speed` alone or a bad class exits 2.
#[test]
fn frequency_reports_band_and_floor_indices() {
    let run = |class: &str| {
        let r = sdu(&[
            "frequency",
            "--concept",
            "coilover",
            "--form",
            "thesis",
            "--points",
            "2",
            "--floor-class",
            class,
            "--speed",
            "1",
            "--format",
            "json",
        ]);
        r.expect_code(0);
        r.json()
    };
    let (c, d) = (run("C"), run("d"));
    let idx = c["band_indices"].as_array().expect("band_indices");
    assert_eq!(idx.len(), 3, "{c}");
    assert_eq!(idx[0]["weighting"], "wk");
    assert_eq!(idx[2]["band"]["name"], "wheel_hop");
    for key in [
        "body_acceleration_rms_m_s2",
        "body_acceleration_wk_rms_m_s2",
        "stroke_rms_m",
        "dynamic_contact_force_rms_n",
        "floor_rms_m",
    ] {
        let (x, y) = (
            c["floor"][key].as_f64().expect(key),
            d["floor"][key].as_f64().expect(key),
        );
        assert!((y / x - 2.0).abs() < 1e-9, "{key}: {x} {y}");
    }
    assert_eq!(c["floor"]["class"], "C");
    assert_eq!(c["floor"]["speed_m_s"], 1.0);
    sdu(&["frequency", "--concept", "coilover", "--speed", "1"])
        .expect_code(2)
        .stderr_has(&["--speed", "--floor-class"]);
    sdu(&["frequency", "--concept", "coilover", "--floor-class", "Z"])
        .expect_code(2)
        .stderr_has(&["--floor-class"]);
    sdu(&[
        "frequency",
        "--concept",
        "coilover",
        "--floor-class",
        "C",
        "--speed",
        "-1",
    ])
    .expect_code(2)
    .stderr_has(&["--speed"]);
}

/// `sdu frequency --vehicle`: the passive vehicle twin's modes named heave, pitch, roll and
/// wheel hop; the floor under FL seen at FL is the floor under FR seen at FR (mirror
/// symmetry); flags that cannot apply exit 2 with the reason.
#[test]
fn frequency_of_the_vehicle_twin() {
    let run = |corner: &str| {
        let r = sdu(&[
            "frequency",
            "--concept",
            "coilover",
            "--form",
            "thesis",
            "--vehicle",
            "--corner",
            corner,
            "--points",
            "3",
            "--format",
            "json",
        ]);
        r.expect_code(0);
        r.json()
    };
    let (fl, fr) = (run("fl"), run("FR"));
    assert_eq!(fl["frame"], "vehicle");
    assert_eq!(fr["corner"], "fr");
    let labels: Vec<&str> = fl["modes"]
        .as_array()
        .expect("modes")
        .iter()
        .filter_map(|m| m["label"].as_str())
        .collect();
    for l in ["heave", "pitch", "roll", "wheel hop"] {
        assert!(labels.contains(&l), "{l} in {labels:?}");
    }
    for k in 0..3 {
        let m = |j: &serde_json::Value| {
            j["response"][1]["outputs"][k]["magnitude"]
                .as_f64()
                .expect("|H|")
        };
        assert!((m(&fl) / m(&fr) - 1.0).abs() < 1e-6, "output {k}");
    }
    for (args, flag) in [
        (&["--corner", "fl"][..], "--corner"),
        (&["--vehicle", "--frame", "2dof"][..], "--frame"),
        (&["--vehicle", "--amplitude", "1mm"][..], "--amplitude"),
        (&["--vehicle", "--corner", "middle"][..], "--corner"),
    ] {
        let mut a = vec!["frequency", "--concept", "coilover"];
        a.extend_from_slice(args);
        sdu(&a).expect_code(2).stderr_has(&[flag]);
    }
}

/// `sdu frequency --vehicle --corner fl --amplitude … --law …`: the stepped sine with the
/// controller in the loop (the SIL rig on a shaker under FL): the law is named in the JSON,
/// no fault, the three corner outputs measured; combinations that cannot apply exit 2.
#[test]
fn frequency_stepped_sine_with_the_controller_in_the_loop() {
    let r = sdu(&[
        "frequency",
        "--concept",
        "oleo",
        "--vehicle",
        "--corner",
        "fl",
        "--amplitude",
        "1mm",
        "--law",
        "passive",
        "--f-min",
        "3",
        "--f-max",
        "4",
        "--points",
        "2",
        "--format",
        "json",
    ]);
    r.expect_code(0);
    let j = r.json();
    assert_eq!(j["stepped_sine_law_in_loop"], "passive");
    assert_eq!(
        j["stepped_sine_faults"].as_array().map(Vec::len),
        Some(0),
        "{j}"
    );
    let outs = j["stepped_sine"][0]["response"][0]["outputs"]
        .as_array()
        .expect("outputs");
    assert_eq!(outs.len(), 3);
    // Near the linear twin at 3 Hz (1 mm: the oleo's quadratic orifice adds some 7 %).
    let lin = j["response"][0]["outputs"][0]["magnitude"]
        .as_f64()
        .expect("lin");
    let sine = outs[0]["magnitude"].as_f64().expect("sine");
    assert!((sine / lin - 1.0).abs() < 0.15, "{sine} vs {lin}");
    for (args, flag) in [
        (&["--law", "passive"][..], "--law"),
        (
            &[
                "--vehicle",
                "--corner",
                "fl",
                "--amplitude",
                "1mm",
                "--law",
                "bogus",
            ][..],
            "--law",
        ),
        (&["--vehicle", "--amplitude", "1mm"][..], "--corner"),
        (
            &[
                "--vehicle",
                "--corner",
                "fl",
                "--amplitude",
                "1mm",
                "--f-max",
                "100",
            ][..],
            "--f-max",
        ),
        (
            &[
                "--vehicle",
                "--corner",
                "fl",
                "--amplitude",
                "1mm",
                "--form",
                "thesis",
            ][..],
            "--form physical",
        ),
    ] {
        let mut a = vec!["frequency", "--concept", "oleo"];
        a.extend_from_slice(args);
        sdu(&a).expect_code(2).stderr_has(&[flag]);
    }
}

/// `sdu frequency`: modes and the Bode table of the linearised quarter car, as JSON and
/// CSV, the response at 0.5 Hz close to the static gain (a body that follows the floor:
/// stroke → 0, body acceleration → −ω²·z); bad input exits 2 naming the flag.
#[test]
fn frequency_reports_modes_and_the_response() {
    let d = crate::common::TempDir::new("frequency");
    let csv = d.path("bode.csv");
    let r = sdu(&[
        "frequency",
        "--concept",
        "coilover",
        "--form",
        "thesis",
        "--frame",
        "2dof",
        "--f-min",
        "0.05",
        "--f-max",
        "50",
        "--points",
        "5",
        "--format",
        "json",
        "--csv",
        &csv,
    ]);
    r.expect_code(0);
    let j = r.json();
    let modes = j["modes"].as_array().expect("modes");
    assert_eq!(modes.len(), 2, "{j}");
    let resp = j["response"].as_array().expect("response");
    assert_eq!(resp.len(), 5);
    let first = &resp[0]["outputs"];
    let w = 2.0 * std::f64::consts::PI * 0.05;
    let acc = first[0]["magnitude"].as_f64().expect("|H|");
    assert!((acc / (w * w) - 1.0).abs() < 0.01, "{acc}");
    let text = std::fs::read_to_string(&csv).expect("csv");
    let head = text.lines().next().expect("header");
    assert!(
        head.starts_with("frequency_hz,body_acceleration_m_s2_magnitude_per_m"),
        "{head}"
    );
    assert_eq!(text.lines().count(), 6);
    // The stepped sine of the linear coil-over: its first harmonic is the linear |H|.
    let r = sdu(&[
        "frequency",
        "--concept",
        "coilover",
        "--form",
        "thesis",
        "--f-min",
        "1",
        "--f-max",
        "8",
        "--points",
        "2",
        "--amplitude",
        "1mm",
        "--format",
        "json",
    ]);
    r.expect_code(0);
    let j = r.json();
    let lin = j["response"][1]["outputs"][0]["magnitude"]
        .as_f64()
        .expect("|H|");
    let sine = &j["stepped_sine"][0];
    assert_eq!(sine["amplitude_m"], 0.001);
    let got = sine["response"][1]["outputs"][0]["magnitude"]
        .as_f64()
        .expect("|H1|");
    assert!((got / lin - 1.0).abs() < 0.01, "{got} vs {lin}");
    sdu(&[
        "frequency",
        "--concept",
        "coilover",
        "--amplitude",
        "1 parsec",
    ])
    .expect_code(2)
    .stderr_has(&["--amplitude"]);
    sdu(&["frequency", "--concept", "coilover", "--amplitude", "2m"])
        .expect_code(2)
        .stderr_has(&["road.sine.amplitude_m"]);
    sdu(&["frequency", "--concept", "coilover", "--f-max", "1e9"])
        .expect_code(2)
        .stderr_has(&["--f-max"]);
    sdu(&["frequency", "--concept", "nope"])
        .expect_code(2)
        .stderr_has(&["--concept"]);
    sdu(&["frequency", "--concept", "coilover", "--points", "1"])
        .expect_code(2)
        .stderr_has(&["--points"]);
}
