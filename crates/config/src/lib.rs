//! The configuration loader: the embedded thesis default, `--config FILE` overlays and
//! `--set key=value` overrides, loaded into the typed parameter tree ([`SduParams`]).
//!
//! Why a loader and nothing else: every parameter is declared once, on its field in the
//! crate whose domain it is (`sdu-params`): unit, range, source, doc. The keys are the
//! paths of those fields ([`keys`]); this crate only reads TOML (keeping the file, line and
//! key of every value for messages and `config show --origins`), checks each value against
//! its declaration, applies the cross-key rules (`rules.rs`) and hands out typed parameters:
//! [`Config::unit`], [`Config::design_inputs`], [`Config::to_control`],
//! [`Config::sil_setup`]. `--set` and sweeps set typed fields through the same check
//! ([`Config::set`], [`Config::set_value`]), with no text round trip.
//!
//! Layering: defaults (embedded `configs/thesis-unit.toml`) ← files ← `--set`. A file may
//! give any subset of keys. A renamed key is still accepted, with a warning naming the new
//! key ([`Config::warnings`]).

// A ConfigError is built at most once per failed load, never in a hot path; keeping the
// variants unboxed keeps them easy to match in callers and tests.
#![allow(clippy::result_large_err)]

mod control;
pub mod generate;
pub mod keys;
mod rules;
pub mod schema;
mod tree;

use std::collections::BTreeMap;
use std::path::Path;

pub use keys::KeyInfo;
pub use sdu_params::{Kind, Leaf, Num, Range, Value};
pub use tree::SduParams;

/// The embedded default configuration text (the thesis unit), generated from the
/// declarations ([`generate::thesis_unit_toml`]; a test keeps the two equal).
pub const THESIS_UNIT_TOML: &str = include_str!("../thesis-unit.toml");

/// The name used for the embedded default in messages.
pub const EMBEDDED_NAME: &str = "<embedded thesis-unit.toml>";

/// The largest configuration file read (bigger ones are refused before parsing): the
/// limit of every text input, [`sdu_files::MAX_TEXT_BYTES`].
pub const MAX_FILE_BYTES: u64 = sdu_files::MAX_TEXT_BYTES;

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
    /// Derived from another key that was set (one truth per quantity, `rules.rs`).
    Derived {
        /// The key it follows.
        from: &'static str,
    },
}

impl Origin {
    /// Set by the user (a file or `--set`), not a default or derived value.
    pub fn is_explicit(&self) -> bool {
        matches!(self, Origin::File { .. } | Origin::Set(_))
    }
}

impl core::fmt::Display for Origin {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Origin::Default => f.write_str("default"),
            Origin::File { path, line } => write!(f, "{path}:{line}"),
            Origin::Set(arg) => write!(f, "--set {arg}"),
            Origin::Derived { from } => write!(f, "derived from {from}"),
        }
    }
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
    /// The file is larger than [`MAX_FILE_BYTES`] (or not a regular file of known size).
    #[error(
        "configuration file {path}: {what}; a configuration is at most {} bytes",
        MAX_FILE_BYTES
    )]
    TooLarge {
        /// File name as given.
        path: String,
        /// What was found.
        what: String,
    },
    /// TOML syntax error.
    #[error("{at}: TOML syntax error: {message}")]
    Syntax {
        /// Where.
        at: Location,
        /// Parser message.
        message: String,
    },
    /// A key the tree does not have.
    #[error("{at}: unknown key `{key}`{}; `sdu config schema` lists the keys", hint.map(|h| format!(" (did you mean `{h}`?)")).unwrap_or_default())]
    UnknownKey {
        /// Where.
        at: Location,
        /// The key as written.
        key: String,
        /// Closest key.
        hint: Option<&'static str>,
    },
    /// A table the tree does not have.
    #[error("{at}: unknown table `[{table}]`{}; known tables: {known}", hint.map(|h| format!(" (did you mean `[{h}]`?)")).unwrap_or_default())]
    UnknownTable {
        /// Where.
        at: Location,
        /// The table as written.
        table: String,
        /// Closest known table.
        hint: Option<&'static str>,
        /// All tables.
        known: String,
    },
    /// A value of the wrong TOML type.
    #[error(
        "{at}: key `{key}` must be {expected} [{unit}], found {found}; allowed: {allowed} [{unit}]"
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
        /// Allowed values.
        allowed: String,
    },
    /// NaN or infinity.
    #[error(
        "{at}: key `{key}` must be a finite number [{unit}], found {value}; allowed: {allowed}"
    )]
    NotFinite {
        /// Where.
        at: Location,
        /// The key.
        key: String,
        /// The value as written.
        value: String,
        /// Allowed values.
        allowed: String,
        /// Unit.
        unit: &'static str,
    },
    /// A choice key given a name that is not one of its choices.
    #[error("{at}: key `{key}` = \"{found}\" is not allowed; allowed: {allowed}")]
    BadChoice {
        /// Where.
        at: Location,
        /// The key.
        key: String,
        /// The name as written.
        found: String,
        /// The allowed names.
        allowed: String,
    },
    /// Outside the allowed range.
    #[error("{at}: key `{key}` = {} [{unit}] is out of range; allowed: {allowed} [{unit}]", Num(*value))]
    OutOfRange {
        /// Where.
        at: Location,
        /// The key.
        key: String,
        /// The value.
        value: f64,
        /// Allowed values.
        allowed: String,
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
    #[error(
        "--set {}: expected key=value, e.g. --set unit.sprung_mass_kg=180",
        cut(arg)
    )]
    BadSet {
        /// The argument.
        arg: String,
    },
    /// The embedded default lacks a key (a bug, reported not panicked).
    #[error("internal: the embedded configuration has no key `{0}`")]
    Missing(&'static str),
}

