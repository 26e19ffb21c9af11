//! A sweep's run streams its samples ([`simulate_metrics`]) and must report exactly the
//! metrics of the same run with its samples stored ([`simulate`]): every concept, form and
//! frame, on the bump, a step and an ISO 8608 floor, an actuated run with a load step, and at
//! several sample rates (no metric depends on the sample rate). And the two metrics that
//! were once sample-based, the Wk-weighted RMS and the settling time, now carried through the
//! integration steps, against the sample-based definitions on a finely sampled record.

use sdu_model::UnitParams;
use sdu_ode::Tolerances;
use sdu_sim::actuation::{parse_actuation, parse_load};
use sdu_sim::iso8608::RoughnessClass;
use sdu_sim::method::Method;
use sdu_sim::simulate::{MetricsScratch, simulate_metrics};
use sdu_sim::{Concept, Form, FrameKind, RoadSpec, RunSpec, simulate};

fn unit() -> UnitParams {
    UnitParams::THESIS
}

fn spec(concept: Concept, form: Form, frame: FrameKind, road: RoadSpec, rate: f64) -> RunSpec {
    RunSpec {
        road,
        duration_s: 1.5,
        sample_rate_hz: rate,
        tol: Tolerances {
            rtol: 1e-6,
            atol: 1e-8,
        },
        method: Method::Dopri5,
        ..RunSpec::thesis_bump(concept, form, frame)
    }
}

#[track_caller]
fn same(p: &UnitParams, s: &RunSpec, scratch: &mut MetricsScratch) {
    let stored = simulate(p, s).expect("simulate");
    let streamed = simulate_metrics(p, s, scratch).expect("simulate_metrics");
    assert_eq!(streamed.metrics, stored.metrics, "{s:?}");
    assert_eq!(streamed.stats, stored.stats);
    assert_eq!(streamed.events, stored.events.len());
}

#[test]
fn streamed_metrics_equal_the_stored_runs() {
    let p = unit();
    // One scratch for all: it is reused, as a sweep's worker reuses it.
    let mut scratch = MetricsScratch::default();
    for c in Concept::ALL {
        for form in [Form::Thesis, Form::Physical] {
            for frame in [FrameKind::OneDof, FrameKind::TwoDof] {
                for road in [
                    RoadSpec::Bump(None, None),
                    RoadSpec::Iso8608(RoughnessClass::B, 3),
                ] {
                    same(&p, &spec(c, form, frame, road, 2000.0), &mut scratch);
                }
            }
        }
    }
    for rate in [100.0, 10_000.0] {
        same(
            &p,
            &spec(
                Concept::Coilover,
                Form::Thesis,
                FrameKind::OneDof,
                RoadSpec::Bump(None, None),
                rate,
            ),
            &mut scratch,
        );
    }
}

#[test]
fn streamed_metrics_of_an_actuated_run_equal_the_stored_run() {
    let p = unit();
    let mut s = spec(
        Concept::Oleo,
        Form::Physical,
        FrameKind::TwoDof,
        RoadSpec::Flat,
        1000.0,
    );
    s.duration_s = 2.0;
    s.actuation =
        parse_actuation("0.2s:fill=on; 0.6s:fill=off; 1.0s:plunger=100", 250).expect("actuation");
    s.load_steps = parse_load("0.5s:+50kg").expect("load");
    let stored = simulate(&p, &s).expect("simulate");
    assert!(
        stored.metrics.gas_mass_final_kg.is_some(),
        "an actuated run"
    );
    same(&p, &s, &mut MetricsScratch::default());
}

#[test]
fn wk_rms_and_settling_from_the_steps_match_the_sample_based_definitions() {
    // The same runs sampled at 100 kHz: the bilinear Wk filter on the samples (its warping at
    // 100 kHz is under 1e-5 below 100 Hz) and the last sample outside the band (settling
    // within two sample intervals).
    let p = unit();
    for (concept, form, frame, road) in [
        (
            Concept::Coilover,
            Form::Thesis,
            FrameKind::OneDof,
            RoadSpec::Bump(None, None),
        ),
        (
            Concept::Oleo,
            Form::Physical,
            FrameKind::TwoDof,
            RoadSpec::Bump(None, None),
        ),
        (
            Concept::Airspring,
            Form::Physical,
            FrameKind::TwoDof,
            RoadSpec::Step(None, None),
        ),
        (
            Concept::Hydropneumatic,
            Form::Physical,
            FrameKind::TwoDof,
            RoadSpec::Iso8608(RoughnessClass::B, 3),
        ),
    ] {
        let rate = 100_000.0;
        let s = RunSpec {
            duration_s: 3.0,
            ..spec(concept, form, frame, road, rate)
        };
        let run = simulate(&p, &s).expect("runs");
        let col = |n: &str| run.series.column(n).expect("column");
        let wk = sdu_sim::comfort::wk_weighted_rms(col("body_a_m_s2"), 1.0 / rate);
        let m = &run.metrics;
        // The quadratic input on each step is the error: the 1-DOF coil-over's steps are the
        // longest (about 30 ms at rtol 1e-6): 2e-3 there (2e-4 at rtol 1e-8); the 2-DOF runs
        // within 2e-6. (The bilinear filter at 10 kHz was within 1.3e-4 and 2e-5.)
        let bound = if frame == FrameKind::OneDof {
            3e-3
        } else {
            1e-5
        };
        assert!(
            (m.wk_rms_body_acceleration_m_s2 / wk - 1.0).abs() < bound,
            "{concept:?} {form:?}: {} vs {wk}",
            m.wk_rms_body_acceleration_m_s2
        );
        if let Some(ts) = m.settling_time_s {
            let road = s.road.build(&p, s.speed_m_s).expect("floor");
            let z_ref = road.final_height_m().expect("a settling floor");
            let start = road.start_time_s(s.speed_m_s);
            let (want, ok) =
                sdu_sim::metrics::settling_time(col("time_s"), col("body_z_m"), z_ref, start);
            assert_eq!(m.settled, Some(ok));
            assert!(
                (ts - want).abs() <= 2.0 / rate,
                "{concept:?}: {ts} vs {want}"
            );
        }
    }
}
