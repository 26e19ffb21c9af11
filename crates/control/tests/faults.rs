//! Every fault class injected into the running vehicle produces its documented reaction
//! and obeys its latching rule; a reset clears only what is gone, and never restarts motion.

mod common;

use common::{DT, Harness};
use sdu_control::drive::Twist;
use sdu_control::fault::{Latch, Scope};
use sdu_control::{FaultCode, Reaction, UnitState, Vec200Fault};
use sdu_hal::Channel;

const GO: Twist = Twist::new(0.8, 0.0, 0.0);

/// A vehicle moving at 0.8 m/s.
fn moving() -> Harness {
    let mut h = Harness::thesis();
    h.start();
    h.run_for(2.0, Some(GO));
    assert_eq!(h.state(), UnitState::Running);
    assert_eq!(h.ctl.status().reaction, Reaction::None);
    h
}

fn active(h: &Harness, code: FaultCode) -> bool {
    match code.info().scope {
        Scope::Vehicle => h.ctl.faults().is_active(code),
        Scope::Unit => (0..4).any(|k| h.ctl.unit(k).is_some_and(|u| u.faults().is_active(code))),
    }
}

/// The state a reaction leads to while moving.
fn expected_state(r: Reaction) -> &'static [UnitState] {
    match r {
        Reaction::None | Reaction::Warn => &[UnitState::Running],
        Reaction::Degrade => &[UnitState::Degraded],
        Reaction::ControlledStop => &[UnitState::Stopping, UnitState::Stopped],
        Reaction::ImmediateStop => &[UnitState::Fault],
    }
}

fn check_outputs(h: &Harness, r: Reaction) {
    for o in &h.out.units {
        match r {
            Reaction::ImmediateStop => {
                assert!(o.throttle_v == 0.0 && o.brake_high && !o.e_lock, "{o:?}");
                assert!(!o.fill_valve && !o.vent_valve);
            }
            Reaction::ControlledStop => assert!(!o.brake_high),
            _ => assert!(o.e_lock && !o.brake_high),
        }
    }
}

/// Inject with `on`, let `settle_s` pass, check reaction/state/outputs; remove with `off`,
/// check the latch; reset; check it cleared and that the vehicle does not restart.
fn exercise(
    code: FaultCode,
    expect: Reaction,
    settle_s: f64,
    on: impl Fn(&mut Harness),
    off: impl Fn(&mut Harness),
    clear_s: f64,
) {
    let mut h = moving();
    on(&mut h);
    h.run_for(settle_s, Some(GO));
    assert!(active(&h, code), "{code:?} raised");
    let s = h.ctl.status();
    assert_eq!(s.reaction, expect, "{code:?} reaction");
    assert!(
        expected_state(expect).contains(&s.state),
        "{code:?}: state {:?}",
        s.state
    );
    check_outputs(&h, expect);
    if expect == Reaction::Degrade {
        // 0.8 → 0.3 m/s at 0.65 m/s² takes 0.77 s.
        h.run_for(1.0, Some(GO));
        assert!(h.ctl.status().twist_reference.speed_m_s() <= 0.3 + 1e-9);
    }
    off(&mut h);
    h.run_for(clear_s, Some(GO));
    match code.info().latch {
        Latch::UntilReset => {
            assert!(
                active(&h, code),
                "{code:?} stays latched after its cause is gone"
            );
            if expect == Reaction::ImmediateStop {
                assert_eq!(h.state(), UnitState::Fault, "{code:?}: Fault until reset");
            }
            h.inputs.reset = true;
            h.run_for(1.0, Some(GO));
            assert!(!active(&h, code), "{code:?} cleared by reset");
            assert!(!h.ctl.status().run, "reset clears the run request");
            assert!(
                matches!(
                    h.state(),
                    UnitState::Ready | UnitState::Stopping | UnitState::Stopped | UnitState::Init
                ),
                "{code:?}: no restart after reset: {:?}",
                h.state()
            );
        }
        Latch::SelfClearing => {
            assert!(!active(&h, code), "{code:?} clears by itself");
            if expect == Reaction::ControlledStop {
                assert!(
                    h.ctl.status().run,
                    "self-clearing stop keeps the run request"
                );
            }
        }
    }
}

