//! `configs/improved-strut.toml` (issue 23 item 4: the strut's blow-off valve and the paced
//! damping law, `docs/improved-unit.md`): the overlay passes the bump and iso-floor criteria
//! it targets, where the thesis unit fails them, and leaves the rest of those scenarios
//! passing.

use super::common::*;
use serde_json::Value;

fn overlay() -> String {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../configs/improved-strut.toml")
        .display()
        .to_string()
}

/// `sdu sil --scenario NAME --format json`, with the overlay or without: the outcome.
fn outcome(scenario: &str, improved: bool) -> Value {
    outcome_with(scenario, improved, &[])
}

fn outcome_with(scenario: &str, improved: bool, set: &[&str]) -> Value {
    let t = TempDir::new(&format!("improved-{scenario}-{improved}-{}", set.len()));
    let mut args = vec!["sil", "--scenario", scenario, "--format", "json"];
    let cfg = overlay();
    if improved {
        args.extend(["--config", &cfg]);
    }
    for kv in set {
        args.extend(["--set", kv]);
    }
    let out = t.arg("");
    args.extend(["--out", &out]);
    let j = sdu(&args).json();
    j["scenarios"][0].clone()
}

/// The criteria of an outcome whose name contains `needle`: (name, value, bound, pass).
fn criteria(o: &Value, needle: &str) -> Vec<(String, f64, f64, bool)> {
    o["criteria"]
        .as_array()
        .expect("criteria")
        .iter()
        .filter(|c| c["name"].as_str().unwrap_or("").contains(needle))
        .map(|c| {
            (
                c["name"].as_str().unwrap_or("").to_string(),
                c["value"].as_f64().unwrap_or(f64::NAN),
                c["bound"].as_f64().unwrap_or(f64::NAN),
                c["pass"] == true,
            )
        })
        .collect()
}

#[test]
fn the_overlay_passes_the_bump_where_the_thesis_unit_locks_its_orifice() {
    let (thesis, improved) = (outcome("bump", false), outcome("bump", true));
    let accel = "peak body acceleration at FL";
    let flat = "plunger travel on the flat approach";
    // The thesis unit: the locked orifice transmits more than the rollers, the plunger
    // cycles on the flat approach.
    for needle in [accel, flat] {
        let c = criteria(&thesis, needle);
        assert_eq!(c.len(), 1, "{needle}");
        assert!(!c[0].3, "thesis unit: {c:?}");
    }
    // The overlay: every bump criterion holds, the suspension below the rigid vehicle with
    // a margin, the plunger at rest on the flat.
    assert_eq!(improved["pass"], true, "{improved}");
    let a = &criteria(&improved, accel)[0];
    assert!(a.1 < 0.9 * a.2, "suspended {} against rigid {}", a.1, a.2);
    let f = &criteria(&improved, flat)[0];
    assert!(
        f.1 <= f.2 && f.1 < 0.1 * criteria(&thesis, flat)[0].1,
        "{f:?}"
    );
    // The rigid vehicle does not see the strut: its figure is the same in both runs.
    assert_eq!(
        improved["metrics"]["rigid_peak_body_az_fl_m_s2"],
        thesis["metrics"]["rigid_peak_body_az_fl_m_s2"]
    );
    for c in criteria(&improved, "keeps contact") {
        assert!(c.3 && c.1 > 100.0, "{c:?}");
    }
}

#[test]
fn the_overlay_paces_every_switching_laws_plunger_within_the_lag_bound() {
    let (thesis, improved) = (outcome("iso-floor", false), outcome("iso-floor", true));
    let lag = "mean plunger lag";
    let t = criteria(&thesis, lag);
    let i = criteria(&improved, lag);
    assert_eq!(t.len(), 8, "{t:?}");
    assert_eq!(i.len(), 8);
    // The six switching laws (not passive, not limited relative displacement) fail with
    // the thesis unit and pass with the overlay.
    assert_eq!(t.iter().filter(|c| !c.3).count(), 6, "{t:?}");
    assert!(i.iter().all(|c| c.3), "{i:?}");
    // Every iso-floor criterion holds (comfort, contact, stalls, lag).
    assert_eq!(improved["pass"], true, "{improved}");
    // The plunger moves far less: the stepper pulses of on-off skyhook.
    let pulses = |o: &Value| {
        o["metrics"]["on_off_skyhook_stepper_pulses_per_unit_s"]
            .as_f64()
            .expect("pulses")
    };
    assert!(pulses(&improved) < 0.2 * pulses(&thesis));
}

/// The rebound relief keeps the wheel on the floor where it drops off the door threshold:
/// with the overlay every wheel keeps contact on the factory floor; with the rebound valve
/// cracking at the compression valve's 3 bar, the wheel lifts off there, as on the thesis
/// unit.
#[test]
fn the_overlays_rebound_relief_keeps_every_wheel_on_the_factory_floor() {
    let contact = |o: &Value| criteria(o, "every wheel keeps contact");
    let with = outcome("factory-floor", true);
    let c = contact(&with);
    assert_eq!(c.len(), 1);
    assert!(c[0].3 && c[0].1 > 200.0, "{c:?}");
    let symmetric = outcome_with(
        "factory-floor",
        true,
        &["strut.oleo.relief_rebound_cracking_pressure_pa=3e5"],
    );
    let c = contact(&symmetric);
    assert!(!c[0].3, "{c:?}");
    let thesis = outcome("factory-floor", false);
    assert!(!contact(&thesis)[0].3);
}
