//! The search on closed-form problems.

use super::*;
use crate::ColumnKind;

fn bounds(key: &str, lo: f64, hi: f64) -> Bounds {
    Bounds {
        key: key.into(),
        lo,
        hi,
    }
}

fn minimise(metric: &str) -> Objective {
    Objective {
        metric: metric.into(),
        maximize: false,
    }
}

/// min (x-2)^2 + (y-1)^2 subject to x + y <= 2: the constraint is active at the optimum
/// (1.5, 0.5), value 0.5.
fn quadratic() -> Problem {
    Problem {
        continuous: vec![bounds("x", -5.0, 5.0), bounds("y", -5.0, 5.0)],
        choices: vec![],
        metrics: vec!["f".into(), "g".into()],
        objective: minimise("f"),
        constraints: vec![Constraint::parse("g<=2").expect("constraint")],
    }
}

fn quadratic_eval(_: &[usize], p: &[f64], put: &mut dyn FnMut(&str, f64)) -> Result<(), String> {
    put("f", (p[0] - 2.0).powi(2) + (p[1] - 1.0).powi(2));
    put("g", p[0] + p[1]);
    put("dropped", 1.0);
    Ok(())
}

fn settings(seed: u64, max_evals: usize) -> Settings {
    Settings {
        seed,
        max_evals,
        ..Settings::default()
    }
}

#[test]
fn a_quadratic_with_its_constraint_active_is_solved_on_the_constraint() {
    // Tolerance: within 1e-3 of (1.5, 0.5) and 1e-5 of the value, feasible, for every seed.
    for seed in 0..5 {
        let out = optimise(&quadratic(), &settings(seed, 1500), quadratic_eval).expect("runs");
        let best = out.best.expect("a best run");
        let e = &out.evaluations[best.index];
        assert!(best.feasible, "seed {seed}: {e:?}");
        assert!(e.params[0] + e.params[1] <= 2.0);
        assert!((e.params[0] - 1.5).abs() < 1e-3, "seed {seed}: {e:?}");
        assert!((e.params[1] - 0.5).abs() < 1e-3, "seed {seed}: {e:?}");
        assert!((best.objective - 0.5).abs() < 1e-5, "seed {seed}: {best:?}");
        assert!(
            out.evaluations.len() <= 1500 + 10,
            "{}",
            out.evaluations.len()
        );
        // Run indices are the evaluation order; every row is in the box.
        for (i, e) in out.evaluations.iter().enumerate() {
            assert_eq!(e.run, i as u64);
            assert!(e.params.iter().all(|v| (-5.0..=5.0).contains(v)));
            assert_eq!(e.status, "ok");
        }
    }
}

#[test]
fn a_choice_key_with_a_known_best_value_is_found() {
    // f = (x - 1)^2 + offset(shape): b is best (offset 0.25), at x = 1.
    let offsets = [1.0, 0.25, 2.0];
    let p = Problem {
        continuous: vec![bounds("x", -3.0, 3.0)],
        choices: vec![Category {
            name: "shape".into(),
            values: vec!["a".into(), "b".into(), "c".into()],
        }],
        metrics: vec!["f".into()],
        objective: minimise("f"),
        constraints: vec![],
    };
    let out = optimise(&p, &settings(7, 900), |c, x, put| {
        put("f", (x[0] - 1.0).powi(2) + offsets[c[0]]);
        Ok(())
    })
    .expect("runs");
    let best = out.best.expect("best");
    let e = &out.evaluations[best.index];
    assert_eq!(out.categories(e), vec!["b"]);
    assert!((e.params[0] - 1.0).abs() < 1e-3, "{e:?}");
    assert!((best.objective - 0.25).abs() < 1e-6, "{best:?}");
    // Every choice was searched, in order.
    for k in 0..3 {
        assert!(out.evaluations.iter().any(|e| e.choices == [k]));
    }
    assert!(
        out.evaluations
            .windows(2)
            .all(|w| w[0].choices <= w[1].choices)
    );
    // The best-runs table agrees.
    let top = out.top(&p, 3).expect("top");
    assert_eq!(top.items()[0].run, e.run);
}

#[test]
fn a_choice_alone_is_enumerated() {
    let p = Problem {
        continuous: vec![],
        choices: vec![Category {
            name: "law".into(),
            values: vec!["skyhook".into(), "groundhook".into()],
        }],
        metrics: vec!["m".into()],
        objective: Objective {
            metric: "m".into(),
            maximize: true,
        },
        constraints: vec![],
    };
    let out = optimise(&p, &settings(0, 10), |c, _, put| {
        put("m", c[0] as f64);
        Ok(())
    })
    .expect("runs");
    assert_eq!(out.evaluations.len(), 2);
    let best = out.best.expect("best");
    assert_eq!(
        out.categories(&out.evaluations[best.index]),
        vec!["groundhook"]
    );
}

