//! The derive against hand-written expectations: keys, kinds, ranges, get/set by key,
//! range checks of a whole tree, choices.

use sdu_params::{
    Choice, Item, Kind, Params, Range, Schema, SetError, Value, check_ranges, get, is_table,
    lookup, set, visit, visit_schema,
};

/// A law.
#[derive(Clone, Copy, Debug, PartialEq, Default, Choice)]
enum Law {
    /// Fixed.
    #[default]
    Passive,
    /// On-off skyhook.
    OnOffSkyhook,
    /// Renamed.
    #[choice(name = "sh-add")]
    ShAdd,
}

/// A wheel.
#[derive(Clone, Copy, Debug, PartialEq, Default, Params)]
struct Wheel {
    /// Radius.
    #[param(
        default = 0.095,
        key = "wheel_radius_m",
        unit = "m",
        range = "(0, 5]",
        source = "thesis §5"
    )]
    radius_m: f64,
    /// Edges.
    #[param(default = 24, unit = "-", range = "[1, 10000]", source = "assumed")]
    edges: u16,
}

/// Motor section with dotted keys.
#[derive(Clone, Copy, Debug, PartialEq, Default, Params)]
struct Drive {
    /// Voltage.
    #[param(
        default = 48.0,
        key = "motor.voltage_v",
        unit = "V",
        range = "(0, 1000]",
        source = "App. Q"
    )]
    motor_voltage_v: f64,
    /// Ratio.
    #[param(
        default = 20.0,
        key = "gearbox.ratio",
        unit = "-",
        range = "(0, 1e4)",
        source = "App. R"
    )]
    gearbox_ratio: f64,
}

/// The root.
#[derive(Clone, Copy, Debug, PartialEq, Default, Params)]
struct Root {
    /// Mass.
    #[param(
        default = 250.0,
        key = "unit.sprung_mass_kg",
        unit = "kg",
        range = "(0, 1e4]",
        source = "thesis Table 4.2",
        renamed_from = "old.mass_kg"
    )]
    mass_kg: f64,
    /// The wheel, in the unit table.
    #[param(group, key = "unit")]
    wheel: Wheel,
    /// Drive train.
    #[param(group)]
    drive: Drive,
    /// Law.
    #[param(choice, default = Law::OnOffSkyhook, source = "thesis §3.2.5")]
    law: Law,
    /// Fitted.
    #[param(default = true, source = "assumed")]
    fitted: bool,
    /// Not a parameter.
    #[param(skip, default = 0.0)]
    scratch: f64,
}

fn keys() -> Vec<String> {
    let mut v = Vec::new();
    visit_schema(Root::FIELDS, &mut |p, _, _| v.push(p.to_string()));
    v
}

#[test]
fn keys_follow_the_declarations() {
    assert_eq!(
        keys(),
        [
            "unit.sprung_mass_kg",
            "unit.wheel_radius_m",
            "unit.edges",
            "drive.motor.voltage_v",
            "drive.gearbox.ratio",
            "law",
            "fitted"
        ]
    );
    let (path, field, leaf) = lookup(Root::FIELDS, "drive.gearbox.ratio").expect("declared");
    assert!(path.is("drive.gearbox.ratio"));
    assert_eq!(field.name, "gearbox_ratio");
    assert_eq!(field.doc, "Ratio.");
    assert_eq!(leaf.unit, "-");
    assert_eq!(leaf.source, "App. R");
    assert_eq!(
        leaf.range,
        Range {
            min: 0.0,
            min_exclusive: true,
            max: 1e4,
            max_exclusive: true
        }
    );
    assert_eq!(leaf.range.to_string(), "0 < value < 10000");
    let (_, f, l) = lookup(Root::FIELDS, "unit.sprung_mass_kg").expect("declared");
    assert_eq!(f.renamed_from, ["old.mass_kg"]);
    assert_eq!(l.range.to_string(), "0 < value <= 10000");
    for missing in [
        "unit",
        "drive.motor",
        "unit.scratch",
        "law.",
        "drive.gearbox.ratio.",
        "unit.",
        "scratch",
        "law.x",
        "",
        ".",
    ] {
        assert!(lookup(Root::FIELDS, missing).is_none(), "{missing}");
    }
    assert!(is_table(Root::FIELDS, "drive"));
    assert!(is_table(Root::FIELDS, "drive.motor"));
    assert!(is_table(Root::FIELDS, "unit"));
    assert!(!is_table(Root::FIELDS, "drive.motor.voltage_v"));
    assert!(!is_table(Root::FIELDS, "driv"));
    assert!(matches!(Root::FIELDS[1].item, Item::Group(_)));
}

