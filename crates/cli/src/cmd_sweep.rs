//! `sdu sweep`: grid or seeded random sweeps over configuration keys × concepts, forms,
//! frames and floors, on all cores, streamed to one CSV (or Parquet file, `sweep_out`);
//! `sdu sweep merge` joins CSV shards.

use crate::args::{check_numbers, parse_concept, parse_form, parse_frame, parse_road};
use crate::output::{persist, temp_beside};
use crate::sil_run;
use crate::sweep_out::{self, OutFormat, Row, SweepWriter};
use crate::{Failure, Format, GlobalOpts, load_config};
use anyhow::anyhow;
use clap::{Args, Subcommand};
use sdu_design::sweep::{
    self, Axis, Candidate, Category, ColumnKind, Completion, Constraint, CsvLayout, Executed,
    Objective, Plan, Sampling, Shard, ShardHeader, SweepId, TopK,
};
use sdu_ode::Tolerances;
use sdu_sil::scenario::{NoProgress, ScenarioName};
use sdu_sim::simulate::{MetricsScratch, simulate_metrics};
use sdu_sim::{Concept, Form, FrameKind, RoadSpec, RunSpec};
use std::io::{BufReader, BufWriter, Read, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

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
    #[arg(long = "param", value_name = "KEY=RANGE")]
    pub params: Vec<String>,
    /// Concept(s), comma separated: coilover, airspring, servo, hydropneumatic, oleo.
    #[arg(long, required_unless_present = "scenario", value_delimiter = ',')]
    pub concept: Vec<String>,
    /// Sweep a SIL scenario (the full-vehicle twin with the controller: bump, twist,
    /// load-change, accelerate, lateral-drift, iso-floor, faults) instead of the quarter
    /// car: its criteria and metrics are the columns, choice and boolean keys may be swept
    /// (`--param control.damping.law=passive,on-off-skyhook`), each run seeded from its run
    /// id (`--seed`).
    #[arg(
        long,
        value_name = "NAME",
        conflicts_with_all = ["concept", "form", "frame", "road", "speed", "duration", "sample_rate", "rtol"]
    )]
    pub scenario: Option<String>,
    /// With --scenario: the full-length scenario (default: the reduced form, the same criteria).
    #[arg(long, requires = "scenario")]
    pub full: bool,
    /// Model form(s): thesis, physical.
    #[arg(long, value_delimiter = ',', default_value = "physical")]
    pub form: Vec<String>,
    /// Frame(s): 1dof, 2dof.
    #[arg(long, value_delimiter = ',', default_value = "2dof")]
    pub frame: Vec<String>,
    /// Floor(s), comma separated (see `sdu simulate --help`).
    #[arg(long, value_delimiter = ',', default_value = "bump")]
    pub road: Vec<String>,
    /// Seeded random sweep of N points (per category combination) instead of the grid.
    #[arg(long, value_name = "N")]
    pub random: Option<u64>,
    /// Seed of --random.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Run one slice I/N of the sweep (1-based), or auto/N: I from the job scheduler's
    /// task index (SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN, or JOB_COMPLETION_INDEX).
    #[arg(long, value_name = "I/N|auto/N")]
    pub shard: Option<String>,
    /// Output file: CSV, or Apache Parquet when its name ends in .parquet (see --out-format).
    #[arg(long, required = true)]
    pub out: Option<PathBuf>,
    /// Format of --out: csv (default) or parquet; needed only when the name ends in neither
    /// .csv nor .parquet, and refused when it contradicts the name's extension.
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub out_format: Option<OutFormat>,
    /// Metric to optimise for the best-runs table (minimised; see --maximize).
    #[arg(long, value_name = "METRIC")]
    pub objective: Option<String>,
    /// Maximise the objective instead.
    #[arg(long)]
    pub maximize: bool,
    /// Constraint on the best runs, METRIC<=VALUE (also >=, <, >; repeatable).
    #[arg(long = "constraint", value_name = "METRIC<=VALUE")]
    pub constraints: Vec<String>,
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

/// One evaluated run, ready to write.
struct Evaluated {
    /// The row, for the writer of --out's format.
    row: Row,
    /// Why the run failed.
    error: Option<String>,
    /// A feasible candidate for the best-runs table.
    candidate: Option<Candidate>,
}

