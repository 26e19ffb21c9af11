//! `factory-floor`: a factory floor at 1.3 m/s — a DIN 18202 table 3 row 3 flatness profile
//! under each wheel track (`sdu_sim::factory_floor`; row 3: finished floors, wearing screed,
//! the floor an AGV runs on in service), sawn joints every 6 m, a crack field and a door
//! threshold — with the configured damping law, and the rigid vehicle over the same floor.
//!
//! Why a second floor beside `iso-floor`: ISO 8608's band ends at 2.83 cycles/m, nothing
//! above 3.7 Hz at 1.3 m/s. A factory floor is specified by flatness tolerances instead, and
//! its profile here reaches 20 cycles/m (the 50 mm shortest wavelength: 26 Hz at 1.3 m/s,
//! above wheel hop), while its joints, cracks and threshold have edges of 1–25 mm (crossed
//! in 0.8–19 ms: broadband). Judged: comfort of the load (ISO 2631-1 Wk-weighted RMS of the
//! body's vertical acceleration, as `iso-floor`) and the wheel load (least contact force of
//! every wheel, the dynamic load ratio).
//!
//! The wheel is rigid and round, not a point: the floor it sees is its envelope
//! (`FactoryFloor::with_wheel_envelope`, the unit's wheel radius), so it bridges the 2 mm
//! cracks (5 µm of sag instead of their 1 mm depth) and the 11 mm joint grooves and rolls
//! over the threshold's edges on its rim. Its rollers' own compliance is the twin's contact
//! spring; the rollers' polygon (a mecanum wheel is not a perfect circle) is not modelled.

use sdu_sim::comfort::{wk_filter, wk_weighted_rms};
use sdu_sim::factory_floor::{
    CrackField, FactoryFloorSpec, FlatnessRow, FlatnessSpec, Joints, Threshold,
};
use sdu_sim::vehicle::{Floor, FloorFeature, InitialConditions, Suspension};

use super::common::{Ctx, T_START_S, drive_script, forward};
use super::{Criterion, Mode, RecordedRun, Relation, ScenarioOutcome, SourceKind};
use crate::SilError;

/// The DIN 18202 table 3 row (row 3: finished floors, wearing screed — an industrial floor
/// in service).
pub const ROW: FlatnessRow = FlatnessRow::Row3;
/// Flatness seeds of the left and right tracks (fixed: both runs see the same floor). The
/// crack centres come from the left seed plus one; with these, both axles cross a crack,
/// the joint at 3 m and the door threshold inside the reduced run's measured stretch.
const SEEDS: (u64, u64) = (18204, 15185);
/// Where the door threshold's first ramp starts \[m\] (assumed: inside the reduced run's
/// measured stretch for both axles, clear of the joints at 3 and 9 m).
const DOOR_X_M: f64 = 4.5;
/// ISO 2631-1 Annex C: below 0.315 m/s² "not uncomfortable".
const COMFORT_M_S2: f64 = 0.315;
/// ISO 2631-1 §6.2.1: the basic (RMS) evaluation method is normally sufficient for crest
/// factors up to 9.
const CREST_FACTOR_MAX: f64 = 9.0;
/// Largest dynamic load ratio (std of the contact force over the static load) of a wheel
/// (assumed: with normally distributed load fluctuations the load reaches zero at 3σ,
/// about 0.1 % of the time; the 1/3 road-holding rule of road-vehicle dynamics texts, not
/// checked against a source here).
const DYNAMIC_LOAD_RATIO_MAX: f64 = 1.0 / 3.0;

