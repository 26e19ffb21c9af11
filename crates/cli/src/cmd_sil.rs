//! `sdu sil`: the named software-in-the-loop scenarios (SPEC §5, the thesis objectives of
//! §2.4) — the controller (`sdu-control`, at its own rates) against the full-vehicle twin
//! through the hardware models of `sdu-sil` — with their pass criteria, measured figures,
//! CSV traces and plots.

use crate::args::{ScenarioChoice, scenario_list, scenario_or_all_parser};
use crate::output::{ensure_dir, write_atomic};
use crate::owned::{self, MANIFEST, Owned};
use crate::sil_run::{
    Bar, build_setup, file_stem, mode, run_errors, scenario_dir, timing_text, totals_text,
};
use crate::{Failure, GlobalOpts, load_config};
use anyhow::{Context, anyhow};
use clap::{Args, ValueEnum};
use sdu_assessment::figures::sil_run_figure;
use sdu_sil::campaign::{Ran, Totals, run_scenarios, totals};
use sdu_sil::scenario::{Mode, ScenarioName, ScenarioOutcome, num};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Output format of `sdu sil` on stdout.
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum SilFormat {
    /// Human-readable: per scenario a criteria table, metrics and notes.
    Text,
    /// One JSON object: `{"scenarios": [...], "pass", "simulated_s", "wall_s", ...}`.
    Json,
}

fn scenario_help() -> String {
    let mut s = String::from("Scenarios:\n");
    let w = ScenarioName::ALL
        .iter()
        .map(|n| n.name().len())
        .max()
        .unwrap_or(0);
    for n in ScenarioName::ALL {
        s.push_str(&format!("  {:<w$}  {}\n", n.name(), n.summary()));
    }
    s.push_str(&format!("  {:<w$}  every scenario, in this order\n", "all"));
    s.push_str(
        "\nOutput (--out DIR): DIR/<scenario>/<run>.csv (trace, units in the column names),
DIR/<scenario>/<run>.svg (stacked plots), DIR/<scenario>/summary.json (the outcome).
sdu sil writes only files it owns: it lists them in DIR/<scenario>/sdu-written.txt, and
replaces or removes (an earlier, longer run's) only the files listed there. A scenario
directory that holds anything else (your notes, a file of an older sdu) is refused before
any scenario runs (exit 2, naming the file): move it away or choose another --out.

Exit codes: 0 every scenario passed; 1 a scenario failed a criterion or could not run (the
others are still run and written); 2 bad input (also a scenario directory holding files
sdu sil did not write).

Examples:
  sdu sil --scenario twist --out out/sil
  sdu sil --scenario all --full --out out/sil-full
  sdu sil --scenario bump --format json --out out/sil --set control.damping.law=passive",
    );
    s
}

/// Arguments of `sdu sil`.
#[derive(Args, Debug)]
#[command(after_help = scenario_help())]
pub struct SilArgs {
    /// Scenario (see the list below), a comma-separated list of them (run in that order), or
    /// `all`.
    #[arg(long, value_name = "NAME[,NAME...]|all", value_delimiter = ',', value_parser = scenario_or_all_parser(), ignore_case = true)]
    pub scenario: Vec<ScenarioChoice>,
    /// Output directory (required): traces, plots and summaries per scenario.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Format of the results on stdout.
    #[arg(long, value_enum, default_value_t = SilFormat::Text)]
    pub format: SilFormat,
    /// Run the full-length scenarios (default: the reduced form — shorter runs, the same criteria).
    #[arg(long)]
    pub full: bool,
    /// Seed of the sensor noise and the per-unit pot errors (a run is deterministic for a seed).
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub seed: u64,
    /// Record every tick of every run (the controller's inputs, command, outputs) to
    /// DIR/\<scenario\>/run-\<k\>.mcap; `sdu replay FILE` replays one.
    #[arg(long)]
    pub record: bool,
}

/// The valid names, for messages.
pub fn valid_names() -> String {
    let mut v: Vec<&str> = ScenarioName::ALL.iter().map(|n| n.name()).collect();
    v.push("all");
    v.join(", ")
}

/// The scenarios `--scenario` names (clap read the names); without one, or with one named
/// twice, bad input.
pub fn select(choice: &[ScenarioChoice]) -> Result<Vec<ScenarioName>, Failure> {
    if choice.is_empty() {
        return Err(Failure::input(anyhow!(
            "--scenario NAME|all is required; scenarios: {}",
            valid_names()
        )));
    }
    scenario_list("--scenario", choice).map_err(|e| Failure::input(anyhow!(e)))
}

fn verdict(pass: bool) -> &'static str {
    if pass { "PASS" } else { "FAIL" }
}

