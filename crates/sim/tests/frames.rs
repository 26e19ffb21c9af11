//! Behaviour of the quarter-car frames and the concepts inside them: static equilibrium,
//! cross-model checks, contact loss, and the oleo strut's published and physical numbers.

mod common;

use common::thesis_unit;
use sdu_sim::{Concept, Form, FrameKind, RoadSpec, RunSpec, simulate};

fn spec(
    concept: Concept,
    form: Form,
    frame: FrameKind,
    road: RoadSpec,
    duration_s: f64,
) -> RunSpec {
    let mut s = RunSpec::thesis_bump(concept, form, frame);
    s.road = road;
    s.duration_s = duration_s;
    s.sample_rate_hz = 2000.0;
    s
}

#[test]
fn every_concept_rests_in_static_equilibrium_on_a_flat_floor() {
    let p = thesis_unit();
    for frame in [FrameKind::OneDof, FrameKind::TwoDof] {
        for form in [Form::Thesis, Form::Physical] {
            for c in Concept::ALL {
                let r = simulate(&p, &spec(c, form, frame, RoadSpec::Flat, 1.0)).expect("runs");
                let m = &r.metrics;
                assert!(
                    m.peak_body_displacement_m < 1e-9 && m.peak_body_velocity_m_s < 1e-9,
                    "{} {} {}: body drifts {} m",
                    c.name(),
                    form.name(),
                    frame.name(),
                    m.peak_body_displacement_m
                );
                if frame == FrameKind::TwoDof {
                    // Contact force = total weight of the quarter car.
                    let w = (p.sprung_mass_kg + p.unsprung_mass_kg) * p.gravity_m_s2;
                    let fc = m.min_contact_force_n.expect("2-DOF reports contact");
                    // 1e-8 of the weight is 5e-11 m of roller deflection: round-off in the thesis
                    // trend-line intercepts (~1e-12 N) excites the roller that much.
                    assert!(
                        (fc / w - 1.0).abs() < 1e-8,
                        "{} {}: contact {fc} N vs weight {w} N",
                        c.name(),
                        form.name()
                    );
                }
            }
        }
    }
}

#[test]
fn oleo_static_pressure_is_6_37_bar_thesis_and_3_85_bar_physical_at_250_kg() {
    // Thesis eq. H.4: m·g/A_inner = 6.37 bar; SPEC §2.4: the load sits on the outer bore,
    // m·g/A_outer = 3.85 bar. Both from 250 kg, g = 9.8 and the radii, by hand.
    let p = thesis_unit();
    let w = 250.0 * 9.8;
    for (form, radius, printed) in [(Form::Thesis, 0.035, 6.37), (Form::Physical, 0.045, 3.85)] {
        let r = simulate(
            &p,
            &spec(Concept::Oleo, form, FrameKind::TwoDof, RoadSpec::Flat, 0.1),
        )
        .expect("runs");
        let bar = r.metrics.static_pressure_bar.expect("gas strut");
        let hand = w / (std::f64::consts::PI * radius * radius) / 1e5;
        assert!(
            (bar - hand).abs() < 1e-9,
            "{}: {bar} vs {hand}",
            form.name()
        );
        assert!(
            (bar - printed).abs() < 0.01,
            "{}: {bar} bar (printed {printed})",
            form.name()
        );
    }
}

#[test]
fn a_stiff_roller_makes_the_2dof_body_match_the_1dof_body() {
    // Cross-model: with a very stiff contact the wheel follows the floor, as the 1-DOF frame
    // assumes. A long gentle bump keeps the wheel on the floor.
    let mut p = thesis_unit();
    p.roller.contact_stiffness_n_per_m = 1e9;
    p.roller.contact_damping_n_s_per_m = 2e4;
    let road = RoadSpec::Bump(Some(0.01), Some(0.3));
    let one = simulate(
        &p,
        &spec(
            Concept::Coilover,
            Form::Physical,
            FrameKind::OneDof,
            road.clone(),
            2.0,
        ),
    )
    .expect("1dof");
    let two = simulate(
        &p,
        &spec(
            Concept::Coilover,
            Form::Physical,
            FrameKind::TwoDof,
            road,
            2.0,
        ),
    )
    .expect("2dof");
    let z1 = one.series.column("body_z_m").expect("z");
    let z2 = two.series.column("body_z_m").expect("z");
    let peak = one.metrics.peak_body_displacement_m;
    let max_diff = z1
        .iter()
        .zip(z2)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(peak > 1e-3);
    assert!(
        max_diff < 0.01 * peak,
        "max difference {max_diff:e} m vs peak {peak:e} m"
    );
    assert_eq!(two.metrics.contact_lost, Some(false));
}