/// The integrator's step cap for the suspended vehicle \[s\]: DOPRI5's widest gap between
/// the points where a step evaluates the floor is half the step (stages at 0.3 and 0.8 of
/// it), 0.33 mm of travel at 1.3 m/s — a sixth of a crack's 2 mm width — so no step passes
/// over a crack or a joint without sampling inside it, and the tolerance (rtol 1e-7)
/// refines the step there. Chosen by measurement against `Floor::step_cap_s` (8 steps on
/// the crack's 1 mm half-width, 96 µs, 3–4× slower): the suspended figures agree within
/// 0.1 % (reduced: Wk RMS 1.1435 against 1.1438 m/s², dynamic load ratio 0.18279 against
/// 0.18268; full: 0.56644 against 0.56635 m/s², 0.11397 against 0.11401). The rigid
/// vehicle does not: its wheels leave the floor and land at every feature, and at 0.5 ms
/// its full-form Wk RMS moved by 6.5 % and its dynamic load ratio by 26 %, so it keeps the
/// floor's cap.
const STEP_CAP_S: f64 = 0.0005;

/// Measured length after the run-up \[m\].
fn length_m(mode: Mode) -> f64 {
    match mode {
        Mode::Reduced => 4.0,
        Mode::Full => 40.0,
    }
}

/// When the measured stretch starts: the ramp's 2 s after the start, what a jerk limit adds
/// to it (its S-curve; nothing without one), plus 0.5 s for the speed to settle.
fn t_measure_s(limits: &sdu_control::drive::TwistLimits) -> f64 {
    let v = limits.max_speed_m_s;
    T_START_S + 2.5 + (limits.rise_time_s(v) - v / limits.accel_m_s2)
}

fn end_s(mode: Mode, limits: &sdu_control::drive::TwistLimits) -> f64 {
    t_measure_s(limits) + length_m(mode) / 1.3
}

pub fn planned_s(mode: Mode) -> f64 {
    2.0 * end_s(mode, &sdu_control::drive::TwistLimits::THESIS)
}

/// The floor's specification for the left track (the right track: the same features, its
/// own flatness seed).
pub fn floor_spec() -> FactoryFloorSpec {
    FactoryFloorSpec {
        flatness: FlatnessSpec::new(ROW, SEEDS.0),
        joints: Some(Joints::default()),
        cracks: Some(CrackField::default()),
        thresholds: vec![Threshold::door(DOOR_X_M)],
    }
}

/// The factory floor under both tracks, as the unit's wheels see it (their envelope over
/// the stretch the wheels cover: from behind the rear axle at the start to past the front
/// axle at the top speed's reach, plus a wheel's radius).
fn factory_floor(setup: &crate::SilSetup, mode: Mode) -> Result<Floor, SilError> {
    let unit = &setup.twin.unit;
    let half_track = 0.5 * unit.vehicle.track_m;
    let half_base = 0.5 * unit.vehicle.wheelbase_m;
    let r = unit.wheel.radius_m;
    let reach = setup.control.limits.max_speed_m_s * end_s(mode, &setup.control.limits);
    let feature = FloorFeature::factory(&floor_spec(), SEEDS.1, half_track, -half_track)?
        .with_wheel_envelope(r, -half_base - 2.0 * r, reach + half_base + 2.0 * r)?;
    Ok(Floor::flat().with(feature)?)
}

/// The run with the configured damping law as a world (the HIL server plays it).
pub fn world(setup: &crate::SilSetup, mode: Mode) -> Result<super::World, SilError> {
    let v = setup.control.limits.max_speed_m_s;
    let floor = factory_floor(setup, mode)?;
    Ok(super::World {
        name: "factory-floor (DIN 18202 row 3, joints, cracks, a door threshold at full speed)",
        step_cap_s: STEP_CAP_S,
        floor,
        mass_kg: setup.twin.unit.vehicle.mass_kg,
        script: drive_script(forward(v), T_START_S),
        duration_s: end_s(mode, &setup.control.limits),
    })
}

/// What one run measured.
struct Figures {
    wk_m_s2: f64,
    /// The same, over the samples with no axle near a door threshold.
    wk_off_threshold_m_s2: f64,
    /// Peak of the Wk-weighted acceleration over its RMS (ISO 2631-1 §6.2.1).
    crest_factor: f64,
    min_contact_n: f64,
    /// Where the least contact force was: the wheel and its x \[m\].
    min_contact_at: (usize, f64),
    /// Per wheel: std of the contact force over its mean (the static load).
    load_ratio: [f64; 4],
}

