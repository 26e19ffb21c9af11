//! Behaviour tests of the servo-actuated spring (thesis §4.4, App. D, Table 4.5).
//!
//! The expected values are computed here from the module's documented equations:
//! PID on the pot signal `e = G·s` (setpoint 0), PLC output clamped to ±U, armature
//! `L·di/dt = K_amp·u − R·i − K_b·ω` with `ω = −ṡ/r`, torque `T = K_m·i`, strut force
//! `F = k·s + T/r + (B/r²)·ṡ`, effective mass `J/r²` (eq. D.6–D.12).

mod common;
use common::mo;
use core::f64::consts::PI;
use sdu_model::params::ServoParams;
use sdu_model::strut::{ServoPhysical, ServoThesis, Strut};

/// Table 4.5 values, with the gains changed to values where `·`, `/` and `+` differ
/// (a pot gain of 1 would hide `G·s` vs `s/G`).
fn params() -> ServoParams {
    ServoParams {
        spring_stiffness_n_per_m: 43200.0,
        motor_damping_n_m_s_per_rad: 7.92e-4,
        motor_inertia_kg_m2: 21.4e-6,
        armature_inductance_h: 0.005,
        armature_resistance_ohm: 7.8,
        torque_constant_n_m_per_a: 0.09,
        back_emf_v_s_per_rad: 0.095,
        amplifier_gain: 4.0,
        current_limit_a: 5.0,
        plc_voltage_limit_v: 10.0,
        pot_gain_v_per_m: 3.7,
        pinion_radius_m: 0.02,
        kp: 100.0,
        ki: 10.0,
        kd: 50.0,
        derivative_filter_time_s: 0.001,
    }
}

fn close(a: f64, b: f64, what: &str) {
    let tol = 1e-9 * (1.0 + b.abs());
    assert!((a - b).abs() <= tol, "{what}: got {a}, expected {b}");
}

/// Independent outputs: (force, d_current, d_integral, d_filter, aux[torque, rpm, current]).
struct Expect {
    force: f64,
    di: f64,
    dint: f64,
    dfilt: f64,
    aux: [f64; 3],
}

fn mech(p: &ServoParams, s: f64, v: f64, i_torque: f64) -> (f64, [f64; 3]) {
    let r = p.pinion_radius_m;
    let torque = p.torque_constant_n_m_per_a * i_torque;
    // Motor speed: the pinion turns at ω = −ṡ/r; rpm = ω·60/(2π).
    let omega = -v / r;
    let rpm = omega * 60.0 / (2.0 * PI);
    let force =
        p.spring_stiffness_n_per_m * s + torque / r + p.motor_damping_n_m_s_per_rad * v / (r * r);
    (force, [torque, rpm, i_torque])
}

fn expect_thesis(p: &ServoParams, s: f64, v: f64, i: f64, integ: f64) -> Expect {
    let e = p.pot_gain_v_per_m * s;
    let e_dot = p.pot_gain_v_per_m * v;
    let u_raw = p.kp * e + p.ki * integ + p.kd * e_dot;
    let u = u_raw.max(-p.plc_voltage_limit_v).min(p.plc_voltage_limit_v);
    let omega = -v / p.pinion_radius_m;
    let di =
        (p.amplifier_gain * u - p.armature_resistance_ohm * i - p.back_emf_v_s_per_rad * omega)
            / p.armature_inductance_h;
    // Saturation of the current *signal* only.
    let i_eff = i.max(-p.current_limit_a).min(p.current_limit_a);
    let (force, aux) = mech(p, s, v, i_eff);
    Expect {
        force,
        di,
        dint: e,
        dfilt: f64::NAN,
        aux,
    }
}

