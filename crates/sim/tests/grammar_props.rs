//! Property tests of the twin's grammars: `--road` ([`RoadSpec`] and its build against the
//! configured unit), `--actuate`, `--load` and the schedule check. Bad input never panics,
//! an error names a column inside the string and stays short, and text written from a valid
//! structure parses back to it.

mod common;

use common::thesis_unit;
use proptest::prelude::*;
use sdu_model::UnitParams;
use sdu_model::floor::FloorProfile;
use sdu_sim::RoadSpec;
use sdu_sim::actuation::{
    ActuatorAction, ActuatorCommand, LoadChange, LoadStep, ScriptError, check_schedule,
    parse_actuation, parse_load,
};
use sdu_sim::iso8608::RoughnessClass;
use sdu_sim::road::{Road, RoadError};
use sdu_testkit::strings::{finite_text, grammar_input};
use std::sync::OnceLock;

/// A bound on an error message (SPEC: bad input is answered with a short message naming
/// the place; a 50 MB argument must not come back whole). 400 characters hold the longest
/// message with its 80-character excerpt and the list of what is allowed (assumed).
const MAX_MESSAGE_CHARS: usize = 400;

const ROAD_TOKENS: &[&str] = &[
    "bump", "step", "ramp", "sine", "iso8608", "flat", "BUMP", "Iso8608", "a", "B", "h", "I",
    "0.01", "0.02", "0.5", "1e-3", "din18202", "factory", "3", "5",
];
const ACTUATE_TOKENS: &[&str] = &[
    "fill",
    "vent",
    "plunger",
    "stepper",
    "on",
    "off",
    "fill=on",
    "vent=off",
    "plunger=150",
    "0.5s:",
    "250ms:",
    "s:",
    "ms:",
];
const LOAD_TOKENS: &[&str] = &[
    "+", "-", "=", "kg", "1s:", "250ms:", "+100kg", "=250kg", "-20kg",
];

fn unit() -> &'static UnitParams {
    static UNIT: OnceLock<UnitParams> = OnceLock::new();
    UNIT.get_or_init(thesis_unit)
}

/// The declared range of a configuration key of the unit, e.g. `road.bump.height_m`.
fn range_of(key: &str) -> sdu_params::Range {
    use sdu_params::Schema;
    sdu_params::lookup(UnitParams::FIELDS, key)
        .unwrap_or_else(|| panic!("`{key}` is declared"))
        .2
        .range
}

/// A value strictly inside a declared range (the ends may be exclusive), written as text.
fn inside(r: sdu_params::Range) -> impl Strategy<Value = f64> {
    (0.001f64..0.999).prop_map(move |u| r.min + (r.max - r.min) * u)
}

fn check_script_error(e: &ScriptError, input: &str) -> Result<(), TestCaseError> {
    let chars = input.chars().count();
    prop_assert!(
        (1..=chars + 1).contains(&e.column),
        "column {} outside 1..={} of the input",
        e.column,
        chars + 1
    );
    let shown = e.to_string();
    prop_assert!(
        shown.chars().count() <= MAX_MESSAGE_CHARS,
        "message of {} characters: {}",
        shown.chars().count(),
        shown
    );
    // The caret stands under a character of the excerpt (or one past its end).
    let caret = e.caret.chars().count();
    prop_assert!(
        caret >= 1 && caret <= e.excerpt.chars().count() + 1,
        "{}",
        shown
    );
    Ok(())
}

