//! The physical method against hand derivations written here, and the configuration
//! changing the answers (another vehicle, computed from the formulas in the test).

use sdu_design::drive::{MotionState, drive, normal_forces};
use sdu_design::inputs::DesignInputs;
use sdu_design::{Calc, DesignData, External, Method, Status, run};
use sdu_model::UnitParams;
use std::f64::consts::{FRAC_1_SQRT_2, PI};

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

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

#[test]
fn a_vehicle_at_rest_stands_on_its_static_loads() {
    // A nanometre per second: rest in all but name (0 is outside the declared
    // `vehicle.max_speed_m_s` range, which the library applies as the loader does).
    let mut inp = config(|u, d| {
        u.vehicle.max_speed_m_s = 1e-9;
        d.vehicle.yaw_rate_rad_s = 0.0;
    });
    let d = drive(&inp, Method::Physical).expect("drive");
    for s in &d.states {
        assert!(s.wheel_rpm.abs() < 1e-6, "{:?}", s.state);
        // At rest the normal forces are the static quarter loads.
        assert!(s.wheels.iter().all(|w| close(w.normal_n, 2450.0, 1e-9)));
    }
    inp.unit.vehicle.max_speed_m_s = 0.0;
    let e = drive(&inp, Method::Physical).expect_err("outside the declaration");
    assert!(e.to_string().contains("`vehicle.max_speed_m_s` = 0"), "{e}");
}

#[test]
fn torque_is_linear_in_mass_at_fixed_acceleration() {
    // Without the wheel's own spin inertia (which does not scale with the vehicle).
    let a = config(|u, _| {
        u.wheel.inertia_kg_m2 = 0.0;
    });
    let b = config(|u, _| {
        u.wheel.inertia_kg_m2 = 0.0;
        vehicle_mass(u, 2500.0);
    });
    let da = drive(&a, Method::Physical).expect("a");
    let db = drive(&b, Method::Physical).expect("b");
    for (x, y) in da.cases.iter().zip(&db.cases) {
        assert!(
            close(y.wheel_torque_n_m, 2.5 * x.wheel_torque_n_m, 1e-12),
            "{:?}",
            x.state
        );
    }
    // The spin inertia adds J·α at the wheel shaft and (J_rotor + J_gearbox)·i·α at the
    // motor, α the wheel's angular acceleration: a/r straight, √2·a/r diagonal.
    let full = drive(&config(|_, _| {}), Method::Physical).expect("with inertia");
    let (jw, jm, i, eta, r, acc) = (0.02, 1.0e-3 + 1.07e-4, 20.0, 0.82, 0.095, 1.3 / 2.0);
    for (s, alpha) in [
        (MotionState::StraightAccelerating, acc / r),
        (MotionState::DiagonalAccelerating, 2f64.sqrt() * acc / r),
    ] {
        let (x, y) = (da.state(s), full.state(s));
        let k = y.reported_wheel;
        assert!(close(
            y.wheel_torque_n_m,
            x.wheel_torque_n_m + jw * alpha,
            1e-12
        ));
        assert!(close(
            y.wheels[k].motor_torque_n_m,
            y.wheels[k].torque_n_m / (i * eta) + jm * i * alpha,
            1e-12
        ));
    }
}

#[test]
fn load_transfer_sums_to_the_weight_and_matches_the_moment_balance() {
    let inp = config(|_, _| {});
    let v = &inp.unit.vehicle;
    let (ax, ay) = (0.7, -0.4);
    let n = normal_forces(&inp.unit, ax, ay);
    let w = v.mass_kg * inp.unit.gravity_m_s2;
    assert!(close(n.iter().sum::<f64>(), w, 1e-14));
    // Pitch: (rear − front)·L/2·2 = m·a_x·h  →  (N_RL + N_RR − N_FL − N_FR)·L/2 = m·a_x·h.
    let pitch = (n[2] + n[3] - n[0] - n[1]) * v.wheelbase_m / 2.0;
    assert!(close(pitch, v.mass_kg * ax * v.cg_height_m, 1e-12));
    // Roll: accelerating to the right (a_y < 0) loads the left wheels.
    let roll = (n[0] + n[2] - n[1] - n[3]) * v.track_m / 2.0;
    assert!(close(roll, -v.mass_kg * ay * v.cg_height_m, 1e-12));
    // And in the drive states.
    for s in &drive(&inp, Method::Physical).expect("drive").states {
        assert!(close(
            s.wheels.iter().map(|w| w.normal_n).sum::<f64>(),
            w,
            1e-13
        ));
    }
}

