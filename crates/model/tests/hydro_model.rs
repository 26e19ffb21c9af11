//! Behaviour tests of the hydro-pneumatic strut (thesis §4.5, App. F, Table 4.6), expected
//! values computed from the documented equations (F.8, F.13, F.17–F.20, F.26, F.37).

mod common;
use common::{close, mo};
use core::f64::consts::PI;
use sdu_model::params::{HydroParams, OilParams};
use sdu_model::strut::hydro::HydroLumped;
use sdu_model::strut::{HydroPhysical, HydroThesis, Strut};

const W_N: f64 = 2450.0;
const G: f64 = 9.81;
const P_ATM: f64 = 101325.0;

/// Table 4.6, with the bladder cylinder and the second pipe changed so that every
/// area and length differs (equal values would hide swapped terms).
fn params() -> (HydroParams, OilParams) {
    (
        HydroParams {
            bladder_stiffness_n_per_m: 43200.0,
            cylinder_radius_m: 0.08,
            bladder_cylinder_radius_m: 0.06,
            reservoir_radius_m: 0.01,
            pipe1_length_m: 0.05,
            pipe2_length_m: 0.07,
            pipe1_radius_m: 0.008,
            pipe2_radius_m: 0.006,
            throttle_resistance: 2000.0,
            polytropic_exponent: 1.3,
        },
        OilParams {
            density_kg_m3: 868.0,
            kinematic_viscosity_m2_s: 32.2e-6,
        },
    )
}

fn area(r: f64) -> f64 {
    PI * r * r
}

/// (A, bladder rate A²k/A_b², reservoir rate A²ρg/A_res, pipe inertance).
fn lumped(p: &HydroParams, oil: &OilParams) -> (f64, f64, f64, f64) {
    let a = area(p.cylinder_radius_m);
    let kb = a * a * p.bladder_stiffness_n_per_m / area(p.bladder_cylinder_radius_m).powi(2);
    let kres = a * a * oil.density_kg_m3 * G / area(p.reservoir_radius_m);
    let m = a
        * a
        * oil.density_kg_m3
        * (p.pipe1_length_m / area(p.pipe1_radius_m) + p.pipe2_length_m / area(p.pipe2_radius_m));
    (a, kb, kres, m)
}

const STATES: [(f64, f64); 6] = [
    (0.012, 0.3),
    (-0.015, 0.25),
    (0.02, -0.4),
    (-0.008, -0.15),
    (0.0, 0.5),
    (0.01, 0.0),
];

#[test]
fn lumped_coefficients_match_table_4_6_formulas() {
    let (p, oil) = params();
    let l = HydroLumped::new(&p, &oil, W_N, G);
    let (a, kb, kres, m) = lumped(&p, &oil);
    close(l.cylinder_area_m2, a, "A");
    close(l.bladder_rate_n_per_m, kb, "bladder rate");
    close(l.reservoir_stiffness_n_per_m, kres, "reservoir rate");
    close(l.inertance_kg, m, "inertance");
}

#[test]
fn thesis_force_and_pressures_follow_eq_f37() {
    let (p, oil) = params();
    let h = HydroThesis::new(&p, &oil, W_N, G);
    let (a, kb, kres, m) = lumped(&p, &oil);
    // Eq. F.17 with d_h² = 4A/(2πr) (F.18 as printed): R = 32·ν·l/(A·d_h²).
    let r_pipe = |l: f64, r: f64| {
        let ap = area(r);
        32.0 * oil.kinematic_viscosity_m2_s * l / (ap * (4.0 * ap / (2.0 * PI * r)))
    };
    let c = a
        * a
        * oil.density_kg_m3
        * (r_pipe(p.pipe1_length_m, p.pipe1_radius_m)
            + r_pipe(p.pipe2_length_m, p.pipe2_radius_m)
            + p.throttle_resistance);
    close(h.damping_n_s_per_m, c, "damping");
    assert_eq!(h.static_pressure_gauge_pa(), Some(W_N / a));
    close(
        h.static_pressure_gauge_pa().expect("present"),
        W_N / a,
        "static pressure",
    );
    for &(s, v) in &STATES {
        let f = h.evaluate(mo(s, v), &[], &mut []);
        let force = (kb + kres) * s + c * v;
        close(f.force_n, force, "force");
        close(f.inertance_kg, m, "inertance");
        close(
            f.pressure_gauge_pa.expect("present"),
            (W_N + force) / a,
            "chamber pressure",
        );
        close(f.pressure_area_m2, a, "pressure area");
        // The gas carries the static load plus the bladder spring force only.
        close(
            f.gas_pressure_gauge_pa.expect("present"),
            (W_N + kb * s) / a,
            "gas pressure",
        );
    }
    // At rest: no dynamic force, the chamber at the static pressure.
    let f = h.evaluate(mo(0.0, 0.0), &[], &mut []);
    assert_eq!(f.force_n, 0.0);
    close(
        f.pressure_gauge_pa.expect("present"),
        W_N / a,
        "rest pressure",
    );
    close(
        f.gas_pressure_gauge_pa.expect("present"),
        W_N / a,
        "rest gas pressure",
    );
}

