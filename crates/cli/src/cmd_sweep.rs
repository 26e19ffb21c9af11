//! `sdu sweep`: grid or seeded random sweeps over configuration keys × concepts, forms,
//! frames and floors, on all cores, streamed to one CSV (or Parquet file); `sdu sweep merge`
//! joins CSV shards. The arguments and the summary are here; the sweep is `sdu-study`.

use crate::args::{
    Given, RoadArg, check_numbers, given, parse_concept, parse_constraint, parse_form, parse_frame,
    parse_road, parse_shard, scenario_parser,
};
use crate::output::{persist, temp_beside};
use crate::study_args::{
    OutFormat, non_empty, out_file, out_format, stop_flag, study_failure, sweep_failure,
};
use crate::{Failure, Format, GlobalOpts, load_config};
use anyhow::anyhow;
use clap::{Args, Subcommand};
use sdu_sil::scenario::ScenarioName;
use sdu_sim::{Concept, Form, FrameKind};
use sdu_study::best::BestTable;
use sdu_study::eval::{Design, QuarterCar, Scenario};
use sdu_study::sink::{self, ParquetMerge};
use sdu_study::sweep::{Best, Output, QuarterCarSettings, SAMPLE_RATE_HZ, Subject, Sweep};
use sdu_study::{
    self as sweep, Completion, Constraint, Executed, Objective, Sampling, Shard, ShardHeader,
    ShardSpec, SweepId,
};
use std::io::{BufReader, BufWriter};
use std::path::{Path, PathBuf};

/// `--scenario`'s help: the scenarios from `ScenarioName::ALL`.
fn scenario_arg_help() -> String {
    let names: Vec<&str> = ScenarioName::ALL.iter().map(|n| n.name()).collect();
    format!(
        "Sweep a SIL scenario (the full-vehicle twin with the controller: {}) instead of the quarter car: its criteria and metrics are the columns, choice and boolean keys may be swept (`--param control.damping.law=passive,on-off-skyhook`), each run seeded from its run id (`--seed`).",
        names.join(", ")
    )
}

/// Arguments of `sdu sweep`.
#[derive(Args, Debug)]
#[command(
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true,
    after_help = "\
Parameters (--param, repeatable): any configuration key (`sdu config schema`):
  KEY=LO..HI:N   N points from LO to HI (grid) or uniform in [LO, HI] (--random)
  KEY=A,B,C      these values (grid) or a uniform choice (--random)
Categories (comma lists, crossed with the parameters): --concept, --form, --frame, --road.

Output: a CSV whose first line is a comment that identifies it,
  # sdu-sweep format=1 sweep=<16 hex> config=<16 hex> shard=I/N runs=A..B total=T state=complete
(skip it: pandas `read_csv(f, skiprows=1)`, pyarrow `ReadOptions(skip_rows=1)`), then the
header and one row per run, in run order: run, the categories, the parameters, status (ok
or the error), then every metric of `sdu simulate` (SI, unit in the name). `sweep` is a
hash of everything that determines the runs (parameters, sampling and seed, categories,
run options, the whole configuration, the sdu version), `config` of the configuration
alone; runs=A..B are runs A to B-1.
Results stream to the file as they complete; memory does not grow with the run count.
--out is checked before the first run (a directory, or a missing directory, is refused).

