//! The result of a calculation: named rows (value, unit, thesis reference, the printed thesis
//! value where there is one) and rating checks (demand against capacity, PASS / FAIL).
//!
//! Rows carry engineering units as the thesis prints them (rpm, mm, bar, l/min, cc), each
//! labelled in `unit`; keys are stable snake_case, dotted by section, e.g.
//! `diagonal_accelerating.wheel_torque`.

use crate::Method;
use serde::Serialize;

/// A row value: a number, a text (e.g. `continuous`, a winner's name) or a flag.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Value {
    /// A number.
    Num(f64),
    /// A text.
    Text(String),
    /// A yes/no.
    Bool(bool),
}

impl Value {
    /// The number, if this is one.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Num(v) => Some(*v),
            _ => None,
        }
    }

    /// As the tables print it: a number rounded to `digits` decimals (half away from zero;
    /// `-` for NaN, `inf`), a text as it is, a flag as `yes` / `no`.
    pub fn rounded(&self, digits: usize) -> String {
        match self {
            Value::Num(x) if x.is_nan() => "-".into(),
            Value::Num(x) if x.is_infinite() => if *x > 0.0 { "inf" } else { "-inf" }.into(),
            Value::Num(x) => {
                // Round half away from zero, forgiving the binary representation of a printed
                // half (13.965 is stored as 13.96499…; the thesis prints 13.97).
                let f = 10f64.powi(digits as i32);
                let r = (x * f * (1.0 + 1e-12 * x.signum())).round() / f;
                format!("{r:.digits$}")
            }
            Value::Text(s) => s.clone(),
            Value::Bool(b) => if *b { "yes" } else { "no" }.into(),
        }
    }
}

impl From<f64> for Value {
    fn from(v: f64) -> Self {
        Value::Num(v)
    }
}
impl From<&str> for Value {
    fn from(v: &str) -> Self {
        Value::Text(v.to_string())
    }
}
impl From<String> for Value {
    fn from(v: String) -> Self {
        Value::Text(v)
    }
}
impl From<bool> for Value {
    fn from(v: bool) -> Self {
        Value::Bool(v)
    }
}

/// One output row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// Stable key, snake_case, dotted by section.
    pub key: String,
    /// Human label.
    pub label: String,
    /// Our value.
    pub value: Value,
    /// Unit of `value` (and of `thesis`), `-` for dimensionless, empty for text.
    pub unit: String,
    /// The thesis reference the row corresponds to (`Table 5.5`, `eq. 7.4`, `App. M`).
    #[serde(rename = "ref")]
    pub reference: String,
    /// The value the thesis prints, where it prints one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub thesis: Option<Value>,
    /// A remark (a blank thesis cell, a misprint, an assumption).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// Decimals for text/Markdown rendering (JSON carries full precision).
    #[serde(skip)]
    pub digits: usize,
}

impl Row {
    /// Attach the value the thesis prints.
    pub fn thesis(&mut self, v: impl Into<Value>) -> &mut Self {
        self.thesis = Some(v.into());
        self
    }
    /// Attach a remark.
    pub fn note(&mut self, n: impl Into<String>) -> &mut Self {
        self.note = Some(n.into());
        self
    }
    /// The label with its remark in parentheses, as the tables print it.
    pub fn label_text(&self) -> String {
        with_note(&self.label, self.note.as_deref())
    }
}

fn with_note(label: &str, note: Option<&str>) -> String {
    match note {
        Some(n) => format!("{label} ({n})"),
        None => label.to_string(),
    }
}

/// Outcome of a check.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Status {
    /// Demand within the rating.
    #[serde(rename = "PASS")]
    Pass,
    /// Demand above the rating.
    #[serde(rename = "FAIL")]
    Fail,
    /// Demand or capacity has no value (e.g. the demand lies outside the data it is read
    /// from): neither a pass nor a failure; the note says which datum is missing.
    #[serde(rename = "NOT CHECKABLE")]
    NotCheckable,
}

impl Status {
    /// `PASS` or `FAIL`.
    pub fn name(self) -> &'static str {
        match self {
            Status::Pass => "PASS",
            Status::Fail => "FAIL",
            Status::NotCheckable => "NOT CHECKABLE",
        }
    }
}