#[test]
fn a_seed_gives_the_same_search() {
    let a = optimise(&quadratic(), &settings(42, 400), quadratic_eval).expect("a");
    let b = optimise(&quadratic(), &settings(42, 400), quadratic_eval).expect("b");
    assert_eq!(a, b);
    // Bit for bit (PartialEq on f64 would let -0 and 0 pass).
    for (x, y) in a.evaluations.iter().zip(&b.evaluations) {
        let bits = |v: &[f64]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&x.params), bits(&y.params));
    }
    let c = optimise(&quadratic(), &settings(43, 400), quadratic_eval).expect("c");
    assert_ne!(a.evaluations, c.evaluations, "another seed, another search");
}

#[test]
fn failed_runs_are_rows_with_their_error_and_rank_last() {
    let out = optimise(&quadratic(), &settings(1, 600), |c, p, put| {
        if p[0] > 1.7 {
            return Err(format!("no run at x = {}", p[0]));
        }
        quadratic_eval(c, p, put)
    })
    .expect("runs");
    let failed: Vec<&Evaluation> = out
        .evaluations
        .iter()
        .filter(|e| e.status != "ok")
        .collect();
    assert!(!failed.is_empty());
    assert!(failed.iter().all(|e| e.metrics.iter().all(|m| m.is_nan())));
    let best = out.best.expect("best");
    assert!(
        best.feasible && (best.objective - 0.5).abs() < 1e-5,
        "{best:?}"
    );
}

#[test]
fn no_feasible_run_gives_the_least_infeasible() {
    let mut p = quadratic();
    p.constraints = vec![Constraint::parse("g>=20").expect("c")];
    let out = optimise(&p, &settings(3, 400), quadratic_eval).expect("runs");
    let best = out.best.expect("best");
    assert!(!best.feasible);
    // The least violation is at the box's corner (5, 5): g = 10.
    let e = &out.evaluations[best.index];
    assert!(e.params[0] + e.params[1] > 9.9, "{e:?}");
}

#[test]
fn unknown_metrics_and_bad_boxes_are_refused() {
    let mut p = quadratic();
    p.objective = minimise("h");
    let e = optimise(&p, &settings(0, 10), quadratic_eval).expect_err("unknown");
    assert!(e.to_string().contains("`h`"), "{e}");
    let mut p = quadratic();
    p.continuous[0].hi = -6.0;
    assert!(optimise(&p, &settings(0, 10), quadratic_eval).is_err());
}

