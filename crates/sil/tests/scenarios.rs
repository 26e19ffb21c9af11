//! Every scenario in its reduced (CI) form: it runs, its verdict is the conjunction of its
//! criteria, each criterion's verdict follows from its value and bound, the JSON has the
//! documented shape, and the figures agree with independent cross-checks (hand formulas,
//! the rigid vehicle beside the suspended one). The full forms are `--ignored`:
//! `cargo test --release -p sdu-sil --test scenarios -- --ignored --nocapture`.

mod common;

use sdu_sil::scenario::{
    self, Mode, NoProgress, Relation, ScenarioName, ScenarioOutcome, SourceKind,
};

fn run(name: ScenarioName, mode: Mode) -> ScenarioOutcome {
    scenario::run(
        name,
        &common::setup(),
        &common::ratings(),
        mode,
        &mut NoProgress,
    )
    .unwrap_or_else(|e| panic!("{} runs: {e}", name.name()))
}

fn metric(o: &ScenarioOutcome, key: &str) -> f64 {
    *o.metrics
        .get(key)
        .unwrap_or_else(|| panic!("{}: metric {key} missing", o.scenario))
}

/// The structural checks every outcome must pass.
fn well_formed(o: &ScenarioOutcome) {
    assert!(!o.criteria.is_empty(), "{}", o.scenario);
    assert_eq!(o.pass, o.criteria.iter().all(|c| c.pass), "{}", o.scenario);
    for c in &o.criteria {
        let holds = c.value.is_finite()
            && match c.relation {
                Relation::AtMost => c.value <= c.bound,
                Relation::AtLeast => c.value >= c.bound,
                Relation::Above => c.value > c.bound,
            };
        assert_eq!(c.pass, holds, "{}: {}", o.scenario, c.name);
        assert!(
            !c.source.is_empty(),
            "{}: every bound names its source",
            c.name
        );
        assert!(
            c.pass || !c.why.is_empty(),
            "{}: a failure says why",
            c.name
        );
    }
    assert!(!o.runs.is_empty());
    for r in &o.runs {
        assert!(
            r.trace.rows.len() > 10,
            "{}/{} recorded",
            o.scenario,
            r.name
        );
    }
    assert!(o.simulated_s > 0.0 && o.real_time_factor > 0.0);
    let v: serde_json::Value = serde_json::to_value(o).expect("serialises");
    for k in ["scenario", "pass", "criteria", "metrics"] {
        assert!(v.get(k).is_some(), "JSON key {k}");
    }
    for c in v["criteria"].as_array().expect("criteria list") {
        for k in ["name", "bound", "value", "unit", "pass"] {
            assert!(c.get(k).is_some(), "criterion key {k}");
        }
    }
    println!(
        "{}: {} ({} criteria, {:.1} s simulated, real-time factor {:.0})",
        o.scenario,
        if o.pass { "PASS" } else { "FAIL" },
        o.criteria.len(),
        o.simulated_s,
        o.real_time_factor
    );
    for c in o.criteria.iter().filter(|c| !c.pass) {
        println!(
            "  FAIL {}: {} (bound {}) — {}",
            c.name, c.value, c.bound, c.why
        );
    }
}

#[test]
fn bump() {
    let o = run(ScenarioName::Bump, Mode::Reduced);
    well_formed(&o);
    // The suspension halves the RMS body acceleration at the corner over the rigid vehicle
    // even where the orifice locks (the peak).
    assert!(metric(&o, "oleo_rms_body_az_fl_m_s2") < metric(&o, "rigid_rms_body_az_fl_m_s2"));
    // Static gas pressure at the 220 kg corner load on the 45 mm outer bore (SPEC §2.4):
    // 220·9.8/(π·0.045²) = 3.39 bar gauge (docs/vehicle.md); the bump raises it.
    let p_static_bar = 220.0 * 9.8 / (std::f64::consts::PI * 0.045f64.powi(2)) / 1e5;
    assert!(metric(&o, "oleo_peak_gas_pressure_gauge_bar") > p_static_bar);
}

