//! The optimiser over the unit's configuration (`sdu optimise`), as [`crate::sweep`] is the
//! sweep over it: the searched keys checked against the schema ([`parse_params`]: `KEY=LO..HI`
//! boxes, choice and boolean keys over names), the subject of the evaluations (the quarter
//! car or a SIL scenario, the sweep's own evaluators), the metric columns (one probe per
//! choice combination), the search itself ([`crate::optimise`]), its file (the sweep's
//! sinks, the search's facts appended to the first line) and resuming from that file.
//!
//! Why resume is a memo and not a restart of CMA-ES from a saved state: the search is a
//! pure function of its seed and of the figures of the points it evaluates, and those are a
//! pure function of the point (a SIL point runs with one seed, [`Spec::sil_seed`], not one
//! per run). So a resumed search runs the same search from its start, and every point whose
//! row is in the file takes that row instead of being evaluated: the points, their order,
//! the rows and the best are those of the uninterrupted search (the CSV writes every number
//! in its shortest round-trip text, so a row read back is the row written), and only the
//! points after the file's last row cost an evaluation. It needs no state of `cmaes` (which
//! has no way to save one), and a larger `--max-evals` on resume continues the same search.
//! The file's facts (keys, seed, objective, constraints, box, configuration, evaluator)
//! must be this search's: a file of another search is refused, naming what differs.

use crate::best::{Constraint, Objective, Op};
use crate::error::{StudyError, chain};
use crate::eval::{ChoiceAxis, Evaluator, Subject};
use crate::optimise::{self, Bounds, Evaluation, Outcome, Problem, Settings};
use crate::plan::{Axis, Category, Param, Plan, Sampling, token};
use crate::sink::{OutFormat, Row, SinkError, SweepWriter, parquet_metadata};
use crate::sweep::{QuarterCarSettings, SAMPLE_RATE_HZ, choice_axis, known_in_range, numeric_key};
use crate::{Completion, CsvLayout, Shard, ShardHeader, SweepId};
use sdu_config::{Config, Kind};
use sdu_model::CsvNumber;
use sdu_sim::simulate::MetricsScratch;
use std::collections::HashMap;
use std::fs::File;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// The version of the search's facts in the first line (`optimise=1`).
pub const FACTS_FORMAT: u32 = 1;

/// What a search's objective or constraint is (for the message of an unknown metric).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Role {
    /// The objective.
    Objective,
    /// A constraint, as given.
    Constraint(String),
}

/// A fact of a resume file that differs from this search's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fact {
    /// The searched keys (the parameter and category columns).
    Keys,
    /// The search's seed.
    Seed,
    /// The objective (its metric, minimised or maximised).
    Objective,
    /// The constraints.
    Constraints,
    /// The continuous keys' boxes.
    Box,
    /// The configuration (every value).
    Configuration,
    /// The evaluator and its run options.
    Evaluator,
    /// Anything else of the search's identity: the choices' values, the step, the
    /// population, the sdu version.
    Settings,
}

impl Fact {
    /// Its name in messages.
    pub fn name(self) -> &'static str {
        match self {
            Fact::Keys => "keys",
            Fact::Seed => "seed",
            Fact::Objective => "objective",
            Fact::Constraints => "constraints",
            Fact::Box => "box",
            Fact::Configuration => "configuration",
            Fact::Evaluator => "evaluator",
            Fact::Settings => "settings",
        }
    }
}

