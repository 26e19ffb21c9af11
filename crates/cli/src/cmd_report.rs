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
use sdu_assessment::{Inputs, Invocation, side_by_side};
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
    /// Also the unit this file overlays on the configuration (e.g.
    /// `configs/improved-unit.toml`): every part computed for both, a side-by-side section
    /// (every criterion, rating check and frequency index, and the keys that differ) after the
    /// summary, and the candidate's own report in DIR/candidate/report.html.
    #[arg(long, value_name = "FILE.toml")]
    pub compare: Option<PathBuf>,
}

/// One unit's computed parts (each kept with its error: the report shows a failed part in
/// its place).
struct Parts {
    setup: sdu_sil::SilSetup,
    compared: Result<sdu_sim::compare::Compared, Failure>,
    design: Result<Vec<sdu_design::Report>, Failure>,
    frequency: Result<sdu_assessment::frequency::Frequency, String>,
    ran: Vec<sdu_sil::campaign::Ran>,
    totals: sdu_sil::campaign::Totals,
}

impl Parts {
    /// The engineering report of these parts.
    fn report(&self, cfg: &sdu_config::Config, invocation: &Invocation) -> sdu_report::Report {
        let text = |f: &Failure| format!("{:#}", f.error);
        sdu_assessment::build(&Inputs {
            invocation,
            config: cfg,
            setup: &self.setup,
            compared: self.compared.as_ref().map_err(text),
            design: self.design.as_ref().map(Vec::as_slice).map_err(text),
            frequency: self.frequency.as_ref().map_err(String::clone),
            ran: &self.ran,
            totals: &self.totals,
        })
    }
}

/// Compute every part of the report for `cfg`; `bar` shows the progress (its stages named
/// after `who` when two units are computed).
fn compute(
    cfg: &sdu_config::Config,
    a: &ReportArgs,
    bar: &mut Bar,
    who: &str,
) -> Result<Parts, Failure> {
    let unit = *cfg.unit();
    let (setup, ratings) = sil_run::build_setup(cfg, a.seed)?;
    let mode = sil_run::mode(a.full);
    bar.stage(&format!("{who}comparison"));
    let compared = compare_args::default_args().and_then(|d| compare_args::compute(&unit, &d));

    bar.stage(&format!("{who}design"));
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
    let ran = campaign::run_scenarios(&ScenarioName::ALL, &setup, &ratings, mode, bar);
    let totals = campaign::totals(&ran, started.elapsed().as_secs_f64());
    let frequency = sdu_assessment::frequency::compute(cfg.unit());
    Ok(Parts {
        setup,
        compared,
        design,
        frequency,
        ran,
        totals,
    })
}

/// Print one unit's verdicts and totals (`who` before each line when two units ran), and
/// keep its parts' errors.
fn summarise(who: &str, p: Parts, failed: &mut Vec<Failure>) -> Result<(), Failure> {
    for r in &p.ran {
        match &r.result {
            Ok(o) => outln!(
                "{who}{:<13}  {}  {}/{} criteria hold",
                r.name.name(),
                if o.pass { "PASS" } else { "FAIL" },
                o.held(),
                o.criteria.len()
            ),
            Err(e) => outln!("{who}{:<13}  ERROR  could not run: {e}", r.name.name()),
        }
    }
    for (part, r) in [
        ("comparison", p.compared.err()),
        ("design tools", p.design.err()),
    ] {
        if let Some(f) = r {
            outln!(
                "{who}{part:<13}  ERROR  could not be computed: {:#}",
                f.error
            );
            failed.push(Failure {
                code: f.code,
                error: f
                    .error
                    .context(format!("{who}{part} could not be computed")),
            });
        }
    }
    out!("{who}{}", sil_run::totals_text(&p.ran, &p.totals));
    failed.extend(sil_run::run_errors(&p.ran));
    Ok(())
}

/// Run `sdu report`.
pub fn run(g: &GlobalOpts, a: &ReportArgs) -> Result<(), Failure> {
    crate::output::check_outputs(
        g,
        &[("--out", Some(&a.out), crate::output::OutKind::Dir)],
        &[],
    )?;
    let cfg = load_config(g)?;
    // The candidate of --compare: the base overlaid by the file (bad input before any work).
    let candidate_cfg = match &a.compare {
        Some(path) => {
            let mut c = cfg.clone();
            c.load_file(path).map_err(|e| {
                Failure::input(anyhow::anyhow!("--compare {}: {e}", path.display()))
            })?;
            Some(c)
        }
        None => None,
    };
    let mode = sil_run::mode(a.full);
    ensure_dir(&a.out).map_err(Failure::run)?;
    let names = ScenarioName::ALL;
    let mut bar = Bar::new(&names, mode, true);
    let base_name = if g.config.is_none() && g.set.is_empty() {
        "thesis unit".to_string()
    } else {
        "base unit".to_string()
    };
    let who = if candidate_cfg.is_some() {
        format!("{base_name}: ")
    } else {
        String::new()
    };
    let parts = compute(&cfg, a, &mut bar, &who)?;
    let candidate = match (&candidate_cfg, &a.compare) {
        (Some(c), Some(path)) => {
            let name = path.display().to_string();
            let parts = compute(c, a, &mut bar, &format!("{name}: "))?;
            Some((name, c, parts))
        }
        _ => None,
    };
    bar.clear();
    let Parts {
        design,
        frequency,
        ran,
        ..
    } = &parts;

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
    let mut report = parts.report(&cfg, &invocation);
    if let Some((name, c, p)) = &candidate {
        let (base_design_err, cand_design_err) = (
            design.as_ref().err().map(text),
            p.design.as_ref().err().map(text),
        );
        let side = sdu_assessment::side_by_side::section(
            &side_by_side::Unit {
                name: &base_name,
                config: &cfg,
                design: design
                    .as_ref()
                    .map(Vec::as_slice)
                    .map_err(|_| base_design_err.as_deref().unwrap_or_default()),
                frequency: frequency.as_ref().map_err(String::as_str),
                ran,
            },
            &side_by_side::Unit {
                name,
                config: c,
                design: p
                    .design
                    .as_ref()
                    .map(Vec::as_slice)
                    .map_err(|_| cand_design_err.as_deref().unwrap_or_default()),
                frequency: p.frequency.as_ref().map_err(String::as_str),
                ran: &p.ran,
            },
        );
        // After the summary: the comparison is what --compare was asked for.
        report.sections.insert(1.min(report.sections.len()), side);
        // The candidate's own report beside it, every section of it.
        let dir = a.out.join("candidate");
        ensure_dir(&dir).map_err(Failure::run)?;
        let candidate_report = p.report(
            c,
            &Invocation {
                report_path: dir.join("report.html"),
                ..invocation.clone()
            },
        );
        sdu_report::write_html(&candidate_report, &dir.join("report.html"))
            .map_err(Failure::run)?;
    }
    sdu_report::write_html(&report, &path).map_err(Failure::run)?;

    let mut failed: Vec<Failure> = Vec::new();
    let compared_to = candidate.is_some();
    summarise(if compared_to { &who } else { "" }, parts, &mut failed)?;
    if let Some((name, _, p)) = candidate {
        summarise(&format!("{name}: "), p, &mut failed)?;
    }
    outln!("report written to {}", path.display());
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
