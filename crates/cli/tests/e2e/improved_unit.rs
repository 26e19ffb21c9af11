//! `configs/improved-unit.toml` through the binary, every scenario at once (issue 23's
//! "done when"): every criterion holds but the diagonal's 95 % of 1.3 m/s, which the
//! 3000 rpm wheel-speed limit caps (docs/improved-unit.md, Drive), the factory floor's
//! comfort included; the thesis unit fails the factory floor's comfort and the bump on the
//! same run, so the test can fail.

use crate::common::{TempDir, sdu};
use serde_json::Value;

const OVERLAY: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../configs/improved-unit.toml"
);

/// `sdu sil --scenario all --format json`, with the overlay or without.
fn all(overlay: bool) -> Value {
    let t = TempDir::new(&format!("improved-all-{overlay}"));
    let out = t.arg("");
    let mut args = vec![
        "sil",
        "--scenario",
        "all",
        "--format",
        "json",
        "--out",
        &out,
    ];
    if overlay {
        args.extend(["--config", OVERLAY]);
    }
    let r = sdu(&args);
    assert!(r.code == 0 || r.code == 1, "{}", r.stderr);
    r.json()
}

/// Every failing criterion of a run: (scenario, criterion).
fn failing(j: &Value) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for s in j["scenarios"].as_array().expect("scenarios") {
        for c in s["criteria"].as_array().expect("criteria") {
            if c["pass"] != true {
                out.push((
                    s["scenario"].as_str().unwrap_or("").to_string(),
                    c["name"].as_str().unwrap_or("").to_string(),
                ));
            }
        }
    }
    out
}

fn metric(j: &Value, scenario: &str, name: &str) -> f64 {
    j["scenarios"]
        .as_array()
        .and_then(|a| a.iter().find(|s| s["scenario"] == scenario))
        .and_then(|s| s["metrics"][name].as_f64())
        .unwrap_or_else(|| panic!("{scenario}: {name}"))
}

#[test]
fn the_improved_unit_meets_every_criterion_but_the_diagonals_speed() {
    let improved = all(true);
    let fails = failing(&improved);
    assert_eq!(
        fails,
        [(
            "accelerate".to_string(),
            "diagonal: speed reached within 2.5 s of the command".to_string()
        )],
        "{fails:?}"
    );
    assert_eq!(
        improved["scenarios"].as_array().map(Vec::len),
        Some(8),
        "every scenario ran"
    );
    // The factory floor's comfort: the ISO 2631-1 bound holds, every wheel on the floor.
    let wk = metric(&improved, "factory-floor", "oleo_wk_rms_m_s2");
    assert!(wk <= 0.315, "{wk}");
    assert!(metric(&improved, "factory-floor", "oleo_min_contact_n") > 100.0);
    // The thesis unit on the same scenarios: the factory floor's comfort and the bump fail.
    let thesis = failing(&all(false));
    for needle in [
        "Wk-weighted RMS body acceleration",
        "peak body acceleration at FL",
    ] {
        assert!(
            thesis.iter().any(|(_, c)| c.contains(needle)),
            "{needle}: {thesis:?}"
        );
    }
}
