//! The sweep of `sdu sweep` over the unit's configuration: the swept keys checked against
//! the configuration's schema ([`plan_params`]), the categories of the quarter car or of a
//! SIL scenario ([`Subject`]), the evaluators of one run ([`crate::eval`]), the metric
//! columns ([`crate::metrics`]), and the run itself ([`Sweep::run`]: every run of a shard
//! on a pool of worker threads, the rows written in run order to the sink, the best runs
//! kept).
//!
//! Bad input is a [`StudyError`] whose message names the `sdu sweep` option the value came
//! from (`--param KEY=…: why`), so that a script that drives a sweep reads the command's own
//! words; [`StudyError::is_input`] tells bad input from a run that failed.

pub use crate::error::StudyError;
#[cfg(feature = "parallel")]
use crate::error::chain;
use crate::eval::Evaluator;
pub use crate::eval::{ChoiceAxis, QUARTER_CAR_CATEGORIES, SCENARIO_CATEGORY, Subject};
use crate::sink::OutFormat;
#[cfg(feature = "parallel")]
use crate::sink::{Row, SinkError, SweepWriter};
use crate::{
    Axis, ColumnKind, Constraint, CsvLayout, Objective, Param, Plan, ShardHeader, SweepError,
    SweepId,
};
#[cfg(feature = "parallel")]
use crate::{Candidate, Executed, TopK};
use sdu_config::{Config, KeyInfo, Kind, Value};
#[cfg(feature = "parallel")]
use sdu_sim::simulate::MetricsScratch;
#[cfg(feature = "parallel")]
use std::ops::Range;
#[cfg(feature = "parallel")]
use std::sync::atomic::AtomicBool;
#[cfg(feature = "parallel")]
use std::time::Instant;

/// The sample rate of the physical oleo's record without `--sample-rate` \[Hz\] (assumed: the
/// record rate of `sdu simulate`, which resolves the 0.1 ms valve and stepper events).
pub const SAMPLE_RATE_HZ: f64 = 10_000.0;

/// Whether `def` can be a swept parameter (a number column): a real or integer key. Any
/// other key (a choice, a boolean) is a category axis of a SIL sweep, or refused.
pub fn numeric_key(def: &KeyInfo) -> bool {
    matches!(def.leaf.kind, Kind::Real | Kind::Integer)
}

/// What the sweep makes of a column `name` between `run` and `status` (the merge to
/// Parquet types the shards' columns by it): a category named above or a choice or boolean
/// key, a parameter of a numeric key; none for any other name.
pub fn column_kind(name: &str) -> Option<ColumnKind> {
    if QUARTER_CAR_CATEGORIES.contains(&name)
        || name == SCENARIO_CATEGORY
        || name == crate::eval::DESIGN_CATEGORY
    {
        return Some(ColumnKind::Category);
    }
    let def = sdu_config::keys::find(name)?;
    Some(if numeric_key(def) {
        ColumnKind::Param
    } else {
        ColumnKind::Category
    })
}

/// A choice or boolean key swept over names (`KEY=a,b,c`): its values and names, each
/// checked against the key's allowed names.
pub(crate) fn choice_axis(arg: &str, def: &'static KeyInfo) -> Result<ChoiceAxis, StudyError> {
    let (_, list) = arg.split_once('=').unwrap_or((arg, ""));
    let bad = |why: String| StudyError::Param {
        arg: arg.to_string(),
        why,
    };
    let mut values = Vec::new();
    let mut names: Vec<String> = Vec::new();
    for raw in list.split(',') {
        let name = raw.trim();
        let v = match def.leaf.kind {
            Kind::Choice(allowed) => allowed.iter().position(|n| *n == name).map(Value::Choice),
            Kind::Boolean => match name {
                "true" => Some(Value::Boolean(true)),
                "false" => Some(Value::Boolean(false)),
                _ => None,
            },
            _ => None,
        }
        .ok_or_else(|| {
            bad(format!(
                "`{name}` is not a value of `{}`; allowed: {}",
                def.key,
                def.leaf.allowed()
            ))
        })?;
        values.push(v);
        names.push(name.to_string());
        if let Some(r) = crate::plan::first_repeat(&names) {
            return Err(bad(format!("`{r}` is listed twice")));
        }
    }
    Ok(ChoiceAxis {
        key: def.key.as_str(),
        values,
        names,
    })
}

