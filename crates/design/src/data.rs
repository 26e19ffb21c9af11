//! Tabular design data a user edits: the candidate motors and standard gearbox ratios
//! (Tables 5.6, 7.4), the HPM3000B load-test table (App. Q, Tables Q.1/Q.2) and the
//! order-of-merit weights and scores (Tables 6.1–6.4).
//!
//! Each lives in its own TOML file under `configs/design/`, compiled in
//! ([`DesignData::embedded`]); `sdu design --motors FILE`, `--motor-table FILE` and
//! `--merit FILE` replace one of them. Errors name the file and the line.

use crate::DesignError;
use serde::Deserialize;

/// Embedded `configs/design/motors.toml`.
pub const MOTORS_TOML: &str = include_str!("../data/motors.toml");
/// Embedded `configs/design/hpm3000b.toml`.
pub const MOTOR_TABLE_TOML: &str = include_str!("../data/hpm3000b.toml");
/// Embedded `configs/design/merit.toml`.
pub const MERIT_TOML: &str = include_str!("../data/merit.toml");

/// A candidate drive motor (Table 7.4).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorCandidate {
    /// Designation, e.g. `HPM3000B`.
    pub designation: String,
    /// Manufacturer.
    pub manufacturer: String,
    /// Rated power \[W\].
    pub power_w: f64,
    /// Rated voltage \[V\].
    pub voltage_v: f64,
    /// Rated speed \[rpm\].
    pub speed_rpm: f64,
    /// Rated torque [N·m].
    pub torque_n_m: f64,
}

/// The motor list and the standard ratios.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorList {
    /// Standard gearbox ratios (§5.2.1).
    pub standard_ratios: Vec<f64>,
    /// Candidates.
    #[serde(rename = "motor")]
    pub motors: Vec<MotorCandidate>,
}

/// One load-test point of the drive motor.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorPoint {
    /// Supply voltage \[V\].
    pub voltage_v: f64,
    /// Supply current \[A\].
    pub current_a: f64,
    /// Electrical input power \[W\].
    pub power_in_w: f64,
    /// Shaft torque [N·m].
    pub torque_n_m: f64,
    /// Speed \[rpm\].
    pub speed_rpm: f64,
    /// Mechanical output power \[W\].
    pub power_out_w: f64,
    /// Efficiency [%].
    pub efficiency_pct: f64,
}

/// The motor's torque–speed–efficiency table (full-throttle load test).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorTable {
    /// Motor designation.
    pub designation: String,
    /// Points, any order in the file; sorted by speed when loaded.
    #[serde(rename = "point")]
    pub points: Vec<MotorPoint>,
}

impl MotorTable {
    /// Highest torque available at `speed_rpm` (linear in speed between the points); `None`
    /// outside the tested speed range.
    pub fn torque_at_speed(&self, speed_rpm: f64) -> Option<f64> {
        interpolate(
            self.points.iter().map(|p| (p.speed_rpm, p.torque_n_m)),
            speed_rpm,
        )
    }
    /// Highest torque available at `speed_rpm`, below the tested speeds the lowest-speed
    /// point's (assumed: a BLDC motor under its controller's current limit gives no less
    /// torque as it slows, down to standstill); `None` above the tested speeds.
    pub fn torque_at_speed_or_slower(&self, speed_rpm: f64) -> Option<f64> {
        let (lo, _) = self.speed_range();
        self.torque_at_speed(speed_rpm.max(lo))
    }
    /// Supply current at shaft torque `torque_n_m` (linear in torque); `None` outside.
    pub fn current_at_torque(&self, torque_n_m: f64) -> Option<f64> {
        interpolate(
            self.points.iter().map(|p| (p.torque_n_m, p.current_a)),
            torque_n_m,
        )
    }
    /// Electrical losses at shaft torque `torque_n_m` (input − output power of the test
    /// point, linear in torque) \[W\]; below the lowest tested torque the lowest point's
    /// (the losses of a lightly loaded motor are mostly its no-load losses); `None` above
    /// the highest.
    pub fn loss_at_torque(&self, torque_n_m: f64) -> Option<f64> {
        let lowest = self
            .points
            .iter()
            .min_by(|a, b| a.torque_n_m.total_cmp(&b.torque_n_m))?;
        interpolate(
            self.points
                .iter()
                .map(|p| (p.torque_n_m, p.power_in_w - p.power_out_w)),
            torque_n_m.max(lowest.torque_n_m),
        )
    }
    /// Lowest and highest tested speed \[rpm\].
    pub fn speed_range(&self) -> (f64, f64) {
        let lo = self
            .points
            .iter()
            .map(|p| p.speed_rpm)
            .fold(f64::INFINITY, f64::min);
        let hi = self.points.iter().map(|p| p.speed_rpm).fold(0.0, f64::max);
        (lo, hi)
    }
    /// The test point with the largest torque: (torque [N·m], speed \[rpm\]).
    pub fn peak_torque_point(&self) -> (f64, f64) {
        self.points
            .iter()
            .max_by(|a, b| a.torque_n_m.total_cmp(&b.torque_n_m))
            .map_or((0.0, 0.0), |p| (p.torque_n_m, p.speed_rpm))
    }
    /// Largest tested torque [N·m].
    pub fn max_torque_n_m(&self) -> f64 {
        self.points.iter().map(|p| p.torque_n_m).fold(0.0, f64::max)
    }
}

