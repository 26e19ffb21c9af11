//! Unit configuration: the embedded thesis default, `--config FILE` overlays, `--set key=value`
//! overrides, validation against the key [`schema`], and the conversion into the plain
//! parameter structs of `sdu-model` ([`to_model`]), the design tools ([`to_design`]) and the
//! controller ([`Config::to_control`]).
//!
//! Why a schema-driven flat map instead of serde structs: every key must come with a unit, a
//! range and a source that `sdu config schema` can print, and every error must name the file,
//! the line and the key. A flat `key -> value` map, checked against one schema table, gives
//! all of that from one place; the typed model parameters are built from it in [`to_model`].
//!
//! Layering: defaults (embedded `configs/thesis-unit.toml`) ← file (`--config`) ← `--set`.
//! A file may give any subset of keys.
//!
//! Values are numbers, whole numbers, choices (a name out of a fixed set, e.g.
//! `control.damping.law = "sh-add"`; `--set control.damping.law=sh-add` takes the bare name)
//! and booleans (`control.accel.fitted = false`); see [`Kind`].

// A ConfigError is built at most once per failed load, never in a hot path; keeping the
// variants unboxed keeps them easy to match in callers and tests.
#![allow(clippy::result_large_err)]

pub mod schema;
mod to_control;
mod to_design;
mod to_model;

use std::collections::BTreeMap;
use std::path::Path;

pub use schema::{DAMPING_LAWS, KeyDef, Kind, Range, SCHEMA};
pub use to_design::to_design;
pub use to_model::to_model;

/// The embedded default configuration text (the thesis unit).
pub const THESIS_UNIT_TOML: &str = include_str!("../../../configs/thesis-unit.toml");

/// The name used for the embedded default in messages.
pub const EMBEDDED_NAME: &str = "<embedded thesis-unit.toml>";

/// Where a value came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Origin {
    /// The embedded default file.
    Default,
    /// A configuration file, with the 1-based line of the key.
    File {
        /// File name as given.
        path: String,
        /// 1-based line.
        line: usize,
    },
    /// A `--set key=value` argument (the whole argument).
    Set(String),
}

/// Where an error was found: a file and line, or a `--set` argument.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Location {
    /// In a file (or the embedded default) at a 1-based line.
    File {
        /// File name as given.
        path: String,
        /// 1-based line.
        line: usize,
    },
    /// In a `--set` argument.
    Set {
        /// The whole argument.
        arg: String,
    },
    /// The effective configuration as a whole (cross-key checks).
    Effective,
}

impl core::fmt::Display for Location {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Location::File { path, line } => write!(f, "{path}:{line}"),
            Location::Set { arg } => write!(f, "--set {arg}"),
            Location::Effective => write!(f, "configuration"),
        }
    }
}

