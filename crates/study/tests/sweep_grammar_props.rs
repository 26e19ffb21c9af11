//! Property tests of the sweep grammars (`sdu sweep --param`, `--shard`, `--constraint`):
//! any text parses or is refused with a short reason, a parsed plan's points lie on their
//! axes, shards partition the runs, and text written from parts parses back to them.

use proptest::prelude::*;
use sdu_study::{
    self as sweep, Axis, Constraint, Op, Plan, Sampling, Shard, SweepError, parse_param,
};
use sdu_testkit::strings::{finite_text, grammar_input};

/// A bound on the reason a refusal gives (the argument itself is echoed beside it by
/// design; the CLI cuts a long one). Assumed: one line of what is wrong and an example.
const MAX_WHY_CHARS: usize = 200;

const PARAM_TOKENS: &[&str] = &[
    "strut.coilover.stiffness_n_per_m",
    "unit.sprung_mass_kg",
    "=",
    "..",
    ":",
    ",",
    "20000",
    "60000",
    "50",
];
const SHARD_TOKENS: &[&str] = &["/", "1", "2", "8", "0", "18446744073709551615"];
const CONSTRAINT_TOKENS: &[&str] = &["max_stroke_m", "<=", ">=", "<", ">", "0.01"];

fn why(e: &SweepError) -> &str {
    match e {
        SweepError::BadParam { why, .. }
        | SweepError::BadShard { why, .. }
        | SweepError::BadConstraint { why, .. } => why,
        _ => "",
    }
}

fn short_reason(e: &SweepError) -> Result<(), TestCaseError> {
    let n = why(e).chars().count();
    prop_assert!(
        (1..=MAX_WHY_CHARS).contains(&n),
        "reason of {} characters: {}",
        n,
        why(e)
    );
    Ok(())
}

/// Whether `v` lies on `axis`: inside the range, or one of the listed values.
fn on_axis(axis: &Axis, v: f64) -> bool {
    match axis {
        Axis::Range { lo, hi, .. } => v.is_finite() && *lo <= v && v <= *hi,
        Axis::List(values) => values.contains(&v),
    }
}