/// Run `sdu sweep`.
pub fn run(g: &GlobalOpts, a: &SweepArgs) -> Result<(), Failure> {
    match &a.cmd {
        Some(SweepCmd::Merge(m)) => merge(m),
        None => sweep_run(g, &a.run),
    }
}

/// Check `--out FILE` before any work and make the temporary file beside it (removed when
/// dropped, renamed over FILE by [`persist`]): a directory, a name ending in `/`, or a
/// directory that does not exist or cannot be written is bad input (exit 2).
fn out_file(path: &Path) -> Result<tempfile::NamedTempFile, Failure> {
    let text = path.display().to_string();
    if path.is_dir() || text.ends_with('/') {
        return Err(Failure::input(anyhow!(
            "--out {text}: is a directory; give the CSV file's name, e.g. --out {}",
            path.join("sweep.csv").display()
        )));
    }
    temp_beside(path).map_err(|e| Failure::input(anyhow!("--out {text}: {e:#}")))
}

/// The flag SIGINT/SIGTERM raise from now on (the process no longer ends on them).
fn stop_flag() -> Result<Arc<AtomicBool>, Failure> {
    let stop = Arc::new(AtomicBool::new(false));
    sdu_runtime::stop_on_signals(&stop)
        .map_err(|e| Failure::run(anyhow!("cannot handle SIGINT/SIGTERM: {e}")))?;
    Ok(stop)
}

