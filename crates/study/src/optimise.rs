//! A constrained design search: minimise (or maximise) an [`Objective`] subject to
//! [`Constraint`]s on the metrics, over continuous keys in boxes (`KEY=LO..HI`) and choice
//! keys ([`Category`]), every evaluation kept as a row of the sweep's table (run index,
//! the choices, the parameters, status, the metrics), so that [`Outcome::write`] writes it
//! with the sweep's own sinks (CSV or Parquet) and `sdu sweep merge` reads it.
//!
//! The method (chosen by measurement, docs/optimise.md): CMA-ES (the `cmaes` crate) on
//! the continuous keys, each scaled to [0, 1] over its box, started at the box's centre
//! with a step of [`Settings::sigma`] of the box. Choice keys are enumerated: every
//! combination of their values gets its own CMA-ES run with an equal share of the budget
//! and its own seed, and the best over the combinations wins. That is exact for the small
//! choice sets of SDU (a switching law, a form, a frame), and it keeps the continuous search
//! smooth; a choice set large enough to make it costly is refused (more combinations than
//! evaluations).
//!
//! Constraints are handled by Deb's feasibility rules, written as one scalar fitness (CMA-ES
//! ranks the points of a generation and uses nothing but the ranks, so the scalar is exact):
//! a feasible point is ranked by its objective; any infeasible point ranks after every
//! feasible one, by its total violation (each constraint's shortfall over the magnitude of
//! its bound); a failed run (an error, or a NaN objective) after every infeasible one. A
//! point outside the box is evaluated at its projection onto the box (each key clamped), its
//! fitness nudged worse with its distance (so a boundary optimum is reached exactly), and a
//! point already evaluated in an earlier generation is not evaluated again.
//! Why not a penalty: a penalty's weight is a guess per problem and a finite one puts the
//! optimum slightly outside an active constraint; the feasibility rule has no weight and the
//! search converges onto the active constraint from the feasible side.
//!
//! Reproducible: for a seed, the points, their order and the result are the same on every
//! run and with any number of threads. With the crate's `parallel` feature the points of a
//! generation are evaluated in parallel (rayon); the rows of a generation are then put in a
//! fixed order (their parameters, compared as numbers) before they get their run indices.

use crate::best::{Candidate, Constraint, Objective, TopK};
use crate::error::StudyError;
use crate::plan::{Category, run_seed};
use crate::sink::{OutFormat, Row, SinkError, SweepWriter, parquet_metadata};
use crate::{CsvLayout, Shard, ShardHeader, SweepId};
use cmaes::{CMAESOptions, DVector};
use std::collections::HashMap;
use std::fs::File;
use std::sync::{Mutex, RwLock};

/// Fitness of an infeasible point with violation `v`: `INFEASIBLE · (1 + v)`, above any
/// feasible objective. A product, not a sum: `1e100 + 0.5` is `1e100` in `f64`, and CMA-ES
/// would see every infeasible point alike (and stop, its values all equal); the product keeps
/// the violation to 16 digits.
const INFEASIBLE: f64 = 1e100;
/// Fitness of a failed run: above any infeasible point (violations are capped at 1e100).
const FAILED: f64 = 1e250;
/// Fitness of a point with a NaN coordinate: above any failed run.
const OUTSIDE: f64 = 1e280;
/// A point outside the box is evaluated at its projection onto the box, its fitness made
/// worse by this fraction of its magnitude per unit of (scaled) distance, so that of two
/// points with the same projection the nearer one ranks first and the search stays at a
/// boundary optimum instead of drifting out along the plateau.
const OUTSIDE_NUDGE: f64 = 1e-9;

/// A continuous key searched over `lo..=hi`.
#[derive(Clone, Debug, PartialEq)]
pub struct Bounds {
    /// The key (the parameter column's name).
    pub key: String,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

/// What to search.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The continuous keys (parameter columns, in order).
    pub continuous: Vec<Bounds>,
    /// The choice keys (category columns, in order), each over its values.
    pub choices: Vec<Category>,
    /// The metric columns, in order: every name the evaluator puts that is kept.
    pub metrics: Vec<String>,
    /// What to optimise (a metric of `metrics`).
    pub objective: Objective,
    /// Constraints (each on a metric of `metrics`).
    pub constraints: Vec<Constraint>,
}

/// How to search.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// The seed; each choice combination's CMA-ES run gets [`run_seed`] of it and the
    /// combination's index.
    pub seed: u64,
    /// The most evaluations in all (shared equally by the choice combinations; a CMA-ES
    /// run may finish its last generation past its share).
    pub max_evals: usize,
    /// Points per generation; none: CMA-ES's default, 4 + ⌊3 ln n⌋ for n continuous keys.
    pub population: Option<usize>,
    /// The initial step, as a fraction of each key's box.
    pub sigma: f64,
    /// Stop when the step falls below this fraction of the box.
    pub tol_x: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            seed: 0,
            max_evals: 1000,
            population: None,
            sigma: 0.3,
            tol_x: 1e-9,
        }
    }
}

