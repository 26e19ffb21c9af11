//! Rating checks the thesis did not make: each chosen component's rating against the
//! demand of the chosen method, PASS/FAIL with the margin `capacity/demand − 1`.
//!
//! - Gearbox (App. R): rated output torque 61.53 N·m (and × the service factor 1.8);
//!   the torque the motor can push through it at stall; input power against the
//!   requested power (peak) and the thermal power (longest constant-speed state); input
//!   speed against the rated 3000 rpm.
//! - Motor (App. Q, Tables Q.1/Q.2 interpolated): torque available at the required motor
//!   speed, through the gearbox ratio and efficiency, against the wheel torque; the required
//!   speed inside the tested range; the supply current at the required motor torque against
//!   the VEC200's rated 70 A (Table Q.3).
//! - Bearings (SKF FY 20 TF / FY 25 TF): static equivalent load against `C0/s0`; axial
//!   load against `0.25·C0` and against the grub-screw locking's `≈ 0.2·C` (SKF).
//! - Valves (App. T): the strut's peak gas pressure (thesis: 9.17 bar, §7.2.3; physical:
//!   the bump simulation the caller passes in [`External`]) and the reservoir pressure
//!   against the 22 bar medium-pressure rating.
//! - Stepper (App. N): the App. M torque demand against the holding torque (and, physical,
//!   against the pull-out torque at the pulse-rate limit).
//! - Pot (eq. 7.3, App. S): full-stroke voltage within the PLC's input range, nominal and
//!   with tolerances; pot dissipation; pot travel against the strut stroke.
//! - Wheel slip: the most-loaded driven wheel's traction against μ_s·N.

use crate::bearings::{self, static_equivalent};
use crate::divider::divider;
use crate::drive::{self, MotionState};
use crate::gearbox::design_point;
use crate::report::{Check, Report};
use crate::{DesignData, DesignError, DesignInputs, External, Method, stepper};
use sdu_model::strut::OleoAreas;

