//! One unit in the loop: law → inverse strut model → plunger target → rate-limited pulses,
//! fail-safe damping on a pot fault, parameter validation, robustness to garbage inputs.

use proptest::prelude::*;
use sdu_control::conditioning::AccelParams;
use sdu_control::config::ControlParams;
use sdu_control::damping::{
    ContinuousSkyhook, DampingLaw, LimitedRelativeDisplacement, OnOffSkyhook, OrificeParams,
    Passive, PlungerParams,
};
use sdu_control::plant_values::PlantValues;
use sdu_control::{
    ConfigError, FaultCode, Reaction, UnitController, UnitDemand, UnitParams, UnitState,
};
use sdu_hal::UnitInputs;

const DT: f64 = 1e-3;

fn unit(law: DampingLaw, accel: bool) -> UnitController {
    let d = UnitParams::THESIS;
    UnitController::new(UnitParams {
        law,
        accel: if accel { d.accel } else { None },
        ..d
    })
    .expect("valid")
}

/// Step with the pot at `pot_v` until homed and settled.
fn settle(u: &mut UnitController, pot_v: f64, seconds: f64) -> u32 {
    let mut pulses = 0;
    for _ in 0..(seconds / DT) as usize {
        let o = u.step(&UnitInputs::at_rest(pot_v), &UnitDemand::IDLE, DT);
        pulses += o.stepper_pulses as u32;
        assert!(o.stepper_pulses <= 3);
    }
    pulses
}

/// Plunger steps for strut coefficient `c` at stroke rate 0, evaluated here from the orifice
/// law: c = A_p²·8πμl/A² → A = A_p·√(8πμl/c); steps = round((1 − A/A_full)/0.9 · 250).
fn steps_at_rest(c: f64) -> i32 {
    let o = OrificeParams::THESIS;
    let pi = core::f64::consts::PI;
    let a_p = pi * o.piston_radius_m * o.piston_radius_m;
    let a_full = pi * o.orifice_radius_m * o.orifice_radius_m;
    let mu = o.oil_density_kg_m3 * o.oil_kinematic_viscosity_m2_s;
    let a = a_p * libm::sqrt(8.0 * pi * mu * o.orifice_length_m / c);
    let f = (a / a_full).clamp(0.1, 1.0);
    libm::round((1.0 - f) / 0.9 * 250.0) as i32
}

#[test]
fn law_inverse_plunger_chain_matches_the_closed_form() {
    let mut u = unit(
        DampingLaw::LimitedRelativeDisplacement(LimitedRelativeDisplacement::THESIS),
        false,
    );
    // 32 mm stroke: 7 mm from the 25 mm ride height ≥ α = 5 mm → B_max = 10 kN·s/m.
    settle(&mut u, 6.4, 1.0);
    let s = u.status();
    assert!(s.law_active);
    let expect = steps_at_rest(10_000.0);
    assert!((200..250).contains(&expect), "{expect}");
    assert_eq!(s.plunger_target_steps, expect);
    assert_eq!(s.plunger_steps, expect, "reached");
    // 26 mm: inside α → B = 0 → full open.
    let pulses = settle(&mut u, 5.2, 0.5);
    assert_eq!(u.status().plunger_steps, 0);
    assert_eq!(pulses as i32, expect, "one pulse per step back");
    assert_eq!(u.status().opening.fraction, 1.0);
}

#[test]
fn plunger_moves_at_the_rate_limit_in_the_right_direction() {
    let mut u = unit(DampingLaw::Passive(Passive { opening: 0.1 }), false);
    // Homing: 300 open pulses at 500 steps/s = 0.6 s, then 250 closing pulses on the
    // trapezoidal profile (start at 500, ramp at 20 000 steps/s² to 2000, ramp down).
    let mut closing = 0u32;
    let mut opening = 0u32;
    let mut ticks_closing = 0;
    let mut peak_rate: f64 = 0.0;
    for _ in 0..1000 {
        let o = u.step(&UnitInputs::at_rest(5.0), &UnitDemand::IDLE, DT);
        assert!(o.stepper_enable);
        if o.stepper_pulses > 0 {
            if o.stepper_closing {
                closing += o.stepper_pulses as u32;
                ticks_closing += 1;
                assert!(o.stepper_pulses <= 3 && o.stepper_rate_steps_per_s <= 2000.0);
                peak_rate = peak_rate.max(o.stepper_rate_steps_per_s);
            } else {
                opening += o.stepper_pulses as u32;
                assert_eq!(o.stepper_rate_steps_per_s, 500.0);
            }
        }
    }
    assert_eq!(opening, 300, "homing");
    assert_eq!(closing, 250, "full travel");
    assert_eq!(peak_rate, 2000.0, "reaches the maximum rate");
    // Closed form 181.25 ms (see `damping::plunger` tests); ticks with pulses are at most
    // that, at least the 125 ms it would take at the full rate throughout.
    assert!((125..=192).contains(&ticks_closing), "{ticks_closing}");
    assert_eq!(u.state(), UnitState::Ready);
}

