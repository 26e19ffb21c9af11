//! `sdu design <calc>`: the sizing calculations of the thesis, reproduced (`--method
//! thesis`) or corrected (`--method physical`), and the rating checks.

use crate::args::design_failure;
use crate::{Failure, Format, GlobalOpts, load_config};
use anyhow::anyhow;
use clap::Args;
use sdu_assessment::design::DesignRequest;
use sdu_design::{Calc, DesignData, Method, Report, Status};
use std::path::PathBuf;

/// Which calculation(s).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Selection {
    /// One.
    One(Calc),
    /// Every calculation, one document.
    All,
}

fn parse_selection(s: &str) -> Result<Selection, String> {
    if s.trim().eq_ignore_ascii_case("all") {
        return Ok(Selection::All);
    }
    s.parse::<Calc>().map(Selection::One)
}

fn parse_method(s: &str) -> Result<Method, String> {
    s.parse()
}

/// Arguments of `sdu design`.
#[derive(Args, Debug)]
#[command(after_help = "\
Calculations:
  drive      four motion states: wheel rpm, torque, shaft loads, slip (Tables 5.2-5.5, App. I)
  gearbox    motor speed and torque per standard ratio (Table 5.6, eq. 5.1-5.3)
  pairing    motor-gearbox pairing (Tables 7.3-7.5; motor list: --motors)
  cv-joint   CV joint shaft lengths (Table 5.7, App. J)
  hydraulic  hydraulic coupling (Table 5.8, App. K)
  bearings   wheel-shaft bearing reactions (Table 7.2, App. P)
  stepper    orifice-plunger stepper torque (App. M)
  divider    stroke-pot voltage divider (eq. 7.3/7.4)
  merit      order-of-merit tables (Tables 6.1-6.4; weights and scores: --merit)
  orifice    orifice diameter and plunger range for a damping-ratio band
  checks     component ratings against the demands, PASS/FAIL with margin
  all        every calculation, one document

Exit codes: 0 success; 1 `checks` (alone or in `all`) found a FAIL; 2 bad input.

Data files (TOML, embedded by default; copy from configs/design/ and edit):
  --motors FILE       standard gearbox ratios and candidate motors (Tables 5.6, 7.4)
  --motor-table FILE  the drive motor's load-test table (App. Q, Tables Q.1/Q.2)
  --merit FILE        order-of-merit weights and scores (Tables 6.1-6.4)

Examples:
  sdu design drive --method thesis            Tables 5.2-5.5 as published
  sdu design drive                            idle wheels rolling, load transfer, slip
  sdu design checks --format markdown         the ratings the thesis never checked
  sdu design drive --set vehicle.mass_kg=2000 --set vehicle.max_speed_m_s=1.0
  sdu design all --format json > design.json")]
pub struct DesignArgs {
    /// Calculation (see the list below), or `all`.
    #[arg(value_parser = parse_selection, value_name = "CALC")]
    pub calc: Selection,
    /// `physical` (default: corrected physics) or `thesis` (the published method).
    #[arg(long, value_parser = parse_method, default_value = Method::default().name())]
    pub method: Method,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Motor list and standard ratios (TOML; default: the embedded configs/design/motors.toml).
    #[arg(long, value_name = "FILE")]
    pub motors: Option<PathBuf>,
    /// Drive motor load-test table (TOML; default: configs/design/hpm3000b.toml).
    #[arg(long, value_name = "FILE")]
    pub motor_table: Option<PathBuf>,
    /// Order-of-merit tables (TOML; default: configs/design/merit.toml).
    #[arg(long, value_name = "FILE")]
    pub merit: Option<PathBuf>,
    /// Physical `checks`/`stepper`: do not run the oleo bump simulation for the strut's peak
    /// gas pressure (the static pressure is used instead).
    #[arg(long)]
    pub no_simulation: bool,
}

fn read(path: &std::path::Path) -> Result<String, Failure> {
    sdu_files::read_text(path, sdu_files::MAX_TEXT_BYTES, "a design data file")
        .map_err(|e| Failure::input(anyhow!("cannot read {e}")))
}

/// Load the tabular data (embedded, or the files given).
pub fn load_data(a: &DesignArgs) -> Result<DesignData, Failure> {
    let mut d = DesignData::embedded().map_err(Failure::run)?;
    if let Some(p) = &a.motors {
        d.motors = sdu_design::data::parse_motors(&p.display().to_string(), &read(p)?)
            .map_err(Failure::input)?;
    }
    if let Some(p) = &a.motor_table {
        d.motor_table = sdu_design::data::parse_motor_table(&p.display().to_string(), &read(p)?)
            .map_err(Failure::input)?;
    }
    if let Some(p) = &a.merit {
        d.merit = sdu_design::data::parse_merit(&p.display().to_string(), &read(p)?)
            .map_err(Failure::input)?;
    }
    Ok(d)
}