/// A unit whose plunger is still homing when the drive starts (6 mm of travel: (600 + 50)
/// steps at 500 steps/s take 1.3 s, the drive starts at 1 s) never moves: the bump scenario
/// must not pass on a vehicle at rest.
#[test]
fn bump_fails_when_the_vehicle_never_reaches_the_bump() {
    let mut setup = common::setup();
    for u in &mut setup.control.units {
        u.plunger.travel_m = 0.006;
    }
    let o = scenario::run(
        ScenarioName::Bump,
        &setup,
        &common::ratings(),
        Mode::Reduced,
        &mut NoProgress,
    )
    .expect("bump runs");
    well_formed(&o);
    assert!(metric(&o, "rear_wheels_past_bump_m") < 0.0);
    let c = o
        .criteria
        .iter()
        .find(|c| c.name.starts_with("the vehicle drove over the bump"))
        .expect("the criterion");
    assert!(!c.pass && !o.pass);
    // On the thesis unit it drives over: the rear wheels end past the bump by about
    // 5.5 s · 1.3 m/s less the ramp, the start and the wheelbase.
    let thesis = run(ScenarioName::Bump, Mode::Reduced);
    assert!(metric(&thesis, "rear_wheels_past_bump_m") > 1.0);
}

#[test]
fn twist() {
    let o = run(ScenarioName::Twist, Mode::Reduced);
    well_formed(&o);
    // Objective 3 in the suspended vehicle; the rigid one loses about half its load on the
    // unloaded diagonal (±k·d/4 = ±1250 N of 2450 N, docs/vehicle.md).
    for dir in ["up", "down"] {
        let s = metric(&o, &format!("static_{dir}_oleo_min_load_ratio"));
        let r = metric(&o, &format!("static_{dir}_rigid_min_load_ratio"));
        assert!(s > 0.85 && r < 0.55 && r > 0.4, "{dir}: {s} {r}");
    }
    // A rigid lift needs 4·N/k = 19.6 mm: at 20 mm two wheels leave the floor.
    assert!(metric(&o, "static_up20_rigid_contact_losses") >= 1.0);
    // The contact criteria are evidence for objective 3 (the report's claims table picks by
    // this tag); the diagonal-load criteria are ours (assumed), tagged with no objective.
    for c in &o.criteria {
        match c.source_kind {
            sdu_sil::SourceKind::ThesisObjective => assert_eq!(c.objective, Some(3), "{}", c.name),
            _ => assert_eq!(c.objective, None, "{}", c.name),
        }
    }
    assert_eq!(metric(&o, "static_up_oleo_contact_losses"), 0.0);
    // In the reduced form the levelling has not acted yet: the loads are the suspension's.
    for dir in ["up", "down"] {
        let shift = metric(&o, &format!("static_{dir}_oleo_diagonal_shift"));
        assert!((shift - 1.0).abs() < 0.02, "{dir}: {shift}");
    }
}

/// The full twist with each levelling mode: levelling every corner to its own target on a
/// twisted floor fills the low diagonal and vents the high one (the body cannot twist), so
/// the floor's twist ends up in the wheel loads; levelling the body's plane leaves it alone.
/// The wheel loads are the twin's, independent of the controller's fit.
#[test]
fn on_a_twisted_floor_corner_levelling_loads_a_diagonal_and_body_levelling_does_not() {
    use sdu_control::levelling::LevellingMode;
    let with = |mode: LevellingMode| {
        let mut setup = common::setup();
        setup.control.levelling_mode = mode;
        scenario::run(
            ScenarioName::Twist,
            &setup,
            &common::ratings(),
            Mode::Full,
            &mut NoProgress,
        )
        .expect("twist runs")
    };
    let (corner, body) = (with(LevellingMode::Corner), with(LevellingMode::Body));
    well_formed(&corner);
    well_formed(&body);
    for dir in ["up", "down"] {
        let key = format!("static_{dir}_oleo_diagonal_shift");
        let (c, b) = (metric(&corner, &key), metric(&body, &key));
        // Corner: the levelling more than doubles the suspension's own diagonal imbalance.
        assert!(c > 2.0, "{dir}: corner {c}");
        // Body: the plane of a pure twist is flat; no valve moves.
        assert!((b - 1.0).abs() < 0.02, "{dir}: body {b}");
        // And the least load stays higher.
        let least = format!("static_{dir}_oleo_min_contact_n");
        assert!(
            metric(&body, &least) > metric(&corner, &least) + 300.0,
            "{dir}"
        );
    }
    assert!(body.pass, "body levelling passes the twist scenario");
}

#[test]
fn load_change() {
    let o = run(ScenarioName::LoadChange, Mode::Reduced);
    well_formed(&o);
    // The payload first sinks the body (the gas spring compresses) by more than the
    // deadband, so levelling had to act.
    assert!(metric(&o, "load_peak_height_error_mm") > 2.0);
    assert!(metric(&o, "load_valve_pulses") >= 4.0);
}