#[test]
fn pot_wire_break_gives_fail_safe_damping_within_five_samples() {
    let mut u = unit(DampingLaw::Passive(Passive { opening: 0.4 }), false);
    settle(&mut u, 5.0, 1.2);
    let target = PlungerParams::THESIS.steps_for_fraction(0.4, 0.1);
    assert_eq!(u.status().plunger_steps, target);
    for k in 1..=5 {
        u.step(&UnitInputs::at_rest(0.0), &UnitDemand::IDLE, DT);
        assert_eq!(u.status().law_active, k < 5, "sample {k}");
    }
    assert!(u.faults().is_active(FaultCode::PotOpen));
    assert_eq!(u.status().opening.fraction, 1.0, "fail-safe opening");
    settle(&mut u, 0.0, 0.2);
    assert_eq!(u.status().plunger_steps, 0);
    // Levelling is off without a stroke.
    assert!(!u.status().valves.fill && !u.status().valves.vent);
}

#[test]
fn each_pot_fault_alone_gives_fail_safe_damping_and_stops_the_levelling() {
    // Open (< 0.25 V), short (> 9.75 V), implausible (jumping faster than 5 m/s for 5
    // samples: ±2 V a sample is 10 mm per ms), each on its own.
    let short = |_: usize| 9.9;
    let jumping = |k: usize| if k.is_multiple_of(2) { 3.0 } else { 7.0 };
    for (code, pot_v) in [
        (FaultCode::PotShort, &short as &dyn Fn(usize) -> f64),
        (FaultCode::PotImplausible, &jumping),
    ] {
        let mut u = unit(DampingLaw::Passive(Passive { opening: 0.4 }), false);
        settle(&mut u, 5.0, 1.2);
        assert!(u.status().law_active);
        for k in 0..20 {
            u.step(&UnitInputs::at_rest(pot_v(k)), &UnitDemand::IDLE, DT);
        }
        assert!(u.faults().is_active(code), "{code:?}");
        for other in [
            FaultCode::PotOpen,
            FaultCode::PotShort,
            FaultCode::PotImplausible,
        ] {
            assert_eq!(
                u.faults().is_active(other),
                other == code,
                "{code:?}: {other:?}"
            );
        }
        let s = u.status();
        assert!(!s.law_active, "{code:?}: the law is off");
        assert_eq!(s.opening.fraction, 1.0, "{code:?}: fail-safe opening");
        assert!(!s.valves.fill && !s.valves.vent, "{code:?}: no levelling");
    }
}

#[test]
fn a_unit_in_fault_does_not_level_a_sagging_stroke() {
    // 5 mm sag (beyond the 2 mm deadband) for 10 s: a healthy unit fills; a unit held in
    // Fault by an immediate stop elsewhere in the vehicle does not.
    let fills = |reaction: Reaction| {
        let mut u = unit(DampingLaw::Passive(Passive { opening: 0.4 }), false);
        settle(&mut u, 5.0, 1.2);
        let d = UnitDemand {
            vehicle_reaction: reaction,
            ..UnitDemand::IDLE
        };
        let mut open = 0;
        for _ in 0..10_000 {
            let o = u.step(&UnitInputs::at_rest(6.0), &d, DT);
            open += u32::from(o.fill_valve || o.vent_valve);
        }
        (open, u.state())
    };
    let (healthy, _) = fills(Reaction::None);
    assert!(healthy > 0, "a healthy unit levels");
    let (faulted, state) = fills(Reaction::ImmediateStop);
    assert_eq!(state, UnitState::Fault);
    assert_eq!(faulted, 0, "no valve opens in Fault");
}