/// What kind of demand a check compares: how long it lasts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DemandBasis {
    /// Sustained indefinitely (a constant-speed state, a duty cycle's mean or RMS).
    Continuous,
    /// Lasting this long \[s\] (an acceleration, a timed state).
    ShortTime(f64),
    /// The highest instantaneous value (a bump, a test point, a blocked wheel).
    Peak,
    /// At rest or quasi-static (a full-stroke voltage, a dissipation).
    Static,
}

impl core::fmt::Display for DemandBasis {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            DemandBasis::Continuous => f.write_str("continuous"),
            DemandBasis::ShortTime(s) => write!(f, "short-time {s} s"),
            DemandBasis::Peak => f.write_str("peak"),
            DemandBasis::Static => f.write_str("static"),
        }
    }
}

/// What kind of figure a check's capacity is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CapacityBasis {
    /// A datasheet rating (continuous unless it says otherwise).
    Rated,
    /// A datasheet rating quoted at an operating point (e.g. "at 3000 rpm input").
    RatedAt(&'static str),
    /// The point a component was selected for: not a rating.
    SelectionPoint,
    /// A measured test point (e.g. the motor's full-throttle load test).
    TestPoint,
    /// A limit of the system (an input range, a friction limit μs·N).
    Limit,
    /// A rating derived by a stated rule (a manufacturer's rule of thumb, a model).
    Derived(&'static str),
}

impl core::fmt::Display for CapacityBasis {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            CapacityBasis::Rated => f.write_str("rated"),
            CapacityBasis::RatedAt(at) => write!(f, "rated at {at}"),
            CapacityBasis::SelectionPoint => f.write_str("selection point"),
            CapacityBasis::TestPoint => f.write_str("test point"),
            CapacityBasis::Limit => f.write_str("limit"),
            CapacityBasis::Derived(how) => write!(f, "derived: {how}"),
        }
    }
}

fn as_text<T: core::fmt::Display, S: serde::Serializer>(v: &T, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(v)
}

/// Who set a bound (a rating check's capacity, a SIL criterion's bound): the thesis, a standard, a datasheet, SDU's specification of
/// the controller, or SDU by assumption. Why typed: a summary that mixes them reads an
/// assumed bound as if it were a requirement; with the kind, a reader (and the report) sees
/// which failures are against the thesis's objectives or a component's rating, and which
/// only against a bound of ours.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SourceKind {
    /// One of the thesis's seven objectives (§2.4), or a bound derived from one.
    ThesisObjective,
    /// A design value of the thesis other than its objectives (a target of a table, its
    /// friction coefficient), with the table or section in the source text.
    Thesis,
    /// A standard, with its clause in the source text.
    Standard,
    /// A component's rating from its datasheet (the thesis's appendices, a catalogue).
    Datasheet,
    /// SDU's specification of the controller's behaviour (SPEC.md, docs/controller.md).
    Specification,
    /// A bound SDU assumed; the source text gives the reason.
    Assumed,
}

impl SourceKind {
    /// Every kind, in the order a summary lists them.
    pub const ALL: [SourceKind; 6] = [
        SourceKind::ThesisObjective,
        SourceKind::Thesis,
        SourceKind::Standard,
        SourceKind::Datasheet,
        SourceKind::Specification,
        SourceKind::Assumed,
    ];

    /// The kind as JSON writes it.
    pub const fn name(self) -> &'static str {
        match self {
            SourceKind::ThesisObjective => "thesis_objective",
            SourceKind::Thesis => "thesis",
            SourceKind::Standard => "standard",
            SourceKind::Datasheet => "datasheet",
            SourceKind::Specification => "specification",
            SourceKind::Assumed => "assumed",
        }
    }

    /// The kind as a reader's label.
    pub const fn label(self) -> &'static str {
        match self {
            SourceKind::ThesisObjective => "thesis objective",
            SourceKind::Thesis => "thesis design value",
            SourceKind::Standard => "standard",
            SourceKind::Datasheet => "datasheet rating",
            SourceKind::Specification => "SDU specification",
            SourceKind::Assumed => "assumed",
        }
    }
}