#[test]
fn diagonal_acceleration_by_hand() {
    let inp = config(|_, _| {});
    let d = drive(&inp, Method::Physical).expect("drive");
    let s = d.state(MotionState::DiagonalAccelerating);
    // m = 1000, g = 9.8, μr = 0.06, a = 1.3/2; two driven wheels share μr·m·g + m·a along
    // their roller axes; torque = share·cos 45°·r; wheel speed √2·v/r.
    // Plus the wheel's spin inertia 0.02 kg·m² at α = √2·a/r.
    let share = (0.06 * 1000.0 * 9.8 + 1000.0 * 0.65) / 2.0;
    let alpha = 2f64.sqrt() * 0.65 / 0.095;
    assert!(close(
        s.wheel_torque_n_m,
        share * FRAC_1_SQRT_2 * 0.095 + 0.02 * alpha,
        1e-12
    ));
    assert!(close(
        s.wheel_rpm,
        2f64.sqrt() * 1.3 / 0.095 * 60.0 / (2.0 * PI),
        1e-12
    ));
    // Idle wheels (FL, RR) are held against their rollers' rolling resistance: the
    // in-plane half μr·N·cos 45° at the radius (μr of the rollers, 0.06 by default);
    // driven FR, RL each the same torque.
    for k in [0, 3] {
        let w = s.wheels[k];
        assert!(!w.driving);
        assert!(close(
            w.torque_n_m,
            0.06 * w.normal_n * FRAC_1_SQRT_2 * 0.095,
            1e-12
        ));
    }
    // About 9.9 N·m at the static quarter load.
    assert!((0.06 * 2450.0 * FRAC_1_SQRT_2 * 0.095 - 9.88).abs() < 0.01);
    assert!(s.wheels[1].driving && s.wheels[2].driving);
    assert!(close(s.wheels[1].torque_n_m, s.wheels[2].torque_n_m, 1e-12));
    // The rollers' coefficient is its own key: doubling it doubles the holding torque.
    let rr = drive(
        &config(|_, d| {
            d.vehicle.roller_rolling_friction = 0.12;
        }),
        Method::Physical,
    )
    .expect("drive");
    let h = rr.state(MotionState::DiagonalAccelerating).wheels[0];
    assert!(close(h.torque_n_m, 2.0 * s.wheels[0].torque_n_m, 1e-12));
    // The thesis's demand (static friction of the idle wheels) is 3.5× ours:
    let t = drive(&inp, Method::Thesis).expect("thesis");
    let ts = t.state(MotionState::DiagonalAccelerating);
    assert!(ts.wheel_torque_n_m > 3.0 * s.wheel_torque_n_m);
}

#[test]
fn slip_is_flagged_when_traction_exceeds_the_friction_limit() {
    let data = DesignData::embedded().expect("data");
    // μs = 0.1: the driven wheel's contact force 619 N (hand: (588 + 650)/2) exceeds
    // 0.1·N ≈ 249 N.
    let inp = config(|u, _| {
        u.wheel.static_friction = 0.1;
    });
    let r = run(
        Calc::Drive,
        Method::Physical,
        &inp,
        &data,
        &External::default(),
    )
    .expect("drive");
    let c = r.check("diagonal_accelerating.slip.fr").expect("check");
    assert_eq!(c.status, Status::Fail);
    assert!(close(c.demand, 619.0, 1e-12));
    let ok = run(
        Calc::Drive,
        Method::Physical,
        &config(|_, _| {}),
        &data,
        &External::default(),
    )
    .expect("drive");
    assert!(ok.checks.iter().all(|c| c.status == Status::Pass));
}

