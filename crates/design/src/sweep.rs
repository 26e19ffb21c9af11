//! The design-space sweep engine (feature `sweep`): what the thesis did by hand ("values …
//! discovered through an iterative process", §4.2.1), as a grid or a seeded random sample
//! over any numeric parameters times any categorical choices (concept, frame, road, …).
//!
//! The engine knows nothing of the simulation: the caller evaluates one run index
//! (`sdu sweep` builds the configuration, runs `sdu_sim::simulate` and returns the
//! metrics). This crate provides
//! - the plan: [`Axis`] per parameter (`KEY=LO..HI:N` or `KEY=A,B,C`), [`Sampling`] (grid or
//!   seeded random), categories, and the map run index → point ([`Plan::point`]);
//! - sharding ([`Shard`]: contiguous slices of the run indices, so shard files concatenate
//!   in order) and [`merge`] (a streaming k-way merge by run index that checks headers and
//!   duplicates);
//! - parallel execution in fixed-size chunks with rayon ([`execute`]): results are written
//!   in run order as each chunk completes, so memory stays flat in the number of runs;
//! - CSV rows ([`CsvLayout`]), objectives and constraints ([`Objective`], [`Constraint`])
//!   and the best-runs table ([`TopK`]).
//!
//! Random sampling is a pure function of (seed, numeric index, parameter index) — the same
//! run index gives the same point in every shard and on every machine.

use std::io::{BufRead, Write};
use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};

use sdu_model::CsvNumber;

/// A sweep that cannot be set up or run.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A swept parameter that cannot be parsed or swept.
    #[error("sweep parameter `{arg}`: {why}")]
    BadParam {
        /// The argument (or, from [`Plan::validate`], the key).
        arg: String,
        /// What is wrong and what is allowed.
        why: String,
    },
    /// A bad shard.
    #[error("shard `{arg}`: {why}")]
    BadShard {
        /// The argument.
        arg: String,
        /// What is wrong.
        why: String,
    },
    /// `--shard auto/N` whose index cannot be taken from the scheduler's environment: the
    /// variable is missing, not a whole number, out of range, or disagrees with N.
    #[error("shard `{arg}`: {why}")]
    ShardEnv {
        /// The argument (`auto/N`).
        arg: String,
        /// The variable at fault (or the pair, when neither or both are set).
        var: &'static str,
        /// What is wrong and what is allowed; names the variable.
        why: String,
    },
    /// A constraint that cannot be parsed.
    #[error("constraint `{arg}`: {why}")]
    BadConstraint {
        /// The argument.
        arg: String,
        /// What is wrong and what is allowed.
        why: String,
    },
    /// A random sweep of no runs.
    #[error("a random sweep needs at least 1 run")]
    NoRandomRuns,
    /// More than [`MAX_RUNS`] runs.
    #[error(
        "the sweep has more than {MAX_RUNS} runs; split it into smaller sweeps or sample it at random"
    )]
    TooManyRuns,
    /// The plan is empty or too large.
    #[error("{0}")]
    BadPlan(String),
    /// Reading or writing failed.
    #[error("{what}")]
    Io {
        /// What was being done.
        what: String,
        /// The OS error.
        source: std::io::Error,
    },
    /// Files that cannot be merged.
    #[error("{0}")]
    Merge(String),
    /// Stopped by SIGINT/SIGTERM (the stop flag).
    #[error("interrupted (SIGINT/SIGTERM)")]
    Interrupted,
}

/// The values one parameter takes.
#[derive(Clone, Debug, PartialEq)]
pub enum Axis {
    /// `LO..HI:N`: N points from LO to HI inclusive (grid); uniform in [LO, HI] (random).
    Range {
        /// Low end.
        lo: f64,
        /// High end.
        hi: f64,
        /// Grid points.
        n: usize,
    },
    /// `A,B,C`: these values (grid); a uniform choice among them (random).
    List(Vec<f64>),
}

impl Axis {
    /// Grid points.
    pub fn grid_len(&self) -> usize {
        match self {
            Axis::Range { n, .. } => *n,
            Axis::List(v) => v.len(),
        }
    }
    /// The `i`-th grid point.
    pub fn grid_value(&self, i: usize) -> f64 {
        match self {
            Axis::Range { lo, hi, n } => {
                if *n <= 1 {
                    *lo
                } else if i + 1 >= *n {
                    // The last point is HI itself, not HI give or take a rounding.
                    *hi
                } else {
                    lerp(*lo, *hi, (i as f64) / ((*n - 1) as f64))
                }
            }
            Axis::List(v) => v[i.min(v.len().saturating_sub(1))],
        }
    }
    /// The value for a uniform variate `u ∈ [0, 1)`.
    pub fn random_value(&self, u: f64) -> f64 {
        match self {
            Axis::Range { lo, hi, .. } => lerp(*lo, *hi, u),
            Axis::List(v) => {
                let k = ((u * v.len() as f64) as usize).min(v.len().saturating_sub(1));
                v[k]
            }
        }
    }
}

/// `lo + (hi − lo)·f` for `f ∈ [0, 1]`: inside `[lo, hi]` whatever the rounding (a range
/// ending at a key's declared limit must not step past it), and finite when `hi − lo`
/// overflows (`-1e308..1e308`).
fn lerp(lo: f64, hi: f64, f: f64) -> f64 {
    let span = hi - lo;
    let v = if span.is_finite() {
        lo + span * f
    } else {
        // Opposite signs (the span overflowed): neither product overflows.
        lo * (1.0 - f) + hi * f
    };
    // max/min, not clamp: clamp panics on an axis built with lo > hi.
    v.max(lo).min(hi)
}

/// A token of an argument as a reason quotes it: whole up to 32 characters, else cut with
/// its length (the argument is echoed beside the reason; a long one must not come twice).
fn token(s: &str) -> String {
    const MAX: usize = 32;
    let n = s.chars().count();
    if n <= MAX {
        return s.to_string();
    }
    let head: String = s.chars().take(MAX).collect();
    format!("{head}… ({n} characters)")
}

/// One swept parameter (a configuration key).
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The key, e.g. `strut.coilover.stiffness_n_per_m`.
    pub key: String,
    /// Its values.
    pub axis: Axis,
}

/// Parse `KEY=LO..HI:N`, `KEY=A,B,C` or `KEY=V`.
pub fn parse_param(arg: &str) -> Result<Param, SweepError> {
    let bad = |why: &str| SweepError::BadParam {
        arg: arg.to_string(),
        why: why.to_string(),
    };
    let Some((key, spec)) = arg.split_once('=') else {
        return Err(bad(
            "expected KEY=LO..HI:N or KEY=A,B,C, e.g. strut.coilover.stiffness_n_per_m=20000..60000:50",
        ));
    };
    let key = key.trim();
    let spec = spec.trim();
    if key.is_empty() || spec.is_empty() {
        return Err(bad("expected KEY=LO..HI:N or KEY=A,B,C"));
    }
    let num = |s: &str| -> Result<f64, SweepError> {
        let v: f64 = s
            .trim()
            .parse()
            .map_err(|_| bad(&format!("`{}` is not a number", token(s.trim()))))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(bad("values must be finite"))
        }
    };
    let axis = if let Some((range, n)) = spec.split_once("..") {
        let (hi, n) = match n.split_once(':') {
            Some((hi, n)) => (hi, n),
            None => {
                return Err(bad(
                    "a range needs its number of points: LO..HI:N, e.g. 20000..60000:50",
                ));
            }
        };
        let lo = num(range)?;
        let hi = num(hi)?;
        let n: usize = n.trim().parse().map_err(|_| {
            bad(&format!(
                "`{}` is not a whole number of points",
                token(n.trim())
            ))
        })?;
        if n == 0 {
            return Err(bad("the range has no points (N = 0); N must be >= 1"));
        }
        if n == 1 && lo != hi {
            return Err(bad(
                "N = 1 is only allowed with LO = HI; use N >= 2 for a range",
            ));
        }
        if hi < lo {
            return Err(bad("HI must not be below LO"));
        }
        Axis::Range { lo, hi, n }
    } else {
        let v = spec
            .split(',')
            .map(num)
            .collect::<Result<Vec<f64>, SweepError>>()?;
        Axis::List(v)
    };
    Ok(Param {
        key: key.to_string(),
        axis,
    })
}

/// A categorical dimension (e.g. `concept` with `coilover`, `oleo`).
#[derive(Clone, Debug, PartialEq)]
pub struct Category {
    /// Column name.
    pub name: String,
    /// Values, as written.
    pub values: Vec<String>,
}

/// Grid or random.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sampling {
    /// Every combination of the parameters' grid points.
    Grid,
    /// `runs` points, each parameter drawn independently.
    Random {
        /// Points per category combination.
        runs: u64,
        /// Seed.
        seed: u64,
    },
}

/// A whole sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Categorical dimensions (outermost; the last varies fastest).
    pub categories: Vec<Category>,
    /// Numeric parameters.
    pub params: Vec<Param>,
    /// Grid or random.
    pub sampling: Sampling,
}

/// One run's coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Run index.
    pub index: u64,
    /// Index into each category's values.
    pub categories: Vec<usize>,
    /// Parameter values, in `Plan::params` order.
    pub values: Vec<f64>,
}

/// Most runs one sweep may have.
pub const MAX_RUNS: u64 = 1 << 40;

impl Plan {
    /// Check the plan and return the number of runs.
    pub fn validate(&self) -> Result<u64, SweepError> {
        for c in &self.categories {
            if c.values.is_empty() {
                return Err(SweepError::BadPlan(format!("`{}` has no values", c.name)));
            }
        }
        for (i, p) in self.params.iter().enumerate() {
            if p.axis.grid_len() == 0 {
                return Err(SweepError::BadParam {
                    arg: p.key.clone(),
                    why: "no points".into(),
                });
            }
            if self.params[..i].iter().any(|q| q.key == p.key) {
                return Err(SweepError::BadParam {
                    arg: p.key.clone(),
                    why: "the key is swept twice".into(),
                });
            }
        }
        if let Sampling::Random { runs: 0, .. } = self.sampling {
            return Err(SweepError::NoRandomRuns);
        }
        let mut n: u64 = 1;
        for c in &self.categories {
            n = n
                .checked_mul(c.values.len() as u64)
                .ok_or(SweepError::TooManyRuns)?;
        }
        n = n
            .checked_mul(self.numeric_len()?)
            .ok_or(SweepError::TooManyRuns)?;
        if n > MAX_RUNS {
            return Err(SweepError::TooManyRuns);
        }
        Ok(n)
    }

    /// Runs per category combination.
    pub fn numeric_len(&self) -> Result<u64, SweepError> {
        match self.sampling {
            Sampling::Random { runs, .. } => Ok(runs),
            Sampling::Grid => {
                let mut n: u64 = 1;
                for p in &self.params {
                    n = n.checked_mul(p.axis.grid_len() as u64).ok_or_else(|| {
                        SweepError::BadPlan("the grid has too many points".into())
                    })?;
                }
                Ok(n)
            }
        }
    }

    /// Total runs (0 if the plan is invalid).
    pub fn len(&self) -> u64 {
        self.validate().unwrap_or(0)
    }

    /// Whether the plan has no runs.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The coordinates of run `index` (`index < len()`).
    pub fn point(&self, index: u64) -> Point {
        let nl = self.numeric_len().unwrap_or(1).max(1);
        let mut cat_index = index / nl;
        let num_index = index % nl;
        let mut cats = vec![0; self.categories.len()];
        for (k, c) in self.categories.iter().enumerate().rev() {
            let m = c.values.len().max(1) as u64;
            cats[k] = (cat_index % m) as usize;
            cat_index /= m;
        }
        let values = match self.sampling {
            Sampling::Grid => {
                let mut rest = num_index;
                let mut v = vec![0.0; self.params.len()];
                for (j, p) in self.params.iter().enumerate().rev() {
                    let m = p.axis.grid_len().max(1) as u64;
                    v[j] = p.axis.grid_value((rest % m) as usize);
                    rest /= m;
                }
                v
            }
            Sampling::Random { seed, .. } => self
                .params
                .iter()
                .enumerate()
                .map(|(j, p)| p.axis.random_value(uniform(seed, num_index, j as u64)))
                .collect(),
        };
        Point {
            index,
            categories: cats,
            values,
        }
    }
}

/// SplitMix64 finaliser.
/// The seed of run `run` of a sweep seeded with `seed` (a SIL scenario's noise, faults…):
/// distinct per run, the same on every shard and thread.
pub fn run_seed(seed: u64, run: u64) -> u64 {
    mix(seed ^ mix(run.wrapping_add(0x5eed)))
}

fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A uniform variate in [0, 1) from (seed, run, parameter), independent of any order.
pub fn uniform(seed: u64, run: u64, param: u64) -> f64 {
    let h = mix(mix(mix(seed ^ 0x9e37_79b9_7f4a_7c15).wrapping_add(run)).wrapping_add(param));
    (h >> 11) as f64 / (1u64 << 53) as f64
}

