//! The report's sections other than the claims and the assumptions, from what one run
//! computed.

use crate::figures::{FigureError, compare_figures, sil_run_figure};
use crate::{Inputs, Invocation, command_line, config_origin, shell_quote};
use sdu_design::Status;
use sdu_report::{Block, Cell, Section, Table};
use sdu_sil::scenario::{Mode, ScenarioName, ScenarioOutcome, num};
use sdu_sim::compare::{Compared, columns};

/// Points per series of a plot in the report (min/max decimation keeps the peaks): keeps
/// the page at a few MB (the full-resolution plots are what `sdu sil --out` writes).
const REPORT_MAX_POINTS: usize = 400;

/// The `summary` section: a verdict per scenario, the rating checks, the overall verdict,
/// the command line and the configuration.
pub fn summary(i: &Inputs<'_>) -> Section {
    let (ran, totals) = (i.ran, i.totals);
    let mut s = Section::new("summary", "Summary");
    for r in ran {
        s = s.with_block(match &r.result {
            Ok(o) => Block::Verdict {
                pass: o.pass,
                text: format!(
                    "{}: {}/{} criteria hold{} — {}",
                    r.name.name(),
                    o.held(),
                    o.criteria.len(),
                    match o.failures_text() {
                        t if t.is_empty() => String::new(),
                        t => format!(" ({t})"),
                    },
                    r.name.summary()
                ),
            },
            Err(e) => Block::Verdict {
                pass: false,
                text: format!("{}: could not run — {e}", r.name.name()),
            },
        });
    }
    match &i.design {
        Ok(design) => {
            let checks: Vec<&sdu_design::Check> = sdu_design::rating_checks(design).collect();
            let checks_ok = checks.iter().filter(|c| c.status == Status::Pass).count();
            s = s.with_block(Block::Verdict {
                pass: checks_ok == checks.len(),
                text: format!(
                    "design rating checks (sdu design checks): {checks_ok}/{} hold{}",
                    checks.len(),
                    {
                        // The checks that do not hold, by who set the capacity.
                        let parts: Vec<String> = sdu_design::SourceKind::ALL
                            .iter()
                            .filter_map(|k| {
                                let n = checks
                                    .iter()
                                    .filter(|c| c.status != Status::Pass && c.source_kind == *k)
                                    .count();
                                (n > 0).then(|| format!("{n} {}", k.label()))
                            })
                            .collect();
                        if parts.is_empty() {
                            String::new()
                        } else {
                            format!(" (not holding: {})", parts.join(", "))
                        }
                    }
                ),
            });
        }
        Err(e) => {
            s = s.with_block(Block::Verdict {
                pass: false,
                text: format!("design tools: could not be computed — {e}"),
            });
        }
    }
    if let Err(e) = &i.compared {
        s = s.with_block(Block::Verdict {
            pass: false,
            text: format!("five-concept comparison: could not be computed — {e}"),
        });
    }
    // The failures of every scenario that ran, counted by who set the bound: an assumed
    // bound is ours, and a reader weighs it apart from the thesis's, a standard's or a
    // datasheet's.
    let failed = sdu_sil::scenario::failed_by_kind(
        ran.iter()
            .filter_map(|r| r.result.as_ref().ok())
            .flat_map(|o| o.criteria.iter()),
    );
    if !failed.is_empty() {
        let parts: Vec<String> = failed
            .iter()
            .map(|(k, n)| format!("{n} {}", k.label()))
            .collect();
        s = s.with_block(Block::Paragraph(format!(
            "SIL criteria that fail, by who set the bound: {}.",
            parts.join(", ")
        )));
    }
    let overall = if totals.pass {
        format!("overall: all {} SIL scenarios pass", ran.len())
    } else {
        format!(
            "overall: {} of {} SIL scenarios pass, {} fail{}",
            totals.passed,
            ran.len(),
            totals.failed,
            if totals.not_run > 0 {
                format!(", {} could not run", totals.not_run)
            } else {
                String::new()
            }
        )
    };
    s = s.with_block(Block::Verdict {
        pass: totals.pass,
        text: format!(
            "{overall} ({} mode; {:.1} s simulated in {:.1} s, {}× real time)",
            i.invocation.mode.name(),
            totals.simulated_s,
            totals.wall_s,
            num(totals.real_time_factor)
        ),
    });
    s = s
        .with_block(Block::Paragraph("Command line:".into()))
        .with_block(Block::Code(command_line(i.invocation)))
        .with_block(Block::Paragraph(format!(
            "Configuration: {}.",
            config_origin(i.invocation)
        )));
    let changed: Vec<Vec<Cell>> = i
        .config
        .iter()
        .filter_map(|key| {
            let origin = match i.config.origin(key)? {
                sdu_config::Origin::Default => return None,
                o => o.to_string(),
            };
            Some(vec![
                Cell::text(key),
                Cell::num(i.config.value_text(key).unwrap_or_default()),
                Cell::text(origin),
            ])
        })
        .collect();
    if changed.is_empty() {
        s = s.with_block(Block::Paragraph(
            "Every key has its embedded default (sdu config show prints them).".into(),
        ));
    } else {
        s = s.with_block(Block::Table(Table {
            caption: "Keys set by --config or --set (the others have their embedded default)"
                .into(),
            headers: vec!["key".into(), "value".into(), "set in".into()],
            rows: changed,
        }));
    }
    s
}