/// A search that cannot be set up, resumed or written.
#[derive(Debug, thiserror::Error)]
pub enum SearchError {
    /// The sweep's refusals (a key, a constraint) and the optimiser's (a box, a budget).
    #[error(transparent)]
    Study(#[from] StudyError),
    /// An objective or constraint metric that the evaluations do not report.
    #[error("unknown metric `{metric}`; the evaluations report, nearest first: {known}")]
    UnknownMetric {
        /// Which of the search's metrics.
        role: Role,
        /// The name given.
        metric: String,
        /// The names they report, comma separated.
        known: String,
    },
    /// A resume file that cannot be read or is not an optimiser's file.
    #[error("{path}: {why}")]
    Resume {
        /// The file.
        path: String,
        /// What is wrong.
        why: String,
    },
    /// A resume file of another search.
    #[error("{path} is the file of another search: {}: the file's {file}, this search's {here}", what.name())]
    Mismatch {
        /// The file.
        path: String,
        /// What differs.
        what: Fact,
        /// The file's.
        file: String,
        /// This search's.
        here: String,
    },
}

impl SearchError {
    /// Whether this is bad input (exit 2 in the CLI) rather than a failure to write.
    pub fn is_input(&self) -> bool {
        match self {
            SearchError::Study(e) => e.is_input(),
            _ => true,
        }
    }
}

/// The searched keys of `args`, each checked against the configuration's schema: a
/// continuous key `KEY=LO..HI` (a real or integer key, `LO < HI`, both inside the key's
/// declared range; an integer key is searched as a real and rounded by the evaluator), or,
/// in a SIL search (`scenario`), a choice or boolean key over names `KEY=a,b,c` (the
/// sweep's grammar; every combination is searched). A numeric key over a list, a range with
/// a number of points (`:N`, the sweep's grid) and, in a quarter-car search, a choice key
/// are refused, saying what to give instead.
pub fn parse_params(
    args: &[String],
    scenario: bool,
) -> Result<(Vec<Bounds>, Vec<ChoiceAxis>), StudyError> {
    let mut bounds: Vec<Bounds> = Vec::new();
    let mut choices: Vec<ChoiceAxis> = Vec::new();
    for arg in args {
        let bad = |why: String| StudyError::Param {
            arg: arg.clone(),
            why,
        };
        let Some((key, spec)) = arg.split_once('=') else {
            return Err(bad(
                "expected KEY=LO..HI (a range searched continuously) or KEY=a,b,c (a choice \
                 key's values), e.g. strut.oleo.orifice_radius_m=0.0015..0.004"
                    .into(),
            ));
        };
        let (key, spec) = (key.trim(), spec.trim());
        if key.is_empty() || spec.is_empty() {
            return Err(bad("expected KEY=LO..HI or KEY=a,b,c".into()));
        }
        if bounds.iter().any(|b| b.key == key) || choices.iter().any(|c| c.key == key) {
            return Err(bad(format!("`{key}` is searched twice")));
        }
        let def = sdu_config::keys::find(key);
        if let Some(def) = def.filter(|d| !numeric_key(d)) {
            if scenario {
                choices.push(choice_axis(arg, def)?);
                continue;
            }
            return Err(bad(format!(
                "`{}` is a {} key ({}); a quarter-car search takes real or integer keys — \
                 search a choice in a SIL scenario (--evaluator sil), or set it with --set",
                def.key,
                if matches!(def.leaf.kind, Kind::Boolean) {
                    "boolean"
                } else {
                    "choice"
                },
                def.leaf.allowed()
            )));
        }
        let Some((lo, hi)) = spec.split_once("..") else {
            // A list: a numeric key's values (or an unknown key's).
            if def.is_none() {
                known_in_range(arg, key, 0.0, 0.0)?;
            }
            return Err(bad(
                "a numeric key is searched over a range, KEY=LO..HI (continuously; an \
                 integer key's values are rounded); a list is for choice keys"
                    .into(),
            ));
        };
        if hi.contains(':') {
            return Err(bad(
                "the optimiser searches LO..HI continuously: drop the number of points (`:N` \
                 is the sweep's grid)"
                    .into(),
            ));
        }
        let num = |s: &str| -> Result<f64, StudyError> {
            match s.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(_) => Err(bad("values must be finite".into())),
                Err(_) => Err(bad(format!("`{}` is not a number", token(s.trim())))),
            }
        };
        let (lo, hi) = (num(lo)?, num(hi)?);
        if lo >= hi {
            return Err(bad(format!(
                "LO must be below HI ({lo}..{hi}); a key held at one value is set with --set"
            )));
        }
        known_in_range(arg, key, lo, hi)?;
        bounds.push(Bounds {
            key: key.to_string(),
            lo,
            hi,
        });
    }
    Ok((bounds, choices))
}