fn expect_physical(p: &ServoParams, s: f64, v: f64, x: [f64; 3]) -> Expect {
    let e = p.pot_gain_v_per_m * s;
    let dd = (e - x[2]) / p.derivative_filter_time_s;
    let u_raw = p.kp * e + p.ki * x[1] + p.kd * dd;
    let lim = p.plc_voltage_limit_v;
    let u = u_raw.max(-lim).min(lim);
    let hold = (u_raw > lim && e > 0.0) || (u_raw < -lim && e < 0.0);
    let il = p.current_limit_a;
    let i = x[0].max(-il).min(il);
    let omega = -v / p.pinion_radius_m;
    let mut di =
        (p.amplifier_gain * u - p.armature_resistance_ohm * i - p.back_emf_v_s_per_rad * omega)
            / p.armature_inductance_h;
    if (i >= il && di > 0.0) || (i <= -il && di < 0.0) {
        di = 0.0;
    }
    let (force, aux) = mech(p, s, v, i);
    Expect {
        force,
        di,
        dint: if hold { 0.0 } else { e },
        dfilt: dd,
        aux,
    }
}

fn check_thesis(p: &ServoParams, s: f64, v: f64, i: f64, integ: f64) {
    let m = ServoThesis { p: *p };
    let mut dx = [f64::NAN; 2];
    let f = m.evaluate(mo(s, v), &[i, integ], &mut dx);
    let x = expect_thesis(p, s, v, i, integ);
    let at = format!("thesis s={s} v={v} i={i} I={integ}");
    close(f.force_n, x.force, &format!("{at} force"));
    close(dx[0], x.di, &format!("{at} di/dt"));
    close(dx[1], x.dint, &format!("{at} dI/dt"));
    for k in 0..3 {
        close(f.aux[k], x.aux[k], &format!("{at} aux[{k}]"));
    }
    let r = p.pinion_radius_m;
    close(
        f.inertance_kg,
        p.motor_inertia_kg_m2 / (r * r),
        &format!("{at} inertance"),
    );
}

fn check_physical(p: &ServoParams, s: f64, v: f64, xs: [f64; 3]) {
    let m = ServoPhysical { p: *p };
    let mut dx = [f64::NAN; 3];
    let f = m.evaluate(mo(s, v), &xs, &mut dx);
    let x = expect_physical(p, s, v, xs);
    let at = format!("physical s={s} v={v} x={xs:?}");
    close(f.force_n, x.force, &format!("{at} force"));
    close(dx[0], x.di, &format!("{at} di/dt"));
    close(dx[1], x.dint, &format!("{at} dI/dt"));
    close(dx[2], x.dfilt, &format!("{at} dd/dt"));
    for k in 0..3 {
        close(f.aux[k], x.aux[k], &format!("{at} aux[{k}]"));
    }
    let r = p.pinion_radius_m;
    close(
        f.inertance_kg,
        p.motor_inertia_kg_m2 / (r * r),
        &format!("{at} inertance"),
    );
}

#[test]
fn internal_state_counts_and_aux_names() {
    let p = params();
    assert_eq!(ServoThesis { p }.internal_len(), 2, "current, PID integral");
    assert_eq!(
        ServoPhysical { p }.internal_len(),
        3,
        "current, integral, filtered derivative"
    );
    let names = ["motor_torque_n_m", "motor_speed_rpm", "motor_current_a"];
    assert_eq!(ServoThesis { p }.aux_names(), names);
    assert_eq!(ServoPhysical { p }.aux_names(), names);
}

#[test]
fn at_rest_with_zero_states_everything_is_zero() {
    let p = params();
    let mut dx = [1.0; 2];
    let f = ServoThesis { p }.evaluate(mo(0.0, 0.0), &[0.0, 0.0], &mut dx);
    assert_eq!(f.force_n, 0.0);
    assert_eq!(dx, [0.0, 0.0]);
    let mut dx = [1.0; 3];
    let f = ServoPhysical { p }.evaluate(mo(0.0, 0.0), &[0.0, 0.0, 0.0], &mut dx);
    assert_eq!(f.force_n, 0.0);
    assert_eq!(dx, [0.0, 0.0, 0.0]);
}

