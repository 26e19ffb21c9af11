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

    /// The run indices of this shard out of `total`: a contiguous slice.
    pub fn range(&self, total: u64) -> Range<u64> {
        let t = u128::from(total);
        let c = u128::from(self.count.max(1));
        let a = t * u128::from(self.index) / c;
        let b = t * u128::from(self.index + 1) / c;
        (a as u64)..(b as u64)
    }
}

/// Evaluate runs `range` in parallel, `chunk` at a time, and hand each result to `sink`
/// in run order. Memory holds one chunk of results at most.
pub fn execute<R, E, S, X>(range: Range<u64>, chunk: usize, eval: E, mut sink: S) -> Result<(), X>
where
    R: Send,
    E: Fn(u64) -> R + Sync,
    S: FnMut(u64, R) -> Result<(), X>,
{
    use rayon::prelude::*;
    let chunk = chunk.max(1) as u64;
    let mut start = range.start;
    while start < range.end {
        let end = start.saturating_add(chunk).min(range.end);
        let results: Vec<R> = (start..end).into_par_iter().map(&eval).collect();
        for (k, r) in results.into_iter().enumerate() {
            sink(start + k as u64, r)?;
        }
        start = end;
    }
    Ok(())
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
    /// Rows written.
    pub rows: u64,
    /// Lowest run index.
    pub first: Option<u64>,
    /// Highest run index.
    pub last: Option<u64>,
    /// Run indices missing between `first` and `last`.
    pub gaps: u64,
}

/// A reader that remembers where its line ends are, for the line numbers of
/// [`merge`]'s messages: the `csv` crate's own `Position::line` lags behind blank lines
/// and CRLF line ends (rust-csv issues 208 and 395), its byte offsets do not.
///
/// It keeps the runs of `\r`/`\n` bytes from the last asked-for offset on (asked-for
/// offsets only grow), so its memory is bounded by what the CSV reader reads ahead.
struct LineIndex<R> {
    inner: R,
    /// Bytes handed out so far.
    offset: u64,
    /// Line ends (`\n`) handed out so far.
    newlines: u64,
    /// Line ends before the first kept run.
    base: u64,
    /// Runs of line-end bytes: start, end (exclusive), line ends up to its end.
    runs: std::collections::VecDeque<(u64, u64, u64)>,
}

impl<R> LineIndex<R> {
    fn new(inner: R) -> Self {
        Self {
            inner,
            offset: 0,
            newlines: 0,
            base: 0,
            runs: std::collections::VecDeque::new(),
        }
    }
    /// The line (from 1) of the record the CSV reader says starts at byte `pos`: csv
    /// reports the first byte after the previous record, so skip the line ends there.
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
        let n = self.inner.read(buf)?;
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
        Ok(n)
    }
}

