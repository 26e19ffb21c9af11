//! `sdu compare`: the five concepts side by side (thesis §4), in one or both model forms.

use crate::compare_args::{CompareArgs, compute};
use crate::output::{ensure_dir, metrics_json, write_atomic};
use crate::{Failure, Format, GlobalOpts, load_config, plots};
use sdu_sim::RunResult;
use sdu_sim::compare::{Compared, columns};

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

/// Run `sdu compare`.
pub fn run(g: &GlobalOpts, a: &CompareArgs) -> Result<(), Failure> {
    crate::output::check_outputs(
        g,
        &[("--out", a.out.as_deref(), crate::output::OutKind::Dir)],
        &[],
    )?;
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
        Format::Text => out!("{text}"),
        Format::Markdown => out!("{md}"),
        Format::Json => outln!("{json_text}"),
    }
    if let Some(dir) = a.out.as_ref().filter(|_| a.format != Format::Json) {
        outln!("written to {}", dir.display());
    }
    Ok(())
}