Parquet: --out FILE.parquet (or --out-format parquet for a name ending in neither .csv
nor .parquet) writes the same table as Apache Parquet: run unsigned INT64 (Arrow UInt64);
concept, form, frame, road, status STRING (Utf8); parameters and metrics DOUBLE (Float64),
NaN where the CSV cell is empty (no nulls). The first line's facts go in the file's key-value metadata: sdu-sweep.header (the
CSV's first line), sdu-sweep.sweep, .shard, .runs, .total, .state (complete or
interrupted), .done (the runs held), .config (the configuration's hash), .format,
.sdu_version. A contradiction (--out-format csv --out x.parquet) is refused. CSV is the
default; `sweep merge` takes CSV shards and writes CSV or, with --out FILE.parquet, this
same Parquet file (docs/design.md, `## sdu sweep`).

SIGINT/SIGTERM: the sweep stops after the runs in progress, writes the finished rows (a
gapless prefix of the runs) to --out with `state=interrupted done=A..C` in its first line
(a Parquet file: a valid file, sdu-sweep.state=interrupted in its metadata), removes its
temporary file and exits 130.

Threads: all cores by default; --threads N or RAYON_NUM_THREADS=N.
Several machines: run `--shard I/N` (1-based) on each, or under a job scheduler
`--shard auto/N`, the shard from the task's index: a Slurm job array (`sbatch
--array=0-(N-1)` or `1-N`; SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN, the array's task
count must be N) or a Kubernetes Indexed Job (JOB_COMPLETION_INDEX, 0-based, completions N);
a missing or bad variable is bad input. Then `sdu sweep merge shard-*.csv --out all.csv`
(or --out all.parquet); the merge equals the unsharded sweep, byte for byte, or is
refused (`sdu sweep merge --help`). docs/cluster.md: sbatch and Kubernetes examples, sizing.

Exit codes: 0 every run ok; 1 some run failed (its row says why); 2 bad input; 130
interrupted (the finished rows are kept, marked).

Examples:
  sdu sweep --concept coilover --frame 1dof \\
      --param strut.coilover.stiffness_n_per_m=20000..60000:50 \\
      --param strut.coilover.damping_n_s_per_m=500..3000:20 --out sweep.csv \\
      --objective peak_body_acceleration_m_s2 --constraint max_stroke_m<=0.01
  sdu sweep --concept oleo --random 2000 --seed 1 \\
      --param strut.oleo.orifice_radius_m=0.002..0.01:2 --out oleo.csv --shard 1/4
  sdu sweep merge oleo-1.csv oleo-2.csv oleo-3.csv oleo-4.csv --out oleo.csv"
)]
pub struct SweepArgs {
    /// `merge`: join shard CSVs.
    #[command(subcommand)]
    pub cmd: Option<SweepCmd>,
    #[command(flatten)]
    pub run: SweepRunArgs,
}

/// `sdu sweep merge`.
#[derive(Subcommand, Debug)]
pub enum SweepCmd {
    /// Join the shard CSVs (not Parquet files) of one sweep into the CSV, or the Parquet file, of the whole sweep (byte for byte what the unsharded sweep writes).
    Merge(MergeArgs),
}

/// The help text after the options of `sdu sweep merge`.
fn merge_help() -> String {
    format!(
        "\
The shards (any order) must be complete shards of one sweep that together hold every run
exactly once; the merge streams them row by row into --out: a CSV, or Apache Parquet when
its name ends in .parquet (or --out-format parquet; the same rules as `sdu sweep`), the
file the unsharded `sdu sweep --out FILE.parquet` writes (its columns and types from the
shards' column header, every number read back exactly, an empty cell as NaN — the CSV
writes ±∞ so too —, the metadata from their first line). Refused (exit 2, --out not
written: an existing one is kept), naming the file, the line and the run indices:
  - a file that is not a sweep CSV (no `# sdu-sweep` first line), a Parquet file (merge
    takes CSV shards), a directory, text that is not UTF-8, a line longer than {max}
    bytes (1 MiB; sweep rows are a few hundred);
  - shards of different sweeps (another `sweep=` hash: other parameters, sampling, seed,
    categories, run options, configuration or sdu version);
  - a missing shard (runs in no file), a duplicate (runs in two files), an interrupted
    shard (`state=interrupted`);
  - a truncated shard: fewer rows than its first line promises, a row cut off (too few
    fields, or no line end), rows out of order;
  - for Parquet only: a cell that is not a number where the column is one, a column that
    is neither a category nor a configuration key of this sdu, a first line without
    `config=` (a shard of an older sdu: merge it to CSV).

Exit codes: 0 merged; 1 a file could not be read or written; 2 bad input (above); 130
interrupted by SIGINT/SIGTERM (--out not written, no temporary file left).

Examples:
  sdu sweep merge oleo-1.csv oleo-2.csv oleo-3.csv oleo-4.csv --out oleo.csv
  sdu sweep merge oleo-*.csv --out oleo.parquet",
        max = sweep::MAX_ROW_BYTES
    )
}

/// Arguments of `sdu sweep merge`.
#[derive(Args, Debug)]
#[command(after_help = merge_help())]
pub struct MergeArgs {
    /// Shard CSVs, any order.
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// Merged file: CSV, or Apache Parquet when its name ends in .parquet (see --out-format).
    #[arg(long)]
    pub out: PathBuf,
    /// Format of --out: csv (default) or parquet; needed only when the name ends in neither
    /// .csv nor .parquet, and refused when it contradicts the name's extension.
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub out_format: Option<OutFormat>,
}

