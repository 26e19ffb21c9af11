//! Property tests of the configuration loader (`--config FILE`, `--set key=value`): any
//! text is loaded or refused without panicking, a refusal leaves the configuration as it
//! was, a loaded configuration holds every key inside its declared range, and an overlay
//! of declared keys with in-range values reads back those values (out of range: refused
//! naming the key). Keys and ranges come from the schema itself (`sdu_config::keys`).

use proptest::prelude::*;
use sdu_config::{Config, ConfigError, KeyInfo, Kind, Value, keys};
use sdu_testkit::strings::{NASTY_NUMBERS, grammar_input};
use std::sync::OnceLock;

/// A bound on a refusal's message (assumed: where, the key, what was found, the allowed
/// range and a hint; a long file line or argument is cut, not echoed whole).
const MAX_MESSAGE_CHARS: usize = 600;

const TOML_TOKENS: &[&str] = &[
    "[unit]",
    "[vehicle]",
    "[strut.oleo]",
    "[control.damping]",
    "[[unit]]",
    "sprung_mass_kg",
    "mass_kg",
    "unit.sprung_mass_kg",
    "law",
    " = ",
    "=",
    "\n",
    "true",
    "false",
    "\"sh-add\"",
    "'on-off-skyhook'",
    "\"\"\"",
    "'''",
    "{",
    "}",
    "[",
    "]",
    "1979-05-27",
    "0x10",
    "1_000.0",
    "# note\n",
];

fn default() -> &'static Config {
    static DEFAULT: OnceLock<Config> = OnceLock::new();
    DEFAULT.get_or_init(|| Config::thesis_default().expect("embedded default loads"))
}

/// Every key inside its declared range (what the loader promises of a loaded file).
fn all_in_range(c: &Config) -> Result<(), TestCaseError> {
    for k in keys::all() {
        let v = c
            .get(&k.key)
            .ok_or_else(|| TestCaseError::fail(format!("{} missing", k.key)))?;
        prop_assert!(
            k.leaf.range.contains(v.as_f64()),
            "{} = {:?} outside {}",
            k.key,
            v,
            k.leaf.range
        );
    }
    Ok(())
}

fn short(e: &ConfigError) -> Result<(), TestCaseError> {
    let n = e.to_string().chars().count();
    prop_assert!(n <= MAX_MESSAGE_CHARS, "message of {} characters: {}", n, e);
    Ok(())
}

/// The keys a value of `kind` can be written for in the round trip.
fn key() -> impl Strategy<Value = &'static KeyInfo> {
    prop::sample::select(keys::all().iter().collect::<Vec<_>>())
}

/// An in-range value of `k` and its TOML text.
fn value_of(k: &'static KeyInfo) -> BoxedStrategy<(Value, String)> {
    let r = k.leaf.range;
    match k.leaf.kind {
        Kind::Real => {
            // Strictly inside, away from an open end; an unbounded end is replaced by a
            // finite one (the default's magnitude, or 1e6).
            let lo = if r.min.is_finite() { r.min } else { -1e6 };
            let hi = if r.max.is_finite() {
                r.max
            } else {
                lo.abs().max(1.0) * 1e6
            };
            (0.001f64..0.999)
                .prop_map(move |u| {
                    let v = lo + (hi - lo) * u;
                    (Value::Real(v), format!("{v:?}"))
                })
                .boxed()
        }
        Kind::Integer => {
            let lo = r.min.max(-1e9).ceil() as i64;
            let hi = r.max.min(1e9).floor() as i64;
            (lo..=hi)
                .prop_filter("in range", move |v| r.contains(*v as f64))
                .prop_map(|v| (Value::Integer(v), v.to_string()))
                .boxed()
        }
        Kind::Boolean => any::<bool>()
            .prop_map(|b| (Value::Boolean(b), b.to_string()))
            .boxed(),
        Kind::Choice(names) => (0..names.len())
            .prop_map(move |i| (Value::Choice(i), format!("\"{}\"", names[i])))
            .boxed(),
    }
}

/// Several distinct keys, each with an in-range value.
fn overlay() -> impl Strategy<Value = Vec<(&'static KeyInfo, Value, String)>> {
    prop::collection::vec(
        key().prop_flat_map(|k| value_of(k).prop_map(move |(v, t)| (k, v, t))),
        1..6,
    )
    .prop_map(|mut v| {
        v.sort_by(|a, b| a.0.key.cmp(&b.0.key));
        v.dedup_by(|a, b| a.0.key == b.0.key);
        v
    })
}

