//! The stepped sine of the vehicle with its controller in the loop
//! (`sdu_frequency::stepped_sine_in_loop`, `sdu_sil::shaker`): the software-in-the-loop rig
//! on a shaker under FL.
//!
//! Truth: as the amplitude goes to zero, the nonlinear twin under the passive law (the
//! plunger held at `control.damping.passive_opening` = 1, the twin's own as-built opening)
//! becomes its linearisation about the static equilibrium (`sdu_sim::vehicle::linear`, a
//! Jacobian — no time integration, no controller). At 30 µm and 3 Hz (between the roll and
//! heave modes, away from the lightly damped 6.9 Hz heave) the first harmonic agrees within
//! 3 %: measured 1.3 % (body acceleration) and 1.5 % (stroke); what remains is the
//! oleo's amplitude dependence (at 1 mm the stroke is 80 % above the linear one, at 0.1 mm
//! 1.8 %, at 30 µm 1.5 %: converging), the sampling at the 1 ms tick and the integrator.

use sdu_frequency::{Linear, SineOptions, stepped_sine_in_loop};
use sdu_sim::vehicle::{Corner, Suspension, VehicleTwinParams};

fn setup(law: &str) -> (sdu_sil::SilSetup, VehicleTwinParams) {
    let mut cfg = sdu_config::Config::thesis_default().expect("cfg");
    cfg.set(&format!("control.damping.law={law}")).expect("law");
    (
        cfg.sil_setup(1).expect("setup"),
        VehicleTwinParams::thesis_default(cfg.unit()),
    )
}

#[test]
fn passive_law_at_small_amplitude_is_the_linear_twin() {
    let (s, vp) = setup("passive");
    let susp = Suspension::default();
    let lin = Linear::of_vehicle(&vp, susp, [1.0, 0.0, 0.0, 0.0], Corner::Fl).expect("lin");
    let f = 3.0;
    let (h, faults) =
        stepped_sine_in_loop(&s, susp, Corner::Fl, 3e-5, f, &SineOptions::default()).expect("run");
    assert!(faults.is_empty(), "{faults:?}");
    let l = lin.response_complex(f).expect("lin");
    for (k, what) in [(0, "body acceleration"), (1, "stroke")] {
        let rel = h[k].magnitude / l[k].norm() - 1.0;
        let dphi = (h[k].h1 / l[k]).arg().to_degrees();
        eprintln!("{what}: |H| {rel:+.4} relative, phase {dphi:+.2}°");
        assert!(
            rel.abs() < 0.03,
            "{what}: loop {} vs linear {} ({rel:.4})",
            h[k].h1,
            l[k]
        );
        assert!(dphi.abs() < 3.0, "{what}: phase {dphi}° off");
        assert!(
            h[k].distortion < 0.01,
            "{what}: distortion {}",
            h[k].distortion
        );
    }
}

/// The law is in the loop: at 1 mm and 3 Hz the on-off skyhook's body acceleration differs
/// from the passive law's (measured 367.5 against 343.6 (m/s²)/m: the skyhook's 6.5 % less).
#[test]
fn the_semi_active_law_changes_the_response() {
    let run = |law: &str| {
        let (s, _) = setup(law);
        let (h, faults) = stepped_sine_in_loop(
            &s,
            Suspension::default(),
            Corner::Fl,
            1e-3,
            3.0,
            &SineOptions::default(),
        )
        .expect("run");
        assert!(faults.is_empty(), "{law}: {faults:?}");
        h[0].magnitude
    };
    let (passive, skyhook) = (run("passive"), run("on-off-skyhook"));
    assert!(
        (skyhook / passive - 1.0).abs() > 0.02,
        "passive {passive}, on-off skyhook {skyhook}"
    );
}
