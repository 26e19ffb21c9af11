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

The report is written whenever the configuration loads: a part that cannot be computed
(the comparison, the design tools, a scenario: an integration that fails, a model the
configuration cannot build) is shown as failed in its place, with the error.

Exit codes: 0 the report was written and every part computed (even when scenarios or checks
fail: the report shows it); 1 a part could not be computed (the report is still written,
showing the error) or the file could not be written; 2 bad input (arguments, configuration;
also a part that rejects the configuration — the report is still written).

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

    // Each part is kept with its error: the report shows a failed part in its place.
    bar.stage("comparison");
    let compared = compare_args::default_args().and_then(|d| compare_args::compute(&unit, &d));

    bar.stage("design");
    let design = sdu_design::DesignData::embedded()
        .map_err(Failure::run)
        .and_then(|data| {
            sdu_assessment::design::compute(
                &DesignRequest::all(),
                &cfg.design_inputs(),
                &unit,
                &data,
            )
            .map_err(design_failure)
        });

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
    let text = |f: &Failure| format!("{:#}", f.error);
    let frequency = sdu_assessment::frequency::compute(cfg.unit());
    let report = sdu_assessment::build(&Inputs {
        invocation: &invocation,
        config: &cfg,
        setup: &setup,
        compared: compared.as_ref().map_err(text),
        design: design.as_ref().map(Vec::as_slice).map_err(text),
        frequency: frequency.as_ref().map_err(String::clone),
        ran: &ran,
        totals: &totals,
    });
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
    let mut failed: Vec<Failure> = Vec::new();
    for (part, r) in [
        ("comparison", compared.err()),
        ("design tools", design.err()),
    ] {
        if let Some(f) = r {
            outln!("{part:<13}  ERROR  could not be computed: {:#}", f.error);
            failed.push(Failure {
                code: f.code,
                error: f.error.context(format!("{part} could not be computed")),
            });
        }
    }
    out!("{}", sil_run::totals_text(&ran, &totals));
    outln!("report written to {}", path.display());
    failed.extend(sil_run::run_errors(&ran));
    // Bad input (2) outranks a failed run (1): the configuration needs fixing first.
    let code = failed.iter().map(|f| f.code).max();
    match code {
        None => Ok(()),
        Some(code) => Err(Failure {
            code,
            error: anyhow::anyhow!(
                "{}",
                failed
                    .iter()
                    .map(|f| format!("{:#}", f.error))
                    .collect::<Vec<_>>()
                    .join("; ")
            ),
        }),
    }
}
