//! Vehicle layouts (`sdu_model::layout`): the vehicles issue 24 names — the thesis four, six
//! units 3 × 2 for 1500 kg, eight 4 × 2 for 2000 kg, three on a light vehicle — are valid
//! and, on equal supports with the load centred, carry the thesis's 250 kg per unit (the
//! symmetric closed form: heave only, each unit `W/N`); the refusals read as the reason.

use sdu_model::UnitParams;
use sdu_model::layout::{
    LayoutBounds, LayoutError, MAX_UNITS, RollerHandedness, UnitMount, UnitName, VehicleLayout,
};
use sdu_model::load_sharing::{BodyLoad, Support, static_loads};

use RollerHandedness::{ForwardLeft as L, ForwardRight as R};

fn mount(name: &str, x_m: f64, y_m: f64, h: RollerHandedness) -> UnitMount {
    UnitMount::new(UnitName::new(name).expect("valid name"), x_m, y_m, h)
}

fn bounds(length_m: f64, width_m: f64) -> LayoutBounds {
    LayoutBounds {
        body_length_m: length_m,
        body_width_m: width_m,
        wheel_radius_m: 0.095,
    }
}

/// Each unit's static load \[kg\] on equal supports, the load at the reference point.
fn kg_per_unit(layout: &VehicleLayout, mass_kg: f64) -> Vec<f64> {
    let g = 9.8;
    let supports: Vec<Support> = layout
        .units()
        .iter()
        .map(|u| Support {
            x_m: u.x_m,
            y_m: u.y_m,
            stiffness_n_per_m: 5e5,
        })
        .collect();
    let loads =
        static_loads(&supports, &BodyLoad::of_weight(mass_kg, g, 0.0, 0.0)).expect("stands");
    loads.forces_n().iter().map(|f| f / g).collect()
}

fn six() -> VehicleLayout {
    // The thesis X front and rear, the middle pair continuing it on the left/right sides.
    VehicleLayout::from_units(&[
        mount("FL", 1.0, 0.4, R),
        mount("FR", 1.0, -0.4, L),
        mount("ML", 0.0, 0.4, L),
        mount("MR", 0.0, -0.4, R),
        mount("RL", -1.0, 0.4, L),
        mount("RR", -1.0, -0.4, R),
    ])
    .expect("six")
}

fn eight() -> VehicleLayout {
    VehicleLayout::from_units(&[
        mount("FL", 1.5, 0.45, R),
        mount("FR", 1.5, -0.45, L),
        mount("M1L", 0.5, 0.45, L),
        mount("M1R", 0.5, -0.45, R),
        mount("M2L", -0.5, 0.45, R),
        mount("M2R", -0.5, -0.45, L),
        mount("RL", -1.5, 0.45, L),
        mount("RR", -1.5, -0.45, R),
    ])
    .expect("eight")
}

fn three() -> VehicleLayout {
    // One unit ahead on the centre line, two behind; the load at the triangle's centroid.
    VehicleLayout::from_units(&[
        mount("F", 0.4, 0.0, R),
        mount("RL", -0.2, 0.35, L),
        mount("RR", -0.2, -0.35, R),
    ])
    .expect("three")
}

#[test]
fn the_example_vehicles_are_valid_and_carry_250_kg_per_unit() {
    let thesis = VehicleLayout::thesis(1.2, 0.8);
    assert_eq!(
        thesis.validate(&LayoutBounds::of_unit(&UnitParams::THESIS)),
        Ok(())
    );
    for (name, layout, body, mass_kg) in [
        ("thesis", thesis, bounds(1.6, 1.0), 1000.0),
        ("six", six(), bounds(2.4, 1.0), 1500.0),
        ("eight", eight(), bounds(3.4, 1.1), 2000.0),
        ("three", three(), bounds(1.0, 0.8), 750.0),
    ] {
        assert_eq!(layout.validate(&body), Ok(()), "{name}");
        for (i, kg) in kg_per_unit(&layout, mass_kg).iter().enumerate() {
            assert!((kg - 250.0).abs() < 1e-9, "{name} unit {i}: {kg} kg");
        }
    }
}

#[test]
fn every_count_from_three_to_the_maximum_builds_and_beyond_is_refused() {
    let ring: Vec<UnitMount> = (0..MAX_UNITS + 1)
        .map(|i| {
            let a = i as f64 * core::f64::consts::TAU / (MAX_UNITS + 1) as f64;
            let name = format!("u{i}");
            mount(
                &name,
                0.7 * a.cos(),
                0.45 * a.sin(),
                if i % 2 == 0 { R } else { L },
            )
        })
        .collect();
    for n in 3..=MAX_UNITS {
        let l = VehicleLayout::from_units(&ring[..n]).expect("fits");
        assert_eq!(l.units(), &ring[..n]);
    }
    assert_eq!(
        VehicleLayout::from_units(&ring),
        Err(LayoutError::TooManyUnits { count: 9 })
    );
    assert_eq!(
        VehicleLayout::from_units(&ring[..2]),
        Err(LayoutError::TooFewUnits { count: 2 })
    );
}

#[test]
fn the_refusals_name_the_unit_and_what_is_allowed() {
    // A unit hung off the side of the thesis body (1.0 m wide).
    let mut units = six().units().to_vec();
    units[3].y_m = -0.55;
    let e = VehicleLayout::from_units(&units)
        .expect("six")
        .validate(&bounds(2.4, 1.0))
        .expect_err("outside");
    assert_eq!(
        e.to_string(),
        "unit MR at x = 0 m, y = -0.55 m is outside the body; allowed: |x| <= 1.2 m (half vehicle.body_length_m), |y| <= 0.5 m (half vehicle.body_width_m)"
    );
    // Two wheels on one spot.
    let mut units = six().units().to_vec();
    units[2].x_m = 0.95;
    let e = VehicleLayout::from_units(&units)
        .expect("six")
        .validate(&bounds(2.4, 1.0))
        .expect_err("overlap");
    assert!(
        e.to_string().starts_with("units ML and FL are 0.05")
            && e.to_string().contains("wheel diameter (0.19 m)"),
        "{e}"
    );
    // Every roller one way.
    let units: Vec<UnitMount> = six()
        .units()
        .iter()
        .map(|u| UnitMount {
            handedness: L,
            ..*u
        })
        .collect();
    let e = VehicleLayout::from_units(&units)
        .expect("six")
        .validate(&bounds(2.4, 1.0))
        .expect_err("rank");
    assert!(
        e.to_string().starts_with("the wheels cannot produce all three body velocities (vx, vy, yaw rate): all rollers run one way"),
        "{e}"
    );
}
