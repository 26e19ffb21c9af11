//! `accelerate`: 0 → 1.3 m/s in 2 s at 1000 kg (thesis Table 5.1), forward, lateral and
//! diagonal, on a flat floor. Checks the speed reached, the torques against the motor's
//! curve and the gearbox rating (App. R), the motor currents against the VEC200 (Table
//! Q.3), the gearbox input speed, and slip.

use sdu_control::drive::Twist;
use sdu_sim::vehicle::{Floor, InitialConditions, Suspension};

use super::common::{Ctx, Stat, T_START_S, drive_script};
use super::{Criterion, Mode, RecordedRun, Relation, ScenarioOutcome, SourceKind};
use crate::SilError;

const HOLD_S: f64 = 2.0;

pub fn planned_s(mode: Mode) -> f64 {
    3.0 * duration(mode)
}

fn duration(mode: Mode) -> f64 {
    let accel_s = 2.0;
    match mode {
        Mode::Reduced => T_START_S + accel_s + 0.5,
        Mode::Full => T_START_S + accel_s + HOLD_S,
    }
}

/// The forward case as a world (the HIL server plays it; `run` below runs the same).
pub fn world(setup: &crate::SilSetup, mode: Mode) -> super::World {
    let v = setup.control.limits.max_speed_m_s;
    super::World {
        name: "accelerate (0 to full speed forward at 1000 kg)",
        floor: Floor::flat(),
        mass_kg: setup.twin.unit.vehicle.mass_kg,
        script: drive_script(
            Twist {
                vx_m_s: v,
                vy_m_s: 0.0,
                wz_rad_s: 0.0,
            },
            T_START_S,
        ),
        duration_s: duration(mode),
        step_cap_s: f64::INFINITY,
    }
}

