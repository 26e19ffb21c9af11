//! Plant truth apart from controller belief: a pot whose gain is 3 % off the controller's
//! calibration moves the levelled ride height by what the calibration error predicts.
//!
//! The controller levels its *believed* stroke `s_c·(V − V0)` to the target; the strut's
//! true stroke is `s_p·(V − V0)`, so after levelling the true stroke is the believed one
//! times `s_p/s_c` (here 1.03). Quantisation, noise and the pot's linearity error are
//! switched off so the relation is exact but for the levelling's settle band.

use sdu_control::drive::Twist;
use sdu_model::UnitParams;
use sdu_sil::{Action, PlantParams, Rig, Scheduled, SilParams, SilSetup};
use sdu_sim::vehicle::{Floor, InitialConditions, Suspension};

/// (true absolute stroke, believed stroke) per corner after a 400 kg payload has been
/// levelled out, with `change` of the thesis unit on top of ideal sensors.
fn levelled(change: fn(&mut UnitParams)) -> [(f64, f64); 4] {
    let mut unit = UnitParams::THESIS;
    unit.pot.linearity_pct = 0.0;
    change(&mut unit);
    let mut sil = SilParams::THESIS;
    sil.pot.noise_v = 0.0;
    sil.accel.noise_v = 0.0;
    sil.adc.bits = 0;
    let mut setup = SilSetup::from_params(
        &unit,
        sdu_control::VehicleParams::THESIS,
        &sil,
        &PlantParams::THESIS,
        sdu_design::inputs::DesignInputs::THESIS
            .divider
            .plc_input_max_v,
        1,
    );
    setup.twin.unit.vehicle.mass_kg -= 400.0;
    let target_m = setup.control.units[0].levelling.target_stroke_m;
    let floor = Floor::flat();
    let script = vec![
        Scheduled::at(0.0, Action::Command(Twist::ZERO)),
        Scheduled::at(1.0, Action::Start),
        Scheduled::at(2.0, Action::Payload(400.0)),
    ];
    let mut rig = Rig::new(
        &setup,
        Suspension::default(),
        &floor,
        &InitialConditions::default(),
        script,
    )
    .expect("rig");
    rig.run_until(27.0, |_| {}).expect("runs");
    core::array::from_fn(|i| {
        let truth = target_m + rig.signals().corners[i].stroke_m;
        let belief = rig
            .controller()
            .unit(i)
            .expect("four units")
            .status()
            .stroke
            .stroke_m;
        (truth, belief)
    })
}

#[test]
fn a_three_percent_pot_gain_error_moves_the_levelled_ride_height_as_predicted() {
    let calibrated = levelled(|_| {});
    // The pot as built has 3 % more travel per volt than the controller believes.
    let miscalibrated = levelled(|u| u.pot.travel_m = 0.0515);
    for (i, (&(t_cal, b_cal), &(t_mis, b_mis))) in calibrated.iter().zip(&miscalibrated).enumerate()
    {
        // Calibrated: belief is truth.
        assert!(
            (t_cal - b_cal).abs() < 1e-6,
            "corner {i}: {t_cal} vs {b_cal}"
        );
        // Miscalibrated: truth = belief × 1.03 (the prediction), to a micrometre.
        let predicted = b_mis * 1.03;
        assert!(
            (t_mis - predicted).abs() < 1e-6,
            "corner {i}: true {t_mis} m, predicted {predicted} m"
        );
        // And the true ride height moved by about 3 % of the 25 mm target (both runs are
        // levelled inside the settle band of their believed stroke).
        let shift = t_mis - t_cal;
        assert!(
            (shift - 0.03 * b_mis).abs() < 2.0 * 0.0012 + 1e-6,
            "corner {i}: moved {shift} m, predicted {} m",
            0.03 * b_mis
        );
        assert!(
            shift > 0.4e-3,
            "corner {i}: the error must show ({shift} m)"
        );
    }
}
