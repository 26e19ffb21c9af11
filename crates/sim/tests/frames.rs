//! Behaviour of the quarter-car frames and the concepts inside them: static equilibrium,
//! cross-model checks, contact loss, and the oleo strut's published and physical numbers.

mod common;

use common::thesis_unit;
use sdu_model::floor::FloorProfile;
use sdu_sim::concept::StrutModel;
use sdu_sim::frame::{QuarterCar, Signals, state_len};
use sdu_sim::iso8608::{Iso8608Profile, Iso8608Spec, RoughnessClass};
use sdu_sim::road::Road;
use sdu_sim::simulate::integrate_only;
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

/// Signals at t = 0 from the initial state of `concept`/`form` in `frame` on `road`.
fn signals_at_start(
    p: &sdu_model::UnitParams,
    concept: Concept,
    form: Form,
    frame: FrameKind,
    road: &Road,
) -> Signals {
    fn at<const N: usize>(
        p: &sdu_model::UnitParams,
        strut: StrutModel,
        frame: FrameKind,
        road: &Road,
    ) -> Signals {
        let car = QuarterCar::<N>::new(p, strut, frame, road, 1.3).expect("state length");
        let y = car.initial_state();
        car.evaluate(0.0, &y, &mut [0.0; N])
    }
    let strut = StrutModel::build(concept, form, p).expect("builds");
    match state_len(frame, &strut) {
        2 => at::<2>(p, strut, frame, road),
        3 => at::<3>(p, strut, frame, road),
        4 => at::<4>(p, strut, frame, road),
        5 => at::<5>(p, strut, frame, road),
        6 => at::<6>(p, strut, frame, road),
        7 => at::<7>(p, strut, frame, road),
        8 => at::<8>(p, strut, frame, road),
        n => panic!("unexpected state length {n}"),
    }
}

/// Floors that are not at 0 under the wheel at t = 0: ISO 8608 class B seed 7 (5.7 mm, and
/// sloping), a 10 mm plate whose edge was 1 m back, and a step whose rise is under the wheel.
fn floors_not_at_zero() -> Vec<(&'static str, Road)> {
    let iso = Iso8608Profile::new(&Iso8608Spec::new(RoughnessClass::B, 7)).expect("profile");
    vec![
        ("iso8608:B:7", Road::Iso(Box::new(iso))),
        (
            "on a plate",
            Road::Analytic(FloorProfile::Step {
                start_m: -1.0,
                height_m: 0.01,
                rise_m: 0.005,
            }),
        ),
        (
            "on a step's rise",
            Road::Analytic(FloorProfile::Step {
                start_m: -0.002,
                height_m: 0.01,
                rise_m: 0.005,
            }),
        ),
    ]
}

#[test]
fn every_frame_starts_in_static_equilibrium_on_the_floor_under_the_wheel() {
    let p = thesis_unit();
    // The static corner load, m·g of the quarter car.
    let static_n = (p.sprung_mass_kg + p.unsprung_mass_kg) * p.gravity_m_s2;
    for (name, road) in floors_not_at_zero() {
        let floor = road.at_time(0.0, 1.3);
        assert!(floor.z_m.abs() > 1e-3, "{name}: floor at {} m", floor.z_m);
        for frame in [FrameKind::OneDof, FrameKind::TwoDof] {
            for form in [Form::Thesis, Form::Physical] {
                for c in Concept::ALL {
                    let what = format!("{name}, {} {} {}", c.name(), form.name(), frame.name());
                    let s = signals_at_start(&p, c, form, frame, &road);
                    assert_eq!(s.wheel[0], floor.z_m, "{what}: wheel");
                    assert_eq!(s.body[0], floor.z_m, "{what}: body");
                    assert_eq!(s.stroke[..2], [0.0, 0.0], "{what}: stroke");
                    assert!(
                        (s.contact_force_n - static_n).abs() <= 1e-9 * static_n,
                        "{what}: contact {} N at t = 0, static {static_n} N",
                        s.contact_force_n
                    );
                    if frame == FrameKind::TwoDof {
                        // Nothing out of balance: no strut force beyond the static preload,
                        // so neither mass accelerates.
                        assert!(s.strut_force_n.abs() < 1e-9 * static_n, "{what}");
                        assert!(s.body[2].abs() < 1e-9 && s.wheel[2].abs() < 1e-9, "{what}");
                    }
                }
            }
        }
    }
}

#[test]
fn a_unit_started_on_a_plate_stays_there() {
    // The plate is a constant floor 10 mm up: started on it, every concept must rest there
    // (as on the flat floor, to the round-off of its static preload), not fall onto it.
    let p = thesis_unit();
    let road = Road::Analytic(FloorProfile::Step {
        start_m: -1.0,
        height_m: 0.01,
        rise_m: 0.005,
    });
    for frame in [FrameKind::OneDof, FrameKind::TwoDof] {
        for form in [Form::Thesis, Form::Physical] {
            for c in Concept::ALL {
                let mut s = RunSpec::thesis_bump(c, form, frame);
                s.duration_s = 1.0;
                let ([z, v], _) = integrate_only(&p, &s, &road).expect("integrates");
                assert!(
                    (z - 0.01).abs() < 1e-9 && v.abs() < 1e-9,
                    "{} {} {}: body at {z} m, {v} m/s",
                    c.name(),
                    form.name(),
                    frame.name()
                );
            }
        }
    }
}

