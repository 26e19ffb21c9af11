//! Each damping law against its equation on hand-built inputs (z up; v_rel = ż_s − ż_u).

use sdu_control::damping::*;

const HIGH: f64 = 10_000.0;

fn inputs(zs: f64, zu: f64) -> DampingInputs {
    DampingInputs {
        rel_displacement_m: 0.0,
        rel_velocity_m_s: zs - zu,
        body_velocity_m_s: Some(zs),
        body_accel_m_s2: None,
        body_jerk_m_s3: None,
    }
}

fn coeff(law: &DampingLaw, i: &DampingInputs) -> f64 {
    match law.request(i) {
        Some(DampingRequest::Coefficient(c)) => c,
        other => panic!("{} gave {other:?}", law.name()),
    }
}

/// The four cases of §3.2.5 as (ż_s, ż_u): 1 up & separating, 2 down & together,
/// 3 up & together, 4 down & separating.
const CASES: [(f64, f64, bool); 4] = [
    (0.2, 0.05, true),   // 1: ż_s > 0, v_rel = 0.15 > 0
    (-0.2, -0.05, true), // 2: ż_s < 0, v_rel = −0.15 < 0
    (0.2, 0.5, false),   // 3: ż_s > 0, v_rel = −0.3 < 0
    (-0.2, -0.5, false), // 4: ż_s < 0, v_rel = 0.3 > 0
];

#[test]
fn on_off_skyhook_eq_3_8_four_cases() {
    let law = DampingLaw::OnOffSkyhook(OnOffSkyhook::THESIS);
    for (k, &(zs, zu, high)) in CASES.iter().enumerate() {
        let c = coeff(&law, &inputs(zs, zu));
        assert_eq!(c, if high { HIGH } else { 0.0 }, "case {}", k + 1);
        // Eq. 3.8 directly.
        assert_eq!(c == HIGH, zs * (zs - zu) >= 0.0);
    }
    // Boundary of eq. 3.8 (≥ 0): ż_s = 0 is the high state.
    assert_eq!(coeff(&law, &inputs(0.0, 0.3)), HIGH);
    // Without a body velocity the law cannot run.
    let mut i = inputs(0.2, 0.0);
    i.body_velocity_m_s = None;
    assert_eq!(law.request(&i), None);
}

#[test]
fn continuous_skyhook_eq_3_12_cases_and_clipping() {
    let p = ContinuousSkyhook::THESIS;
    let law = DampingLaw::ContinuousSkyhook(p);
    for (k, &(zs, zu, high)) in CASES.iter().enumerate() {
        let c = coeff(&law, &inputs(zs, zu));
        if high {
            // Eq. 3.12: B = B_sky·ż_s/(ż_s − ż_u), here 5000·0.2/0.15.
            let b = p.sky_n_s_per_m * zs / (zs - zu);
            assert!((c - b).abs() < 1e-9, "case {}: {c} vs {b}", k + 1);
            // Eq. 3.11: the damper force on the body equals the skyhook force −B_sky·ż_s.
            let f_ac = -c * (zs - zu);
            assert!((f_ac - (-p.sky_n_s_per_m * zs)).abs() < 1e-9);
        } else {
            assert_eq!(c, p.min_n_s_per_m, "case {}: minimised", k + 1);
        }
    }
    // Clipping: small v_rel with large ż_s would need 5000·0.2/0.01 = 100 kN·s/m.
    assert_eq!(coeff(&law, &inputs(0.2, 0.19)), p.max_n_s_per_m);
    // v_rel = 0: no division, minimum.
    assert_eq!(coeff(&law, &inputs(0.2, 0.2)), p.min_n_s_per_m);
    // A minimum above zero is respected.
    let floor = ContinuousSkyhook {
        min_n_s_per_m: 500.0,
        ..p
    };
    assert_eq!(floor.coefficient(0.001, 1.0), 500.0);
    assert_eq!(floor.coefficient(-0.2, 0.3), 500.0);
}

