//! Criterion benchmark: the 3 s thesis bump run (1.3 m/s, 10 mm × 20 mm 1 − cos bump) for
//! every concept in both model forms, on the 2-DOF and the 1-DOF frame, at rtol 1e-6 /
//! atol 1e-9 (the speed reference of the dependency notes).
//!
//! - `bump_3s/integrate_only/CONCEPT-FORM-FRAME`: integration only with DOPRI5 (the default
//!   method; [`sdu_sim::simulate::integrate_only`]; floor built once, outside the timed loop).
//! - `bump_3s/integrate_only/CONCEPT-FORM-FRAME-dop853`: the same with DOP853 (its dense
//!   output off, as `integrate_only` sets it) for the coil-over and the physical oleo, both
//!   frames.
//! - `bump_3s/integrate_only/coilover-thesis-1dof-{dopri5,dop853}-rtol1e-10`: the 1-DOF
//!   coil-over at rtol 1e-10 / atol 1e-12 (the tolerance of the SciPy cross-check), both
//!   methods.
//! - `bump_3s/simulate/oleo-physical-2dof`, `.../coilover-physical-2dof`: the full run
//!   ([`sdu_sim::simulate`], DOPRI5: 10 kHz samples and metrics).
//!
//! Before timing, each case's solver statistics (right-hand-side calls, accepted and rejected
//! steps) are printed once, so a time can be read per call.
//!
//! Run: `cargo bench -p sdu-sim --bench bump` (about 1–1.5 minutes on 2 cores);
//! one case: `cargo bench -p sdu-sim --bench bump -- oleo-physical-2dof`; the DOP853 cases:
//! `cargo bench -p sdu-sim --bench bump -- dop853`. Under `cargo test` each case runs once
//! (test mode).

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkGroup, BenchmarkId, Criterion, criterion_group, criterion_main};
use sdu_model::UnitParams;
use sdu_ode::Tolerances;
use sdu_sim::method::Method;
use sdu_sim::simulate::integrate_only;
use sdu_sim::{Concept, Form, FrameKind, RunSpec, simulate};

/// The benchmark tolerances (rtol 1e-6, atol 1e-9).
const TOL: Tolerances = Tolerances {
    rtol: 1e-6,
    atol: 1e-9,
};

/// The tolerances of the SciPy cross-check (rtol 1e-10, atol 1e-12).
const TIGHT_TOL: Tolerances = Tolerances {
    rtol: 1e-10,
    atol: 1e-12,
};

/// The embedded default (thesis) unit.
fn unit() -> UnitParams {
    UnitParams::THESIS
}

/// The thesis bump run at the benchmark tolerances with DOPRI5.
fn spec(concept: Concept, form: Form, frame: FrameKind) -> RunSpec {
    RunSpec {
        tol: TOL,
        method: Method::Dopri5,
        ..RunSpec::thesis_bump(concept, form, frame)
    }
}

/// `coilover-thesis-2dof` style identifier.
fn case_name(s: &RunSpec) -> String {
    format!("{}-{}-{}", s.concept.name(), s.form.name(), s.frame.name())
}

/// Print the solver statistics of one `integrate_only` run of `s` as `stats NAME: …`, then
/// time `integrate_only`. Skips (with a message) a case whose floor or run fails.
fn bench_integrate(
    group: &mut BenchmarkGroup<'_, criterion::measurement::WallTime>,
    p: &UnitParams,
    s: &RunSpec,
    name: &str,
) {
    let road = match s.road.build(p, s.speed_m_s) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("{name}: skipped, the floor cannot be built: {e}");
            return;
        }
    };
    match integrate_only(p, s, &road) {
        Ok((_, st)) => println!(
            "stats {name}: rhs_evals {} accepted {} rejected {}",
            st.rhs_evals, st.accepted_steps, st.rejected_steps
        ),
        Err(e) => {
            eprintln!("{name}: skipped, the run fails: {e}");
            return;
        }
    }
    group.bench_function(BenchmarkId::new("integrate_only", name), |b| {
        b.iter(|| {
            integrate_only(black_box(p), black_box(s), black_box(&road))
                .expect("the run succeeded before timing")
        })
    });
}

fn bench_bump(c: &mut Criterion) {
    let p = unit();
    let mut group = c.benchmark_group("bump_3s");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_millis(1500));

    // Every concept, both forms, both frames: DOPRI5 at rtol 1e-6.
    for frame in [FrameKind::TwoDof, FrameKind::OneDof] {
        for form in [Form::Thesis, Form::Physical] {
            for concept in Concept::ALL {
                let s = spec(concept, form, frame);
                bench_integrate(&mut group, &p, &s, &case_name(&s));
            }
        }
    }

    // DOP853 against DOPRI5: the coil-over and the physical oleo, both frames, rtol 1e-6.
    for frame in [FrameKind::TwoDof, FrameKind::OneDof] {
        for (concept, form) in [
            (Concept::Coilover, Form::Thesis),
            (Concept::Oleo, Form::Physical),
        ] {
            let s = RunSpec {
                method: Method::Dop853,
                ..spec(concept, form, frame)
            };
            bench_integrate(&mut group, &p, &s, &format!("{}-dop853", case_name(&s)));
        }
    }

    // The SciPy cross-check's problem and tolerance: the 1-DOF coil-over at rtol 1e-10.
    for (method, tag) in [(Method::Dopri5, "dopri5"), (Method::Dop853, "dop853")] {
        let s = RunSpec {
            tol: TIGHT_TOL,
            method,
            ..spec(Concept::Coilover, Form::Thesis, FrameKind::OneDof)
        };
        bench_integrate(
            &mut group,
            &p,
            &s,
            &format!("{}-{tag}-rtol1e-10", case_name(&s)),
        );
    }

    for concept in [Concept::Oleo, Concept::Coilover] {
        let s = spec(concept, Form::Physical, FrameKind::TwoDof);
        let name = case_name(&s);
        if let Err(e) = simulate(&p, &s) {
            eprintln!("{name}: full run skipped, it fails: {e}");
            continue;
        }
        group.bench_function(BenchmarkId::new("simulate", &name), |b| {
            b.iter(|| {
                simulate(black_box(&p), black_box(&s)).expect("the run succeeded before timing")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_bump);
criterion_main!(benches);
