//! The evaluators of one run of a sweep: the quarter car (the typed tree with the run's
//! values → the model → [`sdu_sim::simulate::simulate_metrics`], its samples streamed, not
//! kept), a SIL scenario (the configuration with the run's values and its own seed → the
//! scenario's outcome: pass, criteria, metrics) and the design tools (the configuration →
//! every calculation of `sdu design all --method physical` and its rating checks). Each
//! hands its figures to a closure by name, so the sweep writes any evaluator's figures into
//! its columns the same way.

use crate::error::{StudyError, chain};
use crate::{Category, Plan, run_seed};
use sdu_config::{Config, SweepKeys, Value};
use sdu_ode::Tolerances;
use sdu_sil::scenario::{Mode, NoProgress, Ratings, ScenarioName};
use sdu_sim::simulate::{MetricsScratch, simulate_metrics};
use sdu_sim::{Concept, Form, FrameKind, RoadSpec, RunSpec};

/// The names of the quarter car's category columns, in column order: the concept, the model
/// form, the frame and the floor of each run.
pub const QUARTER_CAR_CATEGORIES: [&str; 4] = ["concept", "form", "frame", "road"];

/// The name of a SIL sweep's first category column (the scenario), before its choice keys.
pub const SCENARIO_CATEGORY: &str = "scenario";

/// A choice or boolean key of a SIL sweep, swept over names (`KEY=a,b,c`).
#[derive(Clone, Debug, PartialEq)]
pub struct ChoiceAxis {
    /// The key.
    pub key: &'static str,
    /// Its values, in the order given.
    pub values: Vec<Value>,
    /// Their names, as given.
    pub names: Vec<String>,
}

/// The name of a design study's first category column (its one value: [`DESIGN_VALUE`]),
/// before its choice keys.
pub const DESIGN_CATEGORY: &str = "evaluator";
/// That column's value.
pub const DESIGN_VALUE: &str = "design";

/// What each run of a sweep evaluates.
#[derive(Clone, Debug)]
pub enum Subject {
    /// The quarter car (`sdu simulate`'s model), over concepts × forms × frames × floors.
    QuarterCar(QuarterCar),
    /// A SIL scenario (the full-vehicle twin with the controller), over choice keys.
    Scenario(Scenario),
    /// The design tools (`sdu design all --method physical`): every calculation's figures
    /// and every rating check, over choice keys.
    Design(Design),
}

impl Subject {
    /// The categories of the plan, outermost first: the quarter car's four (concept, form,
    /// frame, road), or the scenario and then each swept choice key.
    pub fn categories(&self) -> Vec<Category> {
        match self {
            Subject::QuarterCar(q) => {
                let values: [Vec<String>; 4] = [
                    q.concepts.iter().map(|c| c.name().to_string()).collect(),
                    q.forms.iter().map(|f| f.name().to_string()).collect(),
                    q.frames.iter().map(|f| f.name().to_string()).collect(),
                    q.road_names.clone(),
                ];
                QUARTER_CAR_CATEGORIES
                    .iter()
                    .zip(values)
                    .map(|(name, values)| Category {
                        name: name.to_string(),
                        values,
                    })
                    .collect()
            }
            Subject::Scenario(s) => std::iter::once(Category {
                name: SCENARIO_CATEGORY.into(),
                values: vec![format!(
                    "{}{}",
                    s.label(),
                    if s.full { " (full)" } else { "" }
                )],
            })
            .chain(s.choices.iter().map(|c| Category {
                name: c.key.to_string(),
                values: c.names.clone(),
            }))
            .collect(),
            Subject::Design(d) => std::iter::once(Category {
                name: DESIGN_CATEGORY.into(),
                values: vec![DESIGN_VALUE.into()],
            })
            .chain(d.choices.iter().map(|c| Category {
                name: c.key.to_string(),
                values: c.names.clone(),
            }))
            .collect(),
        }
    }

    /// The swept choice keys (none for the quarter car, whose categories are its own).
    pub fn choices_mut(&mut self) -> Option<&mut Vec<ChoiceAxis>> {
        match self {
            Subject::QuarterCar(_) => None,
            Subject::Scenario(s) => Some(&mut s.choices),
            Subject::Design(d) => Some(&mut d.choices),
        }
    }
}