/// Arguments of a sweep run.
#[derive(Args, Debug)]
pub struct SweepRunArgs {
    /// Swept parameter, KEY=LO..HI:N or KEY=A,B,C (repeatable).
    // Text: what the values are depends on the key's declared type (a real, integer, choice
    // or boolean key) and on --scenario (a quarter-car sweep takes numeric keys only), so
    // `sdu_study::sweep::plan_params` reads it with both, naming the argument.
    #[arg(long = "param", value_name = "KEY=RANGE")]
    pub params: Vec<String>,
    /// Concept(s), comma separated.
    #[arg(long, required_unless_present_any = ["scenario", "design"], value_delimiter = ',', value_parser = parse_concept())]
    pub concept: Vec<Concept>,
    /// Sweep the design tools instead of the quarter car (`sdu design all --method
    /// physical` at each point): every calculation's figures (`CALC.ROW`, e.g.
    /// `divider.v_out_max`) and every rating check (`check.KEY.demand`, `.capacity`,
    /// `.margin_pct`, `.pass`: 1 PASS, 0 FAIL, NaN NOT CHECKABLE), `checks_failed` and `pass`
    /// are the columns; choice and boolean keys may be swept.
    #[arg(
        long,
        conflicts_with_all = ["concept", "form", "frame", "road", "speed", "duration", "sample_rate", "rtol", "scenario"]
    )]
    pub design: bool,
    /// Sweep a SIL scenario instead of the quarter car (the help lists them from
    /// `ScenarioName::ALL`).
    #[arg(
        long,
        value_name = "NAME",
        help = scenario_arg_help(),
        value_parser = scenario_parser(),
        ignore_case = true,
        conflicts_with_all = ["concept", "form", "frame", "road", "speed", "duration", "sample_rate", "rtol"]
    )]
    pub scenario: Option<ScenarioName>,
    /// With --scenario: the full-length scenario (default: the reduced form, the same criteria).
    #[arg(long, requires = "scenario")]
    pub full: bool,
    /// Model form(s).
    #[arg(long, value_delimiter = ',', default_value = "physical", value_parser = parse_form())]
    pub form: Vec<Form>,
    /// Frame(s).
    #[arg(long, value_delimiter = ',', default_value = "2dof", value_parser = parse_frame())]
    pub frame: Vec<FrameKind>,
    /// Floor(s), comma separated (see `sdu simulate --help`).
    #[arg(long, value_delimiter = ',', default_value = "bump", value_parser = parse_road)]
    pub road: Vec<RoadArg>,
    /// Seeded random sweep of N points (per category combination) instead of the grid.
    #[arg(long, value_name = "N")]
    pub random: Option<u64>,
    /// Seed of --random.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Run one slice I/N of the sweep (1-based), or auto/N: I from the job scheduler's
    /// task index (SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN, or JOB_COMPLETION_INDEX).
    #[arg(long, value_name = "I/N|auto/N", value_parser = parse_shard)]
    pub shard: Option<ShardSpec>,
    /// Output file: CSV, or Apache Parquet when its name ends in .parquet (see --out-format).
    #[arg(long, required = true)]
    pub out: Option<PathBuf>,
    /// Format of --out: csv (default) or parquet; needed only when the name ends in neither
    /// .csv nor .parquet, and refused when it contradicts the name's extension.
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub out_format: Option<OutFormat>,
    /// Metric to optimise for the best-runs table (minimised; see --maximize).
    // Text: the metrics are the sweep's columns, known once its subject is (the quarter
    // car's found present by probe runs, a scenario's criteria and metrics).
    #[arg(long, value_name = "METRIC")]
    pub objective: Option<String>,
    /// Maximise the objective instead.
    #[arg(long)]
    pub maximize: bool,
    /// Constraint on the best runs, METRIC<=VALUE (also >=, <, >; repeatable).
    #[arg(long = "constraint", value_name = "METRIC<=VALUE", value_parser = given(parse_constraint))]
    pub constraints: Vec<Given<Constraint>>,
    /// How many best runs to print.
    #[arg(long, default_value_t = 10)]
    pub top: usize,
    /// Travel speed [m/s]; default each run's `vehicle.max_speed_m_s`.
    #[arg(long, allow_negative_numbers = true)]
    pub speed: Option<f64>,
    /// Simulated time per run \[s\].
    #[arg(long, default_value_t = 3.0, allow_negative_numbers = true)]
    pub duration: f64,
    /// Sample rate \[Hz\] of the record the physical oleo's plant metrics are read from (final
    /// stroke, gas masses, reservoir pressure, stepper alarm); default 10 kHz. No other
    /// metric reads samples (they come from the integration), so it is refused unless the
    /// sweep has a physical oleo.
    #[arg(long, allow_negative_numbers = true)]
    pub sample_rate: Option<f64>,
    /// Integrator relative tolerance.
    #[arg(long, default_value_t = 1e-8, allow_negative_numbers = true)]
    pub rtol: f64,
    /// Worker threads (default: all cores, or RAYON_NUM_THREADS).
    #[arg(long)]
    pub threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    pub no_progress: bool,
    /// Format of the summary on stdout.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