#[test]
fn thesis_unsaturated_loop_matches_equations() {
    let p = params();
    // u = 100·3.7·0.005 + 10·0.03 + 50·3.7·0.01 = 1.85 + 0.3 + 1.85 = 4.0 V: inside ±10 V.
    for &(s, v, i, integ) in &[
        (0.005, 0.01, 1.3, 0.03),
        (-0.004, 0.012, -0.7, 0.05),
        (0.003, -0.02, 2.2, -0.04),
        (-0.002, -0.01, -3.1, -0.02),
    ] {
        check_thesis(&p, s, v, i, integ);
    }
}

#[test]
fn thesis_plc_output_saturates_both_sides() {
    let p = params();
    // Large errors: the PLC clamps at ±10 V, so the armature sees ±40 V.
    for &(s, v) in &[(0.05f64, 0.3), (-0.05, -0.3), (0.05, -0.01), (-0.05, 0.01)] {
        check_thesis(&p, s, v, 0.5, 0.0);
        let m = ServoThesis { p };
        let mut dx = [0.0; 2];
        let i = 0.5;
        m.evaluate(mo(s, v), &[i, 0.0], &mut dx);
        let u = 10.0 * s.signum();
        let di = (4.0 * u - 7.8 * i - 0.095 * (-v / 0.02)) / 0.005;
        close(dx[0], di, "saturated di/dt");
    }
}

#[test]
fn thesis_current_signal_is_clamped_but_state_is_not() {
    let p = params();
    for &i in &[6.5, -6.5, 5.0, -5.0, 4.99, -4.99] {
        check_thesis(&p, 0.002, 0.01, i, 0.0);
        let m = ServoThesis { p };
        let mut dx = [0.0; 2];
        let f = m.evaluate(mo(0.0, 0.0), &[i, 0.0], &mut dx);
        let i_eff = i.clamp(-5.0, 5.0);
        close(f.aux[2], i_eff, "clamped current signal");
        close(f.force_n, 0.09 * i_eff / 0.02, "torque / r");
        // The armature derivative still uses the unclamped state: −R·i/L.
        close(dx[0], -7.8 * i / 0.005, "di/dt from the unclamped state");
    }
}

#[test]
fn sign_conventions_compression_rate_gives_negative_motor_speed_and_damping_force() {
    let p = params();
    // Compression (ṡ > 0) drives the pinion backwards: ω = −ṡ/r.
    let mut dx = [0.0; 2];
    let f = ServoThesis { p }.evaluate(mo(0.0, 0.1), &[0.0, 0.0], &mut dx);
    let omega = -0.1 / 0.02;
    close(f.aux[1], omega * 60.0 / (2.0 * PI), "rpm");
    assert!(f.aux[1] < 0.0);
    // Motor friction resists: force (B/r²)·ṡ pushes apart in compression.
    close(f.force_n, 7.92e-4 / 4e-4 * 0.1, "viscous term");
    assert!(f.force_n > 0.0);
    // Armature: L·di/dt = K_amp·u − K_b·ω with u = kd·G·ṡ (clamped); ω < 0 in compression, so
    // the back-EMF term −K_b·ω adds to the drive.
    let u = (50.0f64 * 3.7 * 0.1).min(10.0);
    close(dx[0], (4.0 * u - 0.095 * omega) / 0.005, "di/dt");
}

#[test]
fn physical_unsaturated_loop_matches_equations() {
    let p = params();
    // e = 0.0185 V; (e − d)/τ = 0.05 V/s → u = 1.85 + 0.3 + 2.5 = 4.65 V.
    for &(s, v, x) in &[
        (0.005, 0.01, [1.3, 0.03, 0.01845]),
        (-0.004, 0.012, [-0.7, 0.05, -0.0148]),
        (0.003, -0.02, [2.2, -0.04, 0.0112]),
        (-0.002, -0.01, [-3.1, -0.02, -0.0075]),
        (0.001, 0.3, [0.0, 0.0, 0.0037]),
    ] {
        check_physical(&p, s, v, x);
    }
}