#[test]
fn pot_open_short_implausible() {
    exercise(
        FaultCode::PotOpen,
        Reaction::Degrade,
        0.5,
        |h| h.inputs.units[1].pot_v = 0.1,
        |h| h.inputs.units[1].pot_v = 5.0,
        0.5,
    );
    exercise(
        FaultCode::PotShort,
        Reaction::Degrade,
        0.5,
        |h| h.inputs.units[2].pot_v = 9.9,
        |h| h.inputs.units[2].pot_v = 5.0,
        0.5,
    );
    // An unreadable pot (channel error: NaN) is a wire break.
    exercise(
        FaultCode::PotOpen,
        Reaction::Degrade,
        0.5,
        |h| {
            h.inputs.units[3].pot_v = f64::NAN;
            h.inputs.units[3].io_errors.insert(Channel::Pot);
        },
        |h| {
            h.inputs.units[3].pot_v = 5.0;
            h.inputs.units[3].io_errors = Default::default();
        },
        0.5,
    );
}

#[test]
fn pot_implausible_jumps() {
    // A jump of 20 mm that stays: five rejected samples, then the fault.
    let mut h = moving();
    h.inputs.units[0].pot_v = 9.0;
    for _ in 0..4 {
        h.tick(None);
    }
    assert!(!active(&h, FaultCode::PotImplausible));
    h.tick(None);
    assert!(active(&h, FaultCode::PotImplausible));
    h.run_for(0.5, Some(GO));
    assert_eq!(h.ctl.status().reaction, Reaction::Degrade);
    assert!(
        h.ctl
            .unit(0)
            .is_some_and(|u| u.faults().is_latched(FaultCode::PotImplausible))
    );
}

#[test]
fn accelerometer_out_of_range_warns_and_falls_back() {
    exercise(
        FaultCode::AccelOutOfRange,
        Reaction::Warn,
        0.5,
        |h| h.inputs.units[0].accel_v = Some(0.0),
        |h| h.inputs.units[0].accel_v = Some(common::ACCEL_1G_V),
        0.5,
    );
    let mut h = moving();
    h.inputs.units[0].accel_v = Some(10.0);
    h.run_for(0.1, Some(GO));
    let u = h.ctl.unit(0).expect("FL").status();
    assert!(
        !u.law_active && u.opening.fraction == 1.0,
        "skyhook without ż_s: fail-safe"
    );
    assert!(h.ctl.unit(1).expect("FR").status().law_active);
}

#[test]
fn a_fitted_accelerometer_that_reads_nothing_or_fails_its_channel_is_a_fault_each_on_its_own() {
    // Unreadable (no value, no channel error): the frame's way of saying the sensor is gone.
    exercise(
        FaultCode::AccelOutOfRange,
        Reaction::Warn,
        0.5,
        |h| h.inputs.units[1].accel_v = None,
        |h| h.inputs.units[1].accel_v = Some(common::ACCEL_1G_V),
        0.5,
    );
    // A plausible value on a channel whose read failed: the value is not this tick's.
    exercise(
        FaultCode::AccelOutOfRange,
        Reaction::Warn,
        0.5,
        |h| h.inputs.units[1].io_errors = sdu_hal::ChannelSet::EMPTY.with(Channel::Accel),
        |h| h.inputs.units[1].io_errors = sdu_hal::ChannelSet::EMPTY,
        0.5,
    );
}