/// Run `sdu sweep`.
pub fn run(g: &GlobalOpts, a: &SweepArgs) -> Result<(), Failure> {
    match &a.cmd {
        Some(SweepCmd::Merge(m)) => merge(g, m),
        None => sweep_run(g, &a.run),
    }
}

fn merge(g: &GlobalOpts, m: &MergeArgs) -> Result<(), Failure> {
    let format = out_format(m.out_format, &m.out)?;
    drop(out_file(&m.out)?);
    let shards: Vec<(&str, Option<&Path>)> = m
        .inputs
        .iter()
        .map(|p| ("a shard", Some(p.as_path())))
        .collect();
    crate::output::check_outputs(
        g,
        &[("--out", Some(&m.out), crate::output::OutKind::File)],
        &shards,
    )?;
    let mut inputs = Vec::new();
    for p in &m.inputs {
        if p.is_dir() {
            return Err(Failure::input(anyhow!(
                "{}: is a directory; give the shard CSV files (e.g. {}/shard-*.csv)",
                p.display(),
                p.display()
            )));
        }
        let mut f = sdu_files::open_input(p)
            .map_err(|e| Failure::input(anyhow!("cannot read {}: {e}", p.display())))?;
        if sink::is_parquet(&mut f) {
            return Err(Failure::input(anyhow!(
                "{}: is a Parquet file; `sdu sweep merge` takes the CSV shards (write them with \
                 --out shard-I.csv)",
                p.display()
            )));
        }
        inputs.push((p.display().to_string(), BufReader::new(f)));
    }
    let stop = stop_flag()?;
    // A temporary file beside the output, renamed over it only when the merge succeeded;
    // removed on every error and on an interrupt (when dropped).
    let mut tmp = out_file(&m.out)?;
    let res = match format {
        sink::OutFormat::Csv => sweep::merge(inputs, BufWriter::new(tmp.as_file_mut()), &stop),
        sink::OutFormat::Parquet => sweep::merge_into(
            inputs,
            &mut ParquetMerge::new(tmp.as_file_mut(), sdu_study::sweep::column_kind),
            &stop,
        ),
    };
    let st = match res {
        Ok(st) => st,
        Err(e) => {
            return Err(match e {
                sweep::SweepError::Io { .. } => Failure::run(e),
                sweep::SweepError::Interrupted => {
                    Failure::interrupted(anyhow!("{e}; {} not written", m.out.display()))
                }
                other => Failure::input(other),
            });
        }
    };
    persist(tmp, &m.out).map_err(Failure::run)?;
    outln!(
        "merged {} file(s): {} of sweep {} → {}",
        st.files,
        sweep::runs_text(&(0..st.rows)),
        st.sweep,
        m.out.display()
    );
    Ok(())
}

/// Keep the finished rows of an interrupted sweep: `header` (marked interrupted) and the
/// rows of `tmp` after its first `skip` bytes (its own first line) go to `out` through a
/// second temporary file; both temporary files are gone afterwards.
fn keep_interrupted(
    mut tmp: tempfile::NamedTempFile,
    skip: u64,
    header: &ShardHeader,
    out: &Path,
) -> anyhow::Result<()> {
    use anyhow::Context;
    let mut kept = temp_beside(out)?;
    sink::copy_marked(header, tmp.as_file_mut(), skip, kept.as_file_mut())
        .with_context(|| format!("cannot write {}", out.display()))?;
    persist(kept, out)
}