/// A section whose part could not be computed: the title says so and a FAIL verdict
/// carries the error text (plain text, escaped like every string of the report).
pub fn failed(id: &str, title: &str, error: &str) -> Section {
    Section::new(id, format!("{title} — could not be computed")).with_block(Block::Verdict {
        pass: false,
        text: format!("could not be computed: {error}"),
    })
}

/// In place of a figure that could not be drawn: a FAIL verdict saying why.
fn figure_failure(e: &FigureError, what: &str) -> Block {
    Block::Verdict {
        pass: false,
        text: format!("the figure {what} could not be drawn: {e}"),
    }
}

/// The `comparison` section: the table of every concept and form, and the overlays.
pub fn comparison(c: &Compared) -> Section {
    let cols = columns();
    let rows = c
        .all
        .iter()
        .map(|r| {
            cols.iter()
                .enumerate()
                .map(|(i, col)| {
                    let v = (col.get)(r);
                    if i < 2 { Cell::text(v) } else { Cell::num(v) }
                })
                .collect()
        })
        .collect();
    let mut s = Section::new("comparison", "Five-concept comparison")
        .with_block(Block::Paragraph(format!(
            "{} Quarter-car runs, thesis §4; the thesis form reproduces the published \
             models, the physical form is our model (docs/models.md).",
            c.title.trim_end()
        )))
        .with_block(Block::Table(Table {
            caption:
                "Peaks, isolation, settling, RMS, stroke, contact and pressure per concept and form"
                    .into(),
            headers: cols.iter().map(|c| c.head.to_string()).collect(),
            rows,
        }));
    for (form, runs) in &c.per_form {
        let figures = match compare_figures(runs) {
            Ok(f) => f,
            Err(e) => {
                let what = format!("of the {} form", form.name());
                s = s.with_block(figure_failure(&e, &what));
                continue;
            }
        };
        for (file, svg) in figures {
            let what = file.trim_end_matches(".svg").replace('_', " ");
            s = s.with_block(Block::Figure {
                svg,
                caption: format!(
                    "{} form: {what}, all concepts, {} at {} m/s (full run and zoom)",
                    form.name(),
                    c.road_label,
                    c.speed_m_s
                ),
            });
        }
    }
    s
}