#[test]
fn continuous_skyhook_in_the_loop_follows_eq_3_12() {
    // Body at rest (accelerometer at 1 g), pot compressing at 0.05 m/s: ż_s = 0 → cases 3/4
    // boundary → minimum → full open; the law runs and the saturation is "softest".
    let mut u = unit(
        DampingLaw::ContinuousSkyhook(ContinuousSkyhook::THESIS),
        true,
    );
    // +1 g at rest on the default sensor (it reads specific force).
    let a = AccelParams::THESIS;
    let g_v = a.zero_v + 9.81 * a.sensitivity_v_per_m_s2;
    let mut i = UnitInputs::at_rest(5.0);
    i.accel_v = Some(g_v);
    for _ in 0..1000 {
        u.step(&i, &UnitDemand::IDLE, DT);
    }
    for k in 0..100 {
        i.pot_v = 5.0 + 10.0 * DT * k as f64; // 10 V/s = 0.05 m/s
        u.step(&i, &UnitDemand::IDLE, DT);
    }
    let s = u.status();
    assert!(s.law_active);
    assert!(
        (s.stroke.stroke_rate_m_s - 0.05).abs() < 1e-6,
        "{}",
        s.stroke.stroke_rate_m_s
    );
    assert_eq!(s.opening.fraction, 1.0);
    assert!(u.damping_saturated());
}

#[test]
fn a_ready_or_stopped_unit_holds_its_motor_whatever_wheel_speed_is_demanded() {
    // Ready and Stopped hold the motor (supervisor docs): throttle 0, brake LOW, e-lock on
    // (the hold row of the VEC200 table), even when a wheel speed arrives without a run
    // request. A running unit given the same demand drives (throttle > 0).
    let mut u = unit(DampingLaw::Passive(Passive::THESIS), false);
    settle(&mut u, 5.0, 1.2);
    assert_eq!(u.state(), UnitState::Ready);
    let fast = UnitDemand {
        wheel_speed_rad_s: 10.0,
        ..UnitDemand::IDLE
    };
    let held = |u: &mut UnitController, d: &UnitDemand, what: &str| {
        for _ in 0..200 {
            let o = u.step(&UnitInputs::at_rest(5.0), d, DT);
            assert_eq!(o.throttle_v, 0.0, "{what}: no torque");
            assert!(
                o.brake_low && !o.brake_high && o.e_lock,
                "{what}: hold: {o:?}"
            );
        }
    };
    held(&mut u, &fast, "ready");
    assert_eq!(u.state(), UnitState::Ready);
    // Run: the same demand drives the wheel.
    let run = UnitDemand { run: true, ..fast };
    let o = u.step(&UnitInputs::at_rest(5.0), &run, DT);
    assert_eq!(u.state(), UnitState::Running);
    let mut throttle = o.throttle_v;
    for _ in 0..20 {
        throttle = throttle.max(u.step(&UnitInputs::at_rest(5.0), &run, DT).throttle_v);
    }
    assert!(throttle > 0.0, "running drives");
    // Stop: the wheel is at rest (hall count unchanged), so Stopping → Stopped once the
    // target is zero; then the demanded speed is again ignored.
    u.step(&UnitInputs::at_rest(5.0), &UnitDemand::IDLE, DT);
    u.step(&UnitInputs::at_rest(5.0), &UnitDemand::IDLE, DT);
    assert_eq!(u.state(), UnitState::Stopped);
    held(&mut u, &fast, "stopped");
    assert_eq!(u.state(), UnitState::Stopped);
}

#[test]
fn invalid_parameters_are_typed_errors() {
    let d = UnitParams::THESIS;
    let bad_pot = UnitParams {
        pot: sdu_control::conditioning::PotParams {
            open_below_v: 9.9,
            short_above_v: 9.8,
            ..d.pot
        },
        ..d
    };
    assert!(matches!(
        UnitController::new(bad_pot),
        Err(ConfigError::OutOfRange {
            rule: sdu_control::Rule::PotOpenBelow,
            ..
        })
    ));
    let no_accel = UnitParams { accel: None, ..d };
    assert_eq!(
        UnitController::new(no_accel).err(),
        Some(ConfigError::LawNeedsAccelerometer {
            law: "on_off_skyhook"
        })
    );
    let nan = UnitParams {
        motion_ratio: f64::NAN,
        ..d
    };
    let e = UnitController::new(nan).expect_err("rejected");
    assert!(e.to_string().contains("motion_ratio"), "{e}");
    let closed = UnitParams {
        fail_safe_opening: 0.05,
        ..d
    };
    assert!(
        UnitController::new(closed).is_err(),
        "below the never-closed 10 %"
    );
}

