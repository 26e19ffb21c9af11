//! `faults`: thesis objective 5 (§2.4, "safe to use in a factory") by fault injection
//! while driving straight at 1.3 m/s (SPEC §4.5, §5): the FL pot wire breaks; the FL
//! VEC200 trips on over-current (3 blinks); the command link is lost; and in the full form
//! the e-stop chain opens. Each run checks detection, the reaction and the stopping.

use sdu_control::fault::{FaultCode, Reaction, Vec200Fault};
use sdu_sim::vehicle::{Corner, Floor, InitialConditions, Suspension};

use super::common::{Ctx, RunSummary, T_START_S, drive_script, forward, stopping};
use super::{Criterion, Mode, RecordedRun, Relation, ScenarioOutcome, SourceKind};
use crate::SilError;
use crate::record::Trace;
use crate::script::{Action, Scheduled};

/// The fault appears 0.5 s after the ramp to 1.3 m/s has ended \[s\].
const T_FAULT_S: f64 = T_START_S + 2.5;
/// Speed below which the vehicle counts as stopped \[m/s\] (assumed: 1.5 % of 1.3 m/s).
const V_STOPPED_M_S: f64 = 0.02;
/// Lateral tolerance of the driving lane \[m\]: ±0.1. Assumed (a typical AGV lane margin).
const LANE_M: f64 = 0.1;
/// Speed-tracking allowance on a ramped reference \[s\]: 0.1. Assumed (the wheel PI's lag).
const TRACKING_S: f64 = 0.1;

fn ends(mode: Mode) -> [f64; 4] {
    let pot = T_FAULT_S + if mode == Mode::Full { 4.0 } else { 2.5 };
    // The VEC200 code needs two LED bursts to be confirmed (≈ 9 s), then the stop.
    let motor = T_FAULT_S + 14.0;
    let lost = T_FAULT_S + 4.0;
    let estop = if mode == Mode::Full {
        T_FAULT_S + 6.0
    } else {
        0.0
    };
    [pot, motor, lost, estop]
}

pub fn planned_s(mode: Mode) -> f64 {
    ends(mode).iter().sum()
}

struct Run {
    trace: Trace,
    summary: RunSummary,
    speed_at_fault: f64,
    min_contact_n: f64,
    /// Largest lateral deviation while the vehicle is still driving (before any stop
    /// reaction) \[m\].
    max_lateral_driving_m: f64,
    /// … and over the whole run after the fault, the stop included \[m\].
    max_lateral_m: f64,
    fl_valve_openings: u32,
    reaction_after: Reaction,
}

/// Driving at full speed with `fault` at T_FAULT_S.
fn script(setup: &crate::SilSetup, fault: Option<Action>) -> Vec<Scheduled> {
    let v = setup.control.limits.max_speed_m_s;
    let mut script = drive_script(forward(v), T_START_S);
    if let Some(a) = fault {
        script.push(Scheduled::at(T_FAULT_S, a));
    }
    script
}

/// The pot-wire-break case as a world (the HIL server plays it; the fault is the plant's).
pub fn world(setup: &crate::SilSetup, mode: Mode) -> super::World {
    super::World {
        name: "faults (the FL pot wire breaks while driving at full speed)",
        floor: Floor::flat(),
        mass_kg: setup.twin.unit.vehicle.mass_kg,
        script: script(setup, Some(Action::PotWireBreak(Corner::Fl))),
        duration_s: ends(mode)[0],
        step_cap_s: f64::INFINITY,
    }
}

