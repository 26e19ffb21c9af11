//! `sdu sil` and `sdu report`: the JSON shape of a scenario outcome, the exit code following
//! the verdict, the CSV traces (units in the header), plots and summaries on disk, bad input
//! (exit 2), and the self-contained HTML report with its stable section ids.

use super::common::*;
use serde_json::Value;
use std::path::Path;

/// The fields of one criterion and one outcome (`sdu_sil::ScenarioOutcome`).
const CRITERION_FIELDS: [&str; 7] = [
    "name", "bound", "relation", "value", "unit", "pass", "source",
];
const OUTCOME_FIELDS: [&str; 9] = [
    "scenario",
    "mode",
    "pass",
    "criteria",
    "metrics",
    "notes",
    "simulated_s",
    "wall_s",
    "real_time_factor",
];

fn check_outcome(o: &Value, scenario: &str) {
    for f in OUTCOME_FIELDS {
        assert!(o.get(f).is_some(), "outcome has no `{f}`: {o}");
    }
    assert_eq!(o["scenario"], scenario);
    assert_eq!(o["mode"], "reduced");
    assert!(o.get("runs").is_none(), "the traces are not serialised");
    let criteria = o["criteria"].as_array().expect("criteria");
    assert!(!criteria.is_empty());
    for c in criteria {
        for f in CRITERION_FIELDS {
            assert!(c.get(f).is_some(), "criterion has no `{f}`: {c}");
        }
        assert!(["<=", ">=", ">"].contains(&c["relation"].as_str().unwrap_or("?")));
        if c["pass"] == false {
            assert!(
                !c["why"].as_str().unwrap_or("").is_empty(),
                "a failed criterion says why: {c}"
            );
        }
    }
    let all = criteria.iter().all(|c| c["pass"] == true);
    assert_eq!(o["pass"], all, "pass = every criterion holds");
    assert!(o["metrics"].is_object() && !o["metrics"].as_object().expect("m").is_empty());
    assert!(o["notes"].is_array());
    assert!(o["simulated_s"].as_f64().expect("simulated_s") > 0.0);
    assert!(o["wall_s"].as_f64().expect("wall_s") > 0.0);
}

/// Every `<run>.csv` of a scenario directory: header with units, rows as wide as it; and
/// the run's SVG beside it. Returns the run names.
fn check_run_files(dir: &Path) -> Vec<String> {
    let mut runs = Vec::new();
    for e in std::fs::read_dir(dir).expect("scenario dir").flatten() {
        let p = e.path();
        if p.extension().and_then(|x| x.to_str()) != Some("csv") {
            continue;
        }
        let text = std::fs::read_to_string(&p).expect("csv");
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().expect("header").split(',').collect();
        for col in ["t_s", "fl_contact_force_n", "rr_gas_pressure_gauge_pa"] {
            assert!(header.contains(&col), "{}: no column {col}", p.display());
        }
        let mut n = 0;
        for l in lines {
            assert_eq!(l.split(',').count(), header.len(), "{}", p.display());
            n += 1;
        }
        assert!(n > 10, "{}: {n} rows", p.display());
        let svg = std::fs::read_to_string(p.with_extension("svg")).expect("the run's SVG");
        assert!(svg.contains("<svg") && svg.contains("contact forces"));
        runs.push(p.file_stem().expect("stem").to_string_lossy().into_owned());
    }
    runs
}

/// Run one scenario with JSON output and check everything it writes.
fn sil_json(scenario: &str) {
    let t = TempDir::new(&format!("sil-{scenario}"));
    let r = sdu(&[
        "sil",
        "--scenario",
        scenario,
        "--format",
        "json",
        "--out",
        &t.arg(""),
    ]);
    let j = r.json();
    let pass = j["pass"].as_bool().expect("pass");
    // The exit code follows the verdict: 0 all pass, 1 a criterion failed.
    if pass {
        r.expect_code(0);
    } else {
        r.expect_code(1).stderr_has(&[scenario, "failed"]);
    }
    let list = j["scenarios"].as_array().expect("scenarios");
    assert_eq!(list.len(), 1, "one scenario is still a list");
    check_outcome(&list[0], scenario);
    assert_eq!(list[0]["pass"], pass);
    assert_eq!(j["errors"].as_array().map(Vec::len), Some(0));
    for f in ["simulated_s", "wall_s", "real_time_factor"] {
        assert!(j[f].as_f64().is_some_and(|v| v > 0.0), "{f}: {}", j[f]);
    }
    let dir = t.0.join(scenario);
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("summary.json")).expect("summary.json"),
    )
    .expect("summary.json is JSON");
    check_outcome(&summary, scenario);
    assert_eq!(summary["criteria"], list[0]["criteria"]);
    let runs = check_run_files(&dir);
    assert!(!runs.is_empty(), "no run traces in {}", dir.display());
}