#[test]
fn accelerate() {
    let o = run(ScenarioName::Accelerate, Mode::Reduced);
    well_formed(&o);
    // Quasi-static wheel torque of the forward launch, (m·a + Crr·m·g)·r/4 plus the spin
    // inertia J·a/r: a lower bound for the peak the PI produces.
    let (m, a, g, crr, r, j) = (1000.0, 0.65, 9.8, 0.06, 0.095, 0.463);
    let quasi = (m * a + crr * m * g) * r / 4.0 + j * a / r;
    let peak = metric(&o, "forward_peak_wheel_torque_n_m");
    assert!(peak > quasi && peak < 2.0 * quasi, "{peak} vs {quasi}");
    // Diagonal: two wheels carry it, so about twice the forward torque.
    assert!(metric(&o, "diagonal_peak_wheel_torque_n_m") > 1.3 * peak);
}

#[test]
fn lateral_drift() {
    let o = run(ScenarioName::LateralDrift, Mode::Reduced);
    well_formed(&o);
    // The VWSA observation: the rigid vehicle drifts more than the suspended one.
    assert!(metric(&o, "rigid_max_cross_track_m") > metric(&o, "oleo_max_cross_track_m"));
    assert!(metric(&o, "rigid_contact_losses") > 0.0);
    // Wheel contact is judged (objective 3), on the suspended vehicle's least contact force.
    let c = o
        .criteria
        .iter()
        .find(|c| c.name.contains("every wheel keeps contact"))
        .expect("contact criterion");
    assert_eq!(c.value, metric(&o, "oleo_min_contact_n"));
    assert_eq!(c.source_kind, SourceKind::ThesisObjective);
    assert_eq!(c.pass, c.value > 0.0);
}

#[test]
fn iso_floor() {
    let o = run(ScenarioName::IsoFloor, Mode::Reduced);
    well_formed(&o);
    // Road holding: the suspension lowers the dynamic wheel load of the rigid vehicle.
    assert!(metric(&o, "passive_dynamic_load_ratio") < metric(&o, "rigid_dynamic_load_ratio"));
    // A fixed opening does not move the plunger.
    assert_eq!(metric(&o, "passive_stepper_pulses_per_unit_s"), 0.0);
}

#[test]
fn factory_floor() {
    let o = run(ScenarioName::FactoryFloor, Mode::Reduced);
    well_formed(&o);
    // Comfort, wheel contact and the dynamic load ratio, each labelled with who set it.
    let kinds: Vec<_> = o.criteria.iter().map(|c| c.source_kind).collect();
    assert_eq!(
        kinds,
        [
            SourceKind::Standard,
            SourceKind::ThesisObjective,
            SourceKind::Assumed
        ],
        "{:?}",
        o.criteria
    );
    for c in &o.criteria {
        assert!(
            c.value.is_finite() && c.value >= 0.0,
            "{}: {}",
            c.name,
            c.value
        );
        println!(
            "  {}: {} {} {} → {}",
            c.name,
            c.value,
            c.relation.symbol(),
            c.bound,
            if c.pass { "pass" } else { "FAIL" }
        );
    }
    for n in &o.notes {
        println!("  {n}");
    }
    // What the criteria judged: both axles crossed a joint, a crack and the threshold.
    for k in ["joints_crossed", "cracks_crossed", "thresholds_crossed"] {
        assert!(metric(&o, k) >= 1.0, "{k}: {}", metric(&o, k));
    }
    // The door threshold is a shock: away from it the weighted RMS is lower.
    for v in ["oleo", "rigid"] {
        let (all, off) = (
            metric(&o, &format!("{v}_wk_rms_m_s2")),
            metric(&o, &format!("{v}_wk_rms_off_threshold_m_s2")),
        );
        assert!(
            off.is_finite() && off > 0.0 && off < all,
            "{v}: {off} against {all}"
        );
    }
    // The rigid vehicle beside it: its wheels carry the floor's features unfiltered.
    assert!(metric(&o, "oleo_dynamic_load_ratio_max") < metric(&o, "rigid_dynamic_load_ratio_max"));
    // The ratio is a ratio: the worst wheel's is the largest of the four.
    let worst = ["fl", "fr", "rl", "rr"]
        .iter()
        .map(|k| metric(&o, &format!("oleo_dynamic_load_ratio_{k}")))
        .fold(0.0, f64::max);
    assert_eq!(worst, metric(&o, "oleo_dynamic_load_ratio_max"));
}

