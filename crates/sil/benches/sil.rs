//! Criterion benchmark of the software-in-the-loop: one simulated second (1000 controller
//! ticks) of the thesis vehicle driving at 1.3 m/s, on a flat floor and on the tabulated
//! ISO 8608 class B floor of the `iso-floor` scenario, from a warmed-up rig (homed,
//! running at speed). Its time is the inverse real-time factor.
//!
//! Run: `cargo bench -p sdu-sil --bench sil`. Under `cargo test` each case runs once.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use sdu_control::drive::Twist;
use sdu_sil::{Action, Rig, Scheduled, SilSetup};
use sdu_sim::iso8608::RoughnessClass;
use sdu_sim::vehicle::{Floor, FloorFeature, InitialConditions, Suspension, VehicleTwinParams};

fn setup() -> SilSetup {
    SilSetup::new(
        VehicleTwinParams::thesis_default(&sdu_model::UnitParams::THESIS),
        sdu_control::VehicleParams::THESIS,
    )
}

fn script() -> Vec<Scheduled> {
    let cmd = Twist {
        vx_m_s: 1.3,
        vy_m_s: 0.0,
        wz_rad_s: 0.0,
    };
    vec![
        Scheduled::at(0.0, Action::Command(Twist::ZERO)),
        Scheduled::at(1.0, Action::Start),
        Scheduled::at(1.0, Action::Command(cmd)),
    ]
}

fn bench(c: &mut Criterion) {
    let setup = setup();
    let flat = Floor::flat();
    let half_track = 0.5 * setup.twin.unit.vehicle.track_m;
    let iso = Floor::flat()
        .with(
            FloorFeature::iso8608(RoughnessClass::B, 2631, 8608, half_track, -half_track)
                .expect("iso floor")
                .tabulated(-2.0, 40.0),
        )
        .expect("floor");
    let mut g = c.benchmark_group("sil_1s_at_1.3m_s");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    for (name, floor) in [("flat", &flat), ("iso8608_b", &iso)] {
        g.bench_function(name, |b| {
            b.iter_batched_ref(
                || {
                    let mut r = Rig::new(
                        &setup,
                        Suspension::default(),
                        floor,
                        &InitialConditions::default(),
                        script(),
                    )
                    .expect("rig");
                    r.run_until(3.5, |_| {}).expect("warm-up");
                    r
                },
                |r| {
                    let t = r.time_s() + 1.0;
                    r.run_until(t, |x| {
                        black_box(x.signals().t_s);
                    })
                    .expect("runs");
                },
                criterion::BatchSize::PerIteration,
            );
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
