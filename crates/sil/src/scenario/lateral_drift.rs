//! `lateral-drift`: the VWSA motivation (thesis §2.3) — a mecanum AGV without suspension
//! drifts when it drives sideways over an uneven floor, because wheels that lose load lose
//! traction. The vehicle drives 10 m to the left at 1.3 m/s over a floor of seeded random
//! tiles (each within ±10 mm, the deviation of objective 3), suspended and rigid, with the
//! controller's open-loop wheel-speed control (no position feedback, as in the thesis).

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sdu_control::drive::Twist;
use sdu_sim::vehicle::{Floor, FloorFeature, InitialConditions, Suspension, VehicleEventKind};

use super::common::{Ctx, Stat, T_START_S};
use super::{Criterion, Mode, RecordedRun, Relation, ScenarioOutcome, SourceKind};
use crate::SilError;
use crate::script::{Action, Scheduled};

/// Tile size along the path \[m\] and raised-cosine edge \[m\]. Assumed: floor slabs with
/// settled joints, 0.6 m apart.
const TILE_M: f64 = 0.6;
const EDGE_M: f64 = 0.15;
/// Tile heights uniform in ±this \[m\] (objective 3, §2.4/§2.6: ±10 mm).
const DEVIATION_M: f64 = 0.010;
/// Floor seed (fixed: the same floor for both vehicles and every run).
const FLOOR_SEED: u64 = 8608;

fn distance_m(mode: Mode) -> f64 {
    match mode {
        Mode::Reduced => 4.0,
        Mode::Full => 10.0,
    }
}

/// (time the zero command is sent, end of the run) for a distance `d` at speed `v` with
/// accel/decel `a`: ramp up, cruise, ramp down, 1 s at rest.
fn timing(d: f64, v: f64, limits: &sdu_control::drive::TwistLimits) -> (f64, f64) {
    let ramp_s = v / limits.accel_m_s2;
    // What a jerk limit adds to the rise (the S-curve; zero without one): the rise covers
    // v·(ramp + extra)/2, the stop v·ramp/2.
    let extra_s = limits.rise_time_s(v) - ramp_s;
    let cruise_s = ((d - v * ramp_s - 0.5 * v * extra_s) / v).max(0.0);
    let t_zero = T_START_S + ramp_s + extra_s + cruise_s;
    (t_zero, t_zero + ramp_s + 1.0)
}

pub fn planned_s(mode: Mode) -> f64 {
    2.0 * timing(
        distance_m(mode),
        1.3,
        &sdu_control::drive::TwistLimits::THESIS,
    )
    .1
}

fn floor(d: f64, wheelbase: f64, track: f64) -> Result<Floor, SilError> {
    let mut rng = ChaCha8Rng::seed_from_u64(FLOOR_SEED);
    let mut f = Floor::flat();
    // Two lanes under the front and rear wheels (x = ±L/2), tiles along y from behind the
    // right wheels to beyond the end position of the left ones.
    let (y_from, y_to) = (-0.5 * track - 1.0, d + 0.5 * track + 1.0);
    for x_c in [0.5 * wheelbase, -0.5 * wheelbase] {
        let mut y = y_from;
        while y < y_to {
            let h = DEVIATION_M * (2.0 * rng.random::<f64>() - 1.0);
            f = f.with(FloorFeature::plate(
                x_c - 0.2,
                x_c + 0.2,
                y + 0.5 * EDGE_M,
                y + TILE_M - 0.5 * EDGE_M,
                h,
                EDGE_M,
            ))?;
            y += TILE_M;
        }
    }
    Ok(f)
}

/// Sideways (+y) at `v` from the start, zero from `t_zero_s`.
fn script(v: f64, t_zero_s: f64) -> Vec<Scheduled> {
    let cmd = Twist {
        vx_m_s: 0.0,
        vy_m_s: v,
        wz_rad_s: 0.0,
    };
    vec![
        Scheduled::at(0.0, Action::Command(Twist::ZERO)),
        Scheduled::at(T_START_S, Action::Start),
        Scheduled::at(T_START_S, Action::Command(cmd)),
        Scheduled::at(t_zero_s, Action::Command(Twist::ZERO)),
    ]
}

/// The suspended run as a world (the HIL server plays it; `run` below runs the same).
pub fn world(setup: &crate::SilSetup, mode: Mode) -> Result<super::World, SilError> {
    let c = setup.control;
    let v = c.limits.max_speed_m_s;
    let d = distance_m(mode);
    let (t_zero, t_end) = timing(d, v, &c.limits);
    let floor = floor(
        d,
        setup.twin.unit.vehicle.wheelbase_m,
        setup.twin.unit.vehicle.track_m,
    )?;
    Ok(super::World {
        name: "lateral-drift (sideways over an uneven floor)",
        step_cap_s: floor.step_cap_s(v),
        floor,
        mass_kg: setup.twin.unit.vehicle.mass_kg,
        script: script(v, t_zero),
        duration_s: t_end,
    })
}

