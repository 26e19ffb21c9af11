//! `sdu identify`: fit strut parameters to a bench record (`sdu-identify`): fitted values,
//! standard errors, correlations, residual RMS per channel, the identifiability verdict;
//! `--write-config` writes the fitted keys as an overlay `--config` accepts; `--out DIR` the
//! measured and fitted traces as SVG. Exit 0 identified, 1 not identifiable or not converged
//! (a result: the report is printed), 2 bad input.

use crate::args::{parse_concept, parse_form, parse_key};
use crate::output::{OutKind, check_outputs, ensure_dir, table, write_atomic};
use crate::{Failure, Format, GlobalOpts, load_config};
use anyhow::anyhow;
use clap::Args;
use sdu_config::keys::KeyInfo;
use sdu_identify::data::{BenchData, ColumnMap, ColumnMapping};
use sdu_identify::fit::{DEFAULT_WINDOW, FitReport};
use sdu_identify::{FitError, FitSpec};
use std::path::PathBuf;

/// Largest bench CSV read \[bytes\] (assumed: 512 MiB, ~10⁷ rows of four columns).
const MAX_DATA_BYTES: u64 = 512 << 20;

#[derive(Args, Debug)]
#[command(
    after_help = "Method: Levenberg-Marquardt on the force (and gas pressure) \
residuals, each channel weighted by its own residual RMS; bounds from each key's declared \
range through a logistic map; the start is the configuration (--config, --set). Standard \
errors from sigma^2 (J^T J)^-1. A set with a parameter of no effect, a singular J^T J or a \
pair with |correlation| > 0.99 is reported as not identifiable (exit 1). docs/identify.md.

