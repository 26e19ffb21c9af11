//! The defaults of the `Strut` trait, seen through a model that overrides none of them
//! (the linear coil-over, eq. A.5): no internal states, no chamber pressure, no aux
//! signals, no events.

use sdu_model::strut::{LinearStrut, Strut, StrutMotion, circle_area_m2};

fn coilover() -> LinearStrut {
    LinearStrut {
        stiffness_n_per_m: 43200.0,
        damping_n_s_per_m: 1250.0,
    }
}

#[test]
fn default_trait_methods_describe_a_stateless_strut() {
    let s = coilover();
    assert_eq!(s.internal_len(), 0);
    assert_eq!(s.static_pressure_gauge_pa(), None);
    assert_eq!(s.aux_names(), ["", "", ""]);
    let mut out = [f64::NAN; 4];
    let m = StrutMotion {
        stroke_m: 0.03,
        stroke_rate_m_s: 0.4,
    };
    assert_eq!(s.events(m, &mut out), 0);
    let mut internal = [7.0; 2];
    s.init_internal(&mut internal);
    assert_eq!(internal, [7.0; 2], "no internal states to initialise");
}

#[test]
fn linear_strut_force_and_circle_area() {
    let s = coilover();
    let f = s.evaluate(
        StrutMotion {
            stroke_m: -0.012,
            stroke_rate_m_s: 0.3,
        },
        &[],
        &mut [],
    );
    assert!((f.force_n - (43200.0 * -0.012 + 1250.0 * 0.3)).abs() < 1e-9);
    assert_eq!(f.inertance_kg, 0.0);
    assert_eq!(f.min_force_n, f64::NEG_INFINITY);
    assert!(!f.end_stop);
    let r = 0.0175;
    assert!((circle_area_m2(r) - core::f64::consts::PI * r * r).abs() < 1e-15);
}