#[test]
fn limited_relative_displacement_eq_3_7() {
    let p = LimitedRelativeDisplacement::THESIS;
    let law = DampingLaw::LimitedRelativeDisplacement(p);
    let at = |d: f64| {
        coeff(
            &law,
            &DampingInputs {
                rel_displacement_m: d,
                ..DampingInputs::default()
            },
        )
    };
    assert_eq!(at(0.0), 0.0);
    assert_eq!(at(0.0049), 0.0);
    assert_eq!(at(0.005), HIGH, "|z_s − z_u| ≥ α");
    assert_eq!(at(-0.005), HIGH, "absolute value");
    assert_eq!(at(-0.02), HIGH);
    assert!(!law.needs_accelerometer());
}

#[test]
fn modified_skyhook_eq_3_17_uses_jerk_not_velocity() {
    let law = DampingLaw::ModifiedSkyhook(ModifiedSkyhook::THESIS);
    let mk = |jerk: f64, v_rel: f64| DampingInputs {
        rel_velocity_m_s: v_rel,
        body_jerk_m_s3: Some(jerk),
        // A body velocity that would give the opposite skyhook decision.
        body_velocity_m_s: Some(-jerk),
        ..DampingInputs::default()
    };
    assert_eq!(coeff(&law, &mk(3.0, 0.1)), HIGH);
    assert_eq!(coeff(&law, &mk(-3.0, -0.1)), HIGH);
    assert_eq!(coeff(&law, &mk(3.0, -0.1)), 0.0);
    assert_eq!(coeff(&law, &mk(-3.0, 0.1)), 0.0);
    let mut i = mk(1.0, 1.0);
    i.body_jerk_m_s3 = None;
    assert_eq!(law.request(&i), None);
}

#[test]
fn groundhook_damps_the_wheel() {
    let law = DampingLaw::Groundhook(Groundhook::THESIS);
    // High when −ż_u·(ż_s − ż_u) ≥ 0: the strut force on the wheel, +B·v_rel, opposes ż_u.
    for &(zs, zu) in &[
        (0.0, 0.3),
        (0.1, 0.4),
        (0.0, -0.3),
        (0.5, -0.1),
        (-0.5, 0.1),
        (0.3, 0.1),
    ] {
        let c = coeff(&law, &inputs(zs, zu));
        let v_rel = zs - zu;
        assert_eq!(c == HIGH, -zu * v_rel >= 0.0, "zs {zs} zu {zu}");
        if c == HIGH && zu != 0.0 {
            // The damper's force on the wheel opposes the wheel's velocity.
            assert!(c * v_rel * zu < 0.0);
        }
    }
}

#[test]
fn add_switches_on_acceleration_times_relative_velocity() {
    let law = DampingLaw::Add(Add::THESIS);
    let mk = |acc: f64, v_rel: f64| DampingInputs {
        rel_velocity_m_s: v_rel,
        body_accel_m_s2: Some(acc),
        ..DampingInputs::default()
    };
    for &(a, v) in &[
        (2.0, 0.1),
        (-2.0, -0.1),
        (2.0, -0.1),
        (-2.0, 0.1),
        (0.0, 0.1),
    ] {
        let c = coeff(&law, &mk(a, v));
        assert_eq!(c == HIGH, a * v > 0.0);
        // When high, the damper force −c·v_rel on the body opposes the body acceleration.
        if c == HIGH {
            assert!(-c * v * a < 0.0);
        }
    }
}

#[test]
fn sh_add_picks_skyhook_at_low_and_add_at_high_frequency() {
    let p = ShAdd::THESIS;
    let law = DampingLaw::ShAdd(p);
    let w = 2.0 * core::f64::consts::PI * p.crossover_hz;
    assert!((p.alpha_s() - 1.0 / w).abs() < 1e-15);
    // Sinusoidal body motion at ω: |z̈|/|ż| = ω. Pick states where SH and ADD disagree:
    // ż_s > 0, z̈_s < 0, v_rel > 0 → SH says high, ADD says low.
    let mk = |zs_dot: f64, zs_ddot: f64, v_rel: f64| DampingInputs {
        rel_velocity_m_s: v_rel,
        body_velocity_m_s: Some(zs_dot),
        body_accel_m_s2: Some(zs_ddot),
        ..DampingInputs::default()
    };
    // Slow (ω/10): ż² > α²·z̈² → skyhook → high.
    assert_eq!(coeff(&law, &mk(0.1, -0.1 * w / 10.0, 0.05)), HIGH);
    // Fast (10ω): ADD → low.
    assert_eq!(coeff(&law, &mk(0.1, -0.1 * w * 10.0, 0.05)), 0.0);
    // Fast with ADD agreeing → high.
    assert_eq!(coeff(&law, &mk(0.1, 0.1 * w * 10.0, 0.05)), HIGH);
    // Exactly at the crossover (ż² − α²z̈² = 0): ADD branch (≤ 0).
    assert_eq!(coeff(&law, &mk(0.1, -0.1 * w, 0.05)), 0.0);
}