/// A design study: the physical method's calculations and rating checks at each point.
///
/// Its figures, by name: `CALC.ROW` for every number a calculation reports (`divider.r1`,
/// `drive.…`: the keys of `sdu design all --format json`), and for every rating check
/// `check.KEY.demand`, `check.KEY.capacity`, `check.KEY.margin_pct` and `check.KEY.pass`
/// (1 PASS, 0 FAIL, NaN NOT CHECKABLE), then `checks_failed`, `checks_not_checkable` and
/// `pass` (1 when no check fails).
#[derive(Clone, Debug)]
pub struct Design {
    /// The choice and boolean keys swept over names (categories after the first).
    pub choices: Vec<ChoiceAxis>,
    /// Run the oleo bump simulation for the strut's peak pressures (`sdu design`'s default;
    /// false: `--no-simulation`, the static pressure stands in).
    pub simulate_bump: bool,
}

/// The quarter car's categories and run settings.
#[derive(Clone, Debug)]
pub struct QuarterCar {
    /// Concepts (category `concept`).
    pub concepts: Vec<Concept>,
    /// Model forms (category `form`).
    pub forms: Vec<Form>,
    /// Frames (category `frame`).
    pub frames: Vec<FrameKind>,
    /// Floors (category `road`).
    pub roads: Vec<RoadSpec>,
    /// The floors as given (the `road` column's values, and the option a floor's error names).
    pub road_names: Vec<String>,
    /// Travel speed [m/s]; none: each run's `vehicle.max_speed_m_s`.
    pub speed_m_s: Option<f64>,
    /// Simulated time per run \[s\].
    pub duration_s: f64,
    /// The record's sample rate \[Hz\] (the physical oleo's plant metrics read it).
    pub sample_rate_hz: f64,
    /// Integrator relative tolerance (the absolute one is 1 % of it).
    pub rtol: f64,
}

/// The SIL scenarios of each point and the swept choice keys.
///
/// One scenario names its figures as `sdu sil` does (`pass`, `criteria_held`, each metric,
/// `criterion.SLUG` and `criterion.SLUG.pass`). Several run one after another on the same
/// configuration and seed, each figure named `SCENARIO.FIGURE` (`bump.oleo_min_contact_fl_n`,
/// `factory-floor.pass`), beside the totals `pass` (1 when every scenario passed) and
/// `criteria_held`: so one search can minimise a figure of one scenario with the criteria
/// of another as constraints (a design that is better on one floor and worse on another
/// is found out in the same evaluation).
#[derive(Clone, Debug)]
pub struct Scenario {
    /// The scenarios, in run order (at least one, none twice).
    pub names: Vec<ScenarioName>,
    /// The full-length scenario (else the reduced form).
    pub full: bool,
    /// The sweep's seed; each run's is [`run_seed`] of it and the run index.
    pub seed: u64,
    /// The choice and boolean keys swept over names (categories after the scenario).
    pub choices: Vec<ChoiceAxis>,
}

/// Refuse a swept `strut.<concept>.*` key that no run of `subject` reads: every run would
/// be the same (the coil-over quarter car has no oleo strut, the SIL's twin runs the oleo
/// strut only). The design tools read keys of several struts: not checked.
fn strut_keys_apply(keys: &[&str], subject: &Subject) -> Result<(), StudyError> {
    let (concepts, sil) = match subject {
        Subject::QuarterCar(q) => (q.concepts.clone(), false),
        Subject::Scenario(_) => (vec![Concept::Oleo], true),
        Subject::Design(_) => return Ok(()),
    };
    for key in keys {
        let group = key.strip_prefix("strut.").and_then(|r| r.split('.').next());
        let Some(owner) = Concept::ALL.iter().find(|c| Some(c.name()) == group) else {
            continue;
        };
        if !concepts.contains(owner) {
            let names: Vec<&str> = concepts.iter().map(|c| c.name()).collect();
            let why = if sil {
                format!(
                    "a key of the {} strut; the SIL's vehicle twin has the oleo strut only: every run would be the same; leave the key out",
                    owner.name()
                )
            } else {
                format!(
                    "a key of the {} strut, which the concepts swept ({}) do not have: every run would be the same; add the {0} concept or leave the key out",
                    owner.name(),
                    names.join(", ")
                )
            };
            return Err(StudyError::Param {
                arg: (*key).to_string(),
                why,
            });
        }
    }
    Ok(())
}

/// What [`Evaluator::evaluate`] evaluates.
enum Kind {
    QuarterCar(QuarterCar),
    Scenario(Scenario),
    Design(Design, Box<sdu_design::DesignData>),
}

/// One run of a sweep, from its index: the subject, the configuration, the swept keys.
pub struct Evaluator {
    base: Config,
    kind: Kind,
    /// The swept keys, resolved once; each run sets their typed fields on the base tree.
    swept: SweepKeys,
    /// Whether each swept key is an integer (its values rounded).
    integer: Vec<bool>,
    /// The swept keys, in the plan's order.
    keys: Vec<String>,
}

