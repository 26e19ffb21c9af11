//! Core commands: exit codes, error messages (file, line, key, allowed range), the files
//! `simulate` and `compare` write, and that nothing already written is lost when a later run
//! is rejected. Every command goes through `common::sdu`, which checks the binary never panics.

use super::common::*;
use serde_json::Value;
use std::path::Path;

/// Short simulate options used wherever the test does not need more.
const FAST: &[&str] = &["--duration", "0.2", "--sample-rate", "2000"];

/// Write a config file into `dir` and run `sdu --config FILE config show`; must be bad input
/// naming `FILE:line` and every one of `needles`.
fn bad_config_file(dir: &TempDir, name: &str, text: &str, line: usize, needles: &[&str]) -> Run {
    let path = dir.file(name, text);
    let at = format!("{}:{line}", path.display());
    let path_arg = path.display().to_string();
    let r = bad_input(&["--config", path_arg.as_str(), "config", "show"], needles);
    r.stderr_has(&[at.as_str()]);
    r
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("read {}: {e}", path.display()))
}

fn json_of(text: &str, what: &str) -> Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("{what} is not JSON ({e}):\n{text}"))
}

fn assert_svg(path: &Path) {
    let text = read(path);
    assert!(
        text.trim_start().starts_with("<svg"),
        "{} does not start with <svg: {:?}",
        path.display(),
        text.chars().take(80).collect::<String>()
    );
}

// ---------------------------------------------------------------------------------------------
// 1. Configuration errors in a `--config` file.
// ---------------------------------------------------------------------------------------------

#[test]
fn config_file_wrong_type_names_file_line_key_and_what_is_allowed() {
    let d = TempDir::new("cfg-wrong-type");
    bad_config_file(
        &d,
        "wrong_type.toml",
        "# a unit file\n\n[unit]\nsprung_mass_kg = \"heavy\"\n",
        4,
        &[
            "`unit.sprung_mass_kg`",
            "must be a number",
            "[kg]",
            "string",
        ],
    );
}

#[test]
fn config_file_unknown_key_names_line_and_suggests_the_near_key() {
    let d = TempDir::new("cfg-unknown-key");
    bad_config_file(
        &d,
        "typo.toml",
        "[unit]\nunsprung_mass_kg = 30.0\n\nsprung_mas_kg = 180.0\n",
        4,
        &[
            "unknown key `unit.sprung_mas_kg`",
            "did you mean `unit.sprung_mass_kg`",
            "sdu config schema",
        ],
    );
}

#[test]
fn config_file_unknown_table_names_line_and_table() {
    let d = TempDir::new("cfg-unknown-table");
    bad_config_file(
        &d,
        "table.toml",
        "[unit]\nsprung_mass_kg = 200.0\n\n[nosuch]\nx_m = 3.0\n",
        4,
        &["unknown table `[nosuch]`", "known tables"],
    );
    // A table under a known section, too.
    bad_config_file(
        &d,
        "subtable.toml",
        "\n[strut.nosuch]\nx_m = 3.0\n",
        2,
        &["unknown table `[strut.nosuch]`", "known tables"],
    );
}

#[test]
fn config_file_nan_and_infinity_are_rejected_with_the_range() {
    let d = TempDir::new("cfg-not-finite");
    for (name, lit) in [
        ("nan.toml", "nan"),
        ("inf.toml", "inf"),
        ("ninf.toml", "-inf"),
    ] {
        bad_config_file(
            &d,
            name,
            &format!("[vehicle]\nmass_kg = 1000.0\n[unit]\nsprung_mass_kg = {lit}\n"),
            4,
            &[
                "`unit.sprung_mass_kg`",
                "must be a finite number",
                lit,
                "allowed: 1 <= value <= 100000",
            ],
        );
    }
}

#[test]
fn config_file_out_of_range_names_the_allowed_range() {
    let d = TempDir::new("cfg-range");
    bad_config_file(
        &d,
        "negative_mass.toml",
        "[unit]\n# below zero\nsprung_mass_kg = -5\n",
        3,
        &[
            "`unit.sprung_mass_kg` = -5 [kg] is out of range",
            "allowed: 1 <= value <= 100000 [kg]",
        ],
    );
    bad_config_file(
        &d,
        "gas_column.toml",
        "[strut.oleo]\nouter_radius_m = 0.045\ngas_column_m = 0\n",
        3,
        &[
            "`strut.oleo.gas_column_m` = 0 [m] is out of range",
            "allowed: 0 < value <= 1 [m]",
        ],
    );
}

#[test]
fn config_file_integer_key_rejects_a_fraction() {
    let d = TempDir::new("cfg-integer");
    bad_config_file(
        &d,
        "steps.toml",
        "[stepper]\nholding_torque_n_m = 0.083\nsteps_per_rev = 200.5\n",
        3,
        &[
            "`stepper.steps_per_rev`",
            "whole number",
            "200.5",
            "[steps/rev]",
        ],
    );
}

#[test]
fn config_file_syntax_error_names_the_line() {
    let d = TempDir::new("cfg-syntax");
    bad_config_file(
        &d,
        "syntax.toml",
        "[unit]\nsprung_mass_kg = 250.0\n# next line is broken\nunsprung_mass_kg = = 3\n",
        4,
        &["TOML syntax error"],
    );
    bad_config_file(
        &d,
        "string.toml",
        "[unit]\n\nsprung_mass_kg = \"unterminated\n",
        3,
        &["TOML syntax error"],
    );
    bad_config_file(
        &d,
        "duplicate.toml",
        "[unit]\nsprung_mass_kg = 1.0\nsprung_mass_kg = 2.0\n",
        3,
        &["TOML syntax error", "duplicate key"],
    );
}

#[test]
fn config_file_inconsistent_keys_name_both_keys_and_the_rule() {
    let d = TempDir::new("cfg-inconsistent");
    bad_config_file(
        &d,
        "radii.toml",
        "[strut.oleo]\nouter_radius_m = 0.045\ninner_radius_m = 0.05\n",
        3,
        &[
            "inconsistent values",
            "inner cylinder radius must be smaller than the outer cylinder radius",
            "strut.oleo.inner_radius_m",
            "strut.oleo.outer_radius_m",
        ],
    );
}