fn merge(m: &MergeArgs) -> Result<(), Failure> {
    let format = sweep_out::choose(m.out_format, &m.out).map_err(|e| Failure::input(anyhow!(e)))?;
    let mut inputs = Vec::new();
    for p in &m.inputs {
        if p.is_dir() {
            return Err(Failure::input(anyhow!(
                "{}: is a directory; give the shard CSV files (e.g. {}/shard-*.csv)",
                p.display(),
                p.display()
            )));
        }
        let mut f = std::fs::File::open(p)
            .map_err(|e| Failure::input(anyhow!("cannot read {}: {e}", p.display())))?;
        if is_parquet(&mut f) {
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
        OutFormat::Csv => sweep::merge(inputs, BufWriter::new(tmp.as_file_mut()), &stop),
        OutFormat::Parquet => sweep::merge_into(
            inputs,
            &mut sweep_out::ParquetMerge::new(tmp.as_file_mut(), column_kind),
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

/// The names of the quarter car's category columns, in column order: the concept, the model
/// form, the frame and the floor of each run.
const QUARTER_CAR_CATEGORIES: [&str; 4] = ["concept", "form", "frame", "road"];

/// The name of a SIL sweep's first category column (the scenario), before its choice keys.
const SCENARIO_CATEGORY: &str = "scenario";

/// Whether `def` can be a swept parameter (a number column): a real or integer key. Any
/// other key (a choice, a boolean) is a category axis of a SIL sweep, or refused.
fn numeric_key(def: &sdu_config::KeyInfo) -> bool {
    matches!(
        def.leaf.kind,
        sdu_config::Kind::Real | sdu_config::Kind::Integer
    )
}

/// What the sweep makes of a column `name` between `run` and `status` (the merge to
/// Parquet types the shards' columns by it): a category named above or a choice or boolean
/// key, a parameter of a numeric key; none for any other name.
fn column_kind(name: &str) -> Option<ColumnKind> {
    if QUARTER_CAR_CATEGORIES.contains(&name) || name == SCENARIO_CATEGORY {
        return Some(ColumnKind::Category);
    }
    let def = sdu_config::keys::find(name)?;
    Some(if numeric_key(def) {
        ColumnKind::Param
    } else {
        ColumnKind::Category
    })
}

/// Whether `f`, a regular file, starts with Parquet's magic `PAR1` (it is left at its
/// start; a pipe or device is not looked at, so that the merge reads all of it).
fn is_parquet(f: &mut std::fs::File) -> bool {
    if !f.metadata().is_ok_and(|m| m.is_file()) {
        return false;
    }
    let mut magic = [0u8; 4];
    let parquet = f.read_exact(&mut magic).is_ok() && &magic == b"PAR1";
    // Were it not rewound, the merge would find no `# sdu-sweep` first line and refuse it.
    let _ = f.rewind();
    parquet
}

/// The sample rate of the physical oleo's record without `--sample-rate` \[Hz\] (assumed: the
/// record rate of `sdu simulate`, which resolves the 0.1 ms valve and stepper events).
const SAMPLE_RATE_HZ: f64 = 10_000.0;

/// The identity of the sweep: its plan, the run options, every configuration value and
/// the sdu version (the things that determine the runs' results).
fn sweep_id(plan: &Plan, a: &SweepRunArgs, base: &sdu_config::Config) -> SweepId {
    let mut d = format!("sdu {}\n", env!("CARGO_PKG_VERSION"));
    d.push_str(&plan.describe());
    let bits = |v: f64| format!("{:016x}", v.to_bits());
    d.push_str(&format!(
        "speed {}\nduration {}\nsample_rate {}\nrtol {}\n",
        a.speed.map_or("vehicle.max_speed_m_s".into(), bits),
        bits(a.duration),
        bits(a.sample_rate.unwrap_or(SAMPLE_RATE_HZ)),
        bits(a.rtol)
    ));
    d.push_str(&config_text(base));
    SweepId::of(&d)
}

/// Every configuration value, one `config KEY=VALUE` line each: the configuration's part
/// of the [`sweep_id`], and (hashed alone) the configuration hash of a Parquet file.
fn config_text(base: &sdu_config::Config) -> String {
    let mut d = String::new();
    for key in base.iter() {
        if let Some(v) = base.value_text(key) {
            d.push_str(&format!("config {key}={v}\n"));
        }
    }
    d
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
    use std::io::{Seek, SeekFrom};
    let mut kept = temp_beside(out)?;
    let what = || format!("cannot write {}", out.display());
    kept.write_all(header.line().as_bytes())
        .with_context(what)?;
    let f = tmp.as_file_mut();
    f.seek(SeekFrom::Start(skip)).with_context(what)?;
    std::io::copy(f, kept.as_file_mut()).with_context(what)?;
    persist(kept, out)
}

struct Parsed {
    concepts: Vec<Concept>,
    forms: Vec<Form>,
    frames: Vec<FrameKind>,
    roads: Vec<RoadSpec>,
}

fn parse_list<T>(
    what: &str,
    v: &[String],
    f: impl Fn(&str) -> Result<T, String>,
) -> Result<Vec<T>, Failure> {
    let mut out = Vec::new();
    for s in v {
        out.push(f(s.trim()).map_err(|e| Failure::input(anyhow!("--{what} {s}: {e}")))?);
    }
    if out.is_empty() {
        return Err(Failure::input(anyhow!("--{what}: give at least one value")));
    }
    Ok(out)
}

/// A sweep that cannot be set up, as the user sees it: bad input names the option (and the
/// value) it came from; reading or writing failed exits 1.
fn sweep_failure(e: sweep::SweepError) -> Failure {
    use sweep::SweepError as E;
    Failure::input(match e {
        E::BadParam { arg, why } => anyhow!("--param {arg}: {why}"),
        E::BadShard { arg, why } | E::ShardEnv { arg, why, .. } => anyhow!("--shard {arg}: {why}"),
        E::BadConstraint { arg, why } => anyhow!("--constraint {arg}: {why}"),
        E::NoRandomRuns => anyhow!("--random 0: {e}"),
        E::TooManyRuns => anyhow!("{e} (--random N)"),
        E::Io { .. } => return Failure::run(e),
        other => anyhow!(other),
    })
}

/// A criterion's name as a column name: lower case, words joined by `_` (at most 60
/// characters, cut at a word).
fn criterion_slug(name: &str) -> String {
    let mut out = String::new();
    for w in name
        .split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| !w.is_empty())
    {
        if out.len() + w.len() + 1 > 60 {
            break;
        }
        if !out.is_empty() {
            out.push('_');
        }
        out.push_str(&w.to_ascii_lowercase());
    }
    out
}

/// A choice or boolean key swept over names (`KEY=a,b,c`): its values and names, each
/// checked against the key's allowed names.
fn choice_axis(
    arg: &str,
    def: &'static sdu_config::KeyInfo,
) -> Result<(&'static str, Vec<sdu_config::Value>, Vec<String>), Failure> {
    let (_, list) = arg.split_once('=').unwrap_or((arg, ""));
    let mut values = Vec::new();
    let mut names = Vec::new();
    for raw in list.split(',') {
        let name = raw.trim();
        let v = match def.leaf.kind {
            sdu_config::Kind::Choice(allowed) => allowed
                .iter()
                .position(|n| *n == name)
                .map(sdu_config::Value::Choice),
            sdu_config::Kind::Boolean => match name {
                "true" => Some(sdu_config::Value::Boolean(true)),
                "false" => Some(sdu_config::Value::Boolean(false)),
                _ => None,
            },
            _ => None,
        }
        .ok_or_else(|| {
            Failure::input(anyhow!(
                "--param {arg}: `{name}` is not a value of `{}`; allowed: {}",
                def.key,
                def.leaf.allowed()
            ))
        })?;
        if names.iter().any(|n| n == name) {
            return Err(Failure::input(anyhow!(
                "--param {arg}: `{name}` is listed twice"
            )));
        }
        values.push(v);
        names.push(name.to_string());
    }
    Ok((def.key.as_str(), values, names))
}

thread_local! {
    /// Each worker's scratch memory for its runs (grown once to the longest run, reused).
    static SCRATCH: std::cell::RefCell<MetricsScratch> =
        std::cell::RefCell::new(MetricsScratch::default());
}

fn sweep_run(g: &GlobalOpts, a: &SweepRunArgs) -> Result<(), Failure> {
    let base = load_config(g)?;
    let scenario = match &a.scenario {
        Some(n) => Some(ScenarioName::parse(n.trim()).ok_or_else(|| {
            Failure::input(anyhow!(
                "--scenario {n}: no such scenario; valid: {}",
                ScenarioName::ALL.map(|s| s.name()).join(", ")
            ))
        })?),
        None => None,
    };
    // Plan.
    let mut params = Vec::new();
    // Choice and boolean keys swept over their names (SIL sweeps): (key, values, names).
    let mut choices: Vec<(&'static str, Vec<sdu_config::Value>, Vec<String>)> = Vec::new();
    for s in &a.params {
        // A key that cannot be swept is said so before its values are read (a choice key's
        // names are not "not a number": the key is not numeric).
        if let Some(def) = s
            .split_once('=')
            .and_then(|(k, _)| sdu_config::keys::find(k.trim()))
            .filter(|d| !numeric_key(d))
        {
            if scenario.is_some() {
                choices.push(choice_axis(s, def)?);
                continue;
            }
            return Err(Failure::input(anyhow!(
                "--param {s}: `{}` is a {} key ({}); a quarter-car sweep takes real or integer keys — sweep a choice in a SIL scenario (--scenario NAME), or set it with --set, one sweep per value",
                def.key,
                match def.leaf.kind {
                    sdu_config::Kind::Boolean => "boolean",
                    _ => "choice",
                },
                def.leaf.allowed()
            )));
        }
        let p = sweep::parse_param(s).map_err(|e| match (&e, s.split_once('=')) {
            (sweep::SweepError::BadParam { why, .. }, Some((k, _))) => {
                match sdu_config::keys::find(k.trim()) {
                    // A value that is not a number for a numeric key: name the key's type.
                    Some(def) => Failure::input(anyhow!(
                        "--param {s}: {why}; `{}` takes {} numbers [{}], {}",
                        def.key,
                        match def.leaf.kind {
                            sdu_config::Kind::Integer => "whole",
                            _ => "real",
                        },
                        def.leaf.unit,
                        def.leaf.range
                    )),
                    None => sweep_failure(e),
                }
            }
            _ => sweep_failure(e),
        })?;
        let Some(def) = sdu_config::keys::find(&p.key) else {
            return Err(Failure::input(anyhow!(
                "--param {s}: unknown key `{}`{}; `sdu config schema` lists the keys",
                p.key,
                sdu_config::keys::suggest(&p.key)
                    .map(|h| format!(" (did you mean `{h}`?)"))
                    .unwrap_or_default()
            )));
        };
        // Every value the sweep can take must be allowed by the schema.
        let (lo, hi) = match &p.axis {
            Axis::Range { lo, hi, .. } => (*lo, *hi),
            Axis::List(v) => (
                v.iter().copied().fold(f64::INFINITY, f64::min),
                v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ),
        };
        if !def.leaf.range.contains(lo) || !def.leaf.range.contains(hi) {
            return Err(Failure::input(anyhow!(
                "--param {s}: values {lo}..{hi} [{}] leave the allowed range of `{}`: {}",
                def.leaf.unit,
                def.key,
                def.leaf.range
            )));
        }
        params.push(p);
    }
    let parsed = match scenario {
        // A SIL sweep runs the scenario's own twin; the quarter-car options do not apply
        // (clap refuses them with --scenario).
        Some(_) => Parsed {
            concepts: vec![Concept::Oleo],
            forms: vec![Form::Physical],
            frames: vec![FrameKind::TwoDof],
            roads: vec![RoadSpec::Flat],
        },
        None => Parsed {
            concepts: parse_list("concept", &a.concept, parse_concept)?,
            forms: parse_list("form", &a.form, parse_form)?,
            frames: parse_list("frame", &a.frame, parse_frame)?,
            roads: parse_list("road", &a.road, |s| parse_road(s).map(|r| r.spec))?,
        },
    };
    let qc_values: [Vec<String>; 4] = [
        parsed
            .concepts
            .iter()
            .map(|c| c.name().to_string())
            .collect(),
        parsed.forms.iter().map(|f| f.name().to_string()).collect(),
        parsed.frames.iter().map(|f| f.name().to_string()).collect(),
        a.road.iter().map(|r| r.trim().to_string()).collect(),
    ];
    let qc_categories = QUARTER_CAR_CATEGORIES
        .iter()
        .zip(qc_values)
        .map(|(name, values)| Category {
            name: name.to_string(),
            values,
        })
        .collect();
    let categories = match scenario {
        Some(name) => std::iter::once(Category {
            name: SCENARIO_CATEGORY.into(),
            values: vec![format!(
                "{}{}",
                name.name(),
                if a.full { " (full)" } else { "" }
            )],
        })
        .chain(choices.iter().map(|(key, _, names)| Category {
            name: key.to_string(),
            values: names.clone(),
        }))
        .collect(),
        None => qc_categories,
    };
    let sampling = match a.random {
        Some(runs) => Sampling::Random { runs, seed: a.seed },
        None => Sampling::Grid,
    };
    let plan = Plan {
        categories,
        params,
        sampling,
    };
    let total = plan.validate().map_err(sweep_failure)?;
    let shard = match &a.shard {
        // `I/N`, or `auto/N` with I from the scheduler (Slurm array task, Kubernetes index).
        Some(s) => Shard::resolve(s, |k| {
            std::env::var_os(k).map(|v| v.to_string_lossy().into_owned())
        })
        .map_err(sweep_failure)?,
        None => Shard::ALL,
    };
    let range = shard.range(total);
    let speed_check = a.speed.unwrap_or(1.0);
    let mode = sil_run::mode(a.full);
    let sample_rate = a.sample_rate.unwrap_or(SAMPLE_RATE_HZ);
    if a.sample_rate.is_some()
        && !(parsed.concepts.contains(&Concept::Oleo) && parsed.forms.contains(&Form::Physical))
    {
        return Err(Failure::input(anyhow!(
            "--sample-rate has no effect here: no metric of these runs reads samples (they come from the integration); it applies only to the physical oleo's plant metrics (--concept oleo --form physical)"
        )));
    }
    check_numbers(speed_check, a.duration, sample_rate, a.rtol)?;
    let constraints = a
        .constraints
        .iter()
        .map(|c| Constraint::parse(c))
        .collect::<Result<Vec<_>, _>>()
        .map_err(sweep_failure)?;
    let objective = a.objective.as_ref().map(|m| Objective {
        metric: m.clone(),
        maximize: a.maximize,
    });
    let Some(out_path) = a.out.clone() else {
        return Err(Failure::input(anyhow!("--out FILE.csv is required")));
    };
    let format =
        sweep_out::choose(a.out_format, &out_path).map_err(|e| Failure::input(anyhow!(e)))?;
    // From here on SIGINT/SIGTERM stop the sweep cleanly; --out is checked (and its
    // temporary file made) before the first run.
    let stop = stop_flag()?;
    let mut tmp = out_file(&out_path)?;
    let id = sweep_id(&plan, a, &base);

    let spec_of = |pt: &sweep::Point, speed: f64| RunSpec {
        concept: parsed.concepts[pt.categories[0]],
        form: parsed.forms[pt.categories[1]],
        frame: parsed.frames[pt.categories[2]],
        road: parsed.roads[pt.categories[3]].clone(),
        speed_m_s: speed,
        duration_s: a.duration,
        sample_rate_hz: sample_rate,
        tol: Tolerances {
            rtol: a.rtol,
            atol: a.rtol * 1e-2,
        },
        method: sdu_sim::method::Method::Dopri5,
        actuation: Vec::new(),
        load_steps: Vec::new(),
    };
    // The swept keys, resolved once; each run sets their typed fields on the base tree
    // (the declared ranges and the rules checked, as --set would; no configuration built).
    let keys: Vec<&str> = plan.params.iter().map(|p| p.key.as_str()).collect();
    let swept = base
        .sweep_keys(&keys)
        .map_err(|e| Failure::input(anyhow!("{e}")))?;
    let integer: Vec<bool> = plan
        .params
        .iter()
        .map(|p| {
            matches!(
                sdu_config::keys::find(&p.key).map(|d| d.leaf.kind),
                Some(sdu_config::Kind::Integer)
            )
        })
        .collect();
    // One evaluation, handing each of its figures to `put` by name: a SIL scenario (the
    // configuration with the run's values and its seed) or the quarter car (typed tree →
    // model → metrics, its samples streamed).
    let evaluate = |index: u64,
                    scratch: &mut MetricsScratch,
                    put: &mut dyn FnMut(&str, f64)|
     -> Result<(), String> {
        let pt = plan.point(index);
        let values: Vec<f64> = pt
            .values
            .iter()
            .zip(&integer)
            .map(|(v, &int)| if int { v.round() } else { *v })
            .collect();
        if let Some(name) = scenario {
            let mut cfg = base.clone();
            for (p, v) in plan.params.iter().zip(&values) {
                cfg.set_number(
                    &p.key,
                    *v,
                    &format!("--param {}={}", p.key, sdu_config::Num(*v)),
                )
                .map_err(|e| e.to_string())?;
            }
            // Category 0 is the scenario; then the choice keys.
            for ((key, vals, names), &k) in choices.iter().zip(&pt.categories[1..]) {
                cfg.set_value(key, vals[k], &format!("--param {key}={}", names[k]))
                    .map_err(|e| e.to_string())?;
            }
            let (setup, ratings) = sil_run::build_setup(&cfg, sweep::run_seed(a.seed, index))
                .map_err(|e| format!("{:#}", e.error))?;
            let out = sdu_sil::scenario::run(name, &setup, &ratings, mode, &mut NoProgress)
                .map_err(|e| e.to_string())?;
            put("pass", f64::from(u8::from(out.pass)));
            put("criteria_held", out.held() as f64);
            for (k, v) in &out.metrics {
                put(k, *v);
            }
            let mut used: Vec<String> = Vec::new();
            for c in &out.criteria {
                // Unique within the scenario (the criteria come in a fixed order).
                let mut slug = criterion_slug(&c.name);
                let stem = slug.clone();
                let mut k = 2;
                while used.contains(&slug) {
                    slug = format!("{stem}_{k}");
                    k += 1;
                }
                used.push(slug.clone());
                put(&format!("criterion.{slug}"), c.value);
                put(
                    &format!("criterion.{slug}.pass"),
                    f64::from(u8::from(c.pass)),
                );
            }
            return Ok(());
        }
        let params = base.swept(&swept, &values).map_err(|e| e.to_string())?;
        let model = params.unit;
        let speed = a.speed.unwrap_or(model.vehicle.max_speed_m_s);
        let run = simulate_metrics(&model, &spec_of(&pt, speed), scratch).map_err(|e| {
            if let sdu_sim::SimError::Road(r) = &e {
                // Name the option and the value the floor came from.
                return format!("--road {}: {}", a.road[pt.categories[3]].trim(), r.detail());
            }
            let mut s = e.to_string();
            let mut src = std::error::Error::source(&e);
            while let Some(x) = src {
                s.push_str(&format!(": {x}"));
                src = x.source();
            }
            s
        })?;
        run.metrics.for_each(&mut *put);
        Ok(())
    };

    // Metric columns: the union over one probe run per category combination.
    let nl = plan.numeric_len().map_err(Failure::input)?.max(1);
    let combos = total / nl;
    let mut metric_names: Vec<String> = Vec::new();
    let mut probe = MetricsScratch::default();
    for c in 0..combos {
        let _ = evaluate(c * nl, &mut probe, &mut |k, _| {
            if !metric_names.iter().any(|m| m == k) {
                metric_names.push(k.to_string());
            }
        });
    }
    // Alphabetical, as the columns have always been (a shard of an older sweep merges).
    metric_names.sort_unstable();
    if metric_names.is_empty() {
        // Every probe failed: say why with the first.
        let why = evaluate(0, &mut probe, &mut |_, _| {})
            .err()
            .unwrap_or_default();
        return Err(Failure::input(anyhow!(
            "the first run of the sweep fails: {why}"
        )));
    }
    for name in objective
        .iter()
        .map(|o| &o.metric)
        .chain(constraints.iter().map(|c| &c.metric))
    {
        if !metric_names.contains(name) {
            return Err(Failure::input(anyhow!(
                "unknown metric `{name}`; the runs report: {}",
                metric_names.join(", ")
            )));
        }
    }
    let layout = CsvLayout {
        categories: plan.categories.iter().map(|c| c.name.clone()).collect(),
        params: plan.params.iter().map(|p| p.key.clone()).collect(),
        metrics: metric_names.clone(),
    };

    // Output file: the temporary file beside it, renamed over it at the end (removed, when
    // dropped, on every error).
    let config_hash = SweepId::of(&config_text(&base));
    let header = ShardHeader {
        config: Some(config_hash),
        ..ShardHeader::new(id, shard, total)
    };
    let first_line = header.line();
    let io_err =
        |e: anyhow::Error| Failure::run(anyhow!("cannot write {}: {e:#}", out_path.display()));
    let mut w = SweepWriter::start(format, tmp.as_file_mut(), &header, &layout).map_err(io_err)?;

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
    let obj_index = objective
        .as_ref()
        .and_then(|o| metric_names.iter().position(|m| *m == o.metric));
    let con_index: Vec<usize> = constraints
        .iter()
        .filter_map(|c| metric_names.iter().position(|m| *m == c.metric))
        .collect();
    let mut top = TopK::new(a.top, a.maximize);
    let mut failed: u64 = 0;
    let mut first_error: Option<(u64, String)> = None;
    let started = Instant::now();

    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(t) = a.threads {
            b = b.num_threads(t);
        }
        b.build()
            .map_err(|e| Failure::run(anyhow!("cannot start the worker threads: {e}")))?
    };
    let threads = pool.current_num_threads();
    let chunk = (64 * threads).max(256);
    // Everything per run happens on the workers (simulation, metrics, the CSV line); the
    // writer thread only appends the finished lines in run order.
    let column_of: std::collections::HashMap<&str, usize> = metric_names
        .iter()
        .enumerate()
        .map(|(i, n)| (n.as_str(), i))
        .collect();
    let eval_row = |index: u64| -> Evaluated {
        let mut metrics = vec![f64::NAN; metric_names.len()];
        let status = SCRATCH.with(|s| {
            evaluate(index, &mut s.borrow_mut(), &mut |k, v| {
                if let Some(&i) = column_of.get(k) {
                    metrics[i] = v;
                }
            })
        });
        if status.is_err() {
            // A failed run reports no figures (none of a run that failed half way).
            metrics.iter_mut().for_each(|m| *m = f64::NAN);
        }
        let pt = plan.point(index);
        let cats: Vec<&str> = plan
            .categories
            .iter()
            .zip(&pt.categories)
            .map(|(c, &k)| c.values[k].as_str())
            .collect();
        let status_text = match &status {
            Ok(()) => "ok".to_string(),
            Err(e) => format!("error: {e}"),
        };
        let row = Row::new(
            format,
            &layout,
            index,
            &cats,
            &pt.values,
            &status_text,
            &metrics,
        );
        let candidate = match obj_index {
            Some(oi)
                if status.is_ok()
                    && con_index
                        .iter()
                        .zip(&constraints)
                        .all(|(&ci, c)| c.holds(metrics[ci])) =>
            {
                Some(Candidate {
                    run: index,
                    objective: metrics[oi],
                    categories: cats.iter().map(|s| s.to_string()).collect(),
                    params: pt.values,
                    metrics,
                })
            }
            _ => None,
        };
        bar.inc(1);
        Evaluated {
            row,
            error: status.err(),
            candidate,
        }
    };
    let res: Result<Executed, Failure> = pool.install(|| {
        sweep::execute(
            range.clone(),
            chunk,
            &stop,
            eval_row,
            |index, ev: Evaluated| {
                if let Some(e) = ev.error {
                    failed += 1;
                    if first_error.is_none() {
                        first_error = Some((index, e));
                    }
                }
                w.write(ev.row).map_err(io_err)?;
                // The file grows chunk by chunk (`execute`'s chunks start at the range's start).
                if (index + 1 - range.start) % chunk as u64 == 0 {
                    w.end_chunk().map_err(io_err)?;
                }
                if let Some(c) = ev.candidate {
                    top.offer(c);
                }
                Ok(())
            },
        )
    });
    bar.finish_and_clear();
    let ended = res?;
    let kept = match ended {
        Executed::All => header.clone(),
        Executed::Stopped { next } => ShardHeader {
            completion: Completion::Interrupted { next },
            ..header
        },
    };
    // A Parquet file's metadata and footer say how the sweep ended.
    w.finish(&sweep_out::parquet_metadata(&kept, config_hash))
        .map_err(io_err)?;
    if let Executed::Stopped { next } = ended {
        let marked = match format {
            OutFormat::Csv => {
                keep_interrupted(tmp, first_line.len() as u64, &kept, &out_path)
                    .map_err(Failure::run)?;
                "its first line says state=interrupted"
            }
            OutFormat::Parquet => {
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
    let secs = started.elapsed().as_secs_f64();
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
                "constraints": a.constraints,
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
                        format!(", subject to {}", a.constraints.join(", "))
                    }
                );
                let mut metric_cols: Vec<String> = vec![o.metric.clone()];
                for c in &constraints {
                    if !metric_cols.contains(&c.metric) {
                        metric_cols.push(c.metric.clone());
                    }
                }
                let mut head: Vec<String> = vec!["run".into()];
                head.extend(
                    plan.categories
                        .iter()
                        .filter(|c| c.values.len() > 1)
                        .map(|c| c.name.clone()),
                );
                head.extend(plan.params.iter().map(|p| p.key.clone()));
                head.extend(metric_cols.iter().cloned());
                if md {
                    outln!("| {} |", head.join(" | "));
                    outln!("|{}", "---|".repeat(head.len()));
                } else {
                    outln!("  {}", head.join("  "));
                }
                for c in best {
                    let mut cells = vec![c.run.to_string()];
                    for (cat, v) in plan.categories.iter().zip(&c.categories) {
                        if cat.values.len() > 1 {
                            cells.push(v.clone());
                        }
                    }
                    cells.extend(c.params.iter().map(|v| format!("{v}")));
                    for name in &metric_cols {
                        if let Some(i) = metric_names.iter().position(|m| m == name) {
                            cells.push(format!("{:.6}", c.metrics[i]));
                        }
                    }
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
        let (i, e) = first_error.unwrap_or_default();
        return Err(Failure::run(anyhow!(
            "{failed} run(s) failed (first: run {i}: {e}); see the status column"
        )));
    }
    Ok(())
}
