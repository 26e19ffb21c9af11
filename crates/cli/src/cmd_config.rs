//! `sdu config show|schema`.

use crate::{Failure, Format, GlobalOpts, load_config};
use clap::Subcommand;

#[derive(Subcommand, Debug)]
pub enum ConfigCmd {
    /// Print the effective configuration (defaults ← --config ← --set) as TOML.
    Show {
        /// Say for every value where it came from (default, FILE:LINE, --set, derived).
        #[arg(long)]
        origins: bool,
    },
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
        ConfigCmd::Show { origins } => out!("{}", c.to_toml(*origins)),
        ConfigCmd::Schema { format } => match format {
            Format::Json => outln!(
                "{}",
                serde_json::to_string_pretty(&sdu_config::schema::json(&c))
                    .map_err(Failure::run)?
            ),
            Format::Markdown => out!("{}", sdu_config::schema::markdown(&c)),
            Format::Text => out!("{}", sdu_config::schema::text(&c)),
        },
    }
    Ok(())
}