#[test]
fn the_evaluations_are_written_as_a_sweep_csv_and_read_back() {
    let p = Problem {
        choices: vec![Category {
            name: "shape".into(),
            values: vec!["round, wide".into(), "flat".into()],
        }],
        ..quadratic()
    };
    let out = optimise(&p, &settings(5, 200), |c, x, put| {
        if x[1] > 4.0 {
            return Err("a failed run, with a \"quote\"".into());
        }
        quadratic_eval(c, x, put)?;
        put(
            "f",
            (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2) + c[0] as f64,
        );
        Ok(())
    })
    .expect("runs");
    let dir = std::env::temp_dir().join(format!("sdu-optimise-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("evals.csv");
    let mut file = File::create(&path).expect("file");
    out.write(OutFormat::Csv, &mut file, SweepId(0xabc), SweepId(0xdef))
        .expect("written");
    drop(file);
    let text = std::fs::read_to_string(&path).expect("read");
    std::fs::remove_dir_all(&dir).ok();

    let (first, rest) = text.split_once('\n').expect("first line");
    let header = ShardHeader::parse(first).expect("header");
    assert_eq!(header, out.header(SweepId(0xabc), SweepId(0xdef)));
    assert_eq!(header.total, out.evaluations.len() as u64);
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(rest.as_bytes());
    let names: Vec<String> = reader
        .headers()
        .expect("names")
        .iter()
        .map(String::from)
        .collect();
    let layout = CsvLayout::from_header(&names, |n| match n {
        "shape" => Some(ColumnKind::Category),
        "x" | "y" => Some(ColumnKind::Param),
        _ => None,
    })
    .expect("layout");
    assert_eq!(layout, out.layout);
    let mut rows = 0;
    for (rec, e) in reader.records().zip(&out.evaluations) {
        let rec = rec.expect("record");
        let cells = layout.read_row(rec.iter()).expect("cells");
        assert_eq!(cells.run, e.run);
        assert_eq!(cells.categories, out.categories(e));
        assert_eq!(cells.params, e.params, "numbers read back exactly");
        assert_eq!(cells.status, e.status);
        for (a, b) in cells.metrics.iter().zip(&e.metrics) {
            assert!(a == b || (a.is_nan() && b.is_nan()), "{a} {b}");
        }
        rows += 1;
    }
    assert_eq!(rows, out.evaluations.len());
    assert!(out.evaluations.iter().any(|e| e.status != "ok"));
    assert!(out.evaluations.iter().any(|e| e.choices == [1]));
}

#[cfg(feature = "parallel")]
#[test]
fn the_search_does_not_depend_on_the_number_of_threads() {
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool")
            .install(|| optimise(&quadratic(), &settings(9, 300), quadratic_eval).expect("runs"))
    };
    assert_eq!(on(1), on(4));
}

#[test]
fn rows_come_per_generation_in_run_order_and_the_hook_stops_the_search() {
    let mut seen: Vec<u64> = Vec::new();
    let mut calls = 0;
    let out = optimise_with(
        &quadratic(),
        &settings(2, 400),
        quadratic_eval,
        &mut |rows| {
            seen.extend(rows.iter().map(|e| e.run));
            calls += 1;
            calls < 5
        },
    )
    .expect("runs");
    assert!(out.stopped);
    assert_eq!(calls, 5);
    // Five generations of CMA-ES's default 6 points in 2-D (points outside the box are not
    // evaluated: at most 6 rows each).
    assert!(out.evaluations.len() <= 30, "{}", out.evaluations.len());
    let all: Vec<u64> = out.evaluations.iter().map(|e| e.run).collect();
    assert_eq!(seen, all);
    let full = optimise(&quadratic(), &settings(2, 400), quadratic_eval).expect("runs");
    assert!(!full.stopped);
    assert_eq!(full.evaluations[..all.len()], out.evaluations[..]);
}

#[test]
fn the_evaluations_are_written_as_a_parquet_file() {
    let out = optimise(&quadratic(), &settings(5, 60), quadratic_eval).expect("runs");
    let dir = std::env::temp_dir().join(format!("sdu-optimise-pq-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("evals.parquet");
    let mut file = File::create(&path).expect("file");
    out.write(OutFormat::Parquet, &mut file, SweepId(1), SweepId(2))
        .expect("written");
    drop(file);
    let bytes = std::fs::read(&path).expect("read");
    std::fs::remove_dir_all(&dir).ok();
    assert!(bytes.starts_with(b"PAR1") && bytes.ends_with(b"PAR1"));
    let text = String::from_utf8_lossy(&bytes);
    assert!(text.contains("sdu-sweep.config") && text.contains("0000000000000002"));
}

/// The optimiser on the quarter car through the sweep's own evaluator: the spring rate
/// that minimises the peak body acceleration over a bump, with the stroke bounded, is at
/// least as good as the best feasible point of a 9-point grid over the same box.
#[test]
fn the_quarter_car_through_the_sweep_evaluator_beats_a_grid() {
    use crate::eval::{Evaluator, QuarterCar, Subject};
    use crate::plan::{Plan, Sampling, parse_param};
    use sdu_sim::{Concept, Form, FrameKind, RoadSpec};
    let key = "strut.coilover.stiffness_n_per_m";
    let base = sdu_config::Config::thesis_default().expect("thesis unit");
    let subject = Subject::QuarterCar(QuarterCar {
        concepts: vec![Concept::Coilover],
        forms: vec![Form::Physical],
        frames: vec![FrameKind::TwoDof],
        roads: vec![RoadSpec::Bump(None, None)],
        road_names: vec!["bump".into()],
        speed_m_s: None,
        duration_s: 1.5,
        sample_rate_hz: 1000.0,
        rtol: 1e-6,
    });
    let plan = Plan {
        categories: subject.categories(),
        params: vec![parse_param(&format!("{key}=20000..60000:9")).expect("param")],
        sampling: Sampling::Grid,
    };
    let evaluator = Evaluator::new(&base, &plan, subject).expect("evaluator");
    let metrics: Vec<String> = ["peak_body_acceleration_m_s2", "max_stroke_m"]
        .map(String::from)
        .to_vec();
    let bound = Constraint::parse("max_stroke_m<=0.02").expect("constraint");
    let problem = Problem {
        continuous: vec![bounds(key, 20000.0, 60000.0)],
        choices: vec![],
        metrics: metrics.clone(),
        objective: minimise("peak_body_acceleration_m_s2"),
        constraints: vec![bound.clone()],
    };
    let out = optimise(&problem, &settings(1, 80), |_, x, put| {
        let mut scratch = sdu_sim::simulate::MetricsScratch::default();
        evaluator.evaluate_at(x, &[0, 0, 0, 0], 0, &mut scratch, put)
    })
    .expect("runs");
    assert!(out.evaluations.iter().all(|e| e.status == "ok"), "{out:?}");
    // The grid through the plan's own entry.
    let mut grid_best = f64::INFINITY;
    for i in 0..plan.len() {
        let (mut acc, mut stroke) = (f64::NAN, f64::NAN);
        let mut scratch = sdu_sim::simulate::MetricsScratch::default();
        evaluator
            .evaluate(&plan, i, &mut scratch, &mut |n, v| match n {
                "peak_body_acceleration_m_s2" => acc = v,
                "max_stroke_m" => stroke = v,
                _ => {}
            })
            .expect("grid run");
        if bound.holds(stroke) {
            grid_best = grid_best.min(acc);
        }
    }
    let best = out.best.expect("best");
    assert!(grid_best.is_finite(), "no feasible grid point");
    assert!(best.feasible);
    assert!(
        best.objective <= grid_best * (1.0 + 1e-9),
        "optimiser {} against grid {grid_best}",
        best.objective
    );
    // Softer is better here all the way to the box's edge: the optimum is the lower bound
    // (reached exactly: points outside are evaluated at their projection).
    assert_eq!(out.evaluations[best.index].params, [20000.0]);
}