#[test]
fn another_vehicle_changes_the_answers() {
    // 2000 kg, 1.0 m/s, 3 s (N = 2000·9.8/4 = 4900 N, a = 1/3 m/s²).
    let inp = config(|u, _| {
        vehicle_mass(u, 2000.0);
        u.vehicle.max_speed_m_s = 1.0;
        u.vehicle.accel_time_s = 3.0;
    });
    let data = DesignData::embedded().expect("data");
    let n = 2000.0 * 9.8 / 4.0;
    let a = 1.0 / 3.0;
    let r = 0.095;
    // Thesis method, eq. I.1, I.7, I.40–I.49.
    let t = run(
        Calc::Drive,
        Method::Thesis,
        &inp,
        &data,
        &External::default(),
    )
    .expect("t");
    let rpm = 1.0 / r * 60.0 / (2.0 * PI);
    assert!(close(
        t.num("straight_constant.wheel_rpm").expect("rpm"),
        rpm,
        1e-12
    ));
    let t_sc = 0.06 * n * r;
    assert!(close(
        t.num("straight_constant.wheel_torque").expect("t"),
        t_sc,
        1e-12
    ));
    let t_sa = (4.0 * 0.06 * n + 2000.0 * a) / 4.0 * r;
    assert!(close(
        t.num("straight_accelerating.wheel_torque").expect("t"),
        t_sa,
        1e-12
    ));
    let t_da = (2.0 * 0.7 * n + 2.0 * 0.06 * n + 2000.0 * a) / 2.0 * FRAC_1_SQRT_2 * r;
    assert!(close(
        t.num("diagonal_accelerating.wheel_torque").expect("t"),
        t_da,
        1e-12
    ));
    assert!(close(
        t.num("diagonal_accelerating.duration").expect("d"),
        3.0,
        0.0
    ));
    // Physical: straight accelerating, equal shares; diagonal √2·v/r.
    let p = run(
        Calc::Drive,
        Method::Physical,
        &inp,
        &data,
        &External::default(),
    )
    .expect("p");
    // The wheel's spin inertia 0.02 kg·m² at α = a/r (straight), √2·a/r (diagonal).
    let p_sa = (0.06 * 2000.0 * 9.8 + 2000.0 * a) / 4.0 * r + 0.02 * a / r;
    assert!(close(
        p.num("straight_accelerating.wheel_torque").expect("t"),
        p_sa,
        1e-12
    ));
    let p_da =
        (0.06 * 2000.0 * 9.8 + 2000.0 * a) / 2.0 * FRAC_1_SQRT_2 * r + 0.02 * 2f64.sqrt() * a / r;
    assert!(close(
        p.num("diagonal_accelerating.wheel_torque").expect("t"),
        p_da,
        1e-12
    ));
    // Downstream: Table 5.6 at ratio 20 (thesis: the rounded design point / 20).
    let g = run(
        Calc::Gearbox,
        Method::Thesis,
        &inp,
        &data,
        &External::default(),
    )
    .expect("g");
    let t20 = (t_da * 100.0).round() / 100.0 / 20.0;
    assert!(close(
        g.num("ratio_20.motor_torque").expect("t"),
        t20,
        1e-12
    ));
    // Physical gearbox: T/(i·η), η = 0.82.
    let gp = run(
        Calc::Gearbox,
        Method::Physical,
        &inp,
        &data,
        &External::default(),
    )
    .expect("g");
    assert!(close(
        gp.num("ratio_20.motor_torque").expect("t"),
        p_da / (20.0 * 0.82),
        1e-12
    ));
}

#[test]
fn invalid_inputs_are_errors_naming_the_key() {
    let data = DesignData::embedded().expect("data");
    let mut inp = config(|_, _| {});
    inp.unit.wheel.radius_m = 0.0;
    let e = run(
        Calc::Drive,
        Method::Physical,
        &inp,
        &data,
        &External::default(),
    )
    .expect_err("zero radius");
    assert!(e.to_string().contains("unit.wheel_radius_m"), "{e}");
    let mut inp = config(|_, _| {});
    inp.unit.vehicle.mass_kg = -5.0;
    let e = run(
        Calc::Checks,
        Method::Thesis,
        &inp,
        &data,
        &External::default(),
    )
    .expect_err("negative mass");
    assert!(
        e.to_string().contains("vehicle.mass_kg") && e.to_string().contains("0 < value <= 100000"),
        "{e}"
    );
}