#[test]
fn kinds_come_from_the_types() {
    let kind = |k: &str| lookup(Root::FIELDS, k).map(|(_, _, l)| l.kind);
    assert_eq!(kind("unit.wheel_radius_m"), Some(Kind::Real));
    assert_eq!(kind("unit.edges"), Some(Kind::Integer));
    assert_eq!(kind("fitted"), Some(Kind::Boolean));
    assert_eq!(
        kind("law"),
        Some(Kind::Choice(&["passive", "on-off-skyhook", "sh-add"]))
    );
    let (_, _, l) = lookup(Root::FIELDS, "law").expect("law");
    assert_eq!(
        l.allowed().to_string(),
        "one of passive, on-off-skyhook, sh-add"
    );
    assert_eq!(l.unit, "-");
    assert_eq!(Law::DOCS[1], "On-off skyhook.");
    assert_eq!(Law::ShAdd.name(), "sh-add");
    assert_eq!(Law::from_index(1), Some(Law::OnOffSkyhook));
    assert_eq!(Law::from_index(3), None);
}

#[test]
fn set_and_get_by_key_are_checked_against_the_declaration() {
    let mut r = Root::default();
    set(&mut r, "unit.sprung_mass_kg", Value::Real(250.0)).expect("in range");
    set(&mut r, "unit.wheel_radius_m", Value::Real(0.095)).expect("in range");
    set(&mut r, "unit.edges", Value::Integer(24)).expect("in range");
    set(&mut r, "drive.gearbox.ratio", Value::Real(20.0)).expect("in range");
    set(&mut r, "law", Value::Choice(2)).expect("a name");
    set(&mut r, "fitted", Value::Boolean(true)).expect("bool");
    assert_eq!(r.mass_kg, 250.0);
    assert_eq!(r.wheel.radius_m, 0.095);
    assert_eq!(r.wheel.edges, 24);
    assert_eq!(r.drive.gearbox_ratio, 20.0);
    assert_eq!(r.law, Law::ShAdd);
    assert!(r.fitted);
    assert_eq!(get(&r, "unit.edges"), Some(Value::Integer(24)));
    assert_eq!(get(&r, "law"), Some(Value::Choice(2)));
    assert_eq!(get(&r, "drive.motor"), None);

    let before = r;
    let out = |e: Result<(), SetError>| matches!(e, Err(SetError::OutOfRange { .. }));
    assert!(out(set(&mut r, "drive.gearbox.ratio", Value::Real(1e4))));
    assert!(out(set(&mut r, "unit.sprung_mass_kg", Value::Real(0.0))));
    assert!(out(set(&mut r, "unit.edges", Value::Integer(0))));
    assert!(out(set(&mut r, "law", Value::Choice(3))));
    assert!(matches!(
        set(&mut r, "unit.wheel_radius_m", Value::Real(f64::NAN)),
        Err(SetError::NotFinite { .. })
    ));
    assert!(matches!(
        set(&mut r, "unit.edges", Value::Real(3.0)),
        Err(SetError::WrongKind { .. })
    ));
    assert_eq!(
        set(&mut r, "unit.scratch", Value::Real(1.0)),
        Err(SetError::UnknownKey)
    );
    assert_eq!(r, before, "a refused value leaves the tree unchanged");
}

#[test]
fn a_tree_built_in_code_is_held_to_the_same_ranges() {
    let mut r = Root {
        mass_kg: 250.0,
        wheel: Wheel {
            radius_m: 0.095,
            edges: 24,
        },
        drive: Drive {
            motor_voltage_v: 48.0,
            gearbox_ratio: 20.0,
        },
        law: Law::Passive,
        fitted: false,
        scratch: f64::NAN,
    };
    assert_eq!(check_ranges(&r), Ok(()), "skipped fields are not checked");
    r.drive.motor_voltage_v = 2000.0;
    r.wheel.edges = 0;
    let e = check_ranges(&r).expect_err("two values out of range");
    assert!(e.key.is("unit.edges"), "the first in declaration order");
    assert_eq!(
        e.to_string(),
        "`unit.edges` = 0 [-] is out of range; allowed: 1 <= value <= 10000"
    );
    let mut n = 0;
    visit(&r, &mut |_, _, _, _| n += 1);
    assert_eq!(n, 7);
    assert_eq!(r.fields().len(), 5, "skip leaves no field");
}

