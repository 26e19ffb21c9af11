//! What `sdu optimise` reports of a search, computed here so that the command line only
//! prints it: the best point with its choices, keys and constraint margins ([`Summary`],
//! [`BestPoint`], its table rows), the command that reproduces the best point's figures
//! ([`Search::reproduction`]), the best feasible objective so far for the progress line
//! ([`BestSoFar`]), and reading a resume file from disk ([`Search::read_resume_file`]).
//!
//! Why beside [`crate::search`] and not in it: these are views of a search's outcome; the
//! search itself neither needs nor calls them.

use crate::best::Constraint;
use crate::eval::Subject;
use crate::optimise::{Best, Bounds, Evaluation};
use crate::search::{Resume, Search, SearchError, constraint_text, margin};
use sdu_model::CsvNumber;
use std::path::Path;

/// One constraint at the best point.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstraintCheck {
    /// The constraint as the file's first line writes it (`METRIC<=VALUE`).
    pub text: String,
    /// Its metric.
    pub metric: String,
    /// The metric's value at the point (NaN when it has none).
    pub value: f64,
    /// The bound.
    pub bound: f64,
    /// How far inside the constraint the value is (negative: missed by that much).
    pub margin: f64,
    /// Whether it holds.
    pub holds: bool,
}

/// One choice key (or the quarter car's category) at the best point.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ChoiceAt {
    /// The key or category.
    pub name: String,
    /// Its value at the point.
    pub value: String,
    /// Whether the search chose between several values (a single value is not shown in
    /// the text table).
    pub searched: bool,
}

/// The best point of a search.
#[derive(Clone, Debug, PartialEq)]
pub struct BestPoint {
    /// Its run index (its row in the file).
    pub run: u64,
    /// Whether it meets every constraint (else it is the least infeasible).
    pub feasible: bool,
    /// Its objective value.
    pub objective: f64,
    /// The choices' values.
    pub choices: Vec<ChoiceAt>,
    /// The continuous keys' values, each with its box.
    pub params: Vec<(Bounds, f64)>,
    /// The constraints at the point.
    pub constraints: Vec<ConstraintCheck>,
}

impl BestPoint {
    /// The text table of the point: one row per searched choice (name, value, ""), per key
    /// (key, value, `box LO..HI`) and per constraint (its text, the value, `margin M
    /// (holds|VIOLATED)`); numbers in their shortest round-trip text.
    pub fn rows(&self) -> Vec<[String; 3]> {
        let mut rows = Vec::new();
        for c in self.choices.iter().filter(|c| c.searched) {
            rows.push([c.name.clone(), c.value.clone(), String::new()]);
        }
        for (b, v) in &self.params {
            rows.push([
                b.key.clone(),
                CsvNumber(*v).to_string(),
                format!("box {}..{}", CsvNumber(b.lo), CsvNumber(b.hi)),
            ]);
        }
        for c in &self.constraints {
            rows.push([
                c.text.clone(),
                CsvNumber(c.value).to_string(),
                format!(
                    "margin {} ({})",
                    CsvNumber(c.margin),
                    if c.holds { "holds" } else { "VIOLATED" }
                ),
            ]);
        }
        rows
    }
}

/// What a finished search found.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// `simulate` (the quarter car) or `sil`.
    pub evaluator: &'static str,
    /// The SIL scenarios' names, joined by `+` ([`crate::eval::Scenario::label`]).
    pub scenario: Option<String>,
    /// Evaluations in the file.
    pub evaluations: usize,
    /// Evaluations whose status is not `ok`.
    pub failed: usize,
    /// The best point; none when no evaluation succeeded.
    pub best: Option<BestPoint>,
}

/// How the search was started, as far as the reproduction command repeats it: the
/// configuration and the options given (an option left out is left out again).
#[derive(Clone, Copy, Debug, Default)]
pub struct Invocation<'a> {
    /// The configuration file (`--config`).
    pub config: Option<&'a Path>,
    /// The overrides (`--set KEY=VALUE`), as given.
    pub sets: &'a [String],
    /// The quarter car's run options as given: travel speed \[m/s\].
    pub speed_m_s: Option<f64>,
    /// Simulated time \[s\].
    pub duration_s: Option<f64>,
    /// Sample rate \[Hz\].
    pub sample_rate_hz: Option<f64>,
    /// Integrator relative tolerance.
    pub rtol: Option<f64>,
}

