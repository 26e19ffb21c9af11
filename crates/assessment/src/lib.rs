//! The engineering assessment of the SDU: what the thesis claims against what we measure,
//! put into one report.
//!
//! Why a crate: the report's content — the claims table (the seven objectives of thesis
//! §2.4 paired with the SIL criteria that measure them), the sections built from the
//! comparison, the design reports and the SIL scenarios, the assumption lists, the figures —
//! is domain knowledge, not command-line glue. Here it is a library the binary calls: `sdu
//! report` computes the parts (`sdu_sim::compare`, [`design`], `sdu_sil::campaign`) and
//! passes them to [`build`], which returns an `sdu_report::Report` for
//! `sdu_report::write_html`; `sdu simulate`, `sdu compare` and `sdu sil` draw their figures
//! with [`figures`].
//!
//! Sections (stable ids): `summary`, `claims`, `comparison`, `design`, `frequency`, `scenarios` (one
//! subsection per scenario, id = the scenario's name), `assumptions`, `reproduce`. Every
//! number in the report is computed in the run that writes it; the assumption lists are the
//! crates' own (`ASSUMPTIONS.md` in `crates/sim`, `crates/control`, `crates/sil`).

pub mod assumptions;
pub mod claims;
pub mod design;
pub mod figures;
pub mod frequency;
pub mod markdown;
pub mod sections;
pub mod side_by_side;

pub use figures::FigureError;

use sdu_report::Report;
use sdu_sil::SilSetup;
use sdu_sil::campaign::{Ran, Totals};
use sdu_sil::scenario::Mode;
use sdu_sim::compare::Compared;
use std::path::PathBuf;

/// How the report was asked for: what its summary and its reproduce section print.
#[derive(Clone, Debug, PartialEq)]
pub struct Invocation {
    /// The program's arguments after its name, as given (printed shell-quoted after `sdu`).
    pub args: Vec<String>,
    /// The program's version.
    pub version: String,
    /// The configuration file overlaid on the embedded unit, if any.
    pub config_file: Option<PathBuf>,
    /// The `KEY=VALUE` overrides applied after it, in order.
    pub set: Vec<String>,
    /// The SIL scenarios' length.
    pub mode: Mode,
    /// The seed of the SIL sensor noise.
    pub seed: u64,
    /// Where the report is written.
    pub report_path: PathBuf,
}

/// What one run computed, and how it was asked for: the report's inputs.
pub struct Inputs<'a> {
    /// How the report was asked for.
    pub invocation: &'a Invocation,
    /// The effective configuration (the summary lists the keys not at their default).
    pub config: &'a sdu_config::Config,
    /// The SIL setup the scenarios ran on (the assumptions list its model values).
    pub setup: &'a SilSetup,
    /// The five-concept comparison, or why it could not be computed (the error text).
    pub compared: Result<&'a Compared, String>,
    /// The design reports ([`design::compute`]), or why they could not be computed.
    pub design: Result<&'a [sdu_design::Report], String>,
    /// The five concepts and the vehicle twin linearised ([`frequency::compute`]), or why
    /// they could not be.
    pub frequency: Result<&'a frequency::Frequency, String>,
    /// The SIL scenarios, in order.
    pub ran: &'a [Ran],
    /// Their totals.
    pub totals: &'a Totals,
}

/// The engineering report of `inputs`: every section, in order. It never fails: a part
/// that could not be computed (or a figure that could not be drawn) is shown in its place
/// as failed, with the error text ([`sections::failed`]), and counts in the summary.
pub fn build(inputs: &Inputs<'_>) -> Report {
    let inv = inputs.invocation;
    let subtitle = format!(
        "{} — SIL {} mode, seed {} — sdu {}",
        config_origin(inv),
        inv.mode.name(),
        inv.seed,
        inv.version
    );
    let comparison = match &inputs.compared {
        Ok(c) => sections::comparison(c),
        Err(e) => sections::failed("comparison", "Five-concept comparison", e),
    };
    let design = match &inputs.design {
        Ok(d) => sections::design(d),
        Err(e) => sections::failed("design", "Design tools", e),
    };
    let freq = match &inputs.frequency {
        Ok(r) => frequency::section(r),
        Err(e) => sections::failed("frequency", "Frequency response (linearised)", e),
    };
    Report::new("SDU suspension-drive unit — engineering report", subtitle)
        .with_section(sections::summary(inputs))
        .with_section(claims::section(inputs.ran, inputs.design.as_deref().ok()))
        .with_section(comparison)
        .with_section(design)
        .with_section(freq)
        .with_section(sections::scenarios(inputs))
        .with_section(assumptions::section(inputs.setup))
        .with_section(sections::reproduce(inv))
}

/// The command line as run, shell-quoted where needed (`sdu` for the program).
pub fn command_line(inv: &Invocation) -> String {
    let mut parts = vec!["sdu".to_string()];
    parts.extend(inv.args.iter().map(|s| shell_quote(s)));
    parts.join(" ")
}

/// `s` as one POSIX shell word: as it is when it is plain, else single-quoted.
pub fn shell_quote(s: &str) -> String {
    let plain = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c));
    if plain {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

/// Where the configuration comes from, in one line.
pub fn config_origin(inv: &Invocation) -> String {
    let mut s = "embedded thesis unit (configs/thesis-unit.toml)".to_string();
    if let Some(p) = &inv.config_file {
        s.push_str(&format!(", overlaid by {}", p.display()));
    }
    if !inv.set.is_empty() {
        s.push_str(&format!(", with --set {}", inv.set.join(", --set ")));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shell_quoting() {
        assert_eq!(shell_quote("--set"), "--set");
        assert_eq!(shell_quote("a b"), "'a b'");
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
    }

    #[test]
    fn the_command_line_and_the_origin_name_what_was_given() {
        let inv = Invocation {
            args: vec!["report".into(), "--set".into(), "a=b c".into()],
            version: "0.1.0".into(),
            config_file: Some("my unit.toml".into()),
            set: vec!["a=b c".into()],
            mode: Mode::Reduced,
            seed: 1,
            report_path: "out/report.html".into(),
        };
        assert_eq!(command_line(&inv), "sdu report --set 'a=b c'");
        assert_eq!(
            config_origin(&inv),
            "embedded thesis unit (configs/thesis-unit.toml), overlaid by my unit.toml, with --set a=b c"
        );
    }
}
