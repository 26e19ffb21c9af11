//! The drive and divider changes of `configs/improved-drive.toml` (issue 23, item 4) against
//! hand calculations: the pot divider sized for its worst case, the VEC200 current limit
//! that protects the gearbox, and the diagonal held to the wheel-speed limit so that every
//! gearbox rating check can be made. The thesis unit's verdicts are checked alongside, so a
//! test fails if a key's default stops being the thesis unit.

use sdu_design::divider::{
    divider, e96_at_least, r1_for_worst_case, r1_for_worst_case_with, r2_for_worst_case,
};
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
    d.divider.live_zero = true;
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
    // Hand, the bound the PLC's 10 V alone: R1 = Rs·(1 + 15 %)·(24 V·(1 + 5 %)/10 V − 1)/(1 − 1 %)
    // = 1150·1.52/0.99 = 1765.66 Ω → E96 1.78 kΩ.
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
    // The controller's short threshold 9.75 V less the 0.05 V margin is lower than the
    // PLC's 10 V, so it governs: R1 = 1150·(25.2/9.7 − 1)/0.99 = 1856.2 Ω → E96 1.87 kΩ;
    // worst case high 25.2·1150/(1870·0.99 + 1150) = 9.6565 V; nominal 24·1000/2870 V.
    let mut no_zero = improved();
    no_zero.divider.live_zero = false;
    let x = divider(&no_zero).expect("divider");
    assert_eq!(x.r1_ohm, 1870.0);
    assert_eq!(x.r2_ohm, 0.0);
    assert!(
        close(x.v_out_max_v, 28980.0 / (1870.0 * 0.99 + 1150.0), 1e-12),
        "{}",
        x.v_out_max_v
    );
    assert!(x.v_out_max_v <= 9.7);
    assert!(close(x.v_out_v, 24000.0 / 2870.0, 1e-12), "{}", x.v_out_v);
    let thesis = divider(&DesignInputs::THESIS).expect("divider");
    assert!(close(thesis.r1_ohm, 1400.0, 1e-12));
    assert!(close(thesis.v_out_max_v, 28980.0 / 2536.0, 1e-12));
    assert_eq!(thesis.v_zero_min_v, 0.0);

    let c = checks(&no_zero);
    for key in ["pot.plc_range_worst_case", "pot.short_threshold_worst_case"] {
        assert_eq!(c.check(key).expect("check").status, Status::Pass, "{key}");
    }
    // Without the live zero the fully extended strut still reads as a broken wire.
    let open = c.check("pot.open_threshold_worst_case").expect("check");
    assert_eq!(open.status, Status::Fail);
    // The thesis unit's 10 V nominal full stroke is above the short threshold already.
    let c = checks(&DesignInputs::THESIS);
    for key in [
        "pot.plc_range_worst_case",
        "pot.short_threshold_worst_case",
        "pot.open_threshold_worst_case",
    ] {
        assert_eq!(c.check(key).expect("check").status, Status::Fail, "{key}");
    }
}

#[test]
fn the_live_zero_keeps_both_end_stops_inside_the_controllers_window() {
    // Hand: V_max = 9.75 − 0.05, V_min = 0.25 + 0.05; k = (25.2/9.7 − 1)/0.99 = 1.614079;
    // R2 = 0.3·1150·(1 + 1.01·k)/(0.99·(22.8 − 0.3) − 0.3·k·1.01²) = 41.66 Ω → E96 42.2 Ω;
    // R1 = (25.2/9.7 − 1)·(1150 + 42.2·1.01)/0.99 = 1925.0 Ω → E96 1.96 kΩ.
    let k = (25.2 / 9.7 - 1.0) / 0.99;
    let r2_hand = 0.3 * 1150.0 * (1.0 + 1.01 * k) / (0.99 * 22.5 - 0.3 * k * 1.01 * 1.01);
    let r2 = r2_for_worst_case(24.0, 9.7, 0.3, 1000.0, 0.05, 0.01, 0.15);
    assert!(close(r2, r2_hand, 1e-12), "{r2} against {r2_hand}");
    assert!(close(r2, 41.66, 1e-3), "{r2}");
    let r1 = r1_for_worst_case_with(24.0, 9.7, 1000.0, 42.2, 0.05, 0.01, 0.15);
    assert!(close(
        r1,
        (25.2 / 9.7 - 1.0) * (1150.0 + 42.2 * 1.01) / 0.99,
        1e-12
    ));
    assert_eq!(
        r1_for_worst_case_with(24.0, 9.7, 1000.0, 0.0, 0.05, 0.01, 0.15),
        r1_for_worst_case(24.0, 9.7, 1000.0, 0.05, 0.01, 0.15)
    );

    let inp = improved();
    let x = divider(&inp).expect("divider");
    assert_eq!((x.r1_ohm, x.r2_ohm), (1960.0, 42.2));
    // The two worst cases, each from the divider equation by hand.
    let zero_min = 22.8 * 42.2 * 0.99 / (1960.0 * 1.01 + 1150.0 + 42.2 * 0.99);
    let full_max = 25.2 * (1150.0 + 42.2 * 1.01) / (1960.0 * 0.99 + 1150.0 + 42.2 * 1.01);
    assert!(close(x.v_zero_min_v, zero_min, 1e-12), "{}", x.v_zero_min_v);
    assert!(close(x.v_out_max_v, full_max, 1e-12), "{}", x.v_out_max_v);
    assert!(x.v_zero_min_v >= 0.3 && x.v_out_max_v <= 9.7);
    assert!(close(x.v_zero_v, 24.0 * 42.2 / 3002.2, 1e-12));
    assert!(close(x.v_out_v, 24.0 * 1042.2 / 3002.2, 1e-12));
    assert!(close(
        x.stroke_per_volt_m_per_v(0.05),
        0.05 / (24.0 * 1000.0 / 3002.2),
        1e-12
    ));
    let c = checks(&inp);
    for key in [
        "pot.plc_range_worst_case",
        "pot.short_threshold_worst_case",
        "pot.open_threshold_worst_case",
    ] {
        assert_eq!(c.check(key).expect("check").status, Status::Pass, "{key}");
    }
    // The check follows the controller's window: the thesis divider's worst case (11.427 V)
    // passes a short threshold above it and fails one just below it.
    for (threshold, want) in [(11.5, Status::Pass), (11.4, Status::Fail)] {
        let mut fixed = DesignInputs::THESIS.with_unit(&UnitParams::THESIS);
        fixed.divider.controller_short_above_v = threshold;
        let c = checks(&fixed);
        let k = c.check("pot.short_threshold_worst_case").expect("check");
        assert_eq!((k.capacity, k.status), (threshold, want));
    }
}