/// A rating check: `demand <= capacity`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Check {
    /// Stable key, e.g. `gearbox.output_torque`.
    pub key: String,
    /// What is checked.
    pub label: String,
    /// What the design asks for (`null` in JSON when it has no value: then the status is
    /// `NOT CHECKABLE` and the note says why).
    pub demand: f64,
    /// What the component is rated for (or can deliver); `null` as `demand`.
    pub capacity: f64,
    /// Unit of demand and capacity.
    pub unit: String,
    /// PASS when `demand <= capacity`.
    pub status: Status,
    /// `(capacity / demand − 1)·100`: the headroom over the demand; negative when it fails.
    /// Absent when the demand is zero.
    pub margin_pct: Option<f64>,
    /// Where the rating and the demand come from.
    #[serde(rename = "ref")]
    pub reference: String,
    /// Who set the capacity: a datasheet rating unless said otherwise ([`Check::set_by`]).
    pub source_kind: SourceKind,
    /// The demand's case: the motion state and the wheel or bearing it comes from (the
    /// governing one where several were searched), or what else sets it.
    pub case: String,
    /// How long the demand lasts.
    #[serde(serialize_with = "as_text")]
    pub demand_basis: DemandBasis,
    /// What kind of figure the capacity is.
    #[serde(serialize_with = "as_text")]
    pub capacity_basis: CapacityBasis,
    /// Remark.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// Decimals for rendering.
    #[serde(skip)]
    pub digits: usize,
}

impl Check {
    /// A check of `demand <= capacity`.
    pub fn new(
        key: impl Into<String>,
        label: impl Into<String>,
        demand: f64,
        capacity: f64,
        unit: &str,
        digits: usize,
        reference: &str,
    ) -> Self {
        // A demand or capacity without a finite value cannot be compared: never a pass.
        let status = if !(demand.is_finite() && capacity.is_finite()) {
            Status::NotCheckable
        } else if demand <= capacity {
            Status::Pass
        } else {
            Status::Fail
        };
        let margin_pct = if demand != 0.0 && demand.is_finite() && capacity.is_finite() {
            Some((capacity / demand - 1.0) * 100.0)
        } else {
            None
        };
        Self {
            key: key.into(),
            label: label.into(),
            demand,
            capacity,
            unit: unit.to_string(),
            status,
            margin_pct,
            reference: reference.to_string(),
            source_kind: SourceKind::Datasheet,
            case: String::new(),
            demand_basis: DemandBasis::Peak,
            capacity_basis: CapacityBasis::Rated,
            note: None,
            digits,
        }
    }
    /// Who set the capacity, where it is not a datasheet's rating.
    pub fn set_by(mut self, kind: SourceKind) -> Self {
        self.source_kind = kind;
        self
    }
    /// The demand's case and basis, and the capacity's basis (every check states them).
    pub fn on(
        mut self,
        case: impl Into<String>,
        demand_basis: DemandBasis,
        capacity_basis: CapacityBasis,
    ) -> Self {
        self.case = case.into();
        self.demand_basis = demand_basis;
        self.capacity_basis = capacity_basis;
        self
    }
    /// This comparison cannot be made (unlike bases, a missing datum): `NOT CHECKABLE`,
    /// whatever the numbers; `missing` says what is missing and goes into the note.
    pub fn not_checkable(mut self, missing: impl Into<String>) -> Self {
        self.status = Status::NotCheckable;
        self.margin_pct = None;
        self.note = Some(match self.note.take() {
            Some(n) => format!("{}; {n}", missing.into()),
            None => missing.into(),
        });
        self
    }
    /// A short-time or peak demand against a continuous rating: within it, a pass (the
    /// rating is conservative for it); above it, not checkable without a short-time rating.
    pub fn against_continuous_rating(self, missing: impl Into<String>) -> Self {
        if self.status == Status::Fail {
            self.not_checkable(missing)
        } else {
            self
        }
    }
    /// Attach a remark.
    pub fn with_note(mut self, n: impl Into<String>) -> Self {
        self.note = Some(n.into());
        self
    }
    /// The label with its remark in parentheses, as the tables print it.
    pub fn label_text(&self) -> String {
        with_note(&self.label, self.note.as_deref())
    }
    /// The demand as the tables print it (`-` when it has no value).
    pub fn demand_text(&self) -> String {
        Value::Num(self.demand).rounded(self.digits)
    }
    /// The capacity as the tables print it.
    pub fn capacity_text(&self) -> String {
        Value::Num(self.capacity).rounded(self.digits)
    }
    /// The case and the bases: `diagonal_accelerating (FR); short-time 2 s vs rated`.
    pub fn basis_text(&self) -> String {
        format!(
            "{}; {} vs {}",
            self.case, self.demand_basis, self.capacity_basis
        )
    }
    /// The margin in percent with its sign (`+12.3 %`), `-` when there is none.
    pub fn margin_text(&self) -> String {
        self.margin_pct.map_or("-".into(), |m| format!("{m:+.1} %"))
    }
}