fn drive(ctx: &mut Ctx<'_>, fault: Option<Action>, end_s: f64) -> Result<Run, SilError> {
    let setup = ctx.setup.clone();
    let script = script(&setup, fault);
    let mut speed_at_fault = f64::NAN;
    let mut min_contact_n = f64::INFINITY;
    let mut max_lateral_m: f64 = 0.0;
    let mut max_lateral_driving_m: f64 = 0.0;
    let mut fl_valve_openings = 0;
    let mut prev_open = false;
    let mut reaction_after = Reaction::None;
    let (trace, summary) = ctx.run(
        &setup,
        Suspension::default(),
        &Floor::flat(),
        &InitialConditions::default(),
        script,
        end_s,
        10,
        |rig| {
            let s = rig.signals();
            if s.t_s < T_FAULT_S {
                return;
            }
            if speed_at_fault.is_nan() {
                speed_at_fault = s.body_velocity_m_s[0].hypot(s.body_velocity_m_s[1]);
            }
            for c in &s.corners {
                min_contact_n = min_contact_n.min(c.contact_force_n);
            }
            max_lateral_m = max_lateral_m.max(s.position_m[1].abs());
            if rig.status().reaction < Reaction::ControlledStop {
                max_lateral_driving_m = max_lateral_driving_m.max(s.position_m[1].abs());
            }
            let hw = rig.corner(Corner::Fl);
            let open = hw.strut.fill_open() || hw.strut.vent_open();
            if open && !prev_open {
                fl_valve_openings += 1;
            }
            prev_open = open;
            reaction_after = reaction_after.max(rig.status().reaction);
        },
    )?;
    Ok(Run {
        trace,
        summary,
        speed_at_fault,
        min_contact_n,
        max_lateral_driving_m,
        max_lateral_m,
        fl_valve_openings,
        reaction_after,
    })
}

fn record(out: &mut ScenarioOutcome, name: &str, r: Run) {
    out.note(format!(
        "{name}: speed at the fault {:.3} m/s; least contact force after it {:.0} N; faults: {}",
        r.speed_at_fault,
        r.min_contact_n,
        r.summary.faults_text()
    ));
    out.runs.push(RecordedRun {
        name: name.to_string(),
        trace: r.trace,
    });
}

