//! Behaviour tests of the actuated oleo strut (SPEC §2.4, §2.5; thesis §4.6, §7.2.1):
//! gas mass and pressure as states, fill and vent valves, the plunger's orifice opening.
//! Expected values from the module's documented equations:
//! `V = A_inner·(L − r·s_abs)`, `V̇ = −A_outer·ṡ`, `T_g = p·V/(m·R)`,
//! `dp/dt = (n/V)·(R·T_in·ṁ_in − R·T_g·ṁ_out) − n·p·V̇/V`.

mod common;
use common::{close, mo};
use core::f64::consts::PI;
use sdu_model::params::{OilParams, OleoParams};
use sdu_model::pneumatics::{Iso6358, R_AIR_J_PER_KG_K, Reservoir};
use sdu_model::strut::actuated::{RestStop, compression_stop_m, end_stop};
use sdu_model::strut::{ActuatedOleo, PneumaticParams, Strut};

const W_N: f64 = 2450.0;
const ATM: f64 = 101_325.0;
const T_K: f64 = 300.0;

fn oleo() -> OleoParams {
    OleoParams {
        polytropic_exponent: 1.25,
        orifice_opening: 0.6,
        ..OleoParams::THESIS
    }
}

fn oil() -> OilParams {
    OilParams::THESIS
}

fn pn() -> PneumaticParams {
    PneumaticParams {
        temperature_k: T_K,
        fill: Iso6358::from_nominal_flow(170.0, 0.3, ATM),
        vent: Iso6358::from_nominal_flow(120.0, 0.25, ATM),
        reservoir: Reservoir {
            volume_m3: 0.005,
            temperature_k: T_K,
        },
        reservoir_gauge_pa: 12e5,
    }
}

fn strut() -> ActuatedOleo {
    ActuatedOleo::new(&oleo(), &oil(), &pn(), W_N, ATM)
}

fn a_out() -> f64 {
    PI * 0.045 * 0.045
}
fn a_in() -> f64 {
    PI * 0.035 * 0.035
}
fn ratio() -> f64 {
    a_out() / a_in()
}
/// Column at full extension: the configured column at the configured static stroke.
fn col_full() -> f64 {
    0.03 + ratio() * 0.025
}
fn volume(s_abs: f64) -> f64 {
    a_in() * (col_full() - ratio() * s_abs).max(1e-3 * 0.03)
}
fn s_max() -> f64 {
    0.05f64.min(0.025 + 0.03 / ratio())
}

/// Orifice force SPEC §2.4 at area fraction `frac` (clamped to [1e-3, 1]).
fn orifice_force(frac: f64, v: f64) -> f64 {
    let p = oleo();
    let o = oil();
    let a_o = PI * 0.0025 * 0.0025 * frac.clamp(1e-3, 1.0);
    let q = a_out() * v;
    let d = 2.0 * (a_o / PI).sqrt();
    let dp = o.density_kg_m3 * q * q.abs() / (2.0 * p.discharge_coefficient.powi(2) * a_o * a_o)
        + 128.0 * o.density_kg_m3 * o.kinematic_viscosity_m2_s * p.orifice_length_m * q
            / (PI * d.powi(4));
    dp * a_out()
}

fn stop_force(s_abs: f64, v: f64) -> f64 {
    if s_abs < 0.0 {
        (5e6 * s_abs + 5000.0 * v).min(0.0)
    } else if s_abs > s_max() {
        (5e6 * (s_abs - s_max()) + 5000.0 * v).max(0.0)
    } else {
        0.0
    }
}