/// One evaluation: a row of the sweep's table.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// Run index (evaluation order).
    pub run: u64,
    /// The index of each choice key's value.
    pub choices: Vec<usize>,
    /// The continuous keys' values.
    pub params: Vec<f64>,
    /// `ok` or the error.
    pub status: String,
    /// One value per metric column (NaN for none).
    pub metrics: Vec<f64>,
}

/// The best evaluation found ([`Outcome::best`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Best {
    /// Its index in [`Outcome::evaluations`] (which is also its run index).
    pub index: usize,
    /// Whether it meets every constraint (else it is the least infeasible run).
    pub feasible: bool,
    /// Its objective value.
    pub objective: f64,
}

/// The evaluations of a search and what they found.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The table's columns.
    pub layout: CsvLayout,
    /// Every evaluation, in run order.
    pub evaluations: Vec<Evaluation>,
    /// The best by the feasibility rules (feasible first, then the least violation); none
    /// when no run succeeded.
    pub best: Option<Best>,
    /// Whether the search was stopped ([`optimise_with`]'s `rows` returned false) before
    /// its budget or its convergence.
    pub stopped: bool,
    /// The choices' values (for the rows' category cells).
    choices: Vec<Category>,
}

/// Where each objective and constraint metric is in the metric columns.
struct Columns {
    objective: usize,
    maximize: bool,
    constraints: Vec<(usize, Constraint)>,
}

impl Columns {
    fn of(p: &Problem) -> Result<Self, StudyError> {
        let find = |m: &str, what: &str| {
            p.metrics.iter().position(|n| n == m).ok_or_else(|| {
                StudyError::Input(format!(
                    "{what} `{m}` is not a metric of the runs (they have {})",
                    p.metrics.join(", ")
                ))
            })
        };
        Ok(Self {
            objective: find(&p.objective.metric, "the objective")?,
            maximize: p.objective.maximize,
            constraints: p
                .constraints
                .iter()
                .map(|c| Ok((find(&c.metric, "the constraint on")?, c.clone())))
                .collect::<Result<_, StudyError>>()?,
        })
    }

    /// The objective to minimise, and the total violation (0: feasible); none for a
    /// failed run.
    fn judge(&self, e: &Evaluation) -> Option<(f64, f64)> {
        let o = e.metrics[self.objective];
        if e.status != "ok" || o.is_nan() {
            return None;
        }
        let violation = self
            .constraints
            .iter()
            .map(|(i, c)| violation(c, e.metrics[*i]))
            .sum();
        Some((if self.maximize { -o } else { o }, violation))
    }

    /// Deb's feasibility rules as one number (lower is better).
    fn fitness(&self, e: &Evaluation) -> f64 {
        match self.judge(e) {
            None => FAILED,
            Some((o, 0.0)) => o,
            Some((_, v)) => INFEASIBLE * (1.0 + v.min(1e100)),
        }
    }
}

/// How far `v` is from meeting `c`, over the magnitude of its bound (1 for a bound of 0);
/// 0 when it holds, and the smallest positive number for a strict bound met with equality.
/// A NaN metric is violation 1 (as far off as the bound is large).
pub fn violation(c: &Constraint, v: f64) -> f64 {
    if c.holds(v) {
        return 0.0;
    }
    if v.is_nan() {
        return 1.0;
    }
    let scale = if c.value == 0.0 { 1.0 } else { c.value.abs() };
    ((v - c.value).abs() / scale).max(f64::MIN_POSITIVE)
}

/// Every combination of the choices' value indices, the last choice fastest.
fn combinations(choices: &[Category]) -> Vec<Vec<usize>> {
    let mut out = vec![Vec::new()];
    for c in choices {
        out = out
            .into_iter()
            .flat_map(|prefix| {
                (0..c.values.len()).map(move |k| {
                    let mut v = prefix.clone();
                    v.push(k);
                    v
                })
            })
            .collect();
    }
    out
}

/// Search `problem` with `settings`, each point evaluated by `eval(choices, params, put)`:
/// `choices` the index of each choice key's value, `params` the continuous keys' values,
/// `put(metric, value)` for each figure of the run (names not in [`Problem::metrics`] are
/// dropped); an error is the run's status.
pub fn optimise<E>(problem: &Problem, settings: &Settings, eval: E) -> Result<Outcome, StudyError>
where
    E: Fn(&[usize], &[f64], &mut dyn FnMut(&str, f64)) -> Result<(), String> + Sync,
{
    optimise_with(problem, settings, eval, &mut |_| true)
}