proptest! {
    // 256 cases each (proptest's default; PROPTEST_CASES=N runs N).
    #[test]
    fn any_road_text_parses_or_is_refused_and_a_parsed_one_builds_or_is_refused(
        input in grammar_input(ROAD_TOKENS),
        speed_m_s in prop_oneof![Just(0.0), Just(1.0), Just(-1.0), Just(1e308), 0.0f64..5.0],
    ) {
        match input.parse::<RoadSpec>() {
            Ok(spec) => {
                // A parsed spec either builds or names what is wrong; both give a label.
                match spec.build(unit(), speed_m_s) {
                    Ok(road) => {
                        // The floor under the wheel is a number everywhere it is asked.
                        for t_s in [0.0, 0.01, 0.5] {
                            let w = road.at_time(t_s, speed_m_s.clamp(0.0, 5.0));
                            prop_assert!(w.z_m.is_finite(), "{input}: z {}", w.z_m);
                        }
                    }
                    Err(e) => prop_assert!(e.detail().chars().count() <= MAX_MESSAGE_CHARS, "{e}"),
                }
                prop_assert!(!spec.label(unit()).is_empty());
            }
            Err(e) => {
                let detail = e.detail();
                prop_assert!(
                    detail.chars().count() <= MAX_MESSAGE_CHARS,
                    "detail of {} characters: {}", detail.chars().count(), detail
                );
                prop_assert!(detail.contains("allowed:"), "{detail}");
            }
        }
    }

    #[test]
    fn a_road_written_from_its_parts_parses_to_those_parts(
        kind in 0usize..4,
        upper in any::<bool>(),
        numbers in prop::collection::vec(finite_text(), 0..=2),
        pad in "[ \t]{0,2}",
    ) {
        let name = ["bump", "step", "ramp", "sine"][kind];
        let name = if upper { name.to_uppercase() } else { name.to_string() };
        let mut text = format!("{pad}{name}");
        for (_, s) in &numbers {
            text.push(':');
            text.push_str(s);
        }
        text.push_str(&pad);
        let a = numbers.first().map(|n| n.0);
        let b = numbers.get(1).map(|n| n.0);
        let want = [RoadSpec::Bump(a, b), RoadSpec::Step(a, b), RoadSpec::Ramp(a, b), RoadSpec::Sine(a, b)];
        prop_assert_eq!(text.parse::<RoadSpec>(), Ok(want[kind].clone()), "{}", text);
    }

    #[test]
    fn an_iso8608_road_parses_to_its_class_and_seed(
        class in 0usize..8,
        lower in any::<bool>(),
        seed in prop::option::of(any::<u64>()),
    ) {
        let letter = (b'A' + class as u8) as char;
        let letter = if lower { letter.to_ascii_lowercase() } else { letter };
        let text = match seed {
            Some(s) => format!("iso8608:{letter}:{s}"),
            None => format!("iso8608:{letter}"),
        };
        prop_assert_eq!(
            text.parse::<RoadSpec>(),
            Ok(RoadSpec::Iso8608(RoughnessClass::ALL[class], seed.unwrap_or(1)))
        );
    }

    #[test]
    fn a_bump_inside_the_declared_ranges_builds_with_those_numbers_and_outside_is_refused(
        height_m in inside(range_of("road.bump.height_m")),
        length_m in inside(range_of("road.bump.length_m")),
        too_far in prop_oneof![Just(-1.0), 1.5f64..1e6],
    ) {
        let spec: RoadSpec = format!("bump:{height_m}:{length_m}").parse().expect("grammar");
        let road = spec.build(unit(), 1.0).expect("inside the ranges");
        match road {
            Road::Analytic(FloorProfile::Bump { height_m: h, length_m: l, .. }) => {
                prop_assert_eq!((h, l), (height_m, length_m));
            }
            other => prop_assert!(false, "not a bump: {other:?}"),
        }
        // Past either end of the height's range (scaled by the range's width).
        let r = range_of("road.bump.height_m");
        let out = if too_far < 0.0 { r.min - (r.max - r.min) } else { r.max + (r.max - r.min) * too_far };
        let e = RoadSpec::Bump(Some(out), None).build(unit(), 1.0).expect_err("outside");
        prop_assert!(matches!(e, RoadError::Invalid(_)), "{e:?}");
        prop_assert!(e.to_string().contains("road.bump.height_m"), "{e}");
    }

    #[test]
    fn any_actuation_text_parses_or_names_a_column_inside_it(
        input in grammar_input(ACTUATE_TOKENS),
        travel_steps in prop_oneof![Just(0i64), Just(250), Just(-1), Just(i64::MAX), Just(i64::MIN)],
    ) {
        match parse_actuation(&input, travel_steps) {
            Ok(cmds) => {
                prop_assert!(cmds.windows(2).all(|w| w[0].t_s <= w[1].t_s), "sorted");
                for c in &cmds {
                    prop_assert!(c.t_s.is_finite() && c.t_s >= 0.0, "{input}: {c:?}");
                    if let ActuatorAction::Plunger(n) = c.action {
                        prop_assert!((0..=travel_steps).contains(&n));
                    }
                }
                // The schedule check answers (it never panics) for any run length.
                for duration_s in [0.0, 1.0, f64::MAX] {
                    let _ = check_schedule(&cmds, &[], 250.0, mass_leaf(), duration_s);
                }
            }
            Err(e) => check_script_error(&e, &input)?,
        }
    }

    #[test]
    fn any_load_text_parses_or_names_a_column_inside_it(input in grammar_input(LOAD_TOKENS)) {
        match parse_load(&input) {
            Ok(steps) => {
                prop_assert!(steps.windows(2).all(|w| w[0].t_s <= w[1].t_s), "sorted");
                for s in &steps {
                    prop_assert!(s.t_s.is_finite() && s.t_s >= 0.0);
                    let m = match s.change { LoadChange::Add(m) | LoadChange::Set(m) => m };
                    prop_assert!(m.is_finite());
                }
                // A schedule of any masses either holds or names the load step.
                for base_mass_kg in [250.0, 0.0, f64::MAX] {
                    if let Err(e) = check_schedule(&[], &steps, base_mass_kg, mass_leaf(), 1e9) {
                        prop_assert!(e.to_string().chars().count() <= MAX_MESSAGE_CHARS, "{e}");
                    }
                }
            }
            Err(e) => check_script_error(&e, &input)?,
        }
    }

    #[test]
    fn an_actuation_script_written_from_commands_parses_back_to_them(
        items in prop::collection::vec(
            (time_text(), prop::collection::vec(action(250), 1..4)),
            0..6,
        ),
        sep in prop_oneof![Just(";"), Just("; "), Just(" ;\t")],
    ) {
        let text = items
            .iter()
            .map(|((_, t), acts)| {
                let acts: Vec<&str> = acts.iter().map(|a| a.1.as_str()).collect();
                format!("{t}:{}", acts.join(", "))
            })
            .collect::<Vec<_>>()
            .join(sep);
        let mut want: Vec<ActuatorCommand> = items
            .iter()
            .flat_map(|((t_s, _), acts)| {
                acts.iter().map(|(action, _)| ActuatorCommand { t_s: *t_s, action: *action })
            })
            .collect();
        // Sorted by time, stable (ties keep the written order).
        want.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
        prop_assert_eq!(parse_actuation(&text, 250), Ok(want), "{}", text);
    }

    #[test]
    fn a_load_script_written_from_steps_parses_back_to_them(
        items in prop::collection::vec(
            (time_text(), 0usize..3, 0u32..100_000, 0u32..1000),
            0..6,
        ),
    ) {
        let mut want = Vec::new();
        let mut parts = Vec::new();
        for ((t_s, t), sign, whole, frac) in &items {
            let text = format!("{whole}.{frac:03}");
            let v: f64 = text.parse().expect("decimal");
            let (c, change) = match sign {
                0 => ('+', LoadChange::Add(v)),
                1 => ('-', LoadChange::Add(-v)),
                _ => ('=', LoadChange::Set(v)),
            };
            parts.push(format!("{t}:{c}{text}kg"));
            want.push(LoadStep { t_s: *t_s, change });
        }
        want.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
        let text = parts.join("; ");
        prop_assert_eq!(parse_load(&text), Ok(want), "{}", text);
    }
}

