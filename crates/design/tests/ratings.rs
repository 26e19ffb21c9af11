//! The rating checks (`sdu design checks`) pass or fail for the right reason:
//!
//! - every check states its case, the demand's and the capacity's basis, and its source;
//! - for each check, a unit built so that it passes and one so that it fails (or cannot be
//!   checked), each for the stated reason — the demand and the capacity it names;
//! - the governing-case searches against a brute-force enumeration written here, over
//!   vehicles other than the thesis's;
//! - the figures found by recomputing the thesis unit independently (slip margin of the
//!   least-loaded driven wheel +172.7 %, bearing B's largest axial load 437.7 N, the
//!   rotor and gearbox inertia +8.5 % motor torque when accelerating straight).

use sdu_design::bearings::{self, static_equivalent};
use sdu_design::drive::{MotionState, drive};
use sdu_design::inputs::DesignInputs;
use sdu_design::report::{CapacityBasis, DemandBasis};
use sdu_design::{Calc, Check, DesignData, External, Method, Report, Status, run};
use sdu_model::UnitParams;
use std::f64::consts::PI;

/// A change of the thesis unit and of the design tools' own values.
type Change = fn(&mut UnitParams, &mut DesignInputs);

/// The design inputs of the thesis unit after `change` (to the unit's and the design tools'
/// values; the rotation state's yaw limits are the design inputs' copies of the
/// controller's), as the configuration builds them (`Config::design_inputs`).
fn config(change: Change) -> DesignInputs {
    let (mut u, mut d) = (UnitParams::THESIS, DesignInputs::THESIS);
    change(&mut u, &mut d);
    d.with_unit(&u)
}

/// A vehicle of `kg` and its quarter car (one truth: the configuration derives the one from
/// the other).
fn vehicle_mass(u: &mut UnitParams, kg: f64) {
    u.vehicle.mass_kg = kg;
    u.sprung_mass_kg = kg / 4.0;
}

fn checks(method: Method, change: Change) -> Report {
    let data = DesignData::embedded().expect("data");
    run(
        Calc::Checks,
        method,
        &config(change),
        &data,
        &External::default(),
    )
    .expect("checks")
}

fn check<'a>(r: &'a Report, key: &str) -> &'a Check {
    r.check(key)
        .unwrap_or_else(|| panic!("no check {key} in {:?}", keys(r)))
}