/// The `checks` report.
pub fn report(
    inp: &DesignInputs,
    data: &DesignData,
    method: Method,
    ext: &External,
) -> Result<Report, DesignError> {
    let gb = &inp.gearbox;
    inp.validate()?;
    let p = design_point(inp, method)?;
    let dr = drive::drive(inp, method)?;
    let mut r = Report::new(
        "checks",
        method,
        "Component ratings against the demands (the checks the thesis missed)",
    );
    let eta = gb.efficiency;
    let i = gb.ratio;
    let tbl = &data.motor_table;
    let motor = tbl.designation.as_str();

    // Demand rows.
    r.push(
        "demand.wheel_torque",
        "design wheel torque",
        p.wheel_torque_n_m,
        "N·m",
        2,
        "Table 5.5",
    );
    r.push(
        "demand.wheel_rpm",
        "design wheel speed",
        p.wheel_rpm,
        "rpm",
        2,
        "Table 5.5",
    );
    r.push(
        "demand.wheel_power",
        "design wheel power",
        p.wheel_power_w,
        "W",
        2,
        "eq. 5.1",
    );
    let n_motor = i * p.wheel_rpm;
    let t_motor = p.wheel_torque_n_m / (i * eta);
    r.push(
        "demand.motor_rpm",
        "motor speed i·n",
        n_motor,
        "rpm",
        1,
        "eq. 5.3",
    );
    r.push(
        "demand.motor_torque",
        "motor torque T/(i·η)",
        t_motor,
        "N·m",
        3,
        "eq. 5.2",
    );

    // Gearbox.
    r.checks.push(Check::new(
        "gearbox.output_torque",
        "gearbox rated output torque ≥ wheel torque",
        p.wheel_torque_n_m,
        gb.rated_output_torque_n_m,
        "N·m",
        2,
        "App. R, Table 5.5",
    ));
    r.checks.push(
        Check::new(
            "gearbox.output_torque_service_factor",
            "rated output torque × service factor ≥ wheel torque",
            p.wheel_torque_n_m,
            gb.rated_output_torque_n_m * gb.service_factor,
            "N·m",
            2,
            "App. R",
        )
        .with_note(
            "the most the datasheet allows, if 61.53 N·m is the application torque at fs = 1.8",
        ),
    );
    let stall = tbl.max_torque_n_m() * i * eta;
    r.checks.push(
        Check::new(
            "gearbox.motor_stall_torque",
            format!("gearbox rated output torque ≥ {motor} peak torque × i × η"),
            stall,
            gb.rated_output_torque_n_m,
            "N·m",
            2,
            "App. Q, App. R",
        )
        .with_note("a blocked wheel at full throttle; needs a controller current limit"),
    );
    r.checks.push(Check::new(
        "gearbox.input_power",
        "gearbox requested (rated) input power ≥ wheel power / η",
        p.wheel_power_w / eta,
        gb.requested_power_w,
        "W",
        1,
        "App. R",
    ));
    let continuous_w = dr
        .states
        .iter()
        .filter(|s| {
            matches!(
                s.state,
                MotionState::StraightConstant | MotionState::DiagonalConstant
            )
        })
        .map(drive::StateResult::power_w)
        .fold(0.0, f64::max);
    r.checks.push(
        Check::new(
            "gearbox.thermal_power",
            "gearbox thermal power ≥ constant-speed wheel power / η",
            continuous_w / eta,
            gb.thermal_power_w,
            "W",
            1,
            "App. R",
        )
        .with_note("the larger constant-speed state (diagonal: 30 s, Table 5.4)"),
    );
    r.checks.push(Check::new(
        "gearbox.input_speed",
        "gearbox rated input speed ≥ motor speed",
        n_motor,
        gb.input_speed_rpm,
        "rpm",
        1,
        "App. R",
    ));

    // Motor.
    let (lo, hi) = tbl.speed_range();
    let available = tbl.torque_at_speed(n_motor);
    let mut c = Check::new(
        "motor.torque_at_speed",
        format!("{motor} torque at the required speed × i × η ≥ wheel torque"),
        p.wheel_torque_n_m,
        available.map_or(0.0, |t| t * i * eta),
        "N·m",
        2,
        "App. Q (Tables Q.1/Q.2)",
    );
    if available.is_none() {
        c = c.with_note(format!(
            "{n_motor:.0} rpm is outside the tested {lo:.0}–{hi:.0} rpm"
        ));
    }
    r.checks.push(c);
    r.checks.push(Check::new(
        "motor.speed",
        format!("{motor} highest tested speed ≥ motor speed"),
        n_motor,
        hi,
        "rpm",
        0,
        "App. Q",
    ));
    let current = tbl.current_at_torque(t_motor);
    let mut c = Check::new(
        "controller.current",
        "VEC200 rated current ≥ motor current at the required torque",
        current.unwrap_or(f64::INFINITY),
        inp.motor.controller_rated_current_a,
        "A",
        1,
        "App. Q (Tables Q.1–Q.3)",
    );
    if current.is_none() {
        c = c.with_note("the required motor torque is outside the motor table");
    }
    r.checks.push(c);

    // Bearings.
    let b = bearings::bearings(inp, method)?;
    let bi = &inp.bearings;
    let s0 = bi.static_safety_factor_min;
    r.checks.push(
        Check::new(
            "bearings.a.static",
            "FY 20 TF (A): C0/s0 ≥ static equivalent load",
            b.a.p0_n,
            bi.radial.static_rating_n / s0,
            "N",
            1,
            "Table 7.2, SKF",
        )
        .with_note(format!("{} ({})", b.a.case, b.a.wheel)),
    );
    r.checks.push(
        Check::new(
            "bearings.b.static",
            "FY 25 TF (B): C0/s0 ≥ static equivalent load",
            static_equivalent(b.b.radial_n, b.b.axial_n),
            bi.thrust.static_rating_n / s0,
            "N",
            1,
            "Table 7.2, SKF",
        )
        .with_note(format!("{} ({})", b.b.case, b.b.wheel)),
    );
    r.checks.push(Check::new(
        "bearings.b.axial",
        "FY 25 TF (B): 0.25·C0 ≥ axial load",
        b.b.axial_n,
        0.25 * bi.thrust.static_rating_n,
        "N",
        1,
        "SKF",
    ));
    r.checks.push(Check::new(
        "bearings.b.axial_locking",
        "FY 25 TF (B): grub-screw locking ≈ 0.2·C ≥ axial load",
        b.b.axial_n,
        0.2 * bi.thrust.dynamic_rating_n,
        "N",
        1,
        "SKF",
    ));

    // Valves.
    // The load on the outer bore (SPEC §2.4), the twin's areas.
    let static_gauge = OleoAreas::of(&inp.unit.oleo)
        .static_gauge_pa(inp.unit.sprung_mass_kg * inp.unit.gravity_m_s2);
    let (peak, note) = match method {
        Method::Thesis => (
            inp.checks.thesis_peak_pressure_gauge_pa,
            "the thesis's expected maximum dynamic pressure (§7.2.3)".to_string(),
        ),
        Method::Physical => match ext.strut_peak_gas_pressure_gauge_pa {
            Some(pk) => (
                pk,
                "peak gas pressure of the physical bump simulation (2-DOF)".to_string(),
            ),
            None => (
                static_gauge,
                "no simulation given: static pressure m·g/A_outer only".to_string(),
            ),
        },
    };
    let vmax = inp.unit.pneumatics.valve_max_pressure_gauge_pa;
    r.checks.push(
        Check::new(
            "valve.strut_pressure",
            "valve medium pressure rating ≥ strut peak gas pressure",
            peak / 1e5,
            vmax / 1e5,
            "bar",
            2,
            "App. T, §7.2.3",
        )
        .with_note(note),
    );
    r.checks.push(Check::new(
        "valve.reservoir_pressure",
        "fill-valve medium pressure rating ≥ reservoir pressure",
        inp.unit.pneumatics.reservoir_pressure_gauge_pa / 1e5,
        vmax / 1e5,
        "bar",
        2,
        "App. T",
    ));
    if let Some(oil) = ext.strut_peak_oil_pressure_gauge_pa {
        r.push(
            "demand.strut_peak_oil_pressure",
            "strut peak oil pressure (bump simulation)",
            oil / 1e5,
            "bar",
            2,
            "§4.6.3",
        );
    }

    // Stepper.
    let sd = stepper::demand(inp, method, ext)?;
    let pl = &inp.unit.plunger;
    r.checks.push(Check::new(
        "stepper.holding_torque",
        "SS2421 holding torque ≥ App. M torque demand",
        sd.torque_n_m,
        pl.holding_torque_n_m,
        "N·m",
        4,
        "App. M, App. N",
    ));
    if method == Method::Physical {
        r.checks.push(
            Check::new(
                "stepper.pull_out_at_max_rate",
                "pull-out torque at the pulse-rate limit ≥ torque demand",
                sd.torque_n_m,
                pl.pull_out_torque_n_m(pl.max_rate_steps_per_s),
                "N·m",
                4,
                "App. N",
            )
            .with_note("linear pull-out model (assumed)"),
        );
    }

    // Pot.
    let dv = divider(inp)?;
    let plc = inp.divider.plc_input_max_v;
    r.checks.push(Check::new(
        "pot.plc_range_nominal",
        "PLC input range ≥ pot full-stroke voltage (nominal)",
        dv.v_out_v,
        plc,
        "V",
        3,
        "eq. 7.3",
    ));
    r.checks.push(
        Check::new(
            "pot.plc_range_worst_case",
            "PLC input range ≥ pot full-stroke voltage (supply, resistor, pot tolerances)",
            dv.v_out_max_v,
            plc,
            "V",
            3,
            "eq. 7.3, App. S",
        )
        .with_note("the nominal design sits exactly at the top of the range"),
    );
    r.checks.push(Check::new(
        "pot.dissipation",
        "LP-50FP rated dissipation ≥ pot dissipation (worst case)",
        dv.pot_power_max_w,
        inp.divider.pot_rated_dissipation_w,
        "W",
        3,
        "App. S",
    ));
    r.checks.push(Check::new(
        "pot.travel",
        "pot electrical travel ≥ strut usable stroke",
        inp.unit.oleo.stroke_max_m * 1e3,
        inp.divider.pot_travel_m * 1e3,
        "mm",
        1,
        "§7.2.3, App. S",
    ));

    // Wheel slip in the design state.
    let w = dr.worst();
    let wl = w.wheels[w.reported_wheel];
    r.checks.push(Check::new(
        "drive.slip",
        format!(
            "friction limit μs·N ≥ traction of the driven wheel ({})",
            w.state.key()
        ),
        wl.traction_n,
        wl.friction_limit_n,
        "N",
        1,
        w.state.table(),
    ));

    r.note(match method {
        Method::Thesis => "Demands of the thesis method (Table 5.5 as printed: 146.91 N·m at 130.67 rpm); the ratings are the datasheets'. Power and current demands include the gearbox efficiency.",
        Method::Physical => "Demands of the physical method (largest physical wheel torque and speed); the ratings are the datasheets'.",
    });
    r.note("Bearing ratings: SKF YAR 204-2F (FY 20 TF) C = 12.7 kN, C0 = 6.55 kN; YAR 205-2F (FY 25 TF) C = 14 kN, C0 = 7.8 kN (SKF product data; configuration keys bearings.*). Axial limits per SKF: Fa ≤ 0.25·C0, grub-screw locking ≈ 0.2·C.");
    Ok(r)
}
