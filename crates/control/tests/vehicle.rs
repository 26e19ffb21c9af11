//! Vehicle behaviour closed-loop on a crude wheel plant: limits, command timeout and NaN
//! (ramp to zero, then brake), e-stop (explicit reset, then start), degraded speed limit,
//! wheel saturation, odometry.

mod common;

use common::{DT, Harness};
use sdu_control::drive::Twist;
use sdu_control::{FaultCode, Reaction, UnitState};

const ACCEL: f64 = 1.3 / 2.0;

#[test]
fn step_to_max_speed_takes_at_least_two_seconds() {
    for (cmd, dir) in [
        (Twist::new(5.0, 0.0, 0.0), (1.0, 0.0)),
        (Twist::new(0.0, -5.0, 0.0), (0.0, -1.0)),
        (
            Twist::new(3.0, 3.0, 0.0),
            (libm::sqrt(0.5), libm::sqrt(0.5)),
        ),
    ] {
        let mut h = Harness::thesis();
        h.start();
        assert_eq!(
            h.state(),
            UnitState::Running,
            "running, at zero speed so far"
        );
        // The diagonal saturates the wheels first: FR and RL turn at (vx + vy)/r, so the
        // 150 rpm wheel limit allows 15.708·0.095/√2 = 1.055 m/s along a diagonal.
        let w_max = 3000.0 / 20.0 * 2.0 * core::f64::consts::PI / 60.0;
        let v_final = (w_max * 0.095 / (dir.0.abs() + dir.1.abs())).min(1.3);
        let t0 = h.t_s;
        let mut reached = None;
        let mut n = 0usize;
        while h.t_s - t0 < 3.0 {
            // t: when this tick starts, after the command (sent at t = 0). The reference it
            // computes holds from t on.
            let t = n as f64 * DT;
            h.tick(if n.is_multiple_of(20) {
                Some(cmd)
            } else {
                None
            });
            n += 1;
            let r = h.ctl.status().twist_reference;
            let v = r.speed_m_s();
            // |v(t)| ≤ a·t at every instant.
            assert!(v <= ACCEL * t + 1e-9, "t {t}: {v}");
            assert!(v <= 1.3 + 1e-9, "speed limit");
            if v > 1e-9 {
                // Direction kept during the ramp.
                assert!((r.vx_m_s / v - dir.0).abs() < 1e-9 && (r.vy_m_s / v - dir.1).abs() < 1e-9);
            }
            if reached.is_none() && v >= v_final - 1e-9 {
                reached = Some(t);
            }
        }
        let t_reach = reached.unwrap_or_else(|| {
            panic!(
                "{v_final} m/s reached within 3 s: {:?}",
                h.ctl.status().twist_reference
            )
        });
        let t_min = v_final / ACCEL;
        assert!(
            t_reach >= t_min - 1e-9,
            "{cmd:?}: 0 → {v_final} m/s in {t_reach} s"
        );
        assert!(t_reach <= t_min + 0.03, "{t_reach}");
        if v_final == 1.3 {
            assert!(t_reach >= 2.0 - 1e-9);
        }
        let _ = t0;
        assert_eq!(h.state(), UnitState::Running);
    }
}

#[test]
fn wheels_follow_and_odometry_measures_the_motion() {
    let mut h = Harness::thesis();
    h.start();
    h.run_for(4.0, Some(Twist::new(1.0, 0.0, 0.0)));
    let odo = h.ctl.status().odometry;
    assert!((odo.twist.vx_m_s - 1.0).abs() < 0.05, "{:?}", odo.twist);
    assert!(odo.twist.vy_m_s.abs() < 0.05 && odo.twist.wz_rad_s.abs() < 0.05);
    // Distance: ramp 1/(2·0.65) s ≈ 0.77 m, then ≈ 1 m/s for the rest (minus lag).
    let expect = 0.5 * 1.0 / ACCEL + (4.0 - 0.01 - 1.0 / ACCEL);
    assert!(
        (odo.pose.x_m - expect).abs() < 0.15,
        "{} vs {expect}",
        odo.pose.x_m
    );
    // Lateral: all wheels the FL/RR-back, FR/RL-forward pattern.
    let mut h = Harness::thesis();
    h.start();
    h.run_for(4.0, Some(Twist::new(0.0, 0.5, 0.0)));
    let w = h.speeds();
    assert!(
        w[0] < -4.0 && w[1] > 4.0 && w[2] > 4.0 && w[3] < -4.0,
        "{w:?}"
    );
    assert!((h.ctl.status().odometry.twist.vy_m_s - 0.5).abs() < 0.05);
}