#[test]
fn sil_twist_json_has_the_outcome_shape_and_writes_traces_plots_summary() {
    sil_json("twist");
}

#[test]
fn sil_bump_exit_code_follows_its_verdict() {
    sil_json("bump");
}

#[test]
fn sil_factory_floor_json_judges_comfort_and_wheel_load_with_their_sources() {
    sil_json("factory-floor");
    let t = TempDir::new("sil-factory-floor-kinds");
    let r = sdu(&[
        "sil",
        "--scenario",
        "factory-floor",
        "--format",
        "json",
        "--out",
        &t.arg(""),
    ]);
    let j = r.json();
    let o = &j["scenarios"][0];
    let kinds: Vec<&str> = o["criteria"]
        .as_array()
        .expect("criteria")
        .iter()
        .map(|c| c["source_kind"].as_str().expect("source_kind"))
        .collect();
    assert_eq!(kinds, ["standard", "thesis_objective", "assumed"], "{o}");
    for k in [
        "oleo_wk_rms_m_s2",
        "oleo_min_contact_n",
        "oleo_dynamic_load_ratio_max",
        "rigid_wk_rms_m_s2",
        "rigid_dynamic_load_ratio_max",
        "cracks_crossed",
    ] {
        assert!(
            o["metrics"][k].as_f64().is_some_and(f64::is_finite),
            "{k}: {o}"
        );
    }
    // The runs: the configured law and the rigid vehicle.
    let mut runs = check_run_files(&t.0.join("factory-floor"));
    runs.sort();
    assert_eq!(runs, ["oleo", "rigid"]);
}

#[test]
fn every_help_that_lists_the_scenarios_lists_every_one() {
    for args in [
        &["sil", "--help"][..],
        &["hil", "serve", "--help"],
        &["sweep", "--help"],
    ] {
        let r = sdu(args);
        r.expect_code(0);
        // The help may wrap a name's hyphen onto the next line: compare without line breaks.
        let text = r.stdout.replace('\n', " ");
        for n in sdu_sil::ScenarioName::ALL {
            assert!(
                text.contains(n.name()),
                "{args:?} does not list {}",
                n.name()
            );
        }
    }
}

#[test]
fn sil_text_shows_the_criteria_table_and_the_totals() {
    let t = TempDir::new("sil-text");
    let r = sdu(&["sil", "--scenario", "twist", "--out", &t.arg("")]);
    assert!(r.code == 0 || r.code == 1, "exit {}", r.code);
    r.stdout_has(&[
        "== twist (reduced):",
        "criterion",
        "verdict",
        "metrics:",
        "total: 1 scenario(s)",
        "real time",
    ]);
}

#[test]
fn sil_rejects_an_unknown_scenario_listing_the_valid_names() {
    let t = TempDir::new("sil-nope");
    for args in [
        vec!["sil", "--scenario", "nope"],
        vec![
            "sil",
            "--scenario",
            "nope",
            "--out",
            &t.0.to_str().expect("utf-8"),
        ],
    ] {
        bad_input(
            &args,
            &[
                "nope",
                "bump",
                "twist",
                "load-change",
                "accelerate",
                "lateral-drift",
                "iso-floor",
                "factory-floor",
                "faults",
                "all",
            ],
        );
    }
    bad_input(&["sil", "--out", &t.arg("")], &["--scenario", "twist"]);
    bad_input(&["sil", "--scenario", "twist"], &["--out"]);
}