/// `METRIC<=VALUE` as the first line and the summaries write a constraint.
pub fn constraint_text(c: &Constraint) -> String {
    let op = match c.op {
        Op::Le => "<=",
        Op::Ge => ">=",
        Op::Lt => "<",
        Op::Gt => ">",
    };
    format!("{}{op}{}", c.metric, CsvNumber(c.value))
}

/// How far a value is inside its constraint (positive: met with that much to spare; negative:
/// missed by that much), in the metric's unit.
pub fn margin(c: &Constraint, v: f64) -> f64 {
    match c.op {
        Op::Le | Op::Lt => c.value - v,
        Op::Ge | Op::Gt => v - c.value,
    }
}

/// Everything that determines a search.
#[derive(Clone, Debug)]
pub struct Spec {
    /// What each point evaluates (a SIL scenario's `seed` is unused: see `sil_seed`).
    pub subject: Subject,
    /// The quarter car's run options, for the search's identity (a SIL search: unused).
    pub quarter_car: QuarterCarSettings,
    /// The seed of every SIL run (`sdu sil --seed`).
    pub sil_seed: u64,
    /// The continuous keys.
    pub continuous: Vec<Bounds>,
    /// What to optimise.
    pub objective: Objective,
    /// The constraints.
    pub constraints: Vec<Constraint>,
    /// How to search (the seed, the budget).
    pub settings: Settings,
}

impl Spec {
    /// The facts of the search as the first line carries them (after the sweep's fields).
    fn facts(&self, eval: SweepId) -> Vec<(&'static str, String)> {
        let list = |v: Vec<String>| {
            if v.is_empty() {
                "-".to_string()
            } else {
                v.join(";")
            }
        };
        vec![
            ("optimise", FACTS_FORMAT.to_string()),
            ("seed", self.settings.seed.to_string()),
            (
                "objective",
                format!(
                    "{}:{}",
                    if self.objective.maximize {
                        "max"
                    } else {
                        "min"
                    },
                    self.objective.metric
                ),
            ),
            (
                "constraints",
                list(self.constraints.iter().map(constraint_text).collect()),
            ),
            (
                "box",
                list(
                    self.continuous
                        .iter()
                        .map(|b| format!("{}:{}..{}", b.key, CsvNumber(b.lo), CsvNumber(b.hi)))
                        .collect(),
                ),
            ),
            ("eval", eval.to_string()),
        ]
    }

    /// The evaluator's identity: what each point's figures depend on apart from the
    /// configuration and the point (the subject, its run options, the SIL seed).
    fn eval_text(&self) -> String {
        let bits = |v: f64| format!("{:016x}", v.to_bits());
        match &self.subject {
            Subject::QuarterCar(_) => {
                let q = &self.quarter_car;
                format!(
                    "evaluator simulate\nspeed {}\nduration {}\nsample_rate {}\nrtol {}\n",
                    q.speed_m_s.map_or("vehicle.max_speed_m_s".into(), bits),
                    bits(q.duration_s),
                    bits(q.sample_rate_hz.unwrap_or(SAMPLE_RATE_HZ)),
                    bits(q.rtol)
                )
            }
            Subject::Scenario(s) => format!(
                "evaluator sil\nscenario {}\nfull {}\nsil_seed {}\n",
                s.label(),
                s.full,
                self.sil_seed
            ),
            Subject::Design(d) => format!(
                "evaluator design\nmethod physical\nsimulate_bump {}\n",
                d.simulate_bump
            ),
        }
    }
}

/// A point of the search: its choices' names and its parameters' bits.
type PointKey = (Vec<String>, Vec<u64>);

/// The rows of an earlier run of the same search, by point.
#[derive(Clone, Debug, Default)]
pub struct Resume {
    /// (the choices' names, the parameters' bits) → (status, metrics).
    rows: HashMap<PointKey, (String, Vec<f64>)>,
    /// The rows read.
    pub read: usize,
    /// The file's metric columns.
    metrics: Vec<String>,
}

