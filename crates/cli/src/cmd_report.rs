//! `sdu report`: the five-concept comparison (what `sdu compare` runs by default), the
//! design tools (what `sdu design all` computes) and every SIL scenario (`sdu sil
//! --scenario all`), in one self-contained HTML file (`sdu-report`: inline CSS and SVG, no
//! external resources).
//!
//! Sections (stable ids): `summary`, `claims`, `comparison`, `design`, `scenarios` (one
//! subsection per scenario, id = the scenario's name), `assumptions`, `reproduce`.
//!
//! Every number in the report is computed in this run; the claims table pairs the thesis's
//! objectives (§2.4, claimed fulfilled in §9.2) with the criteria that measure them. The
//! assumption lists come from the docs (`docs/vehicle.md`, `docs/controller.md`, embedded
//! at build time) and from the SIL setup's parameter values.

use crate::output::ensure_dir;
use crate::sil_run::{self, Bar};
use crate::{Failure, GlobalOpts, cmd_design, compare_args, load_config, plots, sil_plots};
use clap::Args;
use sdu_design::Status;
use sdu_report::{Block, Cell, Report, Section, Table};
use sdu_sil::SilSetup;
use sdu_sil::campaign::{self, Ran, Totals};
use sdu_sil::scenario::{Criterion, Mode, ScenarioName, ScenarioOutcome, num};
use std::path::PathBuf;
use std::time::Instant;

/// The heading of the assumption list in each crate's `ASSUMPTIONS.md`.
const ASSUMPTIONS_HEADING: &str = "## Assumptions";
/// The twin's assumptions (`crates/sim/ASSUMPTIONS.md`).
const VEHICLE_MD: &str = sdu_sim::ASSUMPTIONS_MD;
/// The controller's assumptions (`crates/control/ASSUMPTIONS.md`).
const CONTROLLER_MD: &str = sdu_control::ASSUMPTIONS_MD;
/// The SIL's own assumptions (`crates/sil/ASSUMPTIONS.md`).
const SIL_MD: &str = sdu_sil::ASSUMPTIONS_MD;
const VEHICLE_HEADING: &str = ASSUMPTIONS_HEADING;
const CONTROLLER_HEADING: &str = ASSUMPTIONS_HEADING;
const SIL_HEADING: &str = ASSUMPTIONS_HEADING;

/// Points per series of a plot in the report (min/max decimation keeps the peaks): keeps
/// the page at a few MB (the full-resolution plots are what `sdu sil --out` writes).
const REPORT_MAX_POINTS: usize = 400;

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
    #[arg(long, default_value_t = 1)]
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
    let compare_args = compare_args::default_args()?;
    let compared = compare_args::compute(&unit, &compare_args)?;

    bar.stage("design");
    let design_args = cmd_design::default_all_args()?;
    let design = cmd_design::compute(&cfg, &design_args)?;

    let started = Instant::now();
    let ran = campaign::run_scenarios(&names, &setup, &ratings, mode, &mut bar);
    let totals = campaign::totals(&ran, started.elapsed().as_secs_f64());
    bar.clear();

    let ctx = Context {
        g,
        a,
        cfg: &cfg,
        setup: &setup,
        mode,
    };
    let report = build(&ctx, &compared, &design, &ran, &totals).map_err(Failure::run)?;
    let path = a.out.join("report.html");
    sdu_report::write_html(&report, &path).map_err(Failure::run)?;

    for r in &ran {
        match &r.result {
            Ok(o) => println!(
                "{:<13}  {}  {}/{} criteria hold",
                r.name.name(),
                if o.pass { "PASS" } else { "FAIL" },
                o.criteria.iter().filter(|c| c.pass).count(),
                o.criteria.len()
            ),
            Err(e) => println!("{:<13}  ERROR  could not run: {e}", r.name.name()),
        }
    }
    print!("{}", sil_run::totals_text(&ran, &totals));
    println!("report written to {}", path.display());
    match sil_run::run_errors(&ran) {
        Some(f) => Err(f),
        None => Ok(()),
    }
}