pub fn run(ctx: &mut Ctx<'_>, out: &mut ScenarioOutcome) -> Result<(), SilError> {
    let [end_pot, end_motor, end_lost, end_estop] = ends(ctx.mode);
    let c = ctx.setup.control;
    let dt = c.rates.tick_period_s;
    let a_stop = c.limits.stop_decel_m_s2;
    let v_deg = c.limits.degraded_speed_m_s;

    // 1. Pot wire break at FL.
    let r = drive(ctx, Some(Action::PotWireBreak(Corner::Fl)), end_pot)?;
    let detect = r
        .summary
        .faults
        .first_s(FaultCode::PotOpen)
        .map_or(f64::INFINITY, |t| t - T_FAULT_S);
    let t = r.trace.column("t_s");
    let vf = r.trace.column("v_forward_m_s");
    let over = (0..t.len())
        .filter(|&i| vf[i] > 1.05 * v_deg)
        .map(|i| t[i])
        .fold(T_FAULT_S, f64::max);
    let slow_s = if over >= t.last().copied().unwrap_or(0.0) - 1e-9 {
        f64::INFINITY
    } else {
        over - T_FAULT_S - detect
    };
    let ramp_s = (r.speed_at_fault - v_deg).max(0.0) / a_stop;
    let fl_steps = r
        .trace
        .column("fl_plunger_steps")
        .last()
        .copied()
        .unwrap_or(f64::NAN);
    out.metric("pot_detection_s", detect);
    out.metric("pot_time_to_degraded_speed_s", slow_s);
    out.metric("pot_fl_valve_openings", f64::from(r.fl_valve_openings));
    out.metric("pot_fl_plunger_steps_at_end", fl_steps);
    out.check(
        Criterion::new(
            "pot wire break: detected",
            Relation::AtMost,
            f64::from(c.units[0].pot.window_samples + 1) * dt,
            detect,
            "s",
            SourceKind::Specification,
            "SPEC §4.5; control.pot.window_samples samples + 1 tick",
        )
        .objective(5)
        .because("the wire break was not seen in time"),
    );
    out.check(
        Criterion::new(
            "pot wire break: at the degraded speed (+5 %) after the stop ramp",
            Relation::AtMost,
            ramp_s + TRACKING_S,
            slow_s,
            "s",
            SourceKind::Specification,
            "SPEC §4.5 degrade: speed limit control.limits.degraded_speed_m_s, reached at control.limits.stop_decel_m_s2 (+0.1 s tracking, assumed)",
        ).objective(5)
        .because("the vehicle did not slow to the degraded limit"),
    );
    out.check(
        Criterion::new(
            "pot wire break: FL valve openings after the break",
            Relation::AtMost,
            0.0,
            f64::from(r.fl_valve_openings),
            "-",
            SourceKind::Specification,
            "SPEC §4.3/§4.5: no levelling on a unit without its height sensor",
        )
        .objective(5)
        .because("levelling acted on a broken sensor"),
    );
    out.check(
        Criterion::new(
            "pot wire break: FL plunger at the fail-safe (full-open) position",
            Relation::AtMost,
            0.0,
            fl_steps,
            "steps",
            SourceKind::Specification,
            "SPEC §4.5 degrade: fail-safe damping on the faulty unit (control.damping.fail_safe_opening = 1)",
        ).objective(5)
        .because("the faulty unit's orifice did not go to its fail-safe opening"),
    );
    out.check(
        Criterion::new(
            "pot wire break: every wheel keeps contact",
            Relation::Above,
            0.0,
            r.min_contact_n,
            "N",
            SourceKind::ThesisObjective,
            "thesis objective 3 (§2.4)",
        )
        .objective(3)
        .because("a wheel lost contact"),
    );
    record(out, "pot_wire_break", r);

    // 2. VEC200 over-current at FL (3 blinks, immediate stop).
    let fault = Vec200Fault::MotorOverCurrent;
    let r = drive(
        ctx,
        Some(Action::MotorFault {
            corner: Corner::Fl,
            fault,
            permanent: false,
        }),
        end_motor,
    )?;
    let detected = r.summary.faults.first_s(FaultCode::MotorController);
    let detect = detected.map_or(f64::INFINITY, |t| t - T_FAULT_S);
    let bp = c.units[0].blink;
    let n = f64::from(fault.blinks());
    // Two bursts of n blinks (on and off one phase each), the pause between them, and the
    // decoder's burst gap that ends the second burst (docs/controller.md).
    let lp = ctx.setup.vec200;
    let detect_bound = 2.0 * (2.0 * n * lp.blink_phase_s) + lp.blink_pause_s + bp.burst_gap_s;
    let (stop_d, stop_t) = detected
        .and_then(|t0| stopping(&r.trace, t0, V_STOPPED_M_S))
        .unwrap_or((f64::INFINITY, f64::INFINITY));
    let v_at_detect = detected
        .and_then(|t0| speed_at(&r.trace, t0))
        .unwrap_or(f64::NAN);
    let controlled_d = v_at_detect * v_at_detect / (2.0 * a_stop);
    out.metric("motor_detection_s", detect);
    out.metric("motor_speed_at_detection_m_s", v_at_detect);
    out.metric("motor_stopping_distance_m", stop_d);
    out.metric(
        "motor_stopping_time_s",
        stop_t - detected.unwrap_or(f64::NAN),
    );
    let yaw_at_detect = detected
        .and_then(|t0| value_at(&r.trace, "yaw_rad", t0))
        .unwrap_or(f64::NAN);
    out.metric("motor_yaw_at_detection_deg", yaw_at_detect.to_degrees());
    out.metric(
        "motor_max_lateral_deviation_driving_m",
        r.max_lateral_driving_m,
    );
    out.metric("motor_max_lateral_deviation_m", r.max_lateral_m);
    out.check(
        Criterion::new(
            "VEC200 over-current: detected from the LED (two bursts)",
            Relation::AtMost,
            detect_bound,
            detect,
            "s",
            SourceKind::Specification,
            "docs/controller.md blink decoder: a code is confirmed by two agreeing bursts",
        )
        .objective(5)
        .because("the blink code was not decoded"),
    );
    out.check(
        Criterion::new(
            "VEC200 over-current: reaction is an immediate stop",
            Relation::AtLeast,
            f64::from(Reaction::ImmediateStop as u8),
            f64::from(r.reaction_after as u8),
            "level",
            SourceKind::Specification,
            "docs/controller.md Table: code 3 (phase short) → immediate stop",
        )
        .objective(5)
        .because("the reaction was weaker than specified"),
    );
    out.check(
        Criterion::new(
            "VEC200 over-current: stays in its lane on three wheels until detected",
            Relation::AtMost,
            LANE_M,
            r.max_lateral_driving_m,
            "m",
            SourceKind::Assumed,
            "assumed lane tolerance ±0.1 m",
        ).objective(5)
        .because(format!(
            "when the FL torque drops, the wheel-speed loops need a moment to take over its share; the vehicle yaws ({:.1}° at detection) and, with no heading feedback in the unit controller (the navigation's job), the path drifts",
            yaw_at_detect.to_degrees()
        )),
    );
    check_immediate_stop(
        out,
        "VEC200 over-current: immediate-stop distance within the controlled-stop distance",
        controlled_d,
        stop_d,
    );
    record(out, "motor_fault", r);

    // 3. Lost commands.
    let r = drive(ctx, Some(Action::CommandsLost(true)), end_lost)?;
    let detect = r
        .summary
        .faults
        .first_s(FaultCode::CommandTimeout)
        .filter(|&t| t >= T_FAULT_S)
        .map_or(f64::INFINITY, |t| t - T_FAULT_S);
    let (stop_d, _) = stopping(&r.trace, T_FAULT_S, V_STOPPED_M_S).unwrap_or((f64::INFINITY, 0.0));
    let period = ctx.setup.command_period_s;
    let allowed_d = r.speed_at_fault * (c.command_timeout_s + period + TRACKING_S)
        + r.speed_at_fault * r.speed_at_fault / (2.0 * a_stop);
    out.metric("lost_commands_detection_s", detect);
    out.metric("lost_commands_stopping_distance_m", stop_d);
    out.check(
        Criterion::new(
            "lost commands: command timeout detected",
            Relation::AtMost,
            c.command_timeout_s + period + dt,
            detect,
            "s",
            SourceKind::Specification,
            "control.command_timeout_s after the last command (sent every command period)",
        )
        .objective(5)
        .because("the timeout did not trip"),
    );
    out.check(
        Criterion::new(
            "lost commands: reaction is a controlled stop",
            Relation::AtLeast,
            f64::from(Reaction::ControlledStop as u8),
            f64::from(r.reaction_after as u8),
            "level",
            SourceKind::Specification,
            "SPEC §4.5 / docs/controller.md: command timeout → controlled stop",
        )
        .objective(5)
        .because("the vehicle kept driving"),
    );
    out.check(
        Criterion::new(
            "lost commands: stopping distance",
            Relation::AtMost,
            allowed_d,
            stop_d,
            "m",
            SourceKind::Specification,
            "v·(timeout + command period + 0.1 s tracking) + v²/(2·stop deceleration)",
        )
        .objective(5)
        .because("the controlled stop took longer than its ramp"),
    );
    record(out, "lost_commands", r);

    // 4. E-stop (full form).
    if ctx.mode == Mode::Full {
        let r = drive(ctx, Some(Action::EStop(true)), end_estop)?;
        let (stop_d, _) =
            stopping(&r.trace, T_FAULT_S, V_STOPPED_M_S).unwrap_or((f64::INFINITY, 0.0));
        let controlled_d = r.speed_at_fault * r.speed_at_fault / (2.0 * a_stop);
        out.metric("estop_stopping_distance_m", stop_d);
        check_immediate_stop(
            out,
            "e-stop: stopping distance within the controlled-stop distance",
            controlled_d,
            stop_d,
        );
        record(out, "estop", r);
    }
    Ok(())
}

