//! Two units side by side: the base unit (the embedded thesis unit, or what `--config` and
//! `--set` make of it) and a candidate (the base overlaid by one more file, `sdu report
//! --compare FILE`), every SIL criterion, rating check and frequency index of both, and the
//! keys in which they differ (issue 23: an engineer asks what the smallest set of changes is
//! that makes the unit meet its objectives, and wants to see it meet them in the same tests).
//!
//! Rows are paired by name (the scenario and the criterion's name, the check's key, the
//! concept): a row that only one unit has is shown with a dash on the other side, so that a
//! criterion a change adds (or removes) is visible, not silently dropped.

use crate::frequency::Frequency;
use sdu_config::Config;
use sdu_design::report::Status;
use sdu_report::{Block, Cell, Section, Table};
use sdu_sil::campaign::Ran;
use sdu_sil::scenario::{Relation, num};

/// One unit's computed parts.
#[derive(Clone, Copy, Debug)]
pub struct Unit<'a> {
    /// How the report names it (the file it comes from, or "thesis unit").
    pub name: &'a str,
    /// Its effective configuration.
    pub config: &'a Config,
    /// Its design reports, or why they could not be computed.
    pub design: Result<&'a [sdu_design::Report], &'a str>,
    /// Its linearised frequency indices, or why they could not be computed.
    pub frequency: Result<&'a Frequency, &'a str>,
    /// Its SIL scenarios.
    pub ran: &'a [Ran],
}

/// A key whose value differs between the two units.
#[derive(Clone, Debug, PartialEq)]
pub struct Change {
    /// The key.
    pub key: &'static str,
    /// The base unit's value (as TOML).
    pub base: String,
    /// The candidate's value (as TOML).
    pub candidate: String,
    /// The key's unit.
    pub unit: &'static str,
    /// The key's documentation (its first line).
    pub doc: &'static str,
}

/// Every key whose value differs, in declaration order.
pub fn changes(base: &Config, candidate: &Config) -> Vec<Change> {
    base.iter()
        .filter_map(|key| {
            let (b, c) = (base.value_text(key)?, candidate.value_text(key)?);
            if b == c {
                return None;
            }
            let info = sdu_config::keys::find(key)?;
            Some(Change {
                key,
                base: b,
                candidate: c,
                unit: info.leaf.unit,
                doc: info.field.doc.lines().next().unwrap_or(""),
            })
        })
        .collect()
}

/// One criterion's value and verdict on one unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Verdict {
    /// The measured value.
    pub value: f64,
    /// Whether it holds.
    pub pass: bool,
}

/// One criterion of one scenario on both units.
#[derive(Clone, Debug, PartialEq)]
pub struct CriterionPair {
    /// The scenario.
    pub scenario: &'static str,
    /// The criterion.
    pub name: String,
    /// The bound as written (`≤ 1.3`), from the unit that has it (the base first).
    pub bound: String,
    /// Its unit.
    pub unit: String,
    /// Who set the bound.
    pub kind: &'static str,
    /// On the base unit (`None`: it does not have this criterion, or the scenario failed
    /// to run).
    pub base: Option<Verdict>,
    /// On the candidate.
    pub candidate: Option<Verdict>,
}

fn relation_text(r: Relation) -> &'static str {
    match r {
        Relation::AtMost => "≤",
        Relation::AtLeast => "≥",
        Relation::Above => ">",
    }
}

/// Every criterion of every scenario on both units, in the base unit's order, then those
/// only the candidate has.
pub fn criteria(base: &[Ran], candidate: &[Ran]) -> Vec<CriterionPair> {
    let mut pairs: Vec<CriterionPair> = Vec::new();
    for (side, ran) in [(0, base), (1, candidate)] {
        for r in ran {
            let Ok(o) = &r.result else { continue };
            for c in &o.criteria {
                let v = Some(Verdict {
                    value: c.value,
                    pass: c.pass,
                });
                let scenario = r.name.name();
                match pairs
                    .iter_mut()
                    .find(|p| p.scenario == scenario && p.name == c.name)
                {
                    Some(p) if side == 1 => p.candidate = v,
                    Some(p) => p.base = v,
                    None => pairs.push(CriterionPair {
                        scenario,
                        name: c.name.clone(),
                        bound: format!("{} {}", relation_text(c.relation), num(c.bound)),
                        unit: c.unit.clone(),
                        kind: c.source_kind.label(),
                        base: if side == 0 { v } else { None },
                        candidate: if side == 1 { v } else { None },
                    }),
                }
            }
        }
    }
    pairs
}

