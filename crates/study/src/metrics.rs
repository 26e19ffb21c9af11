//! The metric columns of a sweep. A quarter-car run reports the metrics of its schema,
//! [`sdu_sim::metrics::Metrics::NAMES`] (declared once with their units, beside the
//! struct), but only those its model has: a 1-DOF frame has no contact force, a coilover no
//! pressure, a periodic floor no settling time. Which of the schema's names a sweep's runs
//! have therefore depends on the category combination, not on the swept values, so one
//! probe run per combination finds the columns (a SIL scenario's criteria and metrics are
//! its own, found the same way).
//!
//! The columns are alphabetical, as they have always been (so that a shard of an older
//! sweep still merges).

use crate::Plan;
use crate::error::StudyError;
use crate::eval::Evaluator;
use sdu_sim::simulate::MetricsScratch;

/// The metric columns of `plan`'s runs (`total` of them): the union of the names reported
/// by the first run of each category combination, alphabetical. No name at all (every probe
/// failed) is bad input, said with the first run's error.
pub fn discover(plan: &Plan, total: u64, evaluator: &Evaluator) -> Result<Vec<String>, StudyError> {
    let nl = plan.numeric_len()?.max(1);
    let combos = total / nl;
    let mut names: Vec<String> = Vec::new();
    let mut probe = MetricsScratch::default();
    for c in 0..combos {
        let _ = evaluator.evaluate(plan, c * nl, &mut probe, &mut |k, _| {
            if !names.iter().any(|m| m == k) {
                names.push(k.to_string());
            }
        });
    }
    names.sort_unstable();
    if names.is_empty() {
        // Every probe failed: say why with the first.
        let why = evaluator
            .evaluate(plan, 0, &mut probe, &mut |_, _| {})
            .err()
            .unwrap_or_default();
        return Err(StudyError::Input(format!(
            "the first run of the sweep fails: {why}"
        )));
    }
    Ok(names)
}

/// The unit of a quarter-car metric column from the schema ([`sdu_sim::metrics::Metrics::NAMES`]);
/// none for a name the schema does not declare (a SIL scenario's own metrics and criteria).
pub fn unit_of(name: &str) -> Option<&'static str> {
    sdu_sim::metrics::Metrics::NAMES
        .iter()
        .find(|m| m.name == name)
        .map(|m| m.unit)
}

/// At most [`NEAREST`] of `names`, those sharing the longest start with `asked` first (then
/// in their order), comma separated, and how many more there are: a design study reports
/// several hundred metrics, too many for one message.
pub fn nearest_names(names: &[String], asked: &str) -> String {
    let shared = |n: &str| {
        n.chars()
            .zip(asked.chars())
            .take_while(|(a, b)| a == b)
            .count()
    };
    let mut ranked: Vec<&String> = names.iter().collect();
    if ranked.len() > NEAREST {
        ranked.sort_by_key(|n| core::cmp::Reverse(shared(n)));
    }
    let shown: Vec<&str> = ranked.iter().take(NEAREST).map(|n| n.as_str()).collect();
    let more = names.len().saturating_sub(NEAREST);
    if more > 0 {
        format!(
            "{} … and {more} more (every column: `sdu sweep` of the same subject with one point)",
            shown.join(", ")
        )
    } else {
        shown.join(", ")
    }
}

/// How many metric names an unknown-metric message lists.
pub const NEAREST: usize = 24;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quarter_car_columns_have_their_units_from_the_schema() {
        assert_eq!(unit_of("max_stroke_m"), Some("m"));
        assert_eq!(unit_of("peak_body_acceleration_m_s2"), Some("m/s²"));
        assert_eq!(unit_of("criterion.x"), None);
    }
}