impl Resume {
    /// The file's metric columns (the search's, without a probe run).
    pub fn metrics(&self) -> Vec<String> {
        self.metrics.clone()
    }
}

/// The facts of a search file's first line: `KEY=VALUE` fields after `# sdu-sweep`.
fn fields(line: &str) -> HashMap<&str, &str> {
    line.split_ascii_whitespace()
        .filter_map(|kv| kv.split_once('='))
        .collect()
}

/// A search ready to run: the spec, the evaluator, the problem (its metric columns found).
pub struct Search {
    /// Everything that determines it.
    pub spec: Spec,
    /// The problem as the optimiser takes it.
    pub problem: Problem,
    /// The search's identity (the file's `sweep=`).
    pub id: SweepId,
    /// The configuration's hash (the file's `config=`).
    pub config: SweepId,
    /// The evaluator's identity (the file's `eval=`).
    pub eval: SweepId,
    evaluator: Evaluator,
}

thread_local! {
    /// Each worker's scratch memory for its quarter-car runs.
    static SCRATCH: std::cell::RefCell<MetricsScratch> =
        std::cell::RefCell::new(MetricsScratch::default());
}

/// What a run of the search did.
pub struct Ran {
    /// The evaluations and the best.
    pub outcome: Outcome,
    /// Evaluations taken from the resume file.
    pub resumed: usize,
    /// Evaluations run.
    pub evaluated: usize,
    /// Worker threads.
    pub threads: usize,
    /// Wall time \[s\].
    pub elapsed_s: f64,
}

impl Search {
    /// The search `spec` on `base`: the keys resolved (declared ranges, the rules), the
    /// evaluator built; its metric columns are set by [`Self::columns`].
    pub fn new(base: &Config, spec: Spec) -> Result<Self, SearchError> {
        let categories = spec.subject.categories();
        let plan = Plan {
            categories: categories.clone(),
            params: spec
                .continuous
                .iter()
                .map(|b| Param {
                    key: b.key.clone(),
                    axis: Axis::Range {
                        lo: b.lo,
                        hi: b.hi,
                        n: 2,
                    },
                })
                .collect(),
            sampling: Sampling::Grid,
        };
        plan.check_categories().map_err(StudyError::Sweep)?;
        let evaluator = Evaluator::new(base, &plan, spec.subject.clone())?;
        let config_text = crate::sweep::config_text(base);
        let eval_text = spec.eval_text();
        let mut d = format!("sdu {}\noptimise\n{eval_text}", env!("CARGO_PKG_VERSION"));
        d.push_str(&plan.describe());
        for (k, v) in spec.facts(SweepId(0)) {
            d.push_str(&format!("{k} {v}\n"));
        }
        let s = &spec.settings;
        d.push_str(&format!(
            "sigma {:016x}\ntol_x {:016x}\npopulation {:?}\n",
            s.sigma.to_bits(),
            s.tol_x.to_bits(),
            s.population
        ));
        d.push_str(&config_text);
        Ok(Self {
            problem: Problem {
                continuous: spec.continuous.clone(),
                choices: categories,
                metrics: Vec::new(),
                objective: spec.objective.clone(),
                constraints: spec.constraints.clone(),
            },
            id: SweepId::of(&d),
            config: SweepId::of(&config_text),
            eval: SweepId::of(&eval_text),
            spec,
            evaluator,
        })
    }