/// A configuration that could not be accepted. Every variant names where and what is allowed.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("cannot read configuration file {path}")]
    Io {
        /// File name as given.
        path: String,
        /// The OS error.
        source: std::io::Error,
    },
    /// TOML syntax error.
    #[error("{at}: TOML syntax error: {message}")]
    Syntax {
        /// Where.
        at: Location,
        /// Parser message.
        message: String,
    },
    /// A key the schema does not have.
    #[error("{at}: unknown key `{key}`{}; `sdu config schema` lists the keys", hint.map(|h| format!(" (did you mean `{h}`?)")).unwrap_or_default())]
    UnknownKey {
        /// Where.
        at: Location,
        /// The key as written.
        key: String,
        /// Closest schema key.
        hint: Option<&'static str>,
    },
    /// A table the schema does not have.
    #[error("{at}: unknown table `[{table}]`{}; known tables: {known}", hint.as_ref().map(|h| format!(" (did you mean `[{h}]`?)")).unwrap_or_default())]
    UnknownTable {
        /// Where.
        at: Location,
        /// The table as written.
        table: String,
        /// Closest known table.
        hint: Option<String>,
        /// All tables.
        known: String,
    },
    /// A value of the wrong TOML type.
    #[error(
        "{at}: key `{key}` must be {expected} [{unit}], found {found}; allowed: {range} [{unit}]"
    )]
    WrongType {
        /// Where.
        at: Location,
        /// The key.
        key: String,
        /// What is allowed.
        expected: &'static str,
        /// What was found.
        found: String,
        /// Unit of the key.
        unit: &'static str,
        /// Allowed range.
        range: Range,
    },
    /// NaN or infinity.
    #[error("{at}: key `{key}` must be a finite number [{unit}], found {value}; allowed: {range}")]
    NotFinite {
        /// Where.
        at: Location,
        /// The key.
        key: String,
        /// The value as written.
        value: String,
        /// Allowed range.
        range: Range,
        /// Unit.
        unit: &'static str,
    },
    /// A choice key given a name that is not one of its choices.
    #[error("{at}: key `{key}` = \"{found}\" is not allowed; allowed: {range}")]
    BadChoice {
        /// Where.
        at: Location,
        /// The key.
        key: String,
        /// The name as written.
        found: String,
        /// The allowed names ([`Range::choices`]).
        range: Range,
    },
    /// Outside the allowed range.
    #[error("{at}: key `{key}` = {value} [{unit}] is out of range; allowed: {range} [{unit}]")]
    OutOfRange {
        /// Where.
        at: Location,
        /// The key.
        key: String,
        /// The value.
        value: f64,
        /// Allowed range.
        range: Range,
        /// Unit.
        unit: &'static str,
    },
    /// Keys that are each valid but contradict each other.
    #[error("{at}: inconsistent values: {message} (keys: {})", keys.join(", "))]
    Inconsistent {
        /// Where the last of the keys was set.
        at: Location,
        /// The keys involved.
        keys: Vec<&'static str>,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// The controller (`sdu_control`) rejects the parameters built from these keys
    /// ([`Config::to_control`]); the message names the key(s) and what is allowed.
    #[error("{at}: {message}")]
    Controller {
        /// Where the key with the highest precedence among `keys` was set.
        at: Location,
        /// The configuration keys the rejected parameter is built from.
        keys: Vec<&'static str>,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A `--set` argument without `key=value` shape.
    #[error("--set {arg}: expected key=value, e.g. --set unit.sprung_mass_kg=180")]
    BadSet {
        /// The argument.
        arg: String,
    },
    /// A key the code asked for that the configuration lacks (a bug, reported not panicked).
    #[error("internal: configuration has no key `{0}`")]
    Missing(&'static str),
}

#[derive(Clone, Debug)]
struct Entry {
    value: f64,
    origin: Origin,
}

/// An effective unit configuration: every schema key with a validated value.
#[derive(Clone, Debug)]
pub struct Config {
    values: BTreeMap<&'static str, Entry>,
}

impl Config {
    /// The embedded thesis unit.
    pub fn thesis_default() -> Result<Self, ConfigError> {
        let mut c = Config {
            values: BTreeMap::new(),
        };
        c.overlay_toml(EMBEDDED_NAME, THESIS_UNIT_TOML, true)?;
        for d in SCHEMA {
            if !c.values.contains_key(d.key) {
                return Err(ConfigError::Missing(d.key));
            }
        }
        c.check_consistency()?;
        Ok(c)
    }

    /// Overlay a configuration file (any subset of keys).
    pub fn load_file(&mut self, path: &Path) -> Result<(), ConfigError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
            path: name.clone(),
            source,
        })?;
        self.overlay_str(&name, &text)
    }

    /// Overlay TOML text, named `name` in messages. On error `self` is unchanged.
    pub fn overlay_str(&mut self, name: &str, text: &str) -> Result<(), ConfigError> {
        let mut next = self.clone();
        next.overlay_toml(name, text, false)?;
        next.check_consistency()?;
        *self = next;
        Ok(())
    }

    /// Apply one `key=value` override (value in TOML syntax). On error `self` is unchanged.
    pub fn set(&mut self, arg: &str) -> Result<(), ConfigError> {
        let Some((key, value)) = arg.split_once('=') else {
            return Err(ConfigError::BadSet {
                arg: arg.to_string(),
            });
        };
        let key = key.trim();
        let value_text = value.trim();
        let at = Location::Set {
            arg: arg.to_string(),
        };
        if key.is_empty() || value_text.is_empty() {
            return Err(ConfigError::BadSet {
                arg: arg.to_string(),
            });
        }
        let Some(def) = schema::find(key) else {
            return Err(ConfigError::UnknownKey {
                at,
                key: key.to_string(),
                hint: schema::suggest(key),
            });
        };
        let bare_name = def.kind == Kind::Choice && !value_text.starts_with(['"', '\'']);
        let v = if bare_name {
            // `--set control.damping.law=sh-add`: a bare name needs no TOML quotes.
            choice_index(def, value_text, &at)?
        } else {
            let parsed =
                toml::de::DeValue::parse(value_text).map_err(|_| ConfigError::WrongType {
                    at: at.clone(),
                    key: key.to_string(),
                    expected: expected_text(def.kind),
                    found: format!("`{value_text}`"),
                    unit: def.unit,
                    range: def.range,
                })?;
            value_of(def, parsed.get_ref(), &at)?
        };
        let mut next = self.clone();
        next.values.insert(
            def.key,
            Entry {
                value: v,
                origin: Origin::Set(arg.to_string()),
            },
        );
        next.check_consistency()?;
        *self = next;
        Ok(())
    }

    /// The value of `key` as a number (a [`Kind::Choice`] key: the index of its name in
    /// [`Range::choices`]; a [`Kind::Boolean`] key: 0 or 1).
    pub fn get(&self, key: &'static str) -> Result<f64, ConfigError> {
        self.values
            .get(key)
            .map(|e| e.value)
            .ok_or(ConfigError::Missing(key))
    }

    /// The name a [`Kind::Choice`] key is set to (`Missing` when `key` is not a choice key).
    pub fn choice(&self, key: &'static str) -> Result<&'static str, ConfigError> {
        let def = schema::find(key)
            .filter(|d| d.kind == Kind::Choice)
            .ok_or(ConfigError::Missing(key))?;
        def.range
            .name_of(self.get(key)?)
            .ok_or(ConfigError::Missing(key))
    }

    /// The value of a [`Kind::Boolean`] key (`Missing` when `key` is not a boolean key).
    pub fn flag(&self, key: &'static str) -> Result<bool, ConfigError> {
        schema::find(key)
            .filter(|d| d.kind == Kind::Boolean)
            .ok_or(ConfigError::Missing(key))?;
        Ok(self.get(key)? != 0.0)
    }

    /// The value of `key` as written in TOML (`250.0`, `200`, `"on-off-skyhook"`, `true`).
    pub fn value_text(&self, key: &str) -> Option<String> {
        let def = schema::find(key)?;
        let v = self.values.get(def.key)?.value;
        Some(match def.kind {
            Kind::Integer => format!("{}", v as i64),
            Kind::Real => toml_float(v),
            Kind::Choice => format!("\"{}\"", def.range.name_of(v)?),
            Kind::Boolean => def.range.name_of(v)?.to_string(),
        })
    }

    /// Where the value of `key` came from.
    pub fn origin(&self, key: &str) -> Option<&Origin> {
        self.values.get(key).map(|e| &e.origin)
    }

    /// All `(key, value)` pairs in key order.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        self.values.iter().map(|(k, e)| (*k, e.value))
    }

    /// The effective configuration as TOML, one table per section, each value with its unit,
    /// source and (when not the default) where it was set.
    pub fn to_toml(&self) -> String {
        let mut out = String::from("# Effective SDU configuration (sdu config show)\n");
        let mut section = "";
        for d in SCHEMA {
            let (sec, name) = d.key.rsplit_once('.').unwrap_or(("", d.key));
            if sec != section {
                out.push_str(&format!("\n[{sec}]\n"));
                section = sec;
            }
            let (Some(e), Some(val)) = (self.values.get(d.key), self.value_text(d.key)) else {
                continue;
            };
            let origin = match &e.origin {
                Origin::Default => String::new(),
                Origin::File { path, line } => format!("; set in {path}:{line}"),
                Origin::Set(arg) => format!("; set by --set {arg}"),
            };
            out.push_str(&format!(
                "{name} = {val}    # [{}] {}{origin}\n",
                d.unit, d.source
            ));
        }
        out
    }

    fn overlay_toml(
        &mut self,
        name: &str,
        text: &str,
        _is_default: bool,
    ) -> Result<(), ConfigError> {
        let table = toml::de::DeTable::parse(text).map_err(|e| ConfigError::Syntax {
            at: Location::File {
                path: name.to_string(),
                line: e.span().map(|s| line_of(text, s.start)).unwrap_or(1),
            },
            message: e.message().to_string(),
        })?;
        let mut leaves = Vec::new();
        flatten(text, name, "", table.get_ref(), &mut leaves)?;
        for (key, line, value) in leaves {
            let at = Location::File {
                path: name.to_string(),
                line,
            };
            let Some(def) = schema::find(&key) else {
                return Err(ConfigError::UnknownKey {
                    hint: schema::suggest(&key),
                    at,
                    key,
                });
            };
            let v = value_of(def, &value, &at)?;
            let origin = if name == EMBEDDED_NAME {
                Origin::Default
            } else {
                Origin::File {
                    path: name.to_string(),
                    line,
                }
            };
            self.values.insert(def.key, Entry { value: v, origin });
        }
        Ok(())
    }

    fn location_of(&self, key: &str) -> Location {
        match self.values.get(key).map(|e| &e.origin) {
            Some(Origin::File { path, line }) => Location::File {
                path: path.clone(),
                line: *line,
            },
            Some(Origin::Default) | None => Location::Effective,
            Some(Origin::Set(arg)) => Location::Set { arg: arg.clone() },
        }
    }

    /// Where to report a problem involving `keys`: the key set with the highest precedence
    /// (`--set`, then a file, then the default); among equals the first of `keys`.
    fn blame(&self, keys: &[&'static str]) -> Location {
        let rank = |k: &&'static str| match self.origin(k) {
            Some(Origin::Set(_)) => 2,
            Some(Origin::File { .. }) => 1,
            _ => 0,
        };
        keys.iter()
            .rev() // among equals, the first key
            .max_by_key(|k| rank(k))
            .map_or(Location::Effective, |k| self.location_of(k))
    }

    /// Cross-key checks: geometric and physical consistency.
    fn check_consistency(&self) -> Result<(), ConfigError> {
        // Before the defaults are complete (while loading them) skip the checks.
        if SCHEMA.iter().any(|d| !self.values.contains_key(d.key)) {
            return Ok(());
        }
        let g = |k: &'static str| self.values.get(k).map(|e| e.value).unwrap_or(f64::NAN);
        let rule = |ok: bool, keys: &[&'static str], message: String| -> Result<(), ConfigError> {
            if ok {
                return Ok(());
            }
            Err(ConfigError::Inconsistent {
                at: self.blame(keys),
                keys: keys.to_vec(),
                message,
            })
        };
        rule(
            g("strut.oleo.inner_radius_m") < g("strut.oleo.outer_radius_m"),
            &["strut.oleo.inner_radius_m", "strut.oleo.outer_radius_m"],
            "the inner cylinder radius must be smaller than the outer cylinder radius".into(),
        )?;
        rule(
            g("strut.oleo.orifice_radius_m") < g("strut.oleo.inner_radius_m"),
            &["strut.oleo.orifice_radius_m", "strut.oleo.inner_radius_m"],
            "the orifice radius must be smaller than the inner cylinder radius".into(),
        )?;
        rule(
            g("strut.oleo.static_stroke_m") < g("strut.oleo.stroke_max_m"),
            &["strut.oleo.static_stroke_m", "strut.oleo.stroke_max_m"],
            "the static stroke must lie inside the usable stroke (0 < static < max)".into(),
        )?;
        rule(
            g("strut.oleo.stroke_max_m") - g("strut.oleo.static_stroke_m")
                < g("strut.oleo.gas_column_m"),
            &[
                "strut.oleo.gas_column_m",
                "strut.oleo.stroke_max_m",
                "strut.oleo.static_stroke_m",
            ],
            format!(
                "the gas column ({} m) must be longer than the compression travel to the end stop (stroke_max - static = {} m), or the gas would be compressed to zero volume",
                schema::fmt_num(g("strut.oleo.gas_column_m")),
                schema::fmt_num(g("strut.oleo.stroke_max_m") - g("strut.oleo.static_stroke_m"))
            ),
        )?;
        rule(
            g("strut.oleo.orifice_length_m") > 0.0,
            &["strut.oleo.orifice_length_m"],
            "orifice length must be positive".into(),
        )?;
        // SIL hardware models (sdu-sil): what the rig would reject or silently clamp.
        rule(
            g("sil.command_period_s") >= g("control.rates.tick_period_s"),
            &["sil.command_period_s", "control.rates.tick_period_s"],
            format!(
                "the navigation's command period must be at least one controller tick ({} s)",
                schema::fmt_num(g("control.rates.tick_period_s"))
            ),
        )?;
        rule(
            g("sil.command_period_s") < g("control.command_timeout_s"),
            &["sil.command_period_s", "control.command_timeout_s"],
            format!(
                "the navigation's command period must be shorter than the command timeout ({} s), or every period would be a lost link",
                schema::fmt_num(g("control.command_timeout_s"))
            ),
        )?;
        let travel_steps =
            (g("plunger.travel_m") / (g("plunger.lead_m") / g("stepper.steps_per_rev")) + 1e-9)
                .floor();
        rule(
            g("sil.plunger_start_steps") <= travel_steps,
            &[
                "sil.plunger_start_steps",
                "plunger.travel_m",
                "plunger.lead_m",
                "stepper.steps_per_rev",
            ],
            format!(
                "the plunger's power-up position must lie on its travel, 0 ..= {travel_steps} steps (plunger.travel_m / plunger.lead_m x stepper.steps_per_rev)"
            ),
        )?;
        rule(
            g("sil.vec200.brake_low_n_m") <= g("sil.vec200.brake_high_n_m"),
            &["sil.vec200.brake_low_n_m", "sil.vec200.brake_high_n_m"],
            format!(
                "brake LOW must not brake harder than brake HIGH ({} N·m)",
                schema::fmt_num(g("sil.vec200.brake_high_n_m"))
            ),
        )?;
        Ok(())
    }
}

