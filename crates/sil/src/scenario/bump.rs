//! `bump`: the thesis bump (`road.bump.*`, §5) under the left wheel track at 1.3 m/s, the
//! controller running its damping law; the rigid vehicle over the same floor beside it.
//! Checks road holding (both left wheels keep contact), the gas pressure against the
//! valves' rating (App. T), the strut travel (no end stop), and that the suspension lowers
//! the body acceleration at the corner compared with the rigid vehicle; and that the plunger
//! rests on the flat approach (from the start of the drive to the bump window), where the
//! damper has nothing to do (issue 23).

use sdu_model::floor::FloorProfile;
use sdu_sim::vehicle::{Floor, FloorFeature, InitialConditions, Suspension, VehicleEventKind};

use super::common::{Ctx, Stat, T_START_S, drive_script, forward};
use super::{Criterion, Mode, RecordedRun, Relation, ScenarioOutcome, SourceKind};
use crate::SilError;

/// Where the bump starts \[m\]: the front wheel reaches it 0.5 s after the ramp to 1.3 m/s
/// ends (the CG starts at x = 0, the front axle 0.6 m ahead).
const BUMP_X_M: f64 = 2.6;
const END_S: f64 = 5.5;

/// Bound of the flat-approach plunger activity \[full travels per metre driven\]: assumed
/// (the criterion's text says why).
const FLAT_TRAVELS_PER_M: f64 = 0.1;

/// Plunger travel of the four units on the flat approach, in full travels per unit and metre.
fn flat_travels_per_m(f: &Figures, travel_steps: f64) -> f64 {
    if f.flat_distance_m > 0.0 && travel_steps > 0.0 {
        f.flat_steps as f64 / 4.0 / travel_steps / f.flat_distance_m
    } else {
        0.0
    }
}

pub fn planned_s(_mode: Mode) -> f64 {
    2.0 * END_S
}

#[derive(Default)]
struct Figures {
    min_contact_n: [f64; 4],
    peak_gas_pa: f64,
    corner_az: Stat,
    pitch: Stat,
    end_stops: usize,
    lift_offs: usize,
    faults: String,
    accel_faults: usize,
    /// Plunger steps of the four units on the flat approach (drive start to the bump window).
    flat_steps: u64,
    /// Distance the CG covered on the flat approach \[m\].
    flat_distance_m: f64,
    flat_x0_m: Option<f64>,
    /// The CG's forward position at the end of the run \[m\].
    final_x_m: f64,
}

/// The thesis bump (Table 4.1) under the left track, BUMP_X_M ahead of the CG's start.
fn bump_floor(setup: &crate::SilSetup) -> Result<Floor, SilError> {
    let unit = setup.twin.unit;
    Ok(Floor::flat().with(FloorFeature::track(
        FloorProfile::Bump {
            start_m: BUMP_X_M,
            height_m: unit.bump.height_m,
            length_m: unit.bump.length_m,
        },
        0.5 * setup.twin.unit.vehicle.track_m,
        0.1,
        0.05,
    ))?)
}

/// The suspended run as a world (the HIL server plays it; `run` below runs the same).
pub fn world(setup: &crate::SilSetup) -> Result<super::World, SilError> {
    let v = setup.control.limits.max_speed_m_s;
    let floor = bump_floor(setup)?;
    Ok(super::World {
        name: "bump (the thesis bump under the left wheels at full speed)",
        step_cap_s: floor.step_cap_s(v),
        floor,
        mass_kg: setup.twin.unit.vehicle.mass_kg,
        script: drive_script(forward(v), T_START_S),
        duration_s: END_S,
    })
}