struct Context<'a> {
    g: &'a GlobalOpts,
    a: &'a ReportArgs,
    cfg: &'a sdu_config::Config,
    setup: &'a SilSetup,
    mode: Mode,
}

fn build(
    ctx: &Context<'_>,
    compared: &sdu_sim::compare::Compared,
    design: &[sdu_design::Report],
    ran: &[Ran],
    totals: &Totals,
) -> anyhow::Result<Report> {
    let subtitle = format!(
        "{} — SIL {} mode, seed {} — sdu {}",
        config_origin(ctx.g),
        ctx.mode.name(),
        ctx.a.seed,
        env!("CARGO_PKG_VERSION")
    );
    Ok(
        Report::new("SDU suspension-drive unit — engineering report", subtitle)
            .with_section(summary(ctx, design, ran, totals))
            .with_section(claims(ran, design))
            .with_section(comparison(compared)?)
            .with_section(design_section(design))
            .with_section(scenarios(ctx, ran, totals)?)
            .with_section(assumptions(ctx.setup))
            .with_section(reproduce(ctx)),
    )
}

/// The command line as run, shell-quoted where needed (`sdu` for the program).
fn command_line() -> String {
    let mut parts = vec!["sdu".to_string()];
    parts.extend(std::env::args().skip(1).map(|s| shell_quote(&s)));
    parts.join(" ")
}

