//! Behaviour tests of the oleo-pneumatic strut (thesis §4.6, App. H, Table 4.7; SPEC §2.4),
//! expected values computed from the module's documented equations.

mod common;
use common::{close, mo};
use core::f64::consts::PI;
use sdu_model::params::{OilParams, OleoParams};
use sdu_model::strut::oleo::{thesis_shock_loss_coefficient, trend_line};
use sdu_model::strut::{OleoPhysical, OleoThesis, Strut};

const W_N: f64 = 2450.0;
const ATM: f64 = 101_325.0;

fn table_4_7() -> (OleoParams, OilParams) {
    (
        OleoParams {
            polytropic_exponent: 1.2,
            ..OleoParams::THESIS
        },
        OilParams::THESIS,
    )
}

#[test]
fn trend_line_recovers_a_straight_line_and_the_odd_least_squares_slope() {
    let (g, y) = trend_line(|v| 3.2 * v + 1.7, 2.0, 101);
    close(g, 3.2, "slope");
    close(y, 1.7, "intercept");
    // v|v| over a symmetric grid: slope Σv·f/Σv², zero intercept.
    let n = 11;
    let (mut svf, mut svv) = (0.0, 0.0);
    for i in 0..n {
        let v = -1.5 + 3.0 * i as f64 / (n - 1) as f64;
        svf += v * v * v.abs();
        svv += v * v;
    }
    let (g, y) = trend_line(|v| v * v.abs(), 1.5, n);
    close(g, svf / svv, "odd slope");
    assert!(y.abs() < 1e-12, "intercept {y}");
}

#[test]
fn shock_loss_coefficient_is_contraction_plus_squared_expansion() {
    let (mut p, _) = table_4_7();
    p.orifice_radius_m = 0.012; // a ratio far enough from 0 that every term shows
    let ratio = (0.012f64 / 0.035).powi(2);
    let expansion = 1.05 * (1.0 - ratio).powi(2);
    close(
        thesis_shock_loss_coefficient(&p),
        -0.609 * ratio + expansion * expansion,
        "K_L",
    );
}

#[test]
fn thesis_force_and_pressures_follow_eq_h58() {
    let t = OleoThesis {
        p1_gauge_pa: 6.37e5,
        inner_area_m2: PI * 0.035 * 0.035,
        stiffness_n_per_m: 81_700.0,
        damping_n_s_per_m: 2300.0,
        grad_shock_n_s_per_m: 2000.0,
        grad_friction_n_s_per_m: 300.0,
        constant_n: 37.0,
        inertance_kg: 12.5,
        piston_m2: PI * 0.045 * 0.045,
        relief: Default::default(),
    };
    assert_eq!(t.static_pressure_gauge_pa(), Some(6.37e5));
    for &(s, v) in &[(0.01, 0.3), (-0.012, 0.2), (0.004, -0.5), (-0.003, -0.1)] {
        let f = t.evaluate(mo(s, v), &[], &mut []);
        let spring = 81_700.0 * s;
        let force = spring + 37.0 + 2300.0 * v;
        close(f.force_n, force, "force");
        close(f.inertance_kg, 12.5, "inertance");
        close(
            f.pressure_gauge_pa.expect("present"),
            6.37e5 + force / t.inner_area_m2,
            "pressure",
        );
        close(f.pressure_area_m2, t.inner_area_m2, "area");
        close(
            f.gas_pressure_gauge_pa.expect("present"),
            6.37e5 + spring / t.inner_area_m2,
            "gas",
        );
    }
}