/// Merge sweep CSVs (each sorted by run, as `sdu sweep` writes them) into one, by run
/// index, streaming. Headers must be identical; a run index may appear only once; every row
/// must have as many fields as the header (a shard cut mid-row is refused, naming the file
/// and line). Read and written with the `csv` crate, so quoted cells pass through intact.
pub fn merge<R: BufRead, W: Write>(
    inputs: Vec<(String, R)>,
    out: W,
) -> Result<MergeStats, SweepError> {
    if inputs.is_empty() {
        return Err(SweepError::Merge(
            "nothing to merge: give at least one CSV".into(),
        ));
    }
    struct Src<R> {
        name: String,
        reader: csv::Reader<LineIndex<R>>,
        record: csv::ByteRecord,
        run: Option<u64>,
    }
    /// `name:line` of the record that starts at `pos` (csv's own line numbers lag behind
    /// blank lines and CRLF line ends).
    fn at<R: BufRead>(s: &mut Src<R>, pos: Option<&csv::Position>) -> String {
        match pos {
            Some(p) => format!("{}:{}", s.name, s.reader.get_mut().line_at(p.byte())),
            None => s.name.clone(),
        }
    }
    /// A reading error, naming the file (and the line where the reader knows it).
    fn read_error<R: BufRead>(s: &mut Src<R>, e: csv::Error) -> SweepError {
        let at = at(s, e.position());
        match e.kind() {
            csv::ErrorKind::UnequalLengths {
                expected_len, len, ..
            } => SweepError::Merge(format!(
                "{at}: {len} field(s) where the header has {expected_len}; \
                 the file is cut short (a row cut off?) or not a sweep CSV"
            )),
            csv::ErrorKind::Io(_) => match e.into_kind() {
                csv::ErrorKind::Io(source) => SweepError::Io {
                    what: format!("cannot read {}", s.name),
                    source,
                },
                _ => SweepError::Merge(format!("cannot read {}", s.name)),
            },
            _ => SweepError::Merge(format!("{at}: {e}")),
        }
    }
    fn advance<R: BufRead>(s: &mut Src<R>) -> Result<(), SweepError> {
        let prev = s.run;
        let more = match s.reader.read_byte_record(&mut s.record) {
            Ok(more) => more,
            Err(e) => return Err(read_error(s, e)),
        };
        if !more {
            s.run = None;
            return Ok(());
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
        if let Some(p) = prev
            && run <= p
        {
            return Err(SweepError::Merge(format!(
                "{}: run {run} after run {p}; the file is not sorted by run (or repeats one)",
                at(s, pos.as_ref())
            )));
        }
        s.run = Some(run);
        Ok(())
    }
    let mut srcs = Vec::with_capacity(inputs.len());
    let mut header: Option<(String, csv::ByteRecord)> = None;
    for (name, reader) in inputs {
        let reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(false)
            .from_reader(LineIndex::new(reader));
        let mut s = Src {
            name,
            reader,
            record: csv::ByteRecord::new(),
            run: None,
        };
        let h = match s.reader.byte_headers() {
            Ok(h) => h.clone(),
            Err(e) => return Err(read_error(&mut s, e)),
        };
        let name = s.name.clone();
        if h.is_empty() || (h.len() == 1 && h[0].trim_ascii().is_empty()) {
            return Err(SweepError::Merge(format!("{name}: empty file (no header)")));
        }
        match &header {
            None => header = Some((name.clone(), h)),
            Some((first, fh)) => {
                if *fh != h {
                    return Err(SweepError::Merge(format!(
                        "{name}: header differs from {first}'s; only shards of the same sweep can be merged"
                    )));
                }
            }
        }
        advance(&mut s)?;
        srcs.push(s);
    }
    let Some((_, h)) = header else {
        return Err(SweepError::Merge("no header".into()));
    };
    let write_error = |e: csv::Error| SweepError::Io {
        what: "cannot write the merged CSV".into(),
        source: match e.into_kind() {
            csv::ErrorKind::Io(source) => source,
            other => std::io::Error::other(format!("{other:?}")),
        },
    };
    let mut out = csv::WriterBuilder::new().flexible(false).from_writer(out);
    out.write_byte_record(&h).map_err(write_error)?;
    let mut stats = MergeStats {
        rows: 0,
        first: None,
        last: None,
        gaps: 0,
    };
    loop {
        let mut best: Option<usize> = None;
        for (i, s) in srcs.iter().enumerate() {
            if let Some(r) = s.run {
                match best {
                    None => best = Some(i),
                    Some(b) => {
                        let rb = srcs[b].run.unwrap_or(u64::MAX);
                        if r == rb {
                            return Err(SweepError::Merge(format!(
                                "run {r} appears in both {} and {}",
                                srcs[b].name, s.name
                            )));
                        }
                        if r < rb {
                            best = Some(i);
                        }
                    }
                }
            }
        }
        let Some(b) = best else { break };
        let run = srcs[b].run.unwrap_or(0);
        out.write_byte_record(&srcs[b].record)
            .map_err(write_error)?;
        if let Some(l) = stats.last {
            stats.gaps += run - l - 1;
        }
        stats.first.get_or_insert(run);
        stats.last = Some(run);
        stats.rows += 1;
        advance(&mut srcs[b])?;
    }
    out.flush().map_err(|e| SweepError::Io {
        what: "cannot write the merged CSV".into(),
        source: e,
    })?;
    Ok(stats)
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

    #[test]
    fn execute_keeps_run_order() {
        let mut seen = Vec::new();
        execute(
            3..40,
            4,
            |i| i * i,
            |i, r| -> Result<(), ()> {
                seen.push((i, r));
                Ok(())
            },
        )
        .expect("runs");
        assert_eq!(seen.len(), 37);
        assert!(seen.iter().all(|&(i, r)| r == i * i));
        assert!(seen.windows(2).all(|w| w[0].0 + 1 == w[1].0));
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

    #[test]
    fn merge_interleaves_and_checks() {
        let a = "run,x\n0,a\n1,b\n4,e\n";
        let b = "run,x\n2,c\n3,d\n";
        let mut out = Vec::new();
        let st = merge(
            vec![("a".into(), a.as_bytes()), ("b".into(), b.as_bytes())],
            &mut out,
        )
        .expect("merge");
        assert_eq!(
            String::from_utf8(out).expect("utf8"),
            "run,x\n0,a\n1,b\n2,c\n3,d\n4,e\n"
        );
        assert_eq!(
            (st.rows, st.first, st.last, st.gaps),
            (5, Some(0), Some(4), 0)
        );
        let dup = merge(
            vec![
                ("a".into(), a.as_bytes()),
                ("c".into(), "run,x\n1,z\n".as_bytes()),
            ],
            Vec::new(),
        );
        assert!(dup.expect_err("dup").to_string().contains("run 1"));
        let hdr = merge(
            vec![
                ("a".into(), a.as_bytes()),
                ("c".into(), "run,y\n7,z\n".as_bytes()),
            ],
            Vec::new(),
        );
        assert!(hdr.expect_err("hdr").to_string().contains("header"));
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
        let mut out = Vec::new();
        merge(vec![("a".into(), text.as_bytes())], &mut out).expect("merge");
        assert_eq!(String::from_utf8(out).expect("utf8"), text);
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

    #[test]
    fn merge_refuses_a_shard_cut_mid_row() {
        let a = "run,x,y\n0,a,1\n2,c,3\n";
        let cut = "run,x,y\n1,b,2\n3,d";
        let e = merge(
            vec![
                ("part1.csv".into(), a.as_bytes()),
                ("part2.csv".into(), cut.as_bytes()),
            ],
            Vec::new(),
        )
        .expect_err("cut");
        assert!(matches!(e, SweepError::Merge(_)), "{e:?}");
        let msg = e.to_string();
        assert!(
            msg.starts_with("part2.csv:3: 2 field(s) where the header has 3"),
            "{msg}"
        );
        // A short row in the middle, too.
        let e = merge(
            vec![("mid.csv".into(), "run,x,y\n0,a,1\n1,b\n2,c,3\n".as_bytes())],
            Vec::new(),
        )
        .expect_err("short");
        assert!(e.to_string().starts_with("mid.csv:3:"), "{e}");
        // Unsorted rows and an empty file are still named.
        let e = merge(
            vec![("u.csv".into(), "run,x\n3,a\n\n2,b\n".as_bytes())],
            Vec::new(),
        )
        .expect_err("unsorted");
        assert!(
            e.to_string().starts_with("u.csv:4: run 2 after run 3"),
            "{e}"
        );
        // Line numbers count blank lines and CRLF line ends (the csv crate's own lag).
        let e = merge(
            vec![(
                "w.csv".into(),
                "run,x\r\n0,a\r\n\r\n1,b\r\n2\r\n".as_bytes(),
            )],
            Vec::new(),
        )
        .expect_err("short, CRLF");
        assert!(e.to_string().starts_with("w.csv:5: 1 field(s)"), "{e}");
        let e = merge(
            vec![(
                "q.csv".into(),
                "run,x\n0,\"a\nb\"\n\n\n1,\"c\"\n1,d\n".as_bytes(),
            )],
            Vec::new(),
        )
        .expect_err("repeat");
        assert!(
            e.to_string().starts_with("q.csv:7: run 1 after run 1"),
            "{e}"
        );
        let e = merge(vec![("e.csv".into(), "".as_bytes())], Vec::new()).expect_err("empty");
        assert_eq!(e.to_string(), "e.csv: empty file (no header)");
        let e = merge(
            vec![("n.csv".into(), "run,x\nx,a\n".as_bytes())],
            Vec::new(),
        )
        .expect_err("not a run");
        assert_eq!(
            e.to_string(),
            "n.csv:2: first column `x` is not a run index"
        );
    }
}