/// The `design` section: one subsection per calculation, rows and rating checks.
pub fn design(design: &[sdu_design::Report]) -> Section {
    let mut s = Section::new("design", "Design tools").with_block(Block::Paragraph(
        "Every sizing calculation of the thesis from the configuration (sdu design all, \
         physical method) and the rating checks of the chosen parts; the thesis column shows \
         the printed value where there is one."
            .into(),
    ));
    for r in design {
        let mut sub = Section::new(
            format!("design-{}", r.calc),
            format!("{} — {} (method: {})", r.calc, r.title, r.method.name()),
        );
        if !r.rows.is_empty() {
            sub = sub.with_block(Block::Table(Table {
                caption: String::new(),
                headers: ["key", "quantity", "value", "unit", "thesis", "ref"]
                    .map(String::from)
                    .to_vec(),
                rows: r
                    .rows
                    .iter()
                    .map(|row| {
                        let label = row.label_text();
                        vec![
                            Cell::text(&row.key),
                            Cell::text(label),
                            Cell::num(row.value.rounded(row.digits)),
                            Cell::text(&row.unit),
                            Cell::num(
                                row.thesis
                                    .as_ref()
                                    .map_or(String::new(), |t| t.rounded(row.digits)),
                            ),
                            Cell::text(&row.reference),
                        ]
                    })
                    .collect(),
            }));
        }
        if !r.checks.is_empty() {
            sub = sub.with_block(Block::Table(Table {
                caption: "Rating checks".into(),
                headers: [
                    "verdict",
                    "check",
                    "",
                    "case; basis",
                    "demand",
                    "capacity",
                    "unit",
                    "margin",
                    "capacity set by",
                    "ref",
                ]
                .map(String::from)
                .to_vec(),
                rows: r
                    .checks
                    .iter()
                    .map(|c| {
                        let label = c.label_text();
                        vec![
                            Cell::pass(c.status == Status::Pass),
                            Cell::text(&c.key),
                            Cell::text(label),
                            Cell::text(c.basis_text()),
                            Cell::num(c.demand_text()),
                            Cell::num(c.capacity_text()),
                            Cell::text(&c.unit),
                            Cell::num(c.margin_text()),
                            Cell::text(c.source_kind.label()),
                            Cell::text(&c.reference),
                        ]
                    })
                    .collect(),
            }));
        }
        if !r.notes.is_empty() {
            sub = sub.with_block(Block::List(r.notes.clone()));
        }
        s = s.with_subsection(sub);
    }
    s
}

fn scenario(name: ScenarioName, o: &ScenarioOutcome) -> Section {
    let mut s = Section::new(
        name.name(),
        format!("{} — {}", name.name(), if o.pass { "PASS" } else { "FAIL" }),
    )
    .with_block(Block::Paragraph(format!("{}.", name.summary())))
    .with_block(Block::Verdict {
        pass: o.pass,
        text: format!(
            "{}/{} criteria hold ({} mode)",
            o.held(),
            o.criteria.len(),
            o.mode
        ),
    })
    .with_block(Block::Table(Table {
        caption: "Criteria".into(),
        headers: [
            "criterion",
            "value",
            "bound",
            "unit",
            "verdict",
            "bound set by",
            "source",
            "why it fails",
        ]
        .map(String::from)
        .to_vec(),
        rows: o
            .criteria
            .iter()
            .map(|c| {
                vec![
                    Cell::text(&c.name),
                    Cell::num(num(c.value)),
                    Cell::num(c.bound_text()),
                    Cell::text(&c.unit),
                    Cell::pass(c.pass),
                    Cell::text(c.source_kind.label()),
                    Cell::text(&c.source),
                    Cell::text(&c.why),
                ]
            })
            .collect(),
    }));
    if !o.metrics.is_empty() {
        s = s.with_block(Block::Table(Table {
            caption: "Measured figures (keys end in their unit)".into(),
            headers: vec!["metric".into(), "value".into()],
            rows: o
                .metrics
                .iter()
                .map(|(k, v)| vec![Cell::text(k), Cell::num(num(*v))])
                .collect(),
        }));
    }
    if !o.notes.is_empty() {
        s = s.with_block(Block::List(o.notes.clone()));
    }
    for r in &o.runs {
        let figure = sil_run_figure(&o.scenario, r, Some(REPORT_MAX_POINTS)).map(|svg| {
            svg.map(|svg| Block::Figure {
                svg,
                caption: format!(
                    "{} / {}: body motion, contact forces, gas pressures, plunger and valves, wheel speeds, motor torques, faults",
                    o.scenario, r.name
                ),
            })
        });
        match figure {
            Ok(Some(b)) => s = s.with_block(b),
            Ok(None) => {}
            Err(e) => {
                let what = format!("of {} / {}", o.scenario, r.name);
                s = s.with_block(figure_failure(&e, &what));
            }
        }
    }
    s.with_block(Block::Paragraph(format!(
        "Simulated {:.1} s in {:.2} s wall ({}× real time).",
        o.simulated_s,
        o.wall_s,
        num(o.real_time_factor)
    )))
}