#[test]
fn a_divider_that_cannot_be_built_is_refused_with_the_key() {
    // The live zero needs the worst-case sizing.
    let mut inp = DesignInputs::THESIS.with_unit(&UnitParams::THESIS);
    inp.divider.live_zero = true;
    let e = divider(&inp).expect_err("refused").to_string();
    assert!(e.contains("design.divider.live_zero"), "{e}");
    // A margin that closes the window.
    let mut inp = improved();
    inp.divider.window_margin_v = 4.8;
    let e = divider(&inp).expect_err("refused").to_string();
    assert!(e.contains("design.divider.window_margin_v"), "{e}");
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

#[test]
fn the_pots_worst_dissipation_is_at_the_resistance_it_peaks_on() {
    // P = V_i²·R_s/(R_o + R_s)² rises with R_s while R_s < R_o = R_1 + R_2: the thesis's
    // R_1⁻ = 1386 Ω is above the pot's R_s⁺ = 1150 Ω, so the worst case is at R_s⁺:
    // 25.2²·1150/(1386 + 1150)² = 0.11356 W (not at R_s⁻ = 850 Ω: 0.10796 W).
    let x = divider(&DesignInputs::THESIS).expect("divider");
    let hand = 25.2f64.powi(2) * 1150.0 / (1386.0f64 + 1150.0).powi(2);
    assert!(
        close(x.pot_power_max_w, hand, 1e-12),
        "{}",
        x.pot_power_max_w
    );
    // Every other corner of the tolerance box dissipates less.
    for (ts, tr, tp) in [(1.05, 0.99, 0.85), (1.05, 1.01, 1.15), (0.95, 0.99, 1.15)] {
        let (vi, r1, rs) = (24.0 * ts, 1400.0 * tr, 1000.0 * tp);
        let p = vi * vi * rs / (r1 + rs) / (r1 + rs);
        assert!(p <= x.pot_power_max_w, "{ts} {tr} {tp}: {p}");
    }
    // The live-zero divider's current and R_1 power count R_2.
    let r = run(
        Calc::Divider,
        Method::Physical,
        &improved(),
        &DesignData::embedded().expect("data"),
        &External::default(),
    )
    .expect("report");
    let row = |k: &str| {
        r.rows
            .iter()
            .find(|x| x.key == k)
            .and_then(|x| x.value.as_f64())
            .unwrap_or_else(|| panic!("{k}"))
    };
    assert!(
        close(row("current"), 24.0 / 3002.2 * 1e3, 1e-12),
        "{}",
        row("current")
    );
}

#[test]
fn a_resistance_too_small_for_a_series_value_comes_back_as_it_is() {
    // Its decade underflows: no E96 value, and no loop without end.
    assert_eq!(e96_at_least(1e-310), 1e-310);
    assert_eq!(e96_at_least(f64::MIN_POSITIVE), f64::MIN_POSITIVE);
    // A large one still gets its series value (or itself where the next decade overflows).
    let big = e96_at_least(1e307);
    assert!(big.is_finite() && big >= 1e307, "{big}");
}
