//! `sdu report`: the five-concept comparison (what `sdu compare` runs by default), the
//! design tools (what `sdu design all` computes) and every SIL scenario (`sdu sil
//! --scenario all`), in one self-contained HTML file (`sdu-report`: inline CSS and SVG, no
//! external resources). The content — claims, sections, figures, assumption lists — is
//! `sdu-assessment`'s; this command computes the parts, shows progress and writes the file.

use crate::args::design_failure;
use crate::output::ensure_dir;
use crate::sil_run::{self, Bar};
use crate::{Failure, GlobalOpts, compare_args, load_config};
use clap::Args;
use sdu_assessment::design::DesignRequest;
use sdu_assessment::{Inputs, Invocation};
use sdu_sil::campaign;
use sdu_sil::scenario::ScenarioName;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `sdu report`.
#[derive(Args, Debug)]
#[command(after_help = "\
Runs, in this order: the five-concept comparison (`sdu compare` with its defaults), the
design tools (`sdu design all`), every SIL scenario (`sdu sil --scenario all`), and writes
DIR/report.html — one self-contained file (inline CSS and SVG; no scripts, fonts or links).

Sections: summary, claims (the thesis objectives against what we measure), comparison,
design, scenarios (one subsection per scenario), assumptions, reproduce.

Exit codes: 0 the report was written (even when scenarios or checks fail: the report shows
it); 1 a scenario could not run (the report is still written, showing the error) or the
file could not be written; 2 bad input.

Examples:
  sdu report --out out
  sdu report --full --out out-full
  sdu report --set control.damping.law=passive --out out-passive
  scripts/check-report-html.sh out/report.html summary claims comparison design scenarios assumptions reproduce")]
pub struct ReportArgs {
    /// Output directory; the report is DIR/report.html.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Full-length SIL scenarios (default: the reduced form).
    #[arg(long)]
    pub full: bool,
    /// Seed of the SIL sensor noise.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub seed: u64,
}

/// Run `sdu report`.
pub fn run(g: &GlobalOpts, a: &ReportArgs) -> Result<(), Failure> {
    let cfg = load_config(g)?;
    let unit = *cfg.unit();
    let (setup, ratings) = sil_run::build_setup(&cfg, a.seed)?;
    let mode = sil_run::mode(a.full);
    ensure_dir(&a.out).map_err(Failure::run)?;
    let names = ScenarioName::ALL;
    let mut bar = Bar::new(&names, mode, true);

    bar.stage("comparison");
    let compared = compare_args::compute(&unit, &compare_args::default_args()?)?;

    bar.stage("design");
    let data = sdu_design::DesignData::embedded().map_err(Failure::run)?;
    let design =
        sdu_assessment::design::compute(&DesignRequest::all(), &cfg.design_inputs(), &unit, &data)
            .map_err(design_failure)?;

    let started = Instant::now();
    let ran = campaign::run_scenarios(&names, &setup, &ratings, mode, &mut bar);
    let totals = campaign::totals(&ran, started.elapsed().as_secs_f64());
    bar.clear();

    let path = a.out.join("report.html");
    let invocation = Invocation {
        args: std::env::args().skip(1).collect(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        config_file: g.config.clone(),
        set: g.set.clone(),
        mode,
        seed: a.seed,
        report_path: path.clone(),
    };
    let report = sdu_assessment::build(&Inputs {
        invocation: &invocation,
        config: &cfg,
        setup: &setup,
        compared: &compared,
        design: &design,
        ran: &ran,
        totals: &totals,
    })
    .map_err(Failure::run)?;
    sdu_report::write_html(&report, &path).map_err(Failure::run)?;

    for r in &ran {
        match &r.result {
            Ok(o) => outln!(
                "{:<13}  {}  {}/{} criteria hold",
                r.name.name(),
                if o.pass { "PASS" } else { "FAIL" },
                o.held(),
                o.criteria.len()
            ),
            Err(e) => outln!("{:<13}  ERROR  could not run: {e}", r.name.name()),
        }
    }
    out!("{}", sil_run::totals_text(&ran, &totals));
    outln!("report written to {}", path.display());
    match sil_run::run_errors(&ran) {
        Some(f) => Err(f),
        None => Ok(()),
    }
}