    /// Set the metric columns: `metrics` when given (a resume file's, [`Resume::metrics`]),
    /// else one probe run per choice combination at the box's centre; the objective and the
    /// constraints must be among them.
    pub fn columns(&mut self, metrics: Option<Vec<String>>) -> Result<(), SearchError> {
        self.problem.metrics = match metrics {
            Some(m) => m,
            None => self.discover()?,
        };
        let known = |asked: &str| crate::metrics::nearest_names(&self.problem.metrics, asked);
        if !self.problem.metrics.contains(&self.spec.objective.metric) {
            return Err(SearchError::UnknownMetric {
                role: Role::Objective,
                metric: self.spec.objective.metric.clone(),
                known: known(&self.spec.objective.metric),
            });
        }
        for c in &self.spec.constraints {
            if !self.problem.metrics.contains(&c.metric) {
                return Err(SearchError::UnknownMetric {
                    role: Role::Constraint(constraint_text(c)),
                    metric: c.metric.clone(),
                    known: known(&c.metric),
                });
            }
        }
        Ok(())
    }

    /// Evaluate one point (choices by index, the continuous keys' values).
    fn evaluate(
        &self,
        choices: &[usize],
        params: &[f64],
        put: &mut dyn FnMut(&str, f64),
    ) -> Result<(), String> {
        SCRATCH
            .with(|s| {
                self.evaluator.evaluate_seeded(
                    params,
                    choices,
                    self.spec.sil_seed,
                    &mut s.borrow_mut(),
                    put,
                )
            })
            .map_err(|e| format!("error: {e}"))
    }

    /// The metric columns: the names the probe at the box's centre reports, for each
    /// choice combination, alphabetical (as a sweep's).
    fn discover(&self) -> Result<Vec<String>, SearchError> {
        let centre: Vec<f64> = self
            .spec
            .continuous
            .iter()
            .map(|b| 0.5 * (b.lo + b.hi))
            .collect();
        let mut names: Vec<String> = Vec::new();
        let mut first_error = None;
        let mut combos: Vec<Vec<usize>> = vec![Vec::new()];
        for c in &self.problem.choices {
            combos = combos
                .into_iter()
                .flat_map(|p| {
                    (0..c.values.len()).map(move |k| {
                        let mut v = p.clone();
                        v.push(k);
                        v
                    })
                })
                .collect();
        }
        for combo in &combos {
            let r = self.evaluate(combo, &centre, &mut |k, _| {
                if !names.iter().any(|m| m == k) {
                    names.push(k.to_string());
                }
            });
            if let Err(e) = r {
                first_error.get_or_insert(e);
            }
        }
        names.sort_unstable();
        if names.is_empty() {
            return Err(StudyError::Input(format!(
                "the evaluation at the box's centre fails: {}",
                first_error.unwrap_or_default()
            ))
            .into());
        }
        Ok(names)
    }

    /// The first line of the search's file: the sweep's (an unsharded sweep of the
    /// `rows` evaluations, `completion`) and the search's facts.
    pub fn first_line(&self, rows: u64, completion: Completion) -> String {
        let header = self.header(rows, completion);
        let mut line = header.line().trim_end().to_string();
        for (k, v) in self.spec.facts(self.eval) {
            line.push_str(&format!(" {k}={v}"));
        }
        line.push('\n');
        line
    }

    fn header(&self, rows: u64, completion: Completion) -> ShardHeader {
        let mut h = ShardHeader::new(self.id, Shard { index: 0, count: 1 }, rows);
        h.config = Some(self.config);
        h.completion = completion;
        h
    }