/// The `scenarios` section: one subsection per scenario (id = its name), criteria,
/// metrics, notes and the figure of each recorded run.
pub fn scenarios(i: &Inputs<'_>) -> Section {
    let (ran, totals) = (i.ran, i.totals);
    let mut s = Section::new("scenarios", "SIL scenarios").with_block(Block::Paragraph(format!(
        "The controller (sdu-control, at its own rates) drives the full-vehicle twin through the \
         modelled sensors, VEC200 motor controllers, valves and stepper (sdu-sil); {} mode, \
         seed {}. {:.1} s simulated in {:.1} s ({}× real time).",
        i.invocation.mode.name(),
        i.invocation.seed,
        totals.simulated_s,
        totals.wall_s,
        num(totals.real_time_factor)
    )));
    for r in ran {
        s = s.with_subsection(match &r.result {
            Ok(o) => scenario(r.name, o),
            Err(e) => Section::new(r.name.name(), format!("{} — could not run", r.name.name()))
                .with_block(Block::Paragraph(format!("{}.", r.name.summary())))
                .with_block(Block::Verdict {
                    pass: false,
                    text: format!("could not run: {e}"),
                }),
        });
    }
    s
}

/// The `reproduce` section: this report's command line, the commands of its parts, the
/// browser check and the tests.
pub fn reproduce(inv: &Invocation) -> Section {
    let mut cfg_args = String::new();
    if let Some(p) = &inv.config_file {
        cfg_args.push_str(&format!(
            " --config {}",
            shell_quote(&p.display().to_string())
        ));
    }
    for s in &inv.set {
        cfg_args.push_str(&format!(" --set {}", shell_quote(s)));
    }
    let full = if inv.mode == Mode::Full {
        " --full"
    } else {
        ""
    };
    let seed = inv.seed;
    Section::new("reproduce", "Reproduce")
        .with_block(Block::Paragraph(
            "This report (from a checkout, sdu is cargo run --release --):".into(),
        ))
        .with_block(Block::Code(command_line(inv)))
        .with_block(Block::Paragraph(
            "Its parts, with their CSV, JSON and SVG files:".into(),
        ))
        .with_block(Block::Code(format!(
            "sdu compare{cfg_args} --out out/compare\n\
             sdu design all{cfg_args}\n\
             sdu sil --scenario all{full} --seed {seed}{cfg_args} --out out/sil\n\
             sdu sil --scenario twist{full} --seed {seed}{cfg_args} --format json --out out/sil"
        )))
        .with_block(Block::Paragraph(
            "Check that the page renders in a browser (headless Chromium), and run the tests:"
                .into(),
        ))
        .with_block(Block::Code(format!(
            "scripts/check-report-html.sh {} summary claims comparison design scenarios assumptions reproduce\n\
             cargo test --workspace",
            shell_quote(&inv.report_path.display().to_string())
        )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_part_is_a_visible_fail_with_its_error_escaped() {
        let error = "integration failed at t = 0 s: <h> & \"step\" underflow";
        let report = sdu_report::Report::new("t", "s").with_section(failed(
            "comparison",
            "Five-concept comparison",
            error,
        ));
        let html = sdu_report::render_html(&report);
        assert!(html.contains("id=\"comparison\""), "{html}");
        assert!(html.contains("Five-concept comparison — could not be computed"));
        assert!(html.contains("FAIL"));
        assert!(
            html.contains(
                "could not be computed: integration failed at t = 0 s: &lt;h&gt; &amp; &quot;step&quot; underflow"
            ),
            "{html}"
        );
        assert!(!html.contains("<h>"));
    }
}