/// The best feasible objective among the rows seen so far (for a progress line): a row
/// counts when its status is `ok`, its objective is a number and every constraint holds.
#[derive(Clone, Debug)]
pub struct BestSoFar {
    objective: Option<usize>,
    maximize: bool,
    constraints: Vec<(usize, Constraint)>,
    best: Option<f64>,
}

impl BestSoFar {
    /// None seen yet, for the search's metric columns.
    pub fn new(search: &Search) -> Self {
        let col = |name: &str| search.problem.metrics.iter().position(|m| m == name);
        BestSoFar {
            objective: col(&search.spec.objective.metric),
            maximize: search.spec.objective.maximize,
            constraints: search
                .spec
                .constraints
                .iter()
                .filter_map(|c| col(&c.metric).map(|i| (i, c.clone())))
                .collect(),
            best: None,
        }
    }

    /// Take in the rows of a generation.
    pub fn offer(&mut self, rows: &[Evaluation]) {
        let Some(oi) = self.objective else {
            return;
        };
        for e in rows {
            let v = e.metrics[oi];
            let feasible = e.status == "ok"
                && !v.is_nan()
                && self.constraints.iter().all(|(i, c)| c.holds(e.metrics[*i]));
            let better = match self.best {
                None => true,
                Some(b) if self.maximize => v > b,
                Some(b) => v < b,
            };
            if feasible && better {
                self.best = Some(v);
            }
        }
    }

    /// The best feasible objective so far.
    pub fn value(&self) -> Option<f64> {
        self.best
    }
}

impl Search {
    /// What the search found: `evaluations` (every row, in run order) and `best`, the
    /// optimiser's best ([`crate::optimise::Outcome`]'s).
    pub fn summary(&self, evaluations: &[Evaluation], best: Option<Best>) -> Summary {
        let (evaluator, scenario) = match &self.spec.subject {
            Subject::Scenario(s) => ("sil", Some(s.label())),
            Subject::QuarterCar(_) => ("simulate", None),
            Subject::Design(_) => ("design", None),
        };
        Summary {
            evaluator,
            scenario,
            evaluations: evaluations.len(),
            failed: evaluations.iter().filter(|e| e.status != "ok").count(),
            best: best.map(|b| self.best_point(b, &evaluations[b.index])),
        }
    }

    /// The point `e`, the best `b`.
    fn best_point(&self, b: Best, e: &Evaluation) -> BestPoint {
        let metric = |name: &str| {
            self.problem
                .metrics
                .iter()
                .position(|m| m == name)
                .map_or(f64::NAN, |i| e.metrics[i])
        };
        BestPoint {
            run: e.run,
            feasible: b.feasible,
            objective: b.objective,
            choices: self
                .choices()
                .iter()
                .zip(&e.choices)
                .map(|(c, &k)| ChoiceAt {
                    name: c.name.clone(),
                    value: c.values[k].clone(),
                    searched: c.values.len() > 1,
                })
                .collect(),
            params: self
                .spec
                .continuous
                .iter()
                .cloned()
                .zip(e.params.iter().copied())
                .collect(),
            constraints: self
                .spec
                .constraints
                .iter()
                .map(|c| {
                    let v = metric(&c.metric);
                    ConstraintCheck {
                        text: constraint_text(c),
                        metric: c.metric.clone(),
                        value: v,
                        bound: c.value,
                        margin: margin(c, v),
                        holds: c.holds(v),
                    }
                })
                .collect(),
        }
    }