#[test]
fn config_file_missing_names_the_path() {
    let d = TempDir::new("cfg-missing");
    let path = d.arg("does-not-exist.toml");
    bad_input(
        &["--config", path.as_str(), "config", "show"],
        &["cannot read configuration file", path.as_str()],
    );
}

#[test]
fn config_file_missing_message_does_not_repeat_the_os_error() {
    let d = TempDir::new("cfg-missing-twice");
    let path = d.arg("does-not-exist.toml");
    let r = bad_input(&["--config", path.as_str(), "config", "show"], &[]);
    assert_eq!(
        r.stderr.matches("os error 2").count(),
        1,
        "stderr:\n{}",
        r.stderr
    );
}

#[test]
fn config_file_errors_stop_simulate_and_compare_too() {
    let d = TempDir::new("cfg-other-commands");
    let path = d.file("bad.toml", "[unit]\nsprung_mass_kg = -5\n");
    let p = path.display().to_string();
    let at = format!("{p}:2");
    let mut args = vec!["--config", p.as_str(), "simulate", "--concept", "oleo"];
    args.extend_from_slice(FAST);
    bad_input(&args, &[at.as_str(), "out of range"]);
    let mut args = vec!["compare", "--config", p.as_str()];
    args.extend_from_slice(FAST);
    bad_input(&args, &[at.as_str(), "out of range"]);
    bad_input(
        &["config", "schema", "--config", p.as_str()],
        &[at.as_str(), "out of range"],
    );
}

#[test]
fn config_file_hex_integer_is_read_correctly() {
    let d = TempDir::new("cfg-hex");
    let path = d.file("hex.toml", "[stepper]\nsteps_per_rev = 0x1F4\n");
    let p = path.display().to_string();
    let r = sdu(&["--config", p.as_str(), "config", "show"]);
    r.expect_code(0).stdout_has(&["steps_per_rev = 500 "]);
}

#[test]
fn config_file_huge_integer_is_out_of_range() {
    let d = TempDir::new("cfg-huge-int");
    bad_config_file(
        &d,
        "huge.toml",
        "[unit]\nsprung_mass_kg = 99999999999999999999\n",
        2,
        &["out of range", "allowed: 1 <= value <= 100000"],
    );
}

#[test]
fn config_file_unknown_table_suggests_the_near_table() {
    let d = TempDir::new("cfg-table-hint");
    bad_config_file(
        &d,
        "oleoo.toml",
        "[strut.oleoo]\ngas_column_m = 0.03\n",
        1,
        &["did you mean `[strut.oleo]`"],
    );
}

// ---------------------------------------------------------------------------------------------
// 2. The same classes via `--set`.
// ---------------------------------------------------------------------------------------------

#[test]
fn set_out_of_range_names_argument_key_and_range() {
    bad_input(
        &["--set", "unit.sprung_mass_kg=-5", "config", "show"],
        &[
            "--set unit.sprung_mass_kg=-5",
            "`unit.sprung_mass_kg` = -5 [kg] is out of range",
            "allowed: 1 <= value <= 100000 [kg]",
        ],
    );
    bad_input(
        &["config", "show", "--set", "strut.oleo.gas_column_m=0"],
        &[
            "--set strut.oleo.gas_column_m=0",
            "`strut.oleo.gas_column_m`",
            "allowed: 0 < value <= 1 [m]",
        ],
    );
}

#[test]
fn set_wrong_type_names_argument_and_key() {
    bad_input(
        &["--set", "unit.sprung_mass_kg=abc", "config", "show"],
        &[
            "--set unit.sprung_mass_kg=abc",
            "`unit.sprung_mass_kg` must be a number [kg]",
            "abc",
        ],
    );
    bad_input(
        &["--set", "unit.sprung_mass_kg=\"x\"", "config", "show"],
        &[
            "--set unit.sprung_mass_kg=\"x\"",
            "must be a number",
            "string",
        ],
    );
    bad_input(
        &["--set", "stepper.steps_per_rev=2.5", "config", "show"],
        &["--set stepper.steps_per_rev=2.5", "whole number"],
    );
}

#[test]
fn set_not_finite_names_argument_key_and_range() {
    for v in ["nan", "inf"] {
        let arg = format!("unit.sprung_mass_kg={v}");
        let shown = format!("--set {arg}");
        bad_input(
            &["--set", arg.as_str(), "config", "show"],
            &[
                shown.as_str(),
                "`unit.sprung_mass_kg` must be a finite number",
                "allowed: 1 <= value <= 100000",
            ],
        );
    }
}

#[test]
fn set_unknown_key_names_argument_and_hints() {
    bad_input(
        &["--set", "nosuchkey=1", "config", "show"],
        &[
            "--set nosuchkey=1",
            "unknown key `nosuchkey`",
            "sdu config schema",
        ],
    );
    bad_input(
        &["--set", "unit.sprung_mas_kg=180", "config", "show"],
        &[
            "--set unit.sprung_mas_kg=180",
            "unknown key `unit.sprung_mas_kg`",
            "did you mean `unit.sprung_mass_kg`",
        ],
    );
}

#[test]
fn set_without_value_shows_the_expected_shape() {
    for arg in ["novalue", "unit.sprung_mass_kg=", "=3"] {
        let shown = format!("--set {arg}");
        bad_input(
            &["--set", arg, "config", "show"],
            &[
                shown.as_str(),
                "expected key=value",
                "unit.sprung_mass_kg=180",
            ],
        );
    }
}

#[test]
fn set_inconsistent_names_the_key_and_the_rule() {
    bad_input(
        &["--set", "strut.oleo.inner_radius_m=0.05", "config", "show"],
        &[
            "--set strut.oleo.inner_radius_m",
            "inconsistent values",
            "inner cylinder radius must be smaller than the outer cylinder radius",
        ],
    );
}

#[test]
fn set_inconsistent_names_the_whole_argument() {
    bad_input(
        &["--set", "strut.oleo.inner_radius_m=0.05", "config", "show"],
        &["--set strut.oleo.inner_radius_m=0.05"],
    );
}

#[test]
fn set_that_breaks_a_rule_with_a_file_key_is_named() {
    let d = TempDir::new("set-inconsistent-file");
    let path = d.file("inner.toml", "[strut.oleo]\ninner_radius_m = 0.04\n");
    let p = path.display().to_string();
    bad_input(
        &[
            "--config",
            p.as_str(),
            "--set",
            "strut.oleo.outer_radius_m=0.038",
            "config",
            "show",
        ],
        &[
            "--set strut.oleo.outer_radius_m=0.038",
            "inconsistent values",
        ],
    );
}