fn keys(r: &Report) -> Vec<&str> {
    r.checks.iter().map(|c| c.key.as_str()).collect()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

/// The check's verdict follows from its demand and capacity (or its note names what is
/// missing): the "right reason".
#[track_caller]
fn verdict(c: &Check, want: Status) {
    assert_eq!(c.status, want, "{c:?}");
    match want {
        Status::Pass => assert!(c.demand <= c.capacity, "{c:?}"),
        Status::Fail => assert!(c.demand > c.capacity, "{c:?}"),
        Status::NotCheckable => assert!(
            c.note.as_ref().is_some_and(|n| !n.is_empty()),
            "a not-checkable check names the missing datum: {c:?}"
        ),
    }
}

#[test]
fn every_check_states_its_case_bases_and_source() {
    let data = DesignData::embedded().expect("data");
    let inp = config(|_, _| {});
    for method in [Method::Physical, Method::Thesis] {
        for calc in Calc::ALL {
            let Ok(r) = run(calc, method, &inp, &data, &External::default()) else {
                continue;
            };
            for c in &r.checks {
                assert!(!c.case.is_empty(), "{}: {} has no case", r.calc, c.key);
                assert!(
                    !c.reference.is_empty(),
                    "{}: {} has no source",
                    r.calc,
                    c.key
                );
                let text = c.basis_text();
                assert!(text.contains(" vs "), "{text}");
            }
        }
    }
    // The pot's travel against the strut's stroke and the nominal pot voltage against the
    // PLC's range passed by construction: gone.
    let r = checks(Method::Physical, |_, _| {});
    assert!(r.check("pot.travel").is_none() && r.check("pot.plc_range_nominal").is_none());
}

#[test]
fn gearbox_torque_is_checked_only_where_its_rating_is_quoted() {
    // Thesis: 146.91 N·m at 2613 rpm input (below the 3000 rpm of the rating): FAIL; a
    // gearbox rated 150 N·m: PASS.
    let t = checks(Method::Thesis, |_, _| {});
    let c = check(&t, "gearbox.output_torque");
    verdict(c, Status::Fail);
    assert!(
        (c.demand - 146.91).abs() < 0.005 && c.case.starts_with("diagonal_accelerating"),
        "{c:?}"
    );
    assert_eq!(
        c.capacity_basis,
        CapacityBasis::RatedAt("3000 rpm input (App. R)")
    );
    assert_eq!(c.demand_basis, DemandBasis::ShortTime(2.0));
    let t = checks(Method::Thesis, |_, d| {
        d.gearbox.rated_output_torque_n_m = 150.0;
    });
    verdict(check(&t, "gearbox.output_torque"), Status::Pass);
    verdict(
        check(&t, "gearbox.output_torque_service_factor"),
        Status::Pass,
    );
    // Physical: the diagonal runs the motor at √2·1.3/0.095 rad/s × 20 = 3696 rpm, where
    // the datasheet gives no rating: not checkable, naming the speed.
    let p = checks(Method::Physical, |_, _| {});
    for key in [
        "gearbox.output_torque",
        "gearbox.output_torque_service_factor",
        "gearbox.rating_speed",
        "gearbox.thermal_power",
    ] {
        let c = check(&p, key);
        verdict(c, Status::NotCheckable);
        assert!(
            c.note.as_ref().is_some_and(|n| n.contains("3696 rpm")),
            "{c:?}"
        );
    }
    // At 1.0 m/s the diagonal needs 2843 rpm: within the rating's speed, and checked.
    let slow = checks(Method::Physical, |u, _| {
        u.vehicle.max_speed_m_s = 1.0;
    });
    verdict(check(&slow, "gearbox.output_torque"), Status::Pass);
    verdict(check(&slow, "gearbox.rating_speed"), Status::Pass);
    verdict(check(&slow, "gearbox.thermal_power"), Status::Pass);
    let weak = checks(Method::Physical, |u, d| {
        u.vehicle.max_speed_m_s = 1.0;
        d.gearbox.rated_output_torque_n_m = 20.0;
        d.gearbox.thermal_power_w = 50.0;
    });
    verdict(check(&weak, "gearbox.output_torque"), Status::Fail);
    verdict(check(&weak, "gearbox.thermal_power"), Status::Fail);
}

#[test]
fn the_motor_against_the_gearbox_selection_point_and_stall() {
    let p = checks(Method::Physical, |_, _| {});
    // The highest tested torque, 14.2 N·m at 2135 rpm (Table Q.2), × 20 × 0.82.
    let c = check(&p, "gearbox.motor_peak_torque");
    verdict(c, Status::Fail);
    assert!(close(c.demand, 14.2 * 20.0 * 0.82, 1e-12), "{}", c.demand);
    assert!(c.case.contains("2135 rpm"), "{}", c.case);
    let strong = checks(Method::Physical, |_, d| {
        d.gearbox.rated_output_torque_n_m = 250.0;
    });
    verdict(check(&strong, "gearbox.motor_peak_torque"), Status::Pass);
    // No stall torque in the motor's data; 1.1 kW is a selection point, not a rating.
    let c = check(&p, "gearbox.motor_stall_torque");
    verdict(c, Status::NotCheckable);
    assert!(c.note.as_ref().is_some_and(|n| n.contains("stall torque")));
    let c = check(&p, "gearbox.input_power");
    verdict(c, Status::NotCheckable);
    assert_eq!(c.capacity_basis, CapacityBasis::SelectionPoint);
}

#[test]
fn the_motor_and_its_controller_at_the_demand_speed_and_over_the_duty_cycle() {
    let data = DesignData::embedded().expect("data");
    let tbl = &data.motor_table;
    let p = checks(Method::Physical, |_, _| {});
    verdict(check(&p, "motor.torque_at_speed"), Status::Pass);
    verdict(check(&p, "motor.speed"), Status::Pass);
    // Accelerating in 0.3 s the diagonal needs more motor torque than the motor gives at
    // 3696 rpm.
    let c = check(
        &checks(Method::Physical, |u, _| {
            u.vehicle.accel_time_s = 0.3;
        }),
        "motor.torque_at_speed",
    )
    .clone();
    verdict(&c, Status::Fail);
    assert!(c.case.starts_with("diagonal_accelerating"), "{}", c.case);
    // At 2 m/s the diagonal needs 5686 rpm: beyond the motor's 4757 rpm.
    let fast = checks(Method::Physical, |u, _| {
        u.vehicle.max_speed_m_s = 2.0;
    });
    let c = check(&fast, "motor.speed");
    verdict(c, Status::Fail);
    assert!(close(
        c.demand,
        2f64.sqrt() * 2.0 / 0.095 * 60.0 / (2.0 * PI) * 20.0,
        1e-9
    ));
    // The supply current at the demand's own speed, recomputed here from Table Q: at the
    // diagonal's 2.55 N·m and 3696 rpm, (T·ω + losses at that torque)/48 V.
    let c = check(&p, "controller.peak_current");
    verdict(c, Status::Pass);
    let inp = config(|_, _| {});
    let d = drive(&inp, Method::Physical).expect("drive");
    let w = d.state(MotionState::DiagonalAccelerating).wheels[1];
    let t = w.motor_torque_n_m;
    let mut pts: Vec<_> = tbl
        .points
        .iter()
        .map(|p| (p.torque_n_m, p.power_in_w - p.power_out_w))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let k = pts
        .windows(2)
        .position(|x| x[0].0 <= t && t <= x[1].0)
        .expect("in the table");
    let (a, b) = (pts[k], pts[k + 1]);
    let loss = a.1 + (t - a.0) / (b.0 - a.0) * (b.1 - a.1);
    let n = w.wheel_rpm * 20.0;
    let want = (t * n * 2.0 * PI / 60.0 + loss) / 48.0;
    assert!(close(c.demand, want, 1e-9), "{} vs {want}", c.demand);
    // Far below the thesis method's 88 A of the full-throttle table at that torque.
    let th = checks(Method::Thesis, |_, _| {});
    let c = check(&th, "controller.peak_current");
    verdict(c, Status::Pass);
    assert!(c.demand < 70.0 && c.demand > 55.0, "{}", c.demand);
    // A short-time demand above the continuous 70 A has no short-time rating to meet.
    let hard = checks(Method::Physical, |u, _| {
        u.vehicle.accel_time_s = 0.4;
    });
    let c = check(&hard, "controller.peak_current");
    verdict(c, Status::NotCheckable);
    assert!(c.demand > 70.0 && c.note.as_ref().is_some_and(|n| n.contains("short-time")));
    // The RMS over the duty cycle against the continuous rating: like with like.
    let c = check(&p, "controller.current");
    verdict(c, Status::Pass);
    assert_eq!(c.demand_basis, DemandBasis::Continuous);
    let small = checks(Method::Physical, |_, d| {
        d.motor.controller_rated_current_a = 5.0;
    });
    verdict(check(&small, "controller.current"), Status::Fail);
}

/// The checks that pass for the thesis unit and fail for the weak one below.
const BOTH_WAYS: [&str; 10] = [
    "bearings.a.static",
    "bearings.b.static",
    "bearings.b.axial",
    "bearings.b.axial_locking",
    "valve.strut_pressure",
    "valve.reservoir_pressure",
    "stepper.holding_torque",
    "stepper.pull_out_at_max_rate",
    "pot.dissipation",
    "drive.slip",
];

#[test]
fn bearings_valves_stepper_pot_and_slip_each_pass_and_fail() {
    let p = checks(Method::Physical, |_, _| {});
    for key in BOTH_WAYS {
        verdict(check(&p, key), Status::Pass);
    }
    verdict(check(&p, "pot.plc_range_worst_case"), Status::Fail);
    let exact = checks(Method::Physical, |_, d| {
        d.divider.supply_tolerance_pct = 0.0;
        d.divider.resistor_tolerance_pct = 0.0;
        d.divider.sensor_resistance_tolerance_pct = 0.0;
    });
    verdict(check(&exact, "pot.plc_range_worst_case"), Status::Pass);
    let bad = checks(Method::Physical, |u, d| {
        d.bearings.radial.static_rating_n = 500.0;
        d.bearings.thrust.static_rating_n = 1000.0;
        d.bearings.thrust.dynamic_rating_n = 1000.0;
        u.pneumatics.valve_max_pressure_gauge_pa = 1e5;
        u.plunger.holding_torque_n_m = 0.01;
        d.divider.pot_rated_dissipation_w = 0.01;
        u.wheel.static_friction = 0.2;
    });
    for key in BOTH_WAYS {
        verdict(check(&bad, key), Status::Fail);
    }
}

#[test]
fn slip_is_limited_by_the_least_loaded_driven_wheel() {
    let p = checks(Method::Physical, |_, _| {});
    let c = check(&p, "drive.slip");
    // The diagonal, accelerating: FR and RL each carry (μr·m·g + m·a)/2 = 619 N along the
    // roller axis; the lighter of them has μs·N = 1688.2 N: +172.7 %.
    assert!(close(c.demand, (0.06 * 9800.0 + 650.0) / 2.0, 1e-12));
    let m = c.margin_pct.expect("margin");
    assert!((m - 172.7).abs() < 0.05, "{m}");
    assert!(c.case.starts_with("diagonal_accelerating"), "{}", c.case);
    let inp = config(|_, _| {});
    let d = drive(&inp, Method::Physical).expect("drive");
    let s = d.state(MotionState::DiagonalAccelerating);
    let lightest = [1, 2]
        .into_iter()
        .map(|k| s.wheels[k].normal_n)
        .fold(f64::INFINITY, f64::min);
    assert!(close(c.capacity, 0.7 * lightest, 1e-12));
}

#[test]
fn bearing_b_axial_checks_take_the_largest_axial_load() {
    let p = checks(Method::Physical, |_, _| {});
    // 619 N along the roller axis, its axial half 619/√2 = 437.7 N (diagonal,
    // accelerating), not the axial load of the case with the largest P0.
    for key in ["bearings.b.axial", "bearings.b.axial_locking"] {
        let c = check(&p, key);
        assert!((c.demand - 437.7).abs() < 0.05, "{}", c.demand);
        assert!(c.case.starts_with("diagonal_accelerating"), "{}", c.case);
    }
}

#[test]
fn rotor_and_gearbox_inertia_add_about_8_5_percent_when_accelerating_straight() {
    let with = drive(&config(|_, _| {}), Method::Physical).expect("drive");
    let without = drive(
        &config(|u, _| {
            u.wheel.inertia_kg_m2 = 0.0;
            u.drive.motor_rotor_inertia_kg_m2 = 0.0;
            u.drive.gearbox_inertia_kg_m2 = 0.0;
        }),
        Method::Physical,
    )
    .expect("drive");
    let f = |d: &sdu_design::drive::DriveResult| {
        d.cases
            .iter()
            .find(|c| c.state == MotionState::StraightAccelerating && c.direction == "forward")
            .expect("forward")
            .wheels[0]
            .motor_torque_n_m
    };
    let extra = f(&with) / f(&without) - 1.0;
    // Hand: (1e-3 + 1.07e-4)·20·α + 0.02·α/(20·0.82), α = 0.65/0.095, over 29.4 N·m/16.4.
    let alpha = 0.65 / 0.095;
    let base = (0.06 * 9800.0 + 650.0) / 4.0 * 0.095 / (20.0 * 0.82);
    let want = ((1.0e-3 + 1.07e-4) * 20.0 * alpha + 0.02 * alpha / (20.0 * 0.82)) / base;
    assert!(close(extra, want, 1e-9), "{extra} {want}");
    assert!((extra - 0.085).abs() < 0.005, "{extra}");
}

#[test]
fn the_rotation_state_turns_at_the_controllers_limits() {
    let inp = config(|_, _| {});
    let d = drive(&inp, Method::Physical).expect("drive");
    let r = d.state(MotionState::RotationAccelerating);
    // a + b = (1.2 + 0.8)/2 = 1 m: each wheel at 1 m × 1 rad/s / 0.095 m.
    assert!(close(r.wheel_rpm, 1.0 / 0.095 * 60.0 / (2.0 * PI), 1e-12));
    // 4·F·(a + b) = J_z·ψ̈ + μr·m·g·√(a² + b²), J_z = m·(1.6² + 1.0²)/12.
    let jz = 1000.0 * (1.6f64.powi(2) + 1.0) / 12.0;
    let f = (jz * 0.65 + 0.06 * 9800.0 * 0.6f64.hypot(0.4)) / 4.0;
    let alpha = 0.65 / 0.095;
    assert!(close(
        r.wheels[0].torque_n_m,
        f * 0.095 + 0.02 * alpha,
        1e-12
    ));
    assert_eq!(r.duration_s, Some(1.0 / 0.65));
    // The controller's limit moves the state.
    let slow = drive(
        &config(|_, d| {
            d.vehicle.yaw_rate_rad_s = 0.5;
        }),
        Method::Physical,
    )
    .expect("drive");
    let s = slow.state(MotionState::RotationConstant);
    assert!(close(s.wheel_rpm, 0.5 / 0.095 * 60.0 / (2.0 * PI), 1e-12));
}

/// A brute-force enumeration over every drive case, wheel and sign, written here, finds
/// the same governing demands as the checks — over vehicles other than the thesis's.
#[test]
fn governing_cases_match_a_brute_force_enumeration() {
    let data = DesignData::embedded().expect("data");
    let vehicles: [Change; 5] = [
        |_, _| {},
        |u, _| {
            u.vehicle.cg_height_m = 0.9;
            u.vehicle.track_m = 0.5;
        },
        |u, _| {
            u.vehicle.wheelbase_m = 0.6;
            u.vehicle.accel_time_s = 1.0;
        },
        |u, d| {
            vehicle_mass(u, 1800.0);
            u.vehicle.max_speed_m_s = 0.8;
            d.vehicle.yaw_accel_rad_s2 = 3.0;
        },
        |u, d| {
            u.vehicle.cg_height_m = 0.05;
            u.vehicle.track_m = 1.6;
            d.vehicle.roller_rolling_friction = 0.3;
        },
    ];
    for (i, change) in vehicles.into_iter().enumerate() {
        let inp = config(change);
        let d = drive(&inp, Method::Physical).expect("drive");
        // Every motion and phase is among the cases.
        for (state, dir) in [
            (MotionState::StraightConstant, "forward"),
            (MotionState::StraightConstant, "lateral"),
            (MotionState::StraightAccelerating, "forward"),
            (MotionState::StraightAccelerating, "lateral"),
            (MotionState::DiagonalConstant, "diagonal"),
            (MotionState::DiagonalAccelerating, "diagonal"),
            (MotionState::RotationConstant, "rotation"),
            (MotionState::RotationAccelerating, "rotation"),
        ] {
            assert!(
                d.cases
                    .iter()
                    .any(|c| c.state == state && c.direction == dir),
                "{state:?} {dir}"
            );
        }
        let r = run(
            Calc::Checks,
            Method::Physical,
            &inp,
            &data,
            &External::default(),
        )
        .expect("checks");
        let mut min_slip = f64::INFINITY;
        let mut max_torque: f64 = 0.0;
        let (mut max_a, mut max_b, mut max_axial): (f64, f64, f64) = (0.0, 0.0, 0.0);
        let g = &inp.bearings;
        for c in &d.cases {
            for w in &c.wheels {
                if w.traction_n > 0.0 {
                    min_slip = min_slip.min(w.friction_limit_n / w.traction_n);
                }
                max_torque = max_torque.max(w.torque_n_m);
                for sd in [1.0, -1.0] {
                    for ss in [1.0, -1.0] {
                        let l = bearings::loads(
                            sd * w.drive_force_n,
                            w.normal_n,
                            ss * w.thrust_n,
                            inp.unit.wheel.radius_m,
                            g.wheel_plane_from_a_m,
                            g.spacing_m,
                        );
                        max_a = max_a.max(static_equivalent(l.a_radial(), 0.0));
                        max_b = max_b.max(static_equivalent(l.b_radial(), l.b[2].abs()));
                        max_axial = max_axial.max(l.b[2].abs());
                    }
                }
            }
        }
        let slip = check(&r, "drive.slip");
        assert!(
            close(slip.capacity / slip.demand, min_slip, 1e-12),
            "vehicle {i}"
        );
        assert!(close(
            check(&r, "gearbox.output_torque").demand,
            max_torque,
            1e-12
        ));
        assert!(
            close(check(&r, "bearings.a.static").demand, max_a, 1e-12),
            "vehicle {i}"
        );
        assert!(
            close(check(&r, "bearings.b.static").demand, max_b, 1e-12),
            "vehicle {i}"
        );
        assert!(
            close(check(&r, "bearings.b.axial").demand, max_axial, 1e-12),
            "vehicle {i}"
        );
    }
}