    /// The `sdu sil` (a SIL search) or `sdu simulate` (a quarter-car search) command that
    /// gives the figures of point `e`: the scenario or the point's categories, the run
    /// options and configuration as `how` started the search, then the point's choice
    /// keys and continuous keys as `--set`s (output to `DIR`).
    pub fn reproduction(&self, how: &Invocation<'_>, e: &Evaluation) -> String {
        let mut cmd = match &self.spec.subject {
            Subject::Design(d) => format!(
                "sdu design all --method physical{} --format json",
                if d.simulate_bump {
                    ""
                } else {
                    " --no-simulation"
                }
            ),
            Subject::Scenario(s) => format!(
                "sdu sil --scenario {}{} --seed {} --out DIR",
                s.names
                    .iter()
                    .map(|n| n.name())
                    .collect::<Vec<_>>()
                    .join(","),
                if s.full { " --full" } else { "" },
                self.spec.sil_seed
            ),
            Subject::QuarterCar(_) => {
                let cats: Vec<&str> = self
                    .choices()
                    .iter()
                    .zip(&e.choices)
                    .map(|(c, &k)| c.values[k].as_str())
                    .collect();
                let mut s = format!(
                    "sdu simulate --concept {} --form {} --frame {} --road {}",
                    cats[0], cats[1], cats[2], cats[3]
                );
                for (flag, v) in [
                    ("--speed", how.speed_m_s),
                    ("--duration", how.duration_s),
                    ("--sample-rate", how.sample_rate_hz),
                    ("--rtol", how.rtol),
                ] {
                    if let Some(v) = v {
                        s.push_str(&format!(" {flag} {}", CsvNumber(v)));
                    }
                }
                s.push_str(" --out DIR");
                s
            }
        };
        if let Some(c) = how.config {
            cmd.push_str(&format!(" --config {}", c.display()));
        }
        for s in how.sets {
            cmd.push_str(&format!(" --set {s}"));
        }
        if let Subject::Scenario(_) | Subject::Design(_) = &self.spec.subject {
            // The first category is the scenario itself (or the design study's).
            for (c, &k) in self.choices().iter().zip(&e.choices).skip(1) {
                cmd.push_str(&format!(" --set {}={}", c.name, c.values[k]));
            }
        }
        for (b, v) in self.spec.continuous.iter().zip(&e.params) {
            cmd.push_str(&format!(" --set {}={}", b.key, CsvNumber(*v)));
        }
        cmd
    }

    /// The rows of the resume file `path`: a CSV or a Parquet file this search wrote (a file
    /// that cannot be read, is not UTF-8 or not Parquet is refused, naming it).
    pub fn read_resume_file(&self, path: &Path) -> Result<Resume, SearchError> {
        let shown = path.display().to_string();
        let err = |why: String| SearchError::Resume {
            path: shown.clone(),
            why,
        };
        let bytes = std::fs::read(path).map_err(|e| err(format!("cannot read it: {e}")))?;
        if bytes.starts_with(b"PAR1") {
            let text = parquet_as_csv(path).map_err(err)?;
            return self.read_resume(&shown, &text);
        }
        let text = String::from_utf8(bytes).map_err(|_| err("is not UTF-8 text".into()))?;
        self.read_resume(&shown, &text)
    }
}

/// A Parquet search file as the CSV the same search writes: its first line (the file's
/// `sdu-sweep.header` metadata, the search's facts included), the column names, each cell
/// as the CSV sink writes it (a number by [`CsvNumber`], NaN an empty cell), so that
/// resuming from either form reads the same rows.
fn parquet_as_csv(path: &Path) -> Result<String, String> {
    use sdu_columnar::Cell;
    let t = sdu_columnar::read_table(path).map_err(|e| e.to_string())?;
    let first = t
        .metadata
        .iter()
        .find(|(k, _)| k == "sdu-sweep.header")
        .map(|(_, v)| v.clone())
        .ok_or("a Parquet file without sdu-sweep.header metadata: not a file sdu wrote")?;
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    let io = |e: csv::Error| e.to_string();
    w.write_record(&t.names).map_err(io)?;
    for row in &t.rows {
        w.write_record(row.iter().map(|c| match c {
            Cell::Int(v) => v.to_string(),
            Cell::Num(v) => CsvNumber(*v).to_string(),
            Cell::Text(s) => s.clone(),
        }))
        .map_err(io)?;
    }
    let body = w.into_inner().map_err(|e| e.to_string())?;
    let body = String::from_utf8(body).map_err(|e| e.to_string())?;
    Ok(format!("{}\n{body}", first.trim_end()))
}

