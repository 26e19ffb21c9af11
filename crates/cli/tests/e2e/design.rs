//! `sdu design` and `sdu sweep`: JSON shape, thesis values through the
//! embedded configuration, exit codes (0 ok, 1 a failed check or run, 2 bad input), the
//! configuration changing the answers, sweep results equal to single `sdu simulate` runs,
//! shards merging to the unsharded sweep.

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
    assert_eq!(c["demand"], 146.91);
    assert_eq!(c["capacity"], 61.53);
    // margin = capacity/demand − 1
    assert!((c["margin_pct"].as_f64().expect("m") - (61.53 / 146.91 - 1.0) * 100.0).abs() < 1e-9);
    assert_eq!(check(&j, "valve.strut_pressure")["status"], "PASS");
    // Physical method: the bump simulation supplies the strut pressure.
    let p = sdu(&["design", "checks", "--format", "json"]);
    p.expect_code(1);
    let j = p.json();
    assert_eq!(check(&j, "gearbox.output_torque")["status"], "PASS");
    assert_eq!(check(&j, "gearbox.input_speed")["status"], "FAIL");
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

/// Parse a sweep CSV into (header, rows), with a CSV reader (cells may be quoted).
fn read_csv(path: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).expect("csv");
    let header = r
        .headers()
        .expect("header")
        .iter()
        .map(str::to_string)
        .collect();
    let rows = r
        .records()
        .map(|rec| rec.expect("row").iter().map(str::to_string).collect())
        .collect();
    (header, rows)
}

const FAST: &[&str] = &["--duration", "0.3", "--sample-rate", "2000"];

#[test]
fn sweep_rows_equal_single_simulate_runs() {
    let d = TempDir::new("sweep-eq");
    let out = d.path("s.csv");
    let mut args = vec![
        "sweep",
        "--concept",
        "coilover",
        "--frame",
        "1dof,2dof",
        "--param",
        "strut.coilover.stiffness_n_per_m=30000..50000:3",
        "--out",
        &out,
        "--no-progress",
    ];
    args.extend_from_slice(FAST);
    sdu(&args).expect_code(0);
    let (h, rows) = read_csv(&out);
    assert_eq!(rows.len(), 6);
    assert_eq!(
        &h[..7],
        &[
            "run",
            "concept",
            "form",
            "frame",
            "road",
            "strut.coilover.stiffness_n_per_m",
            "status"
        ]
    );
    for r in &rows {
        assert_eq!(r[6], "ok");
        let k = &r[5];
        let mut sim = vec![
            "simulate",
            "--concept",
            "coilover",
            "--frame",
            r[3].as_str(),
            "--format",
            "json",
        ];
        let set = format!("strut.coilover.stiffness_n_per_m={k}");
        sim.extend_from_slice(&["--set", &set]);
        sim.extend_from_slice(FAST);
        let s = sdu(&sim);
        s.expect_code(0);
        let j = s.json();
        let mut compared = 0;
        for (name, cell) in h.iter().zip(r).skip(7) {
            match &j[name] {
                Value::Number(x) => {
                    // Equal to the last bits: serde_json's default float parser (no
                    // `float_roundtrip` feature) may round the JSON text 1 ulp off, while the
                    // CSV cell is Rust's round-trip formatting, parsed exactly.
                    let v: f64 = cell.parse().expect("number");
                    let w = x.as_f64().expect("f64");
                    assert!(
                        (v - w).abs() <= 2.0 * f64::EPSILON * w.abs(),
                        "run {} {name}: {v} vs {w}",
                        r[0]
                    );
                    compared += 1;
                }
                Value::Bool(b) => {
                    assert_eq!(cell.parse::<f64>().expect("flag"), f64::from(u8::from(*b)));
                }
                Value::Null => assert!(cell.is_empty(), "{name}: {cell}"),
                other => panic!("{name}: {other}"),
            }
        }
        assert!(compared > 10, "only {compared} metrics compared");
    }
}

