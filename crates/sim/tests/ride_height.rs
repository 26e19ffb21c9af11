//! `sdu strut static`'s table against closed forms: the configured charge holds the
//! configured load at the configured ride height; the gas carries the load on the outer
//! bore (SPEC §2.4: the pressure at rest is the strut's load over π·r_outer²); more load sits
//! lower; and the charge a load needs for the target is the charge that then gives it.

use sdu_sim::ride_height::{RideHeightError, ride_height_table};

fn unit() -> sdu_model::UnitParams {
    sdu_model::UnitParams::THESIS
}

#[test]
fn the_configured_charge_holds_the_configured_load_at_its_ride_height_on_the_outer_bore() {
    let p = unit();
    let t = ride_height_table(&p, &[150.0, p.sprung_mass_kg, 350.0], None, None).expect("table");
    let at = t.rows[1];
    assert!(
        (at.ride_height_m - p.oleo.static_stroke_m).abs() < 1e-9,
        "{} m against {} m",
        at.ride_height_m,
        p.oleo.static_stroke_m
    );
    assert!(at.stop.is_none());
    assert!(
        (at.gas_mass_for_target_kg - t.gas_charge_kg).abs() < 1e-12 * t.gas_charge_kg.max(1e-9)
    );
    let load_n = p.sprung_mass_kg * p.gravity_m_s2 / p.motion_ratio;
    let area_m2 = std::f64::consts::PI * p.oleo.outer_radius_m.powi(2);
    let want_pa = load_n / area_m2;
    assert!(
        (at.gas_pressure_gauge_pa - want_pa).abs() < 1e-6 * want_pa,
        "{} Pa against {want_pa} Pa",
        at.gas_pressure_gauge_pa
    );
    // More load, lower (more stroke) and more pressure; the charge each load needs for the
    // target rises with it.
    let (light, heavy) = (t.rows[0], t.rows[2]);
    assert!(light.ride_height_m < at.ride_height_m || light.stop.is_some());
    assert!(heavy.ride_height_m > at.ride_height_m || heavy.stop.is_some());
    assert!(light.gas_mass_for_target_kg < at.gas_mass_for_target_kg);
    assert!(heavy.gas_mass_for_target_kg > at.gas_mass_for_target_kg);
    // The charge a load needs for the target gives the target under that load.
    let again =
        ride_height_table(&p, &[350.0], None, Some(heavy.gas_mass_for_target_kg)).expect("table");
    assert!((again.rows[0].ride_height_m - p.oleo.static_stroke_m).abs() < 1e-9);
}

#[test]
fn a_target_outside_the_stroke_or_an_impossible_charge_is_refused() {
    let p = unit();
    assert!(matches!(
        ride_height_table(&p, &[250.0], Some(p.oleo.stroke_max_m * 1.01), None),
        Err(RideHeightError::TargetOutsideStroke { .. })
    ));
    for bad in [0.0, -1e-3, f64::NAN, 2.0] {
        assert!(
            matches!(
                ride_height_table(&p, &[250.0], None, Some(bad)),
                Err(RideHeightError::GasCharge { .. })
            ),
            "{bad} kg"
        );
    }
}
