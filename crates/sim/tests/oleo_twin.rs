//! The actuated oleo strut twin: ride height from the ideal gas law, mass conservation over a
//! fill/vent cycle, the 600 → 1000 kg refill, and the plunger's alarm.

mod common;

use common::thesis_unit;
use sdu_model::UnitParams;
use sdu_sim::actuation::{parse_actuation, parse_load};
use sdu_sim::{Concept, Form, FrameKind, RoadSpec, RunResult, RunSpec, simulate};

const R_AIR: f64 = 287.05; // J/(kg·K), dry air

fn run(p: &UnitParams, actuate: &str, load: &str, duration_s: f64) -> RunResult {
    let mut s = RunSpec::thesis_bump(Concept::Oleo, Form::Physical, FrameKind::TwoDof);
    s.road = RoadSpec::Flat;
    s.duration_s = duration_s;
    s.sample_rate_hz = 1000.0;
    s.actuation = parse_actuation(actuate, p.plunger.travel_steps()).expect("script");
    s.load_steps = parse_load(load).expect("load");
    simulate(p, &s).expect("runs")
}

fn last(r: &RunResult, col: &str) -> f64 {
    *r.series.column(col).and_then(|c| c.last()).expect("column")
}

/// The areas by hand (SPEC §2.4): the load and the oil on the outer bore, the gas under the
/// floating piston in the inner cylinder.
fn areas(p: &UnitParams) -> (f64, f64) {
    let a = |r: f64| std::f64::consts::PI * r * r;
    (a(p.oleo.outer_radius_m), a(p.oleo.inner_radius_m))
}

/// Ideal gas at rest: the strut stroke that carries `mass_kg` with `gas_kg` of gas. The gas
/// column is `gas_column_m` at the static stroke and loses `A_outer/A_inner` per unit stroke.
fn closed_form_stroke(p: &UnitParams, mass_kg: f64, gas_kg: f64) -> f64 {
    let (a_outer, a_inner) = areas(p);
    let pressure = mass_kg * p.gravity_m_s2 / a_outer + p.atmosphere_abs_pa;
    let volume = gas_kg * R_AIR * p.pneumatics.temperature_k / pressure;
    let column = volume / a_inner;
    p.oleo.static_stroke_m + (p.oleo.gas_column_m - column) * a_inner / a_outer
}

#[test]
fn equilibrium_stroke_follows_the_ideal_gas_law() {
    let p = thesis_unit();
    // Charged for 250 kg at 25 mm; +60 kg at 0.1 s; settle.
    let r = run(&p, "", "0.1s:+60kg", 4.0);
    let gas = last(&r, "gas_mass_kg");
    let s_sim = last(&r, "absolute_stroke_m");
    let s_cf = closed_form_stroke(&p, 310.0, gas);
    assert!(
        s_sim > p.oleo.static_stroke_m + 1e-3,
        "the strut must compress under the extra load"
    );
    assert!(
        (s_sim - s_cf).abs() < 2e-5,
        "simulated {s_sim} m vs ideal gas {s_cf} m"
    );
    // The gas mass did not change (valves closed).
    let g0 = r.series.column("gas_mass_kg").expect("gas")[0];
    assert_eq!(gas, g0);
}

#[test]
fn fill_and_vent_cycle_conserves_mass_and_the_reservoir_pays_for_it() {
    let p = thesis_unit();
    let r = run(
        &p,
        "0.2s:fill=on; 0.26s:fill=off; 1.0s:vent=on; 1.03s:vent=off",
        "",
        2.0,
    );
    let gas = r.series.column("gas_mass_kg").expect("gas");
    let res = r.series.column("reservoir_pressure_gauge_pa").expect("res");
    let v_res = p.pneumatics.reservoir_volume_m3;
    let t = p.pneumatics.temperature_k;
    let m_res = |pg: f64| (pg + p.atmosphere_abs_pa) * v_res / (R_AIR * t);
    let (g0, g_peak, g_end) = (
        gas[0],
        gas.iter().fold(0.0f64, |a, &b| a.max(b)),
        gas[gas.len() - 1],
    );
    let moved_in = m_res(res[0]) - m_res(res[res.len() - 1]);
    assert!(
        g_peak > g0 * 1.05,
        "the fill added gas: {g0} -> {g_peak} kg"
    );
    assert!(g_end < g_peak, "the vent removed gas");
    // Gas gained from the reservoir equals what the reservoir lost (to 1e-9 of the total).
    let vented = g0 + moved_in - g_end;
    assert!(vented > 0.0);
    // Reservoir pressure drop = moved mass · R·T / V (ideal gas), independently:
    let dp_expected = moved_in * R_AIR * t / v_res;
    assert!(((res[0] - res[res.len() - 1]) - dp_expected).abs() < 1e-9 * res[0]);
    // Conservation over the whole cycle: strut + reservoir + vented is constant.
    let vented_col = r.series.column("vented_gas_mass_kg").expect("vented");
    let total0 = g0 + m_res(res[0]);
    for i in 0..gas.len() {
        let total = gas[i] + m_res(res[i]) + vented_col[i];
        assert!(
            (total - total0).abs() <= 1e-9 * total0,
            "sample {i}: {total} vs {total0}"
        );
    }
    assert!((vented_col[vented_col.len() - 1] - vented).abs() <= 1e-9 * total0);
}