/// An effective configuration: the typed tree, and where each value came from.
#[derive(Clone, Debug)]
pub struct Config {
    params: SduParams,
    origins: BTreeMap<&'static str, Origin>,
    /// The overlay (1, 2, ... in load order) each file value came from; a later file is a
    /// higher layer for the derived pairs ([`rules`]).
    file_layers: BTreeMap<&'static str, u32>,
    /// Overlays loaded so far.
    overlays: u32,
    warnings: Vec<String>,
}

/// The resolved keys of a sweep ([`Config::sweep_keys`]).
#[derive(Clone, Debug)]
pub struct SweepKeys {
    keys: Vec<&'static KeyInfo>,
    /// A key of the register map (`io.*`) is swept: each run checks the map.
    touches_map: bool,
}

impl SweepKeys {
    /// The keys, in order.
    pub fn keys(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.keys.iter().map(|k| k.key.as_str())
    }
}

impl Config {
    /// The thesis unit: every key at its declared default ([`SduParams::THESIS`], the
    /// values of the embedded `configs/thesis-unit.toml`, which is generated from them).
    pub fn thesis_default() -> Result<Self, ConfigError> {
        let mut c = Config {
            params: SduParams::THESIS,
            origins: keys::all()
                .iter()
                .map(|k| (static_key(k), Origin::Default))
                .collect(),
            file_layers: BTreeMap::new(),
            overlays: 0,
            warnings: Vec::new(),
        };
        sdu_params::check_ranges(&c.params).map_err(|e| {
            let key = keys::find(&e.key.to_string());
            match key {
                Some(info) => out_of_range(info, &Location::Effective, e.value),
                None => ConfigError::Missing("(a declared default out of range)"),
            }
        })?;
        if let Some(k) = keys::all()
            .iter()
            .find(|k| !c.origins.contains_key(k.key.as_str()))
        {
            return Err(ConfigError::Missing(static_key(k)));
        }
        rules::resolve(&mut c)?;
        Ok(c)
    }

    /// Overlay a configuration file (any subset of keys); at most [`MAX_FILE_BYTES`].
    pub fn load_file(&mut self, path: &Path) -> Result<(), ConfigError> {
        use sdu_files::ReadError;
        let name = path.display().to_string();
        let text =
            sdu_files::read_text(path, MAX_FILE_BYTES, "a configuration").map_err(|e| match e {
                ReadError::Io { source, .. } => ConfigError::Io {
                    path: name.clone(),
                    source,
                },
                ReadError::Directory { .. } => ConfigError::TooLarge {
                    path: name.clone(),
                    what: "is a directory".into(),
                },
                ReadError::TooLarge { .. } => ConfigError::TooLarge {
                    path: name.clone(),
                    what: format!("more than {MAX_FILE_BYTES} bytes"),
                },
                ReadError::NotText { line, .. } => ConfigError::Syntax {
                    at: Location::File {
                        path: name.clone(),
                        line,
                    },
                    message: "not UTF-8 text".into(),
                },
            })?;
        self.overlay_str(&name, &text)
    }