/// Drive at 1 m/s, then do `interrupt` every tick; the reference must ramp to zero at the
/// stop deceleration after `delay_s`, the wheels stop, then every unit holds with brake LOW.
fn ramp_then_brake(interrupt: Option<Twist>, delay_s: f64, code: FaultCode) {
    let mut h = Harness::thesis();
    h.start();
    h.run_for(3.0, Some(Twist::new(1.0, 0.0, 0.0)));
    assert!((h.ctl.status().twist_reference.vx_m_s - 1.0).abs() < 1e-9);
    // Last valid command was at most 20 ms ago.
    let t0 = h.t_s;
    let mut t_fault = None;
    let mut v_at_fault = 0.0;
    let mut t_stopped = None;
    while h.t_s - t0 < 4.0 {
        h.tick(interrupt);
        let t = h.t_s - t0;
        let s = h.ctl.status();
        if t_fault.is_none() && h.ctl.faults().is_active(code) {
            t_fault = Some(t);
            v_at_fault = s.twist_reference.vx_m_s;
            assert_eq!(s.reaction, Reaction::ControlledStop);
        }
        if let Some(tf) = t_fault {
            // Linear ramp at 0.65 m/s², starting within two drive periods (the next drive
            // tick, plus the ramp's one period of latency), never faster.
            let v = s.twist_reference.vx_m_s;
            let fastest = (v_at_fault - ACCEL * (t - tf)).max(0.0);
            let slowest = (v_at_fault - ACCEL * (t - tf - 0.02)).clamp(0.0, v_at_fault);
            assert!(v >= fastest - 1e-9 && v <= slowest + 1e-9, "t {t}: {v}");
            // Controlled stop keeps the motor controllers powered and never uses brake HIGH.
            assert!(h.out.units.iter().all(|o| o.e_lock && !o.brake_high));
        }
        if t_stopped.is_none() && s.state == UnitState::Stopped {
            t_stopped = Some(t);
        }
    }
    let tf = t_fault.expect("fault raised");
    assert!(
        tf <= delay_s + 0.021 && tf >= delay_s - 0.021,
        "{code:?} after {tf} s"
    );
    let ts = t_stopped.expect("stopped");
    assert!(
        ts >= tf + 1.0 / ACCEL - 0.05,
        "no faster than the ramp: {ts}"
    );
    assert!(h.speeds().iter().all(|w| *w == 0.0), "{:?}", h.speeds());
    for o in &h.out.units {
        assert!(o.throttle_v == 0.0 && o.brake_low && o.e_lock, "{o:?}");
    }
    // Commands come back: the stop was self-clearing, the run request still stands.
    h.run_for(1.0, Some(Twist::new(0.5, 0.0, 0.0)));
    assert_eq!(h.state(), UnitState::Running);
    assert!(h.ctl.status().twist_reference.vx_m_s > 0.3);
}

#[test]
fn command_timeout_ramps_to_zero_then_brakes() {
    ramp_then_brake(None, 0.5, FaultCode::CommandTimeout);
}

#[test]
fn nan_command_ramps_to_zero_then_brakes() {
    ramp_then_brake(
        Some(Twist::new(f64::NAN, 0.0, 0.0)),
        0.0,
        FaultCode::CommandInvalid,
    );
    ramp_then_brake(
        Some(Twist::new(0.2, f64::INFINITY, 0.0)),
        0.0,
        FaultCode::CommandInvalid,
    );
}

#[test]
fn a_start_while_the_e_stop_is_pressed_sets_no_run_request() {
    let mut h = Harness::thesis();
    h.start();
    assert!(h.ctl.status().run);
    h.inputs.start = false;
    h.inputs.estop = true;
    h.tick(None);
    assert!(!h.ctl.status().run, "the e-stop clears the run request");
    // A start edge while the chain is open: refused on that very tick.
    h.inputs.start = true;
    h.tick(None);
    assert!(
        !h.ctl.status().run,
        "no run request under an immediate stop"
    );
}

#[test]
fn vehicle_parameters_out_of_their_declaration_are_refused_by_the_controller() {
    use sdu_control::vehicle::{VehicleController, VehicleParams};
    let d = VehicleParams::THESIS;
    let no_accel = VehicleParams {
        limits: sdu_control::drive::TwistLimits {
            accel_m_s2: 0.0,
            ..d.limits
        },
        ..d
    };
    assert!(matches!(
        VehicleController::new(no_accel),
        Err(sdu_control::ConfigError::OutOfRange {
            rule: sdu_control::Rule::LimitsAccel,
            ..
        })
    ));
    let nan_track = VehicleParams {
        geometry: sdu_control::drive::MecanumGeometry {
            track_m: f64::NAN,
            ..d.geometry
        },
        ..d
    };
    let e = VehicleController::new(nan_track).expect_err("refused");
    assert!(e.to_string().contains("track_m"), "{e}");
    let mut other_rates = d;
    other_rates.units[2].rates.levelling_divider = 50;
    assert!(
        VehicleController::new(other_rates).is_err(),
        "one rate for all units"
    );
}

