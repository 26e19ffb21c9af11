//! `sdu optimise`: a constrained design search over configuration keys (CMA-ES on `KEY=LO..HI`
//! boxes, choice keys enumerated), each point evaluated by the sweep's evaluators (the
//! quarter car of `sdu simulate`, or a SIL scenario), every evaluation a row of a sweep file,
//! resumable. The arguments and the summary are here; the search is `sdu_study::search`.

use crate::args::{
    RoadArg, ScenarioChoice, check_numbers, parse_concept, parse_constraint, parse_form,
    parse_frame, parse_road, scenario_list, scenario_or_all_parser,
};
use crate::output::{persist, temp_beside};
use crate::study_args::{OutFormat, out_file, out_format, stop_flag, study_failure};
use crate::{Failure, Format, GlobalOpts, load_config};
use anyhow::anyhow;
use clap::{Args, ValueEnum};
use sdu_model::CsvNumber;
use sdu_sil::scenario::ScenarioName;
use sdu_sim::{Concept, Form, FrameKind};
use sdu_study::eval::{Design, QuarterCar, Scenario};
use sdu_study::optimise::{Evaluation, Settings};
use sdu_study::search::{
    Fact, Resume, Role, Search, SearchError, Spec, constraint_text, parse_params,
};
use sdu_study::summary::{BestSoFar, Invocation};
use sdu_study::sweep::{QuarterCarSettings, SAMPLE_RATE_HZ, Subject};
use sdu_study::{Completion, Constraint, Objective, sink};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