#[test]
fn a_servo_without_control_or_rotor_is_an_undamped_coilover() {
    // Cross-model: zero PID gains, rotor inertia and friction leave the bare spring; the
    // coil-over with zero damping must give the same body motion.
    let mut p = thesis_unit();
    p.servo.kp = 0.0;
    p.servo.ki = 0.0;
    p.servo.kd = 0.0;
    p.servo.motor_inertia_kg_m2 = 0.0;
    p.servo.motor_damping_n_m_s_per_rad = 0.0;
    p.servo.back_emf_v_s_per_rad = 0.0;
    p.coilover.stiffness_n_per_m = p.servo.spring_stiffness_n_per_m;
    p.coilover.damping_n_s_per_m = 0.0;
    for form in [Form::Thesis, Form::Physical] {
        let a = simulate(
            &p,
            &spec(
                Concept::Servo,
                form,
                FrameKind::OneDof,
                RoadSpec::Bump(None, None),
                1.0,
            ),
        )
        .expect("servo");
        let b = simulate(
            &p,
            &spec(
                Concept::Coilover,
                form,
                FrameKind::OneDof,
                RoadSpec::Bump(None, None),
                1.0,
            ),
        )
        .expect("coil");
        let za = a.series.column("body_z_m").expect("z");
        let zb = b.series.column("body_z_m").expect("z");
        let max_diff = za
            .iter()
            .zip(zb)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(max_diff < 1e-9, "{}: {max_diff:e}", form.name());
    }
}

#[test]
fn coilover_loses_contact_over_the_thesis_bump_and_the_event_is_located() {
    // The 15 ms bump is shorter than the wheel-hop period (~50 ms): the wheel is thrown up.
    let p = thesis_unit();
    let mut s = spec(
        Concept::Coilover,
        Form::Physical,
        FrameKind::TwoDof,
        RoadSpec::Bump(None, None),
        0.5,
    );
    s.sample_rate_hz = 100_000.0;
    let r = simulate(&p, &s).expect("runs");
    assert_eq!(r.metrics.contact_lost, Some(true));
    let lost = r
        .events
        .iter()
        .find(|e| e.name == "contact_lost")
        .expect("a located contact-loss event");
    let landed = r
        .events
        .iter()
        .find(|e| e.name == "wheel_landed" && e.t_s > lost.t_s)
        .expect("and a landing");
    // Samples agree with the located times: zero contact between them, contact just outside.
    let t = r.series.column("time_s").expect("t");
    let fc = r.series.column("contact_force_n").expect("fc");
    let dt = 1e-5;
    for (ti, f) in t.iter().zip(fc) {
        if *ti > lost.t_s + dt && *ti < landed.t_s - dt {
            assert_eq!(*f, 0.0, "contact force {f} N at t = {ti} s while airborne");
        }
        if *ti < lost.t_s - dt && *ti > lost.t_s - 1e-3 {
            assert!(
                *f > 0.0,
                "no contact at {ti} s before the located loss at {} s",
                lost.t_s
            );
        }
    }
    assert!(r.metrics.airborne_time_s.expect("2dof") > 0.0);
}