/// One rating check on both units.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckPair {
    /// The check's key.
    pub key: String,
    /// What is checked.
    pub label: String,
    /// Demand, capacity, margin and verdict as shown, per unit (`None`: not there).
    pub base: Option<CheckSide>,
    /// The candidate's.
    pub candidate: Option<CheckSide>,
}

/// One unit's side of a rating check.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckSide {
    /// The demand, as the design report writes it.
    pub demand: String,
    /// The capacity.
    pub capacity: String,
    /// Their unit.
    pub unit: String,
    /// PASS, FAIL or NOT CHECKABLE.
    pub status: Status,
}

/// Every rating check of both units' design reports, paired by key.
pub fn checks(base: &[sdu_design::Report], candidate: &[sdu_design::Report]) -> Vec<CheckPair> {
    let mut pairs: Vec<CheckPair> = Vec::new();
    for (side, reports) in [(0, base), (1, candidate)] {
        for c in reports.iter().flat_map(|r| &r.checks) {
            let s = Some(CheckSide {
                demand: c.demand_text(),
                capacity: c.capacity_text(),
                unit: c.unit.clone(),
                status: c.status,
            });
            match pairs.iter_mut().find(|p| p.key == c.key) {
                Some(p) if side == 1 => p.candidate = s,
                Some(p) => p.base = s,
                None => pairs.push(CheckPair {
                    key: c.key.clone(),
                    label: c.label_text().to_string(),
                    base: if side == 0 { s.clone() } else { None },
                    candidate: if side == 1 { s } else { None },
                }),
            }
        }
    }
    pairs
}

fn verdict_cells(v: Option<Verdict>) -> [Cell; 2] {
    match v {
        Some(v) => [Cell::num(num(v.value)), Cell::pass(v.pass)],
        None => [Cell::text("—"), Cell::text("—")],
    }
}

fn status_cell(s: &Option<CheckSide>) -> [Cell; 2] {
    match s {
        Some(s) => [
            Cell::num(format!("{} / {} {}", s.demand, s.capacity, s.unit)),
            match s.status {
                Status::Pass => Cell::pass(true),
                Status::Fail => Cell::pass(false),
                other => Cell::text(other.name()),
            },
        ],
        None => [Cell::text("—"), Cell::text("—")],
    }
}

/// How many of `pairs` pass on each side: (base, candidate).
fn passing(pairs: &[CriterionPair]) -> (usize, usize) {
    let n = |f: fn(&CriterionPair) -> Option<Verdict>| {
        pairs
            .iter()
            .filter(|p| f(p).is_some_and(|v| v.pass))
            .count()
    };
    (n(|p| p.base), n(|p| p.candidate))
}