#[test]
fn an_iso_floor_run_starts_at_the_static_contact_force_and_the_start_sets_no_peak() {
    let p = thesis_unit();
    let static_n = (p.sprung_mass_kg + p.unsprung_mass_kg) * p.gravity_m_s2;
    for c in Concept::ALL {
        let road: RoadSpec = "iso8608:B:7".parse().expect("road");
        let r = simulate(&p, &spec(c, Form::Physical, FrameKind::TwoDof, road, 3.0)).expect("runs");
        let fc = r.series.column("contact_force_n").expect("contact");
        assert!(
            (fc[0] - static_n).abs() <= 1e-9 * static_n,
            "{}: contact {} N at t = 0, static {static_n} N",
            c.name(),
            fc[0]
        );
        // The unbalanced start gave 2.05× static at t = 0; on the floor itself class B at
        // 1.3 m/s stays far below that.
        let ratio = r.metrics.max_contact_force_ratio.expect("2-DOF");
        assert!(ratio < 1.3, "{}: max contact {ratio} × static", c.name());
    }
}

#[test]
fn a_flat_started_floor_starts_at_zero_and_its_rms_is_that_of_the_samples() {
    // The thesis bump starts after a flat lead-in: the start state is the flat-floor
    // equilibrium (all zero), as before the start moved onto the floor.
    let p = thesis_unit();
    let road = RoadSpec::Bump(None, None).build(&p, 1.3).expect("road");
    for frame in [FrameKind::OneDof, FrameKind::TwoDof] {
        let s = signals_at_start(&p, Concept::Oleo, Form::Physical, frame, &road);
        assert_eq!([s.body[0], s.body[1], s.wheel[0], s.wheel[1]], [0.0; 4]);
    }
    // The RMS is now the integral over the run; on this floor the 10 kHz samples resolve
    // the bump (15 ms), so the mean of the squared samples gives the same value.
    for c in Concept::ALL {
        let spec = RunSpec::thesis_bump(c, Form::Physical, FrameKind::TwoDof);
        let r = simulate(&p, &spec).expect("runs");
        let a = r.series.column("body_a_m_s2").expect("a");
        let sampled = (a.iter().map(|x| x * x).sum::<f64>() / a.len() as f64).sqrt();
        let integral = r.metrics.rms_body_acceleration_m_s2;
        assert!(
            (integral - sampled).abs() < 1e-3 * sampled,
            "{}: RMS {integral} (integral) against {sampled} (samples)",
            c.name()
        );
    }
}

#[test]
fn the_derivatives_alone_are_those_of_the_full_evaluation() {
    // The right-hand side the integrator calls (`derivatives`) and the recorded evaluation
    // (`evaluate`) are one body: bit-identical derivatives for every concept, form and frame,
    // at a state away from equilibrium on a rough floor.
    fn check<const N: usize>(p: &sdu_model::UnitParams, strut: StrutModel, frame: FrameKind) {
        let iso = Iso8608Profile::new(&Iso8608Spec::new(RoughnessClass::C, 3)).expect("floor");
        let road = Road::Iso(Box::new(iso));
        let car = QuarterCar::<N>::new(p, strut, frame, &road, 1.3).expect("state length");
        let mut y = car.initial_state();
        for (k, v) in y.iter_mut().enumerate() {
            *v += 1e-3 * (1.0 + k as f64).sin() * v.abs().max(1.0);
        }
        let (mut full, mut alone) = ([0.0; N], [f64::NAN; N]);
        car.evaluate(0.41, &y, &mut full);
        car.derivatives(0.41, &y, &mut alone);
        assert_eq!(full.map(f64::to_bits), alone.map(f64::to_bits), "{frame:?}");
    }
    let p = thesis_unit();
    for frame in [FrameKind::OneDof, FrameKind::TwoDof] {
        for form in [Form::Thesis, Form::Physical] {
            for c in Concept::ALL {
                let strut = StrutModel::build(c, form, &p).expect("builds");
                match state_len(frame, &strut) {
                    2 => check::<2>(&p, strut, frame),
                    3 => check::<3>(&p, strut, frame),
                    4 => check::<4>(&p, strut, frame),
                    5 => check::<5>(&p, strut, frame),
                    6 => check::<6>(&p, strut, frame),
                    7 => check::<7>(&p, strut, frame),
                    8 => check::<8>(&p, strut, frame),
                    n => panic!("unexpected state length {n}"),
                }
            }
        }
    }
}