#[test]
fn set_errors_stop_simulate() {
    let mut args = vec![
        "simulate",
        "--concept",
        "oleo",
        "--set",
        "unit.sprung_mass_kg=-5",
    ];
    args.extend_from_slice(FAST);
    bad_input(&args, &["--set unit.sprung_mass_kg=-5", "out of range"]);
}

// ---------------------------------------------------------------------------------------------
// 3. `--set` is applied; `config show` and `config schema`.
// ---------------------------------------------------------------------------------------------

/// The `[section]` / `name = value` lines of `config show` as `(full key, rest of line)`.
fn shown_keys(show: &str) -> Vec<(String, String)> {
    let mut section = String::new();
    let mut out = Vec::new();
    for line in show.lines() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        if let Some(s) = l.strip_prefix('[').and_then(|s| s.strip_suffix(']')) {
            section = s.to_string();
            continue;
        }
        let (name, rest) = l
            .split_once(" = ")
            .expect("`name = value` line in config show");
        let key = if section.is_empty() {
            name.to_string()
        } else {
            format!("{section}.{name}")
        };
        out.push((key, rest.to_string()));
    }
    out
}

#[test]
fn set_is_applied_and_shown_as_set() {
    let r = sdu(&["config", "show", "--set", "unit.sprung_mass_kg=180"]);
    r.expect_code(0);
    let keys = shown_keys(&r.stdout);
    let (_, rest) = keys
        .iter()
        .find(|(k, _)| k == "unit.sprung_mass_kg")
        .expect("config show lists unit.sprung_mass_kg");
    let value = rest.split_whitespace().next().expect("a value");
    assert_eq!(value.parse::<f64>().ok(), Some(180.0), "line: {rest}");
    assert!(rest.contains("set by --set"), "not marked as set: {rest}");
    // One truth: the vehicle mass follows (four quarter cars), marked as derived.
    let (_, vehicle) = keys
        .iter()
        .find(|(k, _)| k == "vehicle.mass_kg")
        .expect("config show lists vehicle.mass_kg");
    assert!(vehicle.starts_with("720"), "{vehicle}");
    assert!(
        vehicle.contains("derived from unit.sprung_mass_kg"),
        "{vehicle}"
    );
    // Other keys keep their defaults and are not marked.
    let (_, track) = keys
        .iter()
        .find(|(k, _)| k == "vehicle.track_m")
        .expect("config show lists vehicle.track_m");
    assert!(!track.contains(';'), "{track}");
    // Without --set the default is shown.
    let r = sdu(&["config", "show"]);
    r.expect_code(0).stdout_has(&["sprung_mass_kg = 250"]);
}

#[test]
fn set_overrides_config_file_and_file_origin_is_shown() {
    let d = TempDir::new("set-over-file");
    let path = d.file(
        "unit.toml",
        "[unit]\nsprung_mass_kg = 200.0\nunsprung_mass_kg = 25.0\n",
    );
    let p = path.display().to_string();
    let r = sdu(&[
        "--config",
        p.as_str(),
        "--set",
        "unit.sprung_mass_kg=180",
        "config",
        "show",
    ]);
    r.expect_code(0);
    let keys = shown_keys(&r.stdout);
    let get = |key: &str| {
        keys.iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.clone())
            .unwrap_or_else(|| panic!("config show lacks {key}"))
    };
    let sprung = get("unit.sprung_mass_kg");
    assert!(
        sprung.starts_with("180") && sprung.contains("set by --set"),
        "{sprung}"
    );
    let unsprung = get("unit.unsprung_mass_kg");
    let origin = format!("set in {p}:3");
    assert!(
        unsprung.starts_with("25") && unsprung.contains(&origin),
        "{unsprung}"
    );
}

#[test]
fn config_schema_json_lists_every_key_with_unit_range_and_source() {
    let r = sdu(&[
        "config",
        "schema",
        "--format",
        "json",
        "--set",
        "unit.sprung_mass_kg=180",
    ]);
    r.expect_code(0);
    let v = json_of(&r.stdout, "config schema --format json");
    let keys = v["keys"].as_array().expect("`keys` is an array");
    let show = sdu(&["config", "show"]);
    show.expect_code(0);
    let shown: Vec<String> = shown_keys(&show.stdout)
        .into_iter()
        .map(|(k, _)| k)
        .collect();
    assert!(!shown.is_empty());
    let listed: Vec<&str> = keys
        .iter()
        .map(|k| k["key"].as_str().expect("`key` is a string"))
        .collect();
    assert_eq!(listed.len(), shown.len(), "schema and config show differ");
    for k in &shown {
        assert!(listed.contains(&k.as_str()), "schema lacks {k}");
    }
    for k in keys {
        let name = k["key"].as_str().unwrap_or("?");
        let unit = k["unit"].as_str().unwrap_or("");
        assert!(!unit.is_empty(), "{name}: no unit");
        let source = k["source"].as_str().unwrap_or("");
        assert!(!source.is_empty(), "{name}: no source");
        match k["kind"].as_str() {
            Some("real" | "integer") => {
                let min = k["min"]
                    .as_f64()
                    .unwrap_or_else(|| panic!("{name}: min not a number"));
                let max = k["max"]
                    .as_f64()
                    .unwrap_or_else(|| panic!("{name}: max not a number"));
                assert!(min <= max, "{name}: min {min} > max {max}");
                let value = k["value"]
                    .as_f64()
                    .unwrap_or_else(|| panic!("{name}: value not a number"));
                assert!(
                    (min..=max).contains(&value),
                    "{name}: value {value} outside {min}..{max}"
                );
            }
            Some("choice") => {
                let choices: Vec<&str> = k["choices"]
                    .as_array()
                    .unwrap_or_else(|| panic!("{name}: no choices"))
                    .iter()
                    .filter_map(|c| c.as_str())
                    .collect();
                assert!(choices.len() >= 2, "{name}");
                let value = k["value"].as_str().unwrap_or("");
                assert!(
                    choices.contains(&value),
                    "{name}: {value} not in {choices:?}"
                );
            }
            Some("boolean") => assert!(k["value"].is_boolean(), "{name}"),
            other => panic!("{name}: kind {other:?}"),
        }
    }
    let law = keys
        .iter()
        .find(|k| k["key"] == "control.damping.law")
        .expect("schema has control.damping.law");
    assert_eq!(law["value"], "on-off-skyhook");
    let sprung = keys
        .iter()
        .find(|k| k["key"] == "unit.sprung_mass_kg")
        .expect("schema has unit.sprung_mass_kg");
    assert_eq!(sprung["unit"], "kg");
    assert_eq!(sprung["value"].as_f64(), Some(180.0));
}