pub fn run(ctx: &mut Ctx<'_>, out: &mut ScenarioOutcome) -> Result<(), SilError> {
    let mut setup = ctx.setup.clone();
    let c = setup.control;
    let v = c.limits.max_speed_m_s;
    let d = distance_m(ctx.mode);
    let (t_zero, t_end) = timing(d, v, &c.limits);
    let floor = floor(
        d,
        setup.twin.unit.vehicle.wheelbase_m,
        setup.twin.unit.vehicle.track_m,
    )?;
    setup.sim.h_max_s = setup.sim.h_max_s.min(floor.step_cap_s(v));
    let script = script(v, t_zero);
    let mut results = Vec::new();
    for (name, susp) in [
        ("oleo", Suspension::default()),
        ("rigid", Suspension::Rigid),
    ] {
        let mut cross = Stat::default();
        let mut yaw = Stat::default();
        let mut min_contact = f64::INFINITY;
        let (trace, summary) = ctx.run(
            &setup,
            susp,
            &floor,
            &InitialConditions::default(),
            script.clone(),
            t_end,
            10,
            |rig| {
                let s = rig.signals();
                cross.add(s.position_m[0]);
                yaw.add(s.attitude_rad[2]);
                for c in &s.corners {
                    min_contact = min_contact.min(c.contact_force_n);
                }
            },
        )?;
        let last = |col: &str| trace.column(col).last().copied().unwrap_or(f64::NAN);
        let travelled = last("y_m");
        let odo_err = ((last("odometry_x_m") - last("x_m")).powi(2)
            + (last("odometry_y_m") - last("y_m")).powi(2))
        .sqrt();
        out.metric(&format!("{name}_lateral_travel_m"), travelled);
        out.metric(&format!("{name}_max_cross_track_m"), cross.abs_max());
        out.metric(&format!("{name}_final_cross_track_m"), last("x_m"));
        out.metric(
            &format!("{name}_max_heading_error_deg"),
            yaw.abs_max().to_degrees(),
        );
        out.metric(&format!("{name}_odometry_error_m"), odo_err);
        out.metric(&format!("{name}_min_contact_n"), min_contact);
        out.metric(
            &format!("{name}_contact_losses"),
            summary.count(VehicleEventKind::ContactLost) as f64,
        );
        out.note(format!(
            "{name}: travelled {travelled:.3} m sideways; cross-track {:+.3} m at the end (max {:.3} m); heading max {:.2}°; odometry off by {odo_err:.3} m; least contact {min_contact:.0} N; faults: {}",
            last("x_m"),
            cross.abs_max(),
            yaw.abs_max().to_degrees(),
            summary.faults_text()
        ));
        out.runs.push(RecordedRun {
            name: name.to_string(),
            trace,
        });
        results.push((cross.abs_max(), yaw.abs_max(), travelled, min_contact));
    }
    let (o, r) = (results[0], results[1]);
    out.check(
        Criterion::new(
            format!("suspended: cross-track error over {d:.0} m sideways"),
            Relation::AtMost,
            0.01 * d,
            o.0,
            "m",
            SourceKind::Assumed,
            "assumed requirement: 1 % of the distance (the odometry accuracy asked of the twin, issue 6)",
        )
        .because("the vehicle drifts while driving sideways"),
    );
    out.check(
        Criterion::new(
            format!("suspended: heading error over {d:.0} m sideways"),
            Relation::AtMost,
            1.0,
            o.1.to_degrees(),
            "°",
            SourceKind::Assumed,
            "assumed requirement: 1° (≈ 17 mm at the 1 m half-length of the vehicle)",
        )
        .because("the vehicle yaws while driving sideways"),
    );
    out.check(
        Criterion::new(
            "suspended: distance travelled sideways (of the commanded)",
            Relation::AtLeast,
            0.99 * d,
            o.2,
            "m",
            SourceKind::Assumed,
            "1 % of the commanded distance",
        )
        .because("the wheels slip: the vehicle falls short"),
    );
    out.check(
        Criterion::new(
            "suspended: every wheel keeps contact (least contact force)",
            Relation::Above,
            0.0,
            o.3,
            "N",
            SourceKind::ThesisObjective,
            "thesis objective 3 (§2.4): the wheels keep contact over the floor's ±10 mm",
        )
        .objective(3)
        .because("a wheel leaves the floor: it cannot drive the vehicle while it is off"),
    );
    out.note(format!(
        "rigid vehicle over the same floor: cross-track {:.3} m, heading {:.2}°, travelled {:.3} m",
        r.0,
        r.1.to_degrees(),
        r.2
    ));
    Ok(())
}