/// The side-by-side section (id `side-by-side`).
pub fn section(base: &Unit<'_>, candidate: &Unit<'_>) -> Section {
    let crit = criteria(base.ran, candidate.ran);
    let (pb, pc) = passing(&crit);
    let scen = |ran: &[Ran]| ran.iter().filter(|r| r.passed()).count();
    let mut s = Section::new(
        "side-by-side",
        format!("{} against {}", base.name, candidate.name),
    )
    .with_block(Block::Paragraph(format!(
        "The same tests on both units: {} of {} scenarios pass on the {} and {} of {} on the {}; \
         {pb} and {pc} of {} criteria hold. A dash: the unit has no such row (a change added \
         or removed it, or the scenario could not run).",
        scen(base.ran),
        base.ran.len(),
        base.name,
        scen(candidate.ran),
        candidate.ran.len(),
        candidate.name,
        crit.len()
    )));
    let ch = changes(base.config, candidate.config);
    s = s.with_block(Block::Table(Table {
        caption: format!("What the {} changes ({} keys)", candidate.name, ch.len()),
        headers: ["key", base.name, candidate.name, "unit", "what it is"]
            .map(String::from)
            .to_vec(),
        rows: ch
            .iter()
            .map(|c| {
                vec![
                    Cell::text(c.key),
                    Cell::num(&c.base),
                    Cell::num(&c.candidate),
                    Cell::text(c.unit),
                    Cell::text(c.doc),
                ]
            })
            .collect(),
    }));
    s = s.with_block(Block::Table(Table {
        caption: "Every SIL criterion".into(),
        headers: vec![
            "scenario".into(),
            "criterion".into(),
            "bound".into(),
            "unit".into(),
            "set by".into(),
            base.name.into(),
            String::new(),
            candidate.name.into(),
            String::new(),
        ],
        rows: crit
            .iter()
            .map(|p| {
                let mut row = vec![
                    Cell::text(p.scenario),
                    Cell::text(&p.name),
                    Cell::num(&p.bound),
                    Cell::text(&p.unit),
                    Cell::text(p.kind),
                ];
                row.extend(verdict_cells(p.base));
                row.extend(verdict_cells(p.candidate));
                row
            })
            .collect(),
    }));
    match (base.design, candidate.design) {
        (Ok(b), Ok(c)) => {
            s = s.with_block(Block::Table(Table {
                caption: "Every rating check (demand / capacity)".into(),
                headers: vec![
                    "check".into(),
                    String::new(),
                    base.name.into(),
                    String::new(),
                    candidate.name.into(),
                    String::new(),
                ],
                rows: checks(b, c)
                    .iter()
                    .map(|p| {
                        let mut row = vec![Cell::text(&p.key), Cell::text(&p.label)];
                        row.extend(status_cell(&p.base));
                        row.extend(status_cell(&p.candidate));
                        row
                    })
                    .collect(),
            }));
        }
        (b, c) => {
            let why = b.err().or(c.err()).unwrap_or_default();
            s = s.with_block(Block::Paragraph(format!(
                "The rating checks could not be compared: {why}"
            )));
        }
    }
    match (base.frequency, candidate.frequency) {
        (Ok(b), Ok(c)) => s = s.with_block(Block::Table(frequency_table(base, b, candidate, c))),
        (b, c) => {
            let why = b.err().or(c.err()).unwrap_or_default();
            s = s.with_block(Block::Paragraph(format!(
                "The frequency indices could not be compared: {why}"
            )));
        }
    }
    s
}

