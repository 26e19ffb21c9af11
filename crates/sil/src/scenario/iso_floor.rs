//! `iso-floor`: an ISO 8608 class B floor (two independently seeded tracks) at 1.3 m/s,
//! once per damping law (the eight of `sdu_control::damping`) and once rigid. Measures
//! ISO 2631-1 Wk-weighted RMS vertical acceleration of the body (comfort of the load),
//! road holding (dynamic wheel load, least contact force) and what the plunger has to do
//! (stepper pulses, stalls). Each law must keep every wheel on the floor, stay "not
//! uncomfortable" and not stall its stepper.

use sdu_control::damping::DampingLaw;
use sdu_sim::comfort::wk_weighted_rms;
use sdu_sim::iso8608::RoughnessClass;
use sdu_sim::vehicle::{Floor, FloorFeature, InitialConditions, Suspension};

use super::common::{Ctx, T_START_S, drive_script, forward};
use super::{Criterion, Mode, RecordedRun, Relation, ScenarioOutcome, SourceKind};
use crate::SilError;

/// Floor seeds of the left and right tracks (fixed: every law sees the same floor).
const SEEDS: (u64, u64) = (2631, 8608);
/// ISO 2631-1 Annex C: below 0.315 m/s² "not uncomfortable".
const COMFORT_M_S2: f64 = 0.315;