impl Evaluator {
    /// The evaluator of `plan`'s runs of `subject` on `base`: the swept keys resolved (the
    /// declared ranges and the rules checked, as --set would; no configuration built).
    pub fn new(base: &Config, plan: &Plan, subject: Subject) -> Result<Self, StudyError> {
        let keys: Vec<&str> = plan.params.iter().map(|p| p.key.as_str()).collect();
        let swept = base
            .sweep_keys(&keys)
            .map_err(|e| StudyError::Input(e.to_string()))?;
        strut_keys_apply(&keys, &subject)?;
        let integer = plan
            .params
            .iter()
            .map(|p| {
                matches!(
                    sdu_config::keys::find(&p.key).map(|d| d.leaf.kind),
                    Some(sdu_config::Kind::Integer)
                )
            })
            .collect();
        let kind = match subject {
            Subject::QuarterCar(q) => Kind::QuarterCar(q),
            Subject::Scenario(s) => Kind::Scenario(s),
            Subject::Design(d) => Kind::Design(
                d,
                Box::new(
                    sdu_design::DesignData::embedded()
                        .map_err(|e| StudyError::Input(e.to_string()))?,
                ),
            ),
        };
        Ok(Self {
            base: base.clone(),
            kind,
            swept,
            integer,
            keys: keys.iter().map(|k| (*k).to_string()).collect(),
        })
    }

    /// Evaluate run `index` of `plan`, handing each of its figures to `put` by name; the
    /// error says why the run failed (the row's status).
    pub fn evaluate(
        &self,
        plan: &Plan,
        index: u64,
        scratch: &mut MetricsScratch,
        put: &mut dyn FnMut(&str, f64),
    ) -> Result<(), String> {
        let pt = plan.point(index);
        self.evaluate_at(&pt.values, &pt.categories, index, scratch, put)
    }

    /// Evaluate one point given by its values, not by a plan's run index (the optimiser's
    /// entry): `values` one per swept key of the plan the evaluator was made for (integer
    /// keys rounded), `categories` the index of each category's value (the plan's
    /// categories: the quarter car's four, or the scenario's `0` and then each choice key),
    /// `index` the run index (a SIL run's seed is [`run_seed`] of the sweep's and it).
    pub fn evaluate_at(
        &self,
        values: &[f64],
        categories: &[usize],
        index: u64,
        scratch: &mut MetricsScratch,
        put: &mut dyn FnMut(&str, f64),
    ) -> Result<(), String> {
        let seed = match &self.kind {
            Kind::Scenario(s) => run_seed(s.seed, index),
            Kind::QuarterCar(_) | Kind::Design(..) => 0,
        };
        self.evaluate_seeded(values, categories, seed, scratch, put)
    }