// ---------------------------------------------------------------------------------------------
// 4. Bad command-line values.
// ---------------------------------------------------------------------------------------------

fn simulate_args<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec!["simulate"];
    a.extend_from_slice(extra);
    a.extend_from_slice(FAST);
    a
}

#[test]
fn unknown_concept_form_frame_list_what_is_allowed() {
    bad_input(
        &simulate_args(&["--concept", "foo"]),
        &[
            "--concept",
            "unknown concept `foo`",
            "coilover, airspring, servo, hydropneumatic, oleo",
        ],
    );
    bad_input(
        &simulate_args(&["--concept", "oleo", "--form", "bar"]),
        &["--form", "unknown form `bar`", "thesis, physical"],
    );
    bad_input(
        &simulate_args(&["--concept", "oleo", "--frame", "3dof"]),
        &["--frame", "unknown frame `3dof`", "1dof, 2dof"],
    );
    bad_input(
        &["compare", "--form", "bar", "--duration", "0.2"],
        &["--form", "bar", "thesis", "physical", "both"],
    );
    bad_input(&simulate_args(&[]), &["--concept", "required"]);
}

#[test]
fn bad_road_grammar_shows_the_grammar() {
    let grammar = "bump[:H[:L]], step[:H[:RISE]], ramp[:H[:L]], sine[:A[:WAVELENGTH]], iso8608:A..H[:SEED], flat";
    bad_input(
        &simulate_args(&["--concept", "oleo", "--road", "pothole"]),
        &["--road", "unknown road kind `pothole`", grammar],
    );
    bad_input(
        &simulate_args(&["--concept", "oleo", "--road", "iso8608:Z"]),
        &[
            "iso8608:Z",
            "ISO 8608 class",
            "A, B, C, D, E, F, G, H",
            grammar,
        ],
    );
    bad_input(
        &simulate_args(&["--concept", "oleo", "--road", "bump:1:2:3"]),
        &["bump:1:2:3", "at most 2 parameters", grammar],
    );
    bad_input(
        &simulate_args(&["--concept", "oleo", "--road", "bump:x"]),
        &["bump:x", "not a finite number", grammar],
    );
    // Grammatical, but the profile is invalid (checked by the library).
    bad_input(
        &simulate_args(&["--concept", "oleo", "--road", "bump:0.01:0"]),
        &["--road", "outside the range of `road.bump.length_m`"],
    );
    let mut args = vec!["compare", "--road", "pothole"];
    args.extend_from_slice(FAST);
    bad_input(&args, &["unknown road kind `pothole`", grammar]);
}

#[test]
fn bad_numbers_name_the_option_and_the_range() {
    bad_input(
        &simulate_args(&["--concept", "oleo", "--speed=-1"]),
        &["--speed -1", "allowed 0 < value <= 20 [m/s]"],
    );
    bad_input(
        &simulate_args(&["--concept", "oleo", "--speed", "0"]),
        &["--speed 0", "allowed 0 < value <= 20 [m/s]"],
    );
    bad_input(
        &["simulate", "--concept", "oleo", "--duration", "0"],
        &["--duration 0", "allowed 0 < value <= 3600 [s]"],
    );
    bad_input(
        &[
            "simulate",
            "--concept",
            "oleo",
            "--duration",
            "0.2",
            "--sample-rate",
            "1",
        ],
        &["--sample-rate 1", "allowed 10 <= value <= 1e6 [Hz]"],
    );
    bad_input(
        &simulate_args(&["--concept", "oleo", "--rtol", "0"]),
        &["--rtol 0", "allowed 1e-13 <= value <= 0.01"],
    );
    bad_input(
        &simulate_args(&["--concept", "oleo", "--speed", "abc"]),
        &["--speed", "abc"],
    );
    bad_input(
        &["compare", "--duration", "0", "--sample-rate", "2000"],
        &["--duration 0", "allowed 0 < value <= 3600 [s]"],
    );
    // `--speed -1` with a space is rejected too (by the argument parser).
    bad_input(
        &simulate_args(&["--concept", "oleo", "--speed", "-1"]),
        &["-1"],
    );
}

#[test]
fn negative_speed_with_space_names_the_range() {
    bad_input(
        &simulate_args(&["--concept", "oleo", "--speed", "-1"]),
        &["--speed", "0 < value <= 20 [m/s]"],
    );
}

// ---------------------------------------------------------------------------------------------
// 5. A 1-DOF simulate run and what it writes.
// ---------------------------------------------------------------------------------------------

const PROMISED_METRICS: &[&str] = &[
    "peak_body_displacement_m",
    "peak_wheel_displacement_m",
    "peak_body_velocity_m_s",
    "peak_body_acceleration_m_s2",
    "isolation_displacement_pct",
    "isolation_velocity_pct",
    "isolation_acceleration_pct",
    "settling_time_s",
    "rms_body_acceleration_m_s2",
    "max_stroke_m",
];

/// Column names must carry a unit, or be one of the flag/fraction columns.
fn column_has_unit(name: &str) -> bool {
    const FLAGS: &[&str] = &[
        "cavitating",
        "end_stop",
        "orifice_opening",
        "fill_valve_open",
        "vent_valve_open",
        "stepper_alarm",
    ];
    const UNITS: &[&str] = &[
        "_s", "_m", "_m_s", "_m_s2", "_n", "_pa", "_n_m", "_rpm", "_a", "_v", "_bar", "_kg",
        "_steps",
    ];
    FLAGS.contains(&name) || UNITS.iter().any(|u| name.ends_with(u))
}

