//! `sdu config show|schema`.

use crate::{Failure, Format, GlobalOpts, load_config};
use clap::Subcommand;
use sdu_config::{Kind, SCHEMA, schema::fmt_num};

#[derive(Subcommand, Debug)]
pub enum ConfigCmd {
    /// Print the effective configuration (defaults ← --config ← --set) as TOML.
    Show,
    /// List every key with its unit, allowed range, default and source.
    Schema {
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
}

pub fn run(g: &GlobalOpts, cmd: &ConfigCmd) -> Result<(), Failure> {
    let c = load_config(g)?;
    match cmd {
        ConfigCmd::Show => print!("{}", c.to_toml()),
        ConfigCmd::Schema { format } => {
            let value = |k: &'static str| c.get(k).unwrap_or(f64::NAN);
            // The value as a user writes it: a number, a choice's name, true/false.
            let shown = |k: &'static str| {
                c.value_text(k)
                    .map(|t| t.trim_matches('"').to_string())
                    .unwrap_or_else(|| fmt_num(value(k)))
            };
            match format {
                Format::Json => {
                    let keys: Vec<_> = SCHEMA
                        .iter()
                        .map(|d| {
                            let mut j = serde_json::json!({
                                "key": d.key, "unit": d.unit, "source": d.source, "doc": d.doc,
                            });
                            let extra = match d.kind {
                                Kind::Real | Kind::Integer => serde_json::json!({
                                    "kind": if d.kind == Kind::Integer { "integer" } else { "real" },
                                    "min": d.range.min, "min_exclusive": d.range.min_exclusive,
                                    "max": d.range.max, "value": value(d.key),
                                }),
                                Kind::Choice => serde_json::json!({
                                    "kind": "choice", "choices": d.range.choices,
                                    "value": shown(d.key),
                                }),
                                Kind::Boolean => serde_json::json!({
                                    "kind": "boolean", "value": value(d.key) != 0.0,
                                }),
                            };
                            if let (Some(o), Some(e)) = (j.as_object_mut(), extra.as_object()) {
                                o.extend(e.clone());
                            }
                            j
                        })
                        .collect();
                    println!(
                        "{}",
                        serde_json::to_string_pretty(&serde_json::json!({ "keys": keys }))
                            .map_err(Failure::run)?
                    );
                }
                Format::Markdown => {
                    println!(
                        "| key | unit | allowed | value | source | meaning |\n|---|---|---|---|---|---|"
                    );
                    for d in SCHEMA {
                        println!(
                            "| `{}` | {} | {} | {} | {} | {} |",
                            d.key,
                            d.unit,
                            d.range,
                            shown(d.key),
                            d.source,
                            d.doc
                        );
                    }
                }
                Format::Text => {
                    for d in SCHEMA {
                        println!(
                            "{}  [{}]  {}  (value {})\n    {} — source: {}",
                            d.key,
                            d.unit,
                            d.range,
                            shown(d.key),
                            d.doc,
                            d.source
                        );
                    }
                }
            }
        }
    }
    Ok(())
}