/// The frequency indices of each concept (physical form, 2-DOF, on the report's ISO 8608
/// floor) on both units: Wk-weighted body acceleration RMS and the dynamic contact force
/// over the static load.
fn frequency_table(base: &Unit<'_>, b: &Frequency, candidate: &Unit<'_>, c: &Frequency) -> Table {
    let row = |f: &Frequency, concept| {
        f.concepts.iter().find(|r| r.concept == concept).map(|r| {
            (
                r.floor.body_acceleration_wk_rms_m_s2,
                r.floor.dynamic_contact_force_rms_pct_of_static,
            )
        })
    };
    let cells = |v: Option<(f64, Option<f64>)>| match v {
        Some((wk, load)) => [
            Cell::num(format!("{wk:.3}")),
            Cell::num(load.map_or("-".into(), |p| format!("{p:.1}"))),
        ],
        None => [Cell::text("—"), Cell::text("—")],
    };
    Table {
        caption: format!(
            "Frequency indices on an ISO 8608 class {} floor at the top speed (linearised, physical form, 2-DOF): Wk body acceleration RMS [m/s²], dynamic contact force RMS [% of static]",
            crate::frequency::FLOOR_CLASS.letter()
        ),
        headers: vec![
            "concept".into(),
            format!("{} Wk", base.name),
            format!("{} load", base.name),
            format!("{} Wk", candidate.name),
            format!("{} load", candidate.name),
        ],
        rows: b
            .concepts
            .iter()
            .map(|r| {
                let mut cells_row = vec![Cell::text(r.concept.name())];
                cells_row.extend(cells(row(b, r.concept)));
                cells_row.extend(cells(row(c, r.concept)));
                cells_row
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sdu_sil::SourceKind;
    use sdu_sil::scenario::{Criterion, ScenarioName, ScenarioOutcome};

    fn outcome(name: ScenarioName, criteria: Vec<Criterion>) -> Ran {
        Ran {
            name,
            result: Ok(ScenarioOutcome {
                scenario: name.name().into(),
                mode: "reduced",
                pass: criteria.iter().all(|c| c.pass),
                criteria,
                metrics: Default::default(),
                notes: vec![],
                simulated_s: 1.0,
                wall_s: 1.0,
                real_time_factor: 1.0,
                runs: vec![],
            }),
        }
    }

    fn at_most(name: &str, bound: f64, value: f64) -> Criterion {
        Criterion::new(
            name,
            Relation::AtMost,
            bound,
            value,
            "m/s²",
            SourceKind::Assumed,
            "assumed: test",
        )
    }

    #[test]
    fn the_changes_are_the_keys_whose_values_differ_with_both_values() {
        let base = Config::thesis_default().expect("embedded");
        let mut candidate = base.clone();
        assert!(changes(&base, &candidate).is_empty());
        candidate.set("control.levelling.mode=body").expect("a key");
        candidate
            .set("control.damping.fail_safe_opening=0.5")
            .expect("a key");
        let c = changes(&base, &candidate);
        let keys: Vec<&str> = c.iter().map(|c| c.key).collect();
        // Declaration order: the damping keys come before the levelling's.
        assert_eq!(
            keys,
            [
                "control.damping.fail_safe_opening",
                "control.levelling.mode"
            ]
        );
        assert_eq!(c[1].base, "\"corner\"");
        assert_eq!(c[1].candidate, "\"body\"");
        assert_eq!(
            (c[0].base.as_str(), c[0].candidate.as_str()),
            ("1.0", "0.5")
        );
        assert_eq!(c[0].unit, "-");
        assert!(!c[0].doc.is_empty());
        // A key another one derives from shows both: the unit's sprung mass sets the
        // vehicle's mass.
        let mut heavier = base.clone();
        heavier.set("unit.sprung_mass_kg=200").expect("a key");
        let keys: Vec<&str> = changes(&base, &heavier).iter().map(|c| c.key).collect();
        assert_eq!(keys, ["unit.sprung_mass_kg", "vehicle.mass_kg"]);
    }

    #[test]
    fn criteria_pair_by_scenario_and_name_and_one_sided_rows_are_kept() {
        let base = [
            outcome(
                ScenarioName::Bump,
                vec![at_most("peak", 10.0, 12.0), at_most("other", 1.0, 0.5)],
            ),
            Ran {
                name: ScenarioName::Twist,
                result: Err(sdu_sil::SilError::Setup("no twin".into())),
            },
        ];
        let candidate = [
            outcome(
                ScenarioName::Bump,
                vec![at_most("other", 1.0, 0.7), at_most("peak", 10.0, 9.0)],
            ),
            outcome(ScenarioName::Twist, vec![at_most("diagonal", 1.1, 1.0)]),
        ];
        let p = criteria(&base, &candidate);
        assert_eq!(p.len(), 3);
        assert_eq!((p[0].scenario, p[0].name.as_str()), ("bump", "peak"));
        assert_eq!(
            p[0].base,
            Some(Verdict {
                value: 12.0,
                pass: false
            })
        );
        assert_eq!(
            p[0].candidate,
            Some(Verdict {
                value: 9.0,
                pass: true
            })
        );
        assert_eq!(p[0].bound, "≤ 10");
        assert_eq!(p[1].candidate.map(|v| v.value), Some(0.7));
        // The twist did not run on the base: its criterion only on the candidate's side.
        assert_eq!((p[2].scenario, p[2].base), ("twist", None));
        assert!(p[2].candidate.is_some_and(|v| v.pass));
        assert_eq!(passing(&p), (1, 3));
    }
}