/// Run `sdu design`.
pub fn run(g: &GlobalOpts, a: &DesignArgs) -> Result<(), Failure> {
    let cfg = load_config(g)?;
    let request = DesignRequest {
        calcs: match a.calc {
            Selection::One(c) => vec![c],
            Selection::All => Calc::ALL.to_vec(),
        },
        method: a.method,
        simulate_bump: !a.no_simulation,
    };
    let reports =
        sdu_assessment::design::compute(&request, &cfg.design_inputs(), cfg.unit(), &load_data(a)?)
            .map_err(design_failure)?;
    let out = match a.format {
        Format::Json => {
            let v = if a.calc == Selection::All {
                serde_json::json!({
                    "calc": "all",
                    "method": a.method.name(),
                    "reports": reports,
                })
            } else {
                serde_json::to_value(&reports[0]).map_err(Failure::run)?
            };
            format!(
                "{}\n",
                serde_json::to_string_pretty(&v).map_err(Failure::run)?
            )
        }
        Format::Text => reports.iter().map(text).collect::<Vec<_>>().join("\n"),
        Format::Markdown => reports.iter().map(markdown).collect::<Vec<_>>().join("\n"),
    };
    out!("{out}");
    let failed: Vec<&str> = sdu_design::rating_checks(&reports)
        .filter(|c| c.status == Status::Fail)
        .map(|c| c.key.as_str())
        .collect();
    let unchecked: Vec<&str> = sdu_design::rating_checks(&reports)
        .filter(|c| c.status == Status::NotCheckable)
        .map(|c| c.key.as_str())
        .collect();
    if !failed.is_empty() || !unchecked.is_empty() {
        let mut parts = Vec::new();
        if !failed.is_empty() {
            parts.push(format!(
                "{} rating check(s) failed: {}",
                failed.len(),
                failed.join(", ")
            ));
        }
        if !unchecked.is_empty() {
            parts.push(format!(
                "{} could not be checked: {}",
                unchecked.len(),
                unchecked.join(", ")
            ));
        }
        return Err(Failure::run(anyhow!("{}", parts.join("; "))));
    }
    Ok(())
}

/// Text rendering of one report.
pub fn text(r: &Report) -> String {
    let mut s = format!("{} — {} [method: {}]\n", r.calc, r.title, r.method.name());
    let kw = r.rows.iter().map(|x| x.key.len()).max().unwrap_or(3).max(3);
    s.push_str(&format!(
        "  {:<kw$}  {:>14}  {:<6}  {:>12}  ref\n",
        "key", "value", "unit", "thesis"
    ));
    for row in &r.rows {
        let th = row
            .thesis
            .as_ref()
            .map_or(String::new(), |t| t.rounded(row.digits));
        s.push_str(&format!(
            "  {:<kw$}  {:>14}  {:<6}  {:>12}  {}{}\n",
            row.key,
            row.value.rounded(row.digits),
            row.unit,
            th,
            row.reference,
            row.note
                .as_ref()
                .map_or(String::new(), |n| format!("  ({n})"))
        ));
    }
    if !r.checks.is_empty() {
        s.push_str("  checks:\n");
        for c in &r.checks {
            s.push_str(&format!(
                "    {}  {}: demand {} {u}, capacity {} {u}, margin {}  [{}: {}]{}\n      case {}\n",
                c.status.name(),
                c.key,
                c.demand_text(),
                c.capacity_text(),
                c.margin_text(),
                c.source_kind.label(),
                c.reference,
                c.note.as_ref().map_or(String::new(), |n| format!(" ({n})")),
                c.basis_text(),
                u = c.unit,
            ));
        }
    }
    for n in &r.notes {
        s.push_str(&format!("  note: {n}\n"));
    }
    s
}

fn md(s: &str) -> String {
    s.replace('|', "\\|")
}

/// Markdown rendering of one report.
pub fn markdown(r: &Report) -> String {
    let mut s = format!(
        "## `{}` — {} (method: {})\n\n| key | quantity | value | unit | thesis | ref |\n|---|---|---:|---|---:|---|\n",
        r.calc,
        md(&r.title),
        r.method.name()
    );
    for row in &r.rows {
        let th = row
            .thesis
            .as_ref()
            .map_or(String::new(), |t| t.rounded(row.digits));
        let label = row.label_text();
        s.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} |\n",
            row.key,
            md(&label),
            md(&row.value.rounded(row.digits)),
            md(&row.unit),
            md(&th),
            md(&row.reference)
        ));
    }
    if !r.checks.is_empty() {
        s.push_str("\n| check | | case; basis | demand | capacity | unit | margin | capacity set by | ref |\n|---|---|---|---:|---:|---|---:|---|---|\n");
        for c in &r.checks {
            let label = c.label_text();
            s.push_str(&format!(
                "| **{}** `{}` | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                c.status.name(),
                c.key,
                md(&label),
                md(&c.basis_text()),
                c.demand_text(),
                c.capacity_text(),
                md(&c.unit),
                c.margin_text(),
                c.source_kind.label(),
                md(&c.reference)
            ));
        }
    }
    if !r.notes.is_empty() {
        s.push('\n');
        for n in &r.notes {
            s.push_str(&format!("- {}\n", md(n)));
        }
    }
    s
}