#[test]
fn physical_derivative_filter_follows_error() {
    let p = params();
    let m = ServoPhysical { p };
    let mut dx = [0.0; 3];
    // State d = e: no D action, d stays put.
    let e = 3.7 * 0.002;
    m.evaluate(mo(0.002, 0.5), &[0.0, 0.0, e], &mut dx);
    close(dx[2], 0.0, "filter at rest");
    // d below e: d rises at (e − d)/τ.
    m.evaluate(mo(0.002, 0.5), &[0.0, 0.0, 0.5 * e], &mut dx);
    close(dx[2], 0.5 * e / 0.001, "filter rate");
}

#[test]
fn physical_anti_windup_holds_only_when_saturated_in_the_same_direction() {
    let p = params();
    let m = ServoPhysical { p };
    let mut dx = [0.0; 3];
    // e > 0 and u_raw ≫ +10 V: hold.
    m.evaluate(mo(0.05, 0.0), &[0.0, 0.0, 3.7 * 0.05], &mut dx);
    assert_eq!(dx[1], 0.0);
    // e > 0 but u_raw ≪ −10 V (big negative integral): integrate (unwinds).
    m.evaluate(mo(0.001, 0.0), &[0.0, -5.0, 0.0037], &mut dx);
    close(dx[1], 0.0037, "unwinding up");
    // e < 0 and u_raw ≪ −10 V: hold.
    m.evaluate(mo(-0.05, 0.0), &[0.0, 0.0, -3.7 * 0.05], &mut dx);
    assert_eq!(dx[1], 0.0);
    // e < 0 but u_raw ≫ +10 V: integrate.
    m.evaluate(mo(-0.001, 0.0), &[0.0, 5.0, -0.0037], &mut dx);
    close(dx[1], -0.0037, "unwinding down");
    // Unsaturated, both signs: integrate.
    m.evaluate(mo(0.001, 0.0), &[0.0, 0.0, 0.0037], &mut dx);
    close(dx[1], 0.0037, "plain up");
    m.evaluate(mo(-0.001, 0.0), &[0.0, 0.0, -0.0037], &mut dx);
    close(dx[1], -0.0037, "plain down");
    for &(s, x) in &[
        (0.05, [0.0, 0.0, 0.185]),
        (0.001, [0.0, -5.0, 0.0037]),
        (-0.05, [0.0, 0.0, -0.185]),
        (-0.001, [0.0, 5.0, -0.0037]),
    ] {
        check_physical(&p, s, 0.0, x);
    }
}

#[test]
fn physical_anti_windup_boundary_is_strict() {
    // u_raw exactly at ±U (exact in binary): not saturated, the integrator runs.
    let mut p = params();
    p.pot_gain_v_per_m = 2.0;
    p.kp = 20.0;
    let m = ServoPhysical { p };
    let mut dx = [0.0; 3];
    // e = 0.5 V, kp·e = 10 V = U, D term 0 (d = e), integral 0.
    m.evaluate(mo(0.25, 0.0), &[0.0, 0.0, 0.5], &mut dx);
    assert_eq!(dx[1], 0.5, "u_raw = +U is not saturation");
    m.evaluate(mo(-0.25, 0.0), &[0.0, 0.0, -0.5], &mut dx);
    assert_eq!(dx[1], -0.5, "u_raw = −U is not saturation");
    // Just beyond: hold.
    m.evaluate(mo(0.25, 0.0), &[0.0, 0.001, 0.5], &mut dx);
    assert_eq!(dx[1], 0.0);
    m.evaluate(mo(-0.25, 0.0), &[0.0, -0.001, -0.5], &mut dx);
    assert_eq!(dx[1], 0.0);
}