/// Text rendering of one outcome.
pub fn outcome_text(o: &ScenarioOutcome, summary: &str) -> String {
    let held = o.held();
    let failures = o.failures_text();
    let mut s = format!(
        "== {} ({}): {} — {held}/{} criteria hold{}\n   {summary}\n",
        o.scenario,
        o.mode,
        verdict(o.pass),
        o.criteria.len(),
        if failures.is_empty() {
            String::new()
        } else {
            format!(" ({failures})")
        }
    );
    let rows: Vec<[String; 6]> = o
        .criteria
        .iter()
        .map(|c| {
            [
                c.name.clone(),
                num(c.value),
                c.bound_text(),
                c.unit.clone(),
                verdict(c.pass).to_string(),
                c.source_kind.label().to_string(),
            ]
        })
        .collect();
    let heads = [
        "criterion",
        "value",
        "bound",
        "unit",
        "verdict",
        "bound set by",
    ];
    let w: Vec<usize> = (0..6)
        .map(|i| {
            rows.iter()
                .map(|r| r[i].chars().count())
                .max()
                .unwrap_or(0)
                .max(heads[i].chars().count())
        })
        .collect();
    let line = |v: [&str; 6]| -> String {
        format!(
            "  {:<w0$}  {:>w1$}  {:<w2$}  {:<w3$}  {:<w4$}  {}\n",
            v[0],
            v[1],
            v[2],
            v[3],
            v[4],
            v[5],
            w0 = w[0],
            w1 = w[1],
            w2 = w[2],
            w3 = w[3],
            w4 = w[4]
        )
    };
    s.push_str(&line(heads));
    for (r, c) in rows.iter().zip(&o.criteria) {
        s.push_str(&line([&r[0], &r[1], &r[2], &r[3], &r[4], &r[5]]));
        if !c.pass && !c.why.is_empty() {
            s.push_str(&format!("      why: {}\n", c.why));
        }
    }
    if !o.metrics.is_empty() {
        s.push_str("  metrics:\n");
        let kw = o.metrics.keys().map(String::len).max().unwrap_or(0);
        for (k, v) in &o.metrics {
            s.push_str(&format!("    {k:<kw$}  {}\n", num(*v)));
        }
    }
    if !o.notes.is_empty() {
        s.push_str("  notes:\n");
        for n in &o.notes {
            s.push_str(&format!("    - {n}\n"));
        }
    }
    s.push_str(&format!(
        "  {}\n",
        timing_text(o.simulated_s, o.wall_s, o.real_time_factor)
    ));
    s
}

/// The JSON document of `sdu sil --format json`.
pub fn json_doc(ran: &[Ran], t: &Totals, mode: Mode, seed: u64) -> serde_json::Value {
    let scenarios: Vec<&ScenarioOutcome> =
        ran.iter().filter_map(|r| r.result.as_ref().ok()).collect();
    let errors: Vec<serde_json::Value> = ran
        .iter()
        .filter_map(|r| {
            r.result
                .as_ref()
                .err()
                .map(|e| serde_json::json!({"scenario": r.name.name(), "error": e.to_string()}))
        })
        .collect();
    serde_json::json!({
        "mode": mode.name(),
        "seed": seed,
        "scenarios": scenarios,
        "errors": errors,
        "pass": t.pass,
        "simulated_s": t.simulated_s,
        "wall_s": t.wall_s,
        "real_time_factor": t.real_time_factor,
    })
}

/// Refuse (exit 2), before anything runs, a scenario directory that holds files `sdu sil`
/// did not write ([`owned::foreign`]), naming them.
fn check_owned(dir: &Path, names: &[ScenarioName]) -> Result<(), Failure> {
    for n in names {
        let sub = scenario_dir(dir, n.name());
        let foreign = owned::foreign(&sub).map_err(Failure::run)?;
        if let Some(first) = foreign.first() {
            let more = match foreign.len() {
                1 => String::new(),
                k => format!(" (and {} more)", k - 1),
            };
            return Err(Failure::input(anyhow!(
                "--out {}: {}{more} was not written by sdu sil (it is not listed in {}); sdu \
                 sil writes only its own files there: move it away or choose another --out",
                dir.display(),
                first.display(),
                sub.join(MANIFEST).display()
            )));
        }
    }
    Ok(())
}

