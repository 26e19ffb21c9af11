//! Criterion benchmark of one vehicle controller tick (four units) against the 1 ms budget.
//!
//! - `vehicle_tick/mean_of_1000/LAW`: 1000 consecutive ticks (divide by 1000 for the mean
//!   tick) of a vehicle driving at 1 m/s diagonally with a yaw rate over a wavy floor, every
//!   unit running LAW; this mixes 1 kHz-only ticks, 100 Hz drive ticks and 10 Hz levelling
//!   ticks in their real proportion.
//! - `vehicle_tick/worst/LAW`: a single tick on which every task is due (tick ≡ 0 mod 100:
//!   damping, drive, kinematics, odometry and the levelling decision).
//! - `vehicle_tick/worst/mixed`: the same with a different law on each unit
//!   (FL on-off skyhook, FR SH-ADD, RL ADD, RR continuous skyhook).
//!
//! Run: `cargo bench -p sdu-control --bench vehicle_tick` (≈ 1 minute);
//! under `cargo test` each case runs once (test mode).

use std::hint::black_box;
use std::time::Duration;

use criterion::{BatchSize, BenchmarkId, Criterion, criterion_group, criterion_main};
use sdu_control::damping::{Add, ContinuousSkyhook, DampingLaw, OnOffSkyhook, ShAdd};
use sdu_control::drive::Twist;
use sdu_control::{VehicleController, VehicleInputs, VehicleParams};

const DT: f64 = 1e-3;

/// Inputs at tick `k`: a wavy floor under each wheel, accelerometer, hall edges, commands.
fn inputs_at(k: u64, base: &VehicleInputs) -> VehicleInputs {
    let mut i = *base;
    let t = k as f64 * DT;
    for (j, u) in i.units.iter_mut().enumerate() {
        let ph = j as f64;
        u.pot_v = 5.0
            + 0.6 * (2.0 * std::f64::consts::PI * 3.1 * t + ph).sin()
            + 0.2 * (2.0 * std::f64::consts::PI * 17.0 * t + 2.0 * ph).sin();
        u.accel_v = Some(7.5 + 0.3 * (2.0 * std::f64::consts::PI * 3.1 * t + ph + 0.5).sin());
        u.hall_count = (k as i32).wrapping_mul(2 + j as i32);
        u.stepper_monitor = false;
    }
    i.command = k.is_multiple_of(20).then_some(Twist::new(0.7, 0.7, 0.2));
    i.start = false;
    i
}

/// A vehicle homed, started and driving, with `laws` on FL, FR, RL, RR; stepped until its
/// next tick is a multiple of 100 (all tasks due).
fn driving(laws: [DampingLaw; 4]) -> (VehicleController, VehicleInputs) {
    let mut p = VehicleParams::THESIS;
    for (u, l) in p.units.iter_mut().zip(laws) {
        u.law = l;
    }
    let mut ctl = VehicleController::new(p).expect("valid thesis parameters");
    let base = VehicleInputs::at_rest(5.0);
    let mut k = 0u64;
    while k < 3000 || !ctl.tick().is_multiple_of(100) {
        let mut i = inputs_at(k, &base);
        i.start = k == 1000;
        ctl.step(&i, DT);
        k += 1;
    }
    (ctl, inputs_at(k, &base))
}

fn bench(c: &mut Criterion) {
    println!(
        "size_of::<VehicleController>() = {} B",
        std::mem::size_of::<VehicleController>()
    );
    let mut g = c.benchmark_group("vehicle_tick");
    g.sample_size(30)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_millis(1200));
    for law in DampingLaw::ALL_DEFAULTS {
        let (ctl, _) = driving([law; 4]);
        let base = VehicleInputs::at_rest(5.0);
        // 1000 consecutive ticks per iteration; the reported time / 1000 is the mean tick.
        let frames: Vec<VehicleInputs> = (0..1000).map(|k| inputs_at(k + 5000, &base)).collect();
        g.bench_function(BenchmarkId::new("mean_of_1000", law.name()), |b| {
            b.iter_batched_ref(
                || ctl,
                |c| {
                    for f in &frames {
                        black_box(c.step(black_box(f), DT));
                    }
                },
                BatchSize::SmallInput,
            )
        });
        let (ctl, inp) = driving([law; 4]);
        g.bench_function(BenchmarkId::new("worst", law.name()), |b| {
            b.iter_batched_ref(
                || ctl,
                |c| black_box(c.step(black_box(&inp), DT)),
                BatchSize::SmallInput,
            )
        });
    }
    let mixed = [
        DampingLaw::OnOffSkyhook(OnOffSkyhook::THESIS),
        DampingLaw::ShAdd(ShAdd::THESIS),
        DampingLaw::Add(Add::THESIS),
        DampingLaw::ContinuousSkyhook(ContinuousSkyhook::THESIS),
    ];
    let (ctl, inp) = driving(mixed);
    g.bench_function(BenchmarkId::new("worst", "mixed"), |b| {
        b.iter_batched_ref(
            || ctl,
            |c| black_box(c.step(black_box(&inp), DT)),
            BatchSize::SmallInput,
        )
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
