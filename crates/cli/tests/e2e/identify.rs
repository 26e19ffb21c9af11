//! `sdu bench-test` → `sdu identify` → `--write-config` → `sdu config show --config`, and
//! bad input (exit 2, the location on stderr) and an unidentifiable set (exit 1).

use crate::common::{TempDir, bad_input, sdu};

const FIT: &str =
    "strut.oleo.discharge_coefficient,strut.oleo.seal_friction_n,strut.oleo.polytropic_exponent";
/// The true values of the bench record; each differs from the embedded default the fit
/// starts from.
const TRUTH: [(&str, f64); 3] = [
    ("strut.oleo.discharge_coefficient", 0.62),
    ("strut.oleo.seal_friction_n", 65.0),
    ("strut.oleo.polytropic_exponent", 1.25),
];

fn bench(dir: &TempDir, name: &str) -> String {
    let out = dir.path(name);
    let mut args: Vec<String> = [
        "bench-test",
        "--programme",
        "sine",
        "--amplitude",
        "5mm",
        "--frequency",
        "1,2",
        "--sample-rate-hz",
        "500",
        "--force-noise-n",
        "20",
        "--pressure-noise-pa",
        "2000",
        "--stroke-noise-m",
        "1e-6",
        "--seed",
        "3",
        "--out",
        &out,
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for (k, v) in TRUTH {
        args.push("--set".into());
        args.push(format!("{k}={v}"));
    }
    sdu(&args).expect_code(0);
    out
}

#[test]
fn bench_test_then_identify_then_the_overlay_loads_with_the_fitted_values() {
    let dir = TempDir::new("identify-roundtrip");
    let data = bench(&dir, "bench.csv");
    let toml = dir.path("fitted.toml");
    let out = dir.arg("out");
    let r = sdu(&[
        "identify",
        "--data",
        &data,
        "--model",
        "oleo",
        "--fit",
        FIT,
        "--write-config",
        &toml,
        "--out",
        &out,
        "--format",
        "json",
    ]);
    r.expect_code(0);
    let j = r.json();
    assert_eq!(j["identifiable"], true);
    let params = j["parameters"].as_array().expect("parameters");
    let shown = sdu(&["config", "show", "--config", &toml]);
    shown.expect_code(0);
    for ((key, truth), p) in TRUTH.iter().zip(params) {
        assert_eq!(p["key"], *key);
        let v = p["value"].as_f64().expect("value");
        let se = p["std_error"].as_f64().expect("std error");
        assert!(
            (v - truth).abs() <= 3.0 * se,
            "{key} = {v} ± {se}, truth {truth}"
        );
        let name = key.rsplit('.').next().expect("name");
        shown.stdout_has(&[&format!("{name} = {v:?}")]);
    }
    assert!(std::path::Path::new(&out).join("identify.svg").is_file());
    assert!(std::path::Path::new(&out).join("identify.json").is_file());
}

#[test]
fn bad_bench_data_and_bad_keys_exit_2_naming_where() {
    let dir = TempDir::new("identify-bad");
    let data = bench(&dir, "bench.csv");
    let text = std::fs::read_to_string(&data).expect("read");
    let mut lines: Vec<&str> = text.lines().collect();
    lines[9] = "0.018,x,1,2"; // line 10
    let broken = dir.file_arg("broken.csv", &(lines.join("\n") + "\n"));
    bad_input(
        &["identify", "--data", &broken, "--fit", FIT],
        &["broken.csv:10", "stroke_m", "`x` is not a number"],
    );
    bad_input(
        &[
            "identify",
            "--data",
            &data,
            "--fit",
            "strut.oleo.discharge_coeficient",
        ],
        &["no such key", "strut.oleo.discharge_coefficient"],
    );
    bad_input(
        &[
            "identify",
            "--data",
            &data,
            "--fit",
            "strut.coilover.stiffness_n_per_m",
        ],
        &["not a parameter of the oleo strut"],
    );
    bad_input(
        &[
            "identify",
            "--data",
            &data,
            "--fit",
            FIT,
            "--column",
            "force_n=F_meas",
        ],
        &["no column `F_meas` (for force_n)", "bench.csv:1"],
    );
    bad_input(
        &[
            "bench-test",
            "--programme",
            "triangle",
            "--frequency",
            "1",
            "--out",
            &dir.path("t.csv"),
        ],
        &["--frequency does not apply to --programme triangle"],
    );
}

#[test]
fn a_parameter_without_effect_exits_1_named_and_writes_no_overlay() {
    let dir = TempDir::new("identify-unidentifiable");
    let data = bench(&dir, "bench.csv");
    let toml = dir.path("fitted.toml");
    let r = sdu(&[
        "identify",
        "--data",
        &data,
        "--fit",
        "strut.oleo.seal_friction_n,strut.oleo.end_stop_damping_n_s_per_m",
        "--write-config",
        &toml,
    ]);
    r.expect_code(1)
        .stdout_has(&["not identifiable", "strut.oleo.end_stop_damping_n_s_per_m"])
        .stderr_has(&["not written", "strut.oleo.end_stop_damping_n_s_per_m"]);
    assert!(!std::path::Path::new(&toml).exists());
}

#[test]
fn a_drop_record_round_trips_through_identify() {
    // A release from zero height (a step load: the stroke rate is continuous at contact,
    // docs/identify.md "Drop records").
    let dir = TempDir::new("identify-drop");
    let data = dir.path("drop.csv");
    let mut args: Vec<String> = [
        "bench-test",
        "--programme",
        "drop",
        "--drop-height",
        "0mm",
        "--duration",
        "2",
        "--force-noise-n",
        "20",
        "--pressure-noise-pa",
        "2000",
        "--stroke-noise-m",
        "1e-6",
        "--seed",
        "3",
        "--format",
        "json",
        "--out",
        &data,
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for (k, v) in TRUTH {
        args.push("--set".into());
        args.push(format!("{k}={v}"));
    }
    let b = sdu(&args);
    b.expect_code(0);
    let j = b.json();
    assert_eq!(j["drop"]["mass_kg"], 250.0);
    assert!(j["drop"]["free_stroke_m"].as_f64().expect("free stroke") < -0.02);
    let r = sdu(&[
        "identify", "--data", &data, "--fit", FIT, "--format", "json",
    ]);
    r.expect_code(0);
    let j = r.json();
    assert_eq!(j["identifiable"], true);
    let params = j["parameters"].as_array().expect("parameters");
    for ((key, truth), p) in TRUTH.iter().zip(params) {
        let v = p["value"].as_f64().expect("value");
        let se = p["std_error"].as_f64().expect("std error");
        assert!(
            (v - truth).abs() <= 3.0 * se,
            "{key} = {v} ± {se}, truth {truth}"
        );
    }
}

#[test]
fn drop_flags_out_of_range_or_with_another_programme_exit_2_naming_the_flag() {
    let dir = TempDir::new("identify-drop-bad");
    let out = dir.path("d.csv");
    for (extra, needle) in [
        (
            &["--programme", "drop", "--drop-height", "2m"][..],
            "--drop-height",
        ),
        (
            &["--programme", "drop", "--drop-height=-1mm"][..],
            "--drop-height",
        ),
        (
            &["--programme", "drop", "--drop-height", "20"][..],
            "--drop-height",
        ),
        (
            &["--programme", "drop", "--drop-mass", "0"][..],
            "--drop-mass",
        ),
        (
            &["--programme", "drop", "--drop-mass", "1e4"][..],
            "--drop-mass",
        ),
        (
            &["--programme", "drop", "--duration", "0"][..],
            "--duration",
        ),
        (
            &["--programme", "drop", "--amplitude", "5mm"][..],
            "--amplitude does not apply",
        ),
        (
            &["--programme", "drop", "--frequency", "1"][..],
            "--frequency does not apply",
        ),
        (
            &["--programme", "drop", "--cycles", "3"][..],
            "--cycles does not apply",
        ),
        (
            &["--programme", "sine", "--drop-mass", "100"][..],
            "--drop-mass does not apply",
        ),
        (
            &["--programme", "triangle", "--drop-height", "1mm"][..],
            "--drop-height does not apply",
        ),
    ] {
        let mut args = vec!["bench-test"];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--out", &out]);
        bad_input(&args, &[needle]);
    }
}