#[test]
fn physical_force_and_pressures_follow_polytropic_gas_and_quadratic_throttle() {
    let (p, oil) = params();
    let h = HydroPhysical::new(&p, &oil, W_N, G, P_ATM);
    let (a, kb, kres, m) = lumped(&p, &oil);
    let n = p.polytropic_exponent;
    let p0 = W_N / a + P_ATM;
    // Small-stroke gas rate n·p0·A²/V0 equals the bladder rate.
    let v0 = n * p0 * a * a / kb;
    close(h.gas_volume_m3, v0, "V0");
    close(h.gas_static_abs_pa, p0, "p0");
    let mu = oil.density_kg_m3 * oil.kinematic_viscosity_m2_s;
    let hp = |l: f64, r: f64| 128.0 * mu * l / (PI * (2.0 * r).powi(4));
    let lam =
        a * a * (hp(p.pipe1_length_m, p.pipe1_radius_m) + hp(p.pipe2_length_m, p.pipe2_radius_m));
    let rho = oil.density_kg_m3;
    // Δp = R·(ρq)|ρq| with q = A·ṡ, force = A·Δp.
    let thr = a * p.throttle_resistance * rho * rho * a * a;
    close(h.laminar_n_s_per_m, lam, "laminar");
    close(h.throttle_n_s2_per_m2, thr, "throttle");
    assert_eq!(h.static_pressure_gauge_pa(), Some(W_N / a));
    for &(s, v) in &STATES {
        let f = h.evaluate(mo(s, v), &[], &mut []);
        let p_gas = p0 * (v0 / (v0 - a * s)).powf(n);
        let force = (p_gas - p0) * a + kres * s + lam * v + thr * v * v.abs();
        close(f.force_n, force, "force");
        close(f.inertance_kg, m, "inertance");
        close(
            f.pressure_gauge_pa.expect("present"),
            (W_N + force) / a,
            "chamber pressure",
        );
        close(f.pressure_area_m2, a, "pressure area");
        close(
            f.gas_pressure_gauge_pa.expect("present"),
            W_N / a + p_gas - p0,
            "gas pressure",
        );
    }
    // Compression raises the gas pressure, extension lowers it; rest is the static state.
    let g = |s: f64| {
        h.evaluate(mo(s, 0.0), &[], &mut [])
            .gas_pressure_gauge_pa
            .expect("present")
    };
    assert!(g(0.01) > W_N / a && g(-0.01) < W_N / a);
    let f = h.evaluate(mo(0.0, 0.0), &[], &mut []);
    assert_eq!(f.force_n, 0.0);
    close(
        f.pressure_gauge_pa.expect("present"),
        W_N / a,
        "rest pressure",
    );
}

#[test]
fn physical_gas_volume_is_floored_at_a_thousandth() {
    // A stroke beyond the gas volume: V = max(V0 − A·s, 1e-3·V0), so the pressure stays
    // finite at p0·1000^n.
    let (p, oil) = params();
    let h = HydroPhysical::new(&p, &oil, W_N, G, P_ATM);
    let a = h.lumped.cylinder_area_m2;
    let s = 2.0 * h.gas_volume_m3 / a;
    let f = h.evaluate(mo(s, 0.0), &[], &mut []);
    let p_gas = h.gas_static_abs_pa * 1000f64.powf(p.polytropic_exponent);
    close(
        f.gas_pressure_gauge_pa.expect("present"),
        W_N / a + p_gas - h.gas_static_abs_pa,
        "floored",
    );
}