/// Slurm's task id in a job array (`sbatch --array=…`); ids start at `--array`'s first value.
pub const SLURM_ARRAY_TASK_ID: &str = "SLURM_ARRAY_TASK_ID";
/// Slurm's lowest task id of the array.
pub const SLURM_ARRAY_TASK_MIN: &str = "SLURM_ARRAY_TASK_MIN";
/// Slurm's highest task id of the array.
pub const SLURM_ARRAY_TASK_MAX: &str = "SLURM_ARRAY_TASK_MAX";
/// Slurm's number of tasks in the array.
pub const SLURM_ARRAY_TASK_COUNT: &str = "SLURM_ARRAY_TASK_COUNT";
/// Kubernetes' 0-based index of a pod of an Indexed Job (`completionMode: Indexed`).
pub const JOB_COMPLETION_INDEX: &str = "JOB_COMPLETION_INDEX";

/// One slice of a sweep: shard `index` (0-based) of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 0-based shard number.
    pub index: u64,
    /// Number of shards.
    pub count: u64,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parse `I/N`, 1-based (`1/4` … `4/4`).
    pub fn parse(arg: &str) -> Result<Self, SweepError> {
        let bad = |why: &str| SweepError::BadShard {
            arg: arg.to_string(),
            why: why.to_string(),
        };
        let (i, n) = arg
            .split_once('/')
            .ok_or_else(|| bad("expected I/N with 1 <= I <= N, e.g. 2/8"))?;
        let i: u64 = i
            .trim()
            .parse()
            .map_err(|_| bad("I is not a whole number"))?;
        let n: u64 = n
            .trim()
            .parse()
            .map_err(|_| bad("N is not a whole number"))?;
        if n == 0 || i == 0 || i > n {
            return Err(bad("need 1 <= I <= N"));
        }
        Ok(Shard {
            index: i - 1,
            count: n,
        })
    }

    /// Parse the `--shard` argument: `I/N` (1-based, [`Shard::parse`]) or `auto/N`, whose
    /// index comes from the scheduler that started this process ([`Shard::from_scheduler`]);
    /// `env` looks a variable up (`std::env::var` in the CLI, a table in tests).
    pub fn resolve(arg: &str, env: impl Fn(&str) -> Option<String>) -> Result<Self, SweepError> {
        let bad = |why: &str| SweepError::BadShard {
            arg: arg.to_string(),
            why: why.to_string(),
        };
        match arg.split_once('/') {
            Some((i, n)) if i.trim() == "auto" => {
                let count: u64 = n
                    .trim()
                    .parse()
                    .map_err(|_| bad("N is not a whole number"))?;
                if count == 0 {
                    return Err(bad("need N >= 1"));
                }
                Self::from_scheduler(count, env).map_err(|(var, why)| SweepError::ShardEnv {
                    arg: arg.to_string(),
                    var,
                    why,
                })
            }
            None if arg.trim() == "auto" => Err(bad(
                "give the number of shards too: auto/N (N = the array's task count or the \
                 Job's completions)",
            )),
            None => Err(bad(
                "expected I/N with 1 <= I <= N, e.g. 2/8, or auto/N (I from the scheduler)",
            )),
            Some(_) => Self::parse(arg),
        }
    }

    /// Shard `?` of `count`, the 0-based index taken from the scheduler's environment (`env`
    /// looks a variable up):
    /// - a Slurm job array ([`SLURM_ARRAY_TASK_ID`]): index = ID − [`SLURM_ARRAY_TASK_MIN`]
    ///   (array ids may start anywhere, `--array=1-N` as well as `0-(N-1)`; MIN is taken as 0
    ///   when unset). Where Slurm sets them, [`SLURM_ARRAY_TASK_COUNT`] must equal `count`
    ///   and [`SLURM_ARRAY_TASK_MAX`] − MIN + 1 too (the ids contiguous: no step, no list —
    ///   with `--array=1-7:2` the four tasks would not tile four shards);
    /// - a Kubernetes Indexed Job ([`JOB_COMPLETION_INDEX`], 0-based, `completions: count`).
    ///
    /// Exactly one of the two must be set. The error is the variable at fault and why, naming
    /// the variable and what is allowed.
    pub fn from_scheduler(
        count: u64,
        env: impl Fn(&str) -> Option<String>,
    ) -> Result<Self, (&'static str, String)> {
        let number = |var: &'static str| -> Result<Option<u64>, (&'static str, String)> {
            match env(var) {
                None => Ok(None),
                Some(v) => v.parse::<u64>().map(Some).map_err(|_| {
                    (
                        var,
                        format!("{var}=`{}` is not a whole number (0 or more)", token(&v)),
                    )
                }),
            }
        };
        let last = count - 1;
        let slurm = env(SLURM_ARRAY_TASK_ID).is_some();
        let k8s = env(JOB_COMPLETION_INDEX).is_some();
        let index = match (slurm, k8s) {
            (false, false) => {
                return Err((
                    "SLURM_ARRAY_TASK_ID/JOB_COMPLETION_INDEX",
                    format!(
                        "`auto` takes the shard from {SLURM_ARRAY_TASK_ID} (a Slurm job array) \
                         or {JOB_COMPLETION_INDEX} (a Kubernetes Indexed Job), and neither is \
                         set; run it as a task of one, or give I/N"
                    ),
                ));
            }
            (true, true) => {
                return Err((
                    "SLURM_ARRAY_TASK_ID/JOB_COMPLETION_INDEX",
                    format!(
                        "both {SLURM_ARRAY_TASK_ID} and {JOB_COMPLETION_INDEX} are set, so the \
                         scheduler is ambiguous; unset the one that is not this job's, or give \
                         I/N"
                    ),
                ));
            }
            (false, true) => {
                let i = number(JOB_COMPLETION_INDEX)?.unwrap_or_default();
                if i > last {
                    return Err((
                        JOB_COMPLETION_INDEX,
                        format!(
                            "{JOB_COMPLETION_INDEX}={i} is not a shard of {count}: allowed \
                             0..={last} (0-based; the Job's completions must be {count})"
                        ),
                    ));
                }
                i
            }
            (true, false) => {
                let id = number(SLURM_ARRAY_TASK_ID)?.unwrap_or_default();
                let min = number(SLURM_ARRAY_TASK_MIN)?;
                let base = min.unwrap_or(0);
                let min_text = match min {
                    Some(m) => format!("{SLURM_ARRAY_TASK_MIN}={m}"),
                    None => format!("0 ({SLURM_ARRAY_TASK_MIN} unset)"),
                };
                if let Some(c) = number(SLURM_ARRAY_TASK_COUNT)?
                    && c != count
                {
                    return Err((
                        SLURM_ARRAY_TASK_COUNT,
                        format!(
                            "{SLURM_ARRAY_TASK_COUNT}={c}, but the sweep is split into {count}: \
                             submit the array with {count} tasks (--array=0-{last}) or give \
                             auto/{c}"
                        ),
                    ));
                }
                if let Some(max) = number(SLURM_ARRAY_TASK_MAX)?
                    && max.checked_sub(base) != Some(last)
                {
                    return Err((
                        SLURM_ARRAY_TASK_MAX,
                        format!(
                            "{SLURM_ARRAY_TASK_MAX}={max} with a first id of {min_text}: the \
                             array's ids must run contiguously over {count} values (e.g. \
                             --array=0-{last} or --array=1-{count}; no step, no list)"
                        ),
                    ));
                }
                match id.checked_sub(base) {
                    Some(i) if i <= last => i,
                    Some(i) => {
                        return Err((
                            SLURM_ARRAY_TASK_ID,
                            format!(
                                "{SLURM_ARRAY_TASK_ID}={id} less {min_text} is {i}, not a shard \
                                 of {count}: allowed 0..={last} (submit the array as \
                                 --array=0-{last} or --array=1-{count})"
                            ),
                        ));
                    }
                    None => {
                        return Err((
                            SLURM_ARRAY_TASK_ID,
                            format!(
                                "{SLURM_ARRAY_TASK_ID}={id} is below the array's first id, \
                                 {min_text}"
                            ),
                        ));
                    }
                }
            }
        };
        Ok(Shard { index, count })
    }

    /// The run indices of this shard out of `total`: a contiguous slice.
    pub fn range(&self, total: u64) -> Range<u64> {
        let t = u128::from(total);
        let c = u128::from(self.count.max(1));
        let a = t * u128::from(self.index) / c;
        let b = t * u128::from(self.index + 1) / c;
        (a as u64)..(b as u64)
    }
}

/// How [`execute`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Executed {
    /// Every run of the range was handed to the sink.
    All,
    /// The stop flag was raised: the runs from the range's start up to `next` (exclusive)
    /// were handed to the sink, in order; none after.
    Stopped {
        /// The first run not handed to the sink.
        next: u64,
    },
}

/// Evaluate runs `range` in parallel, `chunk` at a time, and hand each result to `sink`
/// in run order. Memory holds one chunk of results at most.
///
/// `stop` (e.g. raised by SIGINT/SIGTERM) is looked at before each run: once it is raised,
/// the runs not yet begun are skipped, the finished runs of the current chunk are handed to
/// the sink up to the first skipped one (so the sink always sees a gapless prefix of the
/// range), and [`Executed::Stopped`] says where the prefix ends.
pub fn execute<R, E, S, X>(
    range: Range<u64>,
    chunk: usize,
    stop: &AtomicBool,
    eval: E,
    mut sink: S,
) -> Result<Executed, X>
where
    R: Send,
    E: Fn(u64) -> R + Sync,
    S: FnMut(u64, R) -> Result<(), X>,
{
    use rayon::prelude::*;
    let chunk = chunk.max(1) as u64;
    let mut start = range.start;
    while start < range.end {
        if stop.load(Ordering::Relaxed) {
            return Ok(Executed::Stopped { next: start });
        }
        let end = start.saturating_add(chunk).min(range.end);
        let results: Vec<Option<R>> = (start..end)
            .into_par_iter()
            .map(|i| (!stop.load(Ordering::Relaxed)).then(|| eval(i)))
            .collect();
        for (k, r) in results.into_iter().enumerate() {
            let index = start + k as u64;
            match r {
                Some(r) => sink(index, r)?,
                None => return Ok(Executed::Stopped { next: index }),
            }
        }
        start = end;
    }
    Ok(Executed::All)
}

/// The identity of a sweep: the 64-bit FNV-1a hash of a text that describes everything
/// that determines its runs (see [`Plan::describe`]; the caller appends the run options,
/// the configuration and the program version). Shown as 16 hex digits. Two shards with the
/// same id come from the same sweep; FNV-1a is not a cryptographic hash (it guards against
/// mistakes, not against forgery).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SweepId(pub u64);

impl SweepId {
    /// The id of the sweep `description` describes.
    pub fn of(description: &str) -> Self {
        // FNV-1a, 64 bit: offset basis and prime of the FNV specification (IETF
        // draft-eastlake-fnv).
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for &b in description.as_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        SweepId(h)
    }
}

impl std::fmt::Display for SweepId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:016x}", self.0)
    }
}

impl Plan {
    /// A canonical text of the plan (categories with their values, parameters with their
    /// axes as exact bit patterns, the sampling with its seed), one item per line: the
    /// plan's part of a [`SweepId`].
    pub fn describe(&self) -> String {
        let mut s = String::new();
        for c in &self.categories {
            s.push_str(&format!("category {:?}", c.name));
            for v in &c.values {
                s.push_str(&format!(" {v:?}"));
            }
            s.push('\n');
        }
        for p in &self.params {
            match &p.axis {
                Axis::Range { lo, hi, n } => s.push_str(&format!(
                    "param {:?} range {:016x} {:016x} {n}\n",
                    p.key,
                    lo.to_bits(),
                    hi.to_bits()
                )),
                Axis::List(v) => {
                    s.push_str(&format!("param {:?} list", p.key));
                    for x in v {
                        s.push_str(&format!(" {:016x}", x.to_bits()));
                    }
                    s.push('\n');
                }
            }
        }
        match self.sampling {
            Sampling::Grid => s.push_str("sampling grid\n"),
            Sampling::Random { runs, seed } => {
                s.push_str(&format!("sampling random {runs} seed {seed}\n"));
            }
        }
        s
    }
}

/// Whether a sweep file holds all its runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Completion {
    /// Every run of the file's range is in it.
    Complete,
    /// The sweep was interrupted (SIGINT/SIGTERM): the file holds the runs from its
    /// range's start up to `next` (exclusive).
    Interrupted {
        /// The first run that is not in the file.
        next: u64,
    },
}

/// The first line of every sweep CSV, a `#` comment that identifies the file:
///
/// ```text
/// # sdu-sweep format=1 sweep=9f3a0c1d2e4b5a67 config=52c7d1e07a9f3b04 shard=2/3 runs=33..66 total=100 state=complete
/// # sdu-sweep format=1 sweep=9f3a0c1d2e4b5a67 config=52c7d1e07a9f3b04 shard=2/3 runs=33..66 total=100 state=interrupted done=33..51
/// ```
///
/// `config=` is the configuration's hash (the `sdu-sweep.config` of a Parquet sweep file),
/// so that a merge of CSV shards can write the Parquet file of the unsharded sweep; a
/// first line without it (files written before it was added) still reads, and merges to
/// CSV. `runs=A..B` are the run indices A to B − 1 (a half-open range, as the shard's slice of
/// `total`); `done=A..C` (interrupted files only) the ones the file holds. The column
/// header follows on line 2. An unsharded sweep is `shard=1/1 runs=0..total`, and so is a
/// merge, so that the two are byte-identical.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShardHeader {
    /// The sweep.
    pub sweep: SweepId,
    /// The configuration's hash ([`SweepId::of`] its text); none in the first line of a
    /// file written before the line carried it.
    pub config: Option<SweepId>,
    /// Which slice.
    pub shard: Shard,
    /// Its runs (`shard.range(total)`).
    pub runs: Range<u64>,
    /// Runs of the whole sweep.
    pub total: u64,
    /// Whether the file holds all of `runs`.
    pub completion: Completion,
}