    /// Overlay TOML text, named `name` in messages. On error `self` is unchanged.
    pub fn overlay_str(&mut self, name: &str, text: &str) -> Result<(), ConfigError> {
        let mut next = self.clone();
        next.overlays += 1;
        next.overlay_toml(name, text)?;
        rules::resolve(&mut next)?;
        *self = next;
        Ok(())
    }

    /// Apply one `key=value` override (value in TOML syntax; a choice also as the bare
    /// name). On error `self` is unchanged.
    pub fn set(&mut self, arg: &str) -> Result<(), ConfigError> {
        let Some((key, value)) = arg.split_once('=') else {
            return Err(ConfigError::BadSet {
                arg: arg.to_string(),
            });
        };
        let (key, value_text) = (key.trim(), value.trim());
        if key.is_empty() || value_text.is_empty() {
            return Err(ConfigError::BadSet {
                arg: arg.to_string(),
            });
        }
        let at = Location::Set {
            arg: arg.to_string(),
        };
        let resolved = self.resolve_key(key, &at)?;
        let info = resolved.0;
        let bare_name =
            matches!(info.leaf.kind, Kind::Choice(_)) && !value_text.starts_with(['"', '\'']);
        let v = if bare_name {
            choice_value(info, value_text, &at)?
        } else {
            let parsed = toml::de::DeValue::parse(value_text).map_err(|_| {
                wrong_type(
                    info,
                    &at,
                    info.leaf.kind.expected(),
                    format!("`{}`", cut(value_text)),
                )
            })?;
            value_of(info, parsed.get_ref(), &at)?
        };
        self.apply(resolved, v, arg, &at)
    }

    /// Store `v` as set by `arg`, resolve the rules, and keep the result only if it holds.
    fn apply(
        &mut self,
        resolved: Resolved,
        v: Value,
        arg: &str,
        at: &Location,
    ) -> Result<(), ConfigError> {
        let mut next = self.clone();
        next.store_resolved(resolved, v, Origin::Set(arg.to_string()), at)?;
        rules::resolve(&mut next)?;
        *self = next;
        Ok(())
    }

    /// Set `key` to a typed value (sweeps), checked against its declaration and the
    /// cross-key rules like any other; `origin` says where it came from in messages
    /// (e.g. `--param strut.oleo.orifice_radius_m=…`). On error `self` is unchanged.
    pub fn set_value(&mut self, key: &str, value: Value, origin: &str) -> Result<(), ConfigError> {
        let at = Location::Set {
            arg: origin.to_string(),
        };
        let resolved = self.resolve_key(key, &at)?;
        self.apply(resolved, value, origin, &at)
    }

    /// Set `key` to the number `v` in its kind (an integer key takes a whole number, a
    /// boolean 0 or 1, a choice its index): [`Config::set_value`] for numeric sweeps.
    pub fn set_number(&mut self, key: &str, v: f64, origin: &str) -> Result<(), ConfigError> {
        let at = Location::Set {
            arg: origin.to_string(),
        };
        let resolved = self.resolve_key(key, &at)?;
        let info = resolved.0;
        let value = Value::from_f64(info.leaf.kind, v)
            .ok_or_else(|| wrong_type(info, &at, info.leaf.kind.expected(), Num(v).to_string()))?;
        self.apply(resolved, value, origin, &at)
    }

    /// Resolve the keys of a sweep (`sdu sweep --param KEY=…`) once, for
    /// [`Config::swept`]: unknown keys are refused as by `--set`.
    pub fn sweep_keys(&self, keys: &[&str]) -> Result<SweepKeys, ConfigError> {
        let mut out = Vec::with_capacity(keys.len());
        for k in keys {
            let at = Location::Set {
                arg: format!("--param {k}"),
            };
            out.push(self.resolve_key(k, &at)?.0);
        }
        let touches_map = out.iter().any(|k| k.key.starts_with("io."));
        Ok(SweepKeys {
            keys: out,
            touches_map,
        })
    }