#[test]
fn refill_from_600_to_1000_kg_restores_the_ride_height() {
    // Vehicle 600 kg -> 150 kg per unit, charged for 25 mm; at 0.2 s the load rises to 250 kg
    // per unit; at 1 s the fill valve opens. Find (bisection) how long it must stay open to
    // bring the ride height back to 25 mm, and check that against ISO 6358 bounds.
    let mut p = thesis_unit();
    p.sprung_mass_kg = 150.0;
    let (a, a_inner) = areas(&p); // the load on A_outer, the gas volume in A_inner
    let t = p.pneumatics.temperature_k;
    let column = a_inner * p.oleo.gas_column_m; // gas volume at the 25 mm ride height
    let m_for =
        |mass: f64| (mass * p.gravity_m_s2 / a + p.atmosphere_abs_pa) * column / (R_AIR * t);
    let dm = m_for(250.0) - m_for(150.0);
    let on = 1.0;
    let delay_diff = p.pneumatics.valve_on_delay_s - p.pneumatics.valve_off_delay_s;
    let final_stroke = |open_s: f64| {
        let off = on + open_s + delay_diff;
        let r = run(
            &p,
            &format!("{on}s:fill=on; {off:.6}s:fill=off"),
            "0.2s:+100kg",
            3.0,
        );
        (
            last(&r, "absolute_stroke_m"),
            last(&r, "reservoir_pressure_gauge_pa"),
            last(&r, "gas_mass_kg"),
        )
    };
    let (mut lo, mut hi) = (0.0, 0.2);
    for _ in 0..20 {
        let mid = 0.5 * (lo + hi);
        // Too little gas leaves the strut compressed (stroke above the target).
        if final_stroke(mid).0 > p.oleo.static_stroke_m {
            lo = mid
        } else {
            hi = mid
        }
    }
    let open_s = 0.5 * (lo + hi);
    let (s_end, res_end, gas_end) = final_stroke(open_s);
    assert!((s_end - p.oleo.static_stroke_m).abs() < 1e-4, "{s_end}");
    // The gas that went in is what the ideal gas law asks for.
    assert!(((gas_end - m_for(150.0)) / dm - 1.0).abs() < 0.01);
    // ISO 6358 bounds on the open time: the flow lies between the flow into the strut at its
    // lowest pressure (150 kg static) and at the reservoir-side peak it can reach.
    let valve = sdu_model::pneumatics::Iso6358::from_nominal_flow(170.0, 0.3, p.atmosphere_abs_pa);
    let p_res = p.pneumatics.reservoir_pressure_gauge_pa + p.atmosphere_abs_pa;
    let q_max = valve.mass_flow_kg_s(p_res, 150.0 * p.gravity_m_s2 / a + p.atmosphere_abs_pa, t);
    let q_min = valve.mass_flow_kg_s(p_res, 10e5 + p.atmosphere_abs_pa, t);
    assert!(
        open_s > dm / q_max && open_s < dm / q_min,
        "{open_s} s not in [{}, {}]",
        dm / q_max,
        dm / q_min
    );
    // Reservoir pressure after: the moved gas at the reservoir's R·T/V.
    let moved = gas_end - m_for(150.0);
    let expect = p.pneumatics.reservoir_pressure_gauge_pa
        - moved * R_AIR * t / p.pneumatics.reservoir_volume_m3;
    assert!(
        (res_end - expect).abs() < 1e-6 * p_res,
        "{res_end} vs {expect}"
    );
    eprintln!(
        "refill 150 -> 250 kg per unit: Δm = {:.4} g, valve open {:.1} ms (+{:.0} ms switching), reservoir {:.4} -> {:.4} bar gauge",
        dm * 1e3,
        open_s * 1e3,
        p.pneumatics.valve_on_delay_s * 1e3,
        p.pneumatics.reservoir_pressure_gauge_pa / 1e5,
        res_end / 1e5
    );
}

