//! Bad bench data and bad fit requests: typed errors naming the line and column, no panic.

use sdu_config::Config;
use sdu_identify::data::{BenchData, ColumnMap, DataError, MIN_SAMPLES};
use sdu_identify::{FitError, FitSpec, fit};
use sdu_sim::{Concept, Form};

/// A valid record of `n` rows (header on line 1, row k on line k + 2).
fn rows(n: usize) -> Vec<String> {
    let mut v = vec!["time_s,stroke_m,force_n,gas_pressure_gauge_pa".to_string()];
    for i in 0..n {
        let t = i as f64 * 1e-3;
        v.push(format!("{t},{},{},{}", 1e-3 * t.sin(), 10.0 * t, 3e5 + t));
    }
    v
}

fn parse(lines: &[String], map: &[&str]) -> Result<BenchData, DataError> {
    BenchData::parse_csv("bench.csv", &lines.join("\n"), &ColumnMap::parse(map)?)
}

#[test]
fn a_good_record_reads_and_round_trips() {
    let d = parse(&rows(30), &[]).expect("valid");
    assert_eq!(d.len(), 30);
    let again =
        BenchData::parse_csv("again.csv", &d.to_csv(), &ColumnMap::default()).expect("round trip");
    assert_eq!(again, d);
}

#[test]
fn errors_name_the_line_and_column() {
    let mut r = rows(30);
    r[5] = "0.004,abc,1,2".into(); // line 6
    let e = parse(&r, &[]).expect_err("non-numeric");
    assert!(
        matches!(&e, DataError::NotNumeric { line: 6, column, .. } if column == "stroke_m"),
        "{e}"
    );
    assert!(e.to_string().contains("bench.csv:6") && e.to_string().contains("stroke_m"));

    let mut r = rows(30);
    r[7] = "0.006,0,NaN,2".into(); // line 8
    let e = parse(&r, &[]).expect_err("NaN");
    assert!(
        matches!(&e, DataError::NotFinite { line: 8, column, .. } if column == "force_n"),
        "{e}"
    );

    let mut r = rows(30);
    r[9] = "0.006,0,inf,2".into();
    assert!(matches!(
        parse(&r, &[]),
        Err(DataError::NotFinite { line: 10, .. })
    ));

    let mut r = rows(30);
    r[10] = "0.0005,0,1,2".into(); // line 11, before line 10's 0.008
    let e = parse(&r, &[]).expect_err("time");
    assert!(
        matches!(&e, DataError::NonMonotonicTime { line: 11, column, .. } if column == "time_s"),
        "{e}"
    );

    let mut r = rows(30);
    r[12] = "0.011,0,1".into(); // line 13: a cell short
    assert!(matches!(
        parse(&r, &[]),
        Err(DataError::Malformed { line: 13, .. })
    ));

    let mut r = rows(30);
    r[0] = "time_s,stroke_m,F_meas,gas_pressure_gauge_pa".into();
    let e = parse(&r, &[]).expect_err("missing");
    assert!(
        matches!(&e, DataError::MissingColumn { line: 1, column, .. } if column == "force_n"),
        "{e}"
    );
    // ... and mapped, it reads.
    parse(&r, &["force_n=F_meas"]).expect("mapped");
    let e = parse(&r, &["force_n=F_other"]).expect_err("mapped to a missing column");
    assert!(
        e.to_string().contains("F_other") && e.to_string().contains("for force_n"),
        "{e}"
    );
    assert!(matches!(
        parse(&r, &["forse_n=F_meas"]),
        Err(DataError::BadMapping { .. })
    ));

    let e = parse(&rows(MIN_SAMPLES - 1), &[]).expect_err("too few");
    assert!(
        matches!(e, DataError::TooFewSamples { samples, min, .. } if samples == MIN_SAMPLES - 1 && min == MIN_SAMPLES)
    );
    assert!(matches!(
        parse(&[], &[]),
        Err(DataError::Empty { .. }) | Err(DataError::TooFewSamples { .. })
    ));
}

fn spec(keys: &[&str]) -> FitSpec {
    FitSpec {
        concept: Concept::Oleo,
        form: Form::Physical,
        keys: keys.iter().map(|k| k.to_string()).collect(),
        window: sdu_identify::fit::DEFAULT_WINDOW,
    }
}

#[test]
fn fit_keys_that_cannot_apply_are_refused_with_the_reason() {
    let cfg = Config::thesis_default().expect("default");
    let d = parse(&rows(100), &[]).expect("valid");
    let err = |keys: &[&str]| fit(&cfg, &d, &spec(keys)).expect_err("refused");
    assert!(matches!(err(&[]), FitError::NoKeys));
    match err(&["strut.oleo.discharge_coeficient"]) {
        FitError::UnknownKey { suggestion, .. } => {
            assert_eq!(
                suggestion.as_deref(),
                Some("strut.oleo.discharge_coefficient")
            );
        }
        e => panic!("{e}"),
    }
    assert!(matches!(
        err(&["strut.coilover.stiffness_n_per_m"]),
        FitError::OtherConcept { .. }
    ));
    assert!(matches!(
        err(&["unit.sprung_mass_kg"]),
        FitError::OtherConcept { .. }
    ));
    assert!(matches!(
        err(&["strut.oleo.thesis_fit_samples"]),
        FitError::NotReal { .. }
    ));
    assert!(matches!(
        err(&["strut.oleo.seal_friction_n", "strut.oleo.seal_friction_n"]),
        FitError::Duplicate { .. }
    ));
    let mut s = spec(&["strut.oleo.seal_friction_n"]);
    s.window = 20;
    assert!(matches!(
        fit(&cfg, &d, &s),
        Err(FitError::Window { window: 20 })
    ));
    let short = parse(&rows(MIN_SAMPLES), &[]).expect("valid");
    assert!(matches!(
        fit(&cfg, &short, &spec(&["strut.oleo.seal_friction_n"])),
        Err(FitError::TooFewSamples { .. })
    ));
}

#[test]
fn a_name_twice_in_the_header_or_one_column_for_two_signals_is_refused() {
    // The probe's cases: `force_n` twice (the first one wins, silently), and two canonical
    // columns mapped onto one header.
    let mut r = rows(30);
    r[0] = "time_s,stroke_m,force_n,force_n".into();
    let e = parse(&r, &[]).expect_err("duplicate");
    assert!(
        matches!(&e, DataError::DuplicateColumn { line: 1, column, .. } if column == "force_n"),
        "{e}"
    );
    assert!(e.to_string().contains("bench.csv:1"), "{e}");
    let e = ColumnMap::parse(&["force_n=F", "stroke_m=F"]).expect_err("one column, two signals");
    assert!(
        e.to_string().contains("already the column of `force_n`"),
        "{e}"
    );
    // One mapping per signal onto distinct columns is still fine.
    assert!(ColumnMap::parse(&["force_n=F", "stroke_m=S"]).is_ok());
}