/// Write one outcome into `dir/<scenario>/`: `<run>.csv`, `<run>.svg`, `summary.json`;
/// `recorded` are the names of the recordings this run made there. Files of an earlier
/// run there that this run did not write again are removed — only files listed in the
/// directory's manifest ([`owned`]): a user's file is never touched.
pub fn write_outcome(dir: &Path, o: &ScenarioOutcome, recorded: &[String]) -> anyhow::Result<()> {
    let sub = scenario_dir(dir, &o.scenario);
    /// What goes in a file.
    enum Body<'a> {
        Trace(&'a sdu_sil::record::Trace),
        Svg(String),
    }
    // Every file's name and content, first.
    let mut files: Vec<(String, Body<'_>)> = Vec::new();
    for r in &o.runs {
        let stem = file_stem(&r.name);
        files.push((format!("{stem}.csv"), Body::Trace(&r.trace)));
        if let Some(svg) = sil_run_figure(&o.scenario, r, None)? {
            files.push((format!("{stem}.svg"), Body::Svg(svg)));
        }
    }
    let mut owned = Owned::open(&sub)?;
    owned.claim(
        files
            .iter()
            .map(|(n, _)| n.as_str())
            .chain(std::iter::once("summary.json")),
    )?;
    let mut written: BTreeSet<String> = recorded.iter().cloned().collect();
    for (name, body) in &files {
        let path = sub.join(name);
        match body {
            Body::Trace(trace) => trace
                .write_csv(&path)
                .with_context(|| format!("cannot write {}", path.display()))?,
            Body::Svg(svg) => write_atomic(&path, svg.as_bytes())?,
        }
        written.insert(name.clone());
    }
    let json = serde_json::to_string_pretty(o)?;
    write_atomic(&sub.join("summary.json"), format!("{json}\n").as_bytes())?;
    written.insert("summary.json".into());
    owned.finish(&written)
}

/// Run `sdu sil`.
pub fn run(g: &GlobalOpts, a: &SilArgs) -> Result<(), Failure> {
    let cfg = load_config(g)?;
    let (setup, ratings) = build_setup(&cfg, a.seed)?;
    let names = select(&a.scenario)?;
    let Some(dir) = a.out.as_ref() else {
        return Err(Failure::input(anyhow!(
            "--out DIR is required (traces, plots and summaries are written there)"
        )));
    };
    crate::output::check_outputs(g, &[("--out", Some(dir), crate::output::OutKind::Dir)], &[])?;
    ensure_dir(dir).map_err(Failure::run)?;
    check_owned(dir, &names)?;
    let mode = mode(a.full);
    let mut bar = Bar::new(&names, mode, a.format == SilFormat::Text);
    let mut rec = crate::sil_run::Recording::new(&mut bar, dir, cfg.to_toml(false));
    let mut wall_s = 0.0;
    let mut ran = Vec::with_capacity(names.len());
    let mut write_error = None;
    for &name in &names {
        let started = Instant::now();
        let mut one = if a.record {
            run_scenarios(&[name], &setup, &ratings, mode, &mut rec)
        } else {
            run_scenarios(&[name], &setup, &ratings, mode, &mut *rec.inner)
        };
        wall_s += started.elapsed().as_secs_f64();
        let sub = scenario_dir(dir, name.name());
        let recorded: Vec<String> = rec
            .files
            .iter()
            .filter(|p| p.parent() == Some(sub.as_path()))
            .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
            .collect();
        if let Some(Ran { result: Ok(o), .. }) = one.first()
            && let Err(e) = write_outcome(dir, o, &recorded)
            && write_error.is_none()
        {
            write_error = Some(e);
        }
        ran.append(&mut one);
    }
    let (record_error, recorded) = (rec.error.take(), std::mem::take(&mut rec.files));
    bar.clear();
    let t = totals(&ran, wall_s);
    match a.format {
        SilFormat::Json => {
            let doc = json_doc(&ran, &t, mode, a.seed);
            let text = serde_json::to_string_pretty(&doc).map_err(Failure::run)?;
            outln!("{text}");
        }
        SilFormat::Text => {
            for r in &ran {
                match &r.result {
                    Ok(o) => out!("{}", outcome_text(o, r.name.summary())),
                    Err(e) => outln!(
                        "== {} ({}): ERROR — could not run: {e}",
                        r.name.name(),
                        mode.name()
                    ),
                }
                outln!();
            }
            out!("{}", totals_text(&ran, &t));
            outln!("written to {}", dir.display());
            if !recorded.is_empty() {
                outln!("recorded {} run(s) (MCAP; sdu replay FILE)", recorded.len());
            }
        }
    }
    if let Some(e) = write_error {
        return Err(Failure::run(e));
    }
    if let Some(e) = record_error {
        return Err(Failure::run(e));
    }
    if let Some(f) = run_errors(&ran) {
        return Err(f);
    }
    if !t.pass {
        let failed: Vec<&str> = ran
            .iter()
            .filter(|r| r.result.as_ref().is_ok_and(|o| !o.pass))
            .map(|r| r.name.name())
            .collect();
        return Err(Failure::run(anyhow!(
            "{} scenario(s) failed: {}",
            failed.len(),
            failed.join(", ")
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use sdu_sil::SilError;

    #[test]
    fn a_scenario_that_cannot_run_is_a_run_failure_named_in_every_output() {
        let ran = vec![Ran {
            name: ScenarioName::Faults,
            result: Err(SilError::Setup("WIP".into())),
        }];
        let t = totals(&ran, 0.5);
        let f = run_errors(&ran).expect("an error");
        assert_eq!(f.code, 1);
        assert_eq!(
            f.error.to_string(),
            "scenario faults could not run: setup: WIP"
        );
        let j = json_doc(&ran, &t, Mode::Reduced, 7);
        assert_eq!(j["scenarios"].as_array().map(Vec::len), Some(0));
        assert_eq!(j["errors"][0]["scenario"], "faults");
        assert_eq!(j["errors"][0]["error"], "setup: WIP");
        assert_eq!(j["pass"], false);
        assert_eq!(j["seed"], 7);
        assert!(totals_text(&ran, &t).contains("0 PASS, 0 FAIL, 1 could not run"));
        assert!(run_errors(&[]).is_none());
    }

    /// `sdu sil`'s arguments as clap reads them.
    fn parse(args: &[&str]) -> Result<SilArgs, clap::Error> {
        use clap::{Args, FromArgMatches};
        let cmd = SilArgs::augment_args(clap::Command::new("sil"));
        let m = cmd.try_get_matches_from(std::iter::once("sil").chain(args.iter().copied()))?;
        SilArgs::from_arg_matches(&m)
    }

    #[test]
    fn scenario_names_parse_and_list() {
        let chosen = |args: &[&str]| parse(args).ok().and_then(|a| select(&a.scenario).ok());
        assert_eq!(
            chosen(&["--scenario", "Twist"]),
            Some(vec![ScenarioName::Twist]),
            "case-insensitive"
        );
        assert_eq!(
            chosen(&["--scenario", "all"]),
            Some(ScenarioName::ALL.to_vec())
        );
        for n in ScenarioName::ALL {
            assert_eq!(chosen(&["--scenario", n.name()]), Some(vec![n]));
        }
        let e = parse(&["--scenario", "nope"]).expect_err("rejected");
        assert_eq!(e.kind(), clap::error::ErrorKind::InvalidValue);
        let text = e.to_string();
        for n in valid_names().split(", ") {
            assert!(text.contains(n), "{n} not listed in {text}");
        }
        assert_eq!(select(&[]).err().map(|e| e.code), Some(2));
        assert_eq!(
            chosen(&["--scenario", "factory-floor,bump"]),
            Some(vec![ScenarioName::FactoryFloor, ScenarioName::Bump]),
            "a list runs in the order given"
        );
        for twice in ["bump,Bump", "all,bump", "bump,all"] {
            let a = parse(&["--scenario", twice]).expect("clap reads the list");
            let e = select(&a.scenario).expect_err(twice);
            assert_eq!(e.code, 2, "{twice}");
        }
    }
}
