//! The best runs of a sweep: an [`Objective`], [`Constraint`]s on the metrics, and the
//! best-`k` table ([`TopK`]) fed one candidate at a time in run order (memory: `k` rows).

use crate::SweepError;
use crate::plan::{Plan, token};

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

impl core::str::FromStr for Constraint {
    type Err = SweepError;
    /// [`Constraint::parse`].
    fn from_str(s: &str) -> Result<Self, SweepError> {
        Constraint::parse(s)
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

/// The best-runs table of a sweep's summary.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BestTable {
    /// The column names: `run`, each category with more than one value, each parameter,
    /// the objective's metric, then each constraint's metric not already there.
    pub head: Vec<String>,
    /// One row per run, best first: the run index, those categories' values, the
    /// parameters' values (shortest text), the metrics to 6 decimals.
    pub rows: Vec<Vec<String>>,
}

impl BestTable {
    /// The table of `best` (best first, [`TopK::items`]) in a sweep of `plan` whose metric
    /// columns are `metrics`.
    pub fn new(
        plan: &Plan,
        metrics: &[String],
        objective: &Objective,
        constraints: &[Constraint],
        best: &[Candidate],
    ) -> Self {
        let mut metric_cols: Vec<&str> = vec![objective.metric.as_str()];
        for c in constraints {
            if !metric_cols.contains(&c.metric.as_str()) {
                metric_cols.push(&c.metric);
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
        head.extend(metric_cols.iter().map(|m| m.to_string()));
        let rows = best
            .iter()
            .map(|c| {
                let mut cells = vec![c.run.to_string()];
                for (cat, v) in plan.categories.iter().zip(&c.categories) {
                    if cat.values.len() > 1 {
                        cells.push(v.clone());
                    }
                }
                cells.extend(c.params.iter().map(|v| format!("{v}")));
                for name in &metric_cols {
                    if let Some(i) = metrics.iter().position(|m| m == name) {
                        cells.push(format!("{:.6}", c.metrics[i]));
                    }
                }
                cells
            })
            .collect();
        BestTable { head, rows }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::{Axis, Category, Param, Sampling};

    #[test]
    fn the_best_table_shows_what_varies_the_objective_and_each_constrained_metric_once() {
        let plan = Plan {
            categories: vec![
                Category {
                    name: "concept".into(),
                    values: vec!["coilover".into(), "oleo".into()],
                },
                Category {
                    name: "frame".into(),
                    values: vec!["2dof".into()],
                },
            ],
            params: vec![Param {
                key: "k".into(),
                axis: Axis::List(vec![1.0, 2.5]),
            }],
            sampling: Sampling::Grid,
        };
        let metrics = ["a".to_string(), "b".into(), "c".into()];
        let objective = Objective {
            metric: "b".into(),
            maximize: false,
        };
        let constraints = [
            Constraint::parse("c<=1").expect("c"),
            Constraint::parse("b>0").expect("b"),
        ];
        let best = [Candidate {
            run: 7,
            objective: 0.25,
            categories: vec!["oleo".into(), "2dof".into()],
            params: vec![2.5],
            metrics: vec![9.0, 0.25, 1.0 / 3.0],
        }];
        let t = BestTable::new(&plan, &metrics, &objective, &constraints, &best);
        assert_eq!(t.head, ["run", "concept", "k", "b", "c"]);
        assert_eq!(t.rows, [["7", "oleo", "2.5", "0.250000", "0.333333"]]);
        let empty = BestTable::new(&plan, &metrics, &objective, &[], &[]);
        assert_eq!(empty.head, ["run", "concept", "k", "b"]);
        assert!(empty.rows.is_empty());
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
}