pub fn run(ctx: &mut Ctx<'_>, out: &mut ScenarioOutcome) -> Result<(), SilError> {
    let setup = ctx.setup.clone();
    let v = setup.control.limits.max_speed_m_s;
    let accel_s = v / setup.control.limits.accel_m_s2;
    let d = std::f64::consts::FRAC_1_SQRT_2;
    let cases = [
        ("forward", 1.0, 0.0),
        ("lateral", 0.0, 1.0),
        ("diagonal", d, d),
    ];
    let floor = Floor::flat();
    let t_end = duration(ctx.mode);
    let mut diagonal = (f64::NAN, f64::NAN, f64::NAN);
    let r = ctx.ratings;
    let gb = &setup.twin.drive().gearbox;
    for (name, cx, cy) in cases {
        let cmd = Twist {
            vx_m_s: v * cx,
            vy_m_s: v * cy,
            wz_rad_s: 0.0,
        };
        let mut speed = Stat::default();
        let mut wheel_torque = Stat::default();
        let mut motor_torque = Stat::default();
        let mut motor_rpm = Stat::default();
        let mut current = Stat::default();
        let mut yaw = Stat::default();
        let mut limited_s = 0.0;
        let mut slip_s = 0.0;
        let mut t_reach = f64::NAN;
        let dt = setup.control.rates.tick_period_s;
        let (trace, summary) = ctx.run(
            &setup,
            Suspension::default(),
            &floor,
            &InitialConditions::default(),
            drive_script(cmd, T_START_S),
            t_end,
            10,
            |rig| {
                let s = rig.signals();
                let vv = s.body_velocity_m_s[0].hypot(s.body_velocity_m_s[1]);
                speed.add(vv);
                if t_reach.is_nan() && vv >= 0.95 * v {
                    t_reach = s.t_s;
                }
                yaw.add(s.attitude_rad[2]);
                for c in &s.corners {
                    wheel_torque.add(c.wheel_torque_n_m);
                    motor_torque.add(c.motor_torque_n_m);
                    motor_rpm.add(c.motor_speed_rpm);
                    current.add(c.bus_current_a);
                    if c.torque_limited {
                        limited_s += dt / 4.0;
                    }
                    if c.slipping {
                        slip_s += dt / 4.0;
                    }
                }
            },
        )?;
        let k = |m: &str| format!("{name}_{m}");
        out.metric(&k("peak_speed_m_s"), speed.max);
        out.metric(&k("time_to_95pct_s"), t_reach - T_START_S);
        out.metric(&k("peak_wheel_torque_n_m"), wheel_torque.abs_max());
        out.metric(&k("peak_motor_torque_n_m"), motor_torque.abs_max());
        out.metric(&k("peak_motor_speed_rpm"), motor_rpm.abs_max());
        out.metric(&k("peak_motor_current_a"), current.max);
        out.metric(&k("torque_limited_s"), limited_s);
        out.metric(&k("slip_s"), slip_s);
        out.metric(&k("final_yaw_rad"), yaw_last(&trace));
        out.note(format!("{name}: faults seen: {}", summary.faults_text()));
        let v_cap = setup.control.units[0].wheel.max_wheel_speed_rad_s
            * setup.control.geometry.wheel_radius_m
            / (cx.abs() + cy.abs()).max(1e-9);
        out.check(
            Criterion::new(
                format!("{name}: speed reached within {:.1} s of the command", accel_s + 0.5),
                Relation::AtLeast,
                0.95 * v,
                max_until(&trace, T_START_S + accel_s + 0.5),
                "m/s",
                SourceKind::ThesisObjective,
            "95 % of the 1.3 m/s of thesis objective 4 (§2.4), Table 5.1",
            ).objective(4)
            .because(if v_cap < v {
                format!(
                    "the wheel speed limit ({:.0} rpm at the motor) caps this direction at {:.3} m/s (|vx| + |vy| ≤ ω_max·r)",
                    setup.control.units[0].wheel.max_wheel_speed_rad_s * gb.ratio * 60.0
                        / std::f64::consts::TAU,
                    v_cap
                )
            } else {
                "the drive could not follow the 0.65 m/s² ramp".to_string()
            }),
        );
        // The speed the vehicle may reach in this direction: the commanded limit, or less where
        // the wheel speed limit caps it.
        let v_allowed = v.min(v_cap);
        out.check(
            Criterion::new(
                format!("{name}: peak speed within the speed limit"),
                Relation::AtMost,
                v_allowed,
                speed.max,
                "m/s",
                SourceKind::ThesisObjective,
                "control.limits.max_speed_m_s (thesis objective 4), or the wheel speed limit \
                 ω_max·r/(|cx| + |cy|) where lower: a maximum, not a target",
            )
            .objective(4)
            .because(format!(
                "the speed loop overshoots the limit by {:.1} %",
                (speed.max / v_allowed - 1.0) * 100.0
            )),
        );
        if name == "diagonal" {
            diagonal = (v_cap, speed.max, motor_rpm.abs_max());
        }
        out.check(
            Criterion::new(
                format!("{name}: peak wheel torque within the gearbox rating"),
                Relation::AtMost,
                r.gearbox_rated_output_torque_n_m,
                wheel_torque.abs_max(),
                "N·m",
                SourceKind::Datasheet,
                "App. R rated output torque",
            )
            .objective(4)
            .because("the worm gearbox is under-rated for this manoeuvre"),
        );
        out.check(
            Criterion::new(
                format!("{name}: time at the motor's torque limit"),
                Relation::AtMost,
                0.0,
                limited_s,
                "s",
                SourceKind::Datasheet,
                "HPM3000B curve, Table Q.1/Q.2: the demand stays inside it",
            )
            .objective(4)
            .because("the demand exceeded the motor's available torque"),
        );
        out.check(
            Criterion::new(
                format!("{name}: peak motor current within the VEC200 rating"),
                Relation::AtMost,
                r.controller_rated_current_a,
                current.max,
                "A",
                SourceKind::Datasheet,
                "Table Q.3 rated current",
            )
            .objective(4)
            .because("the motor controller would current-limit"),
        );
        out.check(
            Criterion::new(
                format!("{name}: gearbox input speed within its rating"),
                Relation::AtMost,
                r.gearbox_input_speed_rpm,
                motor_rpm.abs_max(),
                "rpm",
                SourceKind::Datasheet,
                "App. R rated input speed",
            )
            .objective(4)
            .because("the motor runs the worm faster than rated"),
        );
        out.check(
            Criterion::new(
                format!("{name}: wheel-slip time"),
                Relation::AtMost,
                0.0,
                slip_s,
                "s",
                SourceKind::Assumed,
                "no slip: traction below the friction limit μ·N (μ = 0.7)",
            )
            .objective(4)
            .because("a wheel's traction reached the friction limit"),
        );
        out.runs.push(RecordedRun {
            name: name.to_string(),
            trace,
        });
    }
    let (cap, peak, rpm) = diagonal;
    let wheel_rpm_limit = setup.control.units[0].wheel.max_wheel_speed_rad_s * gb.ratio * 60.0
        / std::f64::consts::TAU;
    out.note(format!(
        "Diagonal travel uses two wheels; FR and RL turn at (|vx| + |vy|)/r, so the wheel speed limit ({wheel_rpm_limit:.0} rpm at the motor) bounds a 45° diagonal at {cap:.3} m/s. Measured: {peak:.3} m/s at a peak motor speed of {rpm:.0} rpm — the wheel speed loop overshoots its limit by {:.1} %.",
        (rpm / wheel_rpm_limit - 1.0) * 100.0
    ));
    Ok(())
}

fn max_until(trace: &crate::record::Trace, t_end_s: f64) -> f64 {
    let t = trace.column("t_s");
    let vf = trace.column("v_forward_m_s");
    let vl = trace.column("v_left_m_s");
    (0..t.len())
        .filter(|&i| t[i] <= t_end_s)
        .map(|i| vf[i].hypot(vl[i]))
        .fold(f64::NEG_INFINITY, f64::max)
}

fn yaw_last(trace: &crate::record::Trace) -> f64 {
    trace.column("yaw_rad").last().copied().unwrap_or(f64::NAN)
}