/// A whole number held as f64.
#[derive(Clone, Copy, Debug, PartialEq, Default, Params)]
struct Steps {
    /// Steps per revolution.
    #[param(
        integer,
        default = 200.0,
        unit = "-",
        range = "[1, 1000]",
        source = "assumed"
    )]
    steps_per_rev: f64,
}

#[test]
fn a_fraction_in_an_integer_field_built_in_code_is_refused() {
    assert!(
        check_ranges(&Steps {
            steps_per_rev: 200.0
        })
        .is_ok()
    );
    assert!(
        check_ranges(&Steps {
            steps_per_rev: 200.5
        })
        .is_err()
    );
    assert!(
        check_ranges(&Steps {
            steps_per_rev: 1000.7
        })
        .is_err()
    );
}

/// The generated thesis constant holds every declared default, groups included, and is a
/// constant (usable in `const` items, as on the controller's target).
#[test]
fn the_thesis_constant_holds_the_declared_defaults() {
    const R: Root = Root::THESIS;
    assert_eq!(R.mass_kg, 250.0);
    assert_eq!(R.wheel, Wheel::THESIS);
    assert_eq!(R.wheel.radius_m, 0.095);
    assert_eq!(R.wheel.edges, 24);
    assert_eq!(R.drive.motor_voltage_v, 48.0);
    assert_eq!(R.drive.gearbox_ratio, 20.0);
    assert_eq!(R.law, Law::OnOffSkyhook);
    const { assert!(R.fitted) };
    assert_eq!(R.scratch, 0.0);
    assert_eq!(check_ranges(&R), Ok(()));
    assert_eq!(Steps::THESIS.steps_per_rev, 200.0);
}

/// Two tables of one struct: the defaults are given where it is used.
#[derive(Clone, Copy, Debug, PartialEq, Default, Params)]
#[param(defaults_per_use)]
struct Bearing {
    /// Rating.
    #[param(unit = "N", range = "(0, 1e8]", source = "assumed")]
    rating_n: f64,
}

/// The two bearings.
#[derive(Clone, Copy, Debug, PartialEq, Default, Params)]
struct Bearings {
    /// Bearing A.
    #[param(group, default = Bearing { rating_n: 12700.0 })]
    a: Bearing,
    /// Bearing B.
    #[param(group, default = Bearing { rating_n: 14000.0 })]
    b: Bearing,
}

#[test]
fn a_struct_used_twice_takes_its_defaults_per_use() {
    assert_eq!(Bearings::THESIS.a.rating_n, 12700.0);
    assert_eq!(Bearings::THESIS.b.rating_n, 14000.0);
}

#[test]
fn typed_keys_name_the_full_paths_and_declarations() {
    // Rust field names lead to the full keys; a group mounted with `key = "unit"` or a
    // dotted key composes like the schema walk.
    const RATIO: sdu_params::Key = Root::KEYS.drive.gearbox_ratio;
    assert_eq!(RATIO.to_string(), "drive.gearbox.ratio");
    assert!(RATIO.is("drive.gearbox.ratio"));
    assert_eq!(RATIO.range().to_string(), "0 < value < 10000");
    assert_eq!(RATIO.unit(), "-");
    assert_eq!(RATIO.field().name, "gearbox_ratio");
    assert_eq!(Root::KEYS.mass_kg.to_string(), "unit.sprung_mass_kg");
    assert_eq!(Root::KEYS.wheel.radius_m.to_string(), "unit.wheel_radius_m");
    assert_eq!(Root::KEYS.wheel.edges.leaf().kind, Kind::Integer);
    assert_eq!(Root::KEYS.law.to_string(), "law");
    assert_eq!(Root::KEYS.fitted.leaf().kind, Kind::Boolean);
    // A group's own KEYS are rooted at the group.
    assert_eq!(Drive::KEYS.gearbox_ratio.to_string(), "gearbox.ratio");
    // Every key of the tree is reachable (the order of the schema walk).
    let k = Root::KEYS;
    let typed = [
        k.mass_kg,
        k.wheel.radius_m,
        k.wheel.edges,
        k.drive.motor_voltage_v,
        k.drive.gearbox_ratio,
        k.law,
        k.fitted,
    ];
    let names: Vec<String> = typed.iter().map(|k| k.to_string()).collect();
    assert_eq!(names, keys());
    for t in typed {
        let (_, _, leaf) = lookup(Root::FIELDS, &t.to_string()).expect("declared");
        assert_eq!(*leaf, *t.leaf());
    }
}