/// Check `timeseries.csv`: header with units, duration × rate + 1 rows from 0 to the duration,
/// every row as wide as the header. Returns the header.
fn check_csv(path: &Path, duration_s: f64, rate_hz: f64) -> Vec<String> {
    let rows = (duration_s * rate_hz).round() as usize + 1;
    let text = read(path);
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("CSV has a header")
        .split(',')
        .map(str::to_string)
        .collect();
    for required in ["time_s", "body_z_m"] {
        assert!(
            header.iter().any(|h| h == required),
            "no {required} in {header:?}"
        );
    }
    for h in &header {
        assert!(column_has_unit(h), "CSV column `{h}` has no unit suffix");
    }
    let data: Vec<&str> = lines.collect();
    assert_eq!(data.len(), rows, "number of CSV rows");
    for (i, row) in data.iter().enumerate() {
        assert_eq!(
            row.split(',').count(),
            header.len(),
            "row {} width differs from the header",
            i + 1
        );
    }
    // Time starts at 0 and ends at the duration.
    let t_col = header
        .iter()
        .position(|h| h == "time_s")
        .expect("time_s column");
    let t = |row: &str| -> f64 {
        row.split(',')
            .nth(t_col)
            .and_then(|s| s.parse().ok())
            .expect("time is a number")
    };
    assert_eq!(data.first().map(|r| t(r)), Some(0.0));
    let last = data.last().map_or(f64::NAN, |r| t(r));
    assert!((last - duration_s).abs() < 1e-9, "last time {last} s");
    header
}

#[test]
fn simulate_1dof_thesis_writes_json_csv_and_plots() {
    let d = TempDir::new("sim-1dof");
    let out = d.arg("run");
    let r = sdu(&[
        "simulate",
        "--concept",
        "coilover",
        "--frame",
        "1dof",
        "--form",
        "thesis",
        "--duration",
        "0.2",
        "--sample-rate",
        "2000",
        "--out",
        out.as_str(),
        "--format",
        "json",
    ]);
    r.expect_code(0);
    let v = json_of(&r.stdout, "simulate --format json stdout");
    let obj = v.as_object().expect("stdout is one JSON object");
    for k in PROMISED_METRICS {
        let val = obj
            .get(*k)
            .unwrap_or_else(|| panic!("metrics lack `{k}`: {v}"));
        assert!(
            val.as_f64().is_some_and(f64::is_finite),
            "`{k}` is not a finite number: {val}"
        );
    }
    assert_eq!(obj.get("concept"), Some(&Value::from("coilover")));
    assert_eq!(obj.get("form"), Some(&Value::from("thesis")));
    assert_eq!(obj.get("frame"), Some(&Value::from("1dof")));
    let peak = v["peak_body_displacement_m"].as_f64().unwrap_or(f64::NAN);
    assert!(peak > 0.0 && peak < 0.01, "peak body displacement {peak} m");
    for iso in [
        "isolation_displacement_pct",
        "isolation_velocity_pct",
        "isolation_acceleration_pct",
    ] {
        let p = v[iso].as_f64().unwrap_or(f64::NAN);
        assert!((0.0..=100.0).contains(&p), "{iso} = {p}");
    }

    let dir = Path::new(&out);
    check_csv(&dir.join("timeseries.csv"), 0.2, 2000.0);
    let metrics = read(&dir.join("metrics.json"));
    assert_eq!(
        json_of(&metrics, "metrics.json"),
        v,
        "metrics.json differs from stdout"
    );
    assert_eq!(metrics.trim_end(), r.stdout.trim_end());
    for svg in ["displacement.svg", "velocity.svg", "acceleration.svg"] {
        assert_svg(&dir.join(svg));
    }
    // A 1-DOF coil-over has neither a pressure nor a contact force.
    assert!(!dir.join("pressure.svg").exists());
    assert!(!dir.join("contact_force.svg").exists());
    // No temporary files are left behind.
    for e in std::fs::read_dir(dir).expect("list output") {
        let name = e.expect("entry").file_name().to_string_lossy().into_owned();
        assert!(!name.starts_with('.'), "left-over file {name}");
    }
}

#[test]
fn simulate_text_summary_names_the_run() {
    let r = sdu(&simulate_args(&[
        "--concept",
        "servo",
        "--frame",
        "1dof",
        "--form",
        "thesis",
    ]));
    r.expect_code(0).stdout_has(&[
        "servo (thesis form, 1dof frame)",
        "peak body displacement",
        "settling time",
        "servo peak torque",
    ]);
}

// ---------------------------------------------------------------------------------------------
// 6. A 2-DOF oleo run.
// ---------------------------------------------------------------------------------------------

#[test]
fn simulate_2dof_oleo_reports_contact_and_pressure() {
    let d = TempDir::new("sim-oleo");
    let out = d.arg("oleo");
    let r = sdu(&[
        "simulate",
        "--concept",
        "oleo",
        "--duration",
        "0.2",
        "--sample-rate",
        "2000",
        "--out",
        out.as_str(),
        "--format",
        "json",
    ]);
    r.expect_code(0);
    let v = json_of(&r.stdout, "simulate --format json stdout");
    assert_eq!(v["frame"], "2dof");
    assert_eq!(v["form"], "physical");
    for k in PROMISED_METRICS {
        assert!(v.get(*k).is_some(), "metrics lack `{k}`");
    }
    let num = |k: &str| -> f64 {
        v[k].as_f64()
            .unwrap_or_else(|| panic!("`{k}` is not a number: {}", v[k]))
    };
    let fc = num("min_contact_force_n");
    assert!(fc.is_finite(), "min contact force {fc}");
    assert!(
        v["contact_lost"].is_boolean(),
        "contact_lost: {}",
        v["contact_lost"]
    );
    // The physical form carries the load on the outer bore (SPEC §2.4):
    // 250 kg · 9.8 m/s² on π·(45 mm)² = 3.85 bar gauge.
    let p0 = num("static_pressure_bar");
    let hand = 250.0 * 9.8 / (std::f64::consts::PI * 0.045f64.powi(2)) / 1e5;
    assert!(
        (p0 - hand).abs() < 1e-9,
        "static pressure {p0} bar vs {hand}"
    );
    assert!((p0 - 3.85).abs() < 0.01, "static pressure {p0} bar");
    let (pmin, pmax) = (num("min_pressure_bar"), num("max_pressure_bar"));
    assert!(pmin < p0 && p0 < pmax, "{pmin} < {p0} < {pmax}");
    let dir = Path::new(&out);
    let header = check_csv(&dir.join("timeseries.csv"), 0.2, 2000.0);
    for c in ["contact_force_n", "pressure_gauge_pa"] {
        assert!(header.iter().any(|h| h == c), "no {c} in {header:?}");
    }
    for svg in [
        "displacement.svg",
        "velocity.svg",
        "acceleration.svg",
        "pressure.svg",
        "contact_force.svg",
    ] {
        assert_svg(&dir.join(svg));
    }
    assert_eq!(json_of(&read(&dir.join("metrics.json")), "metrics.json"), v);
}