/// Measured length after the run-up \[m\].
fn length_m(mode: Mode) -> f64 {
    match mode {
        Mode::Reduced => 4.0,
        Mode::Full => 60.0,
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
    9.0 * end_s(mode, &sdu_control::drive::TwistLimits::THESIS)
}

/// The ISO 8608 class B floor under both tracks, tabulated over the path the wheels cover
/// in `end_s` (the CG from 0 to at most v·end, the axles 0.6 m either side).
fn iso_floor(setup: &crate::SilSetup, end_s: f64) -> Result<Floor, SilError> {
    let v = setup.control.limits.max_speed_m_s;
    let half_track = 0.5 * setup.twin.unit.vehicle.track_m;
    Ok(Floor::flat().with(
        FloorFeature::iso8608(RoughnessClass::B, SEEDS.0, SEEDS.1, half_track, -half_track)?
            .tabulated(-2.0, v * end_s + 2.0),
    )?)
}

/// The run with the configured damping law as a world (the HIL server plays it).
pub fn world(setup: &crate::SilSetup, mode: Mode) -> Result<super::World, SilError> {
    let v = setup.control.limits.max_speed_m_s;
    let end = end_s(mode, &setup.control.limits);
    Ok(super::World {
        name: "iso-floor (ISO 8608 class B at full speed)",
        floor: iso_floor(setup, end)?,
        mass_kg: setup.twin.unit.vehicle.mass_kg,
        script: drive_script(forward(v), T_START_S),
        duration_s: end,
        // As `run` below: ≈ 25 steps per wheel-hop period.
        step_cap_s: 0.002,
    })
}

pub fn run(ctx: &mut Ctx<'_>, out: &mut ScenarioOutcome) -> Result<(), SilError> {
    let base = ctx.setup.clone();
    let v = base.control.limits.max_speed_m_s;
    let end = end_s(ctx.mode, &ctx.setup.control.limits);
    // Tabulated over the path the wheels cover (the CG from 0 to at most v·end, the axles
    // 0.6 m either side).
    let floor = iso_floor(&base, end)?;
    let t0 = t_measure_s(&ctx.setup.control.limits);
    let mut cases: Vec<(String, Suspension, Option<DampingLaw>)> = DampingLaw::ALL_DEFAULTS
        .iter()
        .map(|l| (l.name().to_string(), Suspension::default(), Some(*l)))
        .collect();
    cases.push(("rigid".to_string(), Suspension::Rigid, None));
    let mut table = Vec::new();
    for (name, susp, law) in cases {
        let mut setup = base.clone();
        if let Some(l) = law {
            for u in &mut setup.control.units {
                u.law = l;
            }
        }
        // Step cap 2 ms: ≈ 25 steps per wheel-hop period (≈ 20 Hz on the roller), which
        // this floor excites; its own shortest wavelength would allow 34 ms at 1.3 m/s.
        setup.sim.h_max_s = setup.sim.h_max_s.min(0.002);
        let dt = setup.control.rates.tick_period_s;
        let mut az = Vec::with_capacity(((end - t0) / dt) as usize + 2);
        let mut min_contact = f64::INFINITY;
        let mut pulses = 0u64;
        let mut lag_sum = 0.0;
        let mut lag_n = 0u64;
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
                for c in &s.corners {
                    min_contact = min_contact.min(c.contact_force_n);
                }
                for k in 0..4 {
                    if let Some(u) = rig.controller().unit(k) {
                        let st = u.status();
                        lag_sum +=
                            f64::from((st.plunger_target_steps - st.plunger_steps).unsigned_abs());
                        lag_n += 1;
                    }
                }
                pulses += rig
                    .unit_outputs()
                    .iter()
                    .map(|o| u64::from(o.stepper_pulses))
                    .sum::<u64>();
            },
        )?;
        let wk = wk_weighted_rms(&az, dt);
        let dyn_ratio = dynamic_load_ratio(&trace, t0);
        let mut stalls = 0u64;
        // Units that raised the stepper alarm (from the recorded fault masks).
        for k in ["fl", "fr", "rl", "rr"] {
            let m = trace.column(&format!("{k}_fault_mask"));
            let bit = 1u32 << (sdu_control::fault::FaultCode::StepperAlarm as u32);
            if m.iter().any(|&x| (x as u32) & bit != 0) {
                stalls += 1;
            }
        }
        let lag = if lag_n > 0 {
            lag_sum / lag_n as f64
        } else {
            0.0
        };
        let travel = f64::from(base.control.units[0].plunger.travel_steps());
        let key = name.replace('-', "_");
        out.metric(&format!("{key}_plunger_lag_mean_steps"), lag);
        out.metric(&format!("{key}_wk_rms_m_s2"), wk);
        out.metric(&format!("{key}_dynamic_load_ratio"), dyn_ratio);
        out.metric(&format!("{key}_min_contact_n"), min_contact);
        out.metric(
            &format!("{key}_stepper_pulses_per_unit_s"),
            pulses as f64 / 4.0 / (end - t0),
        );
        out.metric(&format!("{key}_units_with_stepper_alarm"), stalls as f64);
        table.push((
            name.clone(),
            wk,
            min_contact,
            stalls,
            lag / travel,
            law.is_some(),
        ));
        out.runs.push(RecordedRun { name, trace });
    }
    for (name, wk, min_contact, stalls, lag, suspended) in &table {
        if !suspended {
            out.note(format!(
                "rigid: Wk RMS {wk:.3} m/s², least contact force {min_contact:.0} N"
            ));
            continue;
        }
        out.check(
            Criterion::new(
                format!("{name}: Wk-weighted RMS body acceleration"),
                Relation::AtMost,
                COMFORT_M_S2,
                *wk,
                "m/s²",
                SourceKind::Standard,
                "ISO 2631-1 Annex C: < 0.315 m/s² not uncomfortable (applied to the load; assumed)",
            )
            .because("the body vibrates more than the comfort bound on a class B floor"),
        );
        out.check(
            Criterion::new(
                format!("{name}: every wheel keeps contact (least contact force)"),
                Relation::Above,
                0.0,
                *min_contact,
                "N",
                SourceKind::ThesisObjective,
                "thesis objective 3 (§2.4)",
            )
            .objective(3)
            .because("a wheel leaves the floor"),
        );
        out.check(
            Criterion::new(
                format!("{name}: units whose stepper stalled (alarm)"),
                Relation::AtMost,
                0.0,
                *stalls as f64,
                "-",
                SourceKind::Datasheet,
                "App. N: the BS1D200P10 must follow the law's plunger demand",
            )
            .because("the plunger stepper cannot follow this law's switching (bandwidth, load)"),
        );
        out.check(
            Criterion::new(
                format!("{name}: mean plunger lag behind the law's target (of the travel)"),
                Relation::AtMost,
                10.0,
                100.0 * lag,
                "%",
                SourceKind::Assumed,
            "assumed requirement: the law gets the opening it asks for within 10 % of the plunger travel on average",
            )
            .because("the stepper's rate and acceleration limits (full travel ≈ 0.18 s) are too slow for this law's switching: it spends its time travelling between the extremes"),
        );
    }
    Ok(())
}

/// Mean over the four wheels of (RMS of the contact-force deviation from its mean) / mean,
/// from `t0` on.
fn dynamic_load_ratio(trace: &crate::record::Trace, t0: f64) -> f64 {
    let t = trace.column("t_s");
    let i0 = t.iter().position(|&x| x >= t0).unwrap_or(t.len());
    let mut sum = 0.0;
    for k in ["fl", "fr", "rl", "rr"] {
        let f = trace.column(&format!("{k}_contact_force_n"));
        let seg = &f[i0.min(f.len())..];
        if seg.is_empty() {
            return f64::NAN;
        }
        let n = seg.len() as f64;
        let mean = seg.iter().sum::<f64>() / n;
        let var = seg.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
        sum += var.sqrt() / mean;
    }
    sum / 4.0
}