#[test]
fn sil_rejects_a_bad_configuration_naming_the_key() {
    let t = TempDir::new("sil-badkey");
    bad_input(
        &["sil", "--set", "control.damping.law=bogus"],
        &["control.damping.law", "bogus", "skyhook"],
    );
    bad_input(
        &[
            "sil",
            "--scenario",
            "twist",
            "--out",
            &t.arg(""),
            "--set",
            "control.damping.law=bogus",
        ],
        &["control.damping.law"],
    );
    // Nothing was run or written.
    assert!(!t.0.join("twist").exists());
    // A vehicle the twin cannot be built for is bad input too, named by its key.
    bad_input(
        &[
            "sil",
            "--scenario",
            "twist",
            "--out",
            &t.arg(""),
            "--set",
            "vehicle.mass_kg=100",
        ],
        &["vehicle.mass_kg", "unsprung"],
    );
    assert!(!t.0.join("twist").exists());
    bad_input(
        &[
            "sil",
            "--scenario",
            "twist",
            "--format",
            "markdown",
            "--out",
            &t.arg(""),
        ],
        &["markdown"],
    );
}

#[test]
fn sil_hardware_model_keys_are_checked_and_reach_the_run() {
    let t = TempDir::new("sil-hw-keys");
    // Out of range: exit 2, the message names the key, the value and the allowed range.
    bad_input(
        &[
            "sil",
            "--scenario",
            "twist",
            "--out",
            &t.arg(""),
            "--set",
            "sil.pot.noise_v=-1",
        ],
        &[
            "--set sil.pot.noise_v=-1",
            "`sil.pot.noise_v`",
            "out of range",
            "0 <= value <= 1 [V]",
        ],
    );
    assert!(!t.0.join("twist").exists(), "nothing was run or written");
    // A valid value runs the scenario (its verdict decides 0 or 1, never 2).
    let r = sdu(&[
        "sil",
        "--scenario",
        "twist",
        "--format",
        "json",
        "--out",
        &t.arg(""),
        "--set",
        "sil.command_period_s=0.1",
    ]);
    assert!(r.code == 0 || r.code == 1, "exit {}: {}", r.code, r.stderr);
    let j = r.json();
    assert_eq!(j["errors"].as_array().map(Vec::len), Some(0), "{j}");
    assert_eq!(j["scenarios"].as_array().map(Vec::len), Some(1));
    assert!(t.0.join("twist").join("summary.json").is_file());
}

/// `sdu sil --set unit.sprung_mass_kg=180` runs a lighter vehicle (one truth: the vehicle
/// mass follows the quarter car's), and contradicting both masses is bad input naming both.
#[test]
fn sil_sprung_mass_changes_the_twin_and_a_contradiction_is_refused() {
    let t = TempDir::new("sil-sprung");
    let run = |sets: &[&str], dir: &str| {
        let mut args = vec!["sil", "--scenario", "load-change", "--format", "json"];
        let out = t.arg(dir);
        args.extend(["--out", out.as_str()]);
        for s in sets {
            args.extend(["--set", s]);
        }
        let r = sdu(&args);
        assert!(r.code == 0 || r.code == 1, "exit {}: {}", r.code, r.stderr);
        r.json()["scenarios"][0]["metrics"].clone()
    };
    let default = run(&[], "a");
    let light = run(&["unit.sprung_mass_kg=180"], "b");
    assert_ne!(
        default, light,
        "the twin must change with unit.sprung_mass_kg"
    );
    bad_input(
        &[
            "sil",
            "--scenario",
            "load-change",
            "--out",
            &t.arg("c"),
            "--set",
            "vehicle.mass_kg=800",
            "--set",
            "unit.sprung_mass_kg=180",
        ],
        &["unit.sprung_mass_kg", "vehicle.mass_kg", "must be 1/4"],
    );
    // `config show --origins` says the vehicle mass was derived.
    let r = sdu(&[
        "config",
        "show",
        "--origins",
        "--set",
        "unit.sprung_mass_kg=180",
    ]);
    r.expect_code(0).stdout_has(&[
        "mass_kg = 720.0",
        "derived from unit.sprung_mass_kg",
        "sprung_mass_kg = 180.0",
        "set by --set unit.sprung_mass_kg=180",
        "; default",
    ]);
}

