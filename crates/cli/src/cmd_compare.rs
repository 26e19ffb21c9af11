//! `sdu compare`: the five concepts side by side (thesis §4), in one or both model forms.

use crate::args::{RoadArg, check_numbers, parse_frame, parse_road, sim_failure};
use crate::output::{ensure_dir, metrics_json, write_atomic};
use crate::{Failure, Format, GlobalOpts, load_config, plots};
use clap::{Args, Parser};
use sdu_sim::compare::{CompareSpec, compare};
use sdu_sim::{Form, FrameKind, RunResult};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct CompareArgs {
    /// Model form: thesis, physical, or both (default: both, so published and physical sit side by side).
    #[arg(long, default_value = "both", value_parser = ["thesis", "physical", "both"])]
    pub form: String,
    /// Quarter-car frame: 1dof (thesis) or 2dof.
    #[arg(long, value_parser = parse_frame, default_value = "2dof")]
    pub frame: FrameKind,
    /// Floor (see `sdu simulate --help`).
    #[arg(long, value_parser = parse_road, default_value = "bump")]
    pub road: RoadArg,
    /// Travel speed [m/s]; default `vehicle.max_speed_m_s`.
    #[arg(long, allow_negative_numbers = true)]
    pub speed: Option<f64>,
    /// Simulated time [s].
    #[arg(long, default_value_t = 3.0, allow_negative_numbers = true)]
    pub duration: f64,
    /// Sample rate [Hz].
    #[arg(long, default_value_t = 10_000.0, allow_negative_numbers = true)]
    pub sample_rate: f64,
    /// Output directory: comparison.txt, comparison.md, comparison.json and overlay plots per form.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Format of the table on stdout.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

/// Only to read the defaults of `sdu compare` from its own argument definitions.
#[derive(Parser, Debug)]
struct DefaultCompare {
    #[command(flatten)]
    args: CompareArgs,
}

/// The arguments `sdu compare` runs with when given none (what `sdu report` compares).
pub fn default_args() -> Result<CompareArgs, Failure> {
    DefaultCompare::try_parse_from(["compare"])
        .map(|d| d.args)
        .map_err(|e| Failure::run(anyhow::anyhow!("internal: the compare defaults: {e}")))
}

/// One column of the comparison table.
pub struct Col {
    /// Heading (with unit).
    pub head: &'static str,
    /// The cell of a run.
    pub get: fn(&RunResult) -> String,
}

fn opt(v: Option<f64>, scale: f64, d: usize) -> String {
    v.map_or("-".into(), |x| format!("{:.*}", d, x * scale))
}

/// The columns of the comparison table.
pub fn columns() -> Vec<Col> {
    vec![
        Col {
            head: "concept",
            get: |r| r.spec.concept.name().into(),
        },
        Col {
            head: "form",
            get: |r| r.spec.form.name().into(),
        },
        Col {
            head: "body peak [mm]",
            get: |r| format!("{:.3}", r.metrics.peak_body_displacement_m * 1e3),
        },
        Col {
            head: "wheel peak [mm]",
            get: |r| format!("{:.3}", r.metrics.peak_wheel_displacement_m * 1e3),
        },
        Col {
            head: "body v [m/s]",
            get: |r| format!("{:.4}", r.metrics.peak_body_velocity_m_s),
        },
        Col {
            head: "wheel v [m/s]",
            get: |r| format!("{:.3}", r.metrics.peak_wheel_velocity_m_s),
        },
        Col {
            head: "body a [m/s²]",
            get: |r| format!("{:.2}", r.metrics.peak_body_acceleration_m_s2),
        },
        Col {
            head: "iso x/v/a [%]",
            get: |r| {
                let m = &r.metrics;
                format!(
                    "{:.1}/{:.1}/{:.1}",
                    m.isolation_displacement_pct,
                    m.isolation_velocity_pct,
                    m.isolation_acceleration_pct
                )
            },
        },
        Col {
            head: "settle [s]",
            get: |r| match (r.metrics.settling_time_s, r.metrics.settled) {
                (Some(t), Some(true)) => format!("{t:.3}"),
                (Some(t), _) => format!(">{t:.2}"),
                _ => "-".into(),
            },
        },
        Col {
            head: "a rms [m/s²]",
            get: |r| format!("{:.3}", r.metrics.rms_body_acceleration_m_s2),
        },
        Col {
            head: "stroke [mm]",
            get: |r| format!("{:.2}", r.metrics.max_stroke_m * 1e3),
        },
        Col {
            head: "min Fc [N]",
            get: |r| opt(r.metrics.min_contact_force_n, 1.0, 0),
        },
        Col {
            head: "lift-off",
            get: |r| {
                r.metrics
                    .contact_lost
                    .map_or("-".into(), |b| if b { "YES".into() } else { "no".into() })
            },
        },
        Col {
            head: "p min/max [bar]",
            get: |r| match (r.metrics.min_pressure_bar, r.metrics.max_pressure_bar) {
                (Some(a), Some(b)) => format!("{a:.2}/{b:.2}"),
                _ => "-".into(),
            },
        },
        Col {
            head: "gas p max [bar]",
            get: |r| opt(r.metrics.max_gas_pressure_bar, 1.0, 2),
        },
    ]
}

fn table_text(runs: &[RunResult]) -> String {
    let cols = columns();
    let cells: Vec<Vec<String>> = runs
        .iter()
        .map(|r| cols.iter().map(|c| (c.get)(r)).collect())
        .collect();
    let widths: Vec<usize> = cols
        .iter()
        .enumerate()
        .map(|(i, c)| {
            cells
                .iter()
                .map(|row| row[i].chars().count())
                .max()
                .unwrap_or(0)
                .max(c.head.chars().count())
        })
        .collect();
    let mut s = String::new();
    let line = |vals: Vec<&str>| -> String {
        vals.iter()
            .zip(&widths)
            .map(|(v, w)| format!("{v:>w$}", w = *w))
            .collect::<Vec<_>>()
            .join("  ")
            + "\n"
    };
    s.push_str(&line(cols.iter().map(|c| c.head).collect()));
    for row in &cells {
        s.push_str(&line(row.iter().map(String::as_str).collect()));
    }
    s
}

fn table_markdown(runs: &[RunResult]) -> String {
    let cols = columns();
    let mut s = format!(
        "| {} |\n|{}\n",
        cols.iter().map(|c| c.head).collect::<Vec<_>>().join(" | "),
        "---|".repeat(cols.len())
    );
    for r in runs {
        s.push_str(&format!(
            "| {} |\n",
            cols.iter()
                .map(|c| (c.get)(r))
                .collect::<Vec<_>>()
                .join(" | ")
        ));
    }
    s
}

/// A comparison: every run, per form, and the title line.
pub struct Compared {
    /// Title line (frame, floor, speed, duration), ending in a newline.
    pub title: String,
    /// Floor label.
    pub road_label: String,
    /// Travel speed [m/s].
    pub speed_m_s: f64,
    /// The runs of each form, in concept order.
    pub per_form: Vec<(Form, Vec<RunResult>)>,
    /// All runs, form by form.
    pub all: Vec<RunResult>,
}

/// Run the comparison `a` describes for the unit `p`.
pub fn compute(p: &sdu_model::UnitParams, a: &CompareArgs) -> Result<Compared, Failure> {
    let speed = a.speed.unwrap_or(p.vehicle.max_speed_m_s);
    check_numbers(speed, a.duration, a.sample_rate, 1e-8)?;
    let forms: Vec<Form> = match a.form.as_str() {
        "thesis" => vec![Form::Thesis],
        "physical" => vec![Form::Physical],
        _ => vec![Form::Thesis, Form::Physical],
    };
    let mut all = Vec::new();
    let mut per_form = Vec::new();
    for form in forms {
        let spec = CompareSpec {
            form,
            frame: a.frame,
            road: a.road.spec.clone(),
            speed_m_s: speed,
            duration_s: a.duration,
            sample_rate_hz: a.sample_rate,
        };
        let runs = compare(p, &spec).map_err(|e| sim_failure(e, &a.road))?;
        all.extend(runs.iter().cloned());
        per_form.push((form, runs));
    }
    let road_label = a.road.spec.label(p);
    let title = format!(
        "Five spring-damper concepts (thesis §4), {} frame, {} at {} m/s, {} s\n",
        a.frame.name(),
        road_label,
        speed,
        a.duration
    );
    Ok(Compared {
        title,
        road_label,
        speed_m_s: speed,
        per_form,
        all,
    })
}

pub fn run(g: &GlobalOpts, a: &CompareArgs) -> Result<(), Failure> {
    let cfg = load_config(g)?;
    let p = *cfg.unit();
    let Compared {
        title,
        road_label,
        speed_m_s: speed,
        per_form,
        all,
    } = compute(&p, a)?;
    let text = format!("{title}{}", table_text(&all));
    let md = format!("### {title}\n{}", table_markdown(&all));
    let json = serde_json::json!({
        "frame": a.frame.name(),
        "road": road_label,
        "speed_m_s": speed,
        "duration_s": a.duration,
        "runs": all.iter().map(metrics_json).collect::<Vec<_>>(),
    });
    let json_text = serde_json::to_string_pretty(&json).map_err(Failure::run)?;
    if let Some(dir) = &a.out {
        ensure_dir(dir).map_err(Failure::run)?;
        write_atomic(&dir.join("comparison.txt"), text.as_bytes()).map_err(Failure::run)?;
        write_atomic(&dir.join("comparison.md"), md.as_bytes()).map_err(Failure::run)?;
        write_atomic(
            &dir.join("comparison.json"),
            format!("{json_text}\n").as_bytes(),
        )
        .map_err(Failure::run)?;
        for (form, runs) in &per_form {
            let sub = dir.join(form.name());
            ensure_dir(&sub).map_err(Failure::run)?;
            plots::write_compare(&sub, runs).map_err(Failure::run)?;
        }
    }
    match a.format {
        Format::Text => print!("{text}"),
        Format::Markdown => print!("{md}"),
        Format::Json => println!("{json_text}"),
    }
    if let Some(dir) = a.out.as_ref().filter(|_| a.format != Format::Json) {
        println!("written to {}", dir.display());
    }
    Ok(())
}