/// Arguments of `sdu optimise`.
#[derive(Args, Debug)]
#[command(after_help = "\
Keys (--param, repeatable; any configuration key, `sdu config schema`):
  KEY=LO..HI   a real or integer key searched in [LO, HI] (inside the key's declared range;
               an integer key's values are rounded)
  KEY=a,b,c    a choice or boolean key (--evaluator sil): every combination is searched,
               each with an equal share of --max-evals
The quarter car's --concept, --form, --frame and --road lists are choices too.

The method (docs/optimise.md): CMA-ES on the continuous keys, each scaled to its box,
started at the box's centre with a step of --sigma of the box; constraints by Deb's
feasibility rules (any feasible point ranks before any infeasible one, infeasible ones by
their violation); a point outside the box is evaluated at its projection. A generation's
points are evaluated in parallel (--jobs); the rows, their order and the result depend on
--seed only, not on the number of threads. A SIL point runs with --sil-seed (as `sdu sil
--seed`), the same for every point, so `sdu sil --scenario NAME --set KEY=VALUE ...` at the
reported point gives the reported figures (the summary prints that command).

Output (--out): every evaluation as a row of a sweep file (CSV with the `# sdu-sweep` first
line, or --out FILE.parquet): run, the choices, the keys, status (ok or the error), every
metric (the sweep's columns: `sdu sweep --help`). The first line also carries the search's
facts: optimise=1 seed=S objective=min:METRIC constraints=C;C box=KEY:LO..HI;... eval=HASH
(a Parquet file: sdu-sweep.optimise.* metadata). `sdu sweep merge FILE.csv --out x.parquet`
reads it. While it runs, the rows so far are written to --out every few seconds, marked
state=interrupted. An existing --out is replaced (with --resume, after its rows are read).

Resume (--resume [FILE], default --out): the search runs again from its start and every
point whose row is in FILE (a CSV) is taken from it instead of being evaluated, so the rows
and the best are those of an uninterrupted search with the same arguments, and only the
points after FILE's last row are evaluated (a larger --max-evals goes on with the same
search). FILE must be this search's: other keys, --seed, --objective/--maximize,
--constraint, boxes, configuration or evaluator options are refused (exit 2), naming what
differs.

Exit codes: 0 a feasible best point was found; 1 no evaluated point meets every constraint
(the least infeasible is reported), or every evaluation failed, or a file could not be
written; 2 bad input; 130 interrupted by SIGINT/SIGTERM (the rows so far kept in --out,
marked interrupted; --resume goes on from them). A failed evaluation is a row with its
error (status), ranked after every other; it alone does not make the exit code 1.

Examples:
  sdu optimise --concept coilover --frame 2dof --road bump \\
      --param strut.coilover.stiffness_n_per_m=20000..60000 \\
      --objective peak_body_acceleration_m_s2 --constraint max_stroke_m<=0.02 \\
      --max-evals 80 --out coil.csv
  sdu optimise --evaluator sil --scenario bump \\
      --param strut.oleo.orifice_radius_m=0.0015..0.004 --param plunger.travel_m=0.001..0.004 \\
      --objective oleo_peak_body_az_fl_m_s2 \\
      --constraint oleo_min_contact_fl_n>0 --constraint oleo_min_contact_rl_n>0 \\
      --max-evals 60 --out bump-opt.csv
  sdu optimise --evaluator design --param drive.controller.torque_limit_n_m=1..14 --maximize \
      --objective check.gearbox.motor_peak_torque.demand \
      --constraint check.gearbox.motor_peak_torque.margin_pct>=0 --out torque.csv
  sdu optimise ... --out bump-opt.csv --resume        (after an interrupt, or with more --max-evals)")]
pub struct OptimiseArgs {
    /// Searched key, KEY=LO..HI or KEY=a,b,c (repeatable).
    // Text: what the values are depends on the key's declared type (a numeric key's box, a
    // choice or boolean key's names) and on the evaluator (a quarter-car search takes
    // numeric keys only), so `sdu_study::search::parse_params` reads it with both.
    #[arg(long = "param", value_name = "KEY=LO..HI", required = true)]
    pub params: Vec<String>,
    /// Metric to optimise (minimised; see --maximize): a metric of the evaluations.
    // Text: the metrics are the evaluator's columns, known once its subject is.
    #[arg(long, value_name = "METRIC", required = true)]
    pub objective: String,
    /// Maximise the objective instead.
    #[arg(long)]
    pub maximize: bool,
    /// Constraint, METRIC<=VALUE (also >=, <, >; repeatable).
    #[arg(long = "constraint", value_name = "METRIC<=VALUE", value_parser = parse_constraint)]
    pub constraints: Vec<Constraint>,
    /// What evaluates a point: simulate (the quarter car of `sdu simulate`), sil (a SIL
    /// scenario, --scenario) or design (the design tools' figures and rating checks);
    /// default sil with --scenario, else simulate.
    #[arg(long, value_enum)]
    pub evaluator: Option<EvaluatorKind>,
    /// The SIL scenario of --evaluator sil (the names: `sdu sil --help`); its criteria and
    /// metrics are the columns. A comma-separated list (or `all`) runs each at every point,
    /// each figure named `SCENARIO.FIGURE` beside the totals `pass` and `criteria_held`.
    #[arg(long, value_name = "NAME[,NAME...]|all", value_delimiter = ',', value_parser = scenario_or_all_parser(), ignore_case = true)]
    pub scenario: Vec<ScenarioChoice>,
    /// With --scenario: the full-length scenario (default: the reduced form).
    #[arg(long)]
    pub full: bool,
    /// Seed of every SIL run (sensor noise, pot errors), as `sdu sil --seed`.
    #[arg(long, default_value_t = 1)]
    pub sil_seed: u64,
    /// Concept(s) of --evaluator simulate, comma separated.
    #[arg(long, value_delimiter = ',', value_parser = parse_concept())]
    pub concept: Vec<Concept>,
    /// Model form(s) of --evaluator simulate (default physical).
    #[arg(long, value_delimiter = ',', value_parser = parse_form())]
    pub form: Vec<Form>,
    /// Frame(s) of --evaluator simulate (default 2dof).
    #[arg(long, value_delimiter = ',', value_parser = parse_frame())]
    pub frame: Vec<FrameKind>,
    /// Floor(s) of --evaluator simulate (see `sdu simulate --help`; default bump).
    #[arg(long, value_delimiter = ',', value_parser = parse_road)]
    pub road: Vec<RoadArg>,
    /// Travel speed [m/s] of --evaluator simulate; default `vehicle.max_speed_m_s`.
    #[arg(long, allow_negative_numbers = true)]
    pub speed: Option<f64>,
    /// Simulated time per point \[s\] of --evaluator simulate (default 3).
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Sample rate \[Hz\] of the physical oleo's plant metrics (--evaluator simulate; default 10 kHz).
    #[arg(long, allow_negative_numbers = true)]
    pub sample_rate: Option<f64>,
    /// Integrator relative tolerance of --evaluator simulate (default 1e-8).
    #[arg(long, allow_negative_numbers = true)]
    pub rtol: Option<f64>,
    /// The most evaluations (shared equally by the choice combinations; the last generation
    /// may pass it by a few).
    #[arg(long, default_value_t = 200)]
    pub max_evals: usize,
    /// Seed of the search.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Points per generation (default CMA-ES's, 4 + ⌊3 ln n⌋ for n continuous keys).
    #[arg(long)]
    pub population: Option<usize>,
    /// Initial step, as a fraction of each key's box.
    #[arg(long, default_value_t = 0.3, allow_negative_numbers = true)]
    pub sigma: f64,
    /// Worker threads (default: all cores, or RAYON_NUM_THREADS).
    #[arg(long, visible_alias = "threads")]
    pub jobs: Option<usize>,
    /// Output file: CSV, or Apache Parquet when its name ends in .parquet (see --out-format).
    #[arg(long, required = true)]
    pub out: PathBuf,
    /// Format of --out: csv (default) or parquet; needed only when the name ends in neither
    /// .csv nor .parquet, and refused when it contradicts the name's extension.
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub out_format: Option<OutFormat>,
    /// Resume from the rows of FILE (a CSV or Parquet file this search wrote; default --out): those points
    /// are not evaluated again.
    #[arg(long, value_name = "FILE")]
    pub resume: Option<Option<PathBuf>>,
    /// No progress bar.
    #[arg(long, visible_alias = "quiet")]
    pub no_progress: bool,
    /// Format of the summary on stdout.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

/// What evaluates a point.
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum EvaluatorKind {
    /// The quarter car (`sdu simulate`'s model and metrics).
    Simulate,
    /// A SIL scenario (`sdu sil`'s twin, controller, criteria and metrics).
    Sil,
    /// The design tools (`sdu design all --method physical`): every calculation's figures
    /// (`CALC.ROW`) and every rating check (`check.KEY.demand|capacity|margin_pct|pass`,
    /// `checks_failed`, `pass`).
    Design,
}

/// A search that cannot be set up, resumed or written, as the user sees it: each refusal
/// names the option it came from.
fn search_failure(e: SearchError) -> Failure {
    match e {
        SearchError::Study(e) => study_failure(e),
        SearchError::UnknownMetric { ref role, .. } => {
            let flag = match role {
                Role::Objective => "--objective".to_string(),
                Role::Constraint(c) => format!("--constraint {c}"),
            };
            Failure::input(anyhow!("{flag}: {e}"))
        }
        SearchError::Resume { .. } => Failure::input(anyhow!("--resume {e}")),
        SearchError::Mismatch { what, .. } => {
            let flags = match what {
                Fact::Keys | Fact::Box => "--param",
                Fact::Seed => "--seed",
                Fact::Objective => "--objective, --maximize",
                Fact::Constraints => "--constraint",
                Fact::Configuration => "--config, --set",
                Fact::Evaluator => {
                    "--evaluator, --scenario, --full, --sil-seed, --concept, --form, --frame, \
                     --road, --speed, --duration, --sample-rate, --rtol"
                }
                Fact::Settings => "--sigma, --population, the choices' values",
            };
            Failure::input(anyhow!(
                "--resume: {e}; give this search's {flags} or another --out (without --resume)"
            ))
        }
    }
}

/// The evaluator's subject and the quarter car's run options from the arguments.
fn subject(a: &OptimiseArgs) -> Result<(Subject, QuarterCarSettings, bool), Failure> {
    let kind = a.evaluator.unwrap_or(if !a.scenario.is_empty() {
        EvaluatorKind::Sil
    } else {
        EvaluatorKind::Simulate
    });
    let q = QuarterCarSettings {
        speed_m_s: a.speed,
        duration_s: a.duration.unwrap_or(3.0),
        sample_rate_hz: a.sample_rate,
        rtol: a.rtol.unwrap_or(1e-8),
    };
    let qc_flags = [
        ("--concept", !a.concept.is_empty()),
        ("--form", !a.form.is_empty()),
        ("--frame", !a.frame.is_empty()),
        ("--road", !a.road.is_empty()),
        ("--speed", a.speed.is_some()),
        ("--duration", a.duration.is_some()),
        ("--sample-rate", a.sample_rate.is_some()),
        ("--rtol", a.rtol.is_some()),
    ];
    match kind {
        EvaluatorKind::Design => {
            if let Some((flag, _)) = qc_flags.iter().find(|(_, given)| *given) {
                return Err(Failure::input(anyhow!(
                    "{flag} applies to --evaluator simulate (the quarter car), not to the design tools"
                )));
            }
            if !a.scenario.is_empty() || a.full {
                return Err(Failure::input(anyhow!(
                    "--scenario and --full apply to --evaluator sil, not to the design tools"
                )));
            }
            Ok((
                Subject::Design(Design {
                    choices: Vec::new(),
                    simulate_bump: true,
                }),
                q,
                true,
            ))
        }
        EvaluatorKind::Sil => {
            if let Some((flag, _)) = qc_flags.iter().find(|(_, given)| *given) {
                return Err(Failure::input(anyhow!(
                    "{flag} applies to --evaluator simulate (the quarter car); a SIL scenario \
                     runs its own twin and floor"
                )));
            }
            if a.scenario.is_empty() {
                return Err(Failure::input(anyhow!(
                    "--evaluator sil needs --scenario NAME; valid: {}",
                    ScenarioName::ALL.map(|s| s.name()).join(", ")
                )));
            }
            let names =
                scenario_list("--scenario", &a.scenario).map_err(|e| Failure::input(anyhow!(e)))?;
            Ok((
                Subject::Scenario(Scenario {
                    names,
                    full: a.full,
                    seed: a.sil_seed,
                    choices: Vec::new(),
                }),
                q,
                true,
            ))
        }
        EvaluatorKind::Simulate => {
            if !a.scenario.is_empty() || a.full {
                return Err(Failure::input(anyhow!(
                    "--scenario and --full apply to --evaluator sil"
                )));
            }
            if a.concept.is_empty() {
                return Err(Failure::input(anyhow!(
                    "--evaluator simulate needs --concept ({}; a list is searched as a choice)",
                    Concept::ALL.map(Concept::name).join(", ")
                )));
            }
            fn or<T: Clone>(v: &[T], d: T) -> Vec<T> {
                if v.is_empty() { vec![d] } else { v.to_vec() }
            }
            let bump = parse_road("bump")
                .map_err(|e| Failure::run(anyhow!("internal: the default floor: {e}")))?;
            let (frames, road) = (or(&a.frame, FrameKind::TwoDof), or(&a.road, bump));
            let concepts = a.concept.clone();
            let forms = or(&a.form, Form::Physical);
            let physical_oleo =
                concepts.contains(&Concept::Oleo) && forms.contains(&Form::Physical);
            if a.sample_rate.is_some() && !physical_oleo {
                return Err(Failure::input(anyhow!(
                    "--sample-rate has no effect here: it applies only to the physical oleo's \
                     plant metrics (--concept oleo --form physical)"
                )));
            }
            check_numbers(
                q.speed_m_s.unwrap_or(1.0),
                q.duration_s,
                a.sample_rate.unwrap_or(SAMPLE_RATE_HZ),
                q.rtol,
            )?;
            Ok((
                Subject::QuarterCar(QuarterCar {
                    concepts,
                    forms,
                    frames,
                    roads: road.iter().map(|r| r.spec.clone()).collect(),
                    road_names: road.iter().map(|r| r.text.trim().to_string()).collect(),
                    speed_m_s: a.speed,
                    duration_s: q.duration_s,
                    sample_rate_hz: a.sample_rate.unwrap_or(SAMPLE_RATE_HZ),
                    rtol: q.rtol,
                }),
                q,
                false,
            ))
        }
    }
}

/// Write `rows` to `out` (through a temporary file beside it), marked `completion`.
fn write_rows(
    search: &Search,
    rows: &[Evaluation],
    format: sink::OutFormat,
    out: &Path,
    completion: Completion,
) -> anyhow::Result<()> {
    let mut tmp = temp_beside(out)?;
    search
        .write(
            &search.layout(),
            rows,
            format,
            tmp.as_file_mut(),
            completion,
        )
        .map_err(|e| {
            anyhow!(
                "cannot write {}: {}",
                out.display(),
                sdu_study::search::sink_text(&e)
            )
        })?;
    persist(tmp, out)
}

/// Run `sdu optimise`.
pub fn run(g: &GlobalOpts, a: &OptimiseArgs) -> Result<(), Failure> {
    let base = load_config(g)?;
    let (mut subject, quarter_car, scenario) = subject(a)?;
    let (continuous, choices) = parse_params(&a.params, scenario).map_err(study_failure)?;
    if let Some(c) = subject.choices_mut() {
        *c = choices;
    }
    let constraints = a.constraints.clone();
    if a.max_evals == 0 {
        return Err(Failure::input(anyhow!(
            "--max-evals 0: the search needs at least 1 evaluation"
        )));
    }
    if !(a.sigma > 0.0 && a.sigma <= 1.0) {
        return Err(Failure::input(anyhow!(
            "--sigma {}: the initial step is a fraction of the box, in (0, 1]",
            a.sigma
        )));
    }
    if a.population.is_some_and(|p| p < 2) {
        return Err(Failure::input(anyhow!(
            "--population: at least 2 points per generation"
        )));
    }
    let format = out_format(a.out_format, &a.out)?;
    // --out is checked (a directory, a directory that cannot be written) before any work.
    drop(out_file(&a.out)?);
    crate::output::check_outputs(
        g,
        &[("--out", Some(&a.out), crate::output::OutKind::File)],
        &[],
    )?;
    let spec = Spec {
        subject,
        quarter_car,
        sil_seed: a.sil_seed,
        continuous,
        objective: Objective {
            metric: a.objective.trim().to_string(),
            maximize: a.maximize,
        },
        constraints: constraints.clone(),
        settings: Settings {
            seed: a.seed,
            max_evals: a.max_evals,
            population: a.population,
            sigma: a.sigma,
            ..Settings::default()
        },
    };
    let mut search = Search::new(&base, spec).map_err(search_failure)?;
    let resume = match &a.resume {
        None => None,
        Some(p) => Some(
            search
                .read_resume_file(p.as_ref().unwrap_or(&a.out))
                .map_err(search_failure)?,
        ),
    };
    search
        .columns(resume.as_ref().map(Resume::metrics))
        .map_err(search_failure)?;

    let stop = stop_flag()?;
    let bar = if a.no_progress {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::with_draw_target(
            Some(a.max_evals as u64),
            indicatif::ProgressDrawTarget::stderr(),
        );
        if let Ok(st) = indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} evaluations  {msg}  eta {eta}",
        ) {
            b.set_style(st);
        }
        b
    };
    // The rows so far, written to --out every few seconds (marked interrupted) so that a
    // killed search can be resumed.
    let mut so_far: Vec<Evaluation> = Vec::new();
    let mut last_write = Instant::now();
    let mut checkpoint_error: Option<anyhow::Error> = None;
    let mut best_so_far = BestSoFar::new(&search);
    let ran = search
        .run(resume.as_ref(), a.jobs, &mut |rows, evaluated| {
            best_so_far.offer(rows);
            so_far.extend_from_slice(rows);
            bar.set_position(so_far.len() as u64);
            bar.set_message(format!(
                "{evaluated} run, best {}",
                best_so_far
                    .value()
                    .map_or("none feasible".into(), |b| format!("{b:.6}"))
            ));
            if last_write.elapsed() >= Duration::from_secs(5) && checkpoint_error.is_none() {
                let n = so_far.len() as u64;
                if let Err(e) = write_rows(
                    &search,
                    &so_far,
                    format,
                    &a.out,
                    Completion::Interrupted { next: n },
                ) {
                    checkpoint_error = Some(e);
                }
                last_write = Instant::now();
            }
            !stop.load(Ordering::Relaxed)
        })
        .map_err(search_failure)?;
    bar.finish_and_clear();
    if let Some(e) = checkpoint_error {
        return Err(Failure::run(e));
    }
    let outcome = &ran.outcome;
    let n = outcome.evaluations.len();
    if outcome.stopped {
        write_rows(
            &search,
            &outcome.evaluations,
            format,
            &a.out,
            Completion::Interrupted { next: n as u64 },
        )
        .map_err(Failure::run)?;
        return Err(Failure::interrupted(anyhow!(
            "interrupted (SIGINT/SIGTERM): the {n} evaluations so far are kept in {} (marked \
             state=interrupted); run the same command with --resume to go on",
            a.out.display()
        )));
    }
    write_rows(
        &search,
        &outcome.evaluations,
        format,
        &a.out,
        Completion::Complete,
    )
    .map_err(Failure::run)?;
    let summary = search.summary(&outcome.evaluations, outcome.best);
    let how = Invocation {
        config: g.config.as_deref(),
        sets: &g.set,
        speed_m_s: a.speed,
        duration_s: a.duration,
        sample_rate_hz: a.sample_rate,
        rtol: a.rtol,
    };
    let reproduction = outcome
        .best
        .map(|b| search.reproduction(&how, &outcome.evaluations[b.index]));
    let failed = summary.failed;
    match a.format {
        Format::Json => {
            let best_json = summary.best.as_ref().map(|p| {
                let choices: serde_json::Map<String, serde_json::Value> = p
                    .choices
                    .iter()
                    .map(|c| (c.name.clone(), c.value.clone().into()))
                    .collect();
                let params: serde_json::Map<String, serde_json::Value> = p
                    .params
                    .iter()
                    .map(|(b, v)| (b.key.clone(), (*v).into()))
                    .collect();
                let cons: Vec<serde_json::Value> = p
                    .constraints
                    .iter()
                    .map(|c| {
                        serde_json::json!({
                            "constraint": c.text,
                            "metric": c.metric,
                            "value": c.value,
                            "bound": c.bound,
                            "margin": c.margin,
                            "holds": c.holds,
                        })
                    })
                    .collect();
                serde_json::json!({
                    "run": p.run,
                    "feasible": p.feasible,
                    "objective": p.objective,
                    "choices": choices,
                    "params": params,
                    "constraints": cons,
                    "reproduce": reproduction,
                })
            });
            let v = serde_json::json!({
                "evaluator": summary.evaluator,
                "scenario": summary.scenario,
                "evaluations": n,
                "evaluated": ran.evaluated,
                "resumed": ran.resumed,
                "failed": failed,
                "max_evals": a.max_evals,
                "seed": a.seed,
                "threads": ran.threads,
                "elapsed_s": ran.elapsed_s,
                "out": a.out.display().to_string(),
                "out_format": format.name(),
                "objective": {"metric": search.spec.objective.metric, "maximize": a.maximize},
                "constraints": constraints.iter().map(constraint_text).collect::<Vec<_>>(),
                "best": best_json,
            });
            outln!(
                "{}",
                serde_json::to_string_pretty(&v).map_err(Failure::run)?
            );
        }
        Format::Text | Format::Markdown => {
            let md = a.format == Format::Markdown;
            outln!(
                "optimise: {n} evaluations ({} run, {} read from the resume file) on {} \
                 thread(s) in {:.2} s; {failed} failed → {}",
                ran.evaluated,
                ran.resumed,
                ran.threads,
                ran.elapsed_s,
                a.out.display()
            );
            match &summary.best {
                None => outln!("no evaluation succeeded"),
                Some(p) => {
                    outln!(
                        "best: run {} ({}), {} {} = {}",
                        p.run,
                        if p.feasible {
                            "feasible"
                        } else {
                            "NOT feasible: the least infeasible"
                        },
                        if a.maximize { "max" } else { "min" },
                        search.spec.objective.metric,
                        CsvNumber(p.objective)
                    );
                    let rows: Vec<Vec<String>> = p.rows().into_iter().map(Vec::from).collect();
                    if md {
                        let table = crate::output::table(true, &["", "value", ""], &rows);
                        out!("{table}");
                    } else {
                        let w = rows.iter().map(|r| r[0].chars().count()).max().unwrap_or(0);
                        for r in &rows {
                            outln!("  {:<w$}  {}  {}", r[0], r[1], r[2]);
                        }
                    }
                    if let Some(r) = &reproduction {
                        outln!("reproduce: {r}");
                    }
                }
            }
        }
    }
    match outcome.best {
        Some(b) if b.feasible => Ok(()),
        Some(_) => Err(Failure::run(anyhow!(
            "no evaluated point meets every constraint (the least infeasible is shown); widen \
             the boxes, loosen the constraints or give more --max-evals"
        ))),
        None => Err(Failure::run(anyhow!(
            "every evaluation failed (see the status column of {})",
            a.out.display()
        ))),
    }
}