#[test]
fn e_stop_needs_an_explicit_reset_then_a_start() {
    let mut h = Harness::thesis();
    h.start();
    let go = Some(Twist::new(1.0, 0.0, 0.0));
    h.run_for(3.0, go);
    h.inputs.estop = true;
    h.tick(go);
    // Immediate: the same tick.
    assert_eq!(h.state(), UnitState::Fault);
    for o in &h.out.units {
        assert!(
            o.throttle_v == 0.0 && o.brake_high && !o.e_lock && !o.brake_low,
            "{o:?}"
        );
    }
    // Released, commands flowing: stays in Fault.
    h.inputs.estop = false;
    h.run_for(1.0, go);
    assert_eq!(h.state(), UnitState::Fault);
    assert!(h.out.units.iter().all(|o| !o.e_lock && o.throttle_v == 0.0));
    // A reset while pressed does nothing.
    h.inputs.estop = true;
    h.inputs.reset = true;
    h.tick(go);
    assert_eq!(h.state(), UnitState::Fault);
    h.inputs.estop = false;
    h.run_for(0.5, go);
    // Reset: Ready, not moving, even with commands and the start line still high.
    h.inputs.reset = true;
    h.tick(go);
    assert_eq!(h.state(), UnitState::Ready);
    assert!(!h.ctl.faults().is_active(FaultCode::EStop));
    h.run_for(1.0, go);
    assert_eq!(h.state(), UnitState::Ready);
    assert_eq!(h.ctl.status().twist_reference, Twist::ZERO);
    assert!(
        h.out
            .units
            .iter()
            .all(|o| o.throttle_v == 0.0 && o.brake_low && o.e_lock)
    );
    // Start: runs again, ramping from zero.
    h.inputs.start = true;
    h.tick(go);
    assert_eq!(h.state(), UnitState::Running);
    h.run_for(0.5, go);
    let v = h.ctl.status().twist_reference.vx_m_s;
    assert!(v > 0.2 && v <= ACCEL * 0.52, "{v}");
}

#[test]
fn a_held_start_line_does_not_restart_after_an_e_stop() {
    let mut h = Harness::thesis();
    h.start();
    let go = Some(Twist::new(0.5, 0.0, 0.0));
    h.run_for(1.0, go);
    // The start line is held high throughout (edge-triggered start).
    let hold_start = |h: &mut Harness, s: f64| {
        for k in 0..(s / DT) as usize {
            h.inputs.start = true;
            h.tick(if k.is_multiple_of(20) { go } else { None });
        }
    };
    hold_start(&mut h, 0.1);
    h.inputs.estop = true;
    hold_start(&mut h, 0.1);
    h.inputs.estop = false;
    hold_start(&mut h, 0.1);
    h.inputs.reset = true;
    hold_start(&mut h, 1.0);
    assert_eq!(h.state(), UnitState::Ready);
}

#[test]
fn degraded_unit_limits_the_speed_until_reset() {
    let mut h = Harness::thesis();
    h.start();
    let go = Some(Twist::new(1.3, 0.0, 0.0));
    h.run_for(3.0, go);
    assert!((h.ctl.status().twist_reference.vx_m_s - 1.3).abs() < 1e-9);
    // Wire break on the FL pot.
    h.inputs.units[0].pot_v = 0.05;
    h.run_for(3.0, go);
    let s = h.ctl.status();
    assert_eq!(s.reaction, Reaction::Degrade);
    assert_eq!(s.state, UnitState::Degraded);
    assert!(
        (s.twist_reference.vx_m_s - 0.3).abs() < 1e-9,
        "{:?}",
        s.twist_reference
    );
    let fl = h.ctl.unit(0).expect("FL").status();
    assert!(!fl.law_active && fl.opening.fraction == 1.0 && fl.plunger_steps == 0);
    let fr = h.ctl.unit(1).expect("FR").status();
    assert!(fr.law_active, "other units keep their law");
    // Wire repaired: still degraded (latched).
    h.inputs.units[0].pot_v = 5.0;
    h.run_for(1.0, go);
    assert_eq!(h.ctl.status().reaction, Reaction::Degrade);
    // Reset clears it but also the run request: the vehicle stops, then needs a start.
    h.inputs.reset = true;
    h.run_for(2.0, go);
    assert_eq!(h.ctl.status().reaction, Reaction::None);
    assert_eq!(h.state(), UnitState::Stopped);
    h.inputs.start = true;
    h.run_for(3.0, go);
    assert!((h.ctl.status().twist_reference.vx_m_s - 1.3).abs() < 1e-9);
}