impl Search {}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::best::Objective;
    use crate::eval::Scenario;
    use crate::optimise::Settings;
    use crate::search::Spec;
    use crate::sweep::QuarterCarSettings;
    use sdu_config::Config;
    use sdu_sil::scenario::ScenarioName;

    /// A SIL search over one key, with metric columns `m` (maximised) and `c` (`c>=1`).
    fn search() -> Search {
        let base = Config::thesis_default().expect("thesis unit");
        let spec = Spec {
            subject: Subject::Scenario(Scenario {
                names: vec![ScenarioName::Bump],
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
            sil_seed: 4,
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
            settings: Settings::default(),
        };
        let mut s = Search::new(&base, spec).expect("search");
        s.columns(Some(vec!["c".into(), "m".into()]))
            .expect("columns");
        s
    }

    fn row(run: u64, travel_m: f64, status: &str, c: f64, m: f64) -> Evaluation {
        Evaluation {
            run,
            choices: vec![0],
            params: vec![travel_m],
            status: status.into(),
            metrics: vec![c, m],
        }
    }

    #[test]
    fn the_best_so_far_is_the_largest_feasible_objective() {
        let s = search();
        let mut b = BestSoFar::new(&s);
        assert_eq!(b.value(), None);
        // Infeasible (c < 1), failed and NaN rows never count, however good.
        b.offer(&[
            row(0, 0.002, "ok", 0.5, 100.0),
            row(1, 0.002, "error: x", 2.0, 90.0),
            row(2, 0.002, "ok", 2.0, f64::NAN),
        ]);
        assert_eq!(b.value(), None);
        b.offer(&[row(3, 0.002, "ok", 1.0, 3.0), row(4, 0.002, "ok", 1.5, 2.0)]);
        assert_eq!(b.value(), Some(3.0), "maximised; c>=1 holds at 1");
        b.offer(&[row(5, 0.002, "ok", 9.0, 7.5)]);
        assert_eq!(b.value(), Some(7.5));
    }

    #[test]
    fn the_summary_names_the_best_point_its_margins_and_the_failures() {
        let s = search();
        let rows = [
            row(0, 0.002, "ok", 0.5, 1.0),
            row(1, 0.0025, "error: x", f64::NAN, f64::NAN),
            row(2, 0.003, "ok", 0.75, 2.0),
        ];
        let best = Best {
            index: 2,
            feasible: false,
            objective: 2.0,
        };
        let sum = s.summary(&rows, Some(best));
        assert_eq!(
            (sum.evaluator, sum.scenario, sum.evaluations, sum.failed),
            ("sil", Some("bump".to_string()), 3, 1)
        );
        let p = sum.best.expect("a best point");
        assert_eq!((p.run, p.feasible, p.objective), (2, false, 2.0));
        assert_eq!(
            p.constraints,
            [ConstraintCheck {
                text: "c>=1".into(),
                metric: "c".into(),
                value: 0.75,
                bound: 1.0,
                margin: -0.25,
                holds: false,
            }]
        );
        // The scenario is the one category, not searched: no row of its own.
        assert_eq!(
            p.rows(),
            [
                [
                    "plunger.travel_m".to_string(),
                    "0.003".into(),
                    "box 0.001..0.004".into()
                ],
                [
                    "c>=1".to_string(),
                    "0.75".into(),
                    "margin -0.25 (VIOLATED)".into()
                ],
            ]
        );
        assert_eq!(s.summary(&rows, None).best, None);
    }

    #[test]
    fn the_reproduction_runs_the_scenario_with_the_seed_and_the_point_as_sets() {
        let s = search();
        let sets = ["unit.sprung_mass_kg=180".to_string()];
        let how = Invocation {
            config: Some(Path::new("my.toml")),
            sets: &sets,
            // A SIL search takes no quarter-car option: none is repeated.
            duration_s: Some(9.0),
            ..Invocation::default()
        };
        assert_eq!(
            s.reproduction(&how, &row(2, 0.003, "ok", 1.0, 2.0)),
            "sdu sil --scenario bump --seed 4 --out DIR --config my.toml \
             --set unit.sprung_mass_kg=180 --set plunger.travel_m=0.003"
        );
    }

    #[test]
    fn a_resume_file_that_is_damaged_parquet_missing_or_not_text_is_refused_by_name() {
        let s = search();
        let dir = std::env::temp_dir().join(format!("sdu-study-resume-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let why = |name: &str, bytes: Option<&[u8]>| {
            let p = dir.join(name);
            if let Some(b) = bytes {
                std::fs::write(&p, b).expect("write");
            }
            match s.read_resume_file(&p) {
                Err(SearchError::Resume { path, why }) => {
                    assert_eq!(path, p.display().to_string());
                    why
                }
                other => panic!("{name}: {other:?}"),
            }
        };
        assert!(why("missing.csv", None).starts_with("cannot read it"));
        assert!(
            why("x.parquet", Some(b"PAR1\0\0")).starts_with("cannot read it as Parquet"),
            "a damaged Parquet file"
        );
        assert_eq!(why("bin.csv", Some(&[0xff, 0xfe])), "is not UTF-8 text");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