#[test]
fn physical_gearbox_hydraulic_cv_stepper_divider_by_hand() {
    let inp = config(|_, _| {});
    let data = DesignData::embedded().expect("data");
    let ext = External::default();
    let d = drive(&inp, Method::Physical).expect("drive");
    let t = d.worst().wheel_torque_n_m;
    let n = d.max_rpm();
    // Hydraulic: p = 2π·T/(V·e), q = V·n.
    let h = run(Calc::Hydraulic, Method::Physical, &inp, &data, &ext).expect("h");
    let p = 2.0 * PI * t / (89e-6 * 0.7);
    assert!(close(h.num("general.pressure").expect("p"), p / 1e5, 1e-12));
    assert!(close(
        h.num("general.flow").expect("q"),
        89e-6 * n * 1000.0,
        1e-12
    ));
    // CV joint, level at mid-travel: h = (S/2)/sin(max), x = h·cos(max).
    let cv = run(Calc::CvJoint, Method::Physical, &inp, &data, &ext).expect("cv");
    let hh = 10.0 / 22.5f64.to_radians().sin();
    assert!(close(cv.num("rod_length_max").expect("h"), hh, 1e-12));
    assert!(close(
        cv.num("rod_length_difference").expect("d"),
        hh * (1.0 - 22.5f64.to_radians().cos()),
        1e-12
    ));
    // Stepper: Shigley with π·d_m − f·l, load = drag + weights + p_static·A_rod.
    let s = run(Calc::Stepper, Method::Physical, &inp, &data, &ext).expect("s");
    let drag = 1.1 * 0.5 * 868.0 * 9.0 * PI * 0.024f64.powi(2) / 4.0;
    // The gas (and oil) pressure at rest carries the load on the 45 mm outer bore (SPEC §2.4).
    let p_static = 250.0 * 9.8 / (PI * 0.045f64.powi(2));
    let load = drag + (0.086 + 0.12) * 9.8 + p_static * PI * 0.005f64.powi(2) / 4.0;
    let dm = 0.009;
    let torque = load * dm / 2.0 * (0.002 + PI * 0.35 * dm) / (PI * dm - 0.35 * 0.002);
    assert!(close(s.num("total_force").expect("F"), load, 1e-12));
    assert!(close(s.num("motor_torque").expect("T"), torque, 1e-12));
    // Divider worst case high: 24·1.05 · 1150 / (1400·0.99 + 1150).
    let dv = run(Calc::Divider, Method::Physical, &inp, &data, &ext).expect("dv");
    let vmax = 24.0 * 1.05 * 1150.0 / (1400.0 * 0.99 + 1150.0);
    assert!(close(dv.num("v_out_max").expect("v"), vmax, 1e-12));
}

#[test]
fn orifice_damping_ratio_by_hand_and_the_sized_orifice() {
    let inp = config(|_, _| {});
    let data = DesignData::embedded().expect("data");
    let r = run(
        Calc::Orifice,
        Method::Physical,
        &inp,
        &data,
        &External::default(),
    )
    .expect("o");
    // Hand (SPEC §2.4): A_p = A_outer = π·0.045² carries the load and pushes the oil, the gas
    // sits under A_inner = π·0.035²; p_abs = 250·9.8/A_p + 101325, k = p_abs·A_p²/(A_inner·0.03)
    // (isothermal; the floating piston moves A_p/A_inner per unit stroke),
    // at v = 2 m/s: c = ρ·A_p³/(2·Cd²·A_o²)·v + A_p²·128·μ·l/(π·d⁴).
    let ap = PI * 0.045f64.powi(2);
    let a_gas = PI * 0.035f64.powi(2);
    let k = (250.0 * 9.8 / ap + 101_325.0) * ap * ap / (a_gas * 0.03);
    let ao = PI * 0.0025f64.powi(2);
    let mu = 868.0 * 32.2e-6;
    let c = 868.0 * ap.powi(3) / (2.0 * 0.49 * ao * ao) * 2.0
        + ap * ap * 128.0 * mu * 0.01 / (PI * 0.005f64.powi(4));
    let zeta = c / (2.0 * (k * 250.0).sqrt());
    assert!(close(r.num("gas_rate").expect("k"), k, 1e-6));
    // The body mode on it: √(k/m)/(2π) ≈ 4.16 Hz (3.10 Hz with the load on A_inner).
    let f = (k / 250.0).sqrt() / (2.0 * PI);
    assert!(close(r.num("natural_frequency").expect("f"), f, 1e-6));
    assert!((f - 4.16).abs() < 0.01, "{f}");
    assert!(close(
        r.num("thesis_orifice.damping_ratio_at_vmax").expect("z"),
        zeta,
        1e-6
    ));
    // The 5 mm orifice is far off: ζ ≈ 91 at 2 m/s against a 0.2–0.4 band.
    assert!(zeta > 50.0, "{zeta}");
    assert_eq!(
        r.check("thesis_orifice.zeta_at_vmax").map(|c| c.status),
        Some(Status::Fail)
    );
    // The recommended full-open orifice gives the mid-band ζ = 0.3 at 2 m/s.
    let z = r.num("sized.damping_ratio_check").expect("z");
    assert!((z - 0.3).abs() < 1e-9, "{z}");
    // Quadratic-dominated: the area needed scales ≈ √v, so min/full ≈ √(0.05/2) = 0.158.
    let f = r.num("sized.area_fraction_needed").expect("f");
    assert!((f - (0.05f64 / 2.0).sqrt()).abs() < 0.01, "{f}");
    assert_eq!(
        r.check("plunger.area_range").map(|c| c.status),
        Some(Status::Pass)
    );
}

