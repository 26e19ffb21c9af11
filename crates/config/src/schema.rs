//! The schema as `sdu config schema` prints it — every key with its unit, allowed values,
//! effective value, source and meaning — generated from the declarations, in text,
//! Markdown or JSON. Renamed keys are listed with the names they replace.

use crate::{Config, Kind, keys};

/// The value of `key` as a user writes it: a number, a choice's name, true/false.
fn shown(c: &Config, key: &str) -> String {
    c.value_text(key)
        .map(|t| t.trim_matches('"').to_string())
        .unwrap_or_default()
}

/// One line per key and one of meaning (the terminal form).
pub fn text(c: &Config) -> String {
    let mut out = String::new();
    for k in keys::all() {
        out.push_str(&format!(
            "{}  [{}]  {}  (value {})\n    {} — source: {}\n",
            k.key,
            k.leaf.unit,
            k.leaf.allowed(),
            shown(c, &k.key),
            k.field.doc,
            k.leaf.source
        ));
    }
    for (old, new) in keys::renames() {
        out.push_str(&format!("{old}  renamed: now {new}\n"));
    }
    out
}

/// A Markdown table (the form `docs/` quotes).
pub fn markdown(c: &Config) -> String {
    let mut out = String::from(
        "| key | unit | allowed | value | source | meaning |\n|---|---|---|---|---|---|\n",
    );
    for k in keys::all() {
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} |\n",
            k.key,
            k.leaf.unit,
            k.leaf.allowed(),
            shown(c, &k.key),
            k.leaf.source,
            k.field.doc
        ));
    }
    let renames = keys::renames();
    if !renames.is_empty() {
        out.push_str("\n| renamed key | now |\n|---|---|\n");
        for (old, new) in renames {
            out.push_str(&format!("| `{old}` | `{new}` |\n"));
        }
    }
    out
}

/// One JSON object `{"keys": [...], "renames": [...]}`; each key with `kind` (`real`,
/// `integer`, `boolean`, `choice`), its bounds or names, and its value.
pub fn json(c: &Config) -> serde_json::Value {
    let list: Vec<_> = keys::all()
        .iter()
        .map(|k| {
            let l = k.leaf;
            let mut j = serde_json::json!({
                "key": k.key, "unit": l.unit, "source": l.source, "doc": k.field.doc,
            });
            let value = c.number(&k.key).unwrap_or(f64::NAN);
            let extra = match l.kind {
                Kind::Real | Kind::Integer => serde_json::json!({
                    "kind": if l.kind == Kind::Integer { "integer" } else { "real" },
                    "min": l.range.min, "min_exclusive": l.range.min_exclusive,
                    "max": l.range.max, "max_exclusive": l.range.max_exclusive,
                    "value": value,
                }),
                Kind::Choice(names) => serde_json::json!({
                    "kind": "choice", "choices": names, "value": shown(c, &k.key),
                }),
                Kind::Boolean => serde_json::json!({
                    "kind": "boolean", "value": value != 0.0,
                }),
            };
            if let (Some(o), Some(e)) = (j.as_object_mut(), extra.as_object()) {
                o.extend(e.clone());
            }
            j
        })
        .collect();
    let renames: Vec<_> = keys::renames()
        .into_iter()
        .map(|(old, new)| serde_json::json!({ "from": old, "to": new }))
        .collect();
    serde_json::json!({ "keys": list, "renames": renames })
}