#[test]
fn the_5_mm_orifice_locks_at_bump_velocities_and_the_roller_carries_the_bump() {
    let p = thesis_unit();
    let bump = RoadSpec::Bump(None, None);
    // 1-DOF (rigid wheel): the orifice pressure reaches hundreds of bar.
    let r1 = simulate(
        &p,
        &spec(
            Concept::Oleo,
            Form::Physical,
            FrameKind::OneDof,
            bump.clone(),
            1.0,
        ),
    )
    .expect("1dof");
    assert!(
        r1.metrics.max_pressure_bar.expect("p") > 100.0,
        "{:?}",
        r1.metrics.max_pressure_bar
    );
    // 2-DOF: the strut hardly strokes; the roller is compressed instead.
    let r2 = simulate(
        &p,
        &spec(Concept::Oleo, Form::Physical, FrameKind::TwoDof, bump, 1.0),
    )
    .expect("2dof");
    let stroke = r2.metrics.max_stroke_m;
    assert!(stroke < 0.25 * p.bump.height_m, "stroke {stroke} m");
    let fc_max = r2.metrics.max_contact_force_n.expect("2dof");
    let w = (p.sprung_mass_kg + p.unsprung_mass_kg) * p.gravity_m_s2;
    assert!(fc_max > 2.0 * w, "roller peak {fc_max} N vs static {w} N");
    // ...and a 3× larger orifice strokes freely.
    let mut big = p;
    big.oleo.orifice_radius_m = 3.0 * p.oleo.orifice_radius_m;
    let r3 = simulate(
        &big,
        &spec(
            Concept::Oleo,
            Form::Physical,
            FrameKind::TwoDof,
            RoadSpec::Bump(None, None),
            1.0,
        ),
    )
    .expect("big orifice");
    assert!(
        r3.metrics.max_stroke_m > 2.0 * stroke,
        "{} vs {}",
        r3.metrics.max_stroke_m,
        stroke
    );
    assert!(r3.metrics.peak_body_acceleration_m_s2 < r2.metrics.peak_body_acceleration_m_s2);
}

#[test]
fn thesis_hydropneumatic_body_follows_the_wheel_through_pipe_inertance() {
    // §4.5.3: the body sees ≈ 44 % of the wheel displacement. With the published model the
    // pipe oil (174.5 kg effective) couples them: a linear check of the initial ratio
    // m_I / (m + m_I) of the relative acceleration.
    let p = thesis_unit();
    let r = simulate(
        &p,
        &spec(
            Concept::Hydropneumatic,
            Form::Thesis,
            FrameKind::OneDof,
            RoadSpec::Bump(None, None),
            1.0,
        ),
    )
    .expect("runs");
    let ratio = r.metrics.peak_body_displacement_m / r.metrics.peak_wheel_displacement_m;
    let mi = 174.5;
    let coupling = mi / (p.sprung_mass_kg + mi);
    assert!(ratio > 0.3 && ratio < 0.6, "body/wheel {ratio}");
    // Peak body acceleration ≈ coupling × peak wheel acceleration (inertance dominates).
    let acc_ratio = r.metrics.peak_body_acceleration_m_s2 / r.metrics.peak_wheel_acceleration_m_s2;
    assert!(
        (acc_ratio / coupling - 1.0).abs() < 0.05,
        "acc ratio {acc_ratio} vs m_I/(m+m_I) {coupling}"
    );
}

#[test]
fn iso8608_run_is_deterministic_and_seed_dependent() {
    let p = thesis_unit();
    let run = |road: &str| {
        let road = road.parse().expect("road");
        simulate(
            &p,
            &spec(Concept::Oleo, Form::Physical, FrameKind::TwoDof, road, 2.0),
        )
        .expect("runs")
    };
    let (a, b, c) = (run("iso8608:C:3"), run("iso8608:C:3"), run("iso8608:C:4"));
    assert_eq!(a.series.column("body_z_m"), b.series.column("body_z_m"));
    assert_ne!(a.series.column("body_z_m"), c.series.column("body_z_m"));
    assert!(
        a.metrics.settling_time_s.is_none(),
        "no settling on a random floor"
    );
    assert!(a.metrics.rms_body_acceleration_m_s2 > 0.0);
}
