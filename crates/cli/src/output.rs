//! Writing results: atomic file writes, CSV time series, metrics JSON.

use anyhow::Context;
use sdu_sim::RunResult;
use std::fmt::Write as _;
use std::path::Path;

/// Write `bytes` to `path` via a temporary file in the same directory (`tempfile`) and a
/// rename, so that a failure never leaves a half-written file in place of an earlier good
/// one, and the temporary file is removed on every error.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    use std::io::Write as _;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut tmp = tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(".tmp")
        .tempfile_in(dir)
        .with_context(|| format!("cannot write in {}", dir.display()))?;
    tmp.write_all(bytes)
        .and_then(|()| tmp.as_file().sync_all())
        .with_context(|| format!("cannot write {}", path.display()))?;
    tmp.persist(path)
        .map_err(|e| e.error)
        .with_context(|| format!("cannot replace {}", path.display()))?;
    Ok(())
}

/// Create the output directory.
pub fn ensure_dir(dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create output directory {}", dir.display()))
}

/// The time series as CSV (header: column names with units).
pub fn csv(r: &RunResult) -> String {
    let s = &r.series;
    let mut out = String::with_capacity(s.len() * s.names.len() * 14);
    out.push_str(&s.names.join(","));
    out.push('\n');
    for i in 0..s.len() {
        for (j, c) in s.columns.iter().enumerate() {
            if j > 0 {
                out.push(',');
            }
            let v = c[i];
            if v.is_finite() {
                let _ = write!(out, "{v:.9e}");
            }
        }
        out.push('\n');
    }
    out
}

/// The metrics JSON object of a run: what was run, then every metric.
pub fn metrics_json(r: &RunResult) -> serde_json::Value {
    let mut obj = serde_json::Map::new();
    obj.insert("concept".into(), r.spec.concept.name().into());
    obj.insert("form".into(), r.spec.form.name().into());
    obj.insert("frame".into(), r.spec.frame.name().into());
    obj.insert("road".into(), r.road_label.clone().into());
    obj.insert("speed_m_s".into(), r.spec.speed_m_s.into());
    obj.insert("duration_s".into(), r.spec.duration_s.into());
    if let Ok(serde_json::Value::Object(m)) = serde_json::to_value(&r.metrics) {
        obj.extend(m);
    }
    obj.insert(
        "events".into(),
        serde_json::to_value(&r.events).unwrap_or_default(),
    );
    obj.insert(
        "solver".into(),
        serde_json::to_value(r.stats).unwrap_or_default(),
    );
    serde_json::Value::Object(obj)
}