    /// The typed tree of one run of a sweep: this configuration with the swept keys set to
    /// `values` (in the order of [`Config::sweep_keys`]), each checked against its declaration,
    /// the derived pair (sprung mass, vehicle mass) following the swept one, and the rules
    /// between keys checked — what `--set` of the same values would give, without building a
    /// configuration per run. An error names the swept values.
    pub fn swept(&self, keys: &SweepKeys, values: &[f64]) -> Result<SduParams, ConfigError> {
        let mut p = self.params;
        let at = || Location::Set {
            arg: keys
                .keys
                .iter()
                .zip(values)
                .map(|(k, v)| format!("--param {}={}", k.key, Num(*v)))
                .collect::<Vec<_>>()
                .join(" "),
        };
        for (info, &v) in keys.keys.iter().zip(values) {
            let value = Value::from_f64(info.leaf.kind, v).ok_or_else(|| {
                wrong_type(info, &at(), info.leaf.kind.expected(), Num(v).to_string())
            })?;
            sdu_params::set(&mut p, &info.key, value).map_err(|e| match e {
                sdu_params::SetError::OutOfRange { .. } => out_of_range(info, &at(), v),
                sdu_params::SetError::NotFinite { .. } => {
                    not_finite(info, &at(), Num(v).to_string())
                }
                _ => wrong_type(info, &at(), info.leaf.kind.expected(), Num(v).to_string()),
            })?;
        }
        rules::derive_swept(&mut p, keys, &at)?;
        rules::check_swept(&p, &at(), keys.touches_map)?;
        Ok(p)
    }

    /// The typed tree.
    pub fn params(&self) -> &SduParams {
        &self.params
    }

    /// The unit's model parameters (hardware and quarter-car models).
    pub fn unit(&self) -> &sdu_model::UnitParams {
        &self.params.unit
    }

    /// Run the controller at `rate_hz`: its tick (`control.rates.tick_period_s`) and the
    /// dividers that keep the drive and levelling periods
    /// ([`sdu_control::Rates::at_rate_hz`]), set as `origin` says (e.g. `--rate-hz 100`)
    /// and checked with every other rule.
    pub fn set_control_rate_hz(&mut self, rate_hz: f64, origin: &str) -> Result<(), RateOrConfig> {
        let rates = self
            .params
            .control
            .rates
            .at_rate_hz(rate_hz)
            .map_err(RateOrConfig::Rate)?;
        for (key, v) in [
            (
                keys::key!(control.rates.tick_period_s),
                Value::Real(rates.tick_period_s),
            ),
            (
                keys::key!(control.rates.drive_divider),
                Value::Integer(i64::from(rates.drive_divider)),
            ),
            (
                keys::key!(control.rates.levelling_divider),
                Value::Integer(i64::from(rates.levelling_divider)),
            ),
        ] {
            self.set_value(&key.to_string(), v, origin)
                .map_err(RateOrConfig::Config)?;
        }
        Ok(())
    }

    /// The controller's real I/O: the Modbus link and the PLC's register map (validated
    /// with the other rules when the configuration loads).
    pub fn io(&self) -> &sdu_io::IoParams {
        &self.params.io
    }

    /// The design tools' inputs: their own parameters with the unit's shared values.
    pub fn design_inputs(&self) -> sdu_design::inputs::DesignInputs {
        let mut d = self.params.design.with_unit(&self.params.unit);
        // The rotation state turns at the controller's limits: one truth for both.
        let limits = &self.params.control.limits;
        d.vehicle.yaw_rate_rad_s = limits.max_yaw_rate_rad_s;
        d.vehicle.yaw_accel_rad_s2 = limits.yaw_accel_rad_s2;
        // The pot's end stops are judged against the controller's plausibility window.
        let pot = &self.params.control.pot;
        d.divider.controller_open_below_v = pot.open_below_v;
        d.divider.controller_short_above_v = pot.short_above_v;
        d
    }

    /// The value of `key`.
    pub fn get(&self, key: &str) -> Option<Value> {
        sdu_params::get(&self.params, key)
    }

    /// The value of `key` as a number (a boolean 0/1, a choice its index).
    pub fn number(&self, key: &str) -> Option<f64> {
        self.get(key).map(|v| v.as_f64())
    }

