//! Criterion benchmark: one evaluation of a factory floor's flatness profile (DIN 18202
//! table 3 row 3, the defaults: 1024 harmonics over a 51.2 m period), `(z, dz/dx, d²z/dx²)`,
//! summed over every harmonic (`harmonic_derivatives`, what every call cost before the
//! table) against the table of one period (`derivatives`: one cubic Hermite), and the
//! whole factory floor (the table plus the joints, cracks and thresholds, analytic). Also
//! the cost of building the floor (the fit, the survey and the table's two FFTs).
//!
//! Each evaluation benchmark walks 1000 points along 13 m (off the table's nodes), so a
//! time per evaluation is the reported time / 1000.
//!
//! Run: `cargo bench -p sdu-sim --bench factory_floor`. Under `cargo test` it is not run;
//! `cargo test -p sdu-sim --bench factory_floor` runs each case once.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use sdu_sim::factory_floor::{FactoryFloor, FactoryFloorSpec, FlatnessRow};

const POINTS: usize = 1000;

fn points() -> Vec<f64> {
    (0..POINTS).map(|i| 0.013_001_7 * i as f64 + 0.37).collect()
}

fn bench(c: &mut Criterion) {
    let spec = FactoryFloorSpec::with_default_features(FlatnessRow::Row3, 1);
    let floor = FactoryFloor::new(&spec).expect("floor");
    let xs = points();
    let mut g = c.benchmark_group("factory_floor_1000_evaluations");
    g.sample_size(20).measurement_time(Duration::from_secs(3));
    g.bench_function("harmonic_sum", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for &x in &xs {
                acc += floor.flatness().harmonic_derivatives(black_box(x)).0;
            }
            acc
        })
    });
    g.bench_function("table", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for &x in &xs {
                acc += floor.flatness().derivatives(black_box(x)).0;
            }
            acc
        })
    });
    g.bench_function("factory_floor_with_features", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for &x in &xs {
                acc += floor.derivatives(black_box(x)).0;
            }
            acc
        })
    });
    g.finish();
    let mut g = c.benchmark_group("factory_floor_build");
    g.sample_size(10).measurement_time(Duration::from_secs(5));
    g.bench_function("row3_default_features", |b| {
        b.iter(|| FactoryFloor::new(black_box(&spec)).expect("floor"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