pub fn run(ctx: &mut Ctx<'_>, out: &mut ScenarioOutcome) -> Result<(), SilError> {
    let base = ctx.setup.clone();
    let v = base.control.limits.max_speed_m_s;
    let end = end_s(ctx.mode, &ctx.setup.control.limits);
    let floor = factory_floor(&base, ctx.mode)?;
    let t0 = t_measure_s(&ctx.setup.control.limits);
    let law = base.control.units[0].law;
    let spec = floor_spec();
    let cracks: Vec<f64> = sdu_sim::factory_floor::FactoryFloor::new(&spec)
        .map_err(|e| SilError::Setup(e.to_string()))?
        .crack_centres_m()
        .to_vec();
    let mut figs = Vec::new();
    for (name, susp) in [
        ("oleo", Suspension::default()),
        ("rigid", Suspension::Rigid),
    ] {
        let mut setup = base.clone();
        // The rigid vehicle's wheels leave the floor and land again at the features: it
        // runs at the floor's own cap (see STEP_CAP_S).
        let cap = match susp {
            Suspension::Rigid => floor.step_cap_s(v),
            _ => STEP_CAP_S,
        };
        setup.sim.h_max_s = setup.sim.h_max_s.min(cap);
        let dt = setup.control.rates.tick_period_s;
        let mut az = Vec::with_capacity(((end - t0) / dt) as usize + 2);
        // Per sample: is an axle near a door threshold (its shock, apart from the floor's)?
        let mut at_threshold = Vec::with_capacity(az.capacity());
        let mut min_contact = f64::INFINITY;
        let mut min_at = (0usize, f64::NAN);
        let half_base = 0.5 * base.twin.unit.vehicle.wheelbase_m;
        let mut sum = [0.0f64; 4];
        let mut sum_sq = [0.0f64; 4];
        let mut n = 0u64;
        let (trace, _summary) = ctx.run(
            &setup,
            susp,
            &floor,
            &InitialConditions::default(),
            drive_script(forward(v), T_START_S),
            end,
            10,
            |rig| {
                let s = rig.signals();
                if s.t_s < t0 {
                    return;
                }
                az.push(s.acceleration_m_s2[2]);
                let x = s.position_m[0];
                at_threshold.push(
                    [x + half_base, x - half_base]
                        .iter()
                        .any(|&xa| near_threshold(&spec, xa)),
                );
                for (k, c) in s.corners.iter().enumerate() {
                    if c.contact_force_n < min_contact {
                        min_contact = c.contact_force_n;
                        // FL, FR ahead of the CG, RL, RR behind it (straight ahead).
                        let ahead = if k < 2 { half_base } else { -half_base };
                        min_at = (k, s.position_m[0] + ahead);
                    }
                    sum[k] += c.contact_force_n;
                    sum_sq[k] += c.contact_force_n * c.contact_force_n;
                }
                n += 1;
            },
        )?;
        let load_ratio = core::array::from_fn(|k| {
            if n == 0 {
                return f64::NAN;
            }
            let mean = sum[k] / n as f64;
            let var = (sum_sq[k] / n as f64 - mean * mean).max(0.0);
            var.sqrt() / mean
        });
        let wk = wk_weighted_rms(&az, dt);
        let weighted = wk_filter(&az, dt);
        let peak = weighted.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        // The weighted signal's RMS over the samples with no axle near a threshold (filtered
        // as one signal, so the filter's state runs through the gaps). The body's ring-down
        // after the threshold (its heave mode, ~0.5 s) is not left out: the figure still
        // holds part of the shock, an upper bound on the floor's own share.
        let (sq, count) = weighted
            .iter()
            .zip(&at_threshold)
            .filter(|(_, near)| !**near)
            .fold((0.0, 0usize), |(sq, n), (a, _)| (sq + a * a, n + 1));
        let wk_off = if count > 0 {
            (sq / count as f64).sqrt()
        } else {
            f64::NAN
        };
        let f = Figures {
            wk_m_s2: wk,
            wk_off_threshold_m_s2: wk_off,
            crest_factor: peak / wk,
            min_contact_n: min_contact,
            min_contact_at: min_at,
            load_ratio,
        };
        out.metric(&format!("{name}_wk_rms_m_s2"), f.wk_m_s2);
        out.metric(
            &format!("{name}_wk_rms_off_threshold_m_s2"),
            f.wk_off_threshold_m_s2,
        );
        out.metric(&format!("{name}_wk_crest_factor"), f.crest_factor);
        out.metric(&format!("{name}_min_contact_n"), f.min_contact_n);
        out.metric(
            &format!("{name}_dynamic_load_ratio_max"),
            f.load_ratio.iter().copied().fold(f64::NAN, f64::max),
        );
        for (k, c) in ["fl", "fr", "rl", "rr"].iter().enumerate() {
            out.metric(&format!("{name}_dynamic_load_ratio_{c}"), f.load_ratio[k]);
        }
        if name == "oleo" {
            features_crossed(&trace, t0, &base, &spec, &cracks, out);
        }
        out.runs.push(RecordedRun {
            name: name.to_string(),
            trace,
        });
        figs.push(f);
    }
    let (s, r) = (&figs[0], &figs[1]);
    let worst = |f: &Figures| f.load_ratio.iter().copied().fold(f64::NAN, f64::max);
    let at = |f: &Figures| {
        let (k, x) = f.min_contact_at;
        format!(
            "{} at x = {x:.2} m{}",
            ["FL", "FR", "RL", "RR"][k],
            feature_near(&spec, &cracks, x)
        )
    };
    out.check(
        Criterion::new(
            "Wk-weighted RMS body acceleration",
            Relation::AtMost,
            COMFORT_M_S2,
            s.wk_m_s2,
            "m/s²",
            SourceKind::Standard,
            "ISO 2631-1 Annex C: < 0.315 m/s² not uncomfortable (applied to the load; assumed)",
        )
        .because(format!(
            "the body vibrates more than the comfort bound on this floor (crest factor {:.1}; {:.3} m/s² while no axle is within {NEAR_M} m of the door threshold)",
            s.crest_factor, s.wk_off_threshold_m_s2
        )),
    );
    out.check(
        Criterion::new(
            "every wheel keeps contact (least contact force)",
            Relation::Above,
            0.0,
            s.min_contact_n,
            "N",
            SourceKind::ThesisObjective,
            "thesis objective 3 (§2.4)",
        )
        .objective(3)
        .because(format!("a wheel leaves the floor: {}", at(s))),
    );
    out.check(
        Criterion::new(
            "dynamic load ratio of the worst wheel (std of the contact force / static load)",
            Relation::AtMost,
            DYNAMIC_LOAD_RATIO_MAX,
            worst(s),
            "-",
            SourceKind::Assumed,
            "assumed: ≤ 1/3, so the load reaches zero only at 3σ of normally distributed fluctuations (≈ 0.1 % of the time); the static load is the wheel's mean load over the stretch",
        )
        .because("the wheel load fluctuates by more than a third of the static load"),
    );
    if s.crest_factor > CREST_FACTOR_MAX {
        out.note(format!(
            "the Wk-weighted acceleration's crest factor is {:.1}, over the 9 up to which ISO 2631-1 (§6.2.1) holds the basic RMS method sufficient: the joints, cracks and threshold are shocks, and the RMS over the stretch understates them (the standard's running RMS or fourth-power dose would say more; not computed)",
            s.crest_factor
        ));
    }
    let better = |a: f64, b: f64| if a < b { "lower" } else { "higher" };
    out.note(format!(
        "{law}: Wk RMS {:.3} m/s² (crest factor {:.1}), least contact force {:.0} N ({}), dynamic load ratio {:.3} (worst wheel)",
        s.wk_m_s2,
        s.crest_factor,
        s.min_contact_n,
        at(s),
        worst(s),
        law = law.name(),
    ));
    out.note(format!(
        "rigid: Wk RMS {:.3} m/s² ({} than suspended), least contact force {:.0} N ({}), dynamic load ratio {:.3} ({} than suspended)",
        r.wk_m_s2,
        better(r.wk_m_s2, s.wk_m_s2),
        r.min_contact_n,
        at(r),
        worst(r),
        better(worst(r), worst(s)),
    ));
    Ok(())
}

