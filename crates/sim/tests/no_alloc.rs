//! The integration loop allocates nothing: a counting global allocator around
//! `integrate_only` (strut, frame, solver, right-hand sides, events) for every concept and
//! form in both frames.

mod common;

use common::thesis_unit;
use sdu_sim::method::Method;
use sdu_sim::simulate::integrate_only;
use sdu_sim::{Concept, Form, FrameKind, RunSpec};
#[global_allocator]
static GLOBAL: sdu_testkit::CountingAllocator = sdu_testkit::CountingAllocator;

#[test]
fn integration_allocates_nothing() {
    let p = thesis_unit();
    for frame in [FrameKind::OneDof, FrameKind::TwoDof] {
        for form in [Form::Thesis, Form::Physical] {
            for c in Concept::ALL {
                for method in [Method::Dopri5, Method::Dop853] {
                    let mut spec = RunSpec::thesis_bump(c, form, frame);
                    spec.method = method;
                    spec.duration_s = 0.5;
                    let road = spec.road.build(&p, spec.speed_m_s).expect("road");
                    let before = sdu_testkit::allocations();
                    let out = integrate_only(&p, &spec, &road);
                    let after = sdu_testkit::allocations();
                    let (_, stats) = out.expect("integrates");
                    assert!(stats.rhs_evals > 100);
                    assert_eq!(
                        after - before,
                        0,
                        "{} {} {} {method:?}: {} allocations",
                        c.name(),
                        form.name(),
                        frame.name(),
                        after - before
                    );
                }
            }
        }
    }
}

/// A sweep's run (samples streamed into the metrics) allocates a fixed number of times for
/// its setup (column names, the floor, the event names), none per step or per sample: a run
/// four times as long, with its scratch warm, allocates as often.
#[test]
fn a_streamed_run_allocates_nothing_per_sample() {
    let p = thesis_unit();
    let mut scratch = sdu_sim::simulate::MetricsScratch::default();
    let mut count = |duration_s: f64| {
        let mut spec = RunSpec::thesis_bump(Concept::Coilover, Form::Thesis, FrameKind::TwoDof);
        spec.duration_s = duration_s;
        // Warm: the scratch has grown to this run's length.
        sdu_sim::simulate::simulate_metrics(&p, &spec, &mut scratch).expect("runs");
        let before = sdu_testkit::allocations();
        sdu_sim::simulate::simulate_metrics(&p, &spec, &mut scratch).expect("runs");
        sdu_testkit::allocations() - before
    };
    let long = count(2.0);
    let short = count(0.5);
    assert_eq!(short, long, "allocations grow with the run's length");
    assert!(long < 64, "{long} allocations of setup");
}