#[test]
fn accessors_and_initial_state_at_the_static_point() {
    let s = strut();
    close(s.piston_area_m2(), a_out(), "A_outer");
    close(s.static_force_n(), W_N, "W");
    close(s.atmosphere_abs_pa(), ATM, "p_atm");
    close(s.column_full_extension_m(), col_full(), "L");
    close(
        s.reservoir_pressure_abs_pa(0.07),
        0.07 * R_AIR_J_PER_KG_K * T_K / 0.005,
        "reservoir p",
    );
    assert_eq!(s.internal_len(), 4);
    assert_eq!(
        s.aux_names(),
        ["absolute_stroke_m", "orifice_opening", "gas_mass_kg"]
    );
    close(
        s.static_pressure_gauge_pa().expect("present"),
        W_N / a_out(),
        "static gauge",
    );
    let mut x = [f64::NAN; 4];
    s.init_internal(&mut x);
    let p0 = W_N / a_out() + ATM;
    // Ideal gas at the static point: m = p·V/(R·T).
    close(
        x[0],
        p0 * volume(0.025) / (R_AIR_J_PER_KG_K * T_K),
        "gas mass",
    );
    close(x[1], p0, "gas pressure");
    close(
        x[2],
        (12e5 + ATM) * 0.005 / (R_AIR_J_PER_KG_K * T_K),
        "reservoir mass",
    );
    assert_eq!(x[3], 0.0);
    // At rest with valves shut: zero force, zero derivatives (equilibrium).
    let mut dx = [f64::NAN; 4];
    let f = s.evaluate(mo(0.0, 0.0), &x, &mut dx);
    assert_eq!(f.force_n, 0.0);
    assert_eq!(dx, [0.0; 4]);
}

#[test]
fn orifice_follows_the_plunger_area_fraction() {
    let mut s = strut();
    for &frac in &[0.6, 0.25, 1.0, 1.7, 1e-5] {
        s.area_fraction = frac;
        for &v in &[0.2, -0.35] {
            close(
                s.orifice_force_n(v),
                orifice_force(frac, v),
                "orifice force",
            );
        }
    }
}

#[test]
fn force_pressures_and_limits_follow_the_gas_state() {
    let s = strut();
    let mut x = [0.0; 4];
    s.init_internal(&mut x);
    let p0 = W_N / a_out() + ATM;
    for &(ds, v, pg) in &[
        (0.006, 0.05, 1.3 * p0),
        (-0.004, -0.03, 0.8 * p0),
        (-0.0262, -0.01, 0.5 * p0),
        (-0.0262, 0.003, 0.5 * p0),
        (0.0185, 0.004, 3.0 * p0),
        (0.0185, -0.001, 3.0 * p0),
    ] {
        let xs = [x[0], pg, x[2], 0.0];
        let mut dx = [0.0; 4];
        let f = s.evaluate(mo(ds, v), &xs, &mut dx);
        let s_abs = 0.025 + ds;
        let others = 40.0 * (v / 0.002).tanh() + stop_force(s_abs, v);
        let at = format!("s={ds} v={v}");
        close(
            f.force_n,
            (pg - p0) * a_out() + orifice_force(0.6, v) + others,
            &format!("{at} force"),
        );
        close(
            f.min_force_n,
            (2000.0 - p0) * a_out() + others,
            &format!("{at} min force"),
        );
        close(f.min_pressure_gauge_pa, 2000.0 - ATM, "min pressure");
        close(
            f.pressure_gauge_pa.expect("present"),
            pg + orifice_force(0.6, v) / a_out() - ATM,
            &format!("{at} chamber"),
        );
        close(
            f.gas_pressure_gauge_pa.expect("present"),
            pg - ATM,
            &format!("{at} gas"),
        );
        close(f.pressure_area_m2, a_out(), "area");
        assert_eq!(f.end_stop, !(0.0..=s_max()).contains(&s_abs), "{at}");
        close(f.aux[0], s_abs, "aux stroke");
        close(f.aux[1], 0.6, "aux opening");
        close(f.aux[2], x[0], "aux gas mass");
        // Valves shut: mass constant, polytropic compression dp/dt = −n·p·V̇/V.
        let vol = volume(s_abs);
        close(dx[0], 0.0, "dm");
        close(
            dx[1],
            -1.25 * pg * (-a_out() * v) / vol,
            &format!("{at} dp/dt"),
        );
    }
}