fn expected_text(kind: Kind) -> &'static str {
    match kind {
        Kind::Real => "a number",
        Kind::Integer => "a whole number",
        Kind::Choice => "a name (TOML string)",
        Kind::Boolean => "true or false",
    }
}

fn toml_float(v: f64) -> String {
    let s = format!("{v:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

fn line_of(text: &str, byte: usize) -> usize {
    text.as_bytes()
        .iter()
        .take(byte)
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

fn type_name(v: &toml::de::DeValue<'_>) -> &'static str {
    use toml::de::DeValue as V;
    match v {
        V::String(_) => "a string",
        V::Integer(_) => "an integer",
        V::Float(_) => "a float",
        V::Boolean(_) => "a boolean",
        V::Datetime(_) => "a datetime",
        V::Array(_) => "an array",
        V::Table(_) => "a table",
    }
}

/// Collect `(dotted key, line, value)` for every leaf value.
fn flatten<'i>(
    text: &str,
    name: &str,
    prefix: &str,
    table: &toml::de::DeTable<'i>,
    out: &mut Vec<(String, usize, toml::de::DeValue<'i>)>,
) -> Result<(), ConfigError> {
    for (k, v) in table {
        let key = if prefix.is_empty() {
            k.get_ref().to_string()
        } else {
            format!("{prefix}.{}", k.get_ref())
        };
        let line = line_of(text, k.span().start);
        match v.get_ref() {
            toml::de::DeValue::Table(t) => {
                let known_prefix = SCHEMA.iter().any(|d| d.key.starts_with(&format!("{key}.")));
                if !known_prefix {
                    return Err(ConfigError::UnknownTable {
                        at: Location::File {
                            path: name.to_string(),
                            line,
                        },
                        hint: schema::suggest_table(&key),
                        known: schema::tables().join(", "),
                        table: key,
                    });
                }
                flatten(text, name, &key, t, out)?;
            }
            other => out.push((key, line, other.clone())),
        }
    }
    Ok(())
}

/// Parse a TOML number literal's text into f64 (underscores, radix prefixes, inf, nan).
fn parse_number_text(s: &str, integer: bool, radix: u32) -> Option<f64> {
    let clean: String = s.chars().filter(|&c| c != '_').collect();
    if integer {
        let (neg, digits) = match clean.strip_prefix('-') {
            Some(d) => (true, d),
            None => (false, clean.strip_prefix('+').unwrap_or(&clean)),
        };
        // `DeInteger::as_str` gives the digits without the 0x/0o/0b prefix.
        let v = match i64::from_str_radix(digits, radix) {
            Ok(v) => v as f64,
            // Beyond i64: still a number (the range check then rejects it with the range).
            Err(_) if radix == 10 => digits.parse::<f64>().ok()?,
            Err(_) => u128::from_str_radix(digits, radix).ok()? as f64,
        };
        Some(if neg { -v } else { v })
    } else {
        clean.parse::<f64>().ok()
    }
}

/// The index of `name` among the choices of `def`, or an error that lists them.
fn choice_index(def: &KeyDef, name: &str, at: &Location) -> Result<f64, ConfigError> {
    def.range
        .index_of(name)
        .map(|i| i as f64)
        .ok_or_else(|| ConfigError::BadChoice {
            at: at.clone(),
            key: def.key.to_string(),
            found: name.to_string(),
            range: def.range,
        })
}

/// The value of a TOML value for key `def`, checked against its kind and range.
fn value_of(def: &KeyDef, v: &toml::de::DeValue<'_>, at: &Location) -> Result<f64, ConfigError> {
    let wrong = |found: &toml::de::DeValue<'_>| ConfigError::WrongType {
        at: at.clone(),
        key: def.key.to_string(),
        expected: expected_text(def.kind),
        found: type_name(found).to_string(),
        unit: def.unit,
        range: def.range,
    };
    match def.kind {
        Kind::Choice => match v {
            toml::de::DeValue::String(s) => choice_index(def, s, at),
            other => Err(wrong(other)),
        },
        Kind::Boolean => match v {
            toml::de::DeValue::Boolean(b) => Ok(if *b { 1.0 } else { 0.0 }),
            other => Err(wrong(other)),
        },
        Kind::Real | Kind::Integer => number_of(def, v, at),
    }
}

fn number_of(def: &KeyDef, v: &toml::de::DeValue<'_>, at: &Location) -> Result<f64, ConfigError> {
    let (text, value) = match v {
        toml::de::DeValue::Integer(i) => (
            i.to_string(),
            parse_number_text(i.as_str(), true, i.radix()),
        ),
        toml::de::DeValue::Float(f) => (
            f.as_str().to_string(),
            parse_number_text(f.as_str(), false, 10),
        ),
        other => {
            return Err(ConfigError::WrongType {
                at: at.clone(),
                key: def.key.to_string(),
                expected: expected_text(def.kind),
                found: type_name(other).to_string(),
                unit: def.unit,
                range: def.range,
            });
        }
    };
    let Some(value) = value else {
        return Err(ConfigError::WrongType {
            at: at.clone(),
            key: def.key.to_string(),
            expected: expected_text(def.kind),
            found: format!("`{text}`"),
            unit: def.unit,
            range: def.range,
        });
    };
    if !value.is_finite() {
        return Err(ConfigError::NotFinite {
            at: at.clone(),
            key: def.key.to_string(),
            value: text,
            range: def.range,
            unit: def.unit,
        });
    }
    if def.kind == Kind::Integer && value.fract() != 0.0 {
        return Err(ConfigError::WrongType {
            at: at.clone(),
            key: def.key.to_string(),
            expected: "a whole number",
            found: text,
            unit: def.unit,
            range: def.range,
        });
    }
    if !def.range.contains(value) {
        return Err(ConfigError::OutOfRange {
            at: at.clone(),
            key: def.key.to_string(),
            value,
            range: def.range,
            unit: def.unit,
        });
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_has_every_schema_key_and_nothing_else() {
        let c = Config::thesis_default().expect("embedded default must load");
        assert_eq!(c.values.len(), SCHEMA.len());
        assert_eq!(c.get("unit.sprung_mass_kg").ok(), Some(250.0));
        assert_eq!(c.origin("unit.sprung_mass_kg"), Some(&Origin::Default));
    }

    #[test]
    fn every_default_line_names_its_source() {
        // Each value line of the embedded file carries a comment with the unit and the source.
        for line in THESIS_UNIT_TOML.lines() {
            let l = line.trim();
            if l.is_empty() || l.starts_with('#') || l.starts_with('[') {
                continue;
            }
            let comment = l.split_once('#').map(|(_, c)| c).unwrap_or("");
            assert!(
                comment.contains("thesis")
                    || comment.contains("assumed")
                    || comment.contains("SPEC")
                    || comment.contains("ISO"),
                "line without source: {l}"
            );
        }
    }

    #[test]
    fn show_round_trips() {
        let mut c = Config::thesis_default().expect("default");
        for s in [
            "unit.sprung_mass_kg=180",
            "control.damping.law=sh-add",
            "control.accel.fitted=false",
            "control.wheel.reverse_mounting=true",
            "control.hall.window_periods=8",
            "vehicle.cg_offset_x_m=0.05",
        ] {
            c.set(s).unwrap_or_else(|e| panic!("{s}: {e}"));
        }
        let text = c.to_toml();
        for line in [
            "law = \"sh-add\"",
            "fitted = false",
            "reverse_mounting = true",
            "window_periods = 8",
        ] {
            assert!(text.contains(line), "show lacks `{line}`");
        }
        // From the shown text alone (a fresh default overlaid, and the text as the only file).
        let mut d = Config::thesis_default().expect("default");
        d.overlay_str("shown.toml", &text)
            .expect("shown config must load back");
        for (k, v) in c.iter() {
            assert_eq!(
                d.get(schema::find(k).map(|d| d.key).unwrap_or("?")).ok(),
                Some(v),
                "{k}"
            );
            assert_eq!(d.value_text(k), c.value_text(k), "{k}");
        }
        assert_eq!(d.choice("control.damping.law").ok(), Some("sh-add"));
        assert_eq!(d.flag("control.accel.fitted").ok(), Some(false));
    }

    #[test]
    fn choice_and_boolean_values() {
        let mut c = Config::thesis_default().expect("default");
        assert_eq!(c.choice("control.damping.law").ok(), Some("on-off-skyhook"));
        assert_eq!(c.get("control.damping.law").ok(), Some(2.0));
        assert_eq!(c.flag("control.accel.fitted").ok(), Some(true));
        // Quoted on --set works as well as bare.
        c.set("control.damping.law=\"groundhook\"")
            .expect("quoted name");
        assert_eq!(c.choice("control.damping.law").ok(), Some("groundhook"));
        c.set("control.damping.law=add").expect("bare name");
        assert_eq!(c.choice("control.damping.law").ok(), Some("add"));
        // Accessors of the wrong kind are refused, not guessed.
        assert!(c.choice("control.accel.fitted").is_err());
        assert!(c.flag("control.damping.law").is_err());
        assert!(c.choice("vehicle.mass_kg").is_err());
        // Every choice key's range lists its names.
        let d = schema::find("control.damping.law").expect("key");
        assert_eq!(
            d.range.to_string(),
            "one of passive, limited-relative-displacement, on-off-skyhook, continuous-skyhook, modified-skyhook, groundhook, add, sh-add"
        );
    }

    #[test]
    fn a_bad_choice_names_the_place_the_key_and_the_allowed_names() {
        let mut c = Config::thesis_default().expect("default");
        let e = c
            .overlay_str(
                "my.toml",
                "[control]\n\n[control.damping]\nlaw = \"skyhook\"\n",
            )
            .expect_err("not a law");
        let m = e.to_string();
        assert!(matches!(e, ConfigError::BadChoice { .. }), "{m}");
        assert!(
            m.starts_with("my.toml:4: key `control.damping.law` = \"skyhook\" is not allowed")
                && m.contains(
                    "allowed: one of passive, limited-relative-displacement, on-off-skyhook"
                )
                && m.contains("sh-add"),
            "{m}"
        );
        let e = c.set("control.damping.law=skyhook").expect_err("not a law");
        let m = e.to_string();
        assert!(
            m.starts_with("--set control.damping.law=skyhook: key `control.damping.law`")
                && m.contains("on-off-skyhook"),
            "{m}"
        );
        // A number is not a name, and a law is not a number.
        let e = c
            .overlay_str("my.toml", "[control.damping]\nlaw = 2\n")
            .expect_err("a number");
        let m = e.to_string();
        assert!(
            m.contains("my.toml:2") && m.contains("must be a name") && m.contains("sh-add"),
            "{m}"
        );
        let e = c.set("control.accel.fitted=1").expect_err("not a boolean");
        let m = e.to_string();
        assert!(
            m.contains("`control.accel.fitted` must be true or false"),
            "{m}"
        );
        let e = c
            .set("control.damping.high_n_s_per_m=\"high\"")
            .expect_err("a string");
        assert!(e.to_string().contains("must be a number"), "{e}");
        // The failed calls left the configuration unchanged.
        assert_eq!(c.choice("control.damping.law").ok(), Some("on-off-skyhook"));
    }

    #[test]
    fn an_out_of_range_control_value_names_the_key_and_the_range() {
        let mut c = Config::thesis_default().expect("default");
        let e = c
            .set("control.rates.tick_period_s=0.5")
            .expect_err("2 Hz is too slow");
        let m = e.to_string();
        assert!(
            m.starts_with("--set control.rates.tick_period_s=0.5: key `control.rates.tick_period_s` = 0.5 [s] is out of range")
                && m.contains("1e-5 <= value <= 0.1"),
            "{m}"
        );
        let e = c
            .overlay_str("v.toml", "[vehicle]\nslip_utilisation = 1.5\n")
            .expect_err("above 1");
        let m = e.to_string();
        assert!(
            m.starts_with("v.toml:2: key `vehicle.slip_utilisation` = 1.5")
                && m.contains("0 < value <= 1"),
            "{m}"
        );
        let e = c
            .set("control.hall.window_periods=9")
            .expect_err("above HALL_WINDOW_MAX");
        assert!(e.to_string().contains("1 <= value <= 8"), "{e}");
    }

    #[test]
    fn twin_keys_reach_the_model() {
        let mut c = Config::thesis_default().expect("default");
        for s in [
            "vehicle.cg_offset_y_m=-0.1",
            "vehicle.body_width_m=0.9",
            "unit.wheel_inertia_kg_m2=0.03",
            "unit.static_friction=0.5",
            "drive.gearbox.blend_speed_rad_s=0.2",
            "drive.motor.rotor_inertia_kg_m2=2e-3",
        ] {
            c.set(s).unwrap_or_else(|e| panic!("{s}: {e}"));
        }
        let p = to_model(&c).expect("converts");
        assert_eq!(p.vehicle.cg_offset_y_m, -0.1);
        assert_eq!(p.vehicle.body_width_m, 0.9);
        assert_eq!(p.wheel.inertia_kg_m2, 0.03);
        assert_eq!(p.wheel.static_friction, 0.5);
        assert_eq!(p.drive.gearbox_blend_speed_rad_s, 0.2);
        assert_eq!(p.drive.motor_rotor_inertia_kg_m2, 2e-3);
        // Untouched keys keep their defaults.
        assert_eq!(p.vehicle.cg_offset_x_m, 0.0);
        assert_eq!(p.drive.gearbox_ratio, 20.0);
    }

    #[test]
    fn number_texts() {
        assert_eq!(parse_number_text("43_200", true, 10), Some(43200.0));
        assert_eq!(parse_number_text("10", true, 16), Some(16.0));
        assert_eq!(parse_number_text("1F4", true, 16), Some(500.0));
        assert_eq!(parse_number_text("17", true, 8), Some(15.0));
        assert_eq!(
            parse_number_text("99999999999999999999", true, 10),
            Some(1e20)
        );
        assert_eq!(parse_number_text("-5", true, 10), Some(-5.0));
        assert_eq!(parse_number_text("3.2e-5", false, 10), Some(3.2e-5));
        assert!(parse_number_text("nan", false, 10).is_some_and(f64::is_nan));
        assert!(parse_number_text("+inf", false, 10).is_some_and(f64::is_infinite));
    }
}