#[test]
fn the_vehicle_reports_its_worst_unit() {
    // A stepper alarm on RR at power-up ends its Init at once (homing is impossible) while
    // the other three still home: the vehicle stays in Init, the state of the worst unit,
    // not in RR's Ready.
    let mut h = Harness::thesis();
    h.inputs.units[3].stepper_alarm = true;
    h.run_for(0.1, Some(Twist::ZERO));
    let s = h.ctl.status();
    assert_eq!(
        s.unit_states[3],
        UnitState::Ready,
        "RR: {:?}",
        s.unit_states
    );
    assert_eq!(
        s.unit_states[0],
        UnitState::Init,
        "FL homes: {:?}",
        s.unit_states
    );
    assert_eq!(s.state, UnitState::Init);
}

#[test]
fn wheel_saturation_scales_the_twist_in_the_loop() {
    let mut h = Harness::thesis();
    h.start();
    // 1.3 m/s forward + 1 rad/s yaw: |ω_FR| = (1.3 + 1.0)/0.095 = 24 rad/s > 15.7.
    let cmd = Twist::new(1.3, 0.0, 1.0);
    h.run_for(5.0, Some(cmd));
    let s = h.ctl.status();
    let max = s
        .wheel_targets_rad_s
        .iter()
        .fold(0.0f64, |m, w| m.max(w.abs()));
    assert!((max - 15.708).abs() < 1e-3, "{max}");
    assert!(s.saturation_scale < 1.0);
    let r = s.twist_reference;
    // Direction kept: vx : ωz = 1.3 : 1.
    assert!((r.vx_m_s / r.wz_rad_s - 1.3).abs() < 1e-9, "{r:?}");
    assert!(r.vy_m_s.abs() < 1e-12);
}

#[test]
fn stop_request_is_a_controlled_stop_and_start_resumes() {
    let mut h = Harness::thesis();
    h.start();
    let go = Some(Twist::new(0.6, 0.0, 0.0));
    h.run_for(2.0, go);
    h.inputs.stop = true;
    h.run_for(3.0, go);
    assert_eq!(h.state(), UnitState::Stopped);
    assert!(!h.ctl.status().run);
    assert_eq!(h.ctl.status().reaction, Reaction::None);
    h.inputs.start = true;
    h.run_for(2.0, go);
    assert_eq!(h.state(), UnitState::Running);
}

mod garbage {
    use proptest::prelude::*;
    use sdu_control::drive::Twist;
    use sdu_control::{VehicleController, VehicleInputs, VehicleParams};

    fn value() -> impl Strategy<Value = f64> {
        prop_oneof![
            Just(f64::NAN),
            Just(f64::INFINITY),
            Just(f64::NEG_INFINITY),
            Just(1e300),
            -3.0f64..3.0
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 48,
            failure_persistence: None,
            ..ProptestConfig::default()
        })]

        /// Random commands (NaN, ±∞, 1e300), e-stop/start/stop/reset toggles and tick lengths:
        /// no panic; throttle within 0–10 V; never throttle with brake HIGH; wheel targets
        /// within the wheel limit; the reference within the speed limit.
        #[test]
        fn garbage_commands_never_panic(
            seq in proptest::collection::vec(
                (
                    proptest::option::of((value(), value(), value())),
                    any::<bool>(), any::<bool>(), any::<bool>(), any::<bool>(),
                    prop_oneof![Just(1e-3), Just(f64::NAN), 0.0f64..0.02],
                    0.0f64..10.0,
                ),
                300..600,
            )
        ) {
            let mut c = VehicleController::new(VehicleParams::THESIS).expect("valid");
            let mut i = VehicleInputs::at_rest(5.0);
            for u in i.units.iter_mut() {
                u.accel_v = Some(7.5);
            }
            for (k, &(cmd, estop, start, stop, reset, dt, pot)) in seq.iter().enumerate() {
                i.command = cmd.map(|(x, y, w)| Twist::new(x, y, w));
                // Mostly healthy, sometimes wild.
                i.estop = estop && k.is_multiple_of(7);
                i.start = start;
                i.stop = stop && k.is_multiple_of(5);
                i.reset = reset;
                i.units[k % 4].pot_v = pot;
                let o = c.step(&i, dt);
                for u in &o.units {
                    prop_assert!((0.0..=10.0).contains(&u.throttle_v));
                    prop_assert!(!(u.brake_high && u.throttle_v > 0.0));
                    prop_assert!(!(u.fill_valve && u.vent_valve));
                }
                let s = c.status();
                prop_assert!(s.twist_reference.speed_m_s() <= 1.3 + 1e-9);
                prop_assert!(s.wheel_targets_rad_s.iter().all(|w| w.abs() <= 15.708 + 1e-6));
            }
        }
    }
}