/// Linear interpolation in points `(x, y)` (any order; x distinct); `None` outside
/// ([`sdu_model::table::interpolate`] on the points sorted by `x`).
fn interpolate(points: impl Iterator<Item = (f64, f64)>, x: f64) -> Option<f64> {
    let mut pts: Vec<(f64, f64)> = points.collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    sdu_model::table::interpolate(pts.len(), |i| pts[i], x, sdu_model::table::Outside::Refuse)
}

/// One criterion of an order-of-merit table.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Criterion {
    /// Name.
    pub name: String,
    /// Weight.
    pub weight: f64,
    /// One score per option (1 worst … 5 best).
    pub scores: Vec<f64>,
}

/// One order-of-merit table.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeritTable {
    /// Stable id (key prefix), e.g. `suspension_geometry`.
    pub id: String,
    /// Title.
    pub title: String,
    /// Thesis table, e.g. `Table 6.1`.
    #[serde(rename = "ref")]
    pub reference: String,
    /// Option names.
    pub options: Vec<String>,
    /// Totals as printed (optional; for comparison only).
    #[serde(default)]
    pub printed_totals: Vec<f64>,
    /// Ratings of 100 as printed (optional; for comparison only).
    #[serde(default)]
    pub printed_ratings: Vec<f64>,
    /// Highest possible score of one criterion.
    #[serde(default = "five")]
    pub max_score: f64,
    /// Criteria.
    #[serde(rename = "criterion")]
    pub criteria: Vec<Criterion>,
}

fn five() -> f64 {
    5.0
}

/// All order-of-merit tables.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeritData {
    /// Tables.
    #[serde(rename = "table")]
    pub tables: Vec<MeritTable>,
}

/// All tabular data.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignData {
    /// Motors and ratios.
    pub motors: MotorList,
    /// The chosen motor's table.
    pub motor_table: MotorTable,
    /// Order-of-merit tables.
    pub merit: MeritData,
}

fn parse<T: serde::de::DeserializeOwned>(name: &str, text: &str) -> Result<T, DesignError> {
    toml::from_str(text).map_err(|e| {
        let line = e
            .span()
            .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
        DesignError::Data {
            file: name.to_string(),
            message: match line {
                Some(l) => format!("line {l}: {}", e.message()),
                None => e.message().to_string(),
            },
        }
    })
}

fn bad(name: &str, message: String) -> DesignError {
    DesignError::Data {
        file: name.to_string(),
        message,
    }
}

/// Parse and check a motor list.
pub fn parse_motors(name: &str, text: &str) -> Result<MotorList, DesignError> {
    let m: MotorList = parse(name, text)?;
    if m.standard_ratios.is_empty() {
        return Err(bad(
            name,
            "`standard_ratios` is empty; give at least one gearbox ratio > 0, e.g. [5, 10, 20]"
                .into(),
        ));
    }
    for &r in &m.standard_ratios {
        if !(r.is_finite() && r > 0.0) {
            return Err(bad(
                name,
                format!("`standard_ratios` has {r}; every ratio must be > 0"),
            ));
        }
    }
    for c in &m.motors {
        for (what, v) in [
            ("power_w", c.power_w),
            ("voltage_v", c.voltage_v),
            ("speed_rpm", c.speed_rpm),
            ("torque_n_m", c.torque_n_m),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(
                    name,
                    format!("motor `{}`: `{what}` = {v}; must be > 0", c.designation),
                ));
            }
        }
    }
    Ok(m)
}

/// Parse and check a motor table.
pub fn parse_motor_table(name: &str, text: &str) -> Result<MotorTable, DesignError> {
    let mut t: MotorTable = parse(name, text)?;
    if t.points.len() < 2 {
        return Err(bad(
            name,
            "a motor table needs at least two `[[point]]` entries".into(),
        ));
    }
    for p in &t.points {
        if !(p.speed_rpm > 0.0 && p.torque_n_m >= 0.0 && p.current_a >= 0.0) {
            return Err(bad(
                name,
                format!(
                    "point at {} rpm: speed must be > 0, torque and current >= 0",
                    p.speed_rpm
                ),
            ));
        }
    }
    t.points.sort_by(|a, b| a.speed_rpm.total_cmp(&b.speed_rpm));
    for w in t.points.windows(2) {
        if w[0].speed_rpm == w[1].speed_rpm {
            return Err(bad(
                name,
                format!("two points at {} rpm; speeds must differ", w[0].speed_rpm),
            ));
        }
    }
    Ok(t)
}