#[test]
fn physical_plc_output_saturates_both_sides() {
    let p = params();
    let m = ServoPhysical { p };
    for &(s, sign) in &[(0.05, 1.0), (-0.05, -1.0)] {
        let mut dx = [0.0; 3];
        let i = 0.4;
        m.evaluate(mo(s, 0.0), &[i, 0.0, 3.7 * s], &mut dx);
        close(
            dx[0],
            (4.0 * 10.0 * sign - 7.8 * i) / 0.005,
            "saturated drive",
        );
        check_physical(&p, s, 0.05, [i, 0.0, 3.7 * s]);
    }
}

#[test]
fn physical_current_limit_both_sides() {
    let p = params();
    let m = ServoPhysical { p };
    let mut dx = [0.0; 3];
    // At +limit, pushed further (+40 V drive): derivative cut.
    let f = m.evaluate(mo(0.05, 0.0), &[5.0, 0.0, 0.185], &mut dx);
    assert_eq!(dx[0], 0.0);
    close(f.aux[2], 5.0, "current");
    // Beyond +limit (state overshoot): clamped to the limit in the torque.
    let f = m.evaluate(mo(0.0, 0.0), &[7.0, 0.0, 0.0], &mut dx);
    close(f.aux[2], 5.0, "clamped current");
    close(f.force_n, 0.09 * 5.0 / 0.02, "force from clamped current");
    // At +limit, falling (no drive): −R·i/L, not cut.
    close(dx[0], -7.8 * 5.0 / 0.005, "falling from +limit");
    // At −limit pushed further negative: cut.
    let f = m.evaluate(mo(-0.05, 0.0), &[-5.0, 0.0, -0.185], &mut dx);
    assert_eq!(dx[0], 0.0);
    close(f.aux[2], -5.0, "current");
    // Beyond −limit, rising: +R·5/L.
    let f = m.evaluate(mo(0.0, 0.0), &[-7.0, 0.0, 0.0], &mut dx);
    close(f.aux[2], -5.0, "clamped current");
    close(dx[0], 7.8 * 5.0 / 0.005, "rising from −limit");
    // Inside the limits the derivative is free both ways.
    m.evaluate(mo(0.05, 0.0), &[4.0, 0.0, 0.185], &mut dx);
    close(dx[0], (40.0 - 7.8 * 4.0) / 0.005, "inside, rising");
    m.evaluate(mo(-0.05, 0.0), &[4.0, 0.0, -0.185], &mut dx);
    close(dx[0], (-40.0 - 7.8 * 4.0) / 0.005, "inside, falling");
    m.evaluate(mo(0.05, 0.0), &[-4.0, 0.0, 0.185], &mut dx);
    close(dx[0], (40.0 + 7.8 * 4.0) / 0.005, "inside negative, rising");
    m.evaluate(mo(-0.05, 0.0), &[-4.0, 0.0, -0.185], &mut dx);
    close(
        dx[0],
        (-40.0 + 7.8 * 4.0) / 0.005,
        "inside negative, falling",
    );
    for &x in &[
        [5.0f64, 0.0, 0.185],
        [7.0, 0.0, 0.0],
        [-5.0, 0.0, -0.185],
        [-7.0, 0.0, 0.0],
        [4.0, 0.0, 0.185],
        [-4.0, 0.0, -0.185],
    ] {
        check_physical(&p, 0.05 * x[2].signum(), 0.02, x);
    }
}

#[test]
fn steady_state_current_is_drive_voltage_over_resistance() {
    // With the PLC saturated and no motion, di/dt = 0 at i = K_amp·U/R (both forms,
    // physical with a limit high enough not to interfere).
    let mut p = params();
    p.current_limit_a = 100.0;
    let i_ss = 4.0 * 10.0 / 7.8;
    let mut dx = [1.0; 2];
    ServoThesis { p }.evaluate(mo(0.05, 0.0), &[i_ss, 0.0], &mut dx);
    assert!(dx[0].abs() < 1e-9, "thesis {}", dx[0]);
    let mut dx = [1.0; 3];
    ServoPhysical { p }.evaluate(mo(0.05, 0.0), &[i_ss, 0.0, 0.185], &mut dx);
    assert!(dx[0].abs() < 1e-9, "physical {}", dx[0]);
}