    /// [`Self::evaluate_at`] with the SIL run's seed given (`sil_seed`, as `sdu sil --seed`
    /// takes it) instead of derived from a run index: the optimiser runs every point with
    /// one seed, so that a point's figures do not depend on when it was evaluated and
    /// `sdu sil --seed S` reproduces them. The quarter car has no seed (ignored).
    pub fn evaluate_seeded(
        &self,
        values: &[f64],
        categories: &[usize],
        sil_seed: u64,
        scratch: &mut MetricsScratch,
        put: &mut dyn FnMut(&str, f64),
    ) -> Result<(), String> {
        let want = match &self.kind {
            Kind::QuarterCar(_) => QUARTER_CAR_CATEGORIES.len(),
            Kind::Scenario(s) => 1 + s.choices.len(),
            Kind::Design(d, _) => 1 + d.choices.len(),
        };
        if values.len() != self.keys.len() || categories.len() != want {
            return Err(format!(
                "{} values and {} categories for the {} swept keys and {want} categories \
                 (a bug of sdu)",
                values.len(),
                categories.len(),
                self.keys.len()
            ));
        }
        let values: Vec<f64> = values
            .iter()
            .zip(&self.integer)
            .map(|(v, &int)| if int { v.round() } else { *v })
            .collect();
        match &self.kind {
            Kind::Design(d, data) => {
                let cfg = self.configured(&values, &d.choices, categories)?;
                let request = sdu_assessment::design::DesignRequest {
                    calcs: sdu_design::Calc::ALL.to_vec(),
                    method: sdu_design::Method::Physical,
                    simulate_bump: d.simulate_bump,
                };
                let reports = sdu_assessment::design::compute(
                    &request,
                    &cfg.design_inputs(),
                    cfg.unit(),
                    data,
                )
                .map_err(|e| chain(&e))?;
                put_design_figures(&reports, put);
                Ok(())
            }
            Kind::Scenario(s) => {
                let cfg = self.configured(&values, &s.choices, categories)?;
                // The twin the configuration builds, checked (a twin it cannot build is
                // the run's error, as `sdu sil` makes it bad input).
                let setup = cfg.sil_setup(sil_seed).map_err(|e| chain(&e))?;
                setup.twin.validate().map_err(|e| chain(&e))?;
                let ratings = Ratings::from_design(&cfg.design_inputs());
                let mode = if s.full { Mode::Full } else { Mode::Reduced };
                let several = s.names.len() > 1;
                let (mut all_pass, mut held) = (true, 0usize);
                for &name in &s.names {
                    let out = sdu_sil::scenario::run(name, &setup, &ratings, mode, &mut NoProgress)
                        .map_err(|e| {
                            if several {
                                format!("{}: {e}", name.name())
                            } else {
                                e.to_string()
                            }
                        })?;
                    all_pass &= out.pass;
                    held += out.held();
                    let prefix = if several {
                        format!("{}.", name.name())
                    } else {
                        String::new()
                    };
                    put_scenario_figures(&out, &prefix, put);
                }
                if several {
                    put("pass", f64::from(u8::from(all_pass)));
                    put("criteria_held", held as f64);
                }
                Ok(())
            }
            Kind::QuarterCar(q) => {
                let params = self
                    .base
                    .swept(&self.swept, &values)
                    .map_err(|e| e.to_string())?;
                let model = params.unit;
                let speed = q.speed_m_s.unwrap_or(model.vehicle.max_speed_m_s);
                let spec = RunSpec {
                    concept: q.concepts[categories[0]],
                    form: q.forms[categories[1]],
                    frame: q.frames[categories[2]],
                    road: q.roads[categories[3]].clone(),
                    speed_m_s: speed,
                    duration_s: q.duration_s,
                    sample_rate_hz: q.sample_rate_hz,
                    tol: Tolerances {
                        rtol: q.rtol,
                        atol: q.rtol * 1e-2,
                    },
                    method: sdu_sim::method::Method::Dopri5,
                    actuation: Vec::new(),
                    load_steps: Vec::new(),
                };
                let run = simulate_metrics(&model, &spec, scratch).map_err(|e| {
                    if let sdu_sim::SimError::Road(r) = &e {
                        // Name the option and the value the floor came from.
                        return format!(
                            "--road {}: {}",
                            q.road_names[categories[3]].trim(),
                            r.detail()
                        );
                    }
                    chain(&e)
                })?;
                run.metrics.for_each(&mut *put);
                Ok(())
            }
        }
    }
}

impl Scenario {
    /// The scenarios' names joined by `+` (`bump`, `bump+factory-floor`): the category
    /// value, and the search file's header line.
    pub fn label(&self) -> String {
        self.names
            .iter()
            .map(|n| n.name())
            .collect::<Vec<_>>()
            .join("+")
    }
}

impl Evaluator {
    /// The base configuration with the point's continuous `values` and, after the first
    /// category (the scenario, or the design study's), its `choices` set as `--param` sets
    /// them.
    fn configured(
        &self,
        values: &[f64],
        choices: &[ChoiceAxis],
        categories: &[usize],
    ) -> Result<Config, String> {
        let mut cfg = self.base.clone();
        for (key, v) in self.keys.iter().zip(values) {
            cfg.set_number(key, *v, &format!("--param {}={}", key, sdu_config::Num(*v)))
                .map_err(|e| e.to_string())?;
        }
        for (c, &k) in choices.iter().zip(categories.get(1..).unwrap_or_default()) {
            cfg.set_value(
                c.key,
                c.values[k],
                &format!("--param {}={}", c.key, c.names[k]),
            )
            .map_err(|e| e.to_string())?;
        }
        Ok(cfg)
    }
}