/// The start of a sweep CSV's first line.
pub const HEADER_TAG: &str = "# sdu-sweep";

/// The version of the sweep CSV layout [`ShardHeader`] writes and reads.
pub const FORMAT: u32 = 1;

/// `run A` or `runs A..=B` for messages (`no runs` when empty).
pub fn runs_text(r: &Range<u64>) -> String {
    if r.is_empty() {
        "no runs".into()
    } else if r.end - r.start == 1 {
        format!("run {}", r.start)
    } else {
        format!("runs {}..={}", r.start, r.end - 1)
    }
}

/// [`runs_text`] with a verb in its number: `run 5 is`, `runs 3..=5 are`.
fn runs_verb(r: &Range<u64>, one: &str, many: &str) -> String {
    let verb = if r.end - r.start == 1 { one } else { many };
    format!("{} {verb}", runs_text(r))
}

impl ShardHeader {
    /// The header of shard `shard` of a sweep of `total` runs, complete, without a
    /// configuration hash (set [`Self::config`]).
    pub fn new(sweep: SweepId, shard: Shard, total: u64) -> Self {
        Self {
            sweep,
            config: None,
            shard,
            runs: shard.range(total),
            total,
            completion: Completion::Complete,
        }
    }

    /// The runs the file holds.
    pub fn held(&self) -> Range<u64> {
        match self.completion {
            Completion::Complete => self.runs.clone(),
            Completion::Interrupted { next } => self.runs.start..next,
        }
    }

    /// The line, with its line end.
    pub fn line(&self) -> String {
        let state = match self.completion {
            Completion::Complete => "state=complete".to_string(),
            Completion::Interrupted { next } => {
                format!("state=interrupted done={}..{next}", self.runs.start)
            }
        };
        let config = self
            .config
            .map(|c| format!(" config={c}"))
            .unwrap_or_default();
        format!(
            "{HEADER_TAG} format={FORMAT} sweep={}{config} shard={}/{} runs={}..{} total={} {state}\n",
            self.sweep,
            self.shard.index + 1,
            self.shard.count,
            self.runs.start,
            self.runs.end,
            self.total
        )
    }

    /// Parse a first line (without its line end); the error says what is wrong.
    pub fn parse(line: &str) -> Result<Self, String> {
        let not_ours = || {
            format!(
                "not a sweep CSV of sdu: the first line must be `{HEADER_TAG} format={FORMAT} …` \
                 (sdu sweep writes it)"
            )
        };
        let Some(rest) = line.strip_prefix(HEADER_TAG) else {
            return Err(not_ours());
        };
        let mut fields = std::collections::BTreeMap::new();
        for kv in rest.split_ascii_whitespace() {
            let Some((k, v)) = kv.split_once('=') else {
                return Err(format!("`{kv}` in the first line is not KEY=VALUE"));
            };
            if fields.insert(k, v).is_some() {
                return Err(format!("`{k}` twice in the first line"));
            }
        }
        let get = |k: &str| {
            fields
                .get(k)
                .copied()
                .ok_or_else(|| format!("the first line has no `{k}=`"))
        };
        let number = |k: &str| -> Result<u64, String> {
            let v = get(k)?;
            v.parse()
                .map_err(|_| format!("`{k}={v}` in the first line is not a whole number"))
        };
        let range = |k: &str| -> Result<Range<u64>, String> {
            let v = get(k)?;
            let bad = || format!("`{k}={v}` in the first line is not a range A..B");
            let (a, b) = v.split_once("..").ok_or_else(bad)?;
            let (a, b): (u64, u64) = (a.parse().map_err(|_| bad())?, b.parse().map_err(|_| bad())?);
            if b < a {
                return Err(bad());
            }
            Ok(a..b)
        };
        let format = number("format")?;
        if format != u64::from(FORMAT) {
            return Err(format!(
                "sweep CSV format {format}; this sdu reads format {FORMAT}"
            ));
        }
        let hash = |k: &str, text: &str| match u64::from_str_radix(text, 16) {
            Ok(v) if text.len() == 16 => Ok(SweepId(v)),
            _ => Err(format!("`{k}={text}` is not 16 hex digits")),
        };
        let sweep = hash("sweep", get("sweep")?)?;
        let config = match fields.get("config") {
            Some(text) => Some(hash("config", text)?),
            None => None,
        };
        let shard = Shard::parse(get("shard")?).map_err(|e| format!("in the first line: {e}"))?;
        let runs = range("runs")?;
        let total = number("total")?;
        if shard.range(total) != runs {
            return Err(format!(
                "`runs={}..{}` is not shard {}/{} of {total} runs ({}..{})",
                runs.start,
                runs.end,
                shard.index + 1,
                shard.count,
                shard.range(total).start,
                shard.range(total).end
            ));
        }
        let completion = match get("state")? {
            "complete" => Completion::Complete,
            "interrupted" => {
                let done = range("done")?;
                if done.start != runs.start || done.end > runs.end {
                    return Err(format!(
                        "`done={}..{}` is not a part of runs {}..{} from its start",
                        done.start, done.end, runs.start, runs.end
                    ));
                }
                Completion::Interrupted { next: done.end }
            }
            other => {
                return Err(format!(
                    "`state={other}` in the first line; expected complete or interrupted"
                ));
            }
        };
        Ok(Self {
            sweep,
            config,
            shard,
            runs,
            total,
            completion,
        })
    }
}

/// The CSV columns: `run`, categories, parameters, `status`, metrics.
///
/// Rows are written with the `csv` crate (a cell with a comma, quote or line break is
/// quoted, so category values and error messages read back exactly) and every number as
/// [`CsvNumber`] (shortest round-trip text, empty for NaN).
#[derive(Clone, Debug, PartialEq)]
pub struct CsvLayout {
    /// Category column names.
    pub categories: Vec<String>,
    /// Parameter keys.
    pub params: Vec<String>,
    /// Metric names.
    pub metrics: Vec<String>,
}

/// One CSV record (with its line end) as text.
fn csv_line<I, T>(fields: I) -> String
where
    I: IntoIterator<Item = T>,
    T: AsRef<[u8]>,
{
    let mut w = csv::WriterBuilder::new()
        .buffer_capacity(256)
        .from_writer(Vec::with_capacity(256));
    // Writing to memory cannot fail; the fields are text, so the bytes are UTF-8.
    if w.write_record(fields).is_err() {
        return String::new();
    }
    w.into_inner()
        .ok()
        .and_then(|b| String::from_utf8(b).ok())
        .unwrap_or_default()
}

impl CsvLayout {
    /// The header line (with newline).
    pub fn header(&self) -> String {
        let cols = std::iter::once("run")
            .chain(self.categories.iter().map(String::as_str))
            .chain(self.params.iter().map(String::as_str))
            .chain(std::iter::once("status"))
            .chain(self.metrics.iter().map(String::as_str));
        csv_line(cols)
    }
    /// One row (with newline).
    pub fn row(
        &self,
        run: u64,
        cats: &[&str],
        params: &[f64],
        status: &str,
        metrics: &[f64],
    ) -> String {
        let num = |v: &f64| CsvNumber(*v).to_string();
        let cells = std::iter::once(run.to_string())
            .chain(cats.iter().map(|c| (*c).to_string()))
            .chain(params.iter().map(num))
            .chain(std::iter::once(status.to_string()))
            .chain(metrics.iter().map(num));
        csv_line(cells)
    }

    /// The layout of a sweep CSV's column header `names` (line 2), the inverse of
    /// [`Self::header`]: `run`, then the categories, the parameters, `status` and the
    /// metrics. Which columns between `run` and `status` are categories and which are
    /// parameters is what `kind` says of each name (the declarations the sweep builds its
    /// columns from); a name it does not know, or a category after a parameter, is refused
    /// (the error names the column).
    pub fn from_header<S: AsRef<str>>(
        names: &[S],
        kind: impl Fn(&str) -> Option<ColumnKind>,
    ) -> Result<Self, String> {
        let names: Vec<&str> = names.iter().map(AsRef::as_ref).collect();
        let expected = "a sweep's columns are run, the categories, the parameters, status, \
                        then the metrics";
        if names.first() != Some(&"run") {
            return Err(format!(
                "the first column is `{}`, not `run`; {expected}",
                names.first().copied().unwrap_or_default()
            ));
        }
        let Some(status) = names.iter().position(|n| *n == "status") else {
            return Err(format!("no `status` column; {expected}"));
        };
        let mut layout = CsvLayout {
            categories: Vec::new(),
            params: Vec::new(),
            metrics: names[status + 1..].iter().map(|n| n.to_string()).collect(),
        };
        for name in &names[1..status] {
            match kind(name) {
                Some(ColumnKind::Category) if layout.params.is_empty() => {
                    layout.categories.push(name.to_string());
                }
                Some(ColumnKind::Category) => {
                    return Err(format!(
                        "column `{name}` (a category) after the parameter `{}`; {expected}",
                        layout.params[layout.params.len() - 1]
                    ));
                }
                Some(ColumnKind::Param) => layout.params.push(name.to_string()),
                None => {
                    return Err(format!(
                        "column `{name}` is neither a category of `sdu sweep` nor a \
                         configuration key of this sdu (`sdu config schema`); {expected}"
                    ));
                }
            }
        }
        Ok(layout)
    }

    /// The typed cells of one row (the inverse of [`Self::row`]): the run index, the
    /// category texts, the parameters, the status and the metrics, every number read back
    /// exactly from its shortest round-trip text and an empty cell as NaN (a number that
    /// was not finite: [`CsvNumber`] writes NaN and ±∞ alike). The error names the column.
    pub fn read_row<'a>(&self, fields: impl IntoIterator<Item = &'a str>) -> Result<Cells, String> {
        let mut fields = fields.into_iter();
        let mut next = |name: &str| {
            fields
                .next()
                .ok_or_else(|| format!("no `{name}` field (the row is cut short)"))
        };
        let number = |name: &str, text: &str| -> Result<f64, String> {
            if text.is_empty() {
                return Ok(f64::NAN);
            }
            match text.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(format!(
                    "column `{name}`: `{text}` is not a number as sdu writes one (a finite \
                     decimal, or an empty cell for none)"
                )),
            }
        };
        let run_text = next("run")?;
        let run = run_text
            .parse::<u64>()
            .map_err(|_| format!("column `run`: `{run_text}` is not a run index"))?;
        let mut cells = Cells {
            run,
            categories: Vec::with_capacity(self.categories.len()),
            params: Vec::with_capacity(self.params.len()),
            status: String::new(),
            metrics: Vec::with_capacity(self.metrics.len()),
        };
        for name in &self.categories {
            cells.categories.push(next(name)?.to_string());
        }
        for name in &self.params {
            cells.params.push(number(name, next(name)?)?);
        }
        cells.status = next("status")?.to_string();
        for name in &self.metrics {
            cells.metrics.push(number(name, next(name)?)?);
        }
        if fields.next().is_some() {
            return Err(format!(
                "more fields than the {} columns of the header",
                2 + self.categories.len() + self.params.len() + self.metrics.len()
            ));
        }
        Ok(cells)
    }
}

/// What a column of a sweep CSV between `run` and `status` holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColumnKind {
    /// A category (text: a concept, a floor, a choice key's name).
    Category,
    /// A swept parameter (a number: a real or integer configuration key).
    Param,
}

/// The typed cells of one sweep CSV row ([`CsvLayout::read_row`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Cells {
    /// Run index.
    pub run: u64,
    /// One text per category column.
    pub categories: Vec<String>,
    /// One number per parameter column.
    pub params: Vec<f64>,
    /// `ok` or the error.
    pub status: String,
    /// One number per metric column (NaN for an empty cell).
    pub metrics: Vec<f64>,
}

/// What to optimise.
#[derive(Clone, Debug, PartialEq)]
pub struct Objective {
    /// Metric name.
    pub metric: String,
    /// Maximise instead of minimise.
    pub maximize: bool,
}

/// Comparison of a constraint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// `<=`.
    Le,
    /// `>=`.
    Ge,
    /// `<`.
    Lt,
    /// `>`.
    Gt,
}

/// `METRIC<=VALUE` (also `>=`, `<`, `>`).
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    /// Metric name.
    pub metric: String,
    /// Comparison.
    pub op: Op,
    /// Bound.
    pub value: f64,
}