/// How near a feature a wheel is "at" it \[m\] (assumed: about a contact patch and the
/// wheel's rebound).
const NEAR_M: f64 = 0.15;

/// A wheel at `x_m` is within [`NEAR_M`] of a door threshold.
fn near_threshold(spec: &FactoryFloorSpec, x_m: f64) -> bool {
    spec.thresholds
        .iter()
        .any(|t| x_m > t.start_m - NEAR_M && x_m < t.start_m + 2.0 * t.ramp_m + t.top_m + NEAR_M)
}

/// `", on the door threshold"` (or a joint, or a crack) when `x_m` is within [`NEAR_M`] of
/// one, else empty.
fn feature_near(spec: &FactoryFloorSpec, cracks_m: &[f64], x_m: f64) -> &'static str {
    if near_threshold(spec, x_m) {
        return ", at the door threshold";
    }
    if let Some(j) = spec.joints {
        let k = ((x_m - j.first_m) / j.spacing_m).round();
        if k >= 0.0 && (x_m - (j.first_m + k * j.spacing_m)).abs() < NEAR_M {
            return ", at a joint";
        }
    }
    if cracks_m.iter().any(|c| (c - x_m).abs() < NEAR_M) {
        return ", at a crack";
    }
    ""
}

/// The joints, cracks and thresholds both axles crossed inside the measured stretch (from
/// the CG's recorded path, the axles half a wheelbase either side), as metrics and a note:
/// what the criteria judged.
fn features_crossed(
    trace: &crate::record::Trace,
    t0: f64,
    setup: &crate::SilSetup,
    spec: &FactoryFloorSpec,
    cracks_m: &[f64],
    out: &mut ScenarioOutcome,
) {
    let t = trace.column("t_s");
    let x = trace.column("x_m");
    let Some(i0) = t.iter().position(|&ti| ti >= t0) else {
        return;
    };
    let half_base = 0.5 * setup.twin.unit.vehicle.wheelbase_m;
    // The front axle covers CG(t0) + ½b .. CG(end) + ½b, the rear CG(t0) − ½b .. CG(end) − ½b:
    // both cross x when it lies in CG(t0) + ½b .. CG(end) − ½b.
    let (lo, hi) = (x[i0] + half_base, x[x.len() - 1] - half_base);
    let inside = |p: f64| p >= lo && p <= hi;
    let joints = spec.joints.map_or(0, |j| {
        (0..)
            .map(|k| j.first_m + k as f64 * j.spacing_m)
            .take_while(|&p| p <= hi)
            .filter(|&p| inside(p))
            .count()
    });
    let cracks = cracks_m.iter().filter(|&&c| inside(c)).count();
    let thresholds = spec.thresholds.iter().filter(|t| inside(t.start_m)).count();
    out.metric("joints_crossed", joints as f64);
    out.metric("cracks_crossed", cracks as f64);
    out.metric("thresholds_crossed", thresholds as f64);
    out.note(format!(
        "measured stretch: both axles cross {joints} joint(s), {cracks} crack(s) and {thresholds} threshold(s) (DIN 18202 table 3 row {ROW}, two tracks)"
    ));
}