    /// Read the rows of an earlier run of this search from `text`, the CSV file `path`
    /// wrote (its first line's facts and its columns must be this search's).
    pub fn read_resume(&self, path: &str, text: &str) -> Result<Resume, SearchError> {
        let err = |why: String| SearchError::Resume {
            path: path.to_string(),
            why,
        };
        let (first, rest) = text.split_once('\n').unwrap_or((text, ""));
        let header = ShardHeader::parse(first.trim_end_matches('\r')).map_err(err)?;
        let f = fields(first);
        if !f.contains_key("optimise") {
            return Err(err(
                "a sweep's file, not an optimiser's (its first line has no `optimise=`)".into(),
            ));
        }
        let mut layout_of = csv::ReaderBuilder::new()
            .has_headers(true)
            .from_reader(rest.as_bytes());
        let names: Vec<String> = layout_of
            .headers()
            .map_err(|e| err(format!("line 2: {e}")))?
            .iter()
            .map(String::from)
            .collect();
        let layout = CsvLayout::from_header(&names, crate::sweep::column_kind)
            .map_err(|e| err(format!("line 2: {e}")))?;
        let mismatch = |what: Fact, file: String, here: String| SearchError::Mismatch {
            path: path.to_string(),
            what,
            file,
            here,
        };
        let here_keys: Vec<String> = self
            .problem
            .choices
            .iter()
            .map(|c| c.name.clone())
            .chain(self.spec.continuous.iter().map(|b| b.key.clone()))
            .collect();
        let file_keys: Vec<String> = layout
            .categories
            .iter()
            .chain(&layout.params)
            .cloned()
            .collect();
        if file_keys != here_keys {
            return Err(mismatch(
                Fact::Keys,
                file_keys.join(", "),
                here_keys.join(", "),
            ));
        }
        for (k, what) in [
            ("seed", Fact::Seed),
            ("objective", Fact::Objective),
            ("constraints", Fact::Constraints),
            ("box", Fact::Box),
        ] {
            let here = self
                .spec
                .facts(self.eval)
                .into_iter()
                .find(|(n, _)| *n == k)
                .map(|(_, v)| v)
                .unwrap_or_default();
            let file = f.get(k).copied().unwrap_or("(none)");
            if file != here {
                return Err(mismatch(what, file.to_string(), here));
            }
        }
        if header.config != Some(self.config) {
            return Err(mismatch(
                Fact::Configuration,
                header
                    .config
                    .map_or("(none)".into(), |c| format!("config={c}")),
                format!(
                    "config={} (another --config or --set: every value counts)",
                    self.config
                ),
            ));
        }
        let eval = self.eval.to_string();
        let file_eval = f.get("eval").copied().unwrap_or("(none)");
        if file_eval != eval {
            return Err(mismatch(
                Fact::Evaluator,
                format!("eval={file_eval}"),
                format!("eval={eval} (another evaluator, scenario, floor, run option or SIL seed)"),
            ));
        }
        if header.sweep != self.id {
            return Err(mismatch(
                Fact::Settings,
                format!("sweep={}", header.sweep),
                format!(
                    "sweep={} (other choice values, step, population or sdu version)",
                    self.id
                ),
            ));
        }
        let mut resume = Resume {
            metrics: layout.metrics.clone(),
            ..Resume::default()
        };
        for (i, rec) in layout_of.records().enumerate() {
            let line = i + 3;
            let rec = rec.map_err(|e| err(format!("line {line}: {e}")))?;
            let cells = layout
                .read_row(rec.iter())
                .map_err(|e| err(format!("line {line}: {e}")))?;
            let key = (
                cells.categories,
                cells.params.iter().map(|v| v.to_bits()).collect(),
            );
            resume.rows.insert(key, (cells.status, cells.metrics));
            resume.read += 1;
        }
        Ok(resume)
    }