Example:
  sdu identify --data bench.csv --model oleo \\
      --fit strut.oleo.discharge_coefficient,strut.oleo.seal_friction_n,strut.oleo.polytropic_exponent \\
      --write-config fitted.toml --out out/identify"
)]
pub struct IdentifyArgs {
    /// The bench record (CSV: time_s, stroke_m, force_n, optional gas_pressure_gauge_pa).
    #[arg(long, value_name = "FILE.csv")]
    pub data: PathBuf,
    /// Strut concept.
    #[arg(long, alias = "concept", default_value = "oleo", value_parser = parse_concept())]
    pub model: sdu_sim::Concept,
    /// Model form.
    #[arg(long, default_value = "physical", value_parser = parse_form())]
    pub form: sdu_sim::Form,
    /// Keys to fit, comma-separated: real-valued `strut.<model>.*` keys.
    // Two stages: clap reads keys of the schema; which of them this --model's fit can take
    // (its `strut.<model>.*` real keys) is `sdu_identify::fit`'s to say.
    #[arg(long, value_delimiter = ',', required = true, value_name = "KEY", value_parser = parse_key)]
    pub fit: Vec<&'static KeyInfo>,
    /// The file's column for a canonical one, e.g. `force_n=F_meas` (repeatable).
    #[arg(long, value_name = "COLUMN=HEADER", value_parser = parse_column)]
    pub column: Vec<ColumnMapping>,
    /// Window of the stroke's local polynomial fit for rate and acceleration [samples, odd].
    #[arg(long, default_value_t = DEFAULT_WINDOW)]
    pub window: usize,
    /// Write the fitted keys as a TOML overlay (`--config FILE` accepts it).
    #[arg(long, value_name = "FILE.toml")]
    pub write_config: Option<PathBuf>,
    /// Write `identify.svg` (measured vs fitted force and pressure over time) and `identify.json` here.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Output format of stdout.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

/// A `--column` mapping; the error says why (clap names the option and the value).
fn parse_column(s: &str) -> Result<ColumnMapping, String> {
    s.parse::<ColumnMapping>().map_err(|e| match e {
        sdu_identify::DataError::BadMapping { why, .. } => why,
        other => other.to_string(),
    })
}

fn fit_failure(e: FitError, data: &str) -> Failure {
    match e {
        FitError::Travel(_) => Failure::input(anyhow!("--data {data}: {e}")),
        e if crate::args::from_model_values(&e) => Failure::input(e),
        FitError::Evaluation { .. } | FitError::Twin(_) => Failure::run(e),
        FitError::Window { .. } => Failure::input(anyhow!("--window: {e}")),
        FitError::TooFewSamples { .. } | FitError::Config(_) => Failure::input(e),
        _ => Failure::input(anyhow!("--fit: {e}")),
    }
}

pub fn run(g: &GlobalOpts, a: &IdentifyArgs) -> Result<(), Failure> {
    let cfg = load_config(g)?;
    let (concept, form) = (a.model, a.form);
    let map = ColumnMap::new(&a.column).map_err(|e| Failure::input(anyhow!("--column: {e}")))?;
    check_outputs(
        g,
        &[
            ("--write-config", a.write_config.as_deref(), OutKind::File),
            ("--out", a.out.as_deref(), OutKind::Dir),
        ],
        &[("--data", Some(&a.data))],
    )?;
    let name = a.data.display().to_string();
    let text = sdu_files::read_text(&a.data, MAX_DATA_BYTES, "a bench CSV")
        .map_err(|e| Failure::input(anyhow!("--data {e}")))?;
    let data = BenchData::parse_csv(&name, &text, &map).map_err(Failure::input)?;
    let spec = FitSpec {
        concept,
        form,
        keys: a.fit.iter().map(|k| k.key.clone()).collect(),
        window: a.window,
    };
    let r = sdu_identify::fit(&cfg, &data, &spec).map_err(|e| fit_failure(e, &name))?;
    let doc = json(&r, &name);
    match a.format {
        Format::Json => outln!(
            "{}",
            serde_json::to_string_pretty(&doc).map_err(Failure::run)?
        ),
        Format::Text | Format::Markdown => render(&r, a.format == Format::Markdown, &name)?,
    }
    if let Some(dir) = &a.out {
        ensure_dir(dir).map_err(Failure::run)?;
        let svg = figure(&r).map_err(Failure::run)?;
        write_atomic(&dir.join("identify.svg"), svg.as_bytes()).map_err(Failure::run)?;
        let j = serde_json::to_string_pretty(&doc).map_err(Failure::run)?;
        write_atomic(&dir.join("identify.json"), j.as_bytes()).map_err(Failure::run)?;
    }
    let ok = r.identifiability.identifiable && r.identifiability.at_bound.is_empty() && r.converged;
    if let Some(p) = &a.write_config {
        if !ok {
            return Err(Failure::run(anyhow!(
                "--write-config {}: not written: {}",
                p.display(),
                verdict(&r)
            )));
        }
        let header = format!(
            "sdu identify --data {name} --model {} --form {}: fitted values (docs/identify.md)",
            concept.name(),
            form.name()
        );
        write_atomic(p, sdu_identify::overlay_toml(&r, &header).as_bytes())
            .map_err(Failure::run)?;
    }
    if !ok {
        return Err(Failure::run(anyhow!("{}", verdict(&r))));
    }
    Ok(())
}

fn verdict(r: &FitReport) -> String {
    if !r.identifiability.identifiable {
        format!(
            "not identifiable from this record: {}",
            r.identifiability.named().join(", ")
        )
    } else if !r.identifiability.at_bound.is_empty() {
        format!(
            "not identified: on a bound of the declared range: {}",
            r.identifiability.at_bound.join(", ")
        )
    } else if !r.converged {
        format!("the fit did not converge: {}", r.termination)
    } else {
        "identified".into()
    }
}

fn json(r: &FitReport, data: &str) -> serde_json::Value {
    let id = &r.identifiability;
    serde_json::json!({
        "data": data,
        "concept": r.concept,
        "form": r.form,
        "identifiable": id.identifiable,
        "not_identifiable": id.named(),
        "no_effect": id.no_effect,
        "at_bound": id.at_bound,
        "singular": id.singular,
        "correlated": id.correlated.iter().map(|(a, b, c)| serde_json::json!({"a": a, "b": b, "correlation": c})).collect::<Vec<_>>(),
        "reciprocal_condition": id.reciprocal_condition,
        "parameters": r.parameters,
        "correlation": r.correlation,
        "channels": r.channels,
        "iterations": r.iterations,
        "evaluations": r.evaluations,
        "termination": r.termination,
        "converged": r.converged,
        "residuals": r.residuals,
        "sigma2": r.sigma2,
        "window_samples": r.window,
        "notes": r.notes,
    })
}

fn render(r: &FitReport, md: bool, data: &str) -> Result<(), Failure> {
    let h = |s: &str| if md { format!("## {s}") } else { s.to_string() };
    outln!(
        "{}",
        h(&format!(
            "identify {} {} from {data}",
            r.concept.name(),
            r.form.name()
        ))
    );
    outln!();
    let head = [
        "key",
        "start",
        "fitted",
        "std error",
        "rel. std error",
        "unit",
        "range",
    ];
    let rows: Vec<Vec<String>> = r
        .parameters
        .iter()
        .map(|p| {
            vec![
                p.key.clone(),
                format!("{:.6e}", p.start),
                format!("{:.6e}", p.value),
                p.std_error.map_or("-".into(), |s| format!("{s:.3e}")),
                p.std_error.map_or("-".into(), |s| {
                    format!("{:.3} %", 100.0 * s / p.value.abs())
                }),
                p.unit.to_string(),
                format!(
                    "{} .. {}{}",
                    sdu_params::Num(p.lower),
                    sdu_params::Num(p.upper),
                    if p.at_bound { " (AT BOUND)" } else { "" }
                ),
            ]
        })
        .collect();
    outln!("{}", table(md, &head, &rows));
    if let Some(c) = &r.correlation {
        outln!(
            "{}",
            if md {
                "### correlation"
            } else {
                "correlation:"
            }
        );
        let mut head = vec![String::new()];
        head.extend((1..=c.len()).map(|i| format!("[{i}]")));
        let head_ref: Vec<&str> = head.iter().map(String::as_str).collect();
        let rows: Vec<Vec<String>> = c
            .iter()
            .enumerate()
            .map(|(i, row)| {
                let mut v = vec![format!("[{}] {}", i + 1, r.parameters[i].key)];
                v.extend(row.iter().map(|x| format!("{x:+.3}")));
                v
            })
            .collect();
        outln!("{}", table(md, &head_ref, &rows));
    }
    outln!("{}", if md { "### residuals" } else { "residuals:" });
    let head = ["channel", "samples", "RMS at start", "RMS fitted", "unit"];
    let rows: Vec<Vec<String>> = r
        .channels
        .iter()
        .map(|c| {
            vec![
                c.name.to_string(),
                c.samples.to_string(),
                format!("{:.4e}", c.rms_start),
                format!("{:.4e}", c.rms_fit),
                c.unit.to_string(),
            ]
        })
        .collect();
    outln!("{}", table(md, &head, &rows));
    outln!(
        "{} iterations, {} evaluations; {}; sigma^2 = {:.4} over {} residuals",
        r.iterations,
        r.evaluations,
        r.termination,
        r.sigma2,
        r.residuals
    );
    for n in &r.notes {
        outln!("note: {n}");
    }
    outln!("{}", verdict(r));
    Ok(())
}

/// Measured vs fitted force and (where fitted) gas pressure over time, stacked.
fn figure(r: &FitReport) -> anyhow::Result<String> {
    use sdu_plot::{Chart, LineStyle, Series};
    let t = &r.traces;
    let mut charts = vec![
        Chart::new("strut force: measured and fitted", "time [s]", "force [N]")
            .with_series(Series::new(
                "measured",
                t.time_s.clone(),
                t.force_measured_n.clone(),
            ))
            .with_series(
                Series::new("fitted", t.time_s.clone(), t.force_fitted_n.clone())
                    .with_style(LineStyle::Dashed),
            ),
    ];
    if let (Some(m), Some(f)) = (&t.pressure_measured_pa, &t.pressure_fitted_pa) {
        let bar = |v: &[f64]| v.iter().map(|p| p * 1e-5).collect::<Vec<_>>();
        charts.push(
            Chart::new(
                "gas pressure: measured and fitted",
                "time [s]",
                "gas pressure, gauge [bar]",
            )
            .with_series(Series::new("measured", t.time_s.clone(), bar(m)))
            .with_series(
                Series::new("fitted", t.time_s.clone(), bar(f)).with_style(LineStyle::Dashed),
            ),
        );
    }
    Ok(sdu_plot::render_svg_stack(&charts)?)
}
