//! The vehicle layout of `sdu-model` against the twin as it is today (issue 24, first step:
//! nothing in the twin uses the layout yet). `VehicleLayout::thesis` must be the twin's four
//! corners unit for unit — positions, order, roller axes, names — and the load sharing on four
//! equal supports must give the twin's static contact forces (its lever rule), so that
//! wiring the layout in later changes no output.

use sdu_model::UnitParams;
use sdu_model::layout::{LayoutBounds, VehicleLayout};
use sdu_model::load_sharing::{BodyLoad, Support, static_loads};
use sdu_sim::vehicle::{Corner, Floor, Suspension, VehicleModel, VehicleTwinParams};

fn thesis_layout(p: &VehicleTwinParams) -> VehicleLayout {
    VehicleLayout::thesis(p.unit.vehicle.wheelbase_m, p.unit.vehicle.track_m)
}

#[test]
fn the_thesis_layout_is_the_twins_four_corners_in_order() {
    let p = VehicleTwinParams::thesis_default(&UnitParams::THESIS);
    let floor = Floor::flat();
    // With the CG centred the twin's corner offsets from the body CG are the positions from
    // the rectangle's centre, the layout's reference point.
    let model = VehicleModel::new(&p, Suspension::Rigid, &floor).expect("model");
    let layout = thesis_layout(&p);
    assert_eq!(layout.len(), Corner::ALL.len());
    for (unit, corner) in layout.units().iter().zip(Corner::ALL) {
        assert_eq!(unit.position_m(), model.corner_offset_m(corner), "{corner}");
        assert_eq!(
            unit.handedness.roller_axis(),
            corner.roller_axis(),
            "{corner}"
        );
        assert_eq!(unit.name.as_str().to_ascii_lowercase(), corner.name());
    }
    assert_eq!(layout.validate(&LayoutBounds::of_unit(&p.unit)), Ok(()));
}

#[test]
fn equal_supports_under_the_thesis_layout_carry_the_twins_static_loads() {
    let floor = Floor::flat();
    for (cg_x_m, cg_y_m) in [(0.0, 0.0), (0.03, 0.0), (-0.05, 0.02), (0.1, -0.08)] {
        let mut p = VehicleTwinParams::thesis_default(&UnitParams::THESIS);
        p.unit.vehicle.cg_offset_x_m = cg_x_m;
        p.unit.vehicle.cg_offset_y_m = cg_y_m;
        let model = VehicleModel::new(&p, Suspension::Rigid, &floor).expect("model");
        let twin = model.static_contact_forces_n();
        let supports: Vec<Support> = thesis_layout(&p)
            .units()
            .iter()
            .map(|u| Support {
                x_m: u.x_m,
                y_m: u.y_m,
                stiffness_n_per_m: p.unit.roller.contact_stiffness_n_per_m,
            })
            .collect();
        let load = BodyLoad::of_weight(p.unit.vehicle.mass_kg, p.unit.gravity_m_s2, cg_x_m, cg_y_m);
        let got = static_loads(&supports, &load).expect("stands");
        for (i, (a, b)) in got.forces_n().iter().zip(twin).enumerate() {
            assert!(
                (a - b).abs() < 1e-12 * load.force_n,
                "({cg_x_m}, {cg_y_m}) unit {i}: {a} vs the twin's {b}"
            );
        }
    }
}