fn shell_quote(s: &str) -> String {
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
fn config_origin(g: &GlobalOpts) -> String {
    let mut s = "embedded thesis unit (configs/thesis-unit.toml)".to_string();
    if let Some(p) = &g.config {
        s.push_str(&format!(", overlaid by {}", p.display()));
    }
    if !g.set.is_empty() {
        s.push_str(&format!(", with --set {}", g.set.join(", --set ")));
    }
    s
}

fn passed(o: &ScenarioOutcome) -> usize {
    o.criteria.iter().filter(|c| c.pass).count()
}

fn rating_checks(design: &[sdu_design::Report]) -> Vec<&sdu_design::Check> {
    sdu_design::rating_checks(design).collect()
}

fn summary(
    ctx: &Context<'_>,
    design: &[sdu_design::Report],
    ran: &[Ran],
    totals: &Totals,
) -> Section {
    let mut s = Section::new("summary", "Summary");
    for r in ran {
        s = s.with_block(match &r.result {
            Ok(o) => Block::Verdict {
                pass: o.pass,
                text: format!(
                    "{}: {}/{} criteria hold — {}",
                    r.name.name(),
                    passed(o),
                    o.criteria.len(),
                    r.name.summary()
                ),
            },
            Err(e) => Block::Verdict {
                pass: false,
                text: format!("{}: could not run — {e}", r.name.name()),
            },
        });
    }
    let checks = rating_checks(design);
    let checks_ok = checks.iter().filter(|c| c.status == Status::Pass).count();
    s = s.with_block(Block::Verdict {
        pass: checks_ok == checks.len(),
        text: format!(
            "design rating checks (sdu design checks): {checks_ok}/{} hold",
            checks.len()
        ),
    });
    let n_pass = ran
        .iter()
        .filter(|r| r.result.as_ref().is_ok_and(|o| o.pass))
        .count();
    let n_err = ran.iter().filter(|r| r.result.is_err()).count();
    let overall = if totals.pass {
        format!("overall: all {} SIL scenarios pass", ran.len())
    } else {
        format!(
            "overall: {n_pass} of {} SIL scenarios pass, {} fail{}",
            ran.len(),
            ran.len() - n_pass - n_err,
            if n_err > 0 {
                format!(", {n_err} could not run")
            } else {
                String::new()
            }
        )
    };
    s = s.with_block(Block::Verdict {
        pass: totals.pass,
        text: format!(
            "{overall} ({} mode; {:.1} s simulated in {:.1} s, {}× real time)",
            ctx.mode.name(),
            totals.simulated_s,
            totals.wall_s,
            num(totals.real_time_factor)
        ),
    });
    s = s
        .with_block(Block::Paragraph("Command line:".into()))
        .with_block(Block::Code(command_line()))
        .with_block(Block::Paragraph(format!(
            "Configuration: {}.",
            config_origin(ctx.g)
        )));
    let changed: Vec<Vec<Cell>> = ctx
        .cfg
        .iter()
        .filter_map(|key| {
            let origin = match ctx.cfg.origin(key)? {
                sdu_config::Origin::Default => return None,
                o => o.to_string(),
            };
            Some(vec![
                Cell::text(key),
                Cell::num(ctx.cfg.value_text(key).unwrap_or_default()),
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

/// A thesis objective (its evidence: every scenario criterion tagged with its number,
/// `Criterion::objective`), or why software cannot check it.
struct Claim {
    number: u8,
    objective: &'static str,
    unchecked_why: &'static str,
}

/// The seven objectives of thesis §2.4 (claimed fulfilled in §9.2).
const CLAIMS: [Claim; 7] = [
    Claim {
        number: 1,
        objective: "1. The AGV weighs up to 1000 kg: each of the four units handles 250 kg (§2.4, §9.2)",
        unchecked_why: "",
    },
    Claim {
        number: 2,
        objective: "2. The drive unit is modular and detachable (§2.4, §9.2)",
        unchecked_why: "mechanical design: not checkable in software",
    },
    Claim {
        number: 3,
        objective: "3. Fully loaded, the suspension handles a 10 mm deviation of the driving plane with all wheels in contact (§2.4, §9.2)",
        unchecked_why: "",
    },
    Claim {
        number: 4,
        objective: "4. The maximum speed of the drive train is 1.3 m/s (§2.4, §9.2)",
        unchecked_why: "",
    },
    Claim {
        number: 5,
        objective: "5. The system is safe to use in a factory (§2.4, §9.2)",
        unchecked_why: "",
    },
    Claim {
        number: 6,
        objective: "6. A unit can be removed from the AGV in under 5 min (§2.4, §9.2)",
        unchecked_why: "a handling time: not checkable in software",
    },
    Claim {
        number: 7,
        objective: "7. The unit runs off the 24 V DC and 48 V DC on the AGV (§2.4, §9.2)",
        unchecked_why: "electrical supply: not simulated (the twin's motor runs at 48 V)",
    },
];

fn criterion_clause(c: &Criterion) -> String {
    let unit = match c.unit.as_str() {
        "" | "-" => String::new(),
        u => format!(" {u}"),
    };
    format!(
        "{}{}: {}{unit} (needs {}{unit})",
        if c.pass { "" } else { "FAIL " },
        c.name,
        num(c.value),
        c.bound_text(),
    )
}

/// The finding and the verdict cell of one claim, from the measured criteria.
fn claim_row(claim: &Claim, ran: &[Ran]) -> (String, Cell) {
    if !claim.unchecked_why.is_empty() {
        return (claim.unchecked_why.to_string(), Cell::text("not checked"));
    }
    let mut parts = Vec::new();
    let mut all_pass = true;
    let mut not_run = false;
    let mut any = false;
    for r in ran {
        match &r.result {
            Ok(o) => {
                let cs: Vec<&Criterion> = o
                    .criteria
                    .iter()
                    .filter(|c| c.objective == Some(claim.number))
                    .collect();
                if cs.is_empty() {
                    continue;
                }
                any = true;
                let held = cs.iter().filter(|c| c.pass).count();
                all_pass &= held == cs.len();
                let mut clauses: Vec<String> = cs
                    .iter()
                    .filter(|c| !c.pass)
                    .map(|c| criterion_clause(c))
                    .collect();
                clauses.extend(cs.iter().filter(|c| c.pass).map(|c| criterion_clause(c)));
                parts.push(format!(
                    "{} ({held}/{} hold): {}",
                    r.name.name(),
                    cs.len(),
                    clauses.join("; ")
                ));
            }
            Err(e) => {
                not_run = true;
                parts.push(format!("{}: could not run ({e})", r.name.name()));
            }
        }
    }
    let cell = if not_run {
        Cell::text("NOT RUN")
    } else if !any {
        parts.push("no scenario measures it in this run".to_string());
        Cell::text("not checked")
    } else {
        Cell::pass(all_pass)
    };
    (parts.join(" | "), cell)
}

fn claims(ran: &[Ran], design: &[sdu_design::Report]) -> Section {
    let mut rows: Vec<Vec<Cell>> = CLAIMS
        .iter()
        .map(|c| {
            let (finding, verdict) = claim_row(c, ran);
            vec![Cell::text(c.objective), Cell::text(finding), verdict]
        })
        .collect();
    for c in rating_checks(design) {
        let d = c.digits;
        rows.push(vec![
            Cell::text(format!(
                "The chosen part is rated for its demand: {} ({})",
                c.label, c.reference
            )),
            Cell::text(format!(
                "demand {:.d$} {u}, capacity {:.d$} {u}, margin {}{}",
                c.demand,
                c.capacity,
                c.margin_text(),
                c.note.as_ref().map_or(String::new(), |n| format!(" — {n}")),
                u = c.unit
            )),
            Cell::pass(c.status == Status::Pass),
        ]);
    }
    Section::new("claims", "Thesis claims against our findings")
        .with_block(Block::Paragraph(
            "The thesis lists seven objectives (§2.4) and reports all of them fulfilled (§9.2). \
             Each row pairs an objective with the SIL criteria that measure it in this run \
             (failures first); the rows after the seventh are the design tools' rating checks \
             of the parts the thesis chose."
                .into(),
        ))
        .with_block(Block::Table(Table {
            caption: "Thesis claims — our findings — verdict".into(),
            headers: vec![
                "thesis claim".into(),
                "our finding".into(),
                "verdict".into(),
            ],
            rows,
        }))
}

fn comparison(c: &sdu_sim::compare::Compared) -> anyhow::Result<Section> {
    let cols = sdu_sim::compare::columns();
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
        for (file, svg) in plots::compare_figures(runs)? {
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
    Ok(s)
}

fn design_section(design: &[sdu_design::Report]) -> Section {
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
                    "verdict", "check", "", "demand", "capacity", "unit", "margin", "ref",
                ]
                .map(String::from)
                .to_vec(),
                rows: r
                    .checks
                    .iter()
                    .map(|c| {
                        let d = c.digits;
                        let label = c.label_text();
                        vec![
                            Cell::pass(c.status == Status::Pass),
                            Cell::text(&c.key),
                            Cell::text(label),
                            Cell::num(format!("{:.d$}", c.demand)),
                            Cell::num(format!("{:.d$}", c.capacity)),
                            Cell::text(&c.unit),
                            Cell::num(c.margin_text()),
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

fn scenario_section(name: ScenarioName, o: &ScenarioOutcome) -> anyhow::Result<Section> {
    let mut s = Section::new(
        name.name(),
        format!("{} — {}", name.name(), if o.pass { "PASS" } else { "FAIL" }),
    )
    .with_block(Block::Paragraph(format!("{}.", name.summary())))
    .with_block(Block::Verdict {
        pass: o.pass,
        text: format!(
            "{}/{} criteria hold ({} mode)",
            passed(o),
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
        if let Some(svg) = sil_plots::run_figure(&o.scenario, r, Some(REPORT_MAX_POINTS))? {
            s = s.with_block(Block::Figure {
                svg,
                caption: format!(
                    "{} / {}: body motion, contact forces, gas pressures, plunger and valves, wheel speeds, motor torques, faults",
                    o.scenario, r.name
                ),
            });
        }
    }
    Ok(s.with_block(Block::Paragraph(format!(
        "Simulated {:.1} s in {:.2} s wall ({}× real time).",
        o.simulated_s,
        o.wall_s,
        num(o.real_time_factor)
    ))))
}

fn scenarios(ctx: &Context<'_>, ran: &[Ran], totals: &Totals) -> anyhow::Result<Section> {
    let mut s = Section::new("scenarios", "SIL scenarios").with_block(Block::Paragraph(format!(
        "The controller (sdu-control, at its own rates) drives the full-vehicle twin through the \
         modelled sensors, VEC200 motor controllers, valves and stepper (sdu-sil); {} mode, \
         seed {}. {:.1} s simulated in {:.1} s ({}× real time).",
        ctx.mode.name(),
        ctx.a.seed,
        totals.simulated_s,
        totals.wall_s,
        num(totals.real_time_factor)
    )));
    for r in ran {
        s = s.with_subsection(match &r.result {
            Ok(o) => scenario_section(r.name, o)?,
            Err(e) => Section::new(r.name.name(), format!("{} — could not run", r.name.name()))
                .with_block(Block::Paragraph(format!("{}.", r.name.summary())))
                .with_block(Block::Verdict {
                    pass: false,
                    text: format!("could not run: {e}"),
                }),
        });
    }
    Ok(s)
}

/// The list items of the Markdown section(s) whose heading starts with `heading` (up to the
/// next heading): items start with `- ` or `N. `; indented lines continue an item;
/// backticks are dropped.
pub fn markdown_items(doc: &str, heading: &str) -> Vec<String> {
    let mut items: Vec<String> = Vec::new();
    let mut inside = false;
    for line in doc.lines() {
        if line.starts_with("## ") || line.starts_with("# ") {
            inside = line.trim_end().starts_with(heading);
            continue;
        }
        if !inside {
            continue;
        }
        let t = line.trim();
        if t.is_empty() {
            continue;
        }
        let numbered = t
            .split_once(". ")
            .filter(|(n, _)| !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()))
            .map(|(_, rest)| rest);
        let start = t.strip_prefix("- ").or(t.strip_prefix("* ")).or(numbered);
        match (start, items.last_mut()) {
            (Some(text), _) if !line.starts_with(' ') => items.push(text.to_string()),
            (_, Some(last)) => {
                last.push(' ');
                last.push_str(t);
            }
            (_, None) => items.push(t.to_string()),
        }
    }
    items.into_iter().map(|s| s.replace('`', "")).collect()
}

fn sil_assumptions(setup: &SilSetup) -> Vec<String> {
    let s = &setup.sensors;
    let v = &setup.vec200;
    let mut out = Vec::new();
    match &s.adc {
        Some(adc) => out.push(format!(
            "PLC analogue input: {} bit over 0–{} V ({:.2} mV per code; sil.adc.bits, design.divider.plc_input_max_v); outside the span clips",
            adc.bits,
            adc.full_scale_v,
            adc.lsb_v() * 1e3
        )),
        None => out.push("PLC analogue input: ideal (no quantisation; sil.adc.bits = 0)".into()),
    }
    out.push(format!(
        "Stroke pot noise: σ = {} mV (sil.pot.noise_v; assumed ≈ 1 LSB); linearity error bound ±{} % of full scale (pot.linearity_pct; LP-50FP datasheet, App. S), sign and size drawn per unit from the seed",
        num(s.pot_noise_v * 1e3),
        num(s.pot_linearity * 100.0)
    ));
    out.push(format!(
        "Accelerometer noise: σ = {} mV (sil.accel.noise_v; assumed, a typical analogue MEMS sensor)",
        num(s.accel_noise_v * 1e3)
    ));
    out.push(format!(
        "VEC200 throttle: {} V at the PLC is full scale (2 × drive.controller.throttle_max_v) = {} N·m motor torque (HPM3000B peak, Table Q.2, configs/design/hpm3000b.toml); torque time constant {} ms (sil.vec200.torque_time_constant_s; assumed)",
        num(v.throttle_full_scale_v),
        num(v.peak_torque_n_m),
        num(v.torque_time_constant_s * 1e3)
    ));
    out.push(format!(
        "VEC200 brake: LOW {} N·m, HIGH {} N·m, fading to zero below {} rad/s motor speed (sil.vec200.brake_low_n_m, brake_high_n_m, brake_fade_rad_s; assumed)",
        num(v.brake_low_n_m),
        num(v.brake_high_n_m),
        num(v.brake_fade_rad_s)
    ));
    out.push(format!(
        "VEC200 fault LED: {} s on / {} s off per blink, {} s between bursts (sil.vec200.blink_phase_s, blink_pause_s; assumed)",
        num(v.blink_phase_s),
        num(v.blink_phase_s),
        num(v.blink_pause_s)
    ));
    out.push(format!(
        "Navigation commands every {} s ({} Hz) (sil.command_period_s; assumed)",
        num(setup.command_period_s),
        num(1.0 / setup.command_period_s)
    ));
    out.push(format!(
        "Plunger position at power-up: {} steps from the open end (sil.plunger_start_steps; assumed; homing finds the end)",
        setup.plunger_start_steps
    ));
    out.push(format!(
        "Twin integrator: {:?}, rtol {:e}, atol {:e}, step cap {} ms (code defaults, no keys; tightened per scenario for short floor features)",
        setup.sim.method,
        setup.sim.tol.rtol,
        setup.sim.tol.atol,
        num(setup.sim.h_max_s * 1e3)
    ));
    out.push(format!("Noise seed: {}", setup.seed));
    out
}

fn assumptions(setup: &SilSetup) -> Section {
    Section::new("assumptions", "Assumptions")
        .with_block(Block::Paragraph(
            "What the models and the controller assume where the thesis and the SPEC are \
             silent. The first three lists are taken from the docs when sdu is built; the \
             last lists the values of this run's SIL hardware models."
                .into(),
        ))
        .with_subsection(
            Section::new("assumptions-vehicle", "Full-vehicle twin (docs/vehicle.md)")
                .with_block(Block::List(markdown_items(VEHICLE_MD, VEHICLE_HEADING))),
        )
        .with_subsection(
            Section::new("assumptions-controller", "Controller (docs/controller.md)").with_block(
                Block::List(markdown_items(CONTROLLER_MD, CONTROLLER_HEADING)),
            ),
        )
        .with_subsection(
            Section::new("assumptions-sil", "Software-in-the-loop (docs/sil.md)")
                .with_block(Block::List(markdown_items(SIL_MD, SIL_HEADING))),
        )
        .with_subsection(
            Section::new(
                "assumptions-sil-values",
                "SIL hardware model values in this run (the sil.* configuration keys; sdu-sil: sensors, VEC200, rig)",
            )
            .with_block(Block::List(sil_assumptions(setup))),
        )
}

fn reproduce(ctx: &Context<'_>) -> Section {
    let mut cfg_args = String::new();
    if let Some(p) = &ctx.g.config {
        cfg_args.push_str(&format!(
            " --config {}",
            shell_quote(&p.display().to_string())
        ));
    }
    for s in &ctx.g.set {
        cfg_args.push_str(&format!(" --set {}", shell_quote(s)));
    }
    let full = if ctx.a.full { " --full" } else { "" };
    let seed = ctx.a.seed;
    Section::new("reproduce", "Reproduce")
        .with_block(Block::Paragraph(
            "This report (from a checkout, sdu is cargo run --release --):".into(),
        ))
        .with_block(Block::Code(command_line()))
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
            shell_quote(&ctx.a.out.join("report.html").display().to_string())
        )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_docs_assumption_sections_parse_into_items() {
        let v = markdown_items(VEHICLE_MD, VEHICLE_HEADING);
        assert!(v.len() >= 5, "{v:?}");
        assert!(
            v[0].starts_with("Roll and pitch are small angles"),
            "{}",
            v[0]
        );
        // A wrapped item is one item.
        assert!(
            v.iter()
                .any(|i| i.contains("anti-squat") && i.contains("neglected"))
        );
        let c = markdown_items(CONTROLLER_MD, CONTROLLER_HEADING);
        assert!(c.len() >= 5, "{c:?}");
        assert!(c.iter().all(|i| !i.starts_with("- ") && !i.contains('`')));
        assert!(c.iter().any(|i| i.starts_with("Pot:")));
        let s = markdown_items(SIL_MD, SIL_HEADING);
        assert!(s.len() >= 3, "{s:?}");
    }

    #[test]
    fn markdown_items_stop_at_the_next_heading_and_join_wrapped_lines() {
        let doc = "# T\n## A\n\n1. one\n   more\n2. two\n## B\n- other\n";
        assert_eq!(markdown_items(doc, "## A"), vec!["one more", "two"]);
        assert_eq!(markdown_items(doc, "## B"), vec!["other"]);
        assert!(markdown_items(doc, "## C").is_empty());
        assert_eq!(markdown_items("## A (x)\n- y\n", "## A"), vec!["y"]);
    }

    #[test]
    fn a_claim_whose_scenario_could_not_run_is_not_run_and_says_why() {
        let ran = vec![Ran {
            name: ScenarioName::Faults,
            result: Err(sdu_sil::SilError::Setup("WIP".into())),
        }];
        let (finding, cell) = claim_row(&CLAIMS[4], &ran);
        assert_eq!(finding, "faults: could not run (setup: WIP)");
        assert_eq!(cell.text, "NOT RUN");
        let (finding, cell) = claim_row(&CLAIMS[1], &ran);
        assert!(finding.contains("not checkable"));
        assert_eq!(cell.text, "not checked");
        let (finding, cell) = claim_row(&CLAIMS[3], &[]);
        assert_eq!(finding, "no scenario measures it in this run");
        assert_eq!(cell.text, "not checked");
    }

    #[test]
    fn a_claim_takes_exactly_the_criteria_tagged_with_its_objective() {
        use sdu_sil::scenario::Relation;
        let tagged = Criterion::new(
            "a wheel keeps contact",
            Relation::Above,
            0.0,
            -1.0,
            "N",
            "s",
        )
        .because("lifted")
        .objective(3);
        let other = Criterion::new("comfort", Relation::AtMost, 1.0, 9.0, "m/s²", "s");
        let outcome = sdu_sil::ScenarioOutcome {
            scenario: "twist".into(),
            mode: "reduced",
            pass: false,
            criteria: vec![tagged, other],
            metrics: Default::default(),
            notes: vec![],
            simulated_s: 1.0,
            wall_s: 1.0,
            real_time_factor: 1.0,
            runs: vec![],
        };
        let ran = vec![Ran {
            name: ScenarioName::Twist,
            result: Ok(outcome),
        }];
        let (finding, cell) = claim_row(&CLAIMS[2], &ran);
        assert!(
            finding.starts_with("twist (0/1 hold): FAIL a wheel keeps contact"),
            "{finding}"
        );
        assert!(!finding.contains("comfort"));
        assert_eq!(cell.text, Cell::pass(false).text);
        let (_, cell) = claim_row(&CLAIMS[3], &ran);
        assert_eq!(cell.text, "not checked", "no criterion of objective 4 ran");
    }

    #[test]
    fn shell_quoting() {
        assert_eq!(shell_quote("--set"), "--set");
        assert_eq!(shell_quote("a b"), "'a b'");
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
    }
}