pub fn run(ctx: &mut Ctx<'_>, out: &mut ScenarioOutcome) -> Result<(), SilError> {
    let mut setup = ctx.setup.clone();
    let unit = setup.twin.unit;
    let v = setup.control.limits.max_speed_m_s;
    let floor = bump_floor(&setup)?;
    setup.sim.h_max_s = setup.sim.h_max_s.min(floor.step_cap_s(v));
    // The bump window: from the front wheel's arrival until the rear wheel has left it by
    // 0.5 s (t = 0 at rest; the ramp ends at T_START + v/a, or later with a jerk limit: its
    // rise time, over which it covers v·t/2).
    let rise_s = setup.control.limits.rise_time_s(v);
    let t_ramp_end = T_START_S + rise_s;
    let x_front_at_ramp_end = 0.5 * setup.twin.unit.vehicle.wheelbase_m + 0.5 * v * rise_s;
    let t_front = t_ramp_end + (BUMP_X_M - x_front_at_ramp_end) / v;
    let window = (t_front - 0.2, END_S);
    let travel_steps = f64::from(setup.control.units[0].plunger.travel_steps());
    let mut figs = Vec::new();
    for (name, susp) in [
        ("oleo", Suspension::default()),
        ("rigid", Suspension::Rigid),
    ] {
        let mut f = Figures {
            min_contact_n: [f64::INFINITY; 4],
            ..Figures::default()
        };
        let (trace, summary) = ctx.run(
            &setup,
            susp,
            &floor,
            &InitialConditions::default(),
            drive_script(forward(v), T_START_S),
            END_S,
            1,
            |rig| {
                let s = rig.signals();
                f.final_x_m = s.position_m[0];
                if s.t_s >= T_START_S && s.t_s < window.0 {
                    // The flat approach: what the plunger does where there is nothing to damp.
                    let x0 = *f.flat_x0_m.get_or_insert(s.position_m[0]);
                    f.flat_distance_m = s.position_m[0] - x0;
                    f.flat_steps += rig
                        .unit_outputs()
                        .iter()
                        .map(|o| u64::from(o.stepper_pulses))
                        .sum::<u64>();
                }
                if s.t_s < window.0 || s.t_s > window.1 {
                    return;
                }
                for (m, c) in f.min_contact_n.iter_mut().zip(&s.corners) {
                    *m = m.min(c.contact_force_n);
                }
                for c in &s.corners {
                    if c.gas_pressure_gauge_pa.is_finite() {
                        f.peak_gas_pa = f.peak_gas_pa.max(c.gas_pressure_gauge_pa);
                    }
                }
                f.corner_az.add(s.corners[0].body_corner_az_m_s2);
                f.pitch.add(s.attitude_rad[1]);
            },
        )?;
        f.end_stops = summary.count(VehicleEventKind::EndStopContact);
        f.lift_offs = summary.count(VehicleEventKind::ContactLost);
        f.faults = summary.faults_text();
        let code = sdu_control::fault::FaultCode::AccelOutOfRange as usize;
        f.accel_faults = summary
            .faults
            .unit_first_s
            .iter()
            .filter(|u| u[code].is_some())
            .count();
        out.metric(&format!("{name}_min_contact_fl_n"), f.min_contact_n[0]);
        out.metric(&format!("{name}_min_contact_rl_n"), f.min_contact_n[2]);
        out.metric(
            &format!("{name}_peak_body_az_fl_m_s2"),
            f.corner_az.abs_max(),
        );
        out.metric(&format!("{name}_rms_body_az_fl_m_s2"), f.corner_az.rms());
        out.metric(&format!("{name}_peak_pitch_rad"), f.pitch.abs_max());
        out.metric(&format!("{name}_lift_offs"), f.lift_offs as f64);
        if name == "oleo" {
            out.metric("oleo_peak_gas_pressure_gauge_bar", f.peak_gas_pa / 1e5);
            out.metric("oleo_end_stop_contacts", f.end_stops as f64);
            out.metric(
                "oleo_flat_plunger_travels_per_m",
                flat_travels_per_m(&f, travel_steps),
            );
        }
        out.note(format!("{name}: faults seen: {}", f.faults));
        out.runs.push(RecordedRun {
            name: name.to_string(),
            trace,
        });
        figs.push(f);
    }
    let (o, r) = (&figs[0], &figs[1]);
    // The run judges the bump only if the vehicle drove over it: the rear wheels (half the
    // wheelbase behind the CG) past its end, in both runs.
    let past_bump_m = |f: &Figures| {
        f.final_x_m - 0.5 * unit.vehicle.wheelbase_m - (BUMP_X_M + unit.bump.length_m)
    };
    let past_m = past_bump_m(o).min(past_bump_m(r));
    out.metric("rear_wheels_past_bump_m", past_m);
    out.check(
        Criterion::new(
            "the vehicle drove over the bump (rear wheels past its end, both runs)",
            Relation::Above,
            0.0,
            past_m,
            "m",
            SourceKind::Specification,
            "the scenario's definition (docs/sil.md): the vehicle crosses the bump at full speed; a run that does not judges nothing",
        )
        .because("the vehicle did not reach or cross the bump (it did not start driving: e.g. the plunger still homing when the drive command came), so the other criteria judge a vehicle at rest"),
    );
    let bump_txt = format!(
        "{:.0} mm × {:.0} mm bump",
        unit.bump.height_m * 1e3,
        unit.bump.length_m * 1e3
    );
    for (i, wheel) in [(0, "FL"), (2, "RL")] {
        out.check(
            Criterion::new(
                format!("{wheel} keeps contact over the {bump_txt} (minimum contact force)"),
                Relation::Above,
                0.0,
                o.min_contact_n[i],
                "N",
                SourceKind::ThesisObjective,
                "thesis objective 3 (§2.4): every wheel keeps contact",
            )
            .objective(3)
            .because("the strut is too stiff at this bump velocity: the wheel leaves the floor"),
        );
    }
    out.check(
        Criterion::new(
            "peak gas pressure within the valve rating",
            Relation::AtMost,
            ctx.ratings.valve_max_pressure_gauge_pa / 1e5,
            o.peak_gas_pa / 1e5,
            "bar",
            SourceKind::Datasheet,
            "App. T: valve medium pressure 0–22 bar",
        )
        .objective(1)
        .because("the strut's gas pressure exceeds what the valves are rated for"),
    );
    out.check(
        Criterion::new(
            "strut end-stop contacts",
            Relation::AtMost,
            0.0,
            o.end_stops as f64,
            "-",
            SourceKind::Assumed,
            "the bump is absorbed within the strut's travel (strut.oleo.stroke_max_m)",
        )
        .because("the strut runs out of travel"),
    );
    out.check(
        Criterion::new(
            "plunger travel on the flat approach (full travels per metre)",
            Relation::AtMost,
            FLAT_TRAVELS_PER_M,
            flat_travels_per_m(o, travel_steps),
            "1/m",
            SourceKind::Assumed,
            "assumed requirement: on a flat floor the damper has nothing to do; the plunger moves at most a tenth of its travel per metre (stepper and screw wear, noise, energy)",
        )
        .because("the damping law switches on sensor noise: the plunger cycles on a flat floor"),
    );
    let a = ctx.setup.control.units[0].accel;
    out.check(
        Criterion::new(
            "units whose accelerometer left its range over the bump",
            Relation::AtMost,
            0.0,
            o.accel_faults as f64,
            "-",
            SourceKind::Specification,
            "SPEC §4.5: the sensors the damping law needs stay valid in normal driving",
        )
        .because(match a {
            Some(a) => format!(
                "the accelerometer ({:.2} V per g, {:.1} V at 0 g, window {:.2}–{:.2} V) reads +1 g at rest, so it has only {:.2} g of headroom upwards; the bump exceeds it, the fault latches and the law falls back to fail-safe damping — a ±5 g sensor would do",
                a.sensitivity_v_per_m_s2 * 9.81,
                a.zero_v,
                a.window_low_v,
                a.window_high_v,
                (a.window_high_v - a.zero_v) / (a.sensitivity_v_per_m_s2 * 9.81) - 1.0
            ),
            None => "no accelerometer fitted".to_string(),
        }),
    );
    out.check(
        Criterion::new(
            "peak body acceleration at FL, suspended ≤ rigid",
            Relation::AtMost,
            r.corner_az.abs_max(),
            o.corner_az.abs_max(),
            "m/s²",
            SourceKind::Assumed,
            "assumed requirement: a suspension must isolate the body better than the rigid vehicle on its compliant rollers",
        )
        .because("over this bump the oleo strut transmits more than the compliant rollers alone"),
    );
    Ok(())
}