#[test]
fn plunger_command_beyond_the_motor_raises_the_alarm() {
    let mut p = thesis_unit();
    let ok = run(&p, "0.1s:plunger=250", "", 0.6);
    assert_eq!(last(&ok, "plunger_position_steps"), 250.0);
    assert_eq!(
        ok.series
            .column("stepper_alarm")
            .expect("alarm")
            .iter()
            .fold(0.0f64, |a, &b| a.max(b)),
        0.0
    );
    // A pulse generator set faster than the pull-out curve allows against the plunger load.
    p.plunger.max_rate_steps_per_s = 0.95 * p.plunger.pull_out_zero_rate_steps_per_s;
    p.plunger.accel_steps_per_s2 *= 10.0; // so the 250-step move reaches that rate
    let bad = run(&p, "0.1s:plunger=250", "", 0.6);
    let alarm = bad.series.column("stepper_alarm").expect("alarm");
    assert_eq!(
        alarm.iter().fold(0.0f64, |a, &b| a.max(b)),
        1.0,
        "alarm must be raised"
    );
    assert!(
        last(&bad, "plunger_position_steps") < 250.0,
        "the stalled plunger did not reach its target"
    );
}

#[test]
fn the_plunger_changes_the_orifice_and_the_damping() {
    // The orifice force at a given stroke rate scales with (A_full/A)² for the quadratic term.
    let p = thesis_unit();
    let r = run(&p, "0.1s:plunger=250", "", 0.5);
    assert!((last(&r, "orifice_opening") - p.plunger.min_area_fraction).abs() < 1e-12);
    let strut = |frac: f64| {
        let mut s = sdu_model::strut::ActuatedOleo::new(
            &p.oleo,
            &p.oil,
            &sdu_sim::concept::pneumatic_params(&p),
            p.sprung_mass_kg * p.gravity_m_s2,
            p.atmosphere_abs_pa,
        );
        s.area_fraction = frac;
        s
    };
    let v = 0.1;
    let (f_open, f_closed) = (strut(1.0).orifice_force_n(v), strut(0.1).orifice_force_n(v));
    // Both orifice terms scale with 1/A²: the quadratic loss directly, the laminar one as 1/d⁴.
    assert!(
        (f_closed / f_open - 100.0).abs() < 1e-9,
        "{f_open} N -> {f_closed} N"
    );
    // And the full-open force is the closed form ρ·A_p³·v²/(2·Cd²·A_o²) + laminar, with the
    // flow Q = A_p·v of the outer bore (SPEC §2.4).
    let a_p = areas(&p).0;
    let a_o = std::f64::consts::PI * p.oleo.orifice_radius_m.powi(2);
    let rho = p.oil.density_kg_m3;
    let mu = rho * p.oil.kinematic_viscosity_m2_s;
    let cd = p.oleo.discharge_coefficient;
    let d = 2.0 * p.oleo.orifice_radius_m;
    let expect = rho * a_p.powi(3) * v * v / (2.0 * cd * cd * a_o * a_o)
        + a_p * a_p * 128.0 * mu * p.oleo.orifice_length_m * v / (std::f64::consts::PI * d.powi(4));
    assert!((f_open / expect - 1.0).abs() < 1e-12);
}

#[test]
fn run_setting_errors_name_the_setting_not_an_option() {
    let p = thesis_unit();
    let mut s = RunSpec::thesis_bump(Concept::Coilover, Form::Physical, FrameKind::TwoDof);
    s.duration_s = 0.1;
    s.actuation = parse_actuation("0.05s:fill=on", p.plunger.travel_steps()).expect("script");
    let e = simulate(&p, &s).expect_err("a coilover has no valves");
    assert!(
        matches!(
            e,
            sdu_sim::SimError::NotActuated {
                concept: "coilover",
                form: "physical"
            }
        ),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "the coilover strut (physical form) has no valves or plunger to actuate; only the oleo strut in the physical form has them"
    );
    s.actuation.clear();
    s.speed_m_s = 0.0;
    let e = simulate(&p, &s).expect_err("no speed");
    assert_eq!(
        e.to_string(),
        "speed 0 [m/s]: allowed 0 < value <= 20 [m/s]"
    );
    assert!(
        matches!(e, sdu_sim::SimError::Setting { setting, value: 0.0 } if std::ptr::eq(setting, &sdu_sim::simulate::SPEED))
    );
    s.speed_m_s = 1.0;
    s.duration_s = 4000.0;
    let e = simulate(&p, &s).expect_err("too long");
    assert_eq!(
        e.to_string(),
        "duration 4000 [s]: allowed 0 < value <= 3600 [s]"
    );
}