#[test]
fn an_on_off_law_whose_low_state_is_above_its_high_state_is_refused_by_rule() {
    let d = UnitParams::THESIS;
    let swapped = UnitParams {
        law: DampingLaw::OnOffSkyhook(OnOffSkyhook {
            high_n_s_per_m: 1_000.0,
            low_n_s_per_m: 2_000.0,
        }),
        ..d
    };
    assert!(matches!(
        UnitController::new(swapped),
        Err(ConfigError::OutOfRange {
            rule: sdu_control::Rule::LawLowDamping,
            ..
        })
    ));
    // Equal states are a (degenerate) passive law, allowed.
    let equal = UnitParams {
        law: DampingLaw::OnOffSkyhook(OnOffSkyhook {
            high_n_s_per_m: 1_500.0,
            low_n_s_per_m: 1_500.0,
        }),
        ..d
    };
    assert!(UnitController::new(equal).is_ok());
}

#[test]
fn the_units_throttle_full_scale_is_the_vec200s_maximum_through_the_halving_divider() {
    // Thesis §7.3.1: the PLC's 0–10 V output is halved before the VEC200's 0–5 V input, so
    // the VEC200's full throttle is reached at twice its input voltage.
    for throttle_max_v in [5.0, 4.0, 0.5] {
        let plant = PlantValues {
            throttle_max_v,
            ..PlantValues::THESIS
        };
        let u = UnitParams::from_control(&ControlParams::THESIS, &plant);
        assert_eq!(u.wheel.throttle_full_scale_v, 2.0 * throttle_max_v);
        assert!(UnitController::new(u).is_ok(), "{throttle_max_v} V");
    }
}

#[test]
fn the_law_sees_the_wheel_relative_displacement_through_the_motion_ratio() {
    // Motion ratio 2 (the stroke is twice the wheel's travel, `unit.motion_ratio`): a stroke
    // deviation d from the target is a wheel-relative displacement of d / 2. Eq. 3.7
    // switches at the threshold.
    let lrd = LimitedRelativeDisplacement::THESIS;
    let t = lrd.threshold_m;
    let request_at = |deviation_m: f64| {
        let mut u = UnitController::new(UnitParams {
            law: DampingLaw::LimitedRelativeDisplacement(lrd),
            motion_ratio: 2.0,
            ..UnitParams::THESIS
        })
        .expect("valid");
        // The pot: 5 mm per volt (eq. 7.2); the target is 25 mm (5 V).
        let pot_v = (0.025 + deviation_m) * 1e3 / 5.0;
        settle(&mut u, pot_v, 1.2);
        u.status().request
    };
    let (high, low) = (lrd.high_n_s_per_m, lrd.low_n_s_per_m);
    use sdu_control::damping::DampingRequest::Coefficient;
    assert_eq!(request_at(0.0), Coefficient(low), "at the target");
    assert_eq!(
        request_at(1.5 * t),
        Coefficient(low),
        "d = 1.5 t is 0.75 t at the wheel"
    );
    assert_eq!(request_at(-1.5 * t), Coefficient(low));
    assert_eq!(
        request_at(2.5 * t),
        Coefficient(high),
        "d = 2.5 t is 1.25 t at the wheel"
    );
    assert_eq!(request_at(-2.5 * t), Coefficient(high));
}

/// 1 s at rest (the accelerometer at +1 g), then the body accelerating upwards at 1 m/s² for
/// 50 ms (ż_s ≈ +0.05 m/s) while the pot ramps from 5 V at `pot_rate_v_per_s` (10 V/s is
/// 0.05 m/s of compression).
fn rise_while_the_pot_ramps(u: &mut UnitController, pot_rate_v_per_s: f64) {
    let a = AccelParams::THESIS;
    let mut i = UnitInputs::at_rest(5.0);
    i.accel_v = Some(a.zero_v + 9.81 * a.sensitivity_v_per_m_s2);
    for _ in 0..1000 {
        u.step(&i, &UnitDemand::IDLE, DT);
    }
    i.accel_v = Some(a.zero_v + (9.81 + 1.0) * a.sensitivity_v_per_m_s2);
    for k in 0..50 {
        i.pot_v = 5.0 + pot_rate_v_per_s * DT * k as f64;
        u.step(&i, &UnitDemand::IDLE, DT);
    }
}

