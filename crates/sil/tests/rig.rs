//! The SIL loop itself: planar motion through the real controller against the twin
//! (odometry vs truth within 1 % over 10 m, issue 6), determinism under a seed, and a
//! tick that allocates nothing.

mod common;

use sdu_control::drive::Twist;
use sdu_sil::record::Trace;
use sdu_sil::{Action, Rig, Scheduled, SilSetup};
use sdu_sim::vehicle::{Floor, InitialConditions, Suspension};

#[global_allocator]
static GLOBAL: sdu_testkit::CountingAllocator = sdu_testkit::CountingAllocator;

use sdu_testkit::allocations;

const START_S: f64 = 1.0;

fn script(cmd: Twist, stop_at_s: f64) -> Vec<Scheduled> {
    vec![
        Scheduled::at(0.0, Action::Command(Twist::ZERO)),
        Scheduled::at(START_S, Action::Start),
        Scheduled::at(START_S, Action::Command(cmd)),
        Scheduled::at(stop_at_s, Action::Command(Twist::ZERO)),
    ]
}

/// Drive `cmd` until `stop_at_s`, come to rest by `end_s`; return (truth, odometry) as
/// (x, y, yaw) and the largest off-axis excursion of the truth.
fn drive(setup: &SilSetup, cmd: Twist, stop_at_s: f64, end_s: f64) -> ([f64; 3], [f64; 3]) {
    let floor = Floor::flat();
    let mut rig = Rig::new(
        setup,
        Suspension::default(),
        &floor,
        &InitialConditions::default(),
        script(cmd, stop_at_s),
    )
    .expect("rig");
    rig.run_until(end_s, |_| {}).expect("runs");
    let s = rig.signals();
    let o = rig.status().odometry.pose;
    (
        [s.position_m[0], s.position_m[1], s.attitude_rad[2]],
        [o.x_m, o.y_m, o.yaw_rad],
    )
}

/// Time to cover `d` with a 0.65 m/s² ramp to `v` and back: (stop command time, end).
fn timing(d: f64, v: f64) -> (f64, f64) {
    let ramp = v / 0.65;
    let t_zero = START_S + ramp + (d - v * ramp) / v;
    (t_zero, t_zero + ramp + 1.0)
}

#[test]
fn forward_lateral_and_rotation_commands_move_the_twin_as_odometry_says() {
    let setup = common::setup();
    let v = 1.0;
    let (t0, t1) = timing(10.0, v);
    for (name, cmd, axis) in [
        (
            "forward",
            Twist {
                vx_m_s: v,
                vy_m_s: 0.0,
                wz_rad_s: 0.0,
            },
            0,
        ),
        (
            "lateral",
            Twist {
                vx_m_s: 0.0,
                vy_m_s: v,
                wz_rad_s: 0.0,
            },
            1,
        ),
    ] {
        let (truth, odo) = drive(&setup, cmd, t0, t1);
        let err = ((truth[0] - odo[0]).powi(2) + (truth[1] - odo[1]).powi(2)).sqrt();
        let travelled = truth[axis];
        println!("{name}: truth {truth:?}, odometry {odo:?}, error {err:.4} m");
        assert!(
            (travelled - 10.0).abs() < 0.2,
            "{name}: travelled {travelled}"
        );
        assert!(
            err <= 0.01 * travelled,
            "{name}: odometry error {err} m over {travelled} m"
        );
        // Pure motion: the other axis and the heading stay put.
        assert!(
            truth[1 - axis].abs() < 0.01 && truth[2].abs() < 0.005,
            "{name}: {truth:?}"
        );
    }
    // Rotation on the spot: two turns at 0.5 rad/s; every wheel rolls k·ψ = 1.0 m × 4π ≈
    // 12.6 m, more than the 10 m of the linear cases.
    let wz = 0.5;
    let ramp = wz / setup.control.limits.yaw_accel_rad_s2;
    let angle = 4.0 * std::f64::consts::PI;
    let t_zero = START_S + ramp + (angle - wz * ramp) / wz;
    let (truth, odo) = drive(
        &setup,
        Twist {
            vx_m_s: 0.0,
            vy_m_s: 0.0,
            wz_rad_s: wz,
        },
        t_zero,
        t_zero + ramp + 1.0,
    );
    // Odometry wraps its heading to (−π, π]; the twin's yaw does not.
    let wrapped =
        (truth[2] + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    println!("rotation: truth {truth:?}, odometry {odo:?}");
    assert!(
        (truth[2] - angle).abs() < 0.05 * angle,
        "turned {}",
        truth[2]
    );
    assert!(
        (wrapped - odo[2]).abs() <= 0.01 * angle,
        "yaw error {}",
        wrapped - odo[2]
    );
    assert!(
        truth[0].hypot(truth[1]) < 0.02,
        "turned on the spot: {truth:?}"
    );
}

fn short_run(setup: &SilSetup) -> Trace {
    let floor = Floor::flat();
    let mut rig = Rig::new(
        setup,
        Suspension::default(),
        &floor,
        &InitialConditions::default(),
        script(
            Twist {
                vx_m_s: 0.5,
                vy_m_s: 0.2,
                wz_rad_s: 0.1,
            },
            2.0,
        ),
    )
    .expect("rig");
    let mut trace = Trace::with_capacity(3000);
    rig.run_until(2.5, |_| {}).expect("runs");
    trace.push(&rig);
    trace
}

#[test]
fn runs_are_deterministic_for_a_seed() {
    let mut a = common::setup();
    a.seed = 7;
    let (t1, t2) = (short_run(&a), short_run(&a));
    assert_eq!(t1.rows, t2.rows, "same seed, same run");
    let mut b = a.clone();
    b.seed = 8;
    let t3 = short_run(&b);
    let pot = Trace::index("fl_pot_v").expect("column");
    assert_ne!(
        t1.rows[0][pot], t3.rows[0][pot],
        "another seed, other noise"
    );
    let x = Trace::index("x_m").expect("column");
    assert!(
        (t1.rows[0][x] - t3.rows[0][x]).abs() < 0.01,
        "but the same physics"
    );
}

#[test]
fn a_tick_allocates_nothing() {
    let setup = common::setup();
    let floor = Floor::flat();
    let mut rig = Rig::new(
        &setup,
        Suspension::default(),
        &floor,
        &InitialConditions::default(),
        script(
            Twist {
                vx_m_s: 1.0,
                vy_m_s: 0.0,
                wz_rad_s: 0.0,
            },
            3.0,
        ),
    )
    .expect("rig");
    // Warm up (the first ticks fill nothing either, but keep the count to steady running).
    rig.run_until(1.2, |_| {}).expect("runs");
    let before = allocations();
    rig.run_until(2.5, |_| {}).expect("runs");
    assert_eq!(allocations() - before, 0, "allocations in 1300 ticks");
}