/// The swept parameters of `--param` arguments `args`, each checked against the
/// configuration's schema (a known key, every value inside its declared range), and, in a
/// SIL sweep (`scenario`), the choice and boolean keys swept over names; a quarter-car sweep
/// refuses those.
pub fn plan_params(
    args: &[String],
    scenario: bool,
) -> Result<(Vec<Param>, Vec<ChoiceAxis>), StudyError> {
    let mut params = Vec::new();
    let mut choices = Vec::new();
    for s in args {
        let bad = |why: String| StudyError::Param {
            arg: s.clone(),
            why,
        };
        // A key that cannot be swept is said so before its values are read (a choice key's
        // names are not "not a number": the key is not numeric).
        if let Some(def) = s
            .split_once('=')
            .and_then(|(k, _)| sdu_config::keys::find(k.trim()))
            .filter(|d| !numeric_key(d))
        {
            if scenario {
                choices.push(choice_axis(s, def)?);
                continue;
            }
            return Err(bad(format!(
                "`{}` is a {} key ({}); a quarter-car sweep takes real or integer keys — sweep a choice in a SIL scenario (--scenario NAME), or set it with --set, one sweep per value",
                def.key,
                match def.leaf.kind {
                    Kind::Boolean => "boolean",
                    _ => "choice",
                },
                def.leaf.allowed()
            )));
        }
        let p = crate::parse_param(s).map_err(|e| match (&e, s.split_once('=')) {
            (SweepError::BadParam { why, .. }, Some((k, _))) => {
                match sdu_config::keys::find(k.trim()) {
                    // A value that is not a number for a numeric key: name the key's type.
                    Some(def) => bad(format!(
                        "{why}; `{}` takes {} numbers [{}], {}",
                        def.key,
                        match def.leaf.kind {
                            Kind::Integer => "whole",
                            _ => "real",
                        },
                        def.leaf.unit,
                        def.leaf.range
                    )),
                    None => StudyError::Sweep(e),
                }
            }
            _ => StudyError::Sweep(e),
        })?;
        // Every value the sweep can take must be allowed by the schema.
        let (lo, hi) = match &p.axis {
            Axis::Range { lo, hi, .. } => (*lo, *hi),
            Axis::List(v) => (
                v.iter().copied().fold(f64::INFINITY, f64::min),
                v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ),
        };
        known_in_range(s, &p.key, lo, hi)?;
        params.push(p);
    }
    Ok((params, choices))
}

/// The declaration of the numeric key `key` of argument `arg`, whose values `lo..hi` must
/// lie in its declared range: an unknown key (with a suggestion) or values outside the
/// range are refused, naming the range.
pub(crate) fn known_in_range(
    arg: &str,
    key: &str,
    lo: f64,
    hi: f64,
) -> Result<&'static KeyInfo, StudyError> {
    let bad = |why: String| StudyError::Param {
        arg: arg.to_string(),
        why,
    };
    let Some(def) = sdu_config::keys::find(key) else {
        return Err(bad(format!(
            "unknown key `{key}`{}; `sdu config schema` lists the keys",
            sdu_config::keys::suggest(key)
                .map(|h| format!(" (did you mean `{h}`?)"))
                .unwrap_or_default()
        )));
    };
    if !def.leaf.range.contains(lo) || !def.leaf.range.contains(hi) {
        return Err(bad(format!(
            "values {lo}..{hi} [{}] leave the allowed range of `{}`: {}",
            def.leaf.unit, def.key, def.leaf.range
        )));
    }
    Ok(def)
}

/// Every configuration value, one `config KEY=VALUE` line each: the configuration's part
/// of the [`sweep_id`], and (hashed alone) the configuration hash of a Parquet file.
pub fn config_text(base: &Config) -> String {
    let mut d = String::new();
    for key in base.iter() {
        if let Some(v) = base.value_text(key) {
            d.push_str(&format!("config {key}={v}\n"));
        }
    }
    d
}