impl Constraint {
    /// Parse `METRIC<=VALUE`.
    pub fn parse(arg: &str) -> Result<Self, SweepError> {
        for (tok, op) in [("<=", Op::Le), (">=", Op::Ge), ("<", Op::Lt), (">", Op::Gt)] {
            if let Some((m, v)) = arg.split_once(tok) {
                let value: f64 = v.trim().parse().map_err(|_| SweepError::BadConstraint {
                    arg: arg.to_string(),
                    why: format!("`{}` is not a number", token(v.trim())),
                })?;
                if value.is_nan() {
                    // NaN compares false with everything: every run would fail it.
                    return Err(SweepError::BadConstraint {
                        arg: arg.to_string(),
                        why: "the bound is NaN; give a number, e.g. max_stroke_m<=0.01".into(),
                    });
                }
                let metric = m.trim().to_string();
                if metric.is_empty() {
                    break;
                }
                return Ok(Constraint { metric, op, value });
            }
        }
        Err(SweepError::BadConstraint {
            arg: arg.to_string(),
            why: "expected METRIC<=VALUE (or >=, <, >), e.g. max_stroke_m<=0.01".into(),
        })
    }
    /// Whether `v` satisfies it (NaN never does).
    pub fn holds(&self, v: f64) -> bool {
        match self.op {
            Op::Le => v <= self.value,
            Op::Ge => v >= self.value,
            Op::Lt => v < self.value,
            Op::Gt => v > self.value,
        }
    }
}

/// A candidate for the best-runs table.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    /// Run index.
    pub run: u64,
    /// Objective value.
    pub objective: f64,
    /// Category values.
    pub categories: Vec<String>,
    /// Parameter values.
    pub params: Vec<f64>,
    /// All metrics.
    pub metrics: Vec<f64>,
}

/// The best `k` runs so far (ties: the lower run index first).
#[derive(Clone, Debug)]
pub struct TopK {
    k: usize,
    maximize: bool,
    items: Vec<Candidate>,
}

impl TopK {
    /// Keep the best `k`.
    pub fn new(k: usize, maximize: bool) -> Self {
        Self {
            k,
            maximize,
            items: Vec::new(),
        }
    }
    fn better(&self, a: &Candidate, b: &Candidate) -> bool {
        let (x, y) = (a.objective, b.objective);
        if x == y {
            return a.run < b.run;
        }
        if self.maximize { x > y } else { x < y }
    }
    /// Offer a candidate (NaN objectives are ignored).
    pub fn offer(&mut self, c: Candidate) {
        if c.objective.is_nan() || self.k == 0 {
            return;
        }
        if self.items.len() == self.k
            && let Some(last) = self.items.last()
            && !self.better(&c, last)
        {
            return;
        }
        let pos = self
            .items
            .iter()
            .position(|x| self.better(&c, x))
            .unwrap_or(self.items.len());
        self.items.insert(pos, c);
        self.items.truncate(self.k);
    }
    /// Best first.
    pub fn items(&self) -> &[Candidate] {
        &self.items
    }
}

/// What a merge did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MergeStats {
    /// Files merged.
    pub files: usize,
    /// Rows written: every run of the sweep, `0..rows`.
    pub rows: u64,
    /// The sweep.
    pub sweep: SweepId,
}

/// The longest line (and the longest row, with its line end) [`merge`] reads: 1 MiB. A
/// sweep row is a few hundred bytes (≈ 30 numbers and a status); an error message in the
/// status column a few hundred more. Assumed: 1000× that, so no row sdu writes comes near,
/// while a file that is not a sweep CSV (`/dev/zero`, a binary file) is refused after at
/// most this many bytes instead of filling the memory.
pub const MAX_ROW_BYTES: usize = 1 << 20;

/// What the CSV reader of [`merge`] reads ahead of the row it returns (its buffer).
const CSV_BUFFER_BYTES: usize = 64 << 10;

/// The error [`LineIndex`] reads when a row grows past [`MAX_ROW_BYTES`].
#[derive(Debug, thiserror::Error)]
#[error("a row longer than {MAX_ROW_BYTES} bytes")]
struct RowTooLong;

/// A reader that remembers where its line ends are, for the line numbers of
/// [`merge`]'s messages: the `csv` crate's own `Position::line` lags behind blank lines
/// and CRLF line ends (rust-csv issues 208 and 395), its byte offsets do not.
///
/// It keeps the runs of `\r`/`\n` bytes from the start of the current row on ([`line_at`]
/// forgets those before it; rows only move forward), and refuses to read more than
/// [`MAX_ROW_BYTES`] (plus the CSV reader's buffer) past the current row's start, so its
/// memory, and the CSV reader's, stays bounded whatever the input.
///
/// [`line_at`]: LineIndex::line_at
struct LineIndex<R> {
    inner: R,
    /// Bytes handed out so far.
    offset: u64,
    /// Line ends (`\n`) handed out so far, plus the lines read before this reader.
    newlines: u64,
    /// Line ends before the first kept run.
    base: u64,
    /// Runs of line-end bytes: start, end (exclusive), line ends up to its end.
    runs: std::collections::VecDeque<(u64, u64, u64)>,
    /// Where the current row starts.
    row_start: u64,
    /// The last byte handed out.
    last: Option<u8>,
}

impl<R> LineIndex<R> {
    /// A reader over `inner`, whose first byte is on line `lines_before + 1`.
    fn new(inner: R, lines_before: u64) -> Self {
        Self {
            inner,
            offset: 0,
            newlines: lines_before,
            base: lines_before,
            runs: std::collections::VecDeque::new(),
            row_start: 0,
            last: None,
        }
    }
    /// The line (from 1) of the record the CSV reader says starts at byte `pos`: csv
    /// reports the first byte after the previous record, so skip the line ends there.
    /// Forgets the line ends before `pos`.
    fn line_at(&mut self, pos: u64) -> u64 {
        while let Some(&(_, end, n)) = self.runs.front() {
            if end > pos {
                break;
            }
            self.base = n;
            self.runs.pop_front();
        }
        match self.runs.front() {
            Some(&(start, _, n)) if start <= pos => n + 1,
            _ => self.base + 1,
        }
    }
}

impl<R: std::io::Read> std::io::Read for LineIndex<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let ahead = self.offset - self.row_start;
        let allowed = (MAX_ROW_BYTES + CSV_BUFFER_BYTES) as u64;
        if ahead > allowed {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                RowTooLong,
            ));
        }
        let room = usize::try_from(allowed + 1 - ahead).unwrap_or(usize::MAX);
        let n = buf.len().min(room);
        let n = self.inner.read(&mut buf[..n])?;
        for &b in &buf[..n] {
            if b == b'\n' || b == b'\r' {
                self.newlines += u64::from(b == b'\n');
                match self.runs.back_mut() {
                    Some(run) if run.1 == self.offset => {
                        run.1 += 1;
                        run.2 = self.newlines;
                    }
                    _ => self
                        .runs
                        .push_back((self.offset, self.offset + 1, self.newlines)),
                }
            }
            self.offset += 1;
        }
        if n > 0 {
            self.last = Some(buf[n - 1]);
        }
        Ok(n)
    }
}

/// Read the first line of `r` (at most [`MAX_ROW_BYTES`]), without its line end.
fn first_line<R: BufRead>(name: &str, r: &mut R) -> Result<String, SweepError> {
    let mut buf = Vec::new();
    std::io::Read::take(&mut *r, MAX_ROW_BYTES as u64 + 1)
        .read_until(b'\n', &mut buf)
        .map_err(|source| SweepError::Io {
            what: format!("cannot read {name}"),
            source,
        })?;
    if buf.is_empty() {
        return Err(SweepError::Merge(format!("{name}: empty file")));
    }
    if buf.last() != Some(&b'\n') {
        return Err(SweepError::Merge(if buf.len() > MAX_ROW_BYTES {
            format!(
                "{name}:1: the first line is longer than {MAX_ROW_BYTES} bytes; not a sweep CSV"
            )
        } else {
            format!("{name}:1: the file ends in its first line; not a sweep CSV")
        }));
    }
    buf.pop();
    if buf.last() == Some(&b'\r') {
        buf.pop();
    }
    String::from_utf8(buf)
        .map_err(|_| SweepError::Merge(format!("{name}:1: not UTF-8 text; not a sweep CSV")))
}

/// Merge the shard CSVs of one sweep (as `sdu sweep --shard I/N` writes them, any order)
/// into the CSV of the whole sweep, byte for byte what the unsharded sweep writes, streaming
/// one row at a time.
///
/// Refused, before any row is written, with the run indices named: a file without a
/// [`ShardHeader`]; an interrupted shard ([`Completion::Interrupted`]); shards of different
/// sweeps ([`SweepId`]); runs in no file (a missing shard) or in two (a duplicate); column
/// headers that differ. Refused while reading, naming the file and line: a row with another
/// number of fields than the header or without its line end (a file cut mid-row); a row
/// that is not the next run (unsorted, a repeat, or rows missing from a truncated file);
/// text that is not UTF-8; a row longer than [`MAX_ROW_BYTES`]. `stop` (raised by
/// SIGINT/SIGTERM) ends the merge with [`SweepError::Interrupted`].
///
/// Read and written with the `csv` crate, so quoted cells pass through intact.
pub fn merge<R: BufRead, W: Write>(
    inputs: Vec<(String, R)>,
    out: W,
    stop: &AtomicBool,
) -> Result<MergeStats, SweepError> {
    merge_into(inputs, &mut CsvSink::Start(Some(out)), stop)
}

/// One checked row of a merge, as [`MergeSink::row`] gets it.
pub struct MergedRow<'a>(&'a csv::ByteRecord);

impl<'a> MergedRow<'a> {
    /// Its fields, in column order (UTF-8: the merge refuses a row that is not, before it
    /// hands the row over).
    pub fn fields(&self) -> impl Iterator<Item = &'a str> + 'a {
        self.0
            .iter()
            .map(|f| std::str::from_utf8(f).unwrap_or_default())
    }
}