#[test]
fn the_status_reports_the_tick_just_run_and_the_last_valid_command() {
    let mut h = Harness::thesis();
    h.start();
    let before = h.ctl.status().tick;
    let cmd = Twist::new(0.4, -0.1, 0.2);
    h.tick(Some(cmd));
    assert_eq!(h.ctl.status().tick, before + 1, "one tick later");
    assert_eq!(h.ctl.status().command, cmd);
    // No new command: the last valid one is kept; an invalid one is not taken.
    h.tick(None);
    assert_eq!(h.ctl.status().tick, before + 2);
    assert_eq!(h.ctl.status().command, cmd);
    h.tick(Some(Twist::new(f64::NAN, 0.0, 0.0)));
    assert_eq!(h.ctl.status().command, cmd, "NaN is not a valid command");
}

/// With a jerk limit the reference's acceleration moves by at most jerk·dt per drive
/// period, also where the wheels saturate: forward (1.3 m/s, the speed limit) and along the
/// diagonal (the wheel-speed limit, 1.055 m/s) the ramp aims at the twist the wheels can
/// reach, so the saturation never has to cut the acceleration off (its scale stays 1), the
/// direction is kept, and the final speed is the same as without the limit.
#[test]
fn a_jerk_limited_ramp_ends_smoothly_at_the_speed_and_the_wheel_limits() {
    use sdu_control::vehicle::VehicleParams;
    let jerk = 1.0;
    let mut p = VehicleParams::THESIS;
    p.limits.jerk_m_s3 = jerk;
    let w_max = 3000.0 / 20.0 * 2.0 * core::f64::consts::PI / 60.0;
    for (cmd, v_final) in [
        (Twist::new(5.0, 0.0, 0.0), 1.3),
        (Twist::new(3.0, 3.0, 0.0), w_max * 0.095 / libm::sqrt(2.0)),
    ] {
        let mut h = common::Harness::new(p);
        h.start();
        let dir = (cmd.vx_m_s / cmd.speed_m_s(), cmd.vy_m_s / cmd.speed_m_s());
        let (mut v_prev, mut a_prev) = (0.0f64, 0.0f64);
        let mut n = 0usize;
        while h.t_s < 6.0 {
            h.tick(if n.is_multiple_of(20) {
                Some(cmd)
            } else {
                None
            });
            n += 1;
            let s = h.ctl.status();
            assert_eq!(s.saturation_scale, 1.0, "{cmd:?} at {} s", h.t_s);
            let r = s.twist_reference;
            let v = r.speed_m_s();
            if v != v_prev {
                // A new drive period (10 ms, 100 Hz): the acceleration over it, and its
                // change from the period before, at most jerk × 10 ms.
                let a = (v - v_prev) / 0.01;
                assert!(
                    (a - a_prev).abs() <= jerk * 0.01 * (1.0 + 1e-6) + 1e-9,
                    "{cmd:?} at {} s: {a_prev} → {a} m/s²",
                    h.t_s
                );
                assert!(a <= ACCEL + 1e-9, "{a}");
                assert!((r.vx_m_s / v - dir.0).abs() < 1e-9 && (r.vy_m_s / v - dir.1).abs() < 1e-9);
                (v_prev, a_prev) = (v, a);
            }
        }
        let v = h.ctl.status().twist_reference.speed_m_s();
        assert!((v - v_final).abs() < 1e-9, "{cmd:?}: {v} against {v_final}");
        // A stop decelerates at the stop rate from its first period (the limit shapes
        // rises only): the controlled stop is as short as without it.
        let mut n = 0usize;
        let first = loop {
            h.tick(if n.is_multiple_of(20) {
                Some(Twist::ZERO)
            } else {
                None
            });
            n += 1;
            let v = h.ctl.status().twist_reference.speed_m_s();
            if v < v_final - 1e-12 || n > 100 {
                break v;
            }
        };
        let decel = (v_final - first) / 0.01;
        assert!(
            (decel - p.limits.stop_decel_m_s2).abs() < 1e-9,
            "{cmd:?}: the stop's first period at {decel} m/s²"
        );
    }
}