/// Parse and check the merit tables.
pub fn parse_merit(name: &str, text: &str) -> Result<MeritData, DesignError> {
    let m: MeritData = parse(name, text)?;
    for t in &m.tables {
        if t.options.is_empty() || t.criteria.is_empty() {
            return Err(bad(
                name,
                format!(
                    "table `{}` needs at least one option and one criterion",
                    t.id
                ),
            ));
        }
        for c in &t.criteria {
            if c.scores.len() != t.options.len() {
                return Err(bad(
                    name,
                    format!(
                        "table `{}`, criterion `{}`: {} scores for {} options",
                        t.id,
                        c.name,
                        c.scores.len(),
                        t.options.len()
                    ),
                ));
            }
            if !(c.weight.is_finite() && c.weight >= 0.0) {
                return Err(bad(
                    name,
                    format!(
                        "table `{}`, criterion `{}`: weight must be >= 0",
                        t.id, c.name
                    ),
                ));
            }
        }
        for (what, v) in [
            ("printed_totals", &t.printed_totals),
            ("printed_ratings", &t.printed_ratings),
        ] {
            if !v.is_empty() && v.len() != t.options.len() {
                return Err(bad(
                    name,
                    format!(
                        "table `{}`: `{what}` has {} values for {} options",
                        t.id,
                        v.len(),
                        t.options.len()
                    ),
                ));
            }
        }
        if t.max_score.is_nan() || t.max_score <= 0.0 {
            return Err(bad(
                name,
                format!("table `{}`: max_score must be > 0", t.id),
            ));
        }
    }
    Ok(m)
}

impl DesignData {
    /// The embedded thesis data.
    pub fn embedded() -> Result<Self, DesignError> {
        Ok(Self {
            motors: parse_motors("<embedded configs/design/motors.toml>", MOTORS_TOML)?,
            motor_table: parse_motor_table(
                "<embedded configs/design/hpm3000b.toml>",
                MOTOR_TABLE_TOML,
            )?,
            merit: parse_merit("<embedded configs/design/merit.toml>", MERIT_TOML)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_data_loads() {
        let d = DesignData::embedded().expect("embedded data");
        assert_eq!(d.motors.standard_ratios.len(), 8);
        assert_eq!(d.motors.motors.len(), 5);
        assert_eq!(d.motor_table.points.len(), 20);
        assert_eq!(d.merit.tables.len(), 4);
    }

    #[test]
    fn motor_table_rows_are_consistent_with_their_power() {
        // Each row's torque must match P_out / ω (this catches misprints;
        // row 6 prints 1.8 N·m, the file carries 2.57 = 1227 W / (4566 rpm · 2π/60)).
        let d = DesignData::embedded().expect("embedded data");
        for p in &d.motor_table.points {
            let t = p.power_out_w / (p.speed_rpm * 2.0 * core::f64::consts::PI / 60.0);
            // Torques are printed to 0.1 N·m: within 0.1 N·m or 2 %.
            assert!(
                (t - p.torque_n_m).abs() < 0.1 || (t / p.torque_n_m - 1.0).abs() < 0.02,
                "{} rpm: {} vs {t}",
                p.speed_rpm,
                p.torque_n_m
            );
        }
    }

    #[test]
    fn interpolation_between_rows_17_and_18() {
        // Hand: 2613.4 rpm lies between (2548, 13.3) and (2737, 12.6):
        // 13.3 + (12.6 − 13.3)·(2613.4 − 2548)/(2737 − 2548).
        let d = DesignData::embedded().expect("embedded data");
        let t = d.motor_table.torque_at_speed(2613.4).expect("in range");
        let hand = 13.3 + (12.6 - 13.3) * (2613.4 - 2548.0) / (2737.0 - 2548.0);
        assert!((t - hand).abs() < 1e-12);
        assert_eq!(d.motor_table.torque_at_speed(5000.0), None);
        assert_eq!(d.motor_table.torque_at_speed(2000.0), None);
    }

    #[test]
    fn empty_ratio_list_is_an_error() {
        let e =
            parse_motors("m.toml", "standard_ratios = []\nmotor = []\n").expect_err("empty list");
        assert!(e.to_string().contains("standard_ratios"), "{e}");
        let e = parse_motors("m.toml", "standard_ratios = [5, 0]\nmotor = []\n")
            .expect_err("zero ratio");
        assert!(e.to_string().contains("> 0"), "{e}");
    }

    #[test]
    fn syntax_errors_name_the_line() {
        let e = parse_merit("x.toml", "[[table]]\nid = 3\n").expect_err("bad");
        assert!(
            e.to_string().contains("x.toml") && e.to_string().contains("line"),
            "{e}"
        );
    }
}