/// Where [`merge_into`] writes the merged sweep: called only once every input is checked
/// (one sweep, every run exactly once, none interrupted, the same column header), then row
/// by row in run order; a row the merge refuses later (a truncated shard) ends it with the
/// error, and the caller drops what was written.
pub trait MergeSink {
    /// The merged file's first line (`header`: the unsharded sweep's, `shard=1/1`) and its
    /// column header (`columns`, line 2 of the file `from`, the same in every file).
    fn begin(
        &mut self,
        header: &ShardHeader,
        columns: &[String],
        from: &str,
    ) -> Result<(), SweepError>;
    /// One row: the next run, with the header's number of fields. A [`SweepError::Merge`]
    /// says what is wrong with the row; the merge names its file and line.
    fn row(&mut self, row: MergedRow<'_>) -> Result<(), SweepError>;
    /// After the last row.
    fn end(&mut self) -> Result<(), SweepError>;
}

/// The CSV of a merge: byte for byte the unsharded sweep's.
enum CsvSink<W: Write> {
    /// Before [`MergeSink::begin`].
    Start(Option<W>),
    /// Writing (boxed: one per merge, and the writer is large).
    Rows(Box<csv::Writer<W>>),
}

impl<W: Write> CsvSink<W> {
    fn write_error(e: csv::Error) -> SweepError {
        SweepError::Io {
            what: "cannot write the merged CSV".into(),
            source: match e.into_kind() {
                csv::ErrorKind::Io(source) => source,
                other => std::io::Error::other(format!("{other:?}")),
            },
        }
    }
    fn rows(&mut self) -> Result<&mut csv::Writer<W>, SweepError> {
        match self {
            CsvSink::Rows(w) => Ok(w),
            CsvSink::Start(_) => Err(SweepError::Io {
                what: "cannot write the merged CSV".into(),
                source: std::io::Error::other("a row before the header (a bug of sdu)"),
            }),
        }
    }
}

impl<W: Write> MergeSink for CsvSink<W> {
    fn begin(
        &mut self,
        header: &ShardHeader,
        columns: &[String],
        _from: &str,
    ) -> Result<(), SweepError> {
        let CsvSink::Start(Some(mut out)) = std::mem::replace(self, CsvSink::Start(None)) else {
            return Err(SweepError::Io {
                what: "cannot write the merged CSV".into(),
                source: std::io::Error::other("begun twice (a bug of sdu)"),
            });
        };
        out.write_all(header.line().as_bytes())
            .map_err(|source| SweepError::Io {
                what: "cannot write the merged CSV".into(),
                source,
            })?;
        let mut out = csv::WriterBuilder::new().flexible(false).from_writer(out);
        out.write_record(columns).map_err(Self::write_error)?;
        *self = CsvSink::Rows(Box::new(out));
        Ok(())
    }
    fn row(&mut self, row: MergedRow<'_>) -> Result<(), SweepError> {
        self.rows()?
            .write_byte_record(row.0)
            .map_err(Self::write_error)
    }
    fn end(&mut self) -> Result<(), SweepError> {
        self.rows()?.flush().map_err(|e| SweepError::Io {
            what: "cannot write the merged CSV".into(),
            source: e,
        })
    }
}

/// [`merge`] into any [`MergeSink`] (the CSV, or the CLI's Parquet writer): the same
/// checks, the same refusals, the rows handed over one at a time in run order.
pub fn merge_into<R: BufRead, S: MergeSink>(
    inputs: Vec<(String, R)>,
    sink: &mut S,
    stop: &AtomicBool,
) -> Result<MergeStats, SweepError> {
    if inputs.is_empty() {
        return Err(SweepError::Merge(
            "nothing to merge: give at least one CSV".into(),
        ));
    }
    struct Src<R> {
        name: String,
        header: ShardHeader,
        reader: csv::Reader<LineIndex<R>>,
        record: csv::ByteRecord,
        /// Where the last record read starts.
        last_start: u64,
    }
    /// `name:line` of the record that starts at `pos`.
    fn at<R: BufRead>(s: &mut Src<R>, pos: Option<&csv::Position>) -> String {
        match pos {
            Some(p) => format!("{}:{}", s.name, s.reader.get_mut().line_at(p.byte())),
            None => s.name.clone(),
        }
    }
    /// Read the next record into `s.record`, checked: `Ok(false)` at the end of the file.
    fn next_record<R: BufRead>(s: &mut Src<R>, fields: Option<usize>) -> Result<bool, SweepError> {
        let more = match s.reader.read_byte_record(&mut s.record) {
            Ok(more) => more,
            Err(e) => {
                let at = match e.position() {
                    Some(p) => at(s, Some(p)),
                    // An I/O error has no position: the row it was in started here.
                    None => {
                        let row = s.reader.get_ref().row_start;
                        format!("{}:{}", s.name, s.reader.get_mut().line_at(row))
                    }
                };
                let text = e.to_string();
                return Err(match e.into_kind() {
                    csv::ErrorKind::Io(source)
                        if source.get_ref().is_some_and(|x| x.is::<RowTooLong>()) =>
                    {
                        SweepError::Merge(format!(
                            "{at}: a row longer than {MAX_ROW_BYTES} bytes; not a sweep CSV"
                        ))
                    }
                    csv::ErrorKind::Io(source) => SweepError::Io {
                        what: format!("cannot read {}", s.name),
                        source,
                    },
                    _ => SweepError::Merge(format!("{at}: {text}")),
                });
            }
        };
        if !more {
            if s.reader.get_ref().last.is_some_and(|b| b != b'\n') {
                // The last row of the file has no line end: it was cut off (sdu ends every
                // row with one).
                let line = s.reader.get_mut().line_at(s.last_start);
                return Err(SweepError::Merge(format!(
                    "{}:{line}: the last row has no line end; the file is cut short mid-row",
                    s.name
                )));
            }
            return Ok(false);
        }
        let pos = s.record.position().cloned();
        let start = pos.as_ref().map_or(0, csv::Position::byte);
        let next = s.reader.position().byte();
        if next - start > MAX_ROW_BYTES as u64 {
            return Err(SweepError::Merge(format!(
                "{}: a row longer than {MAX_ROW_BYTES} bytes; not a sweep CSV",
                at(s, pos.as_ref())
            )));
        }
        if let Some(n) = fields
            && s.record.len() != n
        {
            return Err(SweepError::Merge(format!(
                "{}: {} field(s) where the header has {n}; the file is cut short (a row cut \
                 off?) or not a sweep CSV",
                at(s, pos.as_ref()),
                s.record.len()
            )));
        }
        if s.record.iter().any(|f| std::str::from_utf8(f).is_err()) {
            return Err(SweepError::Merge(format!(
                "{}: not UTF-8 text; a sweep CSV is UTF-8",
                at(s, pos.as_ref())
            )));
        }
        // The line ends before this row are no longer needed; the limit counts from here.
        s.reader.get_mut().line_at(start);
        s.last_start = start;
        s.reader.get_mut().row_start = next;
        Ok(true)
    }

    // Every file's first line, then its column header.
    let mut srcs: Vec<Src<R>> = Vec::with_capacity(inputs.len());
    for (name, mut r) in inputs {
        let line = first_line(&name, &mut r)?;
        let header = ShardHeader::parse(&line)
            .map_err(|why| SweepError::Merge(format!("{name}:1: {why}")))?;
        if let Completion::Interrupted { next } = header.completion {
            return Err(SweepError::Merge(format!(
                "{name}: shard {}/{} was interrupted: it holds {} of its {}; {} not run \
                 (run `sdu sweep … --shard {}/{}` again)",
                header.shard.index + 1,
                header.shard.count,
                runs_text(&header.held()),
                runs_text(&header.runs),
                runs_verb(&(next..header.runs.end), "was", "were"),
                header.shard.index + 1,
                header.shard.count,
            )));
        }
        if let Some(first) = srcs.first()
            && (first.header.sweep != header.sweep
                || first.header.total != header.total
                || first.header.config != header.config)
        {
            // The configuration hashes are named only where they differ (the sweep ids then
            // differ too, unless a first line was edited).
            let config = |h: &ShardHeader| match h.config {
                Some(c) if first.header.config != header.config => format!(", config {c}"),
                None if first.header.config != header.config => ", no config".into(),
                _ => String::new(),
            };
            return Err(SweepError::Merge(format!(
                "{name} is from another sweep than {} (sweep {} of {} runs{}, not {} of {}{}): \
                 only the shards of one sweep — the same parameters, sampling and seed, \
                 categories, run options, configuration and sdu version — can be merged",
                first.name,
                header.sweep,
                header.total,
                config(&header),
                first.header.sweep,
                first.header.total,
                config(&first.header)
            )));
        }
        let reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .buffer_capacity(CSV_BUFFER_BYTES)
            .from_reader(LineIndex::new(r, 1));
        let mut s = Src {
            name,
            header,
            reader,
            record: csv::ByteRecord::new(),
            last_start: 0,
        };
        if !next_record(&mut s, None)? {
            return Err(SweepError::Merge(format!(
                "{}:2: no column header after the first line; the file is cut short",
                s.name
            )));
        }
        if let Some(first) = srcs.first()
            && first.record != s.record
        {
            // Fewer columns that begin like the first file's (the last one maybe cut): a
            // file cut short in its header.
            let n = s.record.len();
            let cut = n < first.record.len()
                && (0..n).all(|i| {
                    let (a, b) = (&first.record[i], &s.record[i]);
                    a == b || (i + 1 == n && a.starts_with(b))
                });
            return Err(SweepError::Merge(if cut {
                format!(
                    "{}:2: the column header is cut short ({n} of {} columns); the file is \
                     truncated",
                    s.name,
                    first.record.len()
                )
            } else {
                format!(
                    "{}:2: the column header differs from {}'s; only shards of the same sweep \
                     can be merged",
                    s.name, first.name
                )
            }));
        }
        srcs.push(s);
    }
    // The files' runs must tile the sweep's: none missing, none twice.
    srcs.sort_by_key(|s| (s.header.runs.start, s.header.runs.end));
    let total = srcs[0].header.total;
    let sweep = srcs[0].header.sweep;
    let missing = |gap: Range<u64>, srcs: &[Src<R>]| {
        // Name the missing shards when every file is a shard of the same split.
        let count = srcs[0].header.shard.count;
        let mut hint = String::new();
        if srcs.iter().all(|s| s.header.shard.count == count) {
            let gone: Vec<String> = (0..count)
                .filter(|&i| !srcs.iter().any(|s| s.header.shard.index == i))
                .map(|i| format!("{}/{count}", i + 1))
                .collect();
            if !gone.is_empty() {
                hint = format!(" (missing: shard {})", gone.join(", "));
            }
        }
        SweepError::Merge(format!(
            "{} of the sweep's {total} {} in none of the files{hint}; merge every shard",
            runs_text(&gap),
            if gap.end - gap.start == 1 {
                "is"
            } else {
                "are"
            }
        ))
    };
    let mut covered = 0;
    for (k, s) in srcs.iter().enumerate() {
        let r = &s.header.runs;
        if r.is_empty() {
            continue;
        }
        if r.start > covered {
            return Err(missing(covered..r.start, &srcs));
        }
        if r.start < covered {
            let other = srcs[..k]
                .iter()
                .rev()
                .find(|o| o.header.runs.end > r.start)
                .map_or("another file", |o| o.name.as_str());
            return Err(SweepError::Merge(format!(
                "{} in both {other} and {}: a shard given twice, or shards of two splits \
                 that overlap",
                runs_verb(&(r.start..covered.min(r.end)), "is", "are"),
                s.name
            )));
        }
        covered = r.end;
    }
    if covered < total {
        return Err(missing(covered..total, &srcs));
    }

    // Stream the rows, file after file in run order.
    let merged = ShardHeader {
        config: srcs[0].header.config,
        ..ShardHeader::new(sweep, Shard::ALL, total)
    };
    let columns: Vec<String> = MergedRow(&srcs[0].record)
        .fields()
        .map(str::to_string)
        .collect();
    sink.begin(&merged, &columns, &srcs[0].name)?;
    let n_fields = columns.len();
    let files = srcs.len();
    let mut rows = 0;
    for s in &mut srcs {
        let mut expect = s.header.runs.start;
        while next_record(s, Some(n_fields))? {
            if stop.load(Ordering::Relaxed) {
                return Err(SweepError::Interrupted);
            }
            let pos = s.record.position().cloned();
            let first = String::from_utf8_lossy(s.record.get(0).unwrap_or_default())
                .trim()
                .to_string();
            let Ok(run) = first.parse::<u64>() else {
                return Err(SweepError::Merge(format!(
                    "{}: first column `{first}` is not a run index",
                    at(s, pos.as_ref())
                )));
            };
            if run != expect {
                let why = if run >= s.header.runs.end {
                    format!(
                        "run {run} is not one of the file's {}",
                        runs_text(&s.header.runs)
                    )
                } else if run < expect {
                    format!(
                        "run {run} after run {}; the file is not sorted by run (or repeats one)",
                        expect.saturating_sub(1)
                    )
                } else {
                    format!(
                        "run {run} where run {expect} was expected: {} missing",
                        runs_verb(&(expect..run), "is", "are")
                    )
                };
                return Err(SweepError::Merge(format!("{}: {why}", at(s, pos.as_ref()))));
            }
            match sink.row(MergedRow(&s.record)) {
                Ok(()) => {}
                Err(SweepError::Merge(why)) => {
                    return Err(SweepError::Merge(format!("{}: {why}", at(s, pos.as_ref()))));
                }
                Err(e) => return Err(e),
            }
            expect += 1;
            rows += 1;
        }
        if expect < s.header.runs.end {
            return Err(SweepError::Merge(format!(
                "{}: the file ends after {} but its first line promises {}: {} missing \
                 (the file is truncated)",
                s.name,
                if expect == s.header.runs.start {
                    "its column header".to_string()
                } else {
                    format!("run {}", expect - 1)
                },
                runs_text(&s.header.runs),
                runs_verb(&(expect..s.header.runs.end), "is", "are")
            )));
        }
    }
    sink.end()?;
    Ok(MergeStats { files, rows, sweep })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_params() {
        let p = parse_param("strut.coilover.stiffness_n_per_m=20000..60000:5").expect("ok");
        assert_eq!(p.axis.grid_len(), 5);
        assert_eq!(p.axis.grid_value(0), 20000.0);
        assert_eq!(p.axis.grid_value(2), 40000.0);
        assert_eq!(p.axis.grid_value(4), 60000.0);
        let p = parse_param("a.b=1,2.5,4").expect("ok");
        assert_eq!(p.axis, Axis::List(vec![1.0, 2.5, 4.0]));
        for bad in [
            "a.b=1..2:0",
            "a.b=1..2",
            "a.b",
            "a.b=x",
            "=1",
            "a.b=2..1:3",
            "a.b=1..2:1",
        ] {
            assert!(parse_param(bad).is_err(), "{bad}");
        }
        let e = parse_param("a.b=1..2:0").expect_err("no points");
        assert!(e.to_string().contains("no points"), "{e}");
    }

    /// Regressions found by the sweep grammar properties (tests/sweep_grammar_props.rs).
    #[test]
    fn a_range_stays_inside_its_ends_and_refusals_stay_short() {
        // The last grid point was LO + (HI − LO)·1 = 3.5e-46 for HI = 0: past HI, so a range
        // ending at a key's declared limit stepped outside it.
        let lo = -2.973146068157913e-30;
        let axis = Axis::Range { lo, hi: 0.0, n: 8 };
        assert_eq!(axis.grid_value(7), 0.0);
        for i in 0..8 {
            let v = axis.grid_value(i);
            assert!((lo..=0.0).contains(&v), "{i}: {v}");
        }
        // -1e308..1e308: HI − LO overflows; the points were ±inf and NaN.
        let wide = Axis::Range {
            lo: -1e308,
            hi: 1e308,
            n: 3,
        };
        assert_eq!(
            [wide.grid_value(0), wide.grid_value(1), wide.grid_value(2)],
            [-1e308, 0.0, 1e308]
        );
        assert_eq!(wide.random_value(0.5), 0.0);
        assert_eq!(wide.random_value(0.75), 0.5e308);
        // A NaN bound was accepted (and then failed every run).
        let e = Constraint::parse("max_stroke_m<=NaN").expect_err("NaN");
        assert!(e.to_string().contains("NaN"), "{e}");
        assert!(
            Constraint::parse("max_stroke_m<=inf").is_ok(),
            "an infinite bound is a bound"
        );
        // A 2 000-character token was quoted whole in the reason.
        let long = "0=".repeat(1_000);
        match parse_param(&format!("k={long}")).expect_err("not a number") {
            SweepError::BadParam { why, .. } => {
                assert!(why.chars().count() < 100, "{why}");
                assert!(why.contains("(2000 characters)"), "{why}");
            }
            other => panic!("{other}"),
        }
    }

    #[test]
    fn errors_name_the_thing_not_an_option() {
        let e = parse_param("a.b=x").expect_err("not a number");
        assert_eq!(
            e.to_string(),
            "sweep parameter `a.b=x`: `x` is not a number"
        );
        let e = Shard::parse("4/3").expect_err("beyond");
        assert_eq!(e.to_string(), "shard `4/3`: need 1 <= I <= N");
        let e = Constraint::parse("max_stroke_m=3").expect_err("no comparison");
        assert_eq!(
            e.to_string(),
            "constraint `max_stroke_m=3`: expected METRIC<=VALUE (or >=, <, >), e.g. max_stroke_m<=0.01"
        );
        let e = Constraint::parse("max_stroke_m<=x").expect_err("not a number");
        assert_eq!(
            e.to_string(),
            "constraint `max_stroke_m<=x`: `x` is not a number"
        );
        let plan = |runs| Plan {
            categories: vec![],
            params: vec![parse_param("x=0..1:1048576").expect("x")],
            sampling: runs,
        };
        let e = plan(Sampling::Random { runs: 0, seed: 1 })
            .validate()
            .expect_err("no runs");
        assert!(matches!(e, SweepError::NoRandomRuns), "{e:?}");
        assert_eq!(e.to_string(), "a random sweep needs at least 1 run");
        let mut big = plan(Sampling::Grid);
        big.params.push(parse_param("y=0..1:1048576").expect("y"));
        big.params.push(parse_param("z=0..1:2").expect("z"));
        let e = big.validate().expect_err("too many");
        assert!(matches!(e, SweepError::TooManyRuns), "{e:?}");
        assert!(!e.to_string().contains("--"), "{e}");
    }

    #[test]
    fn grid_points_cover_the_product_in_order() {
        let plan = Plan {
            categories: vec![Category {
                name: "concept".into(),
                values: vec!["a".into(), "b".into()],
            }],
            params: vec![
                parse_param("x=0..1:2").expect("x"),
                parse_param("y=10,20,30").expect("y"),
            ],
            sampling: Sampling::Grid,
        };
        assert_eq!(plan.validate().expect("valid"), 12);
        let p = plan.point(0);
        assert_eq!(
            (p.categories.clone(), p.values.clone()),
            (vec![0], vec![0.0, 10.0])
        );
        let p = plan.point(5);
        assert_eq!(
            (p.categories.clone(), p.values.clone()),
            (vec![0], vec![1.0, 30.0])
        );
        let p = plan.point(7);
        assert_eq!(
            (p.categories.clone(), p.values.clone()),
            (vec![1], vec![0.0, 20.0])
        );
    }

    #[test]
    fn random_points_are_reproducible_in_range_and_uniform() {
        let plan = Plan {
            categories: vec![],
            params: vec![parse_param("x=2..4:2").expect("x")],
            sampling: Sampling::Random {
                runs: 20_000,
                seed: 7,
            },
        };
        let mut mean = 0.0;
        for i in 0..20_000 {
            let v = plan.point(i).values[0];
            assert!((2.0..4.0).contains(&v));
            assert_eq!(v, plan.point(i).values[0]);
            mean += v / 20_000.0;
        }
        // Uniform on [2, 4]: mean 3, standard error 0.577/√20000 = 0.004.
        assert!((mean - 3.0).abs() < 0.02, "{mean}");
        let other = Plan {
            sampling: Sampling::Random {
                runs: 20_000,
                seed: 8,
            },
            ..plan.clone()
        };
        assert_ne!(plan.point(3).values, other.point(3).values);
    }

    #[test]
    fn shards_tile_the_runs() {
        assert!(Shard::parse("0/4").is_err() && Shard::parse("5/4").is_err());
        assert!(Shard::parse("x").is_err());
        let total = 103;
        let mut next = 0;
        for i in 1..=7 {
            let r = Shard::parse(&format!("{i}/7")).expect("shard").range(total);
            assert_eq!(r.start, next);
            next = r.end;
        }
        assert_eq!(next, total);
    }

    /// `Shard::resolve(arg)` with exactly the variables `vars` set.
    fn resolve_with(arg: &str, vars: &[(&str, &str)]) -> Result<Shard, SweepError> {
        Shard::resolve(arg, |k| {
            vars.iter()
                .find(|(name, _)| *name == k)
                .map(|(_, v)| v.to_string())
        })
    }

    /// The variable and the message of a `--shard auto/N` that must fail.
    fn env_error(arg: &str, vars: &[(&str, &str)]) -> (&'static str, String) {
        match resolve_with(arg, vars) {
            Err(e @ SweepError::ShardEnv { var, .. }) => (var, e.to_string()),
            other => panic!("{arg} with {vars:?}: {other:?}"),
        }
    }

    #[test]
    fn auto_shard_takes_the_index_from_slurm_or_kubernetes() {
        let shard = |index, count| Shard { index, count };
        // Kubernetes Indexed Job: JOB_COMPLETION_INDEX is 0-based.
        for i in 0..4 {
            let v = i.to_string();
            assert_eq!(
                resolve_with("auto/4", &[(JOB_COMPLETION_INDEX, &v)]).expect("k8s"),
                shard(i, 4)
            );
        }
        // Slurm, --array=0-3: the id is the index.
        assert_eq!(
            resolve_with("auto/4", &[(SLURM_ARRAY_TASK_ID, "2")]).expect("no MIN"),
            shard(2, 4)
        );
        // Slurm, --array=1-4 (MIN 1) and --array=100-103: ID − MIN.
        let slurm = |id: &str, min: &str| {
            resolve_with(
                "auto/4",
                &[
                    (SLURM_ARRAY_TASK_ID, id),
                    (SLURM_ARRAY_TASK_MIN, min),
                    (
                        SLURM_ARRAY_TASK_MAX,
                        &(min.parse::<u64>().expect("min") + 3).to_string(),
                    ),
                    (SLURM_ARRAY_TASK_COUNT, "4"),
                ],
            )
        };
        assert_eq!(slurm("1", "1").expect("first"), shard(0, 4));
        assert_eq!(slurm("4", "1").expect("last"), shard(3, 4));
        assert_eq!(slurm("102", "100").expect("offset"), shard(2, 4));
        // One shard: the only index.
        assert_eq!(
            resolve_with("auto/1", &[(JOB_COMPLETION_INDEX, "0")]).expect("one"),
            Shard::ALL
        );
        // I/N still parses, and ignores the environment.
        assert_eq!(
            resolve_with("3/4", &[(JOB_COMPLETION_INDEX, "0")]).expect("I/N"),
            shard(2, 4)
        );
        // The shards of auto/N tile the runs like those of I/N.
        let total = 103;
        let mut next = 0;
        for id in 1..=7 {
            let r = resolve_with(
                "auto/7",
                &[
                    (SLURM_ARRAY_TASK_ID, &id.to_string()),
                    (SLURM_ARRAY_TASK_MIN, "1"),
                ],
            )
            .expect("shard")
            .range(total);
            assert_eq!(r.start, next);
            next = r.end;
        }
        assert_eq!(next, total);
    }

    #[test]
    fn auto_shard_refuses_missing_garbage_and_out_of_range_variables_naming_them() {
        // Neither variable set, or both.
        let (var, e) = env_error("auto/4", &[]);
        assert_eq!(var, "SLURM_ARRAY_TASK_ID/JOB_COMPLETION_INDEX");
        assert!(
            e.starts_with("shard `auto/4`: `auto` takes the shard from SLURM_ARRAY_TASK_ID")
                && e.contains("JOB_COMPLETION_INDEX (a Kubernetes Indexed Job)")
                && e.contains("neither is set"),
            "{e}"
        );
        let (_, e) = env_error(
            "auto/4",
            &[(SLURM_ARRAY_TASK_ID, "0"), (JOB_COMPLETION_INDEX, "0")],
        );
        assert!(
            e.contains("both SLURM_ARRAY_TASK_ID and JOB_COMPLETION_INDEX"),
            "{e}"
        );
        // Garbage in each variable, named with what is allowed.
        for var in [
            SLURM_ARRAY_TASK_ID,
            SLURM_ARRAY_TASK_MIN,
            SLURM_ARRAY_TASK_MAX,
            SLURM_ARRAY_TASK_COUNT,
        ] {
            for junk in ["x", "", "-1", "1.5", "0x2", "99999999999999999999"] {
                let mut vars = vec![(SLURM_ARRAY_TASK_ID, "1"), (SLURM_ARRAY_TASK_MIN, "1")];
                vars.retain(|(k, _)| *k != var);
                vars.push((var, junk));
                let (at, e) = env_error("auto/4", &vars);
                assert_eq!(at, var, "{e}");
                assert_eq!(
                    e,
                    format!("shard `auto/4`: {var}=`{junk}` is not a whole number (0 or more)")
                );
            }
        }
        let (at, e) = env_error("auto/4", &[(JOB_COMPLETION_INDEX, "two")]);
        assert_eq!(at, JOB_COMPLETION_INDEX);
        assert!(
            e.contains("JOB_COMPLETION_INDEX=`two` is not a whole number"),
            "{e}"
        );
        // A long value is cut, with its length.
        let long = "7".repeat(500);
        let (_, e) = env_error("auto/4", &[(JOB_COMPLETION_INDEX, &long)]);
        assert!(e.contains("(500 characters)") && e.len() < 200, "{e}");
        // Out of range.
        let (at, e) = env_error("auto/4", &[(JOB_COMPLETION_INDEX, "4")]);
        assert_eq!(at, JOB_COMPLETION_INDEX);
        assert_eq!(
            e,
            "shard `auto/4`: JOB_COMPLETION_INDEX=4 is not a shard of 4: allowed 0..=3 \
             (0-based; the Job's completions must be 4)"
        );
        let (at, e) = env_error("auto/4", &[(SLURM_ARRAY_TASK_ID, "4")]);
        assert_eq!(at, SLURM_ARRAY_TASK_ID);
        assert!(
            e.contains("SLURM_ARRAY_TASK_ID=4 less 0 (SLURM_ARRAY_TASK_MIN unset) is 4")
                && e.contains("allowed 0..=3")
                && e.contains("--array=1-4"),
            "{e}"
        );
        // TASK_MIN offset: id 5 of an array from 1 is index 4, out of range for 4 shards;
        // an id below MIN is named.
        let (_, e) = env_error(
            "auto/4",
            &[(SLURM_ARRAY_TASK_ID, "5"), (SLURM_ARRAY_TASK_MIN, "1")],
        );
        assert!(
            e.contains("SLURM_ARRAY_TASK_ID=5 less SLURM_ARRAY_TASK_MIN=1 is 4"),
            "{e}"
        );
        let (at, e) = env_error(
            "auto/4",
            &[(SLURM_ARRAY_TASK_ID, "0"), (SLURM_ARRAY_TASK_MIN, "1")],
        );
        assert_eq!(at, SLURM_ARRAY_TASK_ID);
        assert!(
            e.contains(
                "SLURM_ARRAY_TASK_ID=0 is below the array's first id, SLURM_ARRAY_TASK_MIN=1"
            ),
            "{e}"
        );
        // COUNT disagrees with N: even a valid-looking id is refused.
        let (at, e) = env_error(
            "auto/4",
            &[(SLURM_ARRAY_TASK_ID, "0"), (SLURM_ARRAY_TASK_COUNT, "8")],
        );
        assert_eq!(at, SLURM_ARRAY_TASK_COUNT);
        assert_eq!(
            e,
            "shard `auto/4`: SLURM_ARRAY_TASK_COUNT=8, but the sweep is split into 4: submit \
             the array with 4 tasks (--array=0-3) or give auto/8"
        );
        // A stepped array (--array=1-7:2: ids 1, 3, 5, 7; COUNT 4): MAX gives it away.
        let (at, e) = env_error(
            "auto/4",
            &[
                (SLURM_ARRAY_TASK_ID, "3"),
                (SLURM_ARRAY_TASK_MIN, "1"),
                (SLURM_ARRAY_TASK_MAX, "7"),
                (SLURM_ARRAY_TASK_COUNT, "4"),
            ],
        );
        assert_eq!(at, SLURM_ARRAY_TASK_MAX);
        assert!(
            e.contains("SLURM_ARRAY_TASK_MAX=7 with a first id of SLURM_ARRAY_TASK_MIN=1")
                && e.contains("no step, no list"),
            "{e}"
        );
        let (at, _) = env_error(
            "auto/4",
            &[(SLURM_ARRAY_TASK_ID, "3"), (SLURM_ARRAY_TASK_MAX, "2")],
        );
        assert_eq!(at, SLURM_ARRAY_TASK_MAX);
        // The argument itself.
        for (arg, why) in [
            ("auto", "give the number of shards too: auto/N"),
            ("auto/0", "need N >= 1"),
            ("auto/x", "N is not a whole number"),
            ("auto/", "N is not a whole number"),
            ("3", "expected I/N with 1 <= I <= N, e.g. 2/8, or auto/N"),
            ("0/4", "need 1 <= I <= N"),
        ] {
            match resolve_with(arg, &[(JOB_COMPLETION_INDEX, "0")]) {
                Err(SweepError::BadShard { arg: a, why: w }) => {
                    assert_eq!(a, arg);
                    assert!(w.starts_with(why), "{arg}: {w}");
                }
                other => panic!("{arg}: {other:?}"),
            }
        }
        // `auto` is an argument, not a header: a file's first line never says it.
        assert!(Shard::parse("auto/4").is_err());
    }

    #[test]
    fn execute_keeps_run_order() {
        let mut seen = Vec::new();
        let ended = execute(
            3..40,
            4,
            &AtomicBool::new(false),
            |i| i * i,
            |i, r| -> Result<(), ()> {
                seen.push((i, r));
                Ok(())
            },
        )
        .expect("runs");
        assert_eq!(ended, Executed::All);
        assert_eq!(seen.len(), 37);
        assert!(seen.iter().all(|&(i, r)| r == i * i));
        assert!(seen.windows(2).all(|w| w[0].0 + 1 == w[1].0));
    }

    #[test]
    fn execute_stops_on_the_flag_with_a_gapless_prefix() {
        for stop_at in [3u64, 5, 13, 17, 39] {
            let stop = AtomicBool::new(false);
            let mut seen = Vec::new();
            let ended = execute(
                3..40,
                8,
                &stop,
                |i| {
                    if i == stop_at {
                        stop.store(true, Ordering::Relaxed);
                    }
                    i
                },
                |i, r| -> Result<(), ()> {
                    seen.push((i, r));
                    Ok(())
                },
            )
            .expect("runs");
            let next = match ended {
                Executed::Stopped { next } => next,
                // Raised in the last chunk, after its other runs began: all ran.
                Executed::All if stop_at >= 35 => 40,
                Executed::All => panic!("stop at {stop_at}: all ran"),
            };
            // Every run handed over is the next one; the run that raised the flag finished,
            // so the prefix reaches at least the start of its chunk and at most its end.
            let want: Vec<(u64, u64)> = (3..next).map(|i| (i, i)).collect();
            assert_eq!(seen, want, "stop at {stop_at}");
            let chunk_start = 3 + (stop_at - 3) / 8 * 8;
            assert!(
                (chunk_start..=(chunk_start + 8).min(40)).contains(&next),
                "stop at {stop_at}: next {next}"
            );
        }
        // Raised before the start: nothing runs.
        let mut calls = 0;
        let ended = execute(
            0..10,
            4,
            &AtomicBool::new(true),
            |i| i,
            |_, _| -> Result<(), ()> {
                calls += 1;
                Ok(())
            },
        );
        assert_eq!(ended, Ok(Executed::Stopped { next: 0 }));
        assert_eq!(calls, 0);
    }

    #[test]
    fn sweep_ids_are_fnv1a_of_the_description() {
        // Test vectors of the FNV specification (FNV-1a, 64 bit).
        assert_eq!(SweepId::of("").0, 0xcbf2_9ce4_8422_2325);
        assert_eq!(SweepId::of("a").0, 0xaf63_dc4c_8601_ec8c);
        assert_eq!(SweepId::of("foobar").0, 0x8594_4171_f739_67e8);
        assert_eq!(SweepId(0xab).to_string(), "00000000000000ab");
        // Everything in the plan changes the description.
        let plan = Plan {
            categories: vec![Category {
                name: "concept".into(),
                values: vec!["oleo".into()],
            }],
            params: vec![parse_param("x=0..1:3").expect("x")],
            sampling: Sampling::Random { runs: 5, seed: 1 },
        };
        let mut variants = vec![plan.clone()];
        let mut p = plan.clone();
        p.sampling = Sampling::Random { runs: 5, seed: 2 };
        variants.push(p);
        let mut p = plan.clone();
        p.sampling = Sampling::Random { runs: 6, seed: 1 };
        variants.push(p);
        let mut p = plan.clone();
        p.sampling = Sampling::Grid;
        variants.push(p);
        let mut p = plan.clone();
        p.params[0] = parse_param("x=0..1.0000000001:3").expect("x");
        variants.push(p);
        let mut p = plan.clone();
        p.params[0] = parse_param("y=0..1:3").expect("y");
        variants.push(p);
        let mut p = plan.clone();
        p.categories[0].values[0] = "coilover".into();
        variants.push(p);
        let ids: Vec<SweepId> = variants
            .iter()
            .map(|p| SweepId::of(&p.describe()))
            .collect();
        for (i, a) in ids.iter().enumerate() {
            for b in &ids[i + 1..] {
                assert_ne!(a, b, "{variants:#?}");
            }
        }
        assert_eq!(ids[0], SweepId::of(&plan.clone().describe()));
    }

    #[test]
    fn shard_headers_read_back_and_bad_ones_are_named() {
        let h = ShardHeader::new(
            SweepId(0x9f3a_0c1d_2e4b_5a67),
            Shard { index: 1, count: 3 },
            100,
        );
        assert_eq!(h.runs, 33..66);
        assert_eq!(
            h.line(),
            "# sdu-sweep format=1 sweep=9f3a0c1d2e4b5a67 shard=2/3 runs=33..66 total=100 state=complete\n"
        );
        assert_eq!(ShardHeader::parse(h.line().trim_end()), Ok(h.clone()));
        let cut = ShardHeader {
            completion: Completion::Interrupted { next: 51 },
            ..h
        };
        assert!(cut.line().ends_with(" state=interrupted done=33..51\n"));
        assert_eq!(ShardHeader::parse(cut.line().trim_end()), Ok(cut.clone()));
        assert_eq!(cut.held(), 33..51);
        let line =
            |tail: &str| format!("# sdu-sweep format=1 sweep=9f3a0c1d2e4b5a67 shard=2/3 {tail}");
        for (text, why) in [
            ("run,x".to_string(), "not a sweep CSV of sdu"),
            (line("runs=33..66 total=100"), "no `state=`"),
            (
                line("runs=33..67 total=100 state=complete"),
                "is not shard 2/3 of 100 runs (33..66)",
            ),
            (line("runs=33..66 total=100 state=done"), "`state=done`"),
            (
                line("runs=33..66 total=100 state=interrupted done=0..5"),
                "not a part of",
            ),
            (line("runs=33..66 total=x state=complete"), "`total=x`"),
            (line("runs=66..33 total=100 state=complete"), "not a range"),
            (
                "# sdu-sweep format=2 sweep=9f3a0c1d2e4b5a67".to_string(),
                "format 2; this sdu reads format 1",
            ),
            (
                "# sdu-sweep format=1 sweep=9f3a shard=1/1 runs=0..1 total=1 state=complete"
                    .to_string(),
                "not 16 hex digits",
            ),
        ] {
            let e = ShardHeader::parse(&text).expect_err(&text);
            assert!(e.contains(why), "{text}: {e}");
        }
    }

    #[test]
    fn the_configuration_hash_follows_the_sweep_id_and_may_be_absent() {
        let h = ShardHeader {
            config: Some(SweepId(0x52c7_d1e0_7a9f_3b04)),
            ..ShardHeader::new(SweepId(0x9f3a_0c1d_2e4b_5a67), Shard::ALL, 4)
        };
        assert_eq!(
            h.line(),
            "# sdu-sweep format=1 sweep=9f3a0c1d2e4b5a67 config=52c7d1e07a9f3b04 shard=1/1 \
             runs=0..4 total=4 state=complete\n"
        );
        assert_eq!(ShardHeader::parse(h.line().trim_end()), Ok(h.clone()));
        // A first line without it (files written before it was added) reads.
        let old = "# sdu-sweep format=1 sweep=9f3a0c1d2e4b5a67 shard=1/1 runs=0..4 total=4 \
                   state=complete";
        let o = ShardHeader::parse(old).expect("old");
        assert_eq!(o.config, None);
        assert_eq!(o.line().trim_end(), old);
        let e = ShardHeader::parse(&old.replace("shard=", "config=12 shard=")).expect_err("hex");
        assert!(e.contains("`config=12` is not 16 hex digits"), "{e}");
        // Shards of one sweep id with other configuration hashes are not merged.
        let with = |c: Option<u64>, i: u64| {
            let h = ShardHeader {
                config: c.map(SweepId),
                ..ShardHeader::new(SweepId(7), Shard { index: i, count: 2 }, 4)
            };
            let mut f = h.line() + "run,x\n";
            for r in h.runs {
                f.push_str(&format!("{r},v{r}\n"));
            }
            f
        };
        let (a, b) = (with(Some(1), 0), with(Some(2), 1));
        let e = merge_texts(&[("a", &a), ("b", &b)]).expect_err("config");
        assert!(
            e.to_string().starts_with(
                "b is from another sweep than a (sweep 0000000000000007 of 4 runs, config \
                 0000000000000002, not 0000000000000007 of 4, config 0000000000000001)"
            ),
            "{e}"
        );
        let e = merge_texts(&[("a", &a), ("b", &with(None, 1))]).expect_err("none");
        assert!(e.to_string().contains("runs, no config, not"), "{e}");
        let merged = merge_texts(&[("b", &with(Some(1), 1)), ("a", &a)]).expect("merge");
        assert!(
            merged.starts_with(
                "# sdu-sweep format=1 sweep=0000000000000007 config=0000000000000001 shard=1/1 "
            ),
            "{merged}"
        );
    }

    #[test]
    fn a_column_header_gives_back_the_layout_that_wrote_it() {
        let kind = |n: &str| match n {
            "concept" | "road" | "control.law" => Some(ColumnKind::Category),
            "a.b" | "c.d" => Some(ColumnKind::Param),
            _ => None,
        };
        let l = CsvLayout {
            categories: vec!["concept".into(), "road".into(), "control.law".into()],
            params: vec!["a.b".into(), "c.d".into()],
            metrics: vec!["m_x".into(), "status_of_x".into()],
        };
        let names: Vec<String> = {
            let header = l.header();
            let mut r = csv::Reader::from_reader(header.as_bytes());
            r.headers()
                .expect("header")
                .iter()
                .map(str::to_string)
                .collect()
        };
        assert_eq!(CsvLayout::from_header(&names, kind), Ok(l.clone()));
        // No parameters, no metrics.
        let bare = CsvLayout {
            categories: vec!["road".into()],
            params: vec![],
            metrics: vec![],
        };
        assert_eq!(
            CsvLayout::from_header(&["run", "road", "status"], kind),
            Ok(bare)
        );
        for (names, why) in [
            (vec!["x", "status"], "the first column is `x`, not `run`"),
            (vec!["run", "road", "a.b"], "no `status` column"),
            (
                vec!["run", "a.b", "road", "status"],
                "column `road` (a category) after the parameter `a.b`",
            ),
            (
                vec!["run", "road", "e.f", "status"],
                "column `e.f` is neither a category",
            ),
        ] {
            let e = CsvLayout::from_header(&names, kind).expect_err(why);
            assert!(e.contains(why), "{names:?}: {e}");
        }
    }

    #[test]
    fn a_row_reads_back_to_the_values_it_was_written_from() {
        let l = layout();
        let values = [
            0.1,
            1e-300,
            123456789.123,
            -0.0,
            20000.0,
            1.5e-7,
            9.999999999999999e-5,
            1e16,
            -2.0 / 3.0 * 1e-7,
            f64::MAX,
            f64::MIN_POSITIVE,
        ];
        for v in values {
            let line = l.row(9, &["a, \"b\""], &[v], "error: x, y", &[v, f64::NAN]);
            let mut r = csv::ReaderBuilder::new()
                .has_headers(false)
                .from_reader(line.as_bytes());
            let rec = r.records().next().expect("a row").expect("csv");
            let c = l.read_row(rec.iter()).expect("cells");
            assert_eq!(c.run, 9);
            assert_eq!(c.categories, ["a, \"b\""]);
            assert_eq!(c.params[0].to_bits(), v.to_bits(), "{v}");
            assert_eq!(c.status, "error: x, y");
            assert_eq!(c.metrics[0].to_bits(), v.to_bits(), "{v}");
            assert!(c.metrics[1].is_nan());
        }
        // ±∞ are empty cells, as NaN is: they read back as NaN.
        let line = l.row(0, &["r"], &[1.0], "ok", &[f64::INFINITY, f64::NEG_INFINITY]);
        assert_eq!(line, "0,r,1,ok,,\n");
        for (cells, why) in [
            (
                vec!["x", "r", "1", "ok", "", ""],
                "column `run`: `x` is not a run index",
            ),
            (vec!["-1", "r", "1", "ok", "", ""], "column `run`: `-1`"),
            (
                vec!["0", "r", "one", "ok", "", ""],
                "column `a.b`: `one` is not a number",
            ),
            (
                vec!["0", "r", "1", "ok", "inf", ""],
                "column `m_x`: `inf` is not a number",
            ),
            (vec!["0", "r", "1", "ok", "NaN", ""], "column `m_x`: `NaN`"),
            (vec!["0", "r", "1", "ok", ""], "no `m_y` field"),
            (
                vec!["0", "r", "1", "ok", "", "", ""],
                "more fields than the 6 columns",
            ),
        ] {
            let e = l.read_row(cells.iter().copied()).expect_err(why);
            assert!(e.contains(why), "{cells:?}: {e}");
        }
    }

    #[test]
    fn constraints_and_topk() {
        let c = Constraint::parse("max_stroke_m<=0.01").expect("c");
        assert!(c.holds(0.01) && !c.holds(0.02) && !c.holds(f64::NAN));
        assert_eq!(Constraint::parse("a>3").expect("c").op, Op::Gt);
        assert!(Constraint::parse("a=3").is_err());
        let mut t = TopK::new(2, false);
        for (run, o) in [(0, 5.0), (1, 3.0), (2, f64::NAN), (3, 4.0), (4, 3.0)] {
            t.offer(Candidate {
                run,
                objective: o,
                categories: vec![],
                params: vec![],
                metrics: vec![],
            });
        }
        let runs: Vec<u64> = t.items().iter().map(|c| c.run).collect();
        assert_eq!(runs, vec![1, 4]);
    }

    fn layout() -> CsvLayout {
        CsvLayout {
            categories: vec!["road".into()],
            params: vec!["a.b".into()],
            metrics: vec!["m_x".into(), "m_y".into()],
        }
    }

    #[test]
    fn cells_with_commas_and_quotes_are_quoted_and_read_back_equal() {
        let l = layout();
        let road = r#"iso8608:C,"wet" 2.5"#;
        let status = "error: --road x: bad, very bad\nsecond line";
        let text = l.header() + &l.row(7, &[road], &[0.1], status, &[1e-300, f64::NAN]);
        assert!(text.contains(r#""iso8608:C,""wet"" 2.5""#), "{text}");
        let mut r = csv::Reader::from_reader(text.as_bytes());
        let h: Vec<String> = r
            .headers()
            .expect("header")
            .iter()
            .map(String::from)
            .collect();
        assert_eq!(h, ["run", "road", "a.b", "status", "m_x", "m_y"]);
        let rows: Vec<csv::StringRecord> = r.records().collect::<Result<_, _>>().expect("rows");
        assert_eq!(rows.len(), 1);
        let cells: Vec<&str> = rows[0].iter().collect();
        assert_eq!(cells, ["7", road, "0.1", status, "1e-300", ""]);
        // And a merge passes them through unchanged.
        let file = ShardHeader::new(SweepId(1), Shard::ALL, 8).line() + &text;
        let file = file.replace("\n7,", "\n0,");
        let file = (1..8).fold(file, |f, r| {
            f + &l.row(r, &[road], &[0.1], status, &[1e-300, f64::NAN])
        });
        assert_eq!(merge_texts(&[("a", &file)]).expect("merge"), file);
    }

    #[test]
    fn rows_write_numbers_as_csv_number() {
        let l = layout();
        let vals = [0.1, 1e-300, 123456789.123, -0.0, 20000.0, 1.5e-7];
        for v in vals {
            let row = l.row(0, &["r"], &[v], "ok", &[v, f64::INFINITY]);
            let n = CsvNumber(v).to_string();
            assert_eq!(row, format!("0,r,{n},ok,{n},\n"));
            assert_eq!(n.parse::<f64>().map(f64::to_bits), Ok(v.to_bits()));
        }
    }

    /// A sweep file of sweep `id`: shard `i`/`n` of `total` runs, with rows `run,v<run>`
    /// for `held` (default: the shard's runs).
    fn shard_file(id: u64, i: u64, n: u64, total: u64, held: Option<Range<u64>>) -> String {
        let shard = Shard {
            index: i - 1,
            count: n,
        };
        let mut h = ShardHeader::new(SweepId(id), shard, total);
        let held = held.unwrap_or(h.runs.clone());
        if held != h.runs {
            h.completion = Completion::Interrupted { next: held.end };
        }
        let mut s = h.line() + "run,x\n";
        for r in held {
            s.push_str(&format!("{r},v{r}\n"));
        }
        s
    }

    fn merge_texts(files: &[(&str, &str)]) -> Result<String, SweepError> {
        let mut out = Vec::new();
        merge(
            files
                .iter()
                .map(|(n, t)| ((*n).to_string(), t.as_bytes()))
                .collect(),
            &mut out,
            &AtomicBool::new(false),
        )?;
        Ok(String::from_utf8(out).expect("utf8"))
    }

    #[test]
    fn merged_shards_equal_the_whole_sweep_in_any_order() {
        let whole = shard_file(7, 1, 1, 10, None);
        let parts: Vec<String> = (1..=3).map(|i| shard_file(7, i, 3, 10, None)).collect();
        let m =
            merge_texts(&[("c", &parts[2]), ("a", &parts[0]), ("b", &parts[1])]).expect("merge");
        assert_eq!(m, whole);
        // The whole sweep merged alone is itself; more shards than runs leave empty shards.
        assert_eq!(merge_texts(&[("w", &whole)]).expect("alone"), whole);
        let tiny: Vec<String> = (1..=4).map(|i| shard_file(7, i, 4, 2, None)).collect();
        let refs: Vec<(&str, &str)> = tiny.iter().map(|t| ("t", t.as_str())).collect();
        assert_eq!(
            merge_texts(&refs).expect("tiny"),
            shard_file(7, 1, 1, 2, None)
        );
    }

    #[test]
    fn merge_refuses_missing_duplicate_mismatched_and_interrupted_shards_naming_the_runs() {
        let p = |i| shard_file(7, i, 3, 10, None);
        let (p1, p2, p3) = (p(1), p(2), p(3));
        // Shard 2/3 holds runs 3..=5 (10 · 1/3 = 3 to 10 · 2/3 = 6, exclusive).
        let e = merge_texts(&[("p1", &p1), ("p3", &p3)]).expect_err("missing");
        assert_eq!(
            e.to_string(),
            "runs 3..=5 of the sweep's 10 are in none of the files (missing: shard 2/3); merge every shard"
        );
        let e = merge_texts(&[("p1", &p1), ("p2", &p2)]).expect_err("missing tail");
        assert!(
            e.to_string().starts_with("runs 6..=9 of the sweep's 10"),
            "{e}"
        );
        let e =
            merge_texts(&[("p1", &p1), ("p2", &p2), ("again", &p2), ("p3", &p3)]).expect_err("dup");
        assert!(
            e.to_string()
                .starts_with("runs 3..=5 are in both p2 and again"),
            "{e}"
        );
        let other = shard_file(8, 2, 3, 10, None);
        let e = merge_texts(&[("p1", &p1), ("x", &other), ("p3", &p3)]).expect_err("mismatch");
        assert!(
            e.to_string().starts_with(
                "x is from another sweep than p1 (sweep 0000000000000008 of 10 runs, not 0000000000000007 of 10)"
            ),
            "{e}"
        );
        let cut = shard_file(7, 2, 3, 10, Some(3..4));
        let e = merge_texts(&[("p1", &p1), ("cut", &cut), ("p3", &p3)]).expect_err("cut");
        assert_eq!(
            e.to_string(),
            "cut: shard 2/3 was interrupted: it holds run 3 of its runs 3..=5; runs 4..=5 were \
             not run (run `sdu sweep … --shard 2/3` again)"
        );
        let cols = p2.replace("run,x", "run,y");
        let e = merge_texts(&[("p1", &p1), ("c", &cols), ("p3", &p3)]).expect_err("columns");
        assert!(
            e.to_string()
                .starts_with("c:2: the column header differs from p1's"),
            "{e}"
        );
        let e = merge_texts(&[("n", "run,x\n0,a\n")]).expect_err("no header");
        assert!(
            e.to_string().starts_with("n:1: not a sweep CSV of sdu"),
            "{e}"
        );
    }

    #[test]
    fn merge_refuses_a_shard_cut_short_naming_file_line_and_runs() {
        let p1 = shard_file(7, 1, 2, 6, None);
        let p2 = shard_file(7, 2, 2, 6, None); // runs 3..=5, lines 3..=5
        let merge2 = |b: &str| merge_texts(&[("p1.csv", &p1), ("p2.csv", b)]);
        // Cut at a row boundary: the rows it promises are missing.
        let at_row = &p2[..p2.find("5,v5").expect("row 5")];
        let e = merge2(at_row).expect_err("truncated");
        assert_eq!(
            e.to_string(),
            "p2.csv: the file ends after run 4 but its first line promises runs 3..=5: run 5 is \
             missing (the file is truncated)"
        );
        // Cut inside the last cell: the same number of fields, but no line end.
        let e = merge2(&p2[..p2.len() - 2]).expect_err("mid-cell");
        assert_eq!(
            e.to_string(),
            "p2.csv:5: the last row has no line end; the file is cut short mid-row"
        );
        // Cut after the first field: too few fields.
        let e = merge2(&p2[..p2.len() - 4]).expect_err("mid-row");
        assert!(
            e.to_string()
                .starts_with("p2.csv:5: 1 field(s) where the header has 2"),
            "{e}"
        );
        // Cut in the column header, or right after the first line.
        let e = merge2(&p2[..p2.find("run,x").expect("cols") + 3]).expect_err("in header");
        assert!(
            e.to_string()
                .starts_with("p2.csv:2: the column header is cut short (1 of 2 columns)"),
            "{e}"
        );
        // Alone (nothing to compare the header with), the missing line end is found.
        let whole = shard_file(7, 1, 1, 3, None);
        let e = merge_texts(&[("p2.csv", &whole[..whole.find("run,x").expect("cols") + 3])])
            .expect_err("alone");
        assert!(
            e.to_string()
                .starts_with("p2.csv:2: the last row has no line end"),
            "{e}"
        );
        let e = merge2(&p2[..p2.find("run,x").expect("cols")]).expect_err("no columns");
        assert!(
            e.to_string().starts_with("p2.csv:2: no column header"),
            "{e}"
        );
        let e = merge2(&p2[..20]).expect_err("in line 1");
        assert!(
            e.to_string()
                .starts_with("p2.csv:1: the file ends in its first line"),
            "{e}"
        );
        let e = merge2("").expect_err("empty");
        assert_eq!(e.to_string(), "p2.csv: empty file");
        // A row missing in the middle, a repeat, an unsorted file, a row from elsewhere.
        let e = merge2(&p2.replace("4,v4\n", "")).expect_err("gap");
        assert_eq!(
            e.to_string(),
            "p2.csv:4: run 5 where run 4 was expected: run 4 is missing"
        );
        let e = merge2(&p2.replace("4,v4\n", "3,v3\n")).expect_err("repeat");
        assert!(
            e.to_string().starts_with("p2.csv:4: run 3 after run 3"),
            "{e}"
        );
        let e = merge2(&p2.replace("5,v5\n", "9,v9\n")).expect_err("outside");
        assert!(
            e.to_string()
                .starts_with("p2.csv:5: run 9 is not one of the file's runs 3..=5"),
            "{e}"
        );
        let e = merge2(&p2.replace("4,v4", "x,v4")).expect_err("not a run");
        assert_eq!(
            e.to_string(),
            "p2.csv:4: first column `x` is not a run index"
        );
        // Line numbers count blank lines and CRLF line ends (the csv crate's own lag).
        let crlf = p2
            .replace("run,x\n", "run,x\r\n\r\n")
            .replace("5,v5\n", "5\r\n");
        let e = merge2(&crlf).expect_err("short, CRLF");
        assert!(e.to_string().starts_with("p2.csv:6: 1 field(s)"), "{e}");
    }

    #[test]
    fn merge_refuses_text_that_is_not_utf8_or_rows_without_end_in_bounded_memory() {
        use std::io::Read as _;
        let p = shard_file(7, 1, 1, 2, None);
        let mut bytes = p.clone().into_bytes();
        let at = p.find("v1").expect("v1");
        bytes[at] = 0xff;
        let e = merge(
            vec![("b.csv".to_string(), bytes.as_slice())],
            Vec::new(),
            &AtomicBool::new(false),
        )
        .expect_err("not utf-8");
        assert_eq!(
            e.to_string(),
            "b.csv:4: not UTF-8 text; a sweep CSV is UTF-8"
        );
        let mut first = p.clone().into_bytes();
        first[3] = 0xc3;
        let e = merge(
            vec![("f.csv".to_string(), first.as_slice())],
            Vec::new(),
            &AtomicBool::new(false),
        )
        .expect_err("first line");
        assert_eq!(e.to_string(), "f.csv:1: not UTF-8 text; not a sweep CSV");
        // Endless input (`/dev/zero`): refused after about MAX_ROW_BYTES, in the first line
        // or in a row. `take` makes a test that regresses fail instead of running forever.
        let endless = || std::io::BufReader::new(std::io::repeat(0).take(1 << 30));
        let e = merge(
            vec![("zero".to_string(), endless())],
            Vec::new(),
            &AtomicBool::new(false),
        )
        .expect_err("endless");
        assert_eq!(
            e.to_string(),
            format!("zero:1: the first line is longer than {MAX_ROW_BYTES} bytes; not a sweep CSV")
        );
        let head = p[..p.find("0,v0").expect("row 0")].to_string();
        let e = merge(
            vec![(
                "z".to_string(),
                std::io::BufReader::new(
                    std::io::Cursor::new(head).chain(std::io::repeat(b'7').take(1 << 30)),
                ),
            )],
            Vec::new(),
            &AtomicBool::new(false),
        )
        .expect_err("endless row");
        assert_eq!(
            e.to_string(),
            format!("z:3: a row longer than {MAX_ROW_BYTES} bytes; not a sweep CSV")
        );
        // A row of exactly the limit is read.
        let long = "y".repeat(MAX_ROW_BYTES - 3);
        let ok = p.replace("v0", &long);
        assert_eq!(ok.lines().nth(2).map(|l| l.len() + 1), Some(MAX_ROW_BYTES));
        assert_eq!(merge_texts(&[("ok", &ok)]).expect("at the limit"), ok);
        let over = p.replace("v0", &format!("{long}y"));
        let e = merge_texts(&[("over", &over)]).expect_err("over the limit");
        assert!(
            e.to_string().starts_with("over:3: a row longer than"),
            "{e}"
        );
    }

    #[test]
    fn merge_stops_on_the_flag() {
        let p = shard_file(7, 1, 1, 3, None);
        let e = merge(
            vec![("p".to_string(), p.as_bytes())],
            Vec::new(),
            &AtomicBool::new(true),
        )
        .expect_err("stopped");
        assert!(matches!(e, SweepError::Interrupted), "{e:?}");
    }
}
