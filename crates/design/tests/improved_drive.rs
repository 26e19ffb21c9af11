//! The drive and divider changes of `configs/improved-drive.toml` (issue 23, item 4) against
//! hand calculations: the pot divider sized for its worst case, the VEC200 current limit
//! that protects the gearbox, and the diagonal held to the wheel-speed limit so that every
//! gearbox rating check can be made. The thesis unit's verdicts are checked alongside, so a
//! test fails if a key's default stops being the thesis unit.

use sdu_design::divider::{divider, e96_at_least, r1_for_worst_case};
use sdu_design::{Calc, DesignData, DesignInputs, External, Method, Status, run};
use sdu_model::UnitParams;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

/// The overlay's design and hardware values on the thesis unit.
fn improved() -> DesignInputs {
    let mut u = UnitParams::THESIS;
    u.drive.controller_torque_limit_n_m = 3.75;
    let mut d = DesignInputs::THESIS;
    d.vehicle.diagonal_at_wheel_speed_limit = true;
    d.divider.size_for_worst_case = true;
    d.with_unit(&u)
}

fn checks(inp: &DesignInputs) -> sdu_design::report::Report {
    let data = DesignData::embedded().expect("data");
    run(
        Calc::Checks,
        Method::Physical,
        inp,
        &data,
        &External::default(),
    )
    .expect("checks")
}

#[test]
fn the_worst_case_divider_keeps_the_pot_inside_the_plc_range() {
    // Hand: R1 = Rs·(1 + 15 %)·(24 V·(1 + 5 %)/10 V − 1)/(1 − 1 %) = 1150·1.52/0.99
    // = 1765.66 Ω → E96 1.78 kΩ; worst case high 25.2·1150/(1780·0.99 + 1150) = 9.951 V;
    // nominal 24·1000/2780 = 8.633 V. The thesis's 1.4 kΩ: 25.2·1150/(1386 + 1150) = 11.427 V.
    let r1 = r1_for_worst_case(24.0, 10.0, 1000.0, 0.05, 0.01, 0.15);
    assert!(close(r1, 1150.0 * 1.52 / 0.99, 1e-12), "{r1}");
    assert_eq!(e96_at_least(r1), 1780.0);
    assert_eq!(e96_at_least(1780.0), 1780.0, "a series value is kept");
    assert_eq!(
        e96_at_least(9800.0),
        10000.0,
        "past 9.76 kΩ: the next decade"
    );
    assert_eq!(e96_at_least(1766.0), 1780.0);
    let x = divider(&improved()).expect("divider");
    assert_eq!(x.r1_ohm, 1780.0);
    assert!(
        close(x.v_out_max_v, 28980.0 / 2912.2, 1e-12),
        "{}",
        x.v_out_max_v
    );
    assert!(close(x.v_out_v, 24000.0 / 2780.0, 1e-12), "{}", x.v_out_v);
    let thesis = divider(&DesignInputs::THESIS).expect("divider");
    assert!(close(thesis.r1_ohm, 1400.0, 1e-12));
    assert!(close(thesis.v_out_max_v, 28980.0 / 2536.0, 1e-12));

    let c = checks(&improved());
    let pot = c.check("pot.plc_range_worst_case").expect("check");
    assert_eq!(pot.status, Status::Pass);
    let c = checks(&DesignInputs::THESIS);
    let pot = c.check("pot.plc_range_worst_case").expect("check");
    assert_eq!(pot.status, Status::Fail);
}

#[test]
fn the_current_limit_holds_the_gearbox_input_torque_to_its_rating() {
    // Hand: 3.75 N·m × 20 × 0.82 = 61.50 N·m ≤ 61.53 N·m (App. R); the thesis unit's
    // 14.2 N·m (Table Q.2) gives 232.88 N·m.
    let c = checks(&improved());
    let k = c.check("gearbox.motor_peak_torque").expect("check");
    assert!(close(k.demand, 61.5, 1e-12), "{}", k.demand);
    assert_eq!(k.status, Status::Pass);
    let t = checks(&DesignInputs::THESIS);
    let k = t.check("gearbox.motor_peak_torque").expect("check");
    assert!(close(k.demand, 14.2 * 20.0 * 0.82, 1e-12));
    assert_eq!(k.status, Status::Fail);
    // The limit is also what full throttle gives: the motor torque check counts it.
    let m = c.check("motor.torque_at_speed").expect("check");
    assert!(m.capacity <= 3.75 && m.status == Status::Pass, "{m:?}");
}

#[test]
fn at_the_wheel_speed_limit_every_gearbox_rating_can_be_checked_and_passes() {
    // Hand: ω_max = 3000 rpm/20 = 15.708 rad/s; the diagonal at ω_max·r/√2 = 1.055 m/s
    // turns the driven wheels at √2·v/r = 15.708 rad/s, the motor at 3000 rpm, the rating
    // speed (the thesis unit: √2·1.3/0.095 rad/s, 3696 rpm).
    let c = checks(&improved());
    let speed = c.check("gearbox.rating_speed").expect("check");
    assert!(close(speed.demand, 3000.0, 1e-9), "{}", speed.demand);
    for key in [
        "gearbox.output_torque",
        "gearbox.output_torque_service_factor",
        "gearbox.rating_speed",
        "gearbox.motor_peak_torque",
        "gearbox.thermal_power",
    ] {
        let k = c.check(key).expect(key);
        assert_eq!(k.status, Status::Pass, "{key}: {k:?}");
    }
    // Not checkable on any unit: the data sheets lack the datum (App. Q, App. R).
    for key in ["gearbox.motor_stall_torque", "gearbox.input_power"] {
        assert_eq!(c.check(key).expect(key).status, Status::NotCheckable);
    }
    assert!(
        c.checks.iter().all(|k| k.status != Status::Fail),
        "no rating check fails"
    );
    let t = checks(&DesignInputs::THESIS);
    let speed = t.check("gearbox.rating_speed").expect("check");
    assert!(close(speed.demand, 3696.0, 1e-3), "{}", speed.demand);
    assert_eq!(speed.status, Status::NotCheckable);
}
