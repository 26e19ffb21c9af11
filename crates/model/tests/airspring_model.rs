//! Behaviour tests of the physical air spring (thesis §4.3, App. B): polytropic gas at a
//! fixed charge, force = table effective area × gauge pressure, parallel linear damper.

mod common;
use common::close;
use sdu_model::params::AirspringParams;
use sdu_model::strut::airspring::{effective_area_m2, volume_m3};
use sdu_model::strut::{AirspringPhysical, Strut, StrutMotion};

const W_N: f64 = 2450.0;
const P_ATM: f64 = 101325.0;

fn params() -> AirspringParams {
    AirspringParams {
        stiffness_n_per_m: 43200.0,
        damping_n_s_per_m: 1370.0,
        design_height_m: 0.075,
        polytropic_exponent: 1.3,
    }
}

#[test]
fn force_is_polytropic_gas_times_effective_area_plus_damper() {
    let p = params();
    let a = AirspringPhysical::new(&p, W_N, P_ATM).expect("in table");
    let pg0 = a.static_pressure_gauge_pa().expect("has a chamber");
    // The charge carries the load at the design height.
    close(
        effective_area_m2(p.design_height_m, pg0) * pg0,
        W_N,
        "static force",
    );
    let v0 = volume_m3(p.design_height_m);
    for &(s, v) in &[
        (0.006, 0.2),
        (-0.007, 0.35),
        (0.004, -0.3),
        (-0.003, -0.1),
        (0.0, 0.4),
    ] {
        let h = p.design_height_m - s; // compression shortens the bellows
        let p_abs = (pg0 + P_ATM) * (v0 / volume_m3(h)).powf(p.polytropic_exponent);
        let pg = p_abs - P_ATM;
        let spring = effective_area_m2(h, pg) * pg;
        let f = a.evaluate(
            StrutMotion {
                stroke_m: s,
                stroke_rate_m_s: v,
            },
            &[],
            &mut [],
        );
        close(f.force_n, spring - W_N + p.damping_n_s_per_m * v, "force");
        close(f.pressure_gauge_pa.expect("present"), pg, "pressure");
        close(
            f.gas_pressure_gauge_pa.expect("present"),
            pg,
            "gas pressure",
        );
        close(f.aux[0], h, "bellows height");
        // Compression raises the pressure.
        assert_eq!(pg > pg0, s > 0.0, "s={s}");
    }
}

#[test]
fn aux_names_name_the_bellows_height() {
    let a = AirspringPhysical::new(&params(), W_N, P_ATM).expect("in table");
    assert_eq!(a.aux_names(), ["bellows_height_m", "", ""]);
    assert_eq!(a.internal_len(), 0);
}