// ---------------------------------------------------------------------------------------------
// 6b. Metrics from the integration, not the samples; the start on the floor.
// ---------------------------------------------------------------------------------------------

/// The metrics that come from the integration (every key but the sample-based Wk RMS and
/// settling time, and the run's description).
const INTEGRATED_METRICS: &[&str] = &[
    "peak_body_displacement_m",
    "peak_wheel_displacement_m",
    "peak_body_velocity_m_s",
    "peak_wheel_velocity_m_s",
    "peak_body_acceleration_m_s2",
    "peak_wheel_acceleration_m_s2",
    "rms_body_acceleration_m_s2",
    "max_stroke_m",
    "max_compression_m",
    "max_extension_m",
    "peak_strut_force_n",
];

#[test]
fn a_1_mm_bump_gives_the_same_peaks_at_100_1000_and_10000_hz() {
    // The case: a 10 mm × 1 mm bump crossed in 0.77 ms, sampled every 10 ms, 1 ms or
    // 0.1 ms. Before, 1 kHz samples gave a peak body acceleration of 0.008 m/s² against
    // 164 m/s² at 10 kHz.
    let (h_m, l_m, v_m_s) = (0.01, 0.001, 1.3);
    let runs: Vec<Value> = ["100", "1000", "10000"]
        .iter()
        .map(|rate| {
            let r = sdu(&[
                "simulate",
                "--concept",
                "coilover",
                "--form",
                "thesis",
                "--frame",
                "1dof",
                "--road",
                "bump:0.01:0.001",
                "--speed",
                "1.3",
                "--duration",
                "0.3",
                "--sample-rate",
                rate,
                "--format",
                "json",
            ]);
            r.expect_code(0);
            json_of(&r.stdout, "simulate --format json stdout")
        })
        .collect();
    let num = |v: &Value, k: &str| -> f64 {
        v[k].as_f64()
            .unwrap_or_else(|| panic!("`{k}` is not a number: {}", v[k]))
    };
    for k in INTEGRATED_METRICS {
        let reference = num(&runs[2], k);
        for (run, rate) in runs.iter().zip(["100", "1000"]) {
            let x = num(run, k);
            assert!(
                (x - reference).abs() <= 1e-9 * reference.abs(),
                "{k}: {x} at {rate} Hz against {reference} at 10 kHz"
            );
        }
    }
    // Independent truth: the 1-DOF wheel follows the floor, whose largest acceleration is at
    // the bump's edges, h/2·(2π/L)²·v² — found whatever the sample interval.
    let k = 2.0 * std::f64::consts::PI / l_m;
    let a_edge = 0.5 * h_m * k * k * v_m_s * v_m_s;
    let aw = num(&runs[0], "peak_wheel_acceleration_m_s2");
    assert!((aw - a_edge).abs() < 1e-9 * a_edge, "{aw} vs {a_edge} m/s²");
    // Likewise its peak height h and peak velocity h/2·(2π/L)·v.
    let zw = num(&runs[0], "peak_wheel_displacement_m");
    assert!((zw - h_m).abs() < 1e-9 * h_m, "{zw} m");
    let vw = num(&runs[0], "peak_wheel_velocity_m_s");
    let v_peak = 0.5 * h_m * k * v_m_s;
    assert!((vw - v_peak).abs() < 1e-9 * v_peak, "{vw} vs {v_peak} m/s");
    // The body feels the bump at 100 Hz too (its peak is that of the 10 kHz run, above).
    assert!(num(&runs[0], "peak_body_acceleration_m_s2") > 100.0);
}

#[test]
fn an_iso_floor_run_starts_at_the_static_contact_force() {
    // ISO 8608 class B, seed 7 puts the floor 5.7 mm above 0 under the wheel at t = 0; the
    // unit starts on it, so the contact force is the static corner load there. Masses set
    // here so that the load is not the default one: (240 + 35) kg · 9.81 m/s².
    let d = TempDir::new("sim-iso-start");
    let out = d.arg("iso");
    let r = sdu(&[
        "--set",
        "unit.sprung_mass_kg=240",
        "--set",
        "unit.unsprung_mass_kg=35",
        "--set",
        "unit.gravity_m_s2=9.81",
        "simulate",
        "--concept",
        "coilover",
        "--road",
        "iso8608:B:7",
        "--duration",
        "0.5",
        "--sample-rate",
        "1000",
        "--out",
        out.as_str(),
        "--format",
        "json",
    ]);
    r.expect_code(0);
    let static_n = (240.0 + 35.0) * 9.81;
    let text = read(&Path::new(&out).join("timeseries.csv"));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let first: Vec<&str> = lines.next().expect("a first row").split(',').collect();
    let col = |n: &str| -> f64 {
        let cell = first[header.iter().position(|h| *h == n).expect("column")];
        cell.parse()
            .unwrap_or_else(|_| panic!("{n} = `{cell}` is not a number"))
    };
    assert_eq!(col("time_s"), 0.0);
    assert!(
        col("floor_z_m").abs() > 1e-3,
        "the floor is not at 0 at t = 0"
    );
    assert_eq!(col("wheel_z_m"), col("floor_z_m"));
    assert_eq!(col("body_z_m"), col("floor_z_m"));
    let fc = col("contact_force_n");
    assert!(
        (fc - static_n).abs() <= 1e-9 * static_n,
        "contact force {fc} N at t = 0, static {static_n} N"
    );
    // Nothing at the start sets the peaks: the largest contact force is a ride load, well
    // below the 2× static the unbalanced start gave.
    let v = json_of(&r.stdout, "simulate --format json stdout");
    let ratio = v["max_contact_force_ratio"].as_f64().expect("2-DOF ratio");
    assert!(ratio < 1.3, "max contact force {ratio} × static");
}

// ---------------------------------------------------------------------------------------------
// 7. compare.
// ---------------------------------------------------------------------------------------------