/// The section ids `sdu report` promises.
const SECTIONS: [&str; 8] = [
    "summary",
    "claims",
    "comparison",
    "design",
    "frequency",
    "scenarios",
    "assumptions",
    "reproduce",
];

#[test]
fn report_writes_one_self_contained_html_file() {
    let t = TempDir::new("report");
    let r = sdu(&["report", "--out", &t.arg("")]);
    // 0: written, whatever the verdicts; 1 only when a scenario could not run (the report
    // is still written and shows the error).
    if r.code != 0 {
        r.expect_code(1).stderr_has(&["could not run"]);
    }
    let total = format!("total: {} scenario(s)", sdu_sil::ScenarioName::ALL.len());
    r.stdout_has(&["report written to", &total]);
    let path = t.0.join("report.html");
    let html = std::fs::read_to_string(&path).expect("report.html");
    assert!(html.starts_with("<!DOCTYPE html>"));
    for id in SECTIONS {
        assert!(html.contains(&format!("id=\"{id}\"")), "no section {id}");
    }
    for s in [
        "bump",
        "twist",
        "load-change",
        "accelerate",
        "lateral-drift",
        "iso-floor",
        "factory-floor",
        "faults",
    ] {
        assert!(
            html.contains(&format!("id=\"{s}\"")),
            "no scenario section {s}"
        );
        assert!(r.stdout.contains(s), "stdout does not list {s}");
    }
    assert!(html.contains("<svg"), "no inline figure");
    // The frequency section: the five concepts' modes.
    let freq = html
        .split("<section id=\"frequency\">")
        .nth(1)
        .and_then(|t| t.split("</section>").next())
        .expect("the frequency section");
    for c in ["coilover", "airspring", "servo", "hydropneumatic", "oleo"] {
        assert!(freq.contains(c), "no {c} in the frequency section");
    }
    assert!(freq.contains("Hz, ζ"), "no modes");
    assert!(
        !html.contains("http://") && !html.contains("https://"),
        "the report must not reference anything outside itself"
    );
    assert!(!html.contains("<script") && !html.contains("<link") && !html.contains("<img"));
    // The claims table carries measured numbers and verdicts; the assumption lists come from
    // the crates' ASSUMPTIONS.md files.
    assert!(html.contains("1000 kg") && html.contains("PASS"));
    assert!(html.contains("Roll and pitch are small angles"));
    assert!(html.contains("24 edges per motor revolution"));
    assert!(html.contains("sdu report --out"));
    // Only the report is written.
    let files: Vec<_> = std::fs::read_dir(&t.0).expect("dir").flatten().collect();
    assert_eq!(files.len(), 1, "{files:?}");
}