    /// Run the search on `threads` worker threads (none: all cores), each point in
    /// `resume` taken from it instead of evaluated; `rows(generation, evaluated)` gets each
    /// generation's rows as they come (in run order) and the evaluations so far, and stops
    /// the search by returning false.
    pub fn run(
        &self,
        resume: Option<&Resume>,
        threads: Option<usize>,
        rows: &mut (dyn FnMut(&[Evaluation], usize) -> bool + Send),
    ) -> Result<Ran, SearchError> {
        let started = Instant::now();
        let resumed = AtomicUsize::new(0);
        let evaluated = AtomicUsize::new(0);
        let problem = &self.problem;
        let eval = |choices: &[usize], params: &[f64], put: &mut dyn FnMut(&str, f64)| {
            if let Some(r) = resume {
                let names: Vec<String> = problem
                    .choices
                    .iter()
                    .zip(choices)
                    .map(|(c, &k)| c.values[k].clone())
                    .collect();
                let bits = params.iter().map(|v| v.to_bits()).collect();
                if let Some((status, metrics)) = r.rows.get(&(names, bits)) {
                    resumed.fetch_add(1, Ordering::Relaxed);
                    for (name, v) in r.metrics.iter().zip(metrics) {
                        put(name, *v);
                    }
                    return if status == "ok" {
                        Ok(())
                    } else {
                        Err(status.clone())
                    };
                }
            }
            evaluated.fetch_add(1, Ordering::Relaxed);
            self.evaluate(choices, params, put)
        };
        let mut hook = |batch: &[Evaluation]| rows(batch, evaluated.load(Ordering::Relaxed));
        #[cfg(feature = "parallel")]
        let (outcome, threads) = {
            let mut b = rayon::ThreadPoolBuilder::new();
            if let Some(t) = threads {
                b = b.num_threads(t);
            }
            let pool = b.build().map_err(|e| StudyError::Threads(e.to_string()))?;
            let n = pool.current_num_threads();
            (
                pool.install(|| {
                    optimise::optimise_with(problem, &self.spec.settings, eval, &mut hook)
                })?,
                n,
            )
        };
        #[cfg(not(feature = "parallel"))]
        let (outcome, threads) = {
            let _ = threads;
            (
                optimise::optimise_with(problem, &self.spec.settings, eval, &mut hook)?,
                1,
            )
        };
        Ok(Ran {
            outcome,
            resumed: resumed.into_inner(),
            evaluated: evaluated.into_inner(),
            threads,
            elapsed_s: started.elapsed().as_secs_f64(),
        })
    }

    /// Write `evaluations` (the rows so far, or all of them) to `file` in `format`: the
    /// sweep's table, the first line (a CSV's; a Parquet file's `sdu-sweep.header`) with the
    /// search's facts, which a Parquet file also has as `sdu-sweep.optimise.*` metadata.
    pub fn write(
        &self,
        outcome_layout: &CsvLayout,
        evaluations: &[Evaluation],
        format: OutFormat,
        file: &mut File,
        completion: Completion,
    ) -> Result<(), SinkError> {
        let n = evaluations.len() as u64;
        let line = self.first_line(n, completion);
        let mut w = SweepWriter::start_line(format, file, &line, outcome_layout)?;
        for e in evaluations {
            let cats: Vec<&str> = self
                .problem
                .choices
                .iter()
                .zip(&e.choices)
                .map(|(c, &k)| c.values[k].as_str())
                .collect();
            w.write(Row::new(
                format,
                outcome_layout,
                e.run,
                &cats,
                &e.params,
                &e.status,
                &e.metrics,
            ))?;
        }
        let mut meta = parquet_metadata(&self.header(n, completion), self.config);
        for (k, v) in &mut meta {
            if k == "sdu-sweep.header" {
                *v = line.trim_end().to_string();
            }
        }
        for (k, v) in self.spec.facts(self.eval) {
            meta.push((format!("sdu-sweep.optimise.{k}"), v));
        }
        w.finish(&meta)
    }

    /// The columns of the search's file.
    pub fn layout(&self) -> CsvLayout {
        CsvLayout {
            categories: self
                .problem
                .choices
                .iter()
                .map(|c| c.name.clone())
                .collect(),
            params: self.spec.continuous.iter().map(|b| b.key.clone()).collect(),
            metrics: self.problem.metrics.clone(),
        }
    }

    /// The choices' values (the category columns), as the optimiser takes them.
    pub fn choices(&self) -> &[Category] {
        &self.problem.choices
    }
}