#[test]
fn compare_writes_tables_and_overlays_for_both_forms() {
    let d = TempDir::new("compare");
    let out = d.arg("cmp");
    let r = sdu(&[
        "compare",
        "--duration",
        "0.3",
        "--sample-rate",
        "2000",
        "--out",
        out.as_str(),
    ]);
    r.expect_code(0);
    let dir = Path::new(&out);
    let txt = read(&dir.join("comparison.txt"));
    let md = read(&dir.join("comparison.md"));
    let json = json_of(&read(&dir.join("comparison.json")), "comparison.json");
    assert!(r.stdout.starts_with(&txt), "stdout is not the text table");
    let runs = json["runs"].as_array().expect("`runs` is an array");
    assert_eq!(runs.len(), 10, "5 concepts × 2 forms");
    let concepts = ["coilover", "airspring", "servo", "hydropneumatic", "oleo"];
    for form in ["thesis", "physical"] {
        for c in concepts {
            let n = runs
                .iter()
                .filter(|r| r["concept"] == c && r["form"] == form)
                .count();
            assert_eq!(n, 1, "{c} / {form} in comparison.json");
            assert!(
                txt.contains(c) && md.contains(c),
                "{c} missing in the tables"
            );
        }
    }
    for r in runs {
        for k in PROMISED_METRICS {
            assert!(r.get(*k).is_some(), "a run lacks `{k}`");
        }
    }
    assert!(md.contains("| concept |"), "comparison.md is not a table");
    for form in ["thesis", "physical"] {
        assert_svg(&dir.join(form).join("body_displacement.svg"));
    }
}

// ---------------------------------------------------------------------------------------------
// 8. Nothing already written is lost.
// ---------------------------------------------------------------------------------------------

#[test]
fn rejected_run_keeps_earlier_files() {
    let d = TempDir::new("keep");
    let out = d.arg("run");
    let good = sdu(&[
        "simulate",
        "--concept",
        "oleo",
        "--duration",
        "0.2",
        "--sample-rate",
        "2000",
        "--out",
        out.as_str(),
    ]);
    good.expect_code(0);
    let snapshot = |dir: &Path| -> Vec<(String, Vec<u8>)> {
        let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
            .expect("list output")
            .map(|e| {
                let e = e.expect("entry");
                let bytes = std::fs::read(e.path()).expect("read output file");
                (e.file_name().to_string_lossy().into_owned(), bytes)
            })
            .collect();
        v.sort();
        v
    };
    let before = snapshot(Path::new(&out));
    assert!(
        before.len() >= 6,
        "expected the run's files, got {}",
        before.len()
    );

    let mut bad_set = vec![
        "simulate",
        "--concept",
        "oleo",
        "--set",
        "unit.sprung_mass_kg=-5",
        "--out",
        out.as_str(),
    ];
    bad_set.extend_from_slice(FAST);
    bad_input(&bad_set, &["--set unit.sprung_mass_kg=-5"]);
    assert!(
        before == snapshot(Path::new(&out)),
        "files changed after a bad --set"
    );

    // Rejected later, by the library (invalid floor profile).
    let mut bad_road = vec![
        "simulate",
        "--concept",
        "oleo",
        "--road",
        "bump:0.01:0",
        "--out",
        out.as_str(),
    ];
    bad_road.extend_from_slice(FAST);
    bad_input(&bad_road, &["outside the range of `road.bump.length_m`"]);
    assert!(
        before == snapshot(Path::new(&out)),
        "files changed after a bad --road"
    );

    let mut bad_compare = vec!["compare", "--set", "nosuchkey=1", "--out", out.as_str()];
    bad_compare.extend_from_slice(FAST);
    bad_input(&bad_compare, &["unknown key"]);
    assert!(
        before == snapshot(Path::new(&out)),
        "files changed after a bad compare"
    );
}

// ---------------------------------------------------------------------------------------------
// 9. Help.
// ---------------------------------------------------------------------------------------------

#[test]
fn help_mentions_concepts_and_road_grammar() {
    let top = sdu(&["--help"]);
    top.expect_code(0).stdout_has(&[
        "simulate",
        "compare",
        "config",
        "coil-over",
        "air spring",
        "servo",
        "hydro-pneumatic",
        "oleo",
        "--road",
    ]);
    let sim = sdu(&["simulate", "--help"]);
    sim.expect_code(0).stdout_has(&[
        "coilover, airspring, servo, hydropneumatic, oleo",
        "bump[:H[:L]]",
        "step[:H[:RISE]]",
        "ramp[:H[:L]]",
        "sine[:A[:WAVELENGTH]]",
        "iso8608:A..H[:SEED]",
        "flat",
        "thesis",
        "physical",
        "1dof",
        "2dof",
    ]);
    sdu(&["compare", "--help"])
        .expect_code(0)
        .stdout_has(&["--form", "both"]);
    sdu(&["config", "--help"])
        .expect_code(0)
        .stdout_has(&["show", "schema"]);
    sdu(&["--version"]).expect_code(0).stdout_has(&["sdu"]);
    // No command at all is a usage error.
    let none: [&str; 0] = [];
    sdu(&none).expect_code(2).stderr_has(&["Usage"]);
}

#[test]
fn top_level_help_lists_concept_values_and_road_grammar() {
    sdu(&["--help"]).expect_code(0).stdout_has(&[
        "coilover",
        "airspring",
        "hydropneumatic",
        "iso8608",
        "bump[:H[:L]]",
    ]);
}

// ---------------------------------------------------------------------------------------------
// Values each in range that a model cannot use.
// ---------------------------------------------------------------------------------------------

#[test]
fn model_rejects_a_load_outside_the_air_spring_table() {
    bad_input(
        &simulate_args(&["--concept", "airspring", "--set", "unit.sprung_mass_kg=10"]),
        &["airspring", "static load 98 N", "363 .. 3725 N"],
    );
}

#[test]
fn model_error_message_does_not_repeat_its_cause() {
    let r = bad_input(
        &simulate_args(&["--concept", "airspring", "--set", "unit.sprung_mass_kg=10"]),
        &[],
    );
    assert_eq!(
        r.stderr.matches("outside the datasheet table").count(),
        1,
        "stderr:\n{}",
        r.stderr
    );
}

// ---------------------------------------------------------------------------------------------
// Oleo twin: actuator scripts, load steps, `sdu strut static`.
// ---------------------------------------------------------------------------------------------