/// [`optimise`], handing each generation's rows to `rows` as soon as they have their run
/// indices (in run order: to write them as they come, or to show progress); `rows`
/// returning false stops the search there (e.g. on SIGINT), and the outcome holds the rows
/// so far ([`Outcome::stopped`]).
pub fn optimise_with<E>(
    problem: &Problem,
    settings: &Settings,
    eval: E,
    rows: &mut dyn FnMut(&[Evaluation]) -> bool,
) -> Result<Outcome, StudyError>
where
    E: Fn(&[usize], &[f64], &mut dyn FnMut(&str, f64)) -> Result<(), String> + Sync,
{
    let cols = Columns::of(problem)?;
    for b in &problem.continuous {
        if !(b.lo.is_finite() && b.hi.is_finite() && b.lo < b.hi) {
            return Err(StudyError::Input(format!(
                "{}={}..{}: the box needs finite bounds, the lower below the upper",
                b.key, b.lo, b.hi
            )));
        }
    }
    if let Some(c) = problem.choices.iter().find(|c| c.values.is_empty()) {
        return Err(StudyError::Input(format!(
            "choice `{}` has no values",
            c.name
        )));
    }
    let combos = combinations(&problem.choices);
    if combos.len() > settings.max_evals {
        return Err(StudyError::Input(format!(
            "{} choice combinations, more than the {} evaluations allowed: give fewer \
             choices or more evaluations",
            combos.len(),
            settings.max_evals
        )));
    }
    if !(settings.sigma > 0.0 && settings.sigma.is_finite()) {
        return Err(StudyError::Input(format!(
            "the initial step {} is not a positive fraction of the box",
            settings.sigma
        )));
    }
    let share = settings.max_evals / combos.len();
    let run_one = |choices: &[usize], params: Vec<f64>| -> Evaluation {
        let mut metrics = vec![f64::NAN; problem.metrics.len()];
        let mut put = |name: &str, v: f64| {
            if let Some(i) = problem.metrics.iter().position(|n| n == name) {
                metrics[i] = v;
            }
        };
        let status = match eval(choices, &params, &mut put) {
            Ok(()) => "ok".to_string(),
            Err(e) => e,
        };
        Evaluation {
            run: 0,
            choices: choices.to_vec(),
            params,
            status,
            metrics,
        }
    };
    let mut evaluations: Vec<Evaluation> = Vec::new();
    let mut stopped = false;
    // Whether to go on.
    let mut push = |mut batch: Vec<Evaluation>| -> bool {
        // A fixed order within a generation, whatever order the threads finished in.
        batch.sort_by(|a, b| {
            a.params
                .iter()
                .zip(&b.params)
                .map(|(x, y)| x.total_cmp(y))
                .find(|o| o.is_ne())
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        let from = evaluations.len();
        for mut e in batch {
            e.run = evaluations.len() as u64;
            evaluations.push(e);
        }
        from == evaluations.len() || rows(&evaluations[from..])
    };
    for (k, choices) in combos.iter().enumerate() {
        let n = problem.continuous.len();
        if n == 0 {
            if !push(vec![run_one(choices, Vec::new())]) {
                stopped = true;
                break;
            }
            continue;
        }
        let to_params = |u: &[f64]| -> Vec<f64> {
            problem
                .continuous
                .iter()
                .zip(u)
                .map(|(b, &u)| {
                    if u >= 1.0 {
                        b.hi
                    } else {
                        b.lo + u * (b.hi - b.lo)
                    }
                })
                .collect()
        };
        // This generation's evaluations, each with its scaled point's bits.
        let batch: Mutex<Vec<(Vec<u64>, Evaluation)>> = Mutex::new(Vec::new());
        // The fitness of every point of the earlier generations (a point's projection is
        // often one already evaluated); written between generations only, so whether a
        // point is evaluated does not depend on the threads' timing.
        let memo: RwLock<HashMap<Vec<u64>, f64>> = RwLock::new(HashMap::new());
        let objective = |u: &DVector<f64>| -> f64 {
            if u.iter().any(|x| x.is_nan()) {
                return OUTSIDE;
            }
            let outside: f64 = u.iter().map(|&x| (-x).max(0.0) + (x - 1.0).max(0.0)).sum();
            let inside: Vec<f64> = u.iter().map(|x| x.clamp(0.0, 1.0)).collect();
            let bits: Vec<u64> = inside.iter().map(|x| x.to_bits()).collect();
            let known = memo
                .read()
                .unwrap_or_else(|p| p.into_inner())
                .get(&bits)
                .copied();
            let f = known.unwrap_or_else(|| {
                let e = run_one(choices, to_params(&inside));
                let f = cols.fitness(&e);
                batch
                    .lock()
                    .unwrap_or_else(|p| p.into_inner())
                    .push((bits, e));
                f
            });
            f + outside.min(1e6) * OUTSIDE_NUDGE * f.abs().max(f64::MIN_POSITIVE)
        };
        let mut opts = CMAESOptions::new(DVector::from_element(n, 0.5), settings.sigma)
            .seed(run_seed(settings.seed, k as u64))
            .max_function_evals(share.max(1))
            .tol_x(settings.tol_x);
        if let Some(p) = settings.population {
            opts = opts.population_size(p.max(2));
        }
        let mut cma = opts
            .build(objective)
            .map_err(|e| StudyError::Input(format!("CMA-ES: {e:?}")))?;
        loop {
            #[cfg(feature = "parallel")]
            let ended = cma.next_parallel();
            #[cfg(not(feature = "parallel"))]
            let ended = cma.next();
            let done = std::mem::take(&mut *batch.lock().unwrap_or_else(|p| p.into_inner()));
            let mut m = memo.write().unwrap_or_else(|p| p.into_inner());
            let done = done
                .into_iter()
                .map(|(bits, e)| {
                    m.insert(bits, cols.fitness(&e));
                    e
                })
                .collect();
            drop(m);
            if !push(done) {
                stopped = true;
                break;
            }
            if ended.is_some() {
                break;
            }
        }
        if stopped {
            break;
        }
    }
    // The best by the feasibility rules; ties: the lower run.
    let best = evaluations
        .iter()
        .enumerate()
        .filter_map(|(i, e)| cols.judge(e).map(|(o, v)| (i, o, v)))
        .min_by(|a, b| {
            (a.2 > 0.0)
                .cmp(&(b.2 > 0.0))
                .then(if a.2 > 0.0 && b.2 > 0.0 {
                    a.2.total_cmp(&b.2)
                } else {
                    a.1.total_cmp(&b.1)
                })
                .then(a.0.cmp(&b.0))
        })
        .map(|(i, _, v)| Best {
            index: i,
            feasible: v == 0.0,
            objective: evaluations[i].metrics[cols.objective],
        });
    Ok(Outcome {
        layout: CsvLayout {
            categories: problem.choices.iter().map(|c| c.name.clone()).collect(),
            params: problem.continuous.iter().map(|b| b.key.clone()).collect(),
            metrics: problem.metrics.clone(),
        },
        evaluations,
        best,
        stopped,
        choices: problem.choices.clone(),
    })
}

impl Outcome {
    /// The category cells of evaluation `e` (its choices' names).
    pub fn categories(&self, e: &Evaluation) -> Vec<&str> {
        self.choices
            .iter()
            .zip(&e.choices)
            .map(|(c, &k)| c.values[k].as_str())
            .collect()
    }

    /// The best `k` feasible evaluations by `problem`'s objective, as the sweep's best-runs
    /// table ranks them.
    pub fn top(&self, problem: &Problem, k: usize) -> Result<TopK, StudyError> {
        let cols = Columns::of(problem)?;
        let mut top = TopK::new(k, problem.objective.maximize);
        for e in &self.evaluations {
            if let Some((_, 0.0)) = cols.judge(e) {
                top.offer(Candidate {
                    run: e.run,
                    objective: e.metrics[cols.objective],
                    categories: self.categories(e).into_iter().map(String::from).collect(),
                    params: e.params.clone(),
                    metrics: e.metrics.clone(),
                });
            }
        }
        Ok(top)
    }

    /// The first line of the table's file: an unsharded sweep of every evaluation,
    /// identified by `sweep`, its configuration's hash `config`.
    pub fn header(&self, sweep: SweepId, config: SweepId) -> ShardHeader {
        let mut h = ShardHeader::new(
            sweep,
            Shard { index: 0, count: 1 },
            self.evaluations.len() as u64,
        );
        h.config = Some(config);
        h
    }

    /// Write every evaluation to `file` in `format`, as `sdu sweep --out` writes its runs.
    pub fn write(
        &self,
        format: OutFormat,
        file: &mut File,
        sweep: SweepId,
        config: SweepId,
    ) -> Result<(), SinkError> {
        let header = self.header(sweep, config);
        let mut w = SweepWriter::start(format, file, &header, &self.layout)?;
        for e in &self.evaluations {
            w.write(Row::new(
                format,
                &self.layout,
                e.run,
                &self.categories(e),
                &e.params,
                &e.status,
                &e.metrics,
            ))?;
        }
        w.finish(&parquet_metadata(&header, config))
    }
}

#[cfg(test)]
mod tests;