/// The physical force from SPEC §2.4 at deviation `s` and rate `v`.
fn physical_force(p: &OleoParams, oil: &OilParams, s: f64, v: f64) -> (f64, f64, f64) {
    let a_out = PI * p.outer_radius_m.powi(2);
    let a_in = PI * p.inner_radius_m.powi(2);
    let a_o = PI * p.orifice_radius_m.powi(2) * p.orifice_opening;
    let p0 = W_N / a_out + ATM;
    let l = (p.gas_column_m - a_out / a_in * s).max(1e-3 * p.gas_column_m);
    let p_gas = p0 * (p.gas_column_m / l).powf(p.polytropic_exponent);
    let q = a_out * v;
    let rho = oil.density_kg_m3;
    let d = 2.0 * (a_o / PI).sqrt();
    let dp = rho * q * q.abs() / (2.0 * p.discharge_coefficient.powi(2) * a_o * a_o)
        + 128.0 * rho * oil.kinematic_viscosity_m2_s * p.orifice_length_m * q / (PI * d.powi(4));
    let friction = p.seal_friction_n * (v / p.friction_smoothing_velocity_m_s).tanh();
    let s_abs = p.static_stroke_m + s;
    let s_max = p
        .stroke_max_m
        .min(p.static_stroke_m + p.gas_column_m * a_in / a_out);
    let stop = if s_abs < 0.0 {
        (p.end_stop_stiffness_n_per_m * s_abs + p.end_stop_damping_n_s_per_m * v).min(0.0)
    } else if s_abs > s_max {
        (p.end_stop_stiffness_n_per_m * (s_abs - s_max) + p.end_stop_damping_n_s_per_m * v).max(0.0)
    } else {
        0.0
    };
    (
        (p_gas + dp - p0) * a_out + friction + stop,
        p_gas,
        p_gas + dp,
    )
}

#[test]
fn physical_force_pressures_and_aux_follow_spec_2_4() {
    let (p, oil) = table_4_7();
    let o = OleoPhysical::new(&p, &oil, W_N, ATM);
    let a_out = PI * 0.045 * 0.045;
    close(
        o.static_pressure_gauge_pa().expect("present"),
        W_N / a_out,
        "static gauge",
    );
    assert_eq!(o.aux_names(), ["absolute_stroke_m", "orifice_opening", ""]);
    // Inside the travel, in the top-out stop (s_abs < 0) and in the compression stop,
    // moving both ways (friction and stop force add).
    for &(s, v) in &[
        (0.01, 0.05),
        (-0.01, -0.05),
        (0.0, 0.001),
        (-0.027, -0.01),
        (-0.027, 0.003),
        (0.0185, 0.004),
        (0.0185, -0.001),
    ] {
        let f = o.evaluate(mo(s, v), &[], &mut []);
        let (force, p_gas, p_ch) = physical_force(&p, &oil, s, v);
        let at = format!("s={s} v={v}");
        close(f.force_n, force, &format!("{at} force"));
        close(
            f.gas_pressure_gauge_pa.expect("present"),
            p_gas - ATM,
            &format!("{at} gas"),
        );
        close(
            f.pressure_gauge_pa.expect("present"),
            p_ch - ATM,
            &format!("{at} chamber"),
        );
        close(
            f.aux[0],
            p.static_stroke_m + s,
            &format!("{at} absolute stroke"),
        );
        close(f.aux[1], p.orifice_opening, "opening");
        let s_abs = p.static_stroke_m + s;
        assert_eq!(
            f.end_stop,
            !(0.0..=0.025 + 0.03 * (0.035f64 / 0.045).powi(2)).contains(&s_abs)
        );
        close(f.min_pressure_gauge_pa, 2000.0 - ATM, "vapour clamp");
    }
    // At rest the strut is in equilibrium: no force, the gas at the static pressure.
    let f = o.evaluate(mo(0.0, 0.0), &[], &mut []);
    assert_eq!(f.force_n, 0.0);
    close(
        f.gas_pressure_gauge_pa.expect("present"),
        W_N / a_out,
        "rest gas",
    );
}

#[test]
fn physical_events_are_the_two_stop_distances() {
    let (p, oil) = table_4_7();
    let o = OleoPhysical::new(&p, &oil, W_N, ATM);
    let s_max = 0.025 + 0.03 * (0.035f64 / 0.045).powi(2);
    let mut out = [f64::NAN; 3];
    assert_eq!(o.events(mo(0.007, 0.2), &mut out), 2);
    close(out[0], 0.025 + 0.007, "top-out distance");
    close(out[1], s_max - 0.032, "compression distance");
    // Zero crossings at the stops.
    o.events(mo(-0.025, 0.0), &mut out);
    close(out[0], 0.0, "at top-out");
    o.events(mo(s_max - 0.025, 0.0), &mut out);
    assert!(out[1].abs() < 1e-15);
    // Room for exactly two values is enough; fewer gives none.
    let mut two = [f64::NAN; 2];
    assert_eq!(o.events(mo(0.0, 0.0), &mut two), 2);
    close(two[0], 0.025, "two");
    let mut one = [f64::NAN; 1];
    assert_eq!(o.events(mo(0.0, 0.0), &mut one), 0);
    assert!(one[0].is_nan(), "nothing written");
}