/// The overlay as a TOML file: one `[table]` per key (TOML allows a table once, so the
/// keys are grouped by table).
fn toml_text(items: &[(&'static KeyInfo, Value, String)]) -> String {
    let mut by_table: std::collections::BTreeMap<&str, Vec<String>> = Default::default();
    for (k, _, text) in items {
        let (table, leaf) = k.key.rsplit_once('.').unwrap_or(("", &k.key));
        by_table
            .entry(table)
            .or_default()
            .push(format!("{leaf} = {text}"));
    }
    let mut out = String::new();
    for (table, lines) in by_table {
        if !table.is_empty() {
            out.push_str(&format!("[{table}]\n"));
        }
        for l in lines {
            out.push_str(&l);
            out.push('\n');
        }
    }
    out
}

/// A refusal by a cross-key rule that names one of `keys` (values each in range may still
/// contradict each other or the defaults).
fn rule_naming(e: &ConfigError, keys: &[&str]) -> bool {
    match e {
        ConfigError::Inconsistent { keys: named, .. }
        | ConfigError::Controller { keys: named, .. } => named.iter().any(|n| keys.contains(n)),
        _ => false,
    }
}

proptest! {
    // 256 cases each (proptest's default; PROPTEST_CASES=N runs N).
    #[test]
    fn any_toml_text_loads_or_is_refused_leaving_the_configuration_unchanged(
        text in grammar_input(TOML_TOKENS),
    ) {
        let mut c = default().clone();
        match c.overlay_str("fuzz.toml", &text) {
            Ok(()) => all_in_range(&c)?,
            Err(e) => {
                short(&e)?;
                prop_assert_eq!(c.params(), default().params(), "a refusal changed the configuration");
            }
        }
    }

    #[test]
    fn any_set_argument_is_applied_or_refused_leaving_the_configuration_unchanged(
        arg in prop_oneof![
            grammar_input(TOML_TOKENS),
            (key(), prop::sample::select(NASTY_NUMBERS)).prop_map(|(k, v)| format!("{}={v}", k.key)),
            (key(), grammar_input(TOML_TOKENS)).prop_map(|(k, v)| format!("{} = {v}", k.key)),
        ],
    ) {
        let mut c = default().clone();
        match c.set(&arg) {
            Ok(()) => all_in_range(&c)?,
            Err(e) => {
                // The argument is named once as the place (`--set ARG`, by design: the
                // binary cuts a long one); nothing else of it may come back whole.
                let n = e.to_string().chars().count();
                prop_assert!(
                    n <= MAX_MESSAGE_CHARS + arg.chars().count(),
                    "message of {} characters: {}", n, e
                );
                prop_assert_eq!(c.params(), default().params(), "a refusal changed the configuration");
            }
        }
    }

    #[test]
    fn an_overlay_of_in_range_values_reads_back_those_values(items in overlay()) {
        let text = toml_text(&items);
        let names: Vec<&str> = items.iter().map(|(k, _, _)| k.key.as_str()).collect();
        let mut c = default().clone();
        match c.overlay_str("overlay.toml", &text) {
            Ok(()) => {
                for (k, v, _) in &items {
                    prop_assert_eq!(c.get(&k.key), Some(*v), "{} in\n{}", k.key, text);
                }
                all_in_range(&c)?;
            }
            Err(e) => prop_assert!(rule_naming(&e, &names), "{}\n{}", e, text),
        }
        // The same values one by one with --set.
        let mut d = default().clone();
        for (k, v, t) in &items {
            match d.set(&format!("{}={t}", k.key)) {
                Ok(()) => prop_assert_eq!(d.get(&k.key), Some(*v), "--set {}={}", k.key, t),
                Err(e) => prop_assert!(rule_naming(&e, &names), "--set {}={}: {}", k.key, t, e),
            }
        }
    }

    #[test]
    fn a_value_outside_its_declared_range_is_refused_naming_the_key(
        k in key().prop_filter("a number with a finite end", |k| {
            matches!(k.leaf.kind, Kind::Real | Kind::Integer)
                && (k.leaf.range.min.is_finite() || k.leaf.range.max.is_finite())
        }),
        below in any::<bool>(),
        by in 1.0f64..1e3,
    ) {
        let r = k.leaf.range;
        let below = below && r.min.is_finite() || !r.max.is_finite();
        let width = if r.min.is_finite() && r.max.is_finite() { (r.max - r.min).max(1.0) } else { 1.0 };
        let v = if below { r.min - width * by } else { r.max + width * by };
        prop_assume!(v.is_finite() && v.abs() < 9e15, "a number TOML and i64 hold");
        let text = match k.leaf.kind {
            Kind::Integer => format!("{}", if below { v.floor() } else { v.ceil() } as i64),
            _ => format!("{v:?}"),
        };
        let (table, leaf) = k.key.rsplit_once('.').unwrap_or(("", &k.key));
        let mut c = default().clone();
        let e = c
            .overlay_str("out.toml", &format!("[{table}]\n{leaf} = {text}\n"))
            .expect_err("out of range");
        prop_assert!(matches!(e, ConfigError::OutOfRange { .. }), "{:?}", e);
        prop_assert!(e.to_string().contains(&format!("`{}`", k.key)), "{}", e);
        prop_assert!(e.to_string().contains("out.toml:2"), "the line is named: {}", e);
        let e = c.set(&format!("{}={text}", k.key)).expect_err("out of range");
        prop_assert!(e.to_string().contains(&format!("`{}`", k.key)), "{}", e);
    }
}

/// Regression (found by the `--set` property): a long value came back whole twice, as
/// part of the place (`--set ARG`, by design) and again as the value found: 4 123
/// characters for a 2 000-character value. The value found is cut, with its length.
#[test]
fn a_long_set_value_is_echoed_once() {
    let long = "x".repeat(2_000);
    let arg = format!("unit.sprung_mass_kg = {long}");
    let mut c = default().clone();
    let e = c.set(&arg).expect_err("not a number");
    let shown = e.to_string();
    assert!(
        shown.contains("(2000 characters)"),
        "the length is given: {shown}"
    );
    assert_eq!(shown.matches(&long).count(), 1, "{shown}");
    assert!(shown.chars().count() <= MAX_MESSAGE_CHARS + arg.chars().count());
}
