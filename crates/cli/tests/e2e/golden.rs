//! Golden outputs: the default runs of `sdu compare`, `sdu design all` and `sdu sil
//! --scenario all` (JSON, wall-time fields aside) are exactly those of the commit before the
//! typed-parameter rework (bb7732d, `golden/README.md`). A refactor of the configuration layer
//! must not change a single number of the default unit; a deliberate change to the physics or
//! the defaults regenerates the files with the command in `golden/README.md` and says why in
//! its commit.

use crate::common::{TempDir, sdu};
use serde_json::Value;

/// Fields that measure the machine, not the unit.
const WALL_FIELDS: [&str; 2] = ["wall_s", "real_time_factor"];

fn strip(v: &Value) -> Value {
    match v {
        Value::Object(m) => Value::Object(
            m.iter()
                .filter(|(k, _)| !WALL_FIELDS.contains(&k.as_str()))
                .map(|(k, x)| (k.clone(), strip(x)))
                .collect(),
        ),
        Value::Array(a) => Value::Array(a.iter().map(strip).collect()),
        other => other.clone(),
    }
}

/// Every path where `got` and `want` differ (at most `limit`).
fn differences(path: &str, got: &Value, want: &Value, out: &mut Vec<String>, limit: usize) {
    if out.len() >= limit {
        return;
    }
    match (got, want) {
        (Value::Object(g), Value::Object(w)) => {
            for (k, wv) in w {
                match g.get(k) {
                    Some(gv) => differences(&format!("{path}.{k}"), gv, wv, out, limit),
                    None => out.push(format!("{path}.{k}: missing")),
                }
            }
            for k in g.keys().filter(|k| !w.contains_key(*k)) {
                out.push(format!("{path}.{k}: not in the golden file"));
            }
        }
        (Value::Array(g), Value::Array(w)) if g.len() == w.len() => {
            for (i, (gv, wv)) in g.iter().zip(w).enumerate() {
                differences(&format!("{path}[{i}]"), gv, wv, out, limit);
            }
        }
        _ if got == want => {}
        _ => out.push(format!("{path}: got {got}, golden {want}")),
    }
}

fn check(name: &str, stdout_json: Value) {
    let file = format!(
        "{}/tests/e2e/golden/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{file}: {e}"));
    let want: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{file}: {e}"));
    let got = strip(&stdout_json);
    let mut diffs = Vec::new();
    differences("", &got, &want, &mut diffs, 20);
    assert!(
        diffs.is_empty(),
        "`sdu {name}` differs from {file}:\n{}",
        diffs.join("\n")
    );
}

#[test]
fn compare_is_unchanged() {
    let r = sdu(&["compare", "--format", "json"]);
    r.expect_code(0);
    check("compare", r.json());
}

#[test]
fn design_all_is_unchanged() {
    // The thesis unit fails three rating checks (docs/design.md): exit 1 with the report.
    let r = sdu(&["design", "all", "--format", "json"]);
    r.expect_code(1);
    check("design", r.json());
}

#[test]
fn sil_all_is_unchanged() {
    let dir = TempDir::new("golden-sil");
    let out = dir.path("sil");
    let r = sdu(&[
        "sil",
        "--scenario",
        "all",
        "--format",
        "json",
        "--out",
        &out,
    ]);
    // Four scenarios fail for the thesis unit (docs/sil.md): exit 1 with the summary.
    r.expect_code(1);
    check("sil", r.json());
}