#[test]
fn stepper_alarm_disables_the_driver_and_rehomes_after_reset() {
    exercise(
        FaultCode::StepperAlarm,
        Reaction::Degrade,
        0.5,
        |h| h.inputs.units[2].stepper_alarm = true,
        |h| h.inputs.units[2].stepper_alarm = false,
        0.5,
    );
    let mut h = moving();
    h.inputs.units[2].stepper_alarm = true;
    h.run_for(0.1, Some(GO));
    assert!(!h.out.units[2].stepper_enable && h.out.units[2].stepper_pulses == 0);
    assert!(h.out.units[1].stepper_enable);
    h.inputs.units[2].stepper_alarm = false;
    h.inputs.reset = true;
    h.tick(Some(GO));
    // Re-homing: opening-direction pulses at the homing rate.
    let mut pulses = 0u32;
    for _ in 0..100 {
        h.tick(Some(GO));
        let o = h.out.units[2];
        assert!(o.stepper_enable && !o.stepper_closing || o.stepper_pulses == 0);
        pulses += o.stepper_pulses as u32;
    }
    assert_eq!(pulses, 50, "500 steps/s for 0.1 s");
}

#[test]
fn stepper_position_lost_from_the_monitor() {
    let mut h = moving();
    // Let the plunger settle (skyhook at constant speed: constant request).
    h.run_for(0.3, Some(GO));
    // Origin seen at the present position, then the monitor says "not at origin" while the
    // count says nothing moved: steps were lost.
    h.inputs.units[3].stepper_monitor = true;
    h.tick(None);
    h.inputs.units[3].stepper_monitor = false;
    h.run_for(0.1, Some(GO));
    assert!(active(&h, FaultCode::StepperPositionLost));
    assert_eq!(h.ctl.status().reaction, Reaction::Degrade);
    let u = h.ctl.unit(3).expect("RR");
    assert!(!u.status().law_active);
    h.inputs.reset = true;
    h.run_for(1.0, Some(GO));
    assert!(
        !active(&h, FaultCode::StepperPositionLost),
        "re-homed, check disarmed"
    );
}

/// Blink `n` times (0.5 s on / 0.5 s off) then pause 2 s, `bursts` times, on unit `k`.
fn blink(h: &mut Harness, k: usize, n: u8, bursts: usize) {
    for _ in 0..bursts {
        for _ in 0..n {
            h.inputs.units[k].motor_fault_led = true;
            h.run_for(0.5, Some(GO));
            h.inputs.units[k].motor_fault_led = false;
            h.run_for(0.5, Some(GO));
        }
        h.run_for(2.0, Some(GO));
    }
}

#[test]
fn motor_controller_faults_decode_and_react_per_code() {
    // 3 blinks: motor over-current → immediate stop.
    let mut h = moving();
    blink(&mut h, 1, 3, 2);
    let u = h.ctl.unit(1).expect("FR");
    assert_eq!(
        u.faults().motor_fault(),
        Some(Vec200Fault::MotorOverCurrent)
    );
    assert_eq!(h.ctl.status().reaction, Reaction::ImmediateStop);
    assert_eq!(h.state(), UnitState::Fault);
    check_outputs(&h, Reaction::ImmediateStop);
    // The LED is dark once the VEC200 is unpowered; after the clear time a reset works.
    h.run_for(4.5, Some(GO));
    assert_eq!(h.state(), UnitState::Fault);
    h.inputs.reset = true;
    h.run_for(0.5, Some(GO));
    assert_eq!(h.state(), UnitState::Ready);
    assert!(h.out.units.iter().all(|o| o.e_lock), "powered again");

    // 4 blinks: stalling → controlled stop; that unit's VEC200 is power-cycled (e-lock off)
    // while the other three brake the vehicle to rest.
    let mut h = moving();
    blink(&mut h, 2, 4, 2);
    assert_eq!(
        h.ctl.unit(2).expect("RL").faults().motor_fault(),
        Some(Vec200Fault::Stalling)
    );
    assert_eq!(h.ctl.status().reaction, Reaction::ControlledStop);
    assert!(!h.out.units[2].e_lock);
    assert!(h.out.units[0].e_lock && h.out.units[1].e_lock && h.out.units[3].e_lock);
    h.run_for(3.0, Some(GO));
    assert_eq!(h.ctl.status().twist_reference, Twist::ZERO);
    assert!(
        h.ctl
            .unit(2)
            .is_some_and(|u| u.faults().is_latched(FaultCode::MotorController))
    );
}

