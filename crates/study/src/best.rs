//! The best runs of a sweep: an [`Objective`], [`Constraint`]s on the metrics, and the
//! best-`k` table ([`TopK`]) fed one candidate at a time in run order (memory: `k` rows).

use crate::SweepError;
use crate::plan::token;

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

#[cfg(test)]
mod tests {
    use super::*;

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