#[test]
fn laws_are_invariant_under_the_sae_axis_flip() {
    // Thesis SAE J670 (z down): every velocity, acceleration and jerk changes sign.
    let i = DampingInputs {
        rel_displacement_m: 0.003,
        rel_velocity_m_s: 0.12,
        body_velocity_m_s: Some(-0.07),
        body_accel_m_s2: Some(1.5),
        body_jerk_m_s3: Some(-40.0),
    };
    let flipped = DampingInputs {
        rel_displacement_m: -i.rel_displacement_m,
        rel_velocity_m_s: -i.rel_velocity_m_s,
        body_velocity_m_s: i.body_velocity_m_s.map(|v| -v),
        body_accel_m_s2: i.body_accel_m_s2.map(|v| -v),
        body_jerk_m_s3: i.body_jerk_m_s3.map(|v| -v),
    };
    for law in DampingLaw::ALL_DEFAULTS {
        assert_eq!(law.request(&i), law.request(&flipped), "{}", law.name());
    }
}

#[test]
fn passive_gives_its_opening_and_every_law_has_a_name() {
    let law = DampingLaw::Passive(Passive { opening: 0.4 });
    assert_eq!(
        law.request(&DampingInputs::default()),
        Some(DampingRequest::Opening(0.4))
    );
    let mut names: Vec<&str> = DampingLaw::ALL_DEFAULTS.iter().map(|l| l.name()).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), 8);
}

#[test]
fn at_zero_relative_velocity_the_non_strict_laws_are_high_and_the_strict_ones_low() {
    // v_rel = 0 (the strut momentarily at rest) makes every switching product zero:
    // eq. 3.8, eq. 3.17 and the groundhook switch high on "≥ 0", ADD and both branches of
    // SH-ADD only on "> 0" — whatever the sign of the body signal.
    let i = |zs_dot: f64, zs_ddot: f64, jerk: f64| DampingInputs {
        rel_velocity_m_s: 0.0,
        body_velocity_m_s: Some(zs_dot),
        body_accel_m_s2: Some(zs_ddot),
        body_jerk_m_s3: Some(jerk),
        ..DampingInputs::default()
    };
    let on_off = DampingLaw::OnOffSkyhook(OnOffSkyhook::THESIS);
    let modified = DampingLaw::ModifiedSkyhook(ModifiedSkyhook::THESIS);
    let ground = DampingLaw::Groundhook(Groundhook::THESIS);
    let add = DampingLaw::Add(Add::THESIS);
    let sh_add = ShAdd::THESIS;
    let w = 1.0 / sh_add.alpha_s();
    let sh_add = DampingLaw::ShAdd(sh_add);
    for s in [1.0, -1.0, 0.0] {
        // Body (and, with v_rel = 0, wheel) velocity ±0.2 m/s or 0.
        let slow = i(0.2 * s, 0.2 * s * w / 10.0, 3.0 * s);
        let fast = i(0.2 * s, 0.2 * s * w * 10.0, 3.0 * s);
        assert_eq!(coeff(&on_off, &slow), HIGH, "eq. 3.8, ż_s = {}", 0.2 * s);
        assert_eq!(coeff(&modified, &slow), HIGH, "eq. 3.17, jerk {}", 3.0 * s);
        assert_eq!(coeff(&ground, &slow), HIGH, "groundhook, ż_u = {}", 0.2 * s);
        assert_eq!(coeff(&add, &fast), 0.0, "ADD, z̈_s = {}", 0.2 * s * w * 10.0);
        assert_eq!(
            coeff(&sh_add, &slow),
            0.0,
            "SH-ADD skyhook branch, sign {s}"
        );
        assert_eq!(coeff(&sh_add, &fast), 0.0, "SH-ADD ADD branch, sign {s}");
    }
}