#[test]
fn levelling_timeout_warns_and_stops_levelling() {
    // The pot says 5 mm too low a ride height (30 mm stroke) and no valve changes it
    // (empty reservoir): a correction starts after 1 s and times out after 30 s.
    let mut h = moving();
    h.inputs.units[0].pot_v = 6.0;
    let mut fill_ticks = 0;
    let mut t = 0.0;
    let mut n = 0usize;
    while !active(&h, FaultCode::LevellingTimeout) {
        h.tick(if n.is_multiple_of(20) { Some(GO) } else { None });
        n += 1;
        if h.out.units[0].fill_valve {
            fill_ticks += 1;
        }
        assert!(!h.out.units[0].vent_valve);
        t += DT;
        assert!(t < 40.0);
    }
    assert!((30.5..32.5).contains(&t), "{t}");
    assert!(fill_ticks > 0);
    assert_eq!(h.ctl.status().reaction, Reaction::Warn);
    assert_eq!(h.state(), UnitState::Running, "warn only: still driving");
    // Valves stay shut afterwards.
    h.run_for(10.0, Some(GO));
    assert!(h.out.units.iter().all(|o| !o.fill_valve));
    assert!(active(&h, FaultCode::LevellingTimeout));
    h.inputs.units[0].pot_v = 5.0;
    h.inputs.reset = true;
    h.run_for(0.1, Some(GO));
    assert!(!active(&h, FaultCode::LevellingTimeout));
}

#[test]
fn io_channel_failures_stop_immediately() {
    exercise(
        FaultCode::IoChannel,
        Reaction::ImmediateStop,
        0.01,
        |h| h.inputs.units[3].io_errors.insert(Channel::Hall),
        |h| h.inputs.units[3].io_errors = Default::default(),
        0.5,
    );
    exercise(
        FaultCode::IoChannel,
        Reaction::ImmediateStop,
        0.01,
        |h| h.inputs.units[0].io_errors.insert(Channel::BrakeHigh),
        |h| h.inputs.units[0].io_errors = Default::default(),
        0.5,
    );
}

#[test]
fn command_faults_are_controlled_stops_that_clear_themselves() {
    // Timeout: stop sending.
    let mut h = moving();
    h.run_for(0.6, None);
    assert!(active(&h, FaultCode::CommandTimeout));
    assert_eq!(h.ctl.status().reaction, Reaction::ControlledStop);
    assert_eq!(h.state(), UnitState::Stopping);
    h.run_for(0.1, Some(GO));
    assert!(!active(&h, FaultCode::CommandTimeout));
    assert_eq!(h.state(), UnitState::Running);
    // Invalid: NaN commands keep arriving.
    let mut h = moving();
    h.run_for(0.05, Some(Twist::new(0.1, f64::NAN, 0.0)));
    assert!(active(&h, FaultCode::CommandInvalid));
    assert_eq!(h.ctl.status().reaction, Reaction::ControlledStop);
    assert_eq!(h.state(), UnitState::Stopping);
    check_outputs(&h, Reaction::ControlledStop);
    h.run_for(0.1, Some(GO));
    assert!(!active(&h, FaultCode::CommandInvalid), "self-clearing");
    assert!(h.ctl.status().run);
    assert_eq!(h.state(), UnitState::Running);
}