/// The figures of a design study's point ([`Design`]): every calculation's numbers by
/// `CALC.ROW`, every rating check's (`check.KEY.*`; a calculation's own checks, such as the
/// orifice's damping ratios, by `CALC.check.KEY.*`), and the rating checks' counts, as
/// `sdu design` counts them.
pub fn put_design_figures(reports: &[sdu_design::Report], put: &mut dyn FnMut(&str, f64)) {
    use sdu_design::report::Status;
    let rating = sdu_design::Calc::Checks.name();
    let (mut failed, mut unchecked) = (0usize, 0usize);
    for r in reports {
        for row in &r.rows {
            if let Some(v) = row.value.as_f64() {
                put(&format!("{}.{}", r.calc, row.key), v);
            }
        }
        for c in &r.checks {
            let stem = if r.calc == rating {
                format!("check.{}", c.key)
            } else {
                format!("{}.check.{}", r.calc, c.key)
            };
            let k = |what: &str| format!("{stem}.{what}");
            put(&k("demand"), c.demand);
            put(&k("capacity"), c.capacity);
            put(&k("margin_pct"), c.margin_pct.unwrap_or(f64::NAN));
            let pass = match c.status {
                Status::Pass => 1.0,
                Status::Fail => 0.0,
                Status::NotCheckable => f64::NAN,
            };
            put(&k("pass"), pass);
            if r.calc == rating {
                failed += usize::from(c.status == Status::Fail);
                unchecked += usize::from(c.status == Status::NotCheckable);
            }
        }
    }
    put("checks_failed", failed as f64);
    put("checks_not_checkable", unchecked as f64);
    put("pass", f64::from(u8::from(failed == 0)));
}

/// One scenario's figures, each name after `prefix`: `pass`, `criteria_held`, the metrics,
/// and per criterion `criterion.SLUG` (its value) and `criterion.SLUG.pass`.
fn put_scenario_figures(
    out: &sdu_sil::scenario::ScenarioOutcome,
    prefix: &str,
    put: &mut dyn FnMut(&str, f64),
) {
    put(&format!("{prefix}pass"), f64::from(u8::from(out.pass)));
    put(&format!("{prefix}criteria_held"), out.held() as f64);
    for (k, v) in &out.metrics {
        put(&format!("{prefix}{k}"), *v);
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
        put(&format!("{prefix}criterion.{slug}"), c.value);
        put(
            &format!("{prefix}criterion.{slug}.pass"),
            f64::from(u8::from(c.pass)),
        );
    }
}

/// A criterion's name as a column name: lower case, words joined by `_` (at most 60
/// characters, cut at a word).
pub fn criterion_slug(name: &str) -> String {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::{Plan, Sampling, parse_param};
    use std::collections::BTreeMap;

    /// The figures of one point of `names` (the thesis unit, the key at `value`).
    fn figures(names: &[ScenarioName], key: &str, value: f64) -> BTreeMap<String, f64> {
        let base = Config::thesis_default().expect("thesis unit");
        let subject = Subject::Scenario(Scenario {
            names: names.to_vec(),
            full: false,
            seed: 1,
            choices: Vec::new(),
        });
        let plan = Plan {
            categories: subject.categories(),
            params: vec![parse_param(&format!("{key}={value}")).expect("param")],
            sampling: Sampling::Grid,
        };
        let evaluator = Evaluator::new(&base, &plan, subject).expect("evaluator");
        let mut out = BTreeMap::new();
        evaluator
            .evaluate_seeded(
                &[value],
                &[0],
                7,
                &mut MetricsScratch::default(),
                &mut |k, v| {
                    assert!(out.insert(k.to_string(), v).is_none(), "{k} twice");
                },
            )
            .expect("runs");
        out
    }

    /// Two scenarios at one point give each scenario's own figures (as it gives them run
    /// alone, bit for bit) under its name, and the totals: passes only when both pass,
    /// holds the criteria both hold.
    #[test]
    fn several_scenarios_give_each_ones_figures_under_its_name_and_the_totals() {
        let key = "strut.oleo.relief_flow_gain_m3_per_s_pa";
        let (a, b) = (ScenarioName::Twist, ScenarioName::Bump);
        let both = figures(&[a, b], key, 0.0);
        let mut held = 0.0;
        let mut pass = 1.0;
        for n in [a, b] {
            let alone = figures(&[n], key, 0.0);
            assert!(alone.len() > 10, "{alone:?}");
            for (k, v) in &alone {
                let named = format!("{}.{k}", n.name());
                let got = both
                    .get(&named)
                    .unwrap_or_else(|| panic!("{named} missing"));
                assert_eq!(got.to_bits(), v.to_bits(), "{named}");
            }
            held += alone["criteria_held"];
            pass *= alone["pass"];
        }
        assert_eq!(both["criteria_held"], held);
        assert_eq!(both["pass"], pass);
        // The thesis unit passes the twist and fails the bump (docs/improved-unit.md).
        assert_eq!(
            (both["twist.pass"], both["bump.pass"], both["pass"]),
            (1.0, 0.0, 0.0)
        );
        // Nothing else: every figure is a scenario's or one of the two totals.
        let alone: usize = [a, b].map(|n| figures(&[n], key, 0.0).len()).iter().sum();
        assert_eq!(both.len(), alone + 2);
    }
}