#[test]
fn shards_merge_to_the_unsharded_sweep_and_random_is_reproducible() {
    let d = TempDir::new("shards");
    let base = |out: &str| -> Vec<String> {
        let mut v: Vec<String> = [
            "sweep",
            "--concept",
            "coilover",
            "--frame",
            "1dof",
            "--random",
            "11",
            "--seed",
            "42",
            "--param",
            "strut.coilover.stiffness_n_per_m=20000..60000:2",
            "--param",
            "strut.coilover.damping_n_s_per_m=500,1000,2000",
            "--no-progress",
            "--out",
            out,
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        v.extend(FAST.iter().map(|s| s.to_string()));
        v
    };
    let all = d.path("all.csv");
    sdu(&base(&all)).expect_code(0);
    let mut parts = Vec::new();
    for i in 1..=3 {
        let p = d.path(&format!("part{i}.csv"));
        let mut a = base(&p);
        a.extend(["--shard".to_string(), format!("{i}/3")]);
        sdu(&a).expect_code(0);
        parts.push(p);
    }
    let merged = d.path("merged.csv");
    // Shards in any order.
    sdu(&[
        "sweep", "merge", &parts[2], &parts[0], &parts[1], "--out", &merged,
    ])
    .expect_code(0);
    let a = std::fs::read_to_string(&all).expect("all");
    let m = std::fs::read_to_string(&merged).expect("merged");
    assert_eq!(a, m, "merged shards must equal the unsharded sweep");
    // Random values: in range, from the list, the same for the same seed.
    let (_, rows) = read_csv(&all);
    assert_eq!(rows.len(), 11);
    for r in &rows {
        let k: f64 = r[5].parse().expect("k");
        let c: f64 = r[6].parse().expect("c");
        assert!((20000.0..=60000.0).contains(&k));
        assert!([500.0, 1000.0, 2000.0].contains(&c));
    }
    let again = d.path("again.csv");
    sdu(&base(&again)).expect_code(0);
    assert_eq!(a, std::fs::read_to_string(&again).expect("again"));
    // Merging the same shard twice is refused.
    let r = sdu(&[
        "sweep",
        "merge",
        &parts[0],
        &parts[0],
        "--out",
        &d.path("dup.csv"),
    ]);
    r.expect_code(2).stderr_has(&["appears in both"]);
    // A shard whose last row was cut off mid-row (a copy that stopped short) is refused,
    // naming the file and the line; the output is not written and no temporary file is left.
    let text = std::fs::read_to_string(&parts[1]).expect("part 2");
    let last = text.trim_end().rfind('\n').expect("two lines") + 1;
    let cut_at = last + (text.len() - last) / 2;
    let lines = text.lines().count();
    let cut = d.file_arg("cut.csv", &text[..cut_at]);
    let out = d.path("cut-merged.csv");
    let r = sdu(&["sweep", "merge", &parts[0], &cut, &parts[2], "--out", &out]);
    r.expect_code(2).stderr_has(&[
        &format!("cut.csv:{lines}: "),
        "field(s) where the header has",
    ]);
    assert!(
        !std::path::Path::new(&out).exists(),
        "a refused merge writes no CSV"
    );
    let left: Vec<String> = std::fs::read_dir(d.arg(""))
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
}

#[test]
fn sweep_objective_constraint_and_bad_input() {
    let d = TempDir::new("objective");
    let out = d.path("o.csv");
    let mut args = vec![
        "sweep",
        "--concept",
        "coilover",
        "--frame",
        "1dof",
        "--param",
        "strut.coilover.damping_n_s_per_m=500..3000:6",
        "--objective",
        "peak_body_acceleration_m_s2",
        "--constraint",
        "max_stroke_m<=0.0099",
        "--top",
        "3",
        "--format",
        "json",
        "--no-progress",
        "--out",
        &out,
    ];
    args.extend_from_slice(FAST);
    let r = sdu(&args);
    r.expect_code(0);
    let j = r.json();
    let best = j["best"].as_array().expect("best");
    assert!(!best.is_empty() && best.len() <= 3);
    // Sorted ascending, all feasible, and nothing feasible in the CSV beats the first.
    let (h, rows) = read_csv(&out);
    let oi = h
        .iter()
        .position(|c| c == "peak_body_acceleration_m_s2")
        .expect("col");
    let si = h.iter().position(|c| c == "max_stroke_m").expect("col");
    let feasible_min = rows
        .iter()
        .filter(|r| r[si].parse::<f64>().expect("s") <= 0.0099)
        .map(|r| r[oi].parse::<f64>().expect("o"))
        .fold(f64::INFINITY, f64::min);
    assert_eq!(
        best[0]["peak_body_acceleration_m_s2"].as_f64(),
        Some(feasible_min)
    );
    for w in best.windows(2) {
        assert!(
            w[0]["peak_body_acceleration_m_s2"].as_f64()
                <= w[1]["peak_body_acceleration_m_s2"].as_f64()
        );
    }
    for b in best {
        assert!(b["max_stroke_m"].as_f64().expect("s") <= 0.0099);
    }

    let o = d.path("bad.csv");
    let sweep = |extra: &[&str]| {
        let mut a = vec![
            "sweep",
            "--concept",
            "coilover",
            "--out",
            o.as_str(),
            "--no-progress",
        ];
        a.extend_from_slice(FAST);
        a.extend_from_slice(extra);
        a.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    bad_input(
        &sweep(&["--param", "strut.coilover.stiffness_n_per_m=1..2:0"]),
        &["no points"],
    );
    bad_input(
        &sweep(&["--param", "strut.coilover.stifness_n_per_m=1..2:3"]),
        &["unknown key", "strut.coilover.stiffness_n_per_m"],
    );
    bad_input(
        &sweep(&["--param", "unit.wheel_radius_m=-1..0.1:3"]),
        &["allowed range", "unit.wheel_radius_m"],
    );
    bad_input(
        &sweep(&["--objective", "nonsense_metric"]),
        &["unknown metric", "peak_body_acceleration_m_s2"],
    );
    bad_input(
        &sweep(&["--constraint", "max_stroke_m=3"]),
        &["METRIC<=VALUE"],
    );
    bad_input(&sweep(&["--shard", "4/3"]), &["1 <= I <= N"]);
    bad_input(&sweep(&["--concept", "banana"]), &["--concept"]);
    assert!(
        !std::path::Path::new(&o).exists(),
        "a rejected sweep writes no CSV"
    );
}