#[test]
fn the_command_timeout_trips_on_the_tick_its_half_second_is_reached_and_invalid_commands_count() {
    // 0.5 s after the last valid command: on the 500th tick of 1 ms (500 × 0.001 sums to
    // 0.5000000000000003 in floating point; the comparison allows 1e-12 either way), not
    // the 499th or the 501st.
    let mut h = moving();
    h.tick(Some(GO));
    for _ in 0..499 {
        h.tick(None);
    }
    assert!(!active(&h, FaultCode::CommandTimeout), "after 499 ms");
    h.tick(None);
    assert!(active(&h, FaultCode::CommandTimeout), "after 500 ms");
    // Invalid commands are no commands: they do not hold the timeout off.
    let mut h = moving();
    h.tick(Some(GO));
    for _ in 0..500 {
        h.tick(Some(Twist::new(f64::NAN, 0.0, 0.0)));
    }
    assert!(
        active(&h, FaultCode::CommandTimeout),
        "invalid commands for 500 ms"
    );
    assert!(active(&h, FaultCode::CommandInvalid));
}

#[test]
fn e_stop_is_immediate_and_latched() {
    exercise(
        FaultCode::EStop,
        Reaction::ImmediateStop,
        0.001,
        |h| h.inputs.estop = true,
        |h| h.inputs.estop = false,
        0.5,
    );
}

#[test]
fn the_plcs_watchdog_and_a_lost_heartbeat_are_immediate_and_latched() {
    exercise(
        FaultCode::PlcWatchdog,
        Reaction::ImmediateStop,
        0.001,
        |h| h.inputs.plc.watchdog_tripped = true,
        |h| h.inputs.plc.watchdog_tripped = false,
        0.5,
    );
    exercise(
        FaultCode::PlcHeartbeatLost,
        Reaction::ImmediateStop,
        0.001,
        |h| h.inputs.plc.heartbeat_lost = true,
        |h| h.inputs.plc.heartbeat_lost = false,
        0.5,
    );
}

#[test]
fn overruns_warn_then_stop_when_persistent() {
    let mut h = moving();
    h.tick_dt(Some(GO), 0.002);
    assert!(active(&h, FaultCode::LoopOverrun));
    assert_eq!(h.ctl.status().reaction, Reaction::Warn);
    assert_eq!(h.ctl.status().overruns, 1);
    h.tick(None);
    assert!(!active(&h, FaultCode::LoopOverrun), "self-clearing");
    assert_eq!(h.ctl.status().reaction, Reaction::None);
    for _ in 0..5 {
        h.tick_dt(None, 0.003);
    }
    assert!(active(&h, FaultCode::LoopOverrunPersistent));
    assert_eq!(h.ctl.status().overruns, 6);
    h.run_for(0.5, Some(GO));
    assert_eq!(h.ctl.status().reaction, Reaction::ControlledStop);
    assert!(active(&h, FaultCode::LoopOverrunPersistent), "latched");
    h.inputs.reset = true;
    h.run_for(0.1, Some(GO));
    assert!(!active(&h, FaultCode::LoopOverrunPersistent));
    // An invalid dt counts as an overrun, is replaced by the period, and nothing panics.
    h.tick_dt(None, f64::NAN);
    h.tick_dt(None, -1.0);
    assert_eq!(h.ctl.status().overruns, 8);
}

#[test]
fn the_fault_table_is_complete_and_ordered() {
    // Every class has a distinct name; vehicle-scope classes are the four command/e-stop/
    // overrun ones; only command faults and the single overrun clear themselves.
    let mut names: Vec<&str> = FaultCode::ALL.iter().map(|c| c.info().name).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), FaultCode::ALL.len());
    let self_clearing: Vec<FaultCode> = FaultCode::ALL
        .iter()
        .copied()
        .filter(|c| c.info().latch == Latch::SelfClearing)
        .collect();
    assert_eq!(
        self_clearing,
        [
            FaultCode::CommandTimeout,
            FaultCode::CommandInvalid,
            FaultCode::LoopOverrun
        ]
    );
    assert!(
        Reaction::Warn < Reaction::Degrade && Reaction::ControlledStop < Reaction::ImmediateStop
    );
}