#[test]
fn actuator_script_errors_name_the_column() {
    let base = [
        "simulate",
        "--concept",
        "oleo",
        "--road",
        "flat",
        "--duration",
        "0.2",
    ];
    let with = |extra: &[&str]| -> Vec<String> {
        base.iter().chain(extra).map(|s| s.to_string()).collect()
    };
    bad_input(
        &with(&["--actuate", "0.5s:fill=onn"]),
        &["--actuate", "column 11", "expected `on` or `off`"],
    );
    bad_input(
        &with(&["--actuate", "1s:plunger=300"]),
        &["column 12", "beyond the travel", "0 ..= 250"],
    );
    bad_input(
        &with(&["--actuate", "1:fill=on"]),
        &["column 1", "needs a unit"],
    );
    bad_input(
        &with(&["--load", "1s:100kg"]),
        &["--load", "column 4", "start with +"],
    );
    // Scripts drive the oleo strut only.
    bad_input(
        &[
            "simulate",
            "--concept",
            "coilover",
            "--duration",
            "0.2",
            "--actuate",
            "0.1s:fill=on",
        ],
        &["--concept oleo --form physical"],
    );
}

#[test]
fn actuated_run_records_the_strut_state_and_plots_it() {
    let d = TempDir::new("oleo-act");
    let out = d.arg("fill");
    let r = sdu(&[
        "simulate",
        "--concept",
        "oleo",
        "--road",
        "flat",
        "--duration",
        "1.0",
        "--sample-rate",
        "1000",
        "--set",
        "unit.sprung_mass_kg=150",
        "--load",
        "0.1s:+100kg",
        "--actuate",
        "0.5s:fill=on; 0.54s:fill=off; 0.6s:plunger=100",
        "--out",
        out.as_str(),
    ]);
    r.expect_code(0);
    let csv = std::fs::read_to_string(format!("{out}/timeseries.csv")).expect("csv");
    let header = csv.lines().next().expect("header");
    for c in [
        "gas_mass_kg",
        "fill_valve_open",
        "plunger_position_steps",
        "reservoir_pressure_gauge_pa",
        "sprung_mass_kg",
    ] {
        assert!(header.split(',').any(|h| h == c), "{c} missing in {header}");
    }
    let svg = std::fs::read_to_string(format!("{out}/strut_state.svg")).expect("strut_state.svg");
    assert!(svg.starts_with("<svg") && svg.contains("plunger position"));
}

#[test]
fn strut_static_prints_ride_height_vs_load() {
    let r = sdu(&[
        "strut",
        "static",
        "--load",
        "150..350kg",
        "--points",
        "5",
        "--format",
        "json",
    ]);
    r.expect_code(0);
    let v = json_of(&r.stdout, "strut static json");
    let rows = v["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 5);
    // The charged load sits at the configured ride height; more load sits deeper.
    let h: Vec<f64> = rows
        .iter()
        .map(|r| r["ride_height_m"].as_f64().expect("h"))
        .collect();
    assert!(h.windows(2).all(|w| w[1] > w[0]));
    let mid = &rows[2];
    assert!((mid["load_kg"].as_f64().expect("kg") - 250.0).abs() < 1e-9);
    assert!((mid["ride_height_m"].as_f64().expect("h") - 0.025).abs() < 1e-9);
    // 250 kg · 9.8 m/s² on the outer bore π·(45 mm)² (SPEC §2.4): 3.851 bar gauge.
    let hand = 250.0 * 9.8 / (std::f64::consts::PI * 0.045f64.powi(2)) / 1e5;
    assert!((mid["pressure_bar"].as_f64().expect("p") - hand).abs() < 1e-9);
    bad_input(
        &["strut", "static", "--load", "350..150kg"],
        &["--load", "must rise"],
    );
    bad_input(
        &["strut", "static", "--height", "0.2"],
        &["--height", "strut.oleo.stroke_max_m"],
    );
}

/// `sdu simulate --road iso8608:… --out`: psd.csv (Welch) and psd.svg; the body-acceleration
/// PSD integrates to the variance of the same run's `body_a_m_s2` in timeseries.csv
/// (Parseval, within 3 %: Welch loses the power below one segment's frequency); a run on
/// another floor into the same directory removes them.
#[test]
fn simulate_writes_the_psd_on_iso_floors() {
    let d = TempDir::new("sim-psd");
    let out = d.arg("psd");
    sdu(&[
        "simulate",
        "--concept",
        "coilover",
        "--form",
        "thesis",
        "--road",
        "iso8608:C",
        "--duration",
        "40",
        "--sample-rate",
        "200",
        "--rtol",
        "1e-6",
        "--out",
        out.as_str(),
    ])
    .expect_code(0);
    let dir = Path::new(&out);
    let csv = read(&dir.join("psd.csv"));
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("frequency_hz,body_a_psd_m2_s4_per_hz,contact_force_psd_n2_per_hz")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().expect("number")).collect())
        .collect();
    // 8000 samples: segments of 512, 257 bins.
    assert_eq!(rows.len(), 257);
    let df = rows[1][0] - rows[0][0];
    assert!((df - 200.0 / 512.0).abs() < 1e-12, "{df}");
    let integral: f64 = rows.iter().map(|r| r[1]).sum::<f64>() * df;
    let ts = read(&dir.join("timeseries.csv"));
    let mut tl = ts.lines();
    let header: Vec<&str> = tl.next().expect("header").split(',').collect();
    let k = header
        .iter()
        .position(|h| *h == "body_a_m_s2")
        .expect("body_a");
    let a: Vec<f64> = tl
        .map(|l| l.split(',').nth(k).expect("cell").parse().expect("number"))
        .collect();
    let m = a.iter().sum::<f64>() / a.len() as f64;
    let var = a.iter().map(|v| (v - m).powi(2)).sum::<f64>() / a.len() as f64;
    assert!(
        (integral / var - 1.0).abs() < 0.03,
        "∫PSD {integral}, variance {var}"
    );
    let svg = read(&dir.join("psd.svg"));
    assert!(svg.contains("body acceleration PSD") && svg.contains("N²/Hz"));
    sdu(&[
        "simulate",
        "--concept",
        "coilover",
        "--duration",
        "0.5",
        "--out",
        out.as_str(),
    ])
    .expect_code(0);
    assert!(!dir.join("psd.csv").exists() && !dir.join("psd.svg").exists());
}