/// The identity of the sweep: its plan, the run options of the quarter car (`speed_m_s`
/// none: each run's `vehicle.max_speed_m_s`), every configuration value and the sdu
/// version (the things that determine the runs' results).
pub fn sweep_id(plan: &Plan, q: &QuarterCarSettings, base: &Config) -> SweepId {
    let mut d = format!("sdu {}\n", env!("CARGO_PKG_VERSION"));
    d.push_str(&plan.describe());
    let bits = |v: f64| format!("{:016x}", v.to_bits());
    d.push_str(&format!(
        "speed {}\nduration {}\nsample_rate {}\nrtol {}\n",
        q.speed_m_s.map_or("vehicle.max_speed_m_s".into(), bits),
        bits(q.duration_s),
        bits(q.sample_rate_hz.unwrap_or(SAMPLE_RATE_HZ)),
        bits(q.rtol)
    ));
    d.push_str(&config_text(base));
    SweepId::of(&d)
}

/// The run options of a quarter-car run as the sweep's identity takes them (a SIL sweep
/// hashes the defaults it was given too, as it always has).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuarterCarSettings {
    /// Travel speed [m/s]; none: each run's `vehicle.max_speed_m_s`.
    pub speed_m_s: Option<f64>,
    /// Simulated time per run \[s\].
    pub duration_s: f64,
    /// The record's sample rate \[Hz\]; none: [`SAMPLE_RATE_HZ`].
    pub sample_rate_hz: Option<f64>,
    /// Integrator relative tolerance.
    pub rtol: f64,
}

/// How the best runs are chosen.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Best {
    /// The metric to optimise; none: no best-runs table.
    pub objective: Option<Objective>,
    /// The constraints a best run satisfies.
    pub constraints: Vec<Constraint>,
    /// How many best runs to keep.
    pub top: usize,
}

/// A sweep ready to run: the plan, the evaluator, the metric columns (found by
/// [`crate::metrics::discover`]) and the best-runs rules, their metrics checked.
pub struct Sweep {
    /// The plan.
    pub plan: Plan,
    /// The runs of the whole sweep.
    pub total: u64,
    /// The metric columns, alphabetical.
    pub metrics: Vec<String>,
    /// The best-runs rules.
    pub best: Best,
    evaluator: Evaluator,
}

/// How a sweep run ended.
#[cfg(feature = "parallel")]
pub struct Outcome {
    /// Whether every run of the range was written.
    pub executed: Executed,
    /// Runs that failed (their rows say why).
    pub failed: u64,
    /// The first failed run and why.
    pub first_error: Option<(u64, String)>,
    /// The best runs.
    pub top: TopK,
    /// Worker threads used.
    pub threads: usize,
    /// Wall time of the runs \[s\].
    pub elapsed_s: f64,
}

/// Where and how a sweep's rows go.
pub struct Output<'a> {
    /// The file (a temporary file; the caller renames it).
    pub file: &'a mut std::fs::File,
    /// Its name, for messages.
    pub path: &'a std::path::Path,
    /// Its format.
    pub format: OutFormat,
    /// Its first line.
    pub header: &'a ShardHeader,
    /// The configuration's hash (the Parquet file's `sdu-sweep.config`).
    pub config: SweepId,
}

#[cfg(feature = "parallel")]
thread_local! {
    /// Each worker's scratch memory for its runs (grown once to the longest run, reused).
    static SCRATCH: std::cell::RefCell<MetricsScratch> =
        std::cell::RefCell::new(MetricsScratch::default());
}

/// One evaluated run, ready to write.
#[cfg(feature = "parallel")]
struct Evaluated {
    /// The row, for the writer of the file's format.
    row: Row,
    /// Why the run failed.
    error: Option<String>,
    /// A feasible candidate for the best-runs table.
    candidate: Option<Candidate>,
}

impl Sweep {
    /// The sweep of `plan` over `subject` on the configuration `base`: the swept keys
    /// resolved, the metric columns found by one probe run per category combination, the
    /// objective's and constraints' metrics checked against them.
    pub fn new(
        base: &Config,
        plan: Plan,
        subject: Subject,
        best: Best,
    ) -> Result<Self, StudyError> {
        let total = plan.validate()?;
        let evaluator = Evaluator::new(base, &plan, subject)?;
        let metrics = crate::metrics::discover(&plan, total, &evaluator)?;
        for name in best
            .objective
            .iter()
            .map(|o| &o.metric)
            .chain(best.constraints.iter().map(|c| &c.metric))
        {
            if !metrics.contains(name) {
                return Err(StudyError::Input(format!(
                    "unknown metric `{name}`; the runs report, nearest first: {}",
                    crate::metrics::nearest_names(&metrics, name)
                )));
            }
        }
        Ok(Self {
            plan,
            total,
            metrics,
            best,
            evaluator,
        })
    }

