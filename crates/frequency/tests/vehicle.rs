//! The passive vehicle twin linearised (`sdu_sim::vehicle::linear`) against two truths that
//! do not come from its own code:
//! - a symmetric vehicle (CG centred) driven by the same floor under all four wheels heaves
//!   without pitching or rolling, and the planar motion stays at rest (the contact points move
//!   sideways only with pitch and roll); each corner then carries a quarter car of sprung
//!   mass `M/4 − m_u`: the heave mode, and the body acceleration at a corner, are the quarter
//!   car's (`sdu_sim::linear`, a different model of the same unit) — to 1e-6, the precision
//!   of two central-difference Jacobians (steps 10⁻⁶, rounding ~10⁻¹⁰ of the forces);
//! - mirror symmetry about the x axis: the floor under FL seen at FL is the floor under FR
//!   seen at FR (the rollers' axes mirror too), with the roll acceleration's sign flipped.

use sdu_frequency::{Linear, log_frequencies};
use sdu_sim::vehicle::{Corner, Suspension, VehicleTwinParams};
use sdu_sim::{Concept, Form, FrameKind};

fn unit() -> sdu_model::UnitParams {
    *sdu_config::Config::thesis_default()
        .expect("default")
        .unit()
}

const COILOVER: Suspension = Suspension::Struts {
    concept: Concept::Coilover,
    form: Form::Thesis,
};

#[test]
fn in_phase_heave_is_the_quarter_car() {
    let p = unit();
    let vp = VehicleTwinParams::thesis_default(&p);
    assert_eq!(
        (vp.unit.vehicle.cg_offset_x_m, vp.unit.vehicle.cg_offset_y_m),
        (0.0, 0.0),
        "a symmetric load"
    );
    let veh = Linear::of_vehicle(&vp, COILOVER, [1.0; 4], Corner::Fl).expect("vehicle");
    let mut q = p;
    q.sprung_mass_kg = vp.unit.vehicle.mass_kg / 4.0 - p.unsprung_mass_kg;
    let qc = Linear::of(&q, Concept::Coilover, Form::Thesis, FrameKind::TwoDof).expect("qc");
    let heave = veh
        .modes()
        .expect("modes")
        .into_iter()
        .find(|m| m.label == Some("heave") && m.damping_ratio < 1.0)
        .expect("a heave mode");
    let body = qc.modes().expect("modes")[0];
    for (what, v, q) in [
        ("f_n", heave.natural_frequency_hz, body.natural_frequency_hz),
        ("zeta", heave.damping_ratio, body.damping_ratio),
    ] {
        assert!(
            (v / q - 1.0).abs() < 1e-6,
            "{what}: vehicle {v}, quarter car {q}"
        );
    }
    let wheel_hop = veh
        .modes()
        .expect("modes")
        .into_iter()
        .filter(|m| m.label == Some("wheel hop"))
        .count();
    assert_eq!(wheel_hop, 4, "{:?}", veh.modes().expect("modes"));
    // Body acceleration, stroke, contact force at the corner; heave = corner acceleration;
    // no pitch, no roll.
    for f in log_frequencies(0.5, 50.0, 25) {
        let (hv, hq) = (
            veh.response_complex(f).expect("v"),
            qc.response_complex(f).expect("q"),
        );
        for k in 0..3 {
            let rel = (hv[k] - hq[k]).norm() / hq[k].norm();
            assert!(rel < 1e-6, "output {k} at {f} Hz: {} vs {}", hv[k], hq[k]);
        }
        assert!(
            (hv[3] - hv[0]).norm() < 1e-6 * hv[0].norm(),
            "heave at {f} Hz"
        );
        assert!(
            hv[4].norm() < 1e-6 * hv[0].norm(),
            "pitch at {f} Hz: {}",
            hv[4]
        );
        assert!(
            hv[5].norm() < 1e-6 * hv[0].norm(),
            "roll at {f} Hz: {}",
            hv[5]
        );
    }
}

#[test]
fn left_and_right_corners_mirror() {
    let p = unit();
    let vp = VehicleTwinParams::thesis_default(&p);
    for s in [
        COILOVER,
        Suspension::Struts {
            concept: Concept::Oleo,
            form: Form::Physical,
        },
    ] {
        let fl = Linear::of_vehicle(&vp, s, [1.0, 0.0, 0.0, 0.0], Corner::Fl).expect("fl");
        let fr = Linear::of_vehicle(&vp, s, [0.0, 1.0, 0.0, 0.0], Corner::Fr).expect("fr");
        let (ml, mr) = (fl.modes().expect("modes"), fr.modes().expect("modes"));
        assert_eq!(ml.len(), mr.len());
        for (a, b) in ml.iter().zip(&mr) {
            assert!((a.natural_frequency_hz / b.natural_frequency_hz - 1.0).abs() < 1e-6);
        }
        for f in log_frequencies(0.5, 50.0, 25) {
            let (l, r) = (
                fl.response_complex(f).expect("l"),
                fr.response_complex(f).expect("r"),
            );
            // Corner acceleration, stroke, contact force, heave and pitch the same; roll
            // mirrored.
            for k in 0..6 {
                let want = if k == 5 { -r[k] } else { r[k] };
                let scale = l[k].norm().max(1e-9 * l[0].norm());
                assert!(
                    (l[k] - want).norm() < 1e-6 * scale,
                    "{s:?} output {k} at {f} Hz: FL {} FR {}",
                    l[k],
                    r[k]
                );
            }
        }
    }
}