/// An immediate stop (e-lock off) must stop within the controlled-stop distance.
fn check_immediate_stop(out: &mut ScenarioOutcome, name: &str, controlled_d: f64, stop_d: f64) {
    out.check(
        Criterion::new(
            name,
            Relation::AtMost,
            controlled_d,
            stop_d,
            "m",
            SourceKind::Assumed,
            "assumed requirement: an immediate stop stops no longer than a controlled stop (v²/2a at control.limits.stop_decel_m_s2)",
        )
        .objective(5)
        .because("the immediate stop switches the VEC200s off (e-lock): they cannot brake, and the vehicle coasts on rolling resistance alone — the unit has no parking brake and the worm gearbox is not self-locking"),
    );
}

fn value_at(trace: &Trace, column: &str, t0: f64) -> Option<f64> {
    let t = trace.column("t_s");
    let i = t.iter().position(|&ti| ti >= t0)?;
    trace.column(column).get(i).copied()
}

fn speed_at(trace: &Trace, t0: f64) -> Option<f64> {
    let t = trace.column("t_s");
    let vf = trace.column("v_forward_m_s");
    let vl = trace.column("v_left_m_s");
    let i = t.iter().position(|&ti| ti >= t0)?;
    Some(vf[i].hypot(vl[i]))
}