proptest! {
    // 256 cases each (proptest's default; PROPTEST_CASES=N runs N).
    #[test]
    fn any_param_text_parses_to_a_finite_axis_or_is_refused(input in grammar_input(PARAM_TOKENS)) {
        match parse_param(&input) {
            Ok(p) => {
                prop_assert!(!p.key.is_empty() && p.key == p.key.trim());
                match &p.axis {
                    Axis::Range { lo, hi, n } => {
                        prop_assert!(lo.is_finite() && hi.is_finite() && lo <= hi && *n >= 1);
                    }
                    Axis::List(v) => prop_assert!(!v.is_empty() && v.iter().all(|x| x.is_finite())),
                }
            }
            Err(e) => short_reason(&e)?,
        }
    }

    #[test]
    fn every_point_of_a_parsed_plan_lies_on_its_axes(
        axes in prop::collection::vec(axis_text(), 1..4),
        random in prop::option::of((1u64..1_000, any::<u64>())),
        probe in prop::collection::vec(any::<u64>(), 8),
    ) {
        let params = axes
            .iter()
            .enumerate()
            .map(|(i, (_, text))| parse_param(&format!("k{i}={text}")))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let sampling = match random {
            Some((runs, seed)) => Sampling::Random { runs, seed },
            None => Sampling::Grid,
        };
        let plan = Plan { categories: vec![], params, sampling };
        let Ok(len) = plan.validate() else {
            // Only a grid too large to run is refused.
            prop_assert!(matches!(sampling, Sampling::Grid));
            return Ok(());
        };
        // The first and last runs, and some between.
        let mut runs: Vec<u64> = probe.iter().map(|r| r % len).collect();
        runs.extend([0, len - 1]);
        for r in runs {
            let pt = plan.point(r);
            prop_assert_eq!(pt.index, r);
            for (p, v) in plan.params.iter().zip(&pt.values) {
                prop_assert!(on_axis(&p.axis, *v), "run {}: {} = {} is off {:?}", r, p.key, v, p.axis);
            }
        }
        // A grid runs from LO to HI inclusive: its first point is every LO, its last every HI.
        if sampling == Sampling::Grid {
            let ends = |axis: &Axis| match axis {
                Axis::Range { lo, hi, .. } => (*lo, *hi),
                Axis::List(v) => (v[0], v[v.len() - 1]),
            };
            let first = plan.point(0);
            let last = plan.point(len - 1);
            for (j, p) in plan.params.iter().enumerate() {
                let (lo, hi) = ends(&p.axis);
                prop_assert_eq!(first.values[j], lo, "{}", p.key);
                prop_assert_eq!(last.values[j], hi, "{} {:?}", p.key, p.axis);
            }
        }
    }

    #[test]
    fn an_axis_written_from_its_numbers_parses_to_them((want, text) in axis_text(), pad in "[ ]{0,2}") {
        let p = parse_param(&format!("{pad}strut.oleo.orifice_radius_m{pad}={pad}{text}{pad}"))
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(p.key, "strut.oleo.orifice_radius_m");
        prop_assert_eq!(p.axis, want);
    }

    #[test]
    fn any_shard_text_parses_to_a_shard_of_the_runs_or_is_refused(input in grammar_input(SHARD_TOKENS)) {
        match Shard::parse(&input) {
            Ok(s) => prop_assert!(s.index < s.count),
            Err(e) => short_reason(&e)?,
        }
    }

    #[test]
    fn any_scheduler_variables_give_a_shard_of_n_or_a_refusal_naming_one(
        count in 1u64..10,
        vars in proptest::collection::vec(
            proptest::option::of(prop_oneof![
                (0u64..12).prop_map(|v| v.to_string()),
                grammar_input(SHARD_TOKENS),
            ]),
            5,
        ),
    ) {
        let names = [
            sweep::SLURM_ARRAY_TASK_ID,
            sweep::SLURM_ARRAY_TASK_MIN,
            sweep::SLURM_ARRAY_TASK_MAX,
            sweep::SLURM_ARRAY_TASK_COUNT,
            sweep::JOB_COMPLETION_INDEX,
        ];
        let get = |k: &str| names.iter().position(|n| *n == k).and_then(|i| vars[i].clone());
        let num = |k: &str| get(k).and_then(|v| v.parse::<u64>().ok());
        match Shard::resolve(&format!("auto/{count}"), get) {
            Ok(s) => {
                prop_assert!(s.index < s.count && s.count == count);
                // From exactly one scheduler, by its rule.
                match (get(sweep::SLURM_ARRAY_TASK_ID), get(sweep::JOB_COMPLETION_INDEX)) {
                    (Some(_), None) => prop_assert_eq!(
                        Some(s.index),
                        num(sweep::SLURM_ARRAY_TASK_ID)
                            .map(|id| id - num(sweep::SLURM_ARRAY_TASK_MIN).unwrap_or(0))
                    ),
                    (None, Some(_)) => {
                        prop_assert_eq!(Some(s.index), num(sweep::JOB_COMPLETION_INDEX));
                    }
                    other => prop_assert!(false, "a shard from {:?}", other),
                }
            }
            Err(SweepError::ShardEnv { var, why, .. }) => {
                prop_assert!(why.contains(var.split('/').next().unwrap_or(var)), "{}: {}", var, why);
                prop_assert!(why.chars().count() <= 300, "{}", why);
            }
            Err(e) => prop_assert!(false, "{}", e),
        }
    }

    #[test]
    fn shards_written_as_i_of_n_partition_the_runs_in_order(
        count in 1u64..40,
        total in prop_oneof![0u64..1_000, Just(u64::MAX), any::<u64>()],
    ) {
        let mut next = 0;
        for i in 1..=count {
            let s = Shard::parse(&format!(" {i} / {count} ")).map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert_eq!(s, Shard { index: i - 1, count });
            let r = s.range(total);
            prop_assert_eq!(r.start, next, "shard {} of {} starts where the last ended", i, count);
            // Balanced: every shard within one run of total / count.
            let size = r.end - r.start;
            prop_assert!(size == total / count || size == total / count + 1);
            next = r.end;
        }
        prop_assert_eq!(next, total, "the shards cover every run");
    }

    #[test]
    fn any_constraint_text_parses_to_a_comparable_bound_or_is_refused(
        input in grammar_input(CONSTRAINT_TOKENS),
    ) {
        match Constraint::parse(&input) {
            Ok(c) => {
                prop_assert!(!c.metric.is_empty());
                // A NaN bound would make every run fail the constraint, silently.
                prop_assert!(!c.value.is_nan(), "{} gave a NaN bound", input);
            }
            Err(e) => short_reason(&e)?,
        }
    }

    #[test]
    fn a_constraint_written_from_its_parts_parses_to_them(
        metric in "[a-z_][a-z0-9_]{0,15}",
        op in 0usize..4,
        (value, text) in finite_text(),
    ) {
        let (tok, want) = [("<=", Op::Le), (">=", Op::Ge), ("<", Op::Lt), (">", Op::Gt)][op];
        let c = Constraint::parse(&format!("{metric} {tok} {text}")).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(&c, &Constraint { metric, op: want, value });
        // And it holds at its bound exactly when the comparison is not strict.
        prop_assert_eq!(c.holds(value), matches!(want, Op::Le | Op::Ge));
    }
}

/// An axis and its text: `LO..HI:N` (LO ≤ HI, N ≥ 2, or N = 1 with LO = HI) or a list.
/// An axis and its text, with no value twice (a list of distinct values, a range of N ≥ 2
/// with HI above LO): a value listed twice is refused (`sdu_study::plan::first_repeat`).
fn axis_text() -> impl Strategy<Value = (Axis, String)> {
    prop_oneof![
        (finite_text(), finite_text(), 2usize..50)
            .prop_filter(
                "LO = HI with N >= 2 lists one value N times",
                |((a, _), (b, _), _)| a != b
            )
            .prop_map(|((a, ta), (b, tb), n)| {
                let ((lo, tlo), (hi, thi)) = if a <= b {
                    ((a, ta), (b, tb))
                } else {
                    ((b, tb), (a, ta))
                };
                (Axis::Range { lo, hi, n }, format!("{tlo}..{thi}:{n}"))
            }),
        finite_text()
            .prop_map(|(v, t)| (Axis::Range { lo: v, hi: v, n: 1 }, format!("{t}..{t}:1"))),
        prop::collection::vec(finite_text(), 1..5)
            .prop_filter("a value listed twice", |vs| {
                let v: Vec<f64> = vs.iter().map(|(v, _)| *v).collect();
                sdu_study::plan::first_repeat(&v).is_none()
            })
            .prop_map(|vs| {
                let text = vs
                    .iter()
                    .map(|(_, t)| t.as_str())
                    .collect::<Vec<_>>()
                    .join(", ");
                (Axis::List(vs.into_iter().map(|(v, _)| v).collect()), text)
            }),
    ]
}