    /// The name a choice key is set to (`None`: not a choice key).
    pub fn choice(&self, key: &str) -> Option<&'static str> {
        match (self.get(key)?, keys::find(key)?.leaf.kind) {
            (Value::Choice(i), Kind::Choice(names)) => names.get(i).copied(),
            _ => None,
        }
    }

    /// The value of a boolean key (`None`: not a boolean key).
    pub fn flag(&self, key: &str) -> Option<bool> {
        match self.get(key)? {
            Value::Boolean(b) => Some(b),
            _ => None,
        }
    }

    /// The value of `key` as written in TOML (`250.0`, `200`, `"on-off-skyhook"`, `true`).
    pub fn value_text(&self, key: &str) -> Option<String> {
        let info = keys::find(key)?;
        Some(match (self.get(key)?, info.leaf.kind) {
            (Value::Integer(i), _) => i.to_string(),
            (Value::Real(v), _) => toml_float(v),
            (Value::Boolean(b), _) => b.to_string(),
            (Value::Choice(i), Kind::Choice(names)) => format!("\"{}\"", names.get(i)?),
            (Value::Choice(_), _) => return None,
        })
    }

    /// Where the value of `key` came from.
    pub fn origin(&self, key: &str) -> Option<&Origin> {
        self.origins.get(key)
    }

    /// Every key in declaration order.
    pub fn iter(&self) -> impl Iterator<Item = &'static str> + '_ {
        keys::all().iter().map(static_key)
    }

    /// Warnings of the load (renamed keys), one line each.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The effective configuration as TOML, one table per section, each value with its unit
    /// and source; with `origins`, where each value was set (`default` included).
    pub fn to_toml(&self, origins: bool) -> String {
        let mut out = String::from("# Effective SDU configuration (sdu config show)\n");
        // One table per section, in the order of each section's first key.
        let mut sections: Vec<(&str, Vec<&KeyInfo>)> = Vec::new();
        for k in keys::all() {
            let sec = k.key.rsplit_once('.').map_or("", |(s, _)| s);
            match sections.iter_mut().find(|(s, _)| *s == sec) {
                Some((_, v)) => v.push(k),
                None => sections.push((sec, vec![k])),
            }
        }
        for (sec, list) in sections {
            out.push_str(&format!("\n[{sec}]\n"));
            for k in list {
                let name = k.key.rsplit_once('.').map_or(k.key.as_str(), |(_, n)| n);
                let Some(val) = self.value_text(&k.key) else {
                    continue;
                };
                let origin = match self.origins.get(k.key.as_str()) {
                    Some(Origin::Default) | None if !origins => String::new(),
                    Some(Origin::Default) | None => "; default".into(),
                    Some(Origin::File { path, line }) => format!("; set in {path}:{line}"),
                    Some(Origin::Set(arg)) => format!("; set by --set {arg}"),
                    Some(o @ Origin::Derived { .. }) => format!("; {o}"),
                };
                out.push_str(&format!(
                    "{name} = {val}    # [{}] {}{origin}\n",
                    k.leaf.unit, k.leaf.source
                ));
            }
        }
        out
    }

    /// The declaration of `key`, or of the key it was renamed to (with a warning).
    fn resolve_key(&self, key: &str, at: &Location) -> Result<Resolved, ConfigError> {
        if let Some(info) = keys::find(key) {
            return Ok((info, None));
        }
        if let Some(info) = keys::renamed(key) {
            let warning = format!(
                "{at}: key `{key}` is now `{}`; the old name is accepted for one release",
                info.key
            );
            return Ok((info, Some(warning)));
        }
        Err(ConfigError::UnknownKey {
            at: at.clone(),
            key: cut(key),
            hint: keys::suggest(key),
        })
    }

    /// Store a resolved key's value; a rename's warning is kept with the value.
    fn store_resolved(
        &mut self,
        (info, warning): Resolved,
        v: Value,
        origin: Origin,
        at: &Location,
    ) -> Result<(), ConfigError> {
        self.store(info, v, origin, at)?;
        self.warnings.extend(warning);
        Ok(())
    }

    fn store(
        &mut self,
        info: &'static KeyInfo,
        v: Value,
        origin: Origin,
        at: &Location,
    ) -> Result<(), ConfigError> {
        sdu_params::set(&mut self.params, &info.key, v).map_err(|e| match e {
            sdu_params::SetError::OutOfRange { .. } => out_of_range(info, at, v.as_f64()),
            sdu_params::SetError::NotFinite { .. } => {
                not_finite(info, at, Num(v.as_f64()).to_string())
            }
            _ => wrong_type(info, at, info.leaf.kind.expected(), format!("{v:?}")),
        })?;
        if matches!(origin, Origin::File { .. }) {
            self.file_layers.insert(static_key(info), self.overlays);
        }
        self.origins.insert(static_key(info), origin);
        Ok(())
    }

    fn overlay_toml(&mut self, name: &str, text: &str) -> Result<(), ConfigError> {
        let table = toml::de::DeTable::parse(text).map_err(|e| ConfigError::Syntax {
            at: Location::File {
                path: name.to_string(),
                line: e.span().map(|s| line_of(text, s.start)).unwrap_or(1),
            },
            message: e.message().to_string(),
        })?;
        let lines = LineIndex::new(text);
        let mut leaves = Vec::new();
        flatten(&lines, name, "", table.get_ref(), &mut leaves)?;
        for (key, line, value) in leaves {
            let at = Location::File {
                path: name.to_string(),
                line,
            };
            let resolved = self.resolve_key(&key, &at)?;
            let v = value_of(resolved.0, &value, &at)?;
            let origin = if name == EMBEDDED_NAME {
                Origin::Default
            } else {
                Origin::File {
                    path: name.to_string(),
                    line,
                }
            };
            self.store_resolved(resolved, v, origin, &at)?;
        }
        Ok(())
    }

    /// The layer a value was set at: 0 default or derived, 1, 2, ... the files in load
    /// order, above them every `--set` (one layer: the command line).
    fn layer(&self, key: &str) -> u32 {
        match self.origins.get(key) {
            Some(Origin::Set(_)) => u32::MAX,
            Some(Origin::File { .. }) => self.file_layers.get(key).copied().unwrap_or(1),
            _ => 0,
        }
    }

    fn location_of(&self, key: &str) -> Location {
        match self.origins.get(key) {
            Some(Origin::File { path, line }) => Location::File {
                path: path.clone(),
                line: *line,
            },
            Some(Origin::Set(arg)) => Location::Set { arg: arg.clone() },
            Some(Origin::Default | Origin::Derived { .. }) | None => Location::Effective,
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
}

/// Why a rate cannot be set: the controller cannot run at it, or the configuration's rules
/// refuse the tick it needs.
#[derive(Debug, thiserror::Error)]
pub enum RateOrConfig {
    /// Not a rate the controller's schedule fits.
    #[error(transparent)]
    Rate(sdu_control::RateError),
    /// A rule between keys refuses it.
    #[error(transparent)]
    Config(ConfigError),
}

/// A key's declaration and, for a renamed key, the warning to keep with its value.
type Resolved = (&'static KeyInfo, Option<String>);

/// The key of `info` with the index's lifetime.
fn static_key(info: &'static KeyInfo) -> &'static str {
    info.key.as_str()
}

/// `key` must be `expected`, found `found` (the key's unit and allowed values named).
fn wrong_type(info: &KeyInfo, at: &Location, expected: &'static str, found: String) -> ConfigError {
    ConfigError::WrongType {
        at: at.clone(),
        key: info.key.clone(),
        expected,
        found,
        unit: info.leaf.unit,
        allowed: info.leaf.allowed().to_string(),
    }
}

/// `key` = `value` is outside its declared range.
fn out_of_range(info: &KeyInfo, at: &Location, value: f64) -> ConfigError {
    ConfigError::OutOfRange {
        at: at.clone(),
        key: info.key.clone(),
        value,
        allowed: info.leaf.allowed().to_string(),
        unit: info.leaf.unit,
    }
}

/// `key` was given NaN or infinity (`text` as written).
fn not_finite(info: &KeyInfo, at: &Location, text: String) -> ConfigError {
    ConfigError::NotFinite {
        at: at.clone(),
        key: info.key.clone(),
        value: text,
        allowed: info.leaf.allowed().to_string(),
        unit: info.leaf.unit,
    }
}

/// A long text cut for messages, with its length.
fn cut(s: &str) -> String {
    const MAX: usize = 80;
    if s.chars().count() <= MAX {
        return s.to_string();
    }
    let head: String = s.chars().take(MAX).collect();
    format!("{head}… ({} characters)", s.chars().count())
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
    line_of_bytes(text.as_bytes(), byte)
}

fn line_of_bytes(bytes: &[u8], byte: usize) -> usize {
    bytes.iter().take(byte).filter(|&&b| b == b'\n').count() + 1
}

/// Byte offset → line, in O(log n) per lookup (a file of many keys stays linear overall).
struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    fn new(text: &str) -> Self {
        let mut starts = vec![0];
        starts.extend(
            text.bytes()
                .enumerate()
                .filter(|(_, b)| *b == b'\n')
                .map(|(i, _)| i + 1),
        );
        Self { starts }
    }

    fn line(&self, byte: usize) -> usize {
        self.starts.partition_point(|&s| s <= byte)
    }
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
    lines: &LineIndex,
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
        let line = lines.line(k.span().start);
        match v.get_ref() {
            toml::de::DeValue::Table(t) => {
                if !keys::tables().contains(&key) {
                    // A table that is a key (`vehicle = { ... }` for `vehicle.mass_kg` is a
                    // table; `[vehicle.mass_kg]` is a key written as a table).
                    if let Some(info) = keys::find(&key) {
                        let at = Location::File {
                            path: name.to_string(),
                            line,
                        };
                        let expected = info.leaf.kind.expected();
                        return Err(wrong_type(info, &at, expected, "a table".into()));
                    }
                    return Err(ConfigError::UnknownTable {
                        at: Location::File {
                            path: name.to_string(),
                            line,
                        },
                        hint: keys::suggest_table(&key),
                        known: keys::tables()
                            .iter()
                            .filter(|t| !t.contains('.'))
                            .cloned()
                            .collect::<Vec<_>>()
                            .join(", "),
                        table: cut(&key),
                    });
                }
                flatten(lines, name, &key, t, out)?;
            }
            other => {
                if keys::tables().contains(&key) {
                    // `vehicle = [1, 2]`: a value where a table belongs.
                    return Err(ConfigError::WrongType {
                        at: Location::File {
                            path: name.to_string(),
                            line,
                        },
                        key,
                        expected: "a table",
                        found: type_name(other).to_string(),
                        unit: "-",
                        allowed: "a table of keys (`sdu config schema`)".into(),
                    });
                }
                out.push((key, line, other.clone()))
            }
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

/// The choice `name` of key `info`, or an error that lists the names.
fn choice_value(info: &KeyInfo, name: &str, at: &Location) -> Result<Value, ConfigError> {
    let Kind::Choice(names) = info.leaf.kind else {
        return Err(wrong_type(
            info,
            at,
            info.leaf.kind.expected(),
            "a name".into(),
        ));
    };
    names
        .iter()
        .position(|n| *n == name)
        .map(Value::Choice)
        .ok_or_else(|| ConfigError::BadChoice {
            at: at.clone(),
            key: info.key.clone(),
            found: cut(name),
            allowed: info.leaf.allowed().to_string(),
        })
}

/// The value of a TOML value for key `info`, checked against its kind and range.
fn value_of(
    info: &KeyInfo,
    v: &toml::de::DeValue<'_>,
    at: &Location,
) -> Result<Value, ConfigError> {
    let wrong = |found: String| wrong_type(info, at, info.leaf.kind.expected(), found);
    let leaf = info.leaf;
    match leaf.kind {
        Kind::Choice(_) => match v {
            toml::de::DeValue::String(s) => choice_value(info, s, at),
            other => Err(wrong(type_name(other).into())),
        },
        Kind::Boolean => match v {
            toml::de::DeValue::Boolean(b) => Ok(Value::Boolean(*b)),
            other => Err(wrong(type_name(other).into())),
        },
        Kind::Real | Kind::Integer => {
            let (text, value) = match v {
                toml::de::DeValue::Integer(i) => (
                    i.to_string(),
                    parse_number_text(i.as_str(), true, i.radix()),
                ),
                toml::de::DeValue::Float(f) => (
                    f.as_str().to_string(),
                    parse_number_text(f.as_str(), false, 10),
                ),
                other => return Err(wrong(type_name(other).into())),
            };
            let Some(value) = value else {
                return Err(wrong(format!("`{}`", cut(&text))));
            };
            if !value.is_finite() {
                return Err(not_finite(info, at, cut(&text)));
            }
            if leaf.kind == Kind::Integer && value.fract() != 0.0 {
                return Err(wrong_type(info, at, "a whole number", cut(&text)));
            }
            if !leaf.range.contains(value) {
                return Err(out_of_range(info, at, value));
            }
            Ok(if leaf.kind == Kind::Integer {
                Value::Integer(value as i64)
            } else {
                Value::Real(value)
            })
        }
    }
}

#[cfg(test)]
mod tests;