/// The rating checks among `reports`: those of the `checks` calculation.
pub fn rating_checks(reports: &[Report]) -> impl Iterator<Item = &Check> {
    reports
        .iter()
        .filter(|r| r.calc == crate::Calc::Checks.name())
        .flat_map(|r| r.checks.iter())
}

/// The document of one calculation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// Calculation name (`drive`, `gearbox`, …).
    pub calc: String,
    /// Method used.
    pub method: Method,
    /// Title.
    pub title: String,
    /// Rows.
    pub rows: Vec<Row>,
    /// Rating checks.
    pub checks: Vec<Check>,
    /// Explanations (what the method does, where the thesis differs).
    pub notes: Vec<String>,
}

impl Report {
    /// An empty report.
    pub fn new(calc: &str, method: Method, title: &str) -> Self {
        Self {
            calc: calc.to_string(),
            method,
            title: title.to_string(),
            rows: Vec::new(),
            checks: Vec::new(),
            notes: Vec::new(),
        }
    }
    /// Append a row and return it for `.thesis(..)` / `.note(..)`.
    pub fn push(
        &mut self,
        key: impl Into<String>,
        label: impl Into<String>,
        value: impl Into<Value>,
        unit: &str,
        digits: usize,
        reference: &str,
    ) -> &mut Row {
        self.rows.push(Row {
            key: key.into(),
            label: label.into(),
            value: value.into(),
            unit: unit.to_string(),
            reference: reference.to_string(),
            thesis: None,
            note: None,
            digits,
        });
        let last = self.rows.len() - 1;
        &mut self.rows[last]
    }
    /// Append a note.
    pub fn note(&mut self, n: impl Into<String>) {
        self.notes.push(n.into());
    }
    /// The row called `key`.
    pub fn row(&self, key: &str) -> Option<&Row> {
        self.rows.iter().find(|r| r.key == key)
    }
    /// The numeric value of row `key`.
    pub fn num(&self, key: &str) -> Option<f64> {
        self.row(key).and_then(|r| r.value.as_f64())
    }
    /// The check called `key`.
    pub fn check(&self, key: &str) -> Option<&Check> {
        self.checks.iter().find(|c| c.key == key)
    }
    /// Whether any check failed or could not be checked.
    pub fn any_failed(&self) -> bool {
        self.checks.iter().any(|c| c.status != Status::Pass)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_margin_and_status() {
        let c = Check::new("k", "l", 146.91, 61.53, "N·m", 2, "App. R");
        assert_eq!(c.status, Status::Fail);
        let m = c.margin_pct.expect("margin");
        assert!((m - (61.53 / 146.91 - 1.0) * 100.0).abs() < 1e-12);
        let ok = Check::new("k", "l", 1.0, 2.0, "-", 2, "");
        assert_eq!(ok.status, Status::Pass);
        // Without a value on either side there is no verdict, and never a pass.
        for (d, c) in [
            (f64::NAN, 2.0),
            (f64::INFINITY, 2.0),
            (1.0, f64::NAN),
            (1.0, f64::INFINITY),
        ] {
            assert_eq!(
                Check::new("k", "l", d, c, "-", 2, "").status,
                Status::NotCheckable
            );
        }
        assert_eq!(Check::new("k", "l", 0.0, 2.0, "-", 2, "").margin_pct, None);
        assert_eq!(
            Check::new("k", "l", 0.0, 2.0, "-", 2, "").margin_text(),
            "-"
        );
        assert_eq!(ok.margin_text(), "+100.0 %");
        assert_eq!(ok.with_note("n").label_text(), "l (n)");
    }

    #[test]
    fn values_round_half_away_from_zero_as_the_thesis_prints() {
        assert_eq!(Value::Num(13.965).rounded(2), "13.97");
        assert_eq!(Value::Num(f64::NAN).rounded(2), "-");
        assert_eq!(Value::Num(f64::NEG_INFINITY).rounded(2), "-inf");
        assert_eq!(Value::Bool(true).rounded(2), "yes");
        assert_eq!(Value::from("continuous").rounded(2), "continuous");
    }
}