#[test]
fn report_compare_puts_both_units_side_by_side_and_writes_the_candidates_own_report() {
    let t = TempDir::new("report-compare");
    let overlay = t.0.join("body.toml");
    std::fs::write(&overlay, "[control.levelling]\nmode = \"body\"\n").expect("write");
    let r = sdu(&[
        "report",
        "--out",
        &t.arg("out"),
        "--compare",
        overlay.to_str().expect("utf-8"),
    ]);
    if r.code != 0 {
        r.expect_code(1).stderr_has(&["could not run"]);
    }
    // Both units' verdicts on stdout, each named.
    r.stdout_has(&["thesis unit: bump", "body.toml: bump", "report written to"]);
    let html = std::fs::read_to_string(t.0.join("out/report.html")).expect("report.html");
    let side = html
        .split("<section id=\"side-by-side\">")
        .nth(1)
        .and_then(|t| t.split("</section>").next())
        .expect("the side-by-side section");
    // The change, with both values; every scenario's criteria; the rating checks; the
    // frequency indices.
    assert!(side.contains("control.levelling.mode"), "the changed key");
    assert!(side.contains("&quot;corner&quot;") || side.contains("\"corner\""));
    for s in [
        "bump",
        "twist",
        "load-change",
        "accelerate",
        "lateral-drift",
        "iso-floor",
        "faults",
    ] {
        assert!(side.contains(s), "no {s} row");
    }
    assert!(
        side.contains("gearbox.motor_peak_torque"),
        "the rating checks"
    );
    assert!(side.contains("Wk"), "the frequency indices");
    // The body levelling keeps more load on the moving twist's least-loaded wheel: the same
    // criterion with two different values (1652 N and 1777 N in the reduced form).
    let row = side
        .split("<tr>")
        .find(|r| r.contains("driving over a") && r.contains("least contact force"))
        .expect("the moving twist's contact row");
    let cells: Vec<&str> = row.split("<td").collect();
    assert!(cells.len() >= 10, "{row}");
    assert_ne!(cells[6], cells[8], "the two units differ: {row}");
    // The candidate's own report beside it.
    let own = std::fs::read_to_string(t.0.join("out/candidate/report.html")).expect("candidate");
    assert!(own.contains("id=\"scenarios\""));
    // A compare file that does not load is bad input, named, before any work.
    bad_input(
        &[
            "report",
            "--out",
            &t.arg("bad"),
            "--compare",
            &t.arg("missing.toml"),
        ],
        &["--compare", "missing.toml"],
    );
    std::fs::write(
        t.0.join("typo.toml"),
        "[control.levelling]\nmood = \"body\"\n",
    )
    .expect("write");
    bad_input(
        &[
            "report",
            "--out",
            &t.arg("bad"),
            "--compare",
            &t.arg("typo.toml"),
        ],
        &["--compare", "mood"],
    );
    assert!(!t.0.join("bad/report.html").exists());
}

#[test]
fn report_rejects_bad_input() {
    let t = TempDir::new("report-bad");
    bad_input(
        &[
            "report",
            "--out",
            &t.arg(""),
            "--set",
            "control.damping.law=bogus",
        ],
        &["control.damping.law"],
    );
    assert!(!t.0.join("report.html").exists());
    bad_input(&["report"], &["--out"]);
}

/// A configuration whose quarter-car integration fails (a hydro-pneumatic bladder
/// cylinder of 1 µm radius: the step size collapses and the integrator gives up after its
/// step limit) while the SIL, on the oleo strut, runs: the report is still written, the
/// comparison shown as failed with its error, and the exit code is 1 as documented.
#[test]
fn report_with_a_failing_integration_is_written_showing_the_failed_part() {
    let t = TempDir::new("report-failed-part");
    let r = sdu(&[
        "report",
        "--out",
        &t.arg(""),
        "--set",
        "strut.hydropneumatic.bladder_cylinder_radius_m=1e-6",
    ]);
    r.expect_code(1)
        .stderr_has(&["comparison could not be computed", "integration failed"])
        .stdout_has(&[
            "comparison     ERROR  could not be computed: integration failed",
            "report written to",
        ]);
    let html = std::fs::read_to_string(t.0.join("report.html")).expect("report.html written");
    for id in SECTIONS {
        assert!(html.contains(&format!("id=\"{id}\"")), "no section {id}");
    }
    // The comparison section: a heading that says so and a FAIL verdict with the error.
    let at = html
        .find("<section id=\"comparison\">")
        .expect("comparison");
    let section = &html[at..at + html[at..].find("</section>").expect("end")];
    assert!(
        section.contains("Five-concept comparison — could not be computed</h2>"),
        "{section}"
    );
    assert!(section.contains("verdict-fail"), "{section}");
    assert!(
        section.contains("could not be computed: integration failed at t = "),
        "{section}"
    );
    // The summary counts it; the other parts are there.
    assert!(html.contains("five-concept comparison: could not be computed — integration failed"));
    assert!(html.contains("id=\"twist\"") && html.contains("id=\"design-drive\""));
    let files: Vec<_> = std::fs::read_dir(&t.0).expect("dir").flatten().collect();
    assert_eq!(files.len(), 1, "only the report: {files:?}");
}