/// Expected derivatives with valves as given.
fn expected_dx(ds: f64, v: f64, x: [f64; 4], fill_on: bool, vent_on: bool) -> [f64; 4] {
    let pnp = pn();
    let vol = volume(0.025 + ds);
    let t_g = x[1] * vol / (x[0] * R_AIR_J_PER_KG_K);
    let p_res = x[2] * R_AIR_J_PER_KG_K * T_K / 0.005;
    let fill = if fill_on {
        pnp.fill.mass_flow_kg_s(p_res, x[1], T_K)
    } else {
        0.0
    };
    let vent = if vent_on {
        pnp.vent.mass_flow_kg_s(x[1], ATM, t_g)
    } else {
        0.0
    };
    // Inflow carries its upstream temperature: the reservoir's, or the strut gas's when the
    // flow reverses; the vent likewise (ambient air at T when it flows in).
    let h_in = if fill >= 0.0 { T_K * fill } else { t_g * fill };
    let h_out = if vent >= 0.0 { t_g * vent } else { T_K * vent };
    [
        fill - vent,
        1.25 / vol * (R_AIR_J_PER_KG_K * (h_in - h_out) + x[1] * a_out() * v),
        -fill,
        vent,
    ]
}

#[test]
fn valve_flows_drive_mass_and_pressure_by_the_energy_balance() {
    let mut s = strut();
    let mut x0 = [0.0; 4];
    s.init_internal(&mut x0);
    let p0 = x0[1];
    // Hot gas (p raised at fixed mass: T_g = 1.2·T), reservoir full; then a reservoir below
    // the gas pressure (fill flows back) and a gas below the atmosphere (vent flows in).
    let cases = [
        ([x0[0], 1.2 * p0, x0[2], 0.0], 0.003, 0.02),
        ([x0[0], 1.2 * p0, 0.2 * x0[2], 0.0], -0.002, -0.01),
        ([x0[0] * 0.1, 0.6 * ATM, 0.2 * x0[2], 0.0], 0.001, 0.0),
    ];
    for &(x, ds, v) in &cases {
        for &(fill_on, vent_on) in &[(true, false), (false, true), (true, true)] {
            s.fill_open = fill_on;
            s.vent_open = vent_on;
            let mut dx = [f64::NAN; 4];
            s.evaluate(mo(ds, v), &x, &mut dx);
            let e = expected_dx(ds, v, x, fill_on, vent_on);
            for k in 0..4 {
                close(
                    dx[k],
                    e[k],
                    &format!("x={x:?} fill={fill_on} vent={vent_on} dx[{k}]"),
                );
            }
        }
    }
    // Signs: filling from a full reservoir adds gas and raises the pressure; venting removes.
    s.fill_open = true;
    s.vent_open = false;
    let mut dx = [0.0; 4];
    s.evaluate(mo(0.0, 0.0), &x0, &mut dx);
    assert!(dx[0] > 0.0 && dx[1] > 0.0 && dx[2] < 0.0 && dx[3] == 0.0);
    close(dx[0], -dx[2], "mass conserved between reservoir and strut");
    s.fill_open = false;
    s.vent_open = true;
    s.evaluate(mo(0.0, 0.0), &x0, &mut dx);
    assert!(dx[0] < 0.0 && dx[1] < 0.0 && dx[3] > 0.0);
    close(dx[0], -dx[3], "vented mass accounted");
}

