//! The inverse strut model round-trips with the twin's physical orifice law
//! (`sdu_model::strut::OleoPhysical::orifice_dp_pa`) within 1 %, and the plunger path keeps
//! the round trip within its step quantisation.

use proptest::prelude::*;
use sdu_control::damping::{
    DampingRequest, InverseStrut, OrificeParams, PlungerParams, Saturation,
};
use sdu_model::params::{OilParams, OleoParams};
use sdu_model::strut::OleoPhysical;

/// Table 4.7 strut with a given orifice opening (the model's own parameter set).
fn oleo(opening: f64) -> OleoPhysical {
    let p = OleoParams {
        orifice_opening: opening,
        ..OleoParams::THESIS
    };
    let oil = OilParams::THESIS;
    OleoPhysical::new(&p, &oil, 250.0 * 9.8, 101_325.0)
}

fn inverse() -> InverseStrut {
    InverseStrut::new(&OrificeParams::THESIS)
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 512,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Request c at ṡ → opening → the model's Δp·A_p equals c·ṡ within 1 %.
    #[test]
    fn round_trip_with_the_physical_orifice_law(
        fraction in 0.1005f64..0.999,
        rate in prop_oneof![-1.5f64..-1e-4, 1e-4f64..1.5],
    ) {
        let inv = inverse();
        // A coefficient the orifice can produce at this rate (from the model itself).
        let m = oleo(fraction);
        let c_req = m.orifice.force_n(rate) / rate;
        let cmd = inv.command(DampingRequest::Coefficient(c_req), rate, 1.0);
        prop_assert_eq!(cmd.saturation, Saturation::None);
        let m2 = oleo(cmd.fraction);
        let force = m2.orifice.force_n(rate);
        prop_assert!((force / (c_req * rate) - 1.0).abs() < 0.01,
            "force {} vs {}", force, c_req * rate);
        // In fact the inversion is closed-form: far tighter than 1 %.
        prop_assert!((cmd.fraction / fraction - 1.0).abs() < 1e-9);
    }

    /// The same through the plunger: fraction → steps → fraction is within one step, and
    /// the force error is what one step (0.36 % of the full area) explains.
    #[test]
    fn round_trip_through_the_plunger_steps(
        c_req in 1_000f64..1.0e6,
        rate in 0.001f64..1.0,
    ) {
        let inv = inverse();
        let pl = PlungerParams::THESIS;
        let cmd = inv.command(DampingRequest::Coefficient(c_req), rate, 1.0);
        let steps = pl.steps_for_fraction(cmd.fraction, 0.1);
        let f = pl.fraction_for_steps(steps, 0.1);
        let step_fraction = 0.9 / pl.travel_steps() as f64;
        prop_assert!((f - cmd.fraction).abs() <= 0.5 * step_fraction + 1e-12);
        let m = oleo(f);
        let force = m.orifice.force_n(rate);
        let achieved = inv.force_n(f * inv.full_area_m2, rate);
        prop_assert!((force / achieved - 1.0).abs() < 1e-9);
        if cmd.saturation == Saturation::None {
            // c ∝ 1/A²: half a step of area error gives at most 2·(½ step)/f of force error.
            let bound = 2.0 * 0.5 * step_fraction / f + 1e-9;
            prop_assert!((force / (c_req * rate) - 1.0).abs() <= bound * 1.01);
        }
    }
}

#[test]
fn range_ends_match_the_model() {
    let inv = inverse();
    // Full open and 10 % at 0.3 m/s from the model.
    for (opening, sat_below, sat_above) in [
        (1.0, Saturation::Softest, Saturation::None),
        (0.1, Saturation::None, Saturation::Firmest),
    ] {
        let m = oleo(opening);
        let c = m.orifice.force_n(0.3) / 0.3;
        let below = inv.command(DampingRequest::Coefficient(c * 0.9), 0.3, 1.0);
        let above = inv.command(DampingRequest::Coefficient(c * 1.1), 0.3, 1.0);
        assert_eq!(below.saturation, sat_below);
        assert_eq!(above.saturation, sat_above);
        // And the model agrees with the controller's own forward law at the end.
        let own = inv.coefficient_n_s_per_m(opening * inv.full_area_m2, 0.3);
        assert!((own / c - 1.0).abs() < 1e-9, "{own} vs {c}");
    }
}

#[test]
fn the_controllers_piston_is_the_twins_outer_bore() {
    // One area (SPEC §2.4): the controller's inverse law inverts the twin's orifice law on the
    // 45 mm outer bore, not on the 35 mm gas chamber.
    let inv = inverse();
    let m = oleo(1.0);
    assert!((inv.piston_area_m2 / m.areas.piston_m2 - 1.0).abs() < 1e-15);
    assert!((inv.piston_area_m2 - core::f64::consts::PI * 0.045 * 0.045).abs() < 1e-15);
    assert!(m.areas.gas_m2 < inv.piston_area_m2);
}