/// A [`SinkError`] with its causes, for a message.
pub fn sink_text(e: &SinkError) -> String {
    chain(e)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn keys_are_boxes_or_choices_checked_against_the_schema() {
        let (b, c) = parse_params(
            &args(&[
                "strut.oleo.orifice_radius_m=0.001..0.004",
                "control.damping.law=passive,on-off-skyhook",
            ]),
            true,
        )
        .expect("keys");
        assert_eq!(
            b,
            [Bounds {
                key: "strut.oleo.orifice_radius_m".into(),
                lo: 0.001,
                hi: 0.004
            }]
        );
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].names, ["passive", "on-off-skyhook"]);
        let refused = |a: &str, scenario: bool, needle: &str| {
            let e = parse_params(&args(&[a]), scenario)
                .expect_err(a)
                .to_string();
            assert!(e.contains(needle), "{a}: {e}");
        };
        refused("plunger.travel_m=0.001..0.2", false, "1e-5 <= value <= 0.1");
        refused(
            "plunger.travel_m=0.004..0.001",
            false,
            "LO must be below HI",
        );
        refused(
            "plunger.travel_m=0.001..0.004:3",
            false,
            "drop the number of points",
        );
        refused("plunger.travel_m=0.001,0.002", false, "KEY=LO..HI");
        refused(
            "plunger.travl_m=0.001..0.002",
            false,
            "did you mean `plunger.travel_m`",
        );
        refused("control.damping.law=passive", false, "choice key");
        refused("control.damping.law=nope", true, "allowed");
        let twice = parse_params(
            &args(&[
                "plunger.travel_m=0.001..0.002",
                "plunger.travel_m=0.002..0.003",
            ]),
            false,
        )
        .expect_err("twice")
        .to_string();
        assert!(twice.contains("searched twice"), "{twice}");
    }

    #[test]
    fn margins_are_positive_when_met_and_constraints_print_as_parsed() {
        for (text, v, m) in [
            ("a<=2", 1.5, 0.5),
            ("a<2", 2.5, -0.5),
            ("a>=1", 3.0, 2.0),
            ("a>0", -1.0, -1.0),
        ] {
            let c = Constraint::parse(text).expect("constraint");
            assert_eq!(constraint_text(&c), text);
            assert_eq!(margin(&c, v), m, "{text} at {v}");
            assert_eq!(c.holds(v), m > 0.0, "{text} at {v}");
        }
    }

    #[test]
    fn the_first_line_is_a_sweep_header_with_the_facts_after_it() {
        let base = Config::thesis_default().expect("thesis unit");
        let spec = Spec {
            subject: Subject::Scenario(crate::eval::Scenario {
                names: vec![sdu_sil::scenario::ScenarioName::Bump],
                full: false,
                seed: 1,
                choices: Vec::new(),
            }),
            quarter_car: QuarterCarSettings {
                speed_m_s: None,
                duration_s: 3.0,
                sample_rate_hz: None,
                rtol: 1e-8,
            },
            sil_seed: 1,
            continuous: vec![Bounds {
                key: "plunger.travel_m".into(),
                lo: 0.001,
                hi: 0.004,
            }],
            objective: Objective {
                metric: "m".into(),
                maximize: true,
            },
            constraints: vec![Constraint::parse("c>=1").expect("c")],
            settings: Settings {
                seed: 7,
                ..Settings::default()
            },
        };
        let s = Search::new(&base, spec.clone()).expect("search");
        let line = s.first_line(3, Completion::Interrupted { next: 3 });
        let h = ShardHeader::parse(line.trim_end()).expect("a sweep's first line");
        assert_eq!(h.sweep, s.id);
        assert_eq!(h.config, Some(s.config));
        assert_eq!(h.completion, Completion::Interrupted { next: 3 });
        assert!(
            line.ends_with(&format!(
                " optimise=1 seed=7 objective=max:m constraints=c>=1 box=plunger.travel_m:0.001..0.004 eval={}\n",
                s.eval
            )),
            "{line}"
        );
        // Every fact is in the search's identity; the budget is not.
        let mut other = spec.clone();
        other.settings.seed = 8;
        assert_ne!(Search::new(&base, other).expect("s").id, s.id);
        let mut other = spec.clone();
        other.sil_seed = 2;
        let o = Search::new(&base, other).expect("s");
        assert_ne!((o.id, o.eval), (s.id, s.eval));
        let mut other = spec;
        other.settings.max_evals += 1;
        assert_eq!(Search::new(&base, other).expect("s").id, s.id);
    }
}