#[test]
fn on_off_skyhook_is_firm_when_the_body_rises_and_the_strut_extends_and_soft_when_it_compresses() {
    // Eq. 3.8: B_max when ż_s·(ż_s − ż_u) ≥ 0. The body rising (ż_s > 0) while the strut
    // extends (stroke falling: the body moves away from the wheel, ż_s − ż_u > 0) is firm;
    // rising while it compresses (the wheel rises faster) is soft.
    let law = OnOffSkyhook::THESIS;
    let request_with = |pot_rate_v_per_s: f64| {
        let mut u = unit(DampingLaw::OnOffSkyhook(law), true);
        rise_while_the_pot_ramps(&mut u, pot_rate_v_per_s);
        let s = u.status();
        assert!(s.body.expect("fitted").velocity_m_s > 0.0, "the body rises");
        s.request
    };
    use sdu_control::damping::DampingRequest::Coefficient;
    assert_eq!(
        request_with(-10.0),
        Coefficient(law.high_n_s_per_m),
        "extending: firm"
    );
    assert_eq!(
        request_with(10.0),
        Coefficient(law.low_n_s_per_m),
        "compressing: soft"
    );
}

#[test]
fn continuous_skyhook_sees_the_wheel_relative_velocity_through_the_motion_ratio() {
    // Eq. 3.12: B = B_sky·ż_s/(ż_s − ż_u). The same stroke rate is half the wheel-relative
    // velocity at motion ratio 2, so the unclipped coefficient doubles.
    let law = ContinuousSkyhook {
        sky_n_s_per_m: 1_000.0,
        max_n_s_per_m: 1e6,
        min_n_s_per_m: 0.0,
    };
    let coefficient = |motion_ratio: f64| {
        let mut u = UnitController::new(UnitParams {
            law: DampingLaw::ContinuousSkyhook(law),
            motion_ratio,
            ..UnitParams::THESIS
        })
        .expect("valid");
        rise_while_the_pot_ramps(&mut u, -10.0); // extending at 0.05 m/s
        match u.status().request {
            sdu_control::damping::DampingRequest::Coefficient(c) => c,
            r => panic!("{r:?}"),
        }
    };
    let (one, two) = (coefficient(1.0), coefficient(2.0));
    assert!(one > 0.0 && one < law.max_n_s_per_m, "unclipped: {one}");
    assert!((two / one - 2.0).abs() < 1e-9, "{one} {two}");
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Garbage in (NaN, ±∞, huge volts, wild counters, random bits, random dt): no panic, and
    /// the outputs stay within their physical ranges.
    #[test]
    fn garbage_inputs_never_panic_and_outputs_stay_in_range(
        seq in proptest::collection::vec(
            (
                prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(-1e9), -1.0f64..11.0],
                proptest::option::of(prop_oneof![Just(f64::NAN), -5.0f64..15.0]),
                any::<bool>(), any::<bool>(), any::<i32>(), any::<bool>(),
                prop_oneof![Just(f64::NAN), Just(-1.0), 0.0f64..0.01],
                -50.0f64..50.0,
                any::<bool>(), any::<bool>(),
            ),
            200..400,
        )
    ) {
        for law in DampingLaw::ALL_DEFAULTS {
            let mut u = unit(law, true);
            for &(pot, acc, mon, alarm, hall, led, dt, w, run, reset) in &seq {
                let i = UnitInputs {
                    pot_v: pot,
                    accel_v: acc,
                    stepper_monitor: mon,
                    stepper_alarm: alarm,
                    hall_count: hall,
                    motor_fault_led: led,
                    ..UnitInputs::REST
                };
                let d = UnitDemand { wheel_speed_rad_s: w, run, reset, ..UnitDemand::IDLE };
                let o = u.step(&i, &d, dt);
                prop_assert!(o.throttle_v.is_finite() && (0.0..=10.0).contains(&o.throttle_v));
                // At most the 2000 steps/s over the tick actually used (+1 carried).
                let used = if dt.is_finite() && dt > 0.0 { dt.min(0.1) } else { DT };
                prop_assert!(f64::from(o.stepper_pulses) <= 2000.0 * used + 1.0 + 1e-9);
                prop_assert!(o.stepper_rate_steps_per_s.is_finite());
                prop_assert!(!(o.fill_valve && o.vent_valve));
                prop_assert!(!(o.brake_high && o.throttle_v > 0.0));
                let s = u.status();
                prop_assert!((0.1..=1.0).contains(&s.opening.fraction));
                prop_assert!((0..=250).contains(&s.plunger_steps));
            }
        }
    }
}