    /// The evaluator of one run (a caller's own loop over the runs, e.g. without the
    /// `parallel` feature).
    pub fn evaluator(&self) -> &Evaluator {
        &self.evaluator
    }

    /// The columns of the sweep's file.
    pub fn layout(&self) -> CsvLayout {
        CsvLayout {
            categories: self
                .plan
                .categories
                .iter()
                .map(|c| c.name.clone())
                .collect(),
            params: self.plan.params.iter().map(|p| p.key.clone()).collect(),
            metrics: self.metrics.clone(),
        }
    }

    /// Run `range` (a shard's runs) on `threads` worker threads (none: all cores, or
    /// `RAYON_NUM_THREADS`), writing each row to `out` in run order as its chunk completes;
    /// `progress` is called once per finished run (on the workers), `stop` (SIGINT/SIGTERM)
    /// ends the range after the runs in progress. The file is finished either way (a
    /// Parquet file's metadata says how the sweep ended); an interrupted CSV's first line is
    /// the caller's to mark.
    #[cfg(feature = "parallel")]
    pub fn run(
        &self,
        range: Range<u64>,
        threads: Option<usize>,
        out: Output<'_>,
        progress: &(dyn Fn() + Sync),
        stop: &AtomicBool,
    ) -> Result<Outcome, StudyError> {
        let Output {
            file,
            path,
            format,
            header,
            config,
        } = out;
        let io_err = |e: SinkError| StudyError::Write {
            path: path.display().to_string(),
            why: chain(&e),
        };
        let layout = self.layout();
        let mut w = SweepWriter::start(format, file, header, &layout).map_err(io_err)?;
        let metric_names = &self.metrics;
        let obj_index = self
            .best
            .objective
            .as_ref()
            .and_then(|o| metric_names.iter().position(|m| *m == o.metric));
        let constraints = &self.best.constraints;
        let con_index: Vec<usize> = constraints
            .iter()
            .filter_map(|c| metric_names.iter().position(|m| *m == c.metric))
            .collect();
        let maximize = self.best.objective.as_ref().is_some_and(|o| o.maximize);
        let mut top = TopK::new(self.best.top, maximize);
        let mut failed: u64 = 0;
        let mut first_error: Option<(u64, String)> = None;
        let started = Instant::now();

        let pool = {
            let mut b = rayon::ThreadPoolBuilder::new();
            if let Some(t) = threads {
                b = b.num_threads(t);
            }
            b.build().map_err(|e| StudyError::Threads(e.to_string()))?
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
        let plan = &self.plan;
        let eval_row = |index: u64| -> Evaluated {
            let mut metrics = vec![f64::NAN; metric_names.len()];
            let status = SCRATCH.with(|s| {
                self.evaluator
                    .evaluate(plan, index, &mut s.borrow_mut(), &mut |k, v| {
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
                            .zip(constraints)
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
            progress();
            Evaluated {
                row,
                error: status.err(),
                candidate,
            }
        };
        let executed: Executed = pool.install(|| {
            crate::execute(
                range.clone(),
                chunk,
                stop,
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
                    if (index + 1 - range.start).is_multiple_of(chunk as u64) {
                        w.end_chunk().map_err(io_err)?;
                    }
                    if let Some(c) = ev.candidate {
                        top.offer(c);
                    }
                    Ok::<(), StudyError>(())
                },
            )
        })?;
        let kept = match executed {
            Executed::All => header.clone(),
            Executed::Stopped { next } => ShardHeader {
                completion: crate::Completion::Interrupted { next },
                ..header.clone()
            },
        };
        // A Parquet file's metadata and footer say how the sweep ended.
        w.finish(&crate::sink::parquet_metadata(&kept, config))
            .map_err(io_err)?;
        Ok(Outcome {
            executed,
            failed,
            first_error,
            top,
            threads,
            elapsed_s: started.elapsed().as_secs_f64(),
        })
    }
}