#[test]
fn bearing_physical_case_includes_the_adverse_thrust_sign() {
    let inp = config(|_, _| {});
    let data = DesignData::embedded().expect("data");
    let r = run(
        Calc::Bearings,
        Method::Physical,
        &inp,
        &data,
        &External::default(),
    )
    .expect("b");
    // Hand for the governing B case (straight accelerating, lateral, FR: N = 2450 + 162.5,
    // drive = thrust = 309.5 N, thrust sign adverse): B_y = −(rad·F_slip + d·F_g)/L.
    let (fd, fg, fs): (f64, f64, f64) = (309.5, 2450.0 + 1000.0 * 0.65 * 0.4 / (2.0 * 0.8), 309.5);
    let by = -(0.095 * fs + 0.221 * fg) / 0.28;
    let bx = -0.221 * fd / 0.28;
    assert!(close(r.num("b.force_y").expect("by"), by, 1e-12));
    assert!(close(r.num("b.radial").expect("br"), bx.hypot(by), 1e-12));
}

#[test]
fn the_library_holds_its_inputs_to_the_declared_ranges_and_the_units_values() {
    let data = DesignData::embedded().expect("data");
    let ext = External::default();
    // A design value outside its declaration, built in code (no loader involved).
    let mut inp = config(|_, _| {});
    inp.hydraulic.efficiency = 1.5;
    let e = run(Calc::Hydraulic, Method::Physical, &inp, &data, &ext).expect_err("e > 1");
    assert!(
        e.to_string().contains(
            "`design.hydraulic.efficiency` = 1.5 [-] is not allowed; allowed: 0 < value <= 1"
        ),
        "{e}"
    );
    // A gearbox rating is named by its full key.
    let mut inp = config(|_, _| {});
    inp.gearbox.service_factor = 0.0;
    let e = run(Calc::Gearbox, Method::Physical, &inp, &data, &ext).expect_err("zero");
    assert!(
        e.to_string().contains("`drive.gearbox.service_factor` = 0"),
        "{e}"
    );
    // A value the design tools share with the twin is the unit's own: a change of it is a
    // change of the unit.
    let mut inp = config(|_, _| {});
    inp.unit.drive.gearbox_ratio = 25.0;
    run(Calc::Gearbox, Method::Physical, &inp, &data, &ext).expect("one ratio");
}

#[test]
fn a_shared_value_outside_the_units_declaration_is_refused_by_its_key() {
    let inp = config(|_, _| {});
    inp.validate().expect("the default is consistent");
    type Field = fn(&mut UnitParams) -> &mut f64;
    let shared: [(&str, Field); 5] = [
        ("vehicle.mass_kg", |u| &mut u.vehicle.mass_kg),
        ("unit.wheel_radius_m", |u| &mut u.wheel.radius_m),
        ("drive.gearbox.ratio", |u| &mut u.drive.gearbox_ratio),
        ("drive.motor.voltage_v", |u| &mut u.drive.motor_voltage_v),
        ("pot.travel_m", |u| &mut u.pot.travel_m),
    ];
    for (key, field) in shared {
        let mut d = inp;
        *field(&mut d.unit) = -1.0;
        let e = d.validate().expect_err(key).to_string();
        assert!(e.starts_with(&format!("`{key}` = -1")), "{key}: {e}");
    }
}