/// The floor the factory-floor scenario drives on meets its DIN 18202 row, each track
/// measured the way a surveyor would (every triple at every gauge length of table 3, on a
/// line levelled between the table's nodes over two periods), and uses a real part of it.
#[test]
fn the_factory_floor_scenarios_floor_meets_its_din_18202_row() {
    use sdu_sim::factory_floor::{DEFAULT_SURVEY_DX_M, FlatnessRow, survey};
    use sdu_sim::vehicle::FloorFeature;
    let world = scenario::world(ScenarioName::FactoryFloor, &common::setup(), Mode::Reduced)
        .expect("world");
    let tracks: Vec<_> = world
        .floor
        .features()
        .iter()
        .filter_map(|f| match f {
            FloorFeature::Factory { left, right, .. } => Some([left, right]),
            _ => None,
        })
        .flatten()
        .collect();
    assert_eq!(tracks.len(), 2, "two factory-floor tracks");
    // Both as the unit's wheels see them (their envelope, not a point follower's floor).
    for t in &tracks {
        assert_eq!(
            t.wheel_envelope_radius_m(),
            Some(common::setup().twin.unit.wheel.radius_m)
        );
    }
    // The row the summary names.
    let row = tracks[0].flatness().spec().row;
    assert_eq!(row, FlatnessRow::Row3);
    assert!(ScenarioName::FactoryFloor.summary().contains("row 3"));
    let dx = DEFAULT_SURVEY_DX_M;
    for t in &tracks {
        let p = t.flatness();
        let count = (2.0 * p.spec().period_m / dx) as usize;
        let h: Vec<f64> = (0..count)
            .map(|i| p.height_m(0.43 * dx + i as f64 * dx))
            .collect();
        let s = survey(&h, dx, row, false).expect("survey");
        assert_eq!(s.readings.len(), 5);
        assert!(s.meets(), "{s:?}");
        assert!(s.worst_utilisation() > 0.7, "{s:?}");
        // And not the next tighter row.
        assert!(
            !survey(&h, dx, FlatnessRow::Row4, false)
                .expect("survey")
                .meets()
        );
    }
    // The tracks differ (their own seeds) but share the features.
    assert_ne!(
        tracks[0].flatness().height_m(1.0),
        tracks[1].flatness().height_m(1.0)
    );
    assert_eq!(tracks[0].crack_centres_m(), tracks[1].crack_centres_m());
    assert_eq!(tracks[0].thresholds(), tracks[1].thresholds());
}

#[test]
fn faults() {
    let o = run(ScenarioName::Faults, Mode::Reduced);
    well_formed(&o);
    // Safety evidence (objective 5), and wheel contact during a fault (objective 3).
    assert!(
        o.criteria
            .iter()
            .all(|c| c.objective == Some(5) || c.objective == Some(3) && c.name.contains("contact"))
    );
    // Coasting from v on rolling resistance: a = Crr·m·g/(m + 4J/r²) (docs/vehicle.md
    // coast-down), so the immediate stop needs v²/(2a), longer than the controlled stop.
    let v = metric(&o, "motor_speed_at_detection_m_s");
    let a = 0.06 * 1000.0 * 9.8 / (1000.0 + 4.0 * 0.463 / (0.095f64 * 0.095));
    let d = metric(&o, "motor_stopping_distance_m");
    assert!(
        (d - v * v / (2.0 * a)).abs() < 0.15 * d,
        "{d} vs {}",
        v * v / (2.0 * a)
    );
}

#[test]
fn names_round_trip() {
    for n in ScenarioName::ALL {
        assert_eq!(ScenarioName::parse(n.name()), Some(n));
        assert!(scenario::planned_s(n, Mode::Full) >= scenario::planned_s(n, Mode::Reduced));
    }
    assert_eq!(ScenarioName::parse("nope"), None);
}

#[test]
#[ignore = "full scenarios: minutes; run with --release -- --ignored --nocapture"]
fn full_scenarios() {
    let start = std::time::Instant::now();
    let mut simulated = 0.0;
    for n in ScenarioName::ALL {
        let o = run(n, Mode::Full);
        well_formed(&o);
        simulated += o.simulated_s;
    }
    let wall = start.elapsed().as_secs_f64();
    println!(
        "all scenarios, full: {simulated:.1} s simulated in {wall:.1} s wall (real-time factor {:.1})",
        simulated / wall
    );
}