#[test]
fn at_rest_on_each_side_of_the_stops() {
    let s = strut();
    let p0 = W_N / a_out() + ATM;
    let mass = |s_abs: f64| p0 * volume(s_abs) / (R_AIR_J_PER_KG_K * T_K);
    // Free: the charge for 20 mm stands at 20 mm under the static pressure.
    let r = s.at_rest(W_N, mass(0.02));
    assert_eq!(r.stop, None);
    close(r.ride_height_m, 0.02, "free ride height");
    close(r.gas_pressure_gauge_pa, W_N / a_out(), "free gauge");
    // Over-charged (free stroke < 0): on the top-out stop, gas at m·R·T/V(0).
    let m_hi = mass(0.0) * 1.3;
    let r = s.at_rest(W_N, m_hi);
    assert_eq!(r.stop, Some(RestStop::TopOut));
    assert_eq!(r.ride_height_m, 0.0);
    close(
        r.gas_pressure_gauge_pa,
        m_hi * R_AIR_J_PER_KG_K * T_K / volume(0.0) - ATM,
        "top-out gauge",
    );
    // Under-charged (free stroke > s_max): on the compression stop. With a 50 mm column the
    // gas chamber closes beyond the 50 mm bump stop, so the bump stop is the limit.
    let long = OleoParams {
        gas_column_m: 0.05,
        ..oleo()
    };
    let sl = ActuatedOleo::new(&long, &oil(), &pn(), W_N, ATM);
    let l_full = 0.05 + ratio() * 0.025;
    let vol_long = |s_abs: f64| a_in() * (l_full - ratio() * s_abs);
    close(compression_stop_m(&long), 0.05, "bump stop");
    let m_lo = p0 * vol_long(0.05) / (R_AIR_J_PER_KG_K * T_K) * 0.7;
    let r = sl.at_rest(W_N, m_lo);
    assert_eq!(r.stop, Some(RestStop::Compression));
    close(r.ride_height_m, 0.05, "compression ride height");
    close(
        r.gas_pressure_gauge_pa,
        m_lo * R_AIR_J_PER_KG_K * T_K / vol_long(0.05) - ATM,
        "compression gauge",
    );
    // Just inside the bump stop: free.
    let m_in = p0 * vol_long(0.049) / (R_AIR_J_PER_KG_K * T_K);
    let r = sl.at_rest(W_N, m_in);
    assert_eq!(r.stop, None);
    close(r.ride_height_m, 0.049, "free near the bump stop");
    // The static stroke formula, inverse of the charge.
    close(s.static_stroke_m(W_N, mass(0.013)), 0.013, "static stroke");
}

#[test]
fn end_stops_engage_strictly_beyond_the_travel() {
    let p = oleo();
    let sm = compression_stop_m(&p);
    close(sm, s_max(), "compression stop");
    // Exactly at the stops: no contact, whatever the rate.
    assert_eq!(end_stop(&p, 0.0, -0.3), (0.0, false));
    assert_eq!(end_stop(&p, sm, 0.3), (0.0, false));
    for &(s_abs, v) in &[
        (-0.001, -0.2),
        (-0.001, 0.5),
        (-0.002, 0.3),
        (sm + 0.001, 0.2),
        (sm + 0.001, -2.0),
        (sm + 0.002, -0.3),
    ] {
        let (f, on) = end_stop(&p, s_abs, v);
        assert!(on);
        close(f, stop_force(s_abs, v), &format!("stop s={s_abs} v={v}"));
    }
    // Top-out pulls (negative), compression pushes (positive), never the other way.
    assert!(end_stop(&p, -0.001, -0.2).0 < 0.0);
    assert_eq!(end_stop(&p, -0.001, 5.0).0, 0.0);
    assert!(end_stop(&p, sm + 0.001, 0.2).0 > 0.0);
    assert_eq!(end_stop(&p, sm + 0.001, -5.0).0, 0.0);
}

#[test]
fn events_are_the_two_stop_distances() {
    let s = strut();
    let mut out = [f64::NAN; 3];
    assert_eq!(s.events(mo(0.007, 0.2), &mut out), 2);
    close(out[0], 0.032, "top-out distance");
    close(out[1], s_max() - 0.032, "compression distance");
    let mut two = [f64::NAN; 2];
    assert_eq!(s.events(mo(-0.004, 0.0), &mut two), 2);
    close(two[0], 0.021, "two");
    let mut one = [f64::NAN; 1];
    assert_eq!(s.events(mo(0.0, 0.0), &mut one), 0);
    assert!(one[0].is_nan());
}