/// A `TIME` as written and its value in seconds (the parser's own scale: `ms` is × 1e-3).
fn time_text() -> impl Strategy<Value = (f64, String)> {
    prop_oneof![
        (0u32..100_000).prop_map(|n| (f64::from(n), format!("{n}s"))),
        (0u32..100_000).prop_map(|n| (f64::from(n) * 1e-3, format!("{n}ms"))),
        (0.0f64..1e4).prop_map(|v| (v, format!("{v}s"))),
        (0.0f64..1e4).prop_map(|v| (v * 1e-3, format!("{v:e}ms"))),
    ]
}

/// One actuator action and its text, plunger targets within `0..=travel_steps`.
fn action(travel_steps: i64) -> impl Strategy<Value = (ActuatorAction, String)> {
    let on_off = |b: bool| if b { "on" } else { "off" };
    prop_oneof![
        any::<bool>().prop_map(move |b| (ActuatorAction::Fill(b), format!("fill={}", on_off(b)))),
        any::<bool>().prop_map(move |b| (ActuatorAction::Vent(b), format!("vent = {}", on_off(b)))),
        any::<bool>()
            .prop_map(move |b| (ActuatorAction::Stepper(b), format!("stepper={}", on_off(b)))),
        (0..=travel_steps).prop_map(|n| (ActuatorAction::Plunger(n), format!("plunger={n}"))),
    ]
}

fn mass_leaf() -> &'static sdu_params::Leaf {
    UnitParams::KEYS.sprung_mass_kg.leaf()
}

/// Regression (found by the properties above): a long bad token was quoted whole in the
/// message (a 2 000-character road kind gave a 2 133-character message; a load step's
/// missing `kg` quoted the whole rest of a 20 kB script).
#[test]
fn a_long_bad_token_is_cut_in_the_message() {
    let long = "x".repeat(5_000);
    let pad = "1s:fill=on;".repeat(500);
    let cases: Vec<(String, ScriptError)> = vec![
        {
            let s = format!("{pad}1s:{long}=on;{pad}");
            let e = parse_actuation(&s, 250).expect_err("unknown actuator");
            (s, e)
        },
        {
            let s = format!("{pad}{long}s:fill=on");
            let e = parse_actuation(&s, 250).expect_err("bad time");
            (s, e)
        },
        {
            let s = format!("{pad}1s:plunger={long}");
            let e = parse_actuation(&s, 250).expect_err("bad steps");
            (s, e)
        },
        {
            let s = format!("1s:+{long}");
            let e = parse_load(&s).expect_err("no kg");
            (s, e)
        },
        {
            let s = format!("1s:+{long}kg");
            let e = parse_load(&s).expect_err("not a mass");
            (s, e)
        },
    ];
    for (s, e) in cases {
        let shown = e.to_string();
        assert!(shown.chars().count() <= MAX_MESSAGE_CHARS, "{shown}");
        // The cut token says how long it was.
        assert!(shown.contains("characters)"), "{shown}");
        assert!((1..=s.chars().count() + 1).contains(&e.column));
    }
    let e = format!("{long}:1")
        .parse::<RoadSpec>()
        .expect_err("unknown kind");
    assert!(e.detail().chars().count() <= MAX_MESSAGE_CHARS, "{e}");
    assert!(e.detail().contains("(5000 characters)"), "{e}");
    let e = format!("bump:{long}")
        .parse::<RoadSpec>()
        .expect_err("not a number");
    assert!(e.detail().chars().count() <= MAX_MESSAGE_CHARS, "{e}");
}
