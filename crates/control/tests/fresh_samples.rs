//! Inputs refreshed at a lower rate than the tick (`VehicleInputs::fresh`, `sdu run
//! --io-rate-hz`): the hall speed estimator takes each new count once, with the whole time
//! since the last, and no repeated count — a repeated count would read as a stopped wheel.

use sdu_control::{UnitController, UnitParams};
use sdu_hal::UnitInputs;

#[test]
fn a_wheel_sampled_every_other_drive_period_reads_its_true_speed() {
    let p = UnitParams::THESIS;
    let mut u = UnitController::new(p).expect("unit");
    let dt = p.rates.tick_period_s;
    let edges_per_rad = p.hall.edges_per_motor_rev * p.hall.gear_ratio / std::f64::consts::TAU;
    let speed = 5.0; // rad/s
    let mut count = 0i32;
    let mut worst: f64 = 0.0;
    // A new frame every other drive period (the thesis rates: a drive period is 10 ticks).
    let every = 2 * u64::from(p.rates.drive_divider);
    for k in 0..4000u64 {
        let fresh = k % every == 0;
        if fresh {
            count = (speed * edges_per_rad * k as f64 * dt).round() as i32;
        }
        let i = UnitInputs {
            hall_count: count,
            ..UnitInputs::at_rest(5.0)
        };
        u.sense(&i, false, dt, p.rates.schedule(k), fresh);
        if k > 1000 {
            worst = worst.max((u.wheel_speed_rad_s() - speed).abs() / speed);
        }
    }
    // The edges quantise the estimate (a window of 5 drive periods): within 10 %.
    assert!(worst < 0.1, "wheel speed off by {:.1} %", worst * 100.0);
}