/// `sdu sil --out DIR` writes only files it owns: a user's file in a scenario directory
/// makes it refuse (exit 2, naming the file) before anything runs, and survives; files
/// beside the scenario directories are never touched; a listed file of an earlier run that
/// this run does not write again is removed.
#[test]
fn sil_out_never_touches_a_users_files() {
    let t = TempDir::new("sil-owned");
    let mine = t.file("keep.txt", "mine, beside the scenario directories");
    let run = || sdu(&["sil", "--scenario", "twist", "--out", &t.arg("")]);
    let r = run();
    assert!(r.code == 0 || r.code == 1, "exit {}: {}", r.code, r.stderr);
    let dir = t.0.join("twist");
    let listed = |dir: &Path| -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_to_string(dir.join("sdu-written.txt"))
            .expect("manifest")
            .lines()
            .map(String::from)
            .collect();
        v.sort();
        v
    };
    let on_disk = |dir: &Path| -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .expect("dir")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .filter(|n| n != "sdu-written.txt")
            .collect();
        v.sort();
        v
    };
    // The manifest lists exactly what is there: summary, traces and plots.
    let written = listed(&dir);
    assert_eq!(written, on_disk(&dir));
    assert!(written.contains(&"summary.json".to_string()));
    assert!(
        written.iter().any(|n| n.ends_with(".csv")) && written.iter().any(|n| n.ends_with(".svg"))
    );
    // A user's file in the scenario directory: refused, naming it; nothing changes.
    let notes = t.file("twist/notes.csv", "my own analysis");
    let before: Vec<(String, Vec<u8>)> = on_disk(&dir)
        .into_iter()
        .map(|n| (n.clone(), std::fs::read(dir.join(&n)).expect("file")))
        .collect();
    bad_input(
        &["sil", "--scenario", "twist", "--out", &t.arg("")],
        &["notes.csv", "was not written by sdu sil", "sdu-written.txt"],
    );
    let after: Vec<(String, Vec<u8>)> = on_disk(&dir)
        .into_iter()
        .map(|n| (n.clone(), std::fs::read(dir.join(&n)).expect("file")))
        .collect();
    assert!(before == after, "a refused run changes nothing");
    assert_eq!(
        std::fs::read_to_string(&notes).expect("notes"),
        "my own analysis"
    );
    // Without it, a run removes the stale files of an earlier run (listed) only.
    std::fs::remove_file(&notes).expect("rm");
    std::fs::write(dir.join("old-run.csv"), "stale").expect("stale");
    let mut m = std::fs::read_to_string(dir.join("sdu-written.txt")).expect("manifest");
    m.push_str("old-run.csv\n");
    std::fs::write(dir.join("sdu-written.txt"), m).expect("manifest");
    let r = run();
    assert!(r.code == 0 || r.code == 1, "exit {}: {}", r.code, r.stderr);
    assert!(
        !dir.join("old-run.csv").exists(),
        "the earlier run's file is removed"
    );
    assert_eq!(listed(&dir), written);
    assert_eq!(on_disk(&dir), written);
    assert_eq!(
        std::fs::read_to_string(&mine).expect("keep.txt"),
        "mine, beside the scenario directories"
    );
}

/// The report renders in a browser: `scripts/check-report-html.sh` loads it in headless
/// Chromium (network blocked) and finds every section in the DOM and every figure as an
/// `<svg>`. Needs Debian's `chromium`; run with
/// `cargo test -p sdu-cli --test e2e -- --ignored report_opens_in_headless_chromium`.
#[test]
#[ignore = "needs /usr/bin/chromium (apt-get install chromium)"]
fn report_opens_in_headless_chromium() {
    let t = TempDir::new("report-chromium");
    let r = sdu(&["report", "--out", &t.arg("")]);
    assert!(r.code == 0 || r.code == 1, "report written");
    let html = t.0.join("report.html");
    let script =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/check-report-html.sh");
    let mut args: Vec<String> = vec![html.display().to_string()];
    args.extend(SECTIONS.iter().map(|s| s.to_string()));
    args.extend(
        [
            "bump",
            "twist",
            "load-change",
            "accelerate",
            "lateral-drift",
            "iso-floor",
            "factory-floor",
            "faults",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    let out = std::process::Command::new("bash")
        .arg(&script)
        .args(&args)
        .output()
        .expect("the check script runs");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    println!("{text}");
    assert!(out.status.success(), "Chromium check failed:\n{text}");
}