fn sweep_run(g: &GlobalOpts, a: &SweepRunArgs) -> Result<(), Failure> {
    let base = load_config(g)?;
    let scenario = a.scenario;
    // Plan.
    let (params, choices) =
        sdu_study::sweep::plan_params(&a.params, scenario.is_some() || a.design)
            .map_err(study_failure)?;
    let sample_rate = a.sample_rate.unwrap_or(SAMPLE_RATE_HZ);
    let subject = match scenario {
        None if a.design => Subject::Design(Design {
            choices,
            simulate_bump: true,
        }),
        // A SIL sweep runs the scenario's own twin; the quarter-car options do not apply
        // (clap refuses them with --scenario).
        Some(name) => Subject::Scenario(Scenario {
            names: vec![name],
            full: a.full,
            seed: a.seed,
            choices,
        }),
        None => Subject::QuarterCar(QuarterCar {
            concepts: non_empty("concept", &a.concept)?,
            forms: non_empty("form", &a.form)?,
            frames: non_empty("frame", &a.frame)?,
            roads: non_empty("road", &a.road)?
                .into_iter()
                .map(|r| r.spec)
                .collect(),
            road_names: a.road.iter().map(|r| r.text.trim().to_string()).collect(),
            speed_m_s: a.speed,
            duration_s: a.duration,
            sample_rate_hz: sample_rate,
            rtol: a.rtol,
        }),
    };
    let sampling = match a.random {
        Some(runs) => Sampling::Random { runs, seed: a.seed },
        None => Sampling::Grid,
    };
    let plan = sdu_study::Plan {
        categories: subject.categories(),
        params,
        sampling,
    };
    let total = plan.validate().map_err(sweep_failure)?;
    let shard = match a.shard {
        // `I/N`, or `auto/N` with I from the scheduler (Slurm array task, Kubernetes index).
        Some(s) => s
            .resolve(|k| std::env::var_os(k).map(|v| v.to_string_lossy().into_owned()))
            .map_err(sweep_failure)?,
        None => Shard::ALL,
    };
    let range = shard.range(total);
    let physical_oleo = match &subject {
        Subject::QuarterCar(q) => {
            q.concepts.contains(&Concept::Oleo) && q.forms.contains(&Form::Physical)
        }
        // The scenario's twin is the physical oleo.
        Subject::Scenario(_) => true,
        Subject::Design(_) => false,
    };
    if a.sample_rate.is_some() && !physical_oleo {
        return Err(Failure::input(anyhow!(
            "--sample-rate has no effect here: no metric of these runs reads samples (they come from the integration); it applies only to the physical oleo's plant metrics (--concept oleo --form physical)"
        )));
    }
    check_numbers(a.speed.unwrap_or(1.0), a.duration, sample_rate, a.rtol)?;
    let constraints: Vec<Constraint> = a.constraints.iter().map(|c| c.value.clone()).collect();
    let constraint_texts: Vec<&str> = a.constraints.iter().map(|c| c.text.as_str()).collect();
    let objective = a.objective.as_ref().map(|m| Objective {
        metric: m.clone(),
        maximize: a.maximize,
    });
    let Some(out_path) = a.out.clone() else {
        return Err(Failure::input(anyhow!("--out FILE.csv is required")));
    };
    let format = out_format(a.out_format, &out_path)?;
    // From here on SIGINT/SIGTERM stop the sweep cleanly; --out is checked (and its
    // temporary file made) before the first run.
    let stop = stop_flag()?;
    let mut tmp = out_file(&out_path)?;
    crate::output::check_outputs(
        g,
        &[("--out", Some(&out_path), crate::output::OutKind::File)],
        &[],
    )?;
    let settings = QuarterCarSettings {
        speed_m_s: a.speed,
        duration_s: a.duration,
        sample_rate_hz: a.sample_rate,
        rtol: a.rtol,
    };
    let id = sdu_study::sweep::sweep_id(&plan, &settings, &base);
    let best = Best {
        objective: objective.clone(),
        constraints: constraints.clone(),
        top: a.top,
    };
    let sweep = Sweep::new(&base, plan, subject, best).map_err(study_failure)?;
    let plan = &sweep.plan;
    let metric_names = &sweep.metrics;

    // Output file: the temporary file beside it, renamed over it at the end (removed, when
    // dropped, on every error).
    let config_hash = SweepId::of(&sdu_study::sweep::config_text(&base));
    let header = ShardHeader {
        config: Some(config_hash),
        ..ShardHeader::new(id, shard, total)
    };
    let first_line = header.line();

    let n = range.end - range.start;
    let bar = if a.no_progress {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::with_draw_target(
            Some(n),
            indicatif::ProgressDrawTarget::stderr(),
        );
        if let Ok(st) = indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} runs  {per_sec}  eta {eta}",
        ) {
            b.set_style(st);
        }
        b
    };
    let res = sweep.run(
        range.clone(),
        a.threads,
        Output {
            file: tmp.as_file_mut(),
            path: &out_path,
            format,
            header: &header,
            config: config_hash,
        },
        &|| bar.inc(1),
        &stop,
    );
    bar.finish_and_clear();
    let outcome = res.map_err(study_failure)?;
    let (failed, threads, top) = (outcome.failed, outcome.threads, &outcome.top);
    if let Executed::Stopped { next } = outcome.executed {
        let kept = ShardHeader {
            completion: Completion::Interrupted { next },
            ..header
        };
        let marked = match format {
            sink::OutFormat::Csv => {
                keep_interrupted(tmp, first_line.len() as u64, &kept, &out_path)
                    .map_err(Failure::run)?;
                "its first line says state=interrupted"
            }
            sink::OutFormat::Parquet => {
                persist(tmp, &out_path).map_err(Failure::run)?;
                "its metadata says sdu-sweep.state=interrupted"
            }
        };
        return Err(Failure::interrupted(anyhow!(
            "interrupted (SIGINT/SIGTERM): {} of the {} finished, kept in {} ({marked}); {} not run",
            sweep::runs_text(&kept.held()),
            sweep::runs_text(&range),
            out_path.display(),
            sweep::runs_text(&(next..range.end))
        )));
    }
    persist(tmp, &out_path).map_err(Failure::run)?;
    let secs = outcome.elapsed_s;
    let rate = if secs > 0.0 { n as f64 / secs } else { 0.0 };

    // Summary.
    let best = top.items();
    match a.format {
        Format::Json => {
            let best_json: Vec<serde_json::Value> = best
                .iter()
                .map(|c| {
                    let mut o = serde_json::Map::new();
                    o.insert("run".into(), c.run.into());
                    for (cat, v) in plan.categories.iter().zip(&c.categories) {
                        o.insert(cat.name.clone(), v.clone().into());
                    }
                    for (p, v) in plan.params.iter().zip(&c.params) {
                        o.insert(p.key.clone(), (*v).into());
                    }
                    for (name, v) in metric_names.iter().zip(&c.metrics) {
                        o.insert(name.clone(), (*v).into());
                    }
                    serde_json::Value::Object(o)
                })
                .collect();
            let v = serde_json::json!({
                "runs_total": total,
                "runs": n,
                "shard": format!("{}/{}", shard.index + 1, shard.count),
                "failed": failed,
                "threads": threads,
                "elapsed_s": secs,
                "runs_per_s": rate,
                "csv": out_path.display().to_string(),
                "out_format": format.name(),
                "objective": objective.as_ref().map(|o| o.metric.clone()),
                "maximize": a.maximize,
                "constraints": constraint_texts,
                "best": best_json,
            });
            outln!(
                "{}",
                serde_json::to_string_pretty(&v).map_err(Failure::run)?
            );
        }
        Format::Text | Format::Markdown => {
            outln!(
                "sweep: {n} of {total} runs (shard {}/{}) on {threads} thread(s) in {secs:.2} s = {rate:.1} runs/s; {failed} failed → {}",
                shard.index + 1,
                shard.count,
                out_path.display()
            );
            if let Some(o) = &objective {
                let md = a.format == Format::Markdown;
                outln!(
                    "best {} by {} ({}){}:",
                    best.len(),
                    o.metric,
                    if o.maximize { "max" } else { "min" },
                    if a.constraints.is_empty() {
                        String::new()
                    } else {
                        format!(", subject to {}", constraint_texts.join(", "))
                    }
                );
                let table = BestTable::new(plan, metric_names, o, &constraints, best);
                if md {
                    outln!("| {} |", table.head.join(" | "));
                    outln!("|{}", "---|".repeat(table.head.len()));
                } else {
                    outln!("  {}", table.head.join("  "));
                }
                for cells in &table.rows {
                    if md {
                        outln!("| {} |", cells.join(" | "));
                    } else {
                        outln!("  {}", cells.join("  "));
                    }
                }
            }
        }
    }
    if failed > 0 {
        let (i, e) = outcome.first_error.unwrap_or_default();
        return Err(Failure::run(anyhow!(
            "{failed} run(s) failed (first: run {i}: {e}); see the status column"
        )));
    }
    Ok(())
}
